"""Quadrotor rigid-body dynamics of Section 2.1 (NED navigation frame N, z down; body frame B, b3 down).

State: position p^n, velocity v^n, attitude quaternion q = [q0, q1, q2, q3] (scalar first, body to N) and body
rates omega^b. The attitude is integrated as a quaternion, which has no singularity, and reported as ZYX Euler
angles eta = [phi, theta, psi] (the thesis' convention, R = Rz(psi) Ry(theta) Rx(phi)). Integration is fixed-step
RK4 with the inputs held over the communication step, so results do not depend on the communication step
beyond that hold.
"""
from __future__ import annotations

import math

import numpy as np

N3 = np.array([0.0, 0.0, 1.0])


def rotation_from_quaternion(q: np.ndarray) -> np.ndarray:
    """R (body to N) of a unit quaternion, Section 2.1.2."""
    q0, q1, q2, q3 = q
    return np.array([
        [1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
        [2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1 * q1 + q3 * q3), 2 * (q2 * q3 - q0 * q1)],
        [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)],
    ])


def quaternion_from_euler(phi: float, theta: float, psi: float) -> np.ndarray:
    """Unit quaternion of the ZYX Euler angles (R = Rz(psi) Ry(theta) Rx(phi))."""
    cr, sr = math.cos(phi / 2), math.sin(phi / 2)
    cp, sp = math.cos(theta / 2), math.sin(theta / 2)
    cy, sy = math.cos(psi / 2), math.sin(psi / 2)
    return np.array([cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                     cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy])


def euler_from_rotation(r: np.ndarray) -> np.ndarray:
    """ZYX Euler angles [phi, theta, psi] of R; theta in [-pi/2, pi/2]."""
    theta = -math.asin(max(-1.0, min(1.0, r[2, 0])))
    return np.array([math.atan2(r[2, 1], r[2, 2]), theta, math.atan2(r[1, 0], r[0, 0])])


def euler_rate_matrix(phi: float, theta: float) -> np.ndarray:
    """W of eta_dot = W omega^b (2.8); singular at theta = +-pi/2."""
    sphi, cphi, ttheta, ctheta = math.sin(phi), math.cos(phi), math.tan(theta), math.cos(theta)
    return np.array([[1.0, sphi * ttheta, cphi * ttheta],
                     [0.0, cphi, -sphi],
                     [0.0, sphi / ctheta, cphi / ctheta]])


