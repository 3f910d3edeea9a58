"""Matrix exponential and zero-order-hold discretisation in numpy alone (FMUs bundle no scipy).

Products and the solve go through portable_linalg, so the discretised models have the same bits on every machine.
"""
from __future__ import annotations

import numpy as np

from .portable_linalg import matmul, norm1, solve

# Pade(13) coefficients of Higham (2005), "The scaling and squaring method for the matrix exponential revisited".
_B13 = (64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
        129060195264000.0, 10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0,
        40840800.0, 960960.0, 16380.0, 182.0, 1.0)
_THETA13 = 5.371920351148152


def expm(a: np.ndarray) -> np.ndarray:
    """exp(a) by scaling and squaring with a degree-13 Pade approximant (accurate to double precision)."""
    a = np.asarray(a, dtype=float)
    n = a.shape[0]
    if n == 0:
        return a.copy()
    norm = norm1(a)
    if not np.isfinite(norm):
        raise ValueError("the matrix exponential needs a finite matrix")
    s = 0  # the least s with norm / 2^s <= theta_13, counted exactly (no log2 rounding at powers of two)
    while norm / 2.0 ** s > _THETA13:
        s += 1
    a = a / (2.0 ** s)
    b = _B13
    ident = np.eye(n)
    a2 = matmul(a, a)
    a4 = matmul(a2, a2)
    a6 = matmul(a4, a2)
    u = matmul(a, matmul(a6, b[13] * a6 + b[11] * a4 + b[9] * a2) + b[7] * a6 + b[5] * a4 + b[3] * a2 + b[1] * ident)
    v = matmul(a6, b[12] * a6 + b[10] * a4 + b[8] * a2) + b[6] * a6 + b[4] * a4 + b[2] * a2 + b[0] * ident
    r = solve(v - u, v + u)
    for _ in range(s):
        r = matmul(r, r)
    return r


def zoh_discretize(a: np.ndarray, b: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact discretisation of x' = A x + B u over a step h with u held constant.

    Returns (Phi, Gamma) with x(t+h) = Phi x(t) + Gamma u(t), from exp([[A, B], [0, 0]] h) (Van Loan's trick),
    so the result is exact for any A, singular or not.
    """
    n, m = b.shape
    block = np.zeros((n + m, n + m))
    block[:n, :n] = a * h
    block[:n, n:] = b * h
    e = expm(block)
    return e[:n, :n], e[:n, n:]
