"""tfgen.generate for every kind, tfgen.load, eval against the C++ eval bit for
bit, jacobian against differences, and the one-line refusals (docs/python.md)."""
import json
import os
import shutil
import subprocess

import numpy as np
import pytest

import tfgen
from conftest import CASES, SOURCE


def one_line(e):
    s = str(e.value)
    assert s and "\n" not in s, "not one line: %r" % s
    return s


@pytest.mark.parametrize("kind", list(CASES))
def test_generate_every_kind(generated, kind):
    g = generated[kind]
    name = CASES[kind][1]
    assert g["kind"] == kind and g["files"] and all(os.path.isfile(f) for f in g["files"])
    assert os.path.basename(g["header"]) == (name + "_roa.hpp" if kind == "roa" else name + ".hpp")
    if kind == "roa":  # the monitor of {V < gamma} and its manifest
        name += "_roa"
        assert g["certificate"].endswith("vdp.roa.json") and g["manifest"]["kind"] == "roa_monitor"
    assert g["manifest"]["name"] == name and g["manifest_path"].endswith(name + ".json")
    with open(g["manifest_path"]) as f:
        assert json.load(f) == g["manifest"]
    if kind == "sos":
        assert g["certificate"].endswith("ex6_4.certificate.json")


@pytest.mark.parametrize("kind", list(CASES))
def test_load_every_kind(loaded, generated, kind):
    c = loaded[kind]
    assert c.name == (CASES[kind][1] + "_roa" if kind == "roa" else CASES[kind][1])
    m = generated[kind]["manifest"]
    assert c.manifest == m
    if "in" in m:  # the slots are the manifest's, in slot order
        assert list(c.in_names) == m["in"] and list(c.par_names) == m["par"] and list(c.out_names) == m["out"]
    elif kind in ("lmi", "sos"):  # u(x): the Jacobian's rows and columns
        assert list(c.in_names) == m["jacobian"]["cols"] and list(c.out_names) == m["jacobian"]["rows"]
        assert c.par_names == ()
    else:
        assert list(c.in_names) == m["states"] and c.out_names == ("V",) and c.par_names == ()
    assert c.has_jacobian == (kind != "roa")
    assert os.path.isfile(c.so_path) and c.so_path.startswith(os.path.abspath(os.environ["TFGEN_CACHE_DIR"]))
    again = tfgen.load(generated[kind]["header"])
    assert again.cache_hit and again.so_path == c.so_path  # the second load does not compile


def cxx_points(header, name, seed, work, points=200):
    """tests/mex/driver.cpp compiled against the header: (in, par, out) at seeded points, raw doubles."""
    exe = os.path.join(work, "driver_" + name)
    cxx = os.environ.get("CXX") or "c++"
    subprocess.run([cxx, "-std=c++17", "-O2", "-include", header, "-DTFGEN_NS=" + name,
                    os.path.join(SOURCE, "tests/mex/driver.cpp"), "-o", exe], check=True)
    binf = exe + ".bin"
    subprocess.run([exe, binf, str(points), str(seed)], check=True)
    raw = np.fromfile(binf, dtype=np.float64)
    n_in, n_par, n_out, n = (int(v) for v in raw[:4])
    rows = raw[4:].reshape(n, n_in + n_par + n_out)
    return rows[:, :n_in], rows[:, n_in:n_in + n_par], rows[:, n_in + n_par:]


@pytest.mark.parametrize("kind", list(CASES))
def test_eval_bit_for_bit(loaded, generated, work, kind):
    c = loaded[kind]
    x, par, ref = cxx_points(generated[kind]["header"], c.name, 1 + list(CASES).index(kind), work)
    out = c.eval(x, par if c.n_par else None)
    assert out.shape == ref.shape == (200, c.n_out)
    same = out.view(np.uint64) == ref.view(np.uint64)
    assert same.all(), "%s: %d of %d values differ from the C++ eval" % (kind, (~same).sum(), same.size)
    one = c.eval(x[7], par[7] if c.n_par else None)  # one point → (N_OUT,)
    assert one.shape == (c.n_out,) and (one.view(np.uint64) == ref[7].view(np.uint64)).all()
    if c.n_par:  # one parameter row for every point equals the row repeated
        a = c.eval(x, par[3])
        b = c.eval(x, np.repeat(par[3:4], len(x), axis=0))
        assert (a.view(np.uint64) == b.view(np.uint64)).all()


