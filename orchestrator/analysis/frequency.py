"""Exact delay margins of linear delayed loops by the crossing-frequency method (thesis Section 4.2.2, Theorem 4.4).

A retarded delay system is asymptotically stable iff every root of its characteristic equation has a negative
real part (Theorem 4.4). The roots move continuously with the delay D; starting from a system stable at D = 0,
stability is lost at the smallest D > 0 at which a root reaches the imaginary axis, s = j omega. The *delay
margin* is that D (infinite when no root ever reaches the axis: delay-independent stability; 0 when the system is
not stable at D = 0).

Two descriptions are handled.

**Quasi-polynomial** p(s) = P(s) + Q(s) e^{-Ds}, deg P > deg Q (:func:`quasi_polynomial_margin`; a scalar loop
L(s) = N(s)/M(s) under unity negative feedback, 1 + L(s) e^{-Ds} = 0, is P = M, Q = N:
:func:`transfer_function_margin`). At a crossing |e^{-j omega D}| = 1, so

    W(omega) = |P(j omega)|^2 - |Q(j omega)|^2 = 0          (magnitude equation, a real polynomial in omega)
    omega D = arg(-Q(j omega) / P(j omega))  (mod 2 pi)     (phase equation)

Every positive real root omega_c of W gives the crossing delays D_c + 2 pi k / omega_c, k = 0, 1, ...; the root
crosses from left to right when W'(omega_c) > 0 (Section 4.2.2). Roots of W are found with numpy.roots and
polished by Newton steps on W.

**State space** x' = A x + A_d x(t - D) (:func:`state_space_margin`): the characteristic function is
det(sI - A - A_d e^{-sD}), a polynomial in e^{-sD} of degree rank(A_d), so the two-equation form above does not
apply unless rank(A_d) = 1. s = j omega is a root for some D iff z = e^{-j omega D} (|z| = 1) solves
det(j omega I - A - z A_d) = 0, i.e. iff the pencil (j omega I - A, A_d) has a generalized eigenvalue on the unit
circle. Two methods:

* ``method="pencil"`` (Chen, Gu and Nett 1995): j omega in sigma(A + z A_d) and, A being real and z^{-1} = conj(z),
  -j omega in sigma(A + z^{-1} A_d); hence the Kronecker sum (A + z A_d) (+) (A + z^{-1} A_d) is singular and,
  multiplied by z, the quadratic eigenvalue problem

      [z^2 (A_d (x) I) + z (A (x) I + I (x) A) + (I (x) A_d)] v = 0

  (size n^2, linearised to a 2 n^2 generalized eigenproblem) has every crossing z among its unit-modulus
  eigenvalues. For each such z the purely imaginary eigenvalues j omega of A + z A_d are the crossings (others are
  discarded), and D = (-arg z mod 2 pi) / omega. Each crossing is polished by Newton steps on
  det(j omega I - A - A_d e^{-j omega D}) = 0 in the two real unknowns (omega, D).
* ``method="sweep"``: on a fine grid of omega in (0, ||A|| + ||A_d||] (a crossing has |omega| <= ||A + z A_d||), the
  sign changes of prod_i (|z_i(omega)| - 1)/(|z_i(omega)| + 1) over the finite eigenvalues z_i of the pencil
  (j omega I - A, A_d) are bracketed and refined by Brent's method. Robust to the repeated eigenvalues of
  decoupled axes; it misses only tangential touches |z| = 1 that do not cross (non-generic).

Both also check stability at D = 0 (eigenvalues of A + A_d). :func:`rightmost_root` is an independent check:
the rightmost characteristic root at a given D from a Chebyshev collocation of the infinitesimal generator
(Breda, Maset, Vermiglio), used by the tests on both sides of each margin.

Helpers for the systems of the thesis: :func:`scalar_delay_margin` (x' = a x + b x(t - D), (4.2)/(4.3);
(4.3) has margin 2 pi / (3 sqrt 3) = 1.2092 s), :func:`npsi_linear_loop` / :func:`npsi_linear_loop_margin` (the
outer loop (4.42) in N^psi with u = K x(t - D), Figure 4.4, for a constant yaw rate psi_dot), and
:func:`constant_chi_margins` (the margin of x' = (lambda A1 + chi A0) x + A_d x(t - D) for a set of constant chi,
the LTI members of the families the LMIs of Section 4.3 are derived for).
"""
from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field

import numpy as np
import scipy.linalg
import scipy.optimize

from orchestrator.errors import UserError

