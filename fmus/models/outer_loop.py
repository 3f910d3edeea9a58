"""Outer-loop (translational) controllers of the thesis: thrust T and roll/pitch references from position.

Conventions: N is NED (n3 down), b3 points down, ZYX Euler angles eta = [phi, theta, psi] with
R = Rz(psi) Ry(theta) Rx(phi) mapping body to N, thrust T along -b3.

Controllers (all share :class:`OuterLoopInputs` and return :class:`OuterLoopOutput`):

* :class:`BodyFrameNestedSaturation`: Chapter 3 in the body frame B.
  Two levels: (3.4)-(3.6) with y1 = k2 delta1 + v^b, y2 = v^b and the mapping (3.10).
  Three levels: Remark 3.3, the integral-augmented (3.11), with xi' = -sk(omega^b) xi + delta1.
  ``tracking=True``: Corollary 3.5, (3.13)-(3.14): delta2 = v^b - R^T v_d and g replaced by g - a_d3.
  Remark 3.6: horizontal reference accelerations are not fed forward, they act as a disturbance on (3.13b)
  (the control formula is the same); the result is bounded tracking while max(|a_d1|, |a_d2|) < min(M_21, M_22).
* :class:`NPsiNestedSaturation`: Chapter 5, (5.1)-(5.3), in the frame N^psi of Section 4.4.1 (N rotated by the
  measured yaw), with the mapping (4.45) (corrected, see below). (5.3) is the case k1 = k2 = 1 of the same
  gain structure as (3.6); three levels add the integral term of Section 5.4 with the structure of Remark 3.3
  (xi' = -psi_dot A0bar xi + p^psi). Position and velocity are errors with respect to the reference,
  p^psi = R_psi^T (p - p_d), v^psi = R_psi^T (v - v_d), and the reference acceleration is fed forward,
  u^psi = u_nested + R_psi^T a_d, which makes the error dynamics exactly (5.2) for any reference; with a
  constant reference this is (5.3) unchanged. The bounds reported are those at a_d = 0 (and u_offset = 0).
* :class:`NPsiLinearController`: u^psi = K x + R_psi^T a_d with x = [p^psi; v^psi], the coordinates (4.43), and
  the same mapping (4.45).

Both N^psi controllers add ``u_offset`` (an N^psi virtual-control offset, default 0) to u^psi before the mapping
(4.45): the predictor's correction -K~_e (z_D - x_D) of (4.21), (4.25), (4.31) (fmus/models/predictor.py). The
output ``u`` includes it. The body-frame controllers ignore ``u_offset`` (their virtual control lives in B, and
the predictor of Chapter 4 is formulated in N^psi).

The mapping (4.45). N^psi's model is u^psi = g n3 - (T/m) [c_phi s_theta, -s_phi, c_phi c_theta]. It is
inverted by T = m ||u - g n3|| (4.45a), sin(phi) = m u2 / T (4.45b) and sin(theta) = -m u1 / (T cos(phi)).
The printed (4.45c), theta = arcsin((m/T) u1 cos(phi)), has the wrong sign and multiplies by cos(phi) instead of
dividing: it reproduces u1 only when u1 = 0. :func:`thrust_attitude_npsi` implements the inversion; arcsin
arguments are clipped to [-1, 1] so that rounding never leaves the domain (mathematically both lie in it), and
the inversion needs u3 < g (thrust pointing up: cos(theta) > 0); the saturated controllers guarantee it when
M_3 < g, the linear law does not bound u, so a large downward error can ask for u3 >= g, and then the attitude
returned is the upright one with the thrust magnitude of (4.45a), not the commanded vertical acceleration.

The mapping (3.10) is right as printed: u = g R^T n3 - (T/m) b3 = [-g s_theta, g c_theta s_phi,
g c_theta c_phi - T/m] does not involve psi, and (3.10a-c) invert it exactly (:func:`thrust_attitude_body`).
Its arcsin arguments are clipped the same way; with levels chosen as in Remark 3.2 (M_2j <= u_mj) the clip
never acts.

Integrators are advanced by ``step(h, inputs)`` with the inputs held over the step, exactly (a rotation-rate ZOH,
:func:`rotation_zoh`); ``output(inputs)`` does not change any state, so a sampled controller calls ``output``
at each sample and ``step`` to move to the next one.

Per-axis (diagonal) gains follow Remark 3.4. The coupling term -sk(w) y of (3.5) commutes with the gains only
when the gains are equal on the axes that w rotates into each other (always the case for scalar gains, and in
N^psi when k_1 = k_2 on the horizontal axes); the closed loop is still correct in the linear region at w = 0.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from .portable_linalg import dot, matmul
from .saturation import KINDS, Saturation

N3 = np.array([0.0, 0.0, 1.0])
A0_BAR = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])  # sk(n3), Section 4.4.1
B_BOUND = 1.0 / (1.0 + 3.0 * math.sqrt(3.0))  # Theorem 3.1 with equal L_2j: b < 0.161390
_ZERO3 = np.zeros(3)
CONTROLLERS = ("body_nested", "body_nested_integral", "body_tracking", "npsi_nested", "npsi_linear")


# ---------------------------------------------------------------------------------------------- geometry
def skew(w) -> np.ndarray:
    """sk(w): sk(w) x = w x x."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def rotation_zyx(eta) -> np.ndarray:
    """R = Rz(psi) Ry(theta) Rx(phi), body to N (Section 2.1.2)."""
    phi, theta, psi = eta
    cf, sf, ct, st, cp, sp = (math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta),
                              math.cos(psi), math.sin(psi))
    return np.array([[ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
                     [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
                     [-st, sf * ct, cf * ct]])


def yaw_rotation(psi: float) -> np.ndarray:
    """R_psi of Section 4.4.1 (N^psi to N)."""
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation_zoh(w, h: float) -> tuple[np.ndarray, np.ndarray]:
    """(E, G) with xi(h) = E xi(0) + G d for xi' = -sk(w) xi + d, w and d held over h (exact).

    Rodrigues: exp(-sk(w) s) = I - sin(|w|s)/|w| sk(w) + (1 - cos(|w|s))/|w|^2 sk(w)^2, integrated over [0, h].
    """
    w = np.asarray(w, dtype=float)
    a = math.sqrt(dot(w, w)) * h
    if a < 1e-3:  # series, so that small rates lose no digits to cancellation
        a2 = a * a
        s_a, c_a, d_a = 1 - a2 / 6 + a2 * a2 / 120, 0.5 - a2 / 24 + a2 * a2 / 720, 1 / 6 - a2 / 120 + a2 * a2 / 5040
    else:
        s_a, c_a, d_a = math.sin(a) / a, (1 - math.cos(a)) / (a * a), (a - math.sin(a)) / a ** 3
    S = skew(w)
    S2 = matmul(S, S)
    eye = np.eye(3)
    return eye - h * s_a * S + h * h * c_a * S2, h * eye - h * h * c_a * S + h ** 3 * d_a * S2


def _arcsin(x: float) -> float:
    return math.asin(min(1.0, max(-1.0, x)))


# The per-step paths below work on Python floats: numpy on 3-vectors costs a microsecond per call, more than the
# arithmetic. _floats turns an input (numpy array or sequence) into a list of floats once; a list (the FMU's list
# ports) is taken as it is: these paths only read their inputs.
def _floats(v) -> list:
    if v.__class__ is list:
        return v
    return v.tolist() if isinstance(v, np.ndarray) else [float(a) for a in v]


def _body_errors(eta, p, p_d, v) -> tuple:
    """(delta1, delta2) = (R^T (p - p_d), R^T v) in floats, R = Rz(psi) Ry(theta) Rx(phi) (3.4)."""
    phi, theta, psi = eta
    cf, sf, ct, st, cp, sp = (math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta),
                              math.cos(psi), math.sin(psi))
    # columns of R = rows of R^T (rotation_zyx)
    r00, r10, r20 = ct * cp, ct * sp, -st
    r01, r11, r21 = sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct
    r02, r12, r22 = cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct
    e0, e1, e2 = p[0] - p_d[0], p[1] - p_d[1], p[2] - p_d[2]
    v0, v1, v2 = v
    return ((r00 * e0 + r10 * e1 + r20 * e2, r01 * e0 + r11 * e1 + r21 * e2, r02 * e0 + r12 * e1 + r22 * e2),
            (r00 * v0 + r10 * v1 + r20 * v2, r01 * v0 + r11 * v1 + r21 * v2, r02 * v0 + r12 * v1 + r22 * v2))


def _npsi_errors(psi: float, p, p_d, v, v_d, a_d) -> tuple:
    """(p^psi, v^psi, R_psi^T a_d) in floats (4.42), (5.1)."""
    c, s = math.cos(psi), math.sin(psi)
    e0, e1, e2 = p[0] - p_d[0], p[1] - p_d[1], p[2] - p_d[2]
    f0, f1, f2 = v[0] - v_d[0], v[1] - v_d[1], v[2] - v_d[2]
    a0, a1, a2 = a_d
    return ((c * e0 + s * e1, c * e1 - s * e0, e2), (c * f0 + s * f1, c * f1 - s * f0, f2),
            (c * a0 + s * a1, c * a1 - s * a0, a2))


def rotation_zoh_apply(w, h: float, xi, d) -> list:
    """E xi + G d of :func:`rotation_zoh` in floats, without forming E and G: sk(w) y = w x y."""
    w0, w1, w2 = w
    a = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2) * h
    if a < 1e-3:  # series, so that small rates lose no digits to cancellation
        a2 = a * a
        s_a, c_a, d_a = 1 - a2 / 6 + a2 * a2 / 120, 0.5 - a2 / 24 + a2 * a2 / 720, 1 / 6 - a2 / 120 + a2 * a2 / 5040
    else:
        s_a, c_a, d_a = math.sin(a) / a, (1 - math.cos(a)) / (a * a), (a - math.sin(a)) / a ** 3

    def cross(y0, y1, y2):
        return w1 * y2 - w2 * y1, w2 * y0 - w0 * y2, w0 * y1 - w1 * y0

    x1 = cross(*xi)
    x2 = cross(*x1)
    g1 = cross(*d)
    g2 = cross(*g1)
    hs, hhc, hhhd = h * s_a, h * h * c_a, h ** 3 * d_a
    return [xi[i] - hs * x1[i] + hhc * x2[i] + h * d[i] - hhc * g1[i] + hhhd * g2[i] for i in range(3)]