@pytest.mark.parametrize("kind", [k for k in CASES if k != "roa"])
def test_jacobian_against_differences(loaded, kind):
    c = loaded[kind]
    rng = np.random.default_rng(10 + list(CASES).index(kind))
    x = rng.uniform(0.5, 1.5, (20, c.n_in))  # away from 1/rho_hat and the robust design's switches at 0
    par = rng.uniform(0.5, 1.5, c.n_par) if c.n_par else None
    J = c.jacobian(x, par)
    assert J.shape == (20, c.n_out, c.n_in)
    h = 1e-6 * (1 + np.abs(x))
    worst = 0.0
    for i in range(c.n_in):
        e = np.zeros(c.n_in)
        e[i] = 1
        d = (c.eval(x + e * h[:, [i]], par) - c.eval(x - e * h[:, [i]], par)) / (2 * h[:, [i]])
        scale = 1 + np.abs(J).max(axis=2) + np.abs(c.eval(x, par))
        worst = max(worst, (np.abs(J[:, :, i] - d) / scale).max())
    assert worst < 1e-6, "%s: |J - differences| / scale = %.3g" % (kind, worst)


def test_refused_shapes_and_dtypes(loaded):
    c = loaded["tf"]
    x = np.zeros((4, c.n_in))
    par = np.ones(c.n_par)
    bad = [
        (lambda: c.eval(np.zeros((4, c.n_in + 1)), par), r"eval: x has shape \(4, %d\), expected \(N, %d\)" % (c.n_in + 1, c.n_in)),
        (lambda: c.eval(np.zeros((2, 2, c.n_in)), par), r"eval: x has shape \(2, 2, %d\)" % c.n_in),
        (lambda: c.eval(np.zeros(c.n_in - 1), par), r"eval: x has shape \(%d,\)" % (c.n_in - 1)),
        (lambda: c.eval(np.float64(1.0), par), r"eval: x has shape \(\)"),
        (lambda: c.eval(x, np.ones(c.n_par + 2)), r"eval: par has shape \(1, %d\)" % (c.n_par + 2)),
        (lambda: c.eval(x, np.ones((3, c.n_par))), r"eval: par has shape \(3, %d\), expected \(%d,\) or \(4, %d\)" % (c.n_par, c.n_par, c.n_par)),
        (lambda: c.eval(x), r"eval: par missing"),
        (lambda: c.eval(x.astype(np.float32), par), r"eval: x: dtype float32, expected float64"),
        (lambda: c.eval(np.zeros((4, c.n_in), dtype=np.int64), par), r"eval: x: dtype int64, expected float64"),
        (lambda: c.eval(x.astype(complex), par), r"eval: x: dtype complex128, expected float64"),
        (lambda: c.eval(x, par.astype(object)), r"eval: par: dtype object, expected float64"),
        (lambda: c.eval([[0.0] * c.n_in, [0.0]], par), r"eval: x: "),
        (lambda: c.jacobian(x.astype(np.float32), par), r"jacobian: x: dtype float32"),
        (lambda: c.jacobian(np.zeros((4, 1)), par), r"jacobian: x has shape \(4, 1\)"),
        (lambda: loaded["roa"].jacobian(np.zeros(2)), r"jacobian: vdp_roa has no jacobian"),
        (lambda: c.eval(x, par, out=np.empty((4, c.n_out + 1))), r"eval: out must be a writeable C-contiguous float64 array of shape \(4, %d\), got float64 \(4, %d\)" % (c.n_out, c.n_out + 1)),
        (lambda: c.eval(x, par, out=np.empty((4, c.n_out), dtype=np.float32)), r"eval: out must be .* got float32"),
        (lambda: c.eval(x, par, out=np.empty((c.n_out, 4)).T), r"eval: out must be a writeable C-contiguous"),
        (lambda: c.eval(x, par, out=[0.0] * c.n_out), r"eval: out must be .* got list"),
        (lambda: c.jacobian(x, par, out=np.empty((4, c.n_in, c.n_out))), r"jacobian: out must be .* shape \(4, %d, %d\)" % (c.n_out, c.n_in)),
    ]
    for call, want in bad:
        with pytest.raises(ValueError, match=want) as e:
            call()
        one_line(e)
    # out=: written in place and returned, equal to a new array's.
    xr = np.random.default_rng(3).uniform(0.5, 1.5, (4, c.n_in))
    buf, jbuf = np.full((4, c.n_out), np.nan), np.full((4, c.n_out, c.n_in), np.nan)
    assert c.eval(xr, par, out=buf) is buf and (buf == c.eval(xr, par)).all()
    assert c.jacobian(xr, par, out=jbuf) is jbuf and (jbuf == c.jacobian(xr, par)).all()
    # Accepted: a list of floats, a non-contiguous array, N = 0.
    assert c.eval([0.0] * c.n_in, par).shape == (c.n_out,)
    wide = np.zeros((4, 2 * c.n_in))[:, ::2]
    assert (c.eval(wide, par) == c.eval(x, par)).all()
    assert c.eval(np.zeros((0, c.n_in)), par).shape == (0, c.n_out)


