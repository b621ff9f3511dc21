"""The independent side of tests/lmi_designs.sh: a design's exact K read from
its manifest, the thesis's pendulum (Example 6.1) linearised at 0 by hand (not
by tfgen), and the closed loop's H2 norm (the controllability Gramian) and
H-infinity norm (bisection on the Hamiltonian's imaginary-axis eigenvalues)."""
import json
from fractions import Fraction

import numpy as np
from scipy.linalg import solve_continuous_lyapunov

_d = 7 / 100 - 1 / 400  # the pendulum's mass-matrix determinant


def K_of(manifest):
    """K of a tfgen lmi manifest, from its exact rationals."""
    rows = json.load(open(manifest))["controller"]["K_exact"]
    return np.array([[float(Fraction(v)) for v in row] for row in rows])


def pendulum_AB(a=1.0, b=1.0):
    """A, B of Example 6.1 at 0; a scales the gravity term, b the input (the box of pendulum_box.json)."""
    A = np.array([[0, 1, 0, 0], [0, 0, -981 / 40000 / _d, 0], [0, 0, 0, 1], [0, 0, a * 20601 / 20000 / _d, 0]])
    return A, np.array([[0], [b / 30 / _d], [0], [-b / 20 / _d]])


def h2_norm(Acl, Bw, Cz):
    return np.sqrt(np.trace(Cz @ solve_continuous_lyapunov(Acl, -Bw @ Bw.T) @ Cz.T))


def hinf_below(Acl, Bw, Cz, g):
    """||T_zw||_inf < g iff the Hamiltonian of the closed loop (D_zw = 0) has no imaginary-axis eigenvalue."""
    e = np.linalg.eigvals(np.block([[Acl, Bw @ Bw.T / g**2], [-Cz.T @ Cz, -Acl.T]]))
    return bool(min(abs(e.real)) > 1e-9 * max(1, abs(e).max()))


def hinf_norm(Acl, Bw, Cz, lo=0.0, hi=1.0):
    """The H-infinity norm from above, by bisection from [lo, hi] (hi doubled until above the norm)."""
    while not hinf_below(Acl, Bw, Cz, hi):
        hi *= 2
    for _ in range(100):
        mid = (lo + hi) / 2
        lo, hi = (lo, mid) if hinf_below(Acl, Bw, Cz, mid) else (mid, hi)
    return hi