# ---------------------------------------------------------------------------------------------- mappings
def thrust_attitude_body(u, g_eff: float, mass: float) -> tuple[float, float, float]:
    """(T, phi_d, theta_d) from the body-frame virtual control u; g_eff = g (3.10) or g - a_d3 (3.14)."""
    theta = -_arcsin(u[0] / g_eff)  # (3.10a), (3.14a)
    ct = math.cos(theta)
    phi = _arcsin(u[1] / (g_eff * ct))  # (3.10b), (3.14b)
    thrust = mass * (g_eff * ct * math.cos(phi) - u[2])  # (3.10c), (3.14c)
    return thrust, phi, theta


def virtual_control_body(thrust: float, phi: float, theta: float, g_eff: float, mass: float) -> np.ndarray:
    """u = g R^T n3 - (T/m) b3 (Section 3.3.1); psi does not enter."""
    return g_eff * rotation_zyx((phi, theta, 0.0))[2] - thrust / mass * N3


def thrust_attitude_npsi(u, g: float, mass: float) -> tuple[float, float, float]:
    """(T, phi_d, theta_d) from the N^psi virtual control: (4.45a), (4.45b) and the corrected (4.45c)."""
    f = np.asarray(u, dtype=float) - g * N3
    thrust = mass * math.sqrt(matmul(f, f))  # (4.45a)
    if thrust == 0.0:  # free fall: no attitude is implied, keep level
        return 0.0, 0.0, 0.0
    phi = _arcsin(mass * u[1] / thrust)  # (4.45b)
    theta = _arcsin(-mass * u[0] / (thrust * math.cos(phi)))  # (4.45c) corrected: printed sign/cos are wrong
    return thrust, phi, theta


