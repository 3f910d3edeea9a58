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

from .portable_linalg import inv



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


def euler_rates(phi: float, theta: float, omega) -> list:
    """eta_dot = W omega^b (2.8) on floats, W of :func:`euler_rate_matrix`."""
    sphi, cphi, ttheta, ctheta = math.sin(phi), math.cos(phi), math.tan(theta), math.cos(theta)
    wx, wy, wz = omega
    return [wx + sphi * ttheta * wy + cphi * ttheta * wz, cphi * wy - sphi * wz,
            sphi / ctheta * wy + cphi / ctheta * wz]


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
        self.J_inv = inv(self.J)
        self._j, self._j_inv = self.J.tolist(), self.J_inv.tolist()
        self._diagonal = not np.any(self.J - np.diag(np.diag(self.J))) and not np.any(
            self.J_inv - np.diag(np.diag(self.J_inv)))
        self._j_diag, self._j_inv_diag = np.diag(self.J).tolist(), np.diag(self.J_inv).tolist()
        self.g = float(g)
        if max_substep <= 0:
            raise ValueError(f"max_substep must be positive, got {max_substep}")
        self.max_substep = float(max_substep)
        # the state as 13 Python floats: the per-step path works on floats (numpy on 3-vectors costs more than the
        # arithmetic); the properties below give callers numpy copies
        self.x = [float(a) for a in p0] + [float(a) for a in v0] + quaternion_from_euler(*eta0).tolist() + \
            [float(a) for a in omega0]

    # state: p 0:3, v 3:6, q 6:10, omega 10:13
    @property
    def state(self) -> np.ndarray:
        return np.array(self.x)

    @state.setter
    def state(self, value) -> None:
        self.x = np.asarray(value, dtype=float).reshape(13).tolist()

    @property
    def p(self) -> np.ndarray:
        return np.array(self.x[0:3])

    @property
    def v(self) -> np.ndarray:
        return np.array(self.x[3:6])

    @property
    def q(self) -> np.ndarray:
        return np.array(self.x[6:10])

    @property
    def omega(self) -> np.ndarray:
        return np.array(self.x[10:13])

    @property
    def rotation(self) -> np.ndarray:
        return rotation_from_quaternion(self.q)

    def euler(self) -> tuple[float, float, float]:
        """ZYX Euler angles (phi, theta, psi) as floats: :func:`euler_from_rotation` of the rotation."""
        q0, q1, q2, q3 = self.x[6:10]
        # the entries of R (Section 2.1.2) that the angles need
        r00, r10 = 1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 + q0 * q3)
        r20, r21, r22 = 2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)
        return math.atan2(r21, r22), -math.asin(max(-1.0, min(1.0, r20))), math.atan2(r10, r00)

    @property
    def eta(self) -> np.ndarray:
        return np.array(self.euler())

    @property
    def eta_dot(self) -> np.ndarray:
        phi, theta, _ = self.euler()
        return np.array(euler_rates(phi, theta, self.x[10:13]))  # (2.8)

    def derivative(self, x, thrust: float, torque, force_n, gyro_momentum: float = 0.0, rate_disturbance=None,
                   drag: float = 0.0, air_velocity_n=None) -> list[float]:
        """State derivative, written with plain floats: for 13 states this is several times faster than numpy."""
        px, py, pz, vx, vy, vz, q0, q1, q2, q3, wx, wy, wz = x
        # R (body to N) from the quaternion, Section 2.1.2: its third column carries the thrust (2.3)
        r02, r12, r22 = 2 * (q1 * q3 + q0 * q2), 2 * (q2 * q3 - q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)
        fb3 = -thrust  # (2.3)
        m = self.m
        if drag:
            r00, r01 = 1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 - q0 * q3)
            r10, r11 = 2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1 * q1 + q3 * q3)
            r20, r21 = 2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1)
            # body drag F_drag^b = -[kappa v1^b, kappa v2^b, 0] on the velocity relative to the air (Section 2.1.1)
            ax, ay, az = (vx, vy, vz) if air_velocity_n is None else (
                vx - air_velocity_n[0], vy - air_velocity_n[1], vz - air_velocity_n[2])
            fb1 = 0.0 - drag * (r00 * ax + r10 * ay + r20 * az)
            fb2 = 0.0 - drag * (r01 * ax + r11 * ay + r21 * az)
            # (2.2b) m v_dot = m g n3 + R F^b, plus an optional external force in N
            ax = (r00 * fb1 + r01 * fb2 + r02 * fb3 + force_n[0]) / m
            ay = (r10 * fb1 + r11 * fb2 + r12 * fb3 + force_n[1]) / m
            az = self.g + (r20 * fb1 + r21 * fb2 + r22 * fb3 + force_n[2]) / m
        else:
            # (2.2b) with F^b = [0, 0, -T]: the same sums without their zero terms
            ax = (r02 * fb3 + force_n[0]) / m
            ay = (r12 * fb3 + force_n[1]) / m
            az = self.g + (r22 * fb3 + force_n[2]) / m
        t1, t2, t3 = torque[0], torque[1], torque[2]
        if gyro_momentum:
            # tau_g^b = sum_i delta_i J_r Omega_i [theta_dot, -phi_dot, 0] (Section 2.1.2), Euler rates from (2.8)
            r20, r21 = 2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1)
            phi, theta = math.atan2(r21, r22), -math.asin(max(-1.0, min(1.0, r20)))
            sp, cp, tt = math.sin(phi), math.cos(phi), math.tan(theta)
            t1 += gyro_momentum * (cp * wy - sp * wz)
            t2 -= gyro_momentum * (wx + sp * tt * wy + cp * tt * wz)
        if self._diagonal:
            # (2.6) J w_dot = -w x Jw + tau with J diagonal (the thesis' J, Table 3.1)
            j1, j2, j3 = self._j_diag
            hx, hy, hz = j1 * wx, j2 * wy, j3 * wz
            i1, i2, i3 = self._j_inv_diag
            dwx, dwy, dwz = (i1 * (t1 - (wy * hz - wz * hy)), i2 * (t2 - (wz * hx - wx * hz)),
                             i3 * (t3 - (wx * hy - wy * hx)))
        else:
            j = self._j
            hx, hy, hz = j[0][0] * wx + j[0][1] * wy + j[0][2] * wz, j[1][0] * wx + j[1][1] * wy + j[1][2] * wz, \
                j[2][0] * wx + j[2][1] * wy + j[2][2] * wz
            # (2.6) J w_dot = -w x Jw + tau
            c1, c2, c3 = t1 - (wy * hz - wz * hy), t2 - (wz * hx - wx * hz), t3 - (wx * hy - wy * hx)
            ji = self._j_inv
            dwx, dwy, dwz = ji[0][0] * c1 + ji[0][1] * c2 + ji[0][2] * c3, \
                ji[1][0] * c1 + ji[1][1] * c2 + ji[1][2] * c3, ji[2][0] * c1 + ji[2][1] * c2 + ji[2][2] * c3
        if rate_disturbance is not None:
            # Section 3.4 adds wind turbulence "as a disturbance to the rotational rates": it turns the attitude
            wx, wy, wz = wx + rate_disturbance[0], wy + rate_disturbance[1], wz + rate_disturbance[2]
        # quaternion kinematics q_dot = 1/2 q (x) [0, w], Section 2.1.2; (2.2a) p_dot = v
        return [vx, vy, vz, ax, ay, az,
                0.5 * (-q1 * wx - q2 * wy - q3 * wz), 0.5 * (q0 * wx - q3 * wy + q2 * wz),
                0.5 * (q3 * wx + q0 * wy - q1 * wz), 0.5 * (-q2 * wx + q1 * wy + q0 * wz),
                dwx, dwy, dwz]

    def advance(self, h: float, thrust: float, torque=(0.0, 0.0, 0.0), force_n=(0.0, 0.0, 0.0), *,
                gyro_momentum: float = 0.0, rate_disturbance=None, drag: float = 0.0, air_velocity_n=None) -> None:
        """Integrate over h with the inputs held, in equal RK4 sub-steps no longer than max_substep."""
        if rate_disturbance is not None:
            rate_disturbance = [float(d) for d in rate_disturbance]
        self.advance_floats(h, float(thrust), [float(t) for t in torque], [float(f) for f in force_n],
                            float(gyro_momentum), rate_disturbance, float(drag),
                            None if air_velocity_n is None else [float(a) for a in air_velocity_n])

    def advance_floats(self, h: float, thrust: float, torque: list, force_n: list, gyro_momentum: float,
                       rate_disturbance: list | None, drag: float, air_velocity_n: list | None) -> None:
        """:meth:`advance` with every input already a float (3-lists): the per-step path of the plant."""
        if rate_disturbance is not None and not any(rate_disturbance):
            rate_disturbance = None
        args = (thrust, torque, force_n, gyro_momentum, rate_disturbance, drag, air_velocity_n)
        n = max(1, math.ceil(h / self.max_substep - 1e-9))
        dt = h / n
        half, sixth = 0.5 * dt, dt / 6.0
        x = self.x
        f = self.derivative
        for _ in range(n):
            # classical RK4; the stages and their sum are written out over the 13 states (_rk4_stage, _rk4_sum:
            # half the time of zip comprehensions, the same operations in the same order)
            k1 = f(x, *args)
            k2 = f(_rk4_stage(x, half, k1), *args)
            k3 = f(_rk4_stage(x, half, k2), *args)
            k4 = f(_rk4_stage(x, dt, k3), *args)
            x = _rk4_sum(x, sixth, k1, k2, k3, k4)
            norm = math.sqrt(x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9])
            x[6], x[7], x[8], x[9] = x[6] / norm, x[7] / norm, x[8] / norm, x[9] / norm  # keep |q| = 1
        self.x = x


