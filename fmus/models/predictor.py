"""Synchronization-based predictor for a measurement delay (thesis Section 4.3), for the general system (4.11)
and its UAV instantiations (Section 4.4).

The system (4.11) is x' = chi(t) A0 x + lambda A1 x + B u with A0^T = -A0. Only x_D = x(t - D) is measured.
The predictor state z (same coordinates as x) is integrated on board and replaces the measurement in the
controller. Four forms, selected by ``form``:

* ``known_delay``          (4.14a): z' = chi A0 z + lambda A1 z + B u(z) + K_e (z_D - x_D), K_e n x n, u_correction 0.
* ``known_delay_control``  (4.21): the correction moves into the control, u~ = u(z) - K~_e (z_D - x_D), and the
  predictor z' = chi A0 z + lambda A1 z + B u~ + B K~_e (z_D - x_D) (= chi A0 z + lambda A1 z + B u(z)); the
  error obeys (4.22). K~_e is m x n.
* ``unknown_lambda``       (4.23)-(4.25): as above with lambda replaced by the estimate lambda^ (the FMU's
  ``lambda_estimate``; choose lambda* or, as Section 4.5.2 does, the upper bound).
* ``unknown_delay``        (4.30)-(4.31): as ``known_delay_control`` with z(t - D0) in place of z(t - D): the true
  delay D in [D0 - Delta D, D0 + Delta D] is unknown, only the estimate D0 is used.

Which u the predictor integrates (``control_source``):

* ``applied`` (default, every form): the control actually applied to the plant, u~ (or u for (4.14a)). In every
  form of the thesis the B-term of the predictor is exactly the applied control ((4.14a)/(4.14b) feed u(z) to both,
  (4.21), (4.23)-(4.24) and (4.30)-(4.31) feed u~ to both); integrating the applied control makes the error
  e = z - x obey (4.15)/(4.22)/(4.26)/(4.33) whatever the controller is (nested saturation included), and it
  integrates the held control the plant really received over the step.
* ``nominal``: u(z) = K z, the literal (4.14a) with the linear law (4.12), and for the control forms the closed
  forms (4.21), (4.23) with (4.25) and u_1 = K z, (4.32): z' = chi A0 z + lambda A1 z + B K z. The predictor then
  needs no control input, but assumes the controller is exactly u~ = K z + u_correction.

Discretisation. The predictor is sampled on its step grid t_k = k h. Over [t_k, t_k + h] chi, u and the delayed
term z(t_k - D) - x(t_k - D) are held (x_D is a sampled measurement held by the link anyway; z_D is held at the
same sample so that the two are compared at the same instant), and z' = M z + w, M = chi A0 + lambda A1
(+ B K for ``nominal``), is integrated exactly by the zero-order-hold exponential (Van Loan). For a plant that
also holds u, the sampled error then obeys e_{k+1} = exp(M h) e_k + int_0^h exp(M s) ds L e_{k-d} exactly
(L = K_e or B K~_e). z(t - D) comes from a ring buffer of z on the grid, so D (or D0) must be a multiple of h
(no interpolation). Before t = 0 the history holds z(0).

UAV coordinates (:func:`system_matrices`):

* ``pv``    (4.43): x = [p^psi; v^psi], A0 = -diag(A0bar, A0bar), lambda = 1, A1 = [0 I; 0 0], B = [0; I];
* ``sum``   (4.44): x = [p^psi + v^psi; v^psi], the same A0, A1, lambda = 1, B = [I; I];
* ``image`` (4.46)-(4.47), Section 4.4.2: x = [q - v^v; v^v], the same A0, lambda = 1/z*, A1 = -[0 I; 0 0],
  B = [-I; I] (visual servoing; model level only, the FMU does not expose it yet).

The motion-control predictor (:class:`MotionControlPredictor`) works in the error coordinates of the OuterLoop
(fmus/models/outer_loop.py): p^psi = R_psi^T (p - p_d), v^psi = R_psi^T (v - v_d), u = u^psi - R_psi^T a_d, for
which (4.42) holds exactly for any reference. The delayed measurement p_D = p(t - D) must be compared with the
reference and the yaw at t - D, so the predictor keeps a history of (psi, p_d, v_d) next to the history of z:
x_D = T(R_psi(t - D)^T (p_D - p_d(t - D)), R_psi(t - D)^T (v_D - v_d(t - D))) with T the coordinate map. With an
unknown delay the history is read at t - D0 (the true D is not known on board), which leaves a bounded
mismatch of about |v_d| |D - D0| in x_D.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .matrix_exponential import zoh_discretize
from .outer_loop import A0_BAR, finite_matrix, thrust_attitude_npsi, virtual_control_npsi, yaw_rotation
from .portable_linalg import matmul

FORMS = ("known_delay", "known_delay_control", "unknown_lambda", "unknown_delay")
CONTROL_FORMS = FORMS[1:]  # the correction -K~_e (z_D - x_D) goes into the control: (4.21), (4.25), (4.31)
CONTROL_SOURCES = ("applied", "nominal")
COORDINATES = ("pv", "sum", "image")
FMU_COORDINATES = ("pv", "sum")  # the motion-control coordinates the FMU exposes
MAX_STATES, MAX_INPUTS = 6, 3

_I3, _Z3 = np.eye(3), np.zeros((3, 3))

# ---------------------------------------------------------------------------------------------- thesis gains
#: K_e printed in Section 4.5.1 (LMI (4.19), coordinates (4.43)), used with (4.14a) at D = 0.2 s.
KE_4_5_1 = np.array([[-1.11, 0, 0, -0.25, 0, 0], [0, -1.11, 0, 0, -0.25, 0], [0, 0, -1.13, 0, 0, -0.26],
                     [0.18, 0, 0, -1.53, 0, 0], [0, 0.18, 0, 0, -1.53, 0], [0, 0, 0.18, 0, 0, -1.62]])
#: K~_e printed in Section 4.5.1 (LMIs (4.38), coordinates (4.44)), unknown delay, D0 = 0.18 s, Delta D = 0.02 s.
KE_TILDE_4_5_1 = np.array([[-0.6275, 0, 0, -0.7797, 0, 0], [0, -0.6275, 0, 0, -0.7797, 0],
                           [0, 0, -0.6416, 0, 0, -0.8009]])
#: K~_e printed in Section 4.5.2 (LMIs (4.29), visual-servoing coordinates), lambda in [0.95, 1.05].
KE_TILDE_4_5_2 = np.array([[0.5876, 0, 0, -0.8201, 0, 0], [0, 0.5876, 0, 0, -0.8201, 0],
                           [0, 0, 0.6026, 0, 0, -0.8468]])
#: K~_e printed in Section 4.6 (experiments, (4.38) with D0 = 0.12 s, Delta D = 0.05 s).
KE_TILDE_4_6 = np.array([[-0.9996, 0, 0, -1.2529, 0, 0], [0, -0.9996, 0, 0, -1.2529, 0],
                         [0, 0, -1.0225, 0, 0, -1.2883]])
#: K = -[2I, 3I] of Section 4.5.1: u = -2 p - 3 v, in (4.43); the same law is -[2I, I] in (4.44).
K_4_5_1_PV = np.hstack([-2.0 * _I3, -3.0 * _I3])
K_4_5_1_SUM = np.hstack([-2.0 * _I3, -1.0 * _I3])
#: K = [2I, -I] of Section 4.5.2 in the visual-servoing coordinates.
K_4_5_2_IMAGE = np.hstack([2.0 * _I3, -1.0 * _I3])


# ---------------------------------------------------------------------------------------------- coordinates
def system_matrices(coordinates: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A0, A1, B) of (4.11) for ``pv`` (4.43), ``sum`` (4.44) or ``image`` (4.46)-(4.47); see the module text."""
    _check_choice("coordinates", coordinates, COORDINATES)
    a0 = -np.block([[A0_BAR, _Z3], [_Z3, A0_BAR]])  # chi A0 = -psi_dot diag(A0bar, A0bar), (4.42)
    a1 = np.block([[_Z3, _I3], [_Z3, _Z3]])
    if coordinates == "pv":
        return a0, a1, np.vstack([_Z3, _I3])  # (4.43)
    if coordinates == "sum":
        return a0, a1, np.vstack([_I3, _I3])  # (4.44)
    return a0, -a1, np.vstack([-_I3, _I3])  # Section 4.4.2, lambda = 1/z*