def virtual_control_npsi(thrust: float, phi: float, theta: float, g: float, mass: float) -> np.ndarray:
    """u^psi = g n3 - (T/m) [c_phi s_theta, -s_phi, c_phi c_theta] (Section 4.4.1)."""
    cf = math.cos(phi)
    return g * N3 - thrust / mass * np.array([cf * math.sin(theta), -math.sin(phi), cf * math.cos(theta)])


# ---------------------------------------------------------------------------------------------- interfaces
@dataclass
class OuterLoopInputs:
    """Measurements (p, v in N; eta; omega^b; psi_dot = chi), reference (p_d, v_d, a_d in N; psi_d) and the
    N^psi virtual-control offset u_offset (predictor correction; ignored by the body-frame controllers)."""

    p: np.ndarray
    v: np.ndarray
    eta: np.ndarray
    omega: np.ndarray = field(default_factory=lambda: _ZERO3.copy())
    psi_dot: float = 0.0
    p_d: np.ndarray = field(default_factory=lambda: _ZERO3.copy())
    v_d: np.ndarray = field(default_factory=lambda: _ZERO3.copy())
    a_d: np.ndarray = field(default_factory=lambda: _ZERO3.copy())
    psi_d: float = 0.0
    u_offset: np.ndarray = field(default_factory=lambda: _ZERO3.copy())  # N^psi controllers only


@dataclass
class OuterLoopOutput:
    """Thrust and attitude references for the inner loop, the virtual control and the bounds the levels imply.

    ``u`` is the virtual control the thrust/attitude mapping inverts: u (3.6)/(3.11), u~ (3.14) in B, u^psi in
    N^psi, as a list of 3 floats. The bounds are for a_d = 0; ``T_max`` is inf for the linear law.
    """

    T: float
    phi_d: float
    theta_d: float
    psi_d: float
    u: list
    phi_m: float
    theta_m: float
    T_max: float


