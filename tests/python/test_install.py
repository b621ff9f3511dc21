"""The package after cmake --install into a temporary prefix: importable from
the prefix's dist-packages alone, finding the prefix's tfgen beside it."""
import os
import subprocess
import sys

import pytest

SCRIPT = r"""
import os, sys, numpy as np, tfgen
assert tfgen.__file__.startswith(sys.argv[1]), tfgen.__file__
assert tfgen.executable() == os.path.join(sys.argv[1], "bin", "tfgen"), tfgen.executable()
assert tfgen.executable("tfsim") == os.path.join(sys.argv[1], "bin", "tfsim")
g = tfgen.generate("sos", sys.argv[2], out=sys.argv[3])
c = tfgen.load(g["header"])
print(c.name, c.eval(np.array([[1.0, 2.0]]))[0, 0], tfgen.check_certificate(g["certificate"]).verdict)
"""


def test_installed_package(work):
    build = os.environ.get("TFGEN_BUILD_DIR")
    if not build:
        pytest.skip("TFGEN_BUILD_DIR not set (CTest sets it)")
    prefix = os.path.join(work, "prefix")
    p = subprocess.run([os.environ.get("TFGEN_CMAKE", "cmake"), "--install", build, "--prefix", prefix], capture_output=True, text=True)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    ver = "%d.%d" % sys.version_info[:2]
    site = os.path.join(prefix, "lib", "python" + ver, "dist-packages")
    assert os.path.isfile(os.path.join(site, "tfgen", "libtfgen_python.so"))
    env = dict(os.environ, PYTHONPATH=site)
    for var in ("TFGEN_EXE", "TFSIM_EXE"):
        env.pop(var, None)
    problem = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "convex", "ex6_4.json")
    p = subprocess.run([sys.executable, "-c", SCRIPT, prefix, problem, os.path.join(work, "installed_ex6_4")],
                       env=env, cwd=work, capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    name, u, verdict = p.stdout.split()
    assert name == "ex6_4" and float(u) != 0 and verdict == "certified"