def visual_servoing_matrices(z_star: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """(A0, A1, B, lambda) of (4.46)-(4.47) in x = [q - v^v; v^v]: lambda = 1/z* (Section 4.4.2)."""
    if not z_star > 0.0:
        raise ValueError(f"z* must be positive, got {z_star}")
    return (*system_matrices("image"), 1.0 / float(z_star))


def to_coordinates(first: np.ndarray, v: np.ndarray, coordinates: str) -> np.ndarray:
    """x from (p^psi, v^psi) (``pv``, ``sum``) or (q, v^v) (``image``)."""
    first, v = np.asarray(first, dtype=float), np.asarray(v, dtype=float)
    if coordinates == "pv":
        return np.concatenate([first, v])
    if coordinates == "sum":
        return np.concatenate([first + v, v])  # (4.44)
    if coordinates == "image":
        return np.concatenate([first - v, v])  # Section 4.4.2
    raise ValueError(_choice_message("coordinates", coordinates, COORDINATES))


def from_coordinates(x: np.ndarray, coordinates: str) -> tuple[np.ndarray, np.ndarray]:
    """Inverse of :func:`to_coordinates`: (p^psi, v^psi) or (q, v^v)."""
    x = np.asarray(x, dtype=float)
    if coordinates == "pv":
        return x[:3].copy(), x[3:].copy()
    if coordinates == "sum":
        return x[:3] - x[3:], x[3:].copy()
    if coordinates == "image":
        return x[:3] + x[3:], x[3:].copy()
    raise ValueError(_choice_message("coordinates", coordinates, COORDINATES))


def delay_steps(delay: float, step: float, name: str = "delay") -> int:
    """D / h as an integer; ValueError unless D >= 0 is a multiple of the step (the history has no interpolation)."""
    if not step > 0.0 or not math.isfinite(step):
        raise ValueError(f"the predictor step must be positive, got {step}")
    if not delay >= 0.0 or not math.isfinite(delay):
        raise ValueError(f"{name} must be >= 0, got {delay}")
    d = int(round(delay / step))
    if abs(d * step - delay) > 1e-9 * max(step, delay):
        raise ValueError(f"{name} = {delay!r} s is not a multiple of the predictor step {step!r} s "
                         f"(the history of z is kept on the step grid; nearest: {d * step!r} s)")
    return d


# ---------------------------------------------------------------------------------------------- history
class HistoryBuffer:
    """Ring buffer of rows on the step grid: ``push`` appends the newest, ``back(d)`` is the row d steps ago."""

    def __init__(self, length: int, width: int):
        if length < 1:
            raise ValueError(f"history length must be >= 1, got {length}")
        self.data = np.zeros((int(length), int(width)))
        self.newest = 0

    def fill(self, row) -> None:
        self.data[:] = row
        self.newest = 0

    def push(self, row) -> None:
        self.newest = (self.newest + 1) % len(self.data)
        self.data[self.newest] = row

    def back(self, d: int) -> np.ndarray:
        if not 0 <= d < len(self.data):
            raise IndexError(f"history holds {len(self.data)} rows, asked for {d} steps back")
        return self.data[(self.newest - d) % len(self.data)].copy()


# ---------------------------------------------------------------------------------------------- general (4.11)
class SynchronizationPredictor:
    """The predictor of Section 4.3 for x' = chi A0 x + lambda A1 x + B u (4.11), n <= 6, m <= 3.

    ``lam``: lambda (known) or its estimate lambda^ (``unknown_lambda``). ``Ke``: n x n, for ``known_delay``;
    ``Ke_tilde``: m x n, for the control forms; ``K``: m x n, for ``control_source = nominal``. ``delay``: D for
    the known-delay forms, ``delay_estimate``: D0 for ``unknown_delay`` (the other one is not used).

    Use: :meth:`start` with the first delayed measurement, then per step :meth:`advance` (chi and u held over the
    step) and :meth:`sample` with the measurement at the new grid point. :attr:`e_D` = z(t - D) - x_D and
    :meth:`correction` refer to the last sample.
    """

    def __init__(self, A0, A1, B, *, form: str = "known_delay", lam: float = 1.0, Ke=None, Ke_tilde=None,
                 K=None, delay: float = 0.2, delay_estimate: float | None = None, step: float = 0.01,
                 control_source: str = "applied"):
        _check_choice("form", form, FORMS)
        _check_choice("control_source", control_source, CONTROL_SOURCES)
        self.A0, self.A1, self.B = (np.asarray(a, dtype=float).copy() for a in (A0, A1, B))
        n, m = self.B.shape if self.B.ndim == 2 else (0, 0)
        if not (1 <= n <= MAX_STATES and 1 <= m <= MAX_INPUTS) or self.A0.shape != (n, n) or self.A1.shape != (n, n):
            raise ValueError(f"need A0, A1 n x n and B n x m with n <= {MAX_STATES}, m <= {MAX_INPUTS}; got "
                             f"{self.A0.shape}, {self.A1.shape}, {self.B.shape}")
        if not np.allclose(self.A0.T, -self.A0, rtol=0.0, atol=1e-12):
            raise ValueError("A0 must be skew-symmetric (A0^T = -A0, assumption of (4.11))")
        self.n, self.m = n, m
        self.form, self.control_source = form, control_source
        self.lam = float(lam)
        self.step_size = float(step)
        self.Ke = _matrix(Ke, (n, n), "Ke") if form == "known_delay" else None
        self.Ke_tilde = _matrix(Ke_tilde, (m, n), "Ke_tilde") if form in CONTROL_FORMS else None
        self.K = _matrix(K, (m, n), "K") if control_source == "nominal" else None
        # injection gain L of the delayed term: K_e (4.14a) or B K~_e (4.21), (4.23), (4.30)
        self.L = self.Ke if form == "known_delay" else matmul(self.B, self.Ke_tilde)
        if form == "unknown_delay":
            if delay_estimate is None:
                raise ValueError("form unknown_delay needs delay_estimate (D0)")
            self.delay = float(delay_estimate)
            self.d = delay_steps(self.delay, self.step_size, "delay_estimate")
        else:
            self.delay = float(delay)
            self.d = delay_steps(self.delay, self.step_size, "delay")
        self.z = np.zeros(n)
        self.history = HistoryBuffer(self.d + 1, n)  # z(t), z(t - h), ..., z(t - D)
        self.x_D = np.zeros(n)
        self.e_D = np.zeros(n)
        self._cache_key: float | None = None
        self._phi = self._gamma = None

    # -------------------------------------------------------------- sampling
    def start(self, x_D, z0=None) -> None:
        """z(0) = z0 (default the first measurement x_D); the history before t = 0 holds z(0)."""
        self.z = np.array(x_D if z0 is None else z0, dtype=float).reshape(self.n)
        self.history.fill(self.z)
        self.sample(x_D)

    def sample(self, x_D) -> np.ndarray:
        """Take the delayed measurement at the current grid point; returns e_D = z(t - D) - x_D."""
        self.x_D = np.array(x_D, dtype=float).reshape(self.n)
        self.e_D = self.z_delayed - self.x_D
        return self.e_D

    @property
    def z_delayed(self) -> np.ndarray:
        """z(t - D) (z(t - D0) for ``unknown_delay``) from the history."""
        return self.history.back(self.d)

    def correction(self) -> np.ndarray:
        """-K~_e (z_D - x_D), to add to the control: (4.21), (4.25), (4.31); zero for (4.14a)."""
        if self.Ke_tilde is None:
            return np.zeros(self.m)
        return matmul(-self.Ke_tilde, self.e_D)

    # -------------------------------------------------------------- integration
    def advance(self, chi: float, u=None) -> np.ndarray:
        """z(t + h) from z(t): exact for chi, u and z_D - x_D held over the step; pushes z(t + h) to the history.

        ``u``: the applied control over the step (``control_source = applied``; ignored for ``nominal``)."""
        chi = float(chi)
        w = self._held(u)
        if self._cache_key != chi:
            self._phi, self._gamma = zoh_discretize(self._m_eff(chi), np.eye(self.n), self.step_size)
            self._cache_key = chi
        self.z = matmul(self._phi, self.z) + matmul(self._gamma, w)
        self.history.push(self.z)
        return self.z

    def _m_eff(self, chi: float) -> np.ndarray:
        m_eff = chi * self.A0 + self.lam * self.A1
        return m_eff + matmul(self.B, self.K) if self.K is not None else m_eff

    def _held(self, u) -> np.ndarray:
        """w of z' = M z + w: the held control and delayed-correction terms."""
        if self.control_source == "applied":
            if u is None:
                raise ValueError("control_source applied needs the applied control u")
            w = matmul(self.B, np.asarray(u, dtype=float).reshape(self.m)) + matmul(self.L, self.e_D)
        elif self.form == "known_delay":
            w = matmul(self.L, self.e_D)  # (4.14a) with u(z) = K z in M
        else:
            w = np.zeros(self.n)  # (4.21), (4.23) + (4.25), (4.32): the correction cancels in B u~ + B K~_e e_D
        return w


# ---------------------------------------------------------------------------------------------- UAV (4.42)
@dataclass
class MotionSample:
    """Inputs at a communication point: the delayed measurement in N and the undelayed yaw and reference."""

    p_D: np.ndarray
    v_D: np.ndarray
    psi: float
    p_d: np.ndarray
    v_d: np.ndarray


@dataclass
class MotionPredictorOutput:
    """Predicted p, v in N (the delayed measurement when the predictor is off), the control correction in
    N^psi, z and z(t - D) - x_D in the predictor's coordinates."""

    p_pred: np.ndarray
    v_pred: np.ndarray
    u_correction: np.ndarray
    z: np.ndarray
    prediction_error: np.ndarray


class MotionControlPredictor:
    """The predictor for the UAV outer loop (4.42) in the error coordinates of the OuterLoop (module text).

    Per grid point: :meth:`advance` over the step that starts there with the yaw rate chi = psi_dot, the applied
    virtual control u^psi (the OuterLoop output ``u``, which includes u_correction) and the reference
    acceleration a_d, all at the start of the step; then :meth:`sample` with the inputs at the new grid point.
    The applied u^psi is passed through the OuterLoop's mapping (4.45) and back (mass, g), so that the predictor
    integrates what the thrust and attitude references realise (identical to u unless u_3 >= g, where the
    mapping falls back to the upright attitude); then R_psi^T a_d (at the yaw of the step's start) is removed.

    ``enabled = False`` (DLY_PRED_ON off): the outputs p_pred, v_pred are the delayed measurement, u_correction
    is 0; z keeps being integrated (with the applied control, e = z - x still obeys (4.15)/(4.22)), so z and the
    prediction error remain available for comparison plots.
    """

    def __init__(self, *, form: str = "known_delay", coordinates: str = "pv", delay: float = 0.2,
                 delay_estimate: float = 0.18, lambda_estimate: float = 1.0, Ke=KE_4_5_1, Ke_tilde=KE_TILDE_4_5_1,
                 K=K_4_5_1_PV, step: float = 0.01, enabled: bool = True, control_source: str = "applied",
                 mass: float = 1.6, g: float = 9.8):
        _check_choice("coordinates", coordinates, FMU_COORDINATES)
        if not (mass > 0.0 and g > 0.0):
            raise ValueError(f"mass and g must be positive, got mass = {mass}, g = {g}")
        a0, a1, b = system_matrices(coordinates)
        self.core = SynchronizationPredictor(a0, a1, b, form=form, lam=lambda_estimate, Ke=Ke, Ke_tilde=Ke_tilde,
                                             K=K, delay=delay, delay_estimate=delay_estimate, step=step,
                                             control_source=control_source)
        self.coordinates = coordinates
        self.enabled = bool(enabled)
        self.mass, self.g = float(mass), float(g)
        # (psi, p_d, v_d) on the same grid, read at the predictor's delay to form x_D
        self.reference = HistoryBuffer(self.core.d + 1, 7)
        self.last: MotionSample | None = None

    @property
    def z(self) -> np.ndarray:
        return self.core.z

    def measured_state(self, s: MotionSample) -> np.ndarray:
        """x_D: the delayed measurement in the predictor's coordinates, against the reference and yaw at t - D."""
        ref = self.reference.back(self.core.d)
        rt = yaw_rotation(ref[0]).T
        return to_coordinates(matmul(rt, np.asarray(s.p_D) - ref[1:4]), matmul(rt, np.asarray(s.v_D) - ref[4:7]),
                              self.coordinates)

    def start(self, s: MotionSample, z0=None) -> MotionPredictorOutput:
        """Initialise from the first sample: z(0) = x_D(0) unless ``z0``; histories before t = 0 hold t = 0."""
        self.reference.fill(_reference_row(s))
        self.core.start(self.measured_state(s), z0)
        self.last = _copy_sample(s)
        return self.output()

    def sample(self, s: MotionSample) -> MotionPredictorOutput:
        """Inputs at the grid point just reached (after :meth:`advance`); returns the outputs there."""
        self.reference.push(_reference_row(s))
        self.core.sample(self.measured_state(s))
        self.last = _copy_sample(s)
        return self.output()

    def advance(self, psi_dot: float, u, a_d) -> np.ndarray:
        """Integrate z over the step starting at the last sample: yaw rate, applied u^psi and a_d held."""
        if self.core.control_source == "applied":
            realised = virtual_control_npsi(*thrust_attitude_npsi(u, self.g, self.mass), self.g, self.mass)
            u_fb = realised - matmul(yaw_rotation(self.last.psi).T, np.asarray(a_d, dtype=float))
        else:
            u_fb = None
        return self.core.advance(psi_dot, u_fb)

    def output(self) -> MotionPredictorOutput:
        s = self.last
        if self.enabled:
            p_psi, v_psi = from_coordinates(self.core.z, self.coordinates)
            r = yaw_rotation(s.psi)
            p_pred, v_pred = matmul(r, p_psi) + s.p_d, matmul(r, v_psi) + s.v_d  # read back as p^psi = R^T (p - p_d) = z_p
            u_corr = self.core.correction()
        else:
            p_pred, v_pred, u_corr = np.array(s.p_D, dtype=float), np.array(s.v_D, dtype=float), np.zeros(3)
        return MotionPredictorOutput(p_pred, v_pred, u_corr, self.core.z.copy(), self.core.e_D.copy())


# ---------------------------------------------------------------------------------------------- helpers
def _reference_row(s: MotionSample) -> np.ndarray:
    return np.concatenate([[float(s.psi)], np.asarray(s.p_d, dtype=float), np.asarray(s.v_d, dtype=float)])


def _copy_sample(s: MotionSample) -> MotionSample:
    return MotionSample(np.array(s.p_D, dtype=float), np.array(s.v_D, dtype=float), float(s.psi),
                        np.array(s.p_d, dtype=float), np.array(s.v_d, dtype=float))


def _matrix(value, shape: tuple[int, int], name: str) -> np.ndarray:
    if value is None:
        raise ValueError(f"{name} ({shape[0]} x {shape[1]}) is required for this form")
    return finite_matrix(value, shape, name)


def _choice_message(name: str, value, allowed) -> str:
    return f"unknown {name} {value!r}: allowed values are {', '.join(allowed)}"


def _check_choice(name: str, value, allowed) -> None:
    if value not in allowed:
        raise ValueError(_choice_message(name, value, allowed))