def _per_axis(value, name: str) -> np.ndarray:
    arr = np.broadcast_to(np.asarray(value, dtype=float), (3,)).copy()
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr}")
    return arr


def _check_bounds_finite(controller) -> None:
    """The bounds the levels imply must be numbers: a level near the largest double makes T_max overflow."""
    bounds = {"theta_m": controller.theta_m, "phi_m": controller.phi_m, "T_max": controller.T_max}
    bad = [f"{k} = {v}" for k, v in bounds.items() if not math.isfinite(v)]
    if bad:
        raise ValueError(f"the outer saturation levels M = {controller.M_outer.tolist()} are too large: the bounds "
                         f"they imply are not finite ({', '.join(bad)})")


def finite_matrix(value, shape: tuple[int, int], name: str) -> np.ndarray:
    """``value`` as a float array of ``shape`` with only finite entries; ValueError naming the wrong shape or the
    first entry that is not finite (1-based, as the FMU's variables name them)."""
    a = np.array(value, dtype=float)
    if a.shape != shape:
        raise ValueError(f"{name} must be a finite {shape[0]} x {shape[1]} matrix, got shape {a.shape}")
    bad = np.argwhere(~np.isfinite(a))
    if len(bad):
        i, j = bad[0]
        raise ValueError(f"{name} must be finite: {name}[{i + 1},{j + 1}] = {a[i, j]}")
    return a


class _Controller:
    """What every outer-loop controller offers: :meth:`output` from its ``references`` (T, phi_d, theta_d, u),
    the per-step path that the FMU takes without building an OuterLoopOutput."""

    phi_m: float
    theta_m: float
    T_max: float

    def references(self, x: OuterLoopInputs) -> tuple[float, float, float, list]:
        raise NotImplementedError

    def output(self, x: OuterLoopInputs) -> OuterLoopOutput:
        thrust, phi, theta, u = self.references(x)
        return OuterLoopOutput(thrust, phi, theta, float(x.psi_d), u, self.phi_m, self.theta_m, self.T_max)


# ---------------------------------------------------------------------------------------------- nested core
class _NestedSaturation(_Controller):
    """Gains, saturation levels and integrator shared by the body-frame and N^psi nested saturations.

    ``gains``, ``M``, ``L``: one entry per level, innermost first (k1, k2[, k3]); each entry a scalar or a
    3-vector (per axis, Remark 3.4). Two levels: (3.6)/(5.3); three: (3.11) with the integrator state ``xi``.
    """

    def __init__(self, gains: Sequence, M: Sequence, L: Sequence, saturation: str = "smooth",
                 mass: float = 1.6, g: float = 9.8):
        if not len(gains) == len(M) == len(L) or len(gains) not in (2, 3):
            raise ValueError(f"need 2 (nested) or 3 (integral) levels of gains, M and L; got {len(gains)}, "
                             f"{len(M)}, {len(L)}")
        if saturation not in KINDS:
            raise ValueError(f"unknown saturation {saturation!r}: allowed values are {', '.join(KINDS)}")
        self.k = [_per_axis(k, f"k{i + 1}") for i, k in enumerate(gains)]
        if any(np.any(k <= 0.0) for k in self.k):
            raise ValueError(f"gains must be positive, got {[k.tolist() for k in self.k]}")
        self.sat = [Saturation(_per_axis(li, f"L{i + 1}"), _per_axis(mi, f"M{i + 1}"), saturation)
                    for i, (li, mi) in enumerate(zip(L, M))]
        if mass <= 0.0 or g <= 0.0:
            raise ValueError(f"mass and g must be positive, got mass = {mass}, g = {g}")
        self.mass, self.g = float(mass), float(g)
        self.xi = np.zeros(3)
        self._k = [k.tolist() for k in self.k]

    @property
    def integral(self) -> bool:
        return len(self.k) == 3

    @property
    def M_outer(self) -> np.ndarray:
        return self.sat[-1].M

    def reset(self) -> None:
        self.xi[:] = 0.0

    def nested(self, delta1: np.ndarray, delta2: np.ndarray) -> np.ndarray:
        """u of (3.6) / (3.11) from the position and velocity errors in the controller's frame."""
        k = self.k
        if self.integral:
            # Remark 3.3: y1 = k2 k3 xi + (k2 + k3) delta1 + v, y2 = k3 delta1 + v, y3 = v
            ys = [k[1] * k[2] * self.xi + (k[1] + k[2]) * delta1 + delta2, k[2] * delta1 + delta2, delta2]
        else:
            ys = [k[1] * delta1 + delta2, delta2]  # y1 = k2 delta1 + v, y2 = v (Section 3.3.1)
        s = self.sat[0](k[0] * ys[0])
        for sat, ki, yi in zip(self.sat[1:], k[1:], ys[1:]):
            s = sat(ki * yi + s)
        return -s  # (3.6), (3.11), (5.3)

    def nested_floats(self, delta1, delta2) -> list:
        """:meth:`nested` on floats (3 each), per axis; the per-step path."""
        k = self._k
        d0, d1, d2 = delta1
        v0, v1, v2 = delta2
        if self.integral:
            # Remark 3.3: y1 = k2 k3 xi + (k2 + k3) delta1 + v, y2 = k3 delta1 + v, y3 = v
            (a0, a1, a2), (b0, b1, b2), (c0, c1, c2) = k
            x0, x1, x2 = self.xi.tolist()
            s = self.sat[0].apply3(a0 * (b0 * c0 * x0 + (b0 + c0) * d0 + v0), a1 * (b1 * c1 * x1 + (b1 + c1) * d1 + v1),
                                   a2 * (b2 * c2 * x2 + (b2 + c2) * d2 + v2))
            s = self.sat[1].apply3(b0 * (c0 * d0 + v0) + s[0], b1 * (c1 * d1 + v1) + s[1], b2 * (c2 * d2 + v2) + s[2])
            s = self.sat[2].apply3(c0 * v0 + s[0], c1 * v1 + s[1], c2 * v2 + s[2])
        else:
            (a0, a1, a2), (b0, b1, b2) = k
            # y1 = k2 delta1 + v, y2 = v (Section 3.3.1)
            s = self.sat[0].apply3(a0 * (b0 * d0 + v0), a1 * (b1 * d1 + v1), a2 * (b2 * d2 + v2))
            s = self.sat[1].apply3(b0 * v0 + s[0], b1 * v1 + s[1], b2 * v2 + s[2])
        return [-s[0], -s[1], -s[2]]  # (3.6), (3.11), (5.3)

    def _advance(self, h: float, w, delta1) -> None:
        if self.integral and h > 0.0:
            # xi' = -sk(w) xi + delta1 (Remark 3.3), exact over the held step
            self.xi = np.array(rotation_zoh_apply(w, h, self.xi.tolist(), delta1))


