"""Shared fixtures of the Python package's tests (CTest python, docs/python.md).

TFGEN_PY_WORK: the work directory (CTest: build/tests/python_work); the
compile cache is $TFGEN_CACHE_DIR, else WORK/cache (kept between runs).
"""
import os
import shutil
import tempfile

import pytest

import tfgen

SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))

# kind → (generate's arguments, the controller's name): one controller of every kind.
CASES = {
    "tf": (dict(n=3, rho=3, known={"a0": 0}, jacobian=True, name="py_tf"), "py_tf"),
    "robust": (dict(n=4, rho=2, jacobian=True, name="py_robust"), "py_robust"),
    "lmi": (dict(problem=os.path.join(SOURCE, "examples/convex/pendulum.json"), decay=1, jacobian=True), "pendulum"),
    "sos": (dict(problem=os.path.join(SOURCE, "examples/convex/ex6_4.json"), jacobian=True), "ex6_4"),
    "strict": (dict(problem=os.path.join(SOURCE, "examples/strict/kkk_x1sq.json"), jacobian=True), "kkk_x1sq"),
    "roa": (dict(problem=os.path.join(SOURCE, "examples/roa/vdp.json")), "vdp"),
}


@pytest.fixture(scope="session")
def work():
    w = os.environ.get("TFGEN_PY_WORK") or tempfile.mkdtemp(prefix="tfgen-py-")
    os.makedirs(w, exist_ok=True)
    for entry in os.listdir(w):
        if entry != "cache":
            p = os.path.join(w, entry)
            shutil.rmtree(p) if os.path.isdir(p) else os.remove(p)
    os.environ.setdefault("TFGEN_CACHE_DIR", os.path.join(w, "cache"))
    return w


@pytest.fixture(scope="session")
def generated(work):
    """kind → generate()'s result, every kind generated once."""
    out = {}
    for kind, (args, _) in CASES.items():
        args = dict(args)
        out[kind] = tfgen.generate(kind, out=os.path.join(work, kind), **args)
    return out


@pytest.fixture(scope="session")
def loaded(generated):
    return {kind: tfgen.load(g["header"]) for kind, g in generated.items()}