TWO_PI = 2.0 * math.pi
_I3, _Z3 = np.eye(3), np.zeros((3, 3))
A0_BAR = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])  # sk(n3), Section 4.4.1


@dataclass
class Crossing:
    omega: float            # crossing frequency [rad/s]
    delay: float            # smallest D > 0 with a root at s = j omega [s]
    period: float           # further crossings at delay + k * period, period = 2 pi / omega
    direction: str          # "destabilizing" (root crosses left to right) or "stabilizing" or "unknown"


@dataclass
class MarginResult:
    """Delay margin of a linear delayed system. ``margin`` is inf for delay-independent stability and 0 when the
    system is not stable at D = 0; ``omega`` is the crossing frequency at the margin (None if no crossing)."""

    margin: float
    omega: float | None
    stable_at_zero: bool
    method: str
    crossings: list[Crossing] = field(default_factory=list)
    rightmost_at_zero: float = float("nan")   # largest real part of the roots at D = 0

    def to_dict(self) -> dict:
        d = asdict(self)
        d["margin"] = _json_float(self.margin)
        return d

    def to_json(self, indent: int | None = 2) -> str:
        return json.dumps(self.to_dict(), indent=indent)


def _json_float(x: float):
    return x if math.isfinite(x) else ("inf" if x > 0 else "-inf" if x < 0 else "nan")


# ------------------------------------------------------------------------------------------ quasi-polynomial
def quasi_polynomial_margin(P, Q, *, tol: float = 1e-9) -> MarginResult:
    """Margin of p(s) = P(s) + Q(s) e^{-Ds}; P, Q coefficient lists in descending powers (numpy convention,
    [1, 1] is s + 1), deg P > deg Q (retarded). Section 4.2.2."""
    P = np.trim_zeros(np.atleast_1d(np.asarray(P, dtype=float)), "f")
    Q = np.trim_zeros(np.atleast_1d(np.asarray(Q, dtype=float)), "f")
    if P.size == 0:
        raise UserError("quasi-polynomial: P(s) is zero")
    if Q.size == 0:
        Q = np.zeros(1)
    if Q.size >= P.size:
        raise UserError(f"quasi-polynomial: deg Q = {Q.size - 1} must be below deg P = {P.size - 1} (a retarded "
                        f"system; deg Q >= deg P is of neutral type, which the thesis leaves out)")
    roots0 = np.roots(np.polyadd(P, Q))
    rightmost = float(np.max(roots0.real)) if roots0.size else -math.inf
    stable0 = bool(rightmost < 0.0)
    W = _magnitude_polynomial(P, Q)
    dW = np.polyder(W)
    crossings: list[Crossing] = []
    if np.any(W):
        scale = max(1.0, float(np.max(np.abs(np.roots(W))))) if W.size > 1 else 1.0
        for r in np.roots(W) if W.size > 1 else []:
            if abs(r.imag) > 1e-6 * scale or r.real <= 1e-12 * scale:
                continue
            w = _newton_poly(W, dW, float(r.real))
            Pj, Qj = np.polyval(P, 1j * w), np.polyval(Q, 1j * w)
            if abs(Pj) < tol * max(1.0, np.max(np.abs(P))):
                continue  # common root of P and Q on the axis: excluded by P(j omega) != 0 (Section 4.2.2)
            phase = np.angle(-Qj / Pj) % TWO_PI
            slope = float(np.polyval(dW, w))
            direction = "destabilizing" if slope > 0 else "stabilizing" if slope < 0 else "unknown"
            crossings.append(Crossing(omega=w, delay=float(_first_positive(phase / w, TWO_PI / w)), period=TWO_PI / w,
                                      direction=direction))
    crossings = _dedupe(crossings)
    return _finish(stable0, crossings, "quasi-polynomial", rightmost)


def transfer_function_margin(num, den) -> MarginResult:
    """Margin of the unity negative feedback loop of L(s) e^{-Ds}, L = num/den (descending powers): the
    characteristic quasi-polynomial is den(s) + num(s) e^{-Ds}."""
    return quasi_polynomial_margin(den, num)


