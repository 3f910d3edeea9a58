"""Inner loop: PID on Euler angles, Section 3.3.2 (3.15), with the variants the thesis uses.

torque_mode
    virtual_control  (3.15) gives the virtual control tau_bar (an angular acceleration of eta); the torque
                     follows from tau_bar = W_dot w + W(-J^-1 w x Jw + J^-1 tau) - E3 eta_ddot_d (Section 3.3.2)
                     solved for tau.
    simplified       tau = J (tau_bar + eta_ddot_d), "tau^b ~ J tau_bar" of the experiments (Section 3.5).
    pd_feedforward   tau = -k_eta (eta - eta_d) - k_omega (eta_dot - eta_dot_d) + eta_ddot_d of Section 3.4, with
                     the gains read as torques per radian: with J = diag(0.03, 0.03, 0.05), k_eta = 4 and
                     k_omega = 1.2 this is an 11.5 rad/s, well damped loop (see thesis-errata.md; read as angular
                     accelerations the cascade is unstable).
In every mode the yaw channel is the PID (4.41a) with the feed-forward psi_ddot_d; roll and pitch reference
rates are optional inputs (the thesis treats them as the disturbances d1, d2 and leaves them out, so they
default to zero). Anti-windup: the integral is clamped to +-integral_limit and is not integrated further while
the torque is limited in the direction that would grow it.
"""
from __future__ import annotations

import math

import numpy as np

from .portable_linalg import matmul, solve
from .rigid_body import euler_rate_matrix

TORQUE_MODES = ("virtual_control", "simplified", "pd_feedforward")


def _floats(v) -> list:
    """The floats of an input, once; a list (the FMU's list ports) as it is: the per-step paths only read it."""
    if v.__class__ is list:
        return v
    return v.tolist() if isinstance(v, np.ndarray) else [float(a) for a in v]


def _sign(x: float) -> float:
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)


def wrap_angle(a):
    return (np.asarray(a) + math.pi) % (2.0 * math.pi) - math.pi


