"""Saturation functions of the nested-saturation controllers (Sections 3.3.1, 3.4 and 5.2).

Both functions act componentwise on numpy arrays, with per-component linear-region bounds ``L`` and output
bounds ``M`` (broadcast against ``x``), and satisfy the properties listed under (3.6) and (5.3): continuous and
nondecreasing, ``x sigma(x) > 0`` for ``x != 0``, ``sigma(x) = x`` for ``|x| <= L``, ``|sigma(x)| <= M``.

* :func:`hard_saturation` clips at ``M``; it is linear up to ``M``, so any ``L <= M`` is a valid linear bound.
* :func:`smooth_saturation` is (3.18):
  ``sigma(x) = sign(x) (L + (beta - beta e^{-2(|x|-L)}) / (1 + (2 beta - 1) e^{-2(|x|-L)}))`` for ``|x| > L``,
  ``beta = M - L``.

The printed (3.18) was checked rather than trusted, and it is right as printed. With ``d = |x| - L`` and
``e = exp(-2d)`` the tail is ``f(d) = beta (1 - e) / (1 + (2 beta - 1) e)``:

* ``f(0) = 0``, so sigma is continuous at ``|x| = L``;
* ``f'(d) = 4 beta^2 e / (1 + (2 beta - 1) e)^2 > 0`` (the denominator is at least ``min(1, 2 beta) > 0``),
  so sigma is strictly increasing outside the linear region, and ``f'(0) = 1``: sigma is C1 at ``|x| = L``;
* ``f(d) -> beta`` as ``d -> inf`` and ``f(d) < beta`` for every finite ``d``, so ``|sigma| < M`` and
  ``sigma -> M``;
* it is not C2: the second derivative jumps from 0 to ``2 (beta - 1) / beta`` at ``|x| = L`` (the ``2`` in the
  exponent is not scaled with ``beta``), harmless for the Lyapunov arguments, which need continuity only.

``L == M`` (``beta = 0``) makes the smooth function the hard one, which is how a component with no smooth
transition is written.
"""
from __future__ import annotations

import math
import sys

import numpy as np

KINDS = ("smooth", "hard")
#: the largest M - L for which 2 (M - L)^2 in (3.18), and its denominator, stay finite
MAX_LEVEL_GAP = math.sqrt(sys.float_info.max) / 4


def check_levels(L, M, *, smooth: bool) -> tuple[np.ndarray, np.ndarray]:
    """Validated float arrays ``(L, M)``; ``0 < L <= M`` (the smooth form needs ``L < M`` or ``L == M``)."""
    L = np.asarray(L, dtype=float)
    M = np.asarray(M, dtype=float)
    if not np.all(np.isfinite(L)) or not np.all(np.isfinite(M)):
        raise ValueError(f"saturation levels must be finite, got L = {L}, M = {M}")
    if np.any(L <= 0.0):
        raise ValueError(f"saturation linear bounds L must be positive, got L = {L}")
    if np.any(L > M):
        raise ValueError(f"saturation needs L <= M componentwise, got L = {L}, M = {M}"
                         + ("" if not smooth else " (L == M means a hard corner)"))
    # (3.18) squares the gap: compared against the largest gap whose 2 beta^2 is a double, so that an overflow
    # cannot turn the saturation into nan (checked for both kinds: the kind is tunable in flight)
    if np.any(M - L > MAX_LEVEL_GAP):
        raise ValueError(f"saturation levels too far apart: M - L = {float(np.max(M - L)):g} exceeds "
                         f"{MAX_LEVEL_GAP:.3g}, beyond which (3.18) overflows doubles")
    return L, M


def hard_saturation(x, M) -> np.ndarray:
    """sign(x) min(|x|, M), componentwise."""
    M = np.asarray(M, dtype=float)
    return np.clip(np.asarray(x, dtype=float), -M, M)


def smooth_saturation(x, L, M) -> np.ndarray:
    """(3.18), componentwise; linear on ``|x| <= L``, tends to ``M``; C1 (see the module docstring)."""
    x = np.asarray(x, dtype=float)
    L = np.asarray(L, dtype=float)
    beta = np.asarray(M, dtype=float) - L
    ax = np.abs(x)
    # d >= 0 on the branch where it is used, so the exponential never overflows
    # math.exp per element: numpy's exp on arrays takes a SIMD path chosen for the CPU (other last bits)
    d = -2.0 * np.maximum(ax - L, 0.0)
    e = np.fromiter(map(math.exp, d.ravel().tolist()), float, d.size).reshape(d.shape)
    # (3.18) rearranged: L + beta (1 - e) / D = M - 2 beta^2 e / D, D = 1 + (2 beta - 1) e; subtracting a small
    # decreasing term from M keeps the rounded result nondecreasing, which L + tail does not (1-ulp dips)
    denom = np.where(beta > 0.0, 1.0 + (2.0 * beta - 1.0) * e, 1.0)  # beta = 0 (hard corner): gap is 0
    gap = 2.0 * beta * beta * e / denom
    return np.where(ax <= L, x, np.sign(x) * (L + beta - gap))


def smooth_saturation_float(x: float, L: float, beta: float) -> float:
    """(3.18) on one float, ``beta = M - L``: the same operations as :func:`smooth_saturation`, in that order."""
    ax = abs(x)
    if ax <= L:
        return x
    e = math.exp(-2.0 * (ax - L))
    gap = 2.0 * beta * beta * e / (1.0 + (2.0 * beta - 1.0) * e) if beta > 0.0 else 0.0
    return math.copysign(L + beta - gap, x)


class Saturation:
    """Sigma_i of (3.6): componentwise saturation with per-component levels ``L``, ``M``.

    ``kind`` is ``"smooth"`` (3.18) or ``"hard"`` (clip at ``M``; ``L`` is then only the linear bound used by
    the design conditions of Remark 3.2).
    """

    def __init__(self, L, M, kind: str = "smooth"):
        if kind not in KINDS:
            raise ValueError(f"unknown saturation {kind!r}: allowed values are {', '.join(KINDS)}")
        self.kind = kind
        self.L, self.M = check_levels(L, M, smooth=kind == "smooth")
        # per-component levels as floats for apply3, the per-step path (numpy on three elements costs ~20 us)
        if self.L.shape == (3,) and self.M.shape == (3,):
            self._levels = [(float(li), float(mi), float(mi - li)) for li, mi in zip(self.L, self.M)]
        else:
            self._levels = None

    def __call__(self, x) -> np.ndarray:
        if self.kind == "hard":
            return hard_saturation(x, self.M)
        return smooth_saturation(x, self.L, self.M)

    def apply3(self, x0: float, x1: float, x2: float) -> tuple[float, float, float]:
        """Sigma on three floats (levels per component; needs 3-element L and M): equal to ``self([x0, x1, x2])``."""
        (l0, m0, b0), (l1, m1, b1), (l2, m2, b2) = self._levels
        if self.kind == "hard":
            return min(max(x0, -m0), m0), min(max(x1, -m1), m1), min(max(x2, -m2), m2)
        sat = smooth_saturation_float
        return sat(x0, l0, b0), sat(x1, l1, b1), sat(x2, l2, b2)

    def __repr__(self) -> str:
        return f"Saturation(L={self.L.tolist()}, M={self.M.tolist()}, kind={self.kind!r})"