def _magnitude_polynomial(P: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """W(omega) = |P(j omega)|^2 - |Q(j omega)|^2 as a real polynomial in omega (descending powers)."""
    def on_axis(c):  # coefficients of c(j omega) in omega
        deg = c.size - 1
        return np.array([c[i] * (1j) ** (deg - i) for i in range(c.size)])
    Pw, Qw = on_axis(P), on_axis(Q)
    W = np.polysub(np.polymul(Pw, np.conj(Pw)), np.polymul(Qw, np.conj(Qw)))
    W = np.real_if_close(W, tol=1e6).real
    return np.trim_zeros(W, "f") if np.any(W) else np.zeros(1)


def _newton_poly(W, dW, x: float, steps: int = 8) -> float:
    for _ in range(steps):
        d = np.polyval(dW, x)
        if d == 0:
            break
        step = np.polyval(W, x) / d
        x -= step
        if abs(step) <= 1e-16 * max(1.0, abs(x)):
            break
    return float(x)


def _first_positive(d: float, period: float) -> float:
    """The smallest positive member of d + k period (a phase of exactly 0 means D = period)."""
    d = d % period
    return d if d > 1e-14 * period else period


# ------------------------------------------------------------------------------------------ state space
def state_space_margin(A, Ad, *, method: str = "pencil", unit_tol: float = 1e-6) -> MarginResult:
    """Margin of x' = A x + A_d x(t - D) (module text: ``pencil`` or ``sweep``)."""
    A, Ad = _square_pair(A, Ad)
    ev0 = np.linalg.eigvals(A + Ad)
    rightmost = float(np.max(ev0.real))
    stable0 = bool(rightmost < 0.0)
    if method == "pencil":
        crossings = _pencil_crossings(A, Ad, unit_tol)
    elif method == "sweep":
        crossings = _sweep_crossings(A, Ad)
    else:
        raise UserError(f"margin method {method!r}: use 'pencil' or 'sweep'")
    return _finish(stable0, _dedupe(crossings), f"state-space {method}", rightmost)


def _square_pair(A, Ad) -> tuple[np.ndarray, np.ndarray]:
    A = np.atleast_2d(np.asarray(A, dtype=float))
    Ad = np.atleast_2d(np.asarray(Ad, dtype=float))
    if A.ndim != 2 or A.shape[0] != A.shape[1] or Ad.shape != A.shape:
        raise UserError(f"state-space margin: A and A_d must be square and of the same size, got {A.shape} and "
                        f"{Ad.shape}")
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(Ad))):
        raise UserError("state-space margin: A and A_d must be finite")
    return A, Ad


def _pencil_crossings(A: np.ndarray, Ad: np.ndarray, unit_tol: float) -> list[Crossing]:
    n = A.shape[0]
    I = np.eye(n)
    M2, M1, M0 = np.kron(Ad, I), np.kron(A, I) + np.kron(I, A), np.kron(I, Ad)
    N = n * n
    # companion linearisation of z^2 M2 + z M1 + M0: [0 I; -M0 -M1] w = z [I 0; 0 M2] w
    left = np.block([[np.zeros((N, N)), np.eye(N)], [-M0, -M1]])
    right = np.block([[np.eye(N), np.zeros((N, N))], [np.zeros((N, N)), M2]])
    with np.errstate(all="ignore"):
        zs = scipy.linalg.eigvals(left, right)
    zs = zs[np.isfinite(zs)]
    zs = zs[np.abs(np.abs(zs) - 1.0) < max(unit_tol, 1e-3)]
    scale = np.linalg.norm(A, 2) + np.linalg.norm(Ad, 2)
    crossings = []
    for z in zs:
        z = z / abs(z)
        for mu in np.linalg.eigvals(A + z * Ad):
            if abs(mu.real) > 1e-4 * max(scale, 1.0) or mu.imag <= 1e-9 * max(scale, 1.0):
                continue
            w, d = _polish(A, Ad, float(mu.imag), _first_positive((-np.angle(z)) / mu.imag, TWO_PI / mu.imag))
            if w is None:
                continue
            crossings.append(Crossing(omega=w, delay=_first_positive(d, TWO_PI / w), period=TWO_PI / w,
                                      direction=_direction(A, Ad, w, d)))
    return crossings