class RigidBody:
    """Translational (2.2) and rotational (2.6) dynamics with thrust T along -b3 (2.3) and body torque tau^b."""

    def __init__(self, mass: float = 1.6, inertia=(0.03, 0.03, 0.05), g: float = 9.8, max_substep: float = 1e-3,
                 p0=(0.0, 0.0, 0.0), v0=(0.0, 0.0, 0.0), eta0=(0.0, 0.0, 0.0), omega0=(0.0, 0.0, 0.0)):
        if mass <= 0:
            raise ValueError(f"mass must be positive, got {mass}")
        self.m = float(mass)
        self.J = np.diag(inertia) if np.ndim(inertia) == 1 else np.asarray(inertia, dtype=float)
        if self.J.shape != (3, 3) or np.any(np.linalg.eigvalsh(0.5 * (self.J + self.J.T)) <= 0):
            raise ValueError("inertia must be a positive definite 3x3 matrix or three positive moments")
        self.J_inv = np.linalg.inv(self.J)
        self.g = float(g)
        if max_substep <= 0:
            raise ValueError(f"max_substep must be positive, got {max_substep}")
        self.max_substep = float(max_substep)
        self.state = np.concatenate([np.asarray(p0, float), np.asarray(v0, float),
                                     quaternion_from_euler(*eta0), np.asarray(omega0, float)])

    # state slices: p 0:3, v 3:6, q 6:10, omega 10:13
    @property
    def p(self) -> np.ndarray:
        return self.state[0:3]

    @property
    def v(self) -> np.ndarray:
        return self.state[3:6]

    @property
    def q(self) -> np.ndarray:
        return self.state[6:10]

    @property
    def omega(self) -> np.ndarray:
        return self.state[10:13]

    @property
    def rotation(self) -> np.ndarray:
        return rotation_from_quaternion(self.q)

    @property
    def eta(self) -> np.ndarray:
        return euler_from_rotation(self.rotation)

    @property
    def eta_dot(self) -> np.ndarray:
        phi, theta, _ = self.eta
        return euler_rate_matrix(phi, theta) @ self.omega  # (2.8)

    def derivative(self, x: np.ndarray, thrust: float, torque: np.ndarray, force_n: np.ndarray,
                   gyro_momentum: float = 0.0, rate_disturbance: np.ndarray | None = None,
                   drag: float = 0.0, air_velocity_n: np.ndarray | None = None) -> np.ndarray:
        v, q, w = x[3:6], x[6:10], x[10:13]
        r = rotation_from_quaternion(q)
        f_b = np.array([0.0, 0.0, -thrust])  # (2.3)
        if drag:
            # body drag F_drag^b = -[kappa v1^b, kappa v2^b, 0] on the velocity relative to the air (Section 2.1.1)
            v_rel_b = r.T @ (v if air_velocity_n is None else v - air_velocity_n)
            f_b = f_b - drag * np.array([v_rel_b[0], v_rel_b[1], 0.0])
        v_dot = self.g * N3 + (r @ f_b + force_n) / self.m  # (2.2b), with an optional external force in N
        if gyro_momentum:
            # tau_g^b = sum_i delta_i J_r Omega_i [theta_dot, -phi_dot, 0] (Section 2.1.2), Euler rates from (2.8)
            phi, theta = math.atan2(r[2, 1], r[2, 2]), -math.asin(max(-1.0, min(1.0, r[2, 0])))
            phi_dot = w[0] + math.sin(phi) * math.tan(theta) * w[1] + math.cos(phi) * math.tan(theta) * w[2]
            theta_dot = math.cos(phi) * w[1] - math.sin(phi) * w[2]
            torque = torque + gyro_momentum * np.array([theta_dot, -phi_dot, 0.0])
        w_dot = self.J_inv @ (-np.cross(w, self.J @ w) + torque)  # (2.6)
        if rate_disturbance is not None:
            # Section 3.4 adds wind turbulence "as a disturbance to the rotational rates": it turns the attitude
            w = w + rate_disturbance
        q0, q1, q2, q3 = q
        q_dot = 0.5 * np.array([-q1 * w[0] - q2 * w[1] - q3 * w[2],  # quaternion kinematics, Section 2.1.2
                                q0 * w[0] - q3 * w[1] + q2 * w[2],
                                q3 * w[0] + q0 * w[1] - q1 * w[2],
                                -q2 * w[0] + q1 * w[1] + q0 * w[2]])
        return np.concatenate([v, v_dot, q_dot, w_dot])  # (2.2a) p_dot = v

    def advance(self, h: float, thrust: float, torque=(0.0, 0.0, 0.0), force_n=(0.0, 0.0, 0.0), *,
                gyro_momentum: float = 0.0, rate_disturbance=None, drag: float = 0.0, air_velocity_n=None) -> None:
        """Integrate over h with the inputs held, in equal RK4 sub-steps no longer than max_substep."""
        torque = np.asarray(torque, dtype=float)
        force_n = np.asarray(force_n, dtype=float)
        if rate_disturbance is not None:
            rate_disturbance = np.asarray(rate_disturbance, dtype=float)
            if not rate_disturbance.any():
                rate_disturbance = None
        if air_velocity_n is not None:
            air_velocity_n = np.asarray(air_velocity_n, dtype=float)
        args = (thrust, torque, force_n, gyro_momentum, rate_disturbance, drag, air_velocity_n)
        n = max(1, math.ceil(h / self.max_substep - 1e-9))
        dt = h / n
        x = self.state
        f = self.derivative
        for _ in range(n):
            k1 = f(x, *args)
            k2 = f(x + 0.5 * dt * k1, *args)
            k3 = f(x + 0.5 * dt * k2, *args)
            k4 = f(x + dt * k3, *args)
            x = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            x[6:10] /= np.linalg.norm(x[6:10])  # keep |q| = 1 against integration drift
        self.state = x
