"""Image-based visual servoing outer loop of Section 4.4.2 with the unknown-lambda predictor (4.23)-(4.25).

Model (4.46)-(4.47), the virtual-camera image kinematics (2.19) and the translational dynamics in the virtual
camera frame C^v (NED, yawed by psi; v^v = R_psi^T v):

    q'   = -psi_dot A0bar q - lambda v^v,   lambda = 1/z*                      (4.46)
    v^v' = -psi_dot A0bar v^v + u^v,        u^v = u^psi                          (4.47)

in x = [q - v^v; v^v]: x' = chi A0 x + lambda A1 x + B u with chi = psi_dot, A0 = -diag(A0bar, A0bar),
A1 = -[0 I; 0 0], B = [-I; I] (fmus.models.predictor.visual_servoing_matrices). The equilibrium is
x* = [q*; 0] (q* the desired features from the camera's desired moments, e.g. [-0.1, 0, 1] in Section 4.5.2);
the thesis writes the law as u = K x for features measured from the desired value, here

    u = K (x - x*),  K = [2I, -I] (Section 4.5.2, the thesis' sign convention: u = 2 (q - q*) - 3 v^v,
                                   so with psi_dot = 0: e'' + 3 e' + 2 e = 0, e = q - q*, poles -1, -2).

x is used instead of x - x* in the predictor because (4.46) holds for q, not for q - q* (the term
-psi_dot A0bar q* is not zero while the vehicle yaws); the predictor model is then exact.

With the predictor (``predictor_enabled``): z from fmus.models.predictor.SynchronizationPredictor, form
``unknown_lambda`` ((4.23)-(4.25)) with the estimate lambda^ (``lambda_estimate``; Section 4.5.2 uses the upper
bound 1.05), gain K~_e (default the printed K~_e of Section 4.5.2), integrating the applied control:

    u~ = K (z - x*) - K~_e (z(t - D) - x_D)                                      (4.25)

Without it: u = K (x_D - x*) (the delayed measurement used as if current). The predictor runs either way (z
started at the first valid sample, integrated with the applied control, so e = z - x obeys (4.26) whatever
the control is): ``enabled`` only selects the law, and switching the predictor on in flight (the IbvsController
FMU's tunable ``predictor_enabled``) hands the law a z already synchronized with the vehicle.

Measurements. q (and alpha) arrive over the delayed camera link: q_D = q(t - D). The velocity comes undelayed
from the Measurements FMU (or the plant); the model of Section 4.3 measures the whole state x_D = x(t - D), so by
default (``velocity_delayed = False``) the controller keeps a history of (psi, v) on its step grid and forms
x_D = [q_D - v^v(t - D); v^v(t - D)], v^v(t - D) = R_psi(t - D)^T v(t - D). With ``velocity_delayed = True``
the velocity input is taken as already delayed by D (only psi(t - D) comes from the history).

Yaw from the image (Section 2.1.3: alpha' = -psi_dot, controlled in the inner loop): the yaw at which the object
orientation is alpha* is psi(t - D) + wrap(alpha_D - alpha*) (alpha modulo pi), a constant in N; it is the
yaw reference psi_d for the inner loop (psi from the same history, so the camera delay does not bias it).

Thrust and attitude: (4.45) via fmus.models.outer_loop.thrust_attitude_npsi (with the corrected sign of (4.45c)),
u^v = u^psi.

Lost features (``features_valid`` = 0 on the delayed link): mode 1. Defined behaviour: level attitude
(phi_d = theta_d = 0), thrust T = m g (hover thrust: holds the altitude up to the vertical velocity at loss),
yaw reference kept at its last value; u = 0 (what that T and attitude realise). The predictor is frozen and
restarted from the measurement when the features return (as at t = 0); mode 0 again.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .camera import wrap_half_pi
from .outer_loop import thrust_attitude_npsi, virtual_control_npsi, yaw_rotation
from .portable_linalg import matmul
from .predictor import (
    KE_TILDE_4_5_2, K_4_5_2_IMAGE, HistoryBuffer, SynchronizationPredictor, delay_steps, to_coordinates,
    visual_servoing_matrices)

MODE_SERVOING, MODE_LOST = 0, 1


@dataclass
class IbvsInputs:
    """At a grid point: delayed features q_D, their validity and alpha_D; velocity v in N (current unless
    ``velocity_delayed``); yaw psi and yaw rate psi_dot (current, on board)."""

    q: np.ndarray
    valid: bool
    alpha: float
    v: np.ndarray
    psi: float
    psi_dot: float


@dataclass
class IbvsOutput:
    T: float
    phi_d: float
    theta_d: float
    psi_d: float
    u: np.ndarray
    mode: int
    z: np.ndarray


class IbvsControllerModel:
    """Controller of Section 4.4.2 (module text). Per grid point: :meth:`start` once, then :meth:`step` with
    the inputs at the new grid point (the step integrates the predictor over the step just ended with the
    control and yaw rate that held over it)."""

    def __init__(self, q_star, alpha_star: float = 0.0, *, K=K_4_5_2_IMAGE, Ke_tilde=KE_TILDE_4_5_2,
                 delay: float = 0.2, lambda_estimate: float = 1.05, predictor_enabled: bool = True,
                 velocity_delayed: bool = False, step: float = 0.01, mass: float = 1.6, g: float = 9.8):
        if not (mass > 0.0 and g > 0.0):
            raise ValueError(f"mass and g must be positive, got mass = {mass}, g = {g}")
        self.q_star = np.asarray(q_star, dtype=float).reshape(3).copy()
        self.x_star = np.concatenate([self.q_star, np.zeros(3)])
        self.alpha_star = float(alpha_star)
        self.K = np.asarray(K, dtype=float).reshape(3, 6).copy()
        a0, a1, b, _ = visual_servoing_matrices(1.0)
        self.core = SynchronizationPredictor(a0, a1, b, form="unknown_lambda", lam=lambda_estimate,
                                             Ke_tilde=Ke_tilde, delay=delay, step=step, control_source="applied")
        self.d = delay_steps(delay, step)
        self.enabled, self.velocity_delayed = bool(predictor_enabled), bool(velocity_delayed)
        self.mass, self.g = float(mass), float(g)
        self.history = HistoryBuffer(self.d + 1, 4)  # psi, v in N, on the step grid
        self.u = np.zeros(3)
        self.psi_dot = 0.0
        self.psi_target = 0.0
        self.mode = MODE_LOST
        self._need_start = True

    # ------------------------------------------------------------------ measurement
    def measured_state(self, s: IbvsInputs) -> np.ndarray:
        """x_D = [q_D - v^v_D; v^v_D] with v^v_D = R_psi(t - D)^T v(t - D) (module text)."""
        past = self.history.back(self.d)
        v_d = np.asarray(s.v, dtype=float) if self.velocity_delayed else past[1:]
        return to_coordinates(np.asarray(s.q, dtype=float), matmul(yaw_rotation(past[0]).T, v_d), "image")

    def start(self, s: IbvsInputs) -> IbvsOutput:
        self.history.fill(np.concatenate([[s.psi], s.v]))
        self.psi_target = float(s.psi)
        self._need_start = True
        return self._update(s)

    def step(self, s: IbvsInputs) -> IbvsOutput:
        """Advance over the step just ended, then take the inputs at the new grid point."""
        if self.mode == MODE_SERVOING:
            realised = virtual_control_npsi(*thrust_attitude_npsi(self.u, self.g, self.mass), self.g, self.mass)
            self.core.advance(self.psi_dot, realised)
        self.history.push(np.concatenate([[s.psi], s.v]))
        return self._update(s)

    def _update(self, s: IbvsInputs) -> IbvsOutput:
        self.psi_dot = float(s.psi_dot)
        if not s.valid:
            self.mode, self._need_start = MODE_LOST, True
            self.u = np.zeros(3)
            return IbvsOutput(self.mass * self.g, 0.0, 0.0, self.psi_target, self.u.copy(), self.mode,
                              self.core.z.copy())
        self.mode = MODE_SERVOING
        x_D = self.measured_state(s)
        self.psi_target = self.history.back(self.d)[0] + wrap_half_pi(float(s.alpha) - self.alpha_star)
        if self._need_start:
            self.core.start(x_D)  # z(0) = x_D, history before holds z(0)
            self._need_start = False
        else:
            self.core.sample(x_D)
        if self.enabled:
            self.u = matmul(self.K, self.core.z - self.x_star) + self.core.correction()  # (4.25)
        else:
            self.u = matmul(self.K, x_D - self.x_star)
        thrust, phi, theta = thrust_attitude_npsi(self.u, self.g, self.mass)  # (4.45)
        return IbvsOutput(thrust, phi, theta, self.psi_target, self.u.copy(), self.mode, self.core.z.copy())