def _sweep_crossings(A: np.ndarray, Ad: np.ndarray, points: int = 4000) -> list[Crossing]:
    n = A.shape[0]
    top = 1.01 * (np.linalg.norm(A, 2) + np.linalg.norm(Ad, 2)) + 1e-9
    grid = np.geomspace(top * 1e-6, top, points)

    def h(w: float) -> float:
        with np.errstate(all="ignore"):
            z = scipy.linalg.eigvals(1j * w * np.eye(n) - A, Ad)
        z = np.abs(z[np.isfinite(z)])
        z = z[z < 1e12]
        return float(np.prod((z - 1.0) / (z + 1.0))) if z.size else 1.0

    values = np.array([h(w) for w in grid])
    crossings = []
    for k in np.nonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)[0]:
        try:  # a bracket; the Newton polish below finishes (repeated axes make h flat near its roots)
            w = scipy.optimize.brentq(h, grid[k], grid[k + 1], xtol=1e-13, rtol=1e-12, maxiter=200)
        except RuntimeError:
            w = 0.5 * (grid[k] + grid[k + 1])
        with np.errstate(all="ignore"):
            zs = scipy.linalg.eigvals(1j * w * np.eye(n) - A, Ad)
        zs = zs[np.isfinite(zs)]
        for z in zs[np.abs(np.abs(zs) - 1.0) < 1e-4]:
            d0 = _first_positive(-np.angle(z) / w, TWO_PI / w)
            wp, dp = _polish(A, Ad, w, d0)
            if wp is None:
                continue
            crossings.append(Crossing(omega=wp, delay=_first_positive(dp, TWO_PI / wp), period=TWO_PI / wp,
                                      direction=_direction(A, Ad, wp, dp)))
    return crossings


def _char_eig(A, Ad, w, d) -> complex:
    """The eigenvalue of A + A_d e^{-j w d} closest to j w, minus j w (zero at a crossing)."""
    mus = np.linalg.eigvals(A + Ad * np.exp(-1j * w * d))
    mu = mus[np.argmin(np.abs(mus - 1j * w))]
    return complex(mu - 1j * w)


def _polish(A, Ad, w: float, d: float, steps: int = 12):
    """Newton in (omega, D) on mu(omega, D) = j omega (finite-difference Jacobian); (None, None) if it drifts."""
    w0 = w
    for _ in range(steps):
        f = _char_eig(A, Ad, w, d)
        if abs(f) < 1e-14 * max(1.0, w):
            break
        hw, hd = 1e-7 * max(1.0, w), 1e-7 * max(1.0, d)
        fw = (_char_eig(A, Ad, w + hw, d) - f) / hw
        fd = (_char_eig(A, Ad, w, d + hd) - f) / hd
        J = np.array([[fw.real, fd.real], [fw.imag, fd.imag]])
        try:
            dw, dd = np.linalg.solve(J, [-f.real, -f.imag])
        except np.linalg.LinAlgError:
            break
        w, d = w + dw, d + dd
    if not (w > 0 and abs(w - w0) < 1e-3 * max(1.0, w0)) or abs(_char_eig(A, Ad, w, d)) > 1e-8 * max(1.0, w):
        return None, None
    return float(w), float(d)


def _direction(A, Ad, w: float, d: float) -> str:
    """Sign of Re(ds/dD) at the crossing s = j omega: on the branch F(s, D) = mu(s, D) - s = 0, with mu the
    eigenvalue of A + A_d e^{-sD} at s, ds/dD = -F_D / F_s (derivatives by finite differences; mu is analytic
    in s and D near a simple eigenvalue)."""
    s = 1j * w

    def mu(s_, d_):
        mus = np.linalg.eigvals(A + Ad * np.exp(-s_ * d_))
        return mus[np.argmin(np.abs(mus - s))]

    h = 1e-6 * max(1.0, w)
    m0 = mu(s, d)
    F_s = (mu(s + h, d) - mu(s - h, d)) / (2 * h) - 1.0
    hd = 1e-6 * max(1.0, d)
    F_D = (mu(s, d + hd) - mu(s, d - hd)) / (2 * hd)
    if abs(F_s) < 1e-12 or not np.isfinite(m0):
        return "unknown"
    rate = (-F_D / F_s).real
    if abs(rate) < 1e-9:
        return "unknown"
    return "destabilizing" if rate > 0 else "stabilizing"


# ------------------------------------------------------------------------------------------ shared
def _dedupe(crossings: list[Crossing]) -> list[Crossing]:
    out: list[Crossing] = []
    for c in sorted(crossings, key=lambda c: (c.delay, c.omega)):
        if not any(abs(c.omega - o.omega) < 1e-7 * max(1.0, o.omega) and abs(c.delay - o.delay) < 1e-7 * max(
                1.0, o.delay) for o in out):
            out.append(c)
    return out


def _finish(stable0: bool, crossings: list[Crossing], method: str, rightmost: float) -> MarginResult:
    if not stable0:
        return MarginResult(0.0, None, False, method, crossings, rightmost)
    if not crossings:
        return MarginResult(math.inf, None, True, method, crossings, rightmost)
    first = min(crossings, key=lambda c: c.delay)
    return MarginResult(first.delay, first.omega, True, method, crossings, rightmost)