def test_refused_headers(generated, work):
    bad_dir = os.path.join(work, "bad_headers")
    os.makedirs(bad_dir, exist_ok=True)
    tf = generated["tf"]
    # A header whose manifest describes another controller.
    other = os.path.join(bad_dir, "py_tf.hpp")
    shutil.copy(tf["header"], other)
    shutil.copy(generated["robust"]["manifest_path"], os.path.join(bad_dir, "py_tf.json"))
    no_ns = os.path.join(bad_dir, "nons.hpp")
    with open(no_ns, "w") as f:
        f.write("// not a generated header\nint x;\n")
    with open(os.path.join(bad_dir, "nons.json"), "w") as f:
        json.dump({"name": "nons", "in": [], "par": [], "out": []}, f)
    lonely = os.path.join(bad_dir, "lonely.hpp")
    shutil.copy(tf["header"], lonely)
    broken = os.path.join(bad_dir, "broken.hpp")
    shutil.copy(tf["header"], broken)
    with open(os.path.join(bad_dir, "broken.json"), "w") as f:
        f.write("{not json")
    cases = [
        (os.path.join(bad_dir, "missing.hpp"), r"tfgen.load: cannot read header .*missing.hpp"),
        (lonely, r"tfgen.load: no manifest .*lonely.json beside the header"),
        (broken, r"tfgen.load: manifest .*broken.json is not valid JSON"),
        (other, r"tfgen.load: header .*py_tf.hpp does not match its manifest"),
        (no_ns, r"tfgen.load: .*nons.json|tfgen.load: .*nons.hpp: no 'namespace NAME \{' line"),
    ]
    for header, want in cases:
        with pytest.raises(ValueError, match=want) as e:
            tfgen.load(header)
        one_line(e)


def test_generate_errors(work):
    with pytest.raises(tfgen.TfgenError) as e:
        tfgen.generate("tf", n=3, rho=4, out=os.path.join(work, "none"))
    s = one_line(e)
    assert e.value.exit_code == 2 and s.startswith("tfgen: error: ") and s.endswith("(exit 2)")
    assert not os.path.exists(os.path.join(work, "none"))
    with pytest.raises(tfgen.TfgenError) as e:
        tfgen.generate("lmi", os.path.join(work, "no_such.json"), out=os.path.join(work, "none"))
    assert e.value.exit_code == 2 and "no_such.json" in one_line(e)
    for call, want in [(lambda: tfgen.generate("nope"), "kind 'nope' is not one of tf, robust, lmi, sos, strict, roa"),
                       (lambda: tfgen.generate("sos"), "kind 'sos' needs a problem file"),
                       (lambda: tfgen.generate("tf", "x.json"), "kind 'tf' takes no problem file"),
                       (lambda: tfgen.generate("robust", n=3, rho=3, design="ideal"), "contradict")]:
        with pytest.raises(ValueError, match=want) as e:
            call()
        one_line(e)


def test_check_certificate(generated, work):
    sos = generated["sos"]["certificate"]
    v = tfgen.check_certificate(sos)
    assert (v.verdict, v.exit_code, bool(v)) == ("certified", 0, True)
    assert v.message.startswith("certificate holds:")
    v = tfgen.check_certificate(sos, os.path.join(SOURCE, "examples/convex/ex6_4.json"))
    assert v.verdict == "certified"
    roa = generated["roa"]["certificate"]
    v = tfgen.check_certificate(roa, os.path.join(SOURCE, "examples/roa/vdp.json"))
    assert (v.verdict, v.exit_code) == ("certified", 0) and v.message.startswith("certificate holds:")
    # A broken certificate: a verdict, not an error.
    with open(roa) as f:
        text = f.read()
    cert = json.loads(text)
    gamma = cert["gamma"] if "gamma" in cert else None
    broken = os.path.join(work, "broken.roa.json")
    with open(broken, "w") as f:
        if gamma is not None:
            cert["gamma"] = "1000"
            json.dump(cert, f)
        else:
            f.write(text.replace('"', '"', 1))
    v = tfgen.check_certificate(broken)
    assert (v.verdict, v.exit_code, bool(v)) == ("not established", 3, False) and "rejected" in v.message
    # Another problem's certificate, an unreadable file: bad input.
    with pytest.raises(tfgen.TfgenError) as e:
        tfgen.check_certificate(sos, os.path.join(SOURCE, "examples/convex/ex6_5.json"))
    assert e.value.exit_code == 2 and "another problem" in one_line(e)
    with pytest.raises(tfgen.TfgenError) as e:
        tfgen.check_certificate(os.path.join(work, "none.certificate.json"))
    assert e.value.exit_code == 2 and "cannot read" in one_line(e)
