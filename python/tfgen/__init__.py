"""tfgen from Python (docs/python.md).

    import tfgen
    g = tfgen.generate("tf", n=3, rho=3, known={"a0": 0}, jacobian=True, out="build/ctl")
    c = tfgen.load(g["header"])          # compiled through the compile cache
    u = c.eval(x, par)                   # x (N, N_IN), par (N_PAR,) or (N, N_PAR) → (N, N_OUT)
    J = c.jacobian(x, par)               # (N, N_OUT, N_IN)
    tfgen.check_certificate("build/ex6_4/ex6_4.certificate.json").verdict   # 'certified'
"""
from ._run import KINDS, TfgenError, Verdict, check_certificate, executable, generate
from .controller import Controller, load

__all__ = ["KINDS", "Controller", "TfgenError", "Verdict", "check_certificate", "executable", "generate", "load"]