def rightmost_root(A, Ad, D: float, N: int = 24) -> complex:
    """Rightmost characteristic root of x' = A x + A_d x(t - D) at delay D, by Chebyshev collocation of the
    infinitesimal generator on [-D, 0] with N + 1 nodes (Breda-Maset-Vermiglio); accurate to many digits for the
    rightmost roots of small systems. An independent check of the crossing methods."""
    A, Ad = _square_pair(A, Ad)
    n = A.shape[0]
    if D <= 0:
        ev = np.linalg.eigvals(A + Ad)
        return complex(ev[np.argmax(ev.real)])
    x = np.cos(np.pi * np.arange(N + 1) / N)          # Chebyshev points on [-1, 1], x_0 = 1
    c = np.hstack([2.0, np.ones(N - 1), 2.0]) * (-1.0) ** np.arange(N + 1)
    X = np.tile(x, (N + 1, 1)).T
    dX = X - X.T
    Dm = np.outer(c, 1.0 / c) / (dX + np.eye(N + 1))
    Dm -= np.diag(Dm.sum(axis=1))
    Dm *= 2.0 / D                                      # theta = D (x - 1) / 2 maps [-1, 1] to [-D, 0]
    G = np.kron(Dm, np.eye(n))
    G[:n, :] = 0.0
    G[:n, :n] = A                                      # theta = 0: x'(t) = A x(t) + A_d x(t - D)
    G[:n, -n:] = Ad                                    # theta = -D is the last node
    ev = np.linalg.eigvals(G)
    return complex(ev[np.argmax(ev.real)])


# ------------------------------------------------------------------------------------------ thesis systems
def scalar_delay_margin(a: float = -1.0, b: float = -2.0) -> MarginResult:
    """x' = a x(t) + b x(t - D): (4.2) is a = -1, (4.3) is a = -1, b = -2 (margin 2 pi / (3 sqrt 3))."""
    return quasi_polynomial_margin([1.0, -float(a)], [-float(b)])


def npsi_blocks() -> tuple[np.ndarray, np.ndarray]:
    """(A0, A1) of the N^psi outer loop (4.42)/(4.43): A0 = -diag(A0bar, A0bar), A1 = [0 I; 0 0]."""
    return -np.block([[A0_BAR, _Z3], [_Z3, A0_BAR]]), np.block([[_Z3, _I3], [_Z3, _Z3]])


def npsi_linear_loop(K, psi_dot: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(A, A_d) of the outer loop (4.42) in x = [p^psi; v^psi] with u = K x(t - D) (both p and v delayed, the
    Vicon measurement delay), at a constant yaw rate psi_dot: A = psi_dot A0 + A1, A_d = B K, B = [0; I].
    K is 3 x 6 or a pair (k_p, k_v) for u = -k_p p - k_v v (Figure 4.4: K = -[2I, 3I] is (2, 3))."""
    K = np.asarray(K, dtype=float)
    if K.shape == (2,):
        K = np.hstack([-K[0] * _I3, -K[1] * _I3])
    if K.shape != (3, 6):
        raise UserError(f"N^psi loop: K must be 3 x 6 or (k_p, k_v), got shape {K.shape}")
    A0, A1 = npsi_blocks()
    B = np.vstack([_Z3, _I3])
    return psi_dot * A0 + A1, B @ K


def npsi_linear_loop_margin(K, psi_dot: float = 0.0, method: str = "pencil") -> MarginResult:
    """Delay margin of :func:`npsi_linear_loop` (u = -2p - 3v: 0.442 s at psi_dot = 0)."""
    return state_space_margin(*npsi_linear_loop(K, psi_dot), method=method)


def constant_chi_margins(A0, A1, lam: float, Ad, eps: float, points: int = 3, method: str = "pencil"
                         ) -> dict[float, MarginResult]:
    """Margins of x' = (lambda A1 + chi A0) x + A_d x(t - D) for constant chi in [-eps, eps] (``points`` values,
    always including 0 and +-eps): the LTI members of the family x' = chi(t) A0 x + lambda A1 x + A_d x_D,
    |chi| <= eps, for which the LMIs of Section 4.3 are derived. An LMI bound must not exceed any of them."""
    chis = sorted({0.0, float(eps), -float(eps), *np.linspace(-eps, eps, max(points, 1)).tolist()})
    A0, A1 = np.asarray(A0, dtype=float), np.asarray(A1, dtype=float)
    return {chi: state_space_margin(lam * A1 + chi * A0, Ad, method=method) for chi in chis}