class AttitudePid:
    def __init__(self, kp, ki, kd, inertia=(0.03, 0.03, 0.05), torque_mode: str = "pd_feedforward",
                 integral_limit=(math.inf,) * 3, torque_limit=(math.inf,) * 3):
        if torque_mode not in TORQUE_MODES:
            raise ValueError(f"torque_mode {torque_mode!r} is not one of {', '.join(TORQUE_MODES)}")
        self.kp, self.ki, self.kd = (np.asarray(k, dtype=float).reshape(3) for k in (kp, ki, kd))
        if np.any(self.kp < 0) or np.any(self.ki < 0) or np.any(self.kd < 0):
            raise ValueError("PID gains must be >= 0")
        self.J = np.diag(inertia) if np.ndim(inertia) == 1 else np.asarray(inertia, dtype=float)
        self.mode = torque_mode
        self.integral_limit = np.asarray(integral_limit, dtype=float).reshape(3)
        self.torque_limit = np.asarray(torque_limit, dtype=float).reshape(3)
        self._integral = [0.0, 0.0, 0.0]
        self._saturated = [0.0, 0.0, 0.0]  # sign of the torque limit hit at the last evaluation
        # floats for the per-step path (numpy on 3-vectors costs more than the arithmetic)
        self._gains = (self.kp.tolist(), self.ki.tolist(), self.kd.tolist())
        self._integral_limit, self._torque_limit = self.integral_limit.tolist(), self.torque_limit.tolist()
        self._integrating = bool(np.any(self.ki != 0.0))  # without integral gains the integral never enters
        self._j = self.J.tolist()

    @property
    def integral(self) -> np.ndarray:
        return np.array(self._integral)

    @integral.setter
    def integral(self, value) -> None:
        self._integral = np.asarray(value, dtype=float).reshape(3).tolist()

    def errors(self, eta, omega, eta_d, eta_d_dot):
        e_eta = wrap_angle(np.asarray(eta, dtype=float) - eta_d)  # e_eta = eta - eta_d, yaw wrapped
        phi, theta, _ = eta
        e_omega = matmul(euler_rate_matrix(phi, theta), omega) - eta_d_dot  # e_omega = W w - eta_dot_d (Section 3.3.2)
        return e_eta, e_omega

    @staticmethod
    def _errors_floats(eta, omega, eta_d, eta_d_dot) -> tuple[tuple, tuple]:
        """:meth:`errors` on floats: e_eta = wrap(eta - eta_d), e_omega = W w - eta_dot_d (Section 3.3.2)."""
        pi, two_pi = math.pi, 2.0 * math.pi
        phi, theta, psi = eta
        e_eta = ((phi - eta_d[0] + pi) % two_pi - pi, (theta - eta_d[1] + pi) % two_pi - pi,
                 (psi - eta_d[2] + pi) % two_pi - pi)
        sphi, cphi, ttheta, ctheta = math.sin(phi), math.cos(phi), math.tan(theta), math.cos(theta)
        wx, wy, wz = omega
        # eta_dot = W w (2.8)
        e_omega = (wx + sphi * ttheta * wy + cphi * ttheta * wz - eta_d_dot[0], cphi * wy - sphi * wz - eta_d_dot[1],
                   sphi / ctheta * wy + cphi / ctheta * wz - eta_d_dot[2])
        return e_eta, e_omega

    def advance(self, h: float, eta, omega, eta_d, eta_d_dot) -> None:
        """Integrate e_eta over a held step (conditional integration as anti-windup). With k_i = 0 on every axis
        the integral does not enter (3.15) and is left at 0 (the step's cost, 2 us, saved; the C twin does the
        same, so that the two stay bit-identical: the integral's sign shows in the sign of a zero torque)."""
        if not self._integrating:
            return
        pi, two_pi = math.pi, 2.0 * math.pi
        integral, saturated = list(self._integral), self._saturated
        for i, (a, b, lim) in enumerate(zip(_floats(eta), _floats(eta_d), self._integral_limit)):
            e = (a - b + pi) % two_pi - pi
            # integrating e grows -ki*integral in the direction -sign(e); skip where that pushes further into a limit
            if saturated[i] == 0.0 or _sign(-e) != saturated[i]:
                integral[i] = min(max(integral[i] + h * e, -lim), lim)
            else:
                integral[i] = min(max(integral[i], -lim), lim)
        self._integral = integral

    def torque(self, eta, omega, eta_d, eta_d_dot, eta_d_ddot) -> np.ndarray:
        return np.array(self.torque_floats(eta, omega, eta_d, eta_d_dot, eta_d_ddot))

    def torque_floats(self, eta, omega, eta_d, eta_d_dot, eta_d_ddot) -> list:
        """:meth:`torque` as a list of 3 floats: the per-step path."""
        if self.mode == "virtual_control":
            return self._torque_virtual(eta, omega, eta_d, eta_d_dot, eta_d_ddot).tolist()
        (e0, e1, e2), (w0, w1, w2) = self._errors_floats(_floats(eta), _floats(omega), _floats(eta_d),
                                                         _floats(eta_d_dot))
        (p0, p1, p2), (i0, i1, i2), (d0, d1, d2) = self._gains
        s0, s1, s2 = self._integral
        f0, f1, f2 = _floats(eta_d_ddot)
        # (3.15), (4.41a) plus the feed-forward eta_ddot_d
        tau = [-p0 * e0 - i0 * s0 - d0 * w0 + f0, -p1 * e1 - i1 * s1 - d1 * w1 + f1, -p2 * e2 - i2 * s2 - d2 * w2 + f2]
        if self.mode == "simplified":
            j = self._j
            tau = [j[i][0] * tau[0] + j[i][1] * tau[1] + j[i][2] * tau[2] for i in range(3)]  # tau^b ~ J tau_bar
        # else pd_feedforward: the Section 3.4 inner loop, gains in N m per rad and per rad/s
        l0, l1, l2 = self._torque_limit
        t0, t1, t2 = tau
        limited = [min(max(t0, -l0), l0), min(max(t1, -l1), l1), min(max(t2, -l2), l2)]
        self._saturated = [_sign(t0 - limited[0]), _sign(t1 - limited[1]), _sign(t2 - limited[2])]
        return limited

    def _torque_virtual(self, eta, omega, eta_d, eta_d_dot, eta_d_ddot) -> np.ndarray:
        eta, omega = np.asarray(eta, dtype=float), np.asarray(omega, dtype=float)
        eta_d_ddot = np.asarray(eta_d_ddot, dtype=float)
        e_eta, e_omega = self.errors(eta, omega, eta_d, eta_d_dot)
        pid = -self.kp * e_eta - self.ki * self.integral - self.kd * e_omega  # (3.15), (4.41a)
        tau = self._torque_from_virtual(pid + eta_d_ddot, eta, omega)
        limited = np.clip(tau, -self.torque_limit, self.torque_limit)
        self._saturated = np.sign(tau - limited).tolist()
        return limited

    def _torque_from_virtual(self, accel, eta, omega) -> np.ndarray:
        """Solve tau_bar + E3 eta_ddot_d = W_dot w + W J^-1 (-w x Jw + tau) for tau (Section 3.3.2)."""
        phi, theta, _ = eta
        w_mat = euler_rate_matrix(phi, theta)
        phi_dot, theta_dot, _ = matmul(w_mat, omega)
        sp, cp, tt, ct = math.sin(phi), math.cos(phi), math.tan(theta), math.cos(theta)
        sec2 = 1.0 / (ct * ct)
        # dW/dt from (2.8), differentiating each entry in phi and theta
        w_dot = np.array([
            [0.0, cp * tt * phi_dot + sp * sec2 * theta_dot, -sp * tt * phi_dot + cp * sec2 * theta_dot],
            [0.0, -sp * phi_dot, -cp * phi_dot],
            [0.0, (cp * phi_dot + sp * tt * theta_dot) / ct, (-sp * phi_dot + cp * tt * theta_dot) / ct]])
        omega_dot = solve(w_mat, accel - matmul(w_dot, omega))
        return matmul(self.J, omega_dot) + np.cross(omega, matmul(self.J, omega))