class BodyFrameNestedSaturation(_NestedSaturation):
    """Chapter 3 controller in B: (3.6) with (3.10), (3.11) with an integrator, or Corollary 3.5 tracking.

    ``tracking``: delta2 = R^T (v - v_d) and the vertical reference acceleration enters through
    g - a_d3 (3.13)-(3.14); otherwise delta2 = v^b (Theorem 3.1: constant p_d) and v_d, a_d are ignored.
    """

    def __init__(self, gains, M, L, saturation: str = "smooth", mass: float = 1.6, g: float = 9.8,
                 tracking: bool = False):
        super().__init__(gains, M, L, saturation, mass, g)
        self.tracking = bool(tracking)
        mo = self.M_outer.tolist()  # Python floats: an overflow gives inf, which the check below refuses
        # |u1| <= M_1 in (3.10a); |u2| <= M_2 and c_theta >= c_theta_m in (3.10b); c c <= 1 in (3.10c)
        self.theta_m = _arcsin(mo[0] / self.g)
        self.phi_m = _arcsin(mo[1] / (self.g * math.cos(self.theta_m)))
        self.T_max = self.mass * (self.g + mo[2])
        _check_bounds_finite(self)

    def _errors(self, x: OuterLoopInputs) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        rt = rotation_zyx(x.eta).T
        delta1 = matmul(rt, np.asarray(x.p) - x.p_d)  # delta1 = p^b - p_d^b, p^b = R^T p^n (3.4)
        delta2 = matmul(rt, np.asarray(x.v) - x.v_d) if self.tracking else matmul(rt, x.v)  # (3.13) / v^b
        return delta1, delta2, rt

    def _errors_floats(self, x: OuterLoopInputs) -> tuple:
        p, p_d = _floats(x.p), _floats(x.p_d)
        if self.tracking:
            v, v_d = _floats(x.v), _floats(x.v_d)
            v = [v[0] - v_d[0], v[1] - v_d[1], v[2] - v_d[2]]  # (3.13)
        else:
            v = _floats(x.v)
        return _body_errors(_floats(x.eta), p, p_d, v)  # delta1 = p^b - p_d^b, p^b = R^T p^n (3.4)

    def references(self, x: OuterLoopInputs) -> tuple[float, float, float, list]:
        delta1, delta2 = self._errors_floats(x)
        u = self.nested_floats(delta1, delta2)
        g_eff = self.g - float(x.a_d[2]) if self.tracking else self.g  # (3.14): g - p_d3''
        return (*thrust_attitude_body(u, g_eff, self.mass), u)  # (3.10)

    def step(self, h: float, x: OuterLoopInputs) -> None:
        if self.integral:
            self._advance(h, _floats(x.omega), self._errors_floats(x)[0])