def _rk4_stage(x: list, a: float, k: list) -> list:
    """x + a k over the 13 states."""
    return [x[0] + a * k[0], x[1] + a * k[1], x[2] + a * k[2], x[3] + a * k[3], x[4] + a * k[4], x[5] + a * k[5],
            x[6] + a * k[6], x[7] + a * k[7], x[8] + a * k[8], x[9] + a * k[9], x[10] + a * k[10],
            x[11] + a * k[11], x[12] + a * k[12]]


def _rk4_sum(x: list, s: float, k1: list, k2: list, k3: list, k4: list) -> list:
    """x + s (k1 + 2 k2 + 2 k3 + k4) over the 13 states."""
    return [x[0] + s * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
            x[1] + s * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
            x[2] + s * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2]),
            x[3] + s * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3]),
            x[4] + s * (k1[4] + 2.0 * k2[4] + 2.0 * k3[4] + k4[4]),
            x[5] + s * (k1[5] + 2.0 * k2[5] + 2.0 * k3[5] + k4[5]),
            x[6] + s * (k1[6] + 2.0 * k2[6] + 2.0 * k3[6] + k4[6]),
            x[7] + s * (k1[7] + 2.0 * k2[7] + 2.0 * k3[7] + k4[7]),
            x[8] + s * (k1[8] + 2.0 * k2[8] + 2.0 * k3[8] + k4[8]),
            x[9] + s * (k1[9] + 2.0 * k2[9] + 2.0 * k3[9] + k4[9]),
            x[10] + s * (k1[10] + 2.0 * k2[10] + 2.0 * k3[10] + k4[10]),
            x[11] + s * (k1[11] + 2.0 * k2[11] + 2.0 * k3[11] + k4[11]),
            x[12] + s * (k1[12] + 2.0 * k2[12] + 2.0 * k3[12] + k4[12])]
