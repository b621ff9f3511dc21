"""The two examples of examples/python/ run as a user runs them, their numbers checked."""
import os
import re
import subprocess
import sys

from conftest import SOURCE


def run_example(script, *args):
    p = subprocess.run([sys.executable, os.path.join(SOURCE, "examples/python", script)] + list(args),
                       capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def test_ch5_closed_loop_agrees_with_tfsim(work):
    rc, out, err = run_example("ch5_closed_loop.py", "--out", os.path.join(work, "ch5"))
    assert rc == 0, out + err
    m = re.search(r"(\d+) samples over \[0, 4\] s: max \|y - y_tfsim\| = (\S+) at", out)
    assert m, out
    assert int(m.group(1)) == 401 and float(m.group(2)) <= 1e-8


def test_ch5_closed_loop_fails_beyond_its_tolerance(work):
    # The comparison can fail: with a tolerance below the integrators' error it exits 1.
    rc, out, err = run_example("ch5_closed_loop.py", "--out", os.path.join(work, "ch5_tight"), "--tol", "1e-16")
    assert rc == 1, out + err


def test_basin_agrees_with_tfsim(generated, work):
    rc, out, err = run_example("basin_ex6_4.py", "--out", os.path.join(work, "basin"), "--samples", "2000",
                               "--controller", generated["sos"]["header"])
    assert rc == 0, out + err
    ref = re.search(r"tfsim state --basin: 2000 samples: converged (\d+), diverged (\d+), slow (\d+)", out)
    mine = re.search(r"NumPy RK4 \(dt 0.01\): +2000 samples: converged (\d+), diverged (\d+), slow (\d+)", out)
    differ = re.search(r"outcomes differ: (\d+) of 2000", out)
    same_t = re.search(r"the same sample time for (\d+) of (\d+) samples", out)
    assert ref and mine and differ and same_t, out
    assert int(differ.group(1)) <= 10 and int(same_t.group(2)) - int(same_t.group(1)) <= 10, out
    for a, b in zip(ref.groups(), mine.groups()):
        assert abs(int(a) - int(b)) <= 10, out