class NPsiNestedSaturation(_NestedSaturation):
    """Chapter 5 controller in N^psi: (5.3) (gains k1 = k2 = 1) or its integral form, mapped by (4.45)."""

    def __init__(self, gains, M, L, saturation: str = "smooth", mass: float = 1.6, g: float = 9.8):
        super().__init__(gains, M, L, saturation, mass, g)
        self.theta_m, self.phi_m, self.T_max = npsi_bounds(self.M_outer, self.mass, self.g)
        _check_bounds_finite(self)

    def references(self, x: OuterLoopInputs) -> tuple[float, float, float, list]:
        ep, ev, ra = npsi_errors_floats(x)
        un = self.nested_floats(ep, ev)
        o0, o1, o2 = _floats(x.u_offset)
        # the feedforward R_psi^T a_d makes the error dynamics exactly (5.2)
        u = [un[0] + ra[0] + o0, un[1] + ra[1] + o1, un[2] + ra[2] + o2]
        return (*thrust_attitude_npsi_floats(u, self.g, self.mass), u)  # (4.45)

    def step(self, h: float, x: OuterLoopInputs) -> None:
        if self.integral:
            # psi_dot A0bar = sk(psi_dot n3)
            self._advance(h, (0.0, 0.0, float(x.psi_dot)), npsi_errors_floats(x)[0])


class NPsiLinearController(_Controller):
    """u^psi = K [p^psi; v^psi] (+ R_psi^T a_d + u_offset), coordinates (4.43), mapped by (4.45); no state, no
    bounds."""

    def __init__(self, K, mass: float = 1.6, g: float = 9.8):
        self.K = finite_matrix(K, (3, 6), "K")
        if mass <= 0.0 or g <= 0.0:
            raise ValueError(f"mass and g must be positive, got mass = {mass}, g = {g}")
        self.mass, self.g = float(mass), float(g)
        self.theta_m = self.phi_m = math.pi / 2  # only the range of arcsin
        self.T_max = math.inf
        self._K = self.K.tolist()

    def references(self, x: OuterLoopInputs) -> tuple[float, float, float, list]:
        ep, ev, ra = npsi_errors_floats(x)
        e = ep + ev  # x of (4.43)
        o = _floats(x.u_offset)
        # u = K x (4.43) + R_psi^T a_d + the (4.21) offset
        u = [sum(kij * ej for kij, ej in zip(row, e)) + ra[i] + o[i] for i, row in enumerate(self._K)]
        return (*thrust_attitude_npsi_floats(u, self.g, self.mass), u)  # (4.45)

    def step(self, h: float, x: OuterLoopInputs) -> None:
        """Static law: nothing to advance."""

    def reset(self) -> None:
        """Static law: nothing to reset."""


def npsi_errors(x: OuterLoopInputs) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(p^psi, v^psi, R_psi^T): errors to the reference in N^psi, rotated by the measured yaw."""
    rt = yaw_rotation(x.eta[2]).T  # p^psi = R_psi^T p^n, v^psi = R_psi^T v^n (4.42), (5.1)
    return matmul(rt, np.asarray(x.p) - x.p_d), matmul(rt, np.asarray(x.v) - x.v_d), rt


def npsi_errors_floats(x: OuterLoopInputs) -> tuple:
    """(p^psi, v^psi, R_psi^T a_d) as float tuples: :func:`npsi_errors` on the per-step path."""
    return _npsi_errors(float(x.eta[2]), _floats(x.p), _floats(x.p_d), _floats(x.v), _floats(x.v_d), _floats(x.a_d))


def thrust_attitude_npsi_floats(u, g: float, mass: float) -> tuple[float, float, float]:
    """:func:`thrust_attitude_npsi` on three floats."""
    f0, f1, f2 = u[0], u[1], u[2] - g
    thrust = mass * math.sqrt(f0 * f0 + f1 * f1 + f2 * f2)  # (4.45a)
    if thrust == 0.0:  # free fall: no attitude is implied, keep level
        return 0.0, 0.0, 0.0
    phi = _arcsin(mass * u[1] / thrust)  # (4.45b)
    theta = _arcsin(-mass * u[0] / (thrust * math.cos(phi)))  # (4.45c) corrected: printed sign/cos are wrong
    return thrust, phi, theta


def npsi_bounds(M, mass: float, g: float) -> tuple[float, float, float]:
    """(theta_m, phi_m, T_max) of (4.45) when |u_j| <= M_j: tan = M_j / (g - M_3), T <= m ||(M1, M2, g + M3)||."""
    m0, m1, m2 = np.asarray(M, dtype=float).tolist()  # Python floats: an overflow is inf, never a warning
    if m2 >= g:
        return math.pi / 2, math.pi / 2, mass * math.hypot(m0, m1, g + m2)
    return math.atan(m0 / (g - m2)), math.atan(m1 / (g - m2)), mass * math.hypot(m0, m1, g + m2)


# ---------------------------------------------------------------------------------------------- factory
def make_controller(controller: str, *, gains, M, L, K=None, saturation: str = "smooth", mass: float = 1.6,
                    g: float = 9.8, integral: bool = False):
    """The controller named as in the FMU parameter ``controller`` (one of CONTROLLERS).

    ``gains``, ``M``, ``L``: three levels each (k1..k3 etc.); two are used unless the controller is integral
    (body_nested_integral, or ``integral`` with body_tracking / npsi_nested). ``K``: 3x6, for npsi_linear.
    """
    if controller not in CONTROLLERS:
        raise ValueError(f"unknown controller {controller!r}: allowed values are {', '.join(CONTROLLERS)}")
    if saturation not in KINDS:
        raise ValueError(f"unknown saturation {saturation!r}: allowed values are {', '.join(KINDS)}")
    if controller == "npsi_linear":
        if integral:
            raise ValueError("integral = true is not available for npsi_linear (u = K x has no integrator)")
        return NPsiLinearController(K, mass, g)
    if controller == "body_nested" and integral:
        raise ValueError("integral = true with body_nested: use controller = body_nested_integral")
    n = 3 if (integral or controller == "body_nested_integral") else 2
    levels = dict(gains=list(gains)[:n], M=list(M)[:n], L=list(L)[:n], saturation=saturation, mass=mass, g=g)
    if controller.startswith("body"):
        return BodyFrameNestedSaturation(**levels, tracking=controller == "body_tracking")
    return NPsiNestedSaturation(**levels)


# ---------------------------------------------------------------------------------------------- design
@dataclass
class Condition:
    """One design condition: ``holds`` is ``lhs <op> rhs`` for the relation in ``statement``."""

    name: str
    statement: str
    lhs: float
    rhs: float
    holds: bool

    def __str__(self) -> str:
        return f"{self.name} {self.statement}: {self.lhs:.6g} vs {self.rhs:.6g} -> {'holds' if self.holds else 'FAILS'}"


@dataclass
class NestedSaturationDesign:
    """Levels of a nested saturation (innermost first) and the conditions of Theorem 3.1 / Remark 3.3."""

    u_m: np.ndarray | None
    b: float
    a: float
    a_range: tuple[float, float]  # a must satisfy a_range[0] < a <= a_range[1] for (3.7)-(3.9)
    M: list[np.ndarray]
    L: list[np.ndarray]
    conditions: list[Condition]

    @property
    def ok(self) -> bool:
        return all(c.holds for c in self.conditions)

    def failed(self) -> list[Condition]:
        return [c for c in self.conditions if not c.holds]

    def condition(self, name: str) -> Condition:
        return next(c for c in self.conditions if c.name == name)


def _at_most(lhs: float, rhs: float) -> bool:
    # a non-strict condition met with equality (a at the end of its interval) must not fail on rounding
    return lhs <= rhs + 1e-12 * max(1.0, abs(rhs))


def check_nested_conditions(M: Sequence, L: Sequence, gains: Sequence | None = None, a: float | None = None,
                            u_m=None) -> NestedSaturationDesign:
    """Check the conditions of Theorem 3.1 (Remark 3.3 for three levels) for given levels and gains.

    Levels innermost first, each a scalar or 3-vector. b is taken from property 5 (M_i = b L_{i+1}); with
    several pairs or unequal ratios the largest ratio is used and ``property 5`` fails. For three levels the
    pairwise conditions are applied to each pair (Sigma_i, Sigma_{i+1}), names suffixed ``[i,i+1]`` for the
    outer pair. ``a`` defaults to the middle of the interval (3.7)-(3.9) allow, ``a_range``; when that is
    empty, to its upper end, so that the failure shows in (3.8).
    """
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):  # overflows become failed conditions
        return _nested_conditions(M, L, gains, a, u_m)


def _nested_conditions(M, L, gains, a, u_m) -> NestedSaturationDesign:
    M = [_per_axis(m, "M") for m in M]
    L = [_per_axis(li, "L") for li in L]
    pairs = list(range(len(M) - 1))
    ratios = np.array([M[i] / L[i + 1] for i in pairs])
    b = float(ratios.max())
    sq3 = [(L[i + 1].min() - b * L[i + 1].max()) / math.sqrt(matmul(L[i + 1], L[i + 1])) - b for i in pairs]
    a_hi = min([1.0 - 2.0 * b] + sq3)
    a_lo = max(2.0 * M[i].max() ** 2 / (b * L[i + 1].min() ** 2) for i in pairs)
    if a is None:  # mid-interval keeps both the strict (3.8) and the non-strict (3.9) clear of rounding
        a = 0.5 * (a_lo + a_hi) if a_lo < a_hi else a_hi
    a = float(a)
    cond: list[Condition] = [
        Condition("b bound", "b < 1/(1 + 3 sqrt 3)", b, B_BOUND, b < B_BOUND),
        Condition("property 5", "M_i = b L_(i+1) for one b", float(ratios.min()), b,
                  bool(np.allclose(ratios, b, rtol=1e-12, atol=0.0))),
    ]
    for i in pairs:
        sfx = "" if i == 0 else f"[{i + 1},{i + 2}]"
        lo_, li = M[i], L[i + 1]
        cond += [
            Condition("(3.7)" + sfx, "2b + a <= 1", 2 * b + a, 1.0, _at_most(2 * b + a, 1.0)),
            Condition("(3.8)" + sfx, "max M_1j < sqrt(ab/2) min L_2j", float(lo_.max()),
                      math.sqrt(max(a * b, 0.0) / 2) * li.min(), lo_.max() < math.sqrt(max(a * b, 0.0) / 2) * li.min()),
            Condition("(3.9)" + sfx, "(a+b) sqrt(sum L_2j^2) <= min L_2j - b max L_2j",
                      (a + b) * math.sqrt(matmul(li, li)), li.min() - b * li.max(),
                      _at_most((a + b) * math.sqrt(matmul(li, li)), li.min() - b * li.max())),
        ]
    if u_m is not None:
        u_m = _per_axis(u_m, "u_m")
        cond.append(Condition("Remark 3.2", "L_out < M_out <= u_m", float((M[-1] - u_m).max()), 0.0,
                              bool(np.all(L[-1] < M[-1]) and np.all(M[-1] <= u_m * (1 + 1e-12)))))
    if gains is not None:
        k = [_per_axis(ki, "k") for ki in gains]
        margin = k[1] - k[0] / 4
        cond.append(Condition("k2 > k1/4", "k2 > k1/4", float(margin.min()), 0.0, bool(np.all(margin > 0))))
        if len(k) == 3:
            eig = min(np.linalg.eigvalsh(np.array([[k1, k1 / 2, k1 / 2], [k1 / 2, k2, k2 / 2],
                                                   [k1 / 2, k2 / 2, k3]])).min() for k1, k2, k3 in zip(*k))
            cond.append(Condition("(3.12)", "min eigenvalue > 0", float(eig), 0.0, eig > 0.0))
    # a quantity that overflowed to inf or nan proves nothing: every condition built on it fails
    derived_finite = all(math.isfinite(x) for x in (b, a, a_lo, a_hi))
    for c in cond:
        c.holds = bool(c.holds) and math.isfinite(c.lhs) and math.isfinite(c.rhs) and (
            derived_finite or c.name in ("k2 > k1/4", "(3.12)"))
    return NestedSaturationDesign(u_m, b, a, (float(a_lo), float(a_hi)), M, L, cond)


def design_nested_saturation(theta_m: float, phi_m: float, T_m: float, *, mass: float = 1.6, g: float = 9.8,
                             b: float = 0.1613, a: float | None = None, ratio: float = 0.99, levels: int = 2,
                             equal_levels: bool = True, gains: Sequence | None = None) -> NestedSaturationDesign:
    """Remark 3.2: levels of a 2- (3.6) or 3-level (3.11) nested saturation from bounds on roll, pitch, thrust.

    u_m = [g s_theta_m, g c_theta_m s_phi_m, T_m/m - g]; the outer M = u_m (all equal to min u_m with
    ``equal_levels``, as Section 3.4 does, which is what (3.8)-(3.9) tolerate with b close to its bound);
    L = ratio M at every level, and inward M_i = b L_(i+1) (property 5). Angles in radians.
    """
    if not 0.0 < ratio < 1.0 or levels not in (2, 3):
        raise ValueError(f"need 0 < ratio < 1 and levels 2 or 3, got ratio = {ratio}, levels = {levels}")
    u_m = np.array([g * math.sin(theta_m), g * math.cos(theta_m) * math.sin(phi_m), T_m / mass - g])
    outer = np.full(3, u_m.min()) if equal_levels else u_m.copy()
    M, L = [outer], [ratio * outer]
    for _ in range(levels - 1):
        M.insert(0, b * L[0])
        L.insert(0, ratio * M[0])
    return check_nested_conditions(M, L, gains, a, u_m)
