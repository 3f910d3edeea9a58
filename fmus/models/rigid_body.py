"""Quadrotor rigid-body dynamics of Section 2.1 (NED navigation frame N, z down; body frame B, b3 down).

State: position p^n, velocity v^n, attitude quaternion q = [q0, q1, q2, q3] (scalar first, body to N) and body
rates omega^b. The attitude is integrated as a quaternion, which has no singularity, and reported as ZYX Euler
angles eta = [phi, theta, psi] (the thesis' convention, R = Rz(psi) Ry(theta) Rx(phi)). Integration is fixed-step
RK4 with the inputs held over the communication step, so results do not depend on the communication step
beyond that hold.

Ground contact (optional, :class:`Ground`; off in every thesis scenario, which fly without a ground): a flat,
rigid ground at z = ground.z in N, touched by the vehicle's centre of mass (landing gear of no height). It models
  * inelastic contact: a sub-step that ends below the ground ends on it instead, with the downward velocity
    taken out (restitution 0: the vehicle lands, it does not bounce), so the vehicle is never below the ground at
    the end of any RK4 sub-step, whatever the sub-step length;
  * the ground's normal force N = m g + (R F^b + F_ext)_3 >= 0 while the net vertical force without the ground
    points down or is zero: the vehicle stays on the ground until that force points up (thrust, or an external
    force, exceeding the weight), then lifts off and flies on the free dynamics (2.2), (2.6);
  * Coulomb friction mu N against the horizontal velocity while touching, applied per sub-step as an impulse of
    at most mu N dt: a slide decelerates at mu N / m and stops (it is never reversed), and a vehicle at rest stays
    at rest while the horizontal force is at most mu N (stiction);
  * level-out: while touching, the landing gear holds the vehicle level at its heading (roll = pitch = 0, yaw
    kept) with the body rates at zero: the ground's reaction torques are taken as large enough. Tipping over, a
    tilted touch-down on one leg and yaw slip under a yaw torque are not modelled.
At rest on the ground (touching with v = 0) the vehicle is *landed*.
"""
from __future__ import annotations

import math

import numpy as np

from .portable_linalg import inv


class Ground:
    """A flat ground at height ``z`` in N (z down: the vehicle flies at z < ground z) with Coulomb friction
    coefficient ``friction`` (mu >= 0; 0.5 is rubber feet on a hard floor, dry grass about 0.35)."""

    __slots__ = ("z", "friction")

    def __init__(self, z: float = 0.0, friction: float = 0.5):
        if not math.isfinite(z):
            raise ValueError(f"ground_z must be a finite height in N [m], got {z}")
        if not (friction >= 0 and math.isfinite(friction)):
            raise ValueError(f"ground_friction must be a finite coefficient >= 0, got {friction}")
        self.z, self.friction = float(z), float(friction)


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
                 p0=(0.0, 0.0, 0.0), v0=(0.0, 0.0, 0.0), eta0=(0.0, 0.0, 0.0), omega0=(0.0, 0.0, 0.0),
                 ground: Ground | None = None):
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
        self.ground = ground
        #: touching the ground (module docstring, "Ground contact"); never without a ground
        self.contact = False
        if ground is not None:
            self._start_over(ground)

    def _start_over(self, ground: Ground) -> None:
        """Contact at the initial state: none above the ground; on it, level and still (as a vehicle set down)."""
        x = self.x
        if x[2] > ground.z:
            raise ValueError(f"p0[3] = {x[2]!r} is below the ground (ground_z = {ground.z!r}; z points down): start "
                             "on the ground or above it")
        if x[2] == ground.z and x[5] >= 0.0:  # on the ground, not moving up
            phi, theta, _ = self.euler()
            if phi or theta or any(x[10:13]) or x[5]:
                raise ValueError(f"a vehicle that starts on the ground (p0[3] = ground_z = {ground.z!r}) starts level "
                                 f"and still: eta0[1], eta0[2], omega0 and v0[3] must be 0, got roll {phi!r}, pitch "
                                 f"{theta!r} rad, omega0 {x[10:13]}, v0[3] {x[5]!r}")
            self.contact = True

    @property
    def landed(self) -> bool:
        """At rest on the ground: touching, with v = 0 (touching means level and omega = 0 already)."""
        return self.contact and self.x[3] == 0.0 and self.x[4] == 0.0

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
        if self.ground is None:
            for _ in range(n):
                x = _rk4_step(f, x, args, dt, half, sixth)
        else:
            for _ in range(n):
                x = self._step_over_ground(f, x, args, dt, half, sixth)
        self.x = x

    def _step_over_ground(self, f, x: list, args: tuple, dt: float, half: float, sixth: float) -> list:
        """One sub-step with the ground (module docstring, "Ground contact"): in the air the RK4 step of the free
        body, ended on the ground if it ends below; on the ground the contact step, until the net vertical force
        points up."""
        ground = self.ground
        if self.contact:
            rates = f(x, *args)
            if rates[5] >= 0.0:  # (2.2b) without the ground points down (or is zero): the ground carries it
                return _on_the_ground(x, rates, dt, ground)
            self.contact = False  # lift-off: the net force points up
        x = _rk4_step(f, x, args, dt, half, sixth)
        if x[2] > ground.z:
            self.contact = True
            return _touch_down(x, ground.z)
        return x


def _rk4_step(f, x: list, args: tuple, dt: float, half: float, sixth: float) -> list:
    """One classical RK4 step of length dt of x' = f(x, *args), |q| kept at 1. The stages and their sum are written
    out over the 13 states (_rk4_stage, _rk4_sum: half the time of zip comprehensions, the same operations in the
    same order)."""
    k1 = f(x, *args)
    k2 = f(_rk4_stage(x, half, k1), *args)
    k3 = f(_rk4_stage(x, half, k2), *args)
    k4 = f(_rk4_stage(x, dt, k3), *args)
    x = _rk4_sum(x, sixth, k1, k2, k3, k4)
    norm = math.sqrt(x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9])
    x[6], x[7], x[8], x[9] = x[6] / norm, x[7] / norm, x[8] / norm, x[9] / norm
    return x


def _touch_down(x: list, ground_z: float) -> list:
    """Inelastic contact: on the ground, the downward velocity gone, level at the heading, body rates zero."""
    q0, q1, q2, q3 = x[6:10]
    psi = math.atan2(2 * (q1 * q2 + q0 * q3), 1 - 2 * (q2 * q2 + q3 * q3))  # yaw of R (Section 2.1.2)
    return [x[0], x[1], ground_z, x[3], x[4], 0.0, math.cos(0.5 * psi), 0.0, 0.0, math.sin(0.5 * psi),
            0.0, 0.0, 0.0]


def _on_the_ground(x: list, rates: list, dt: float, ground: Ground) -> list:
    """A sub-step on the ground: vertical and rotational motion held by the ground, the horizontal velocity
    changed by the horizontal force (rates[3:5], (2.2b)) and by Coulomb friction mu N, N / m = rates[5]. The
    friction impulse over dt is at most mu N dt: when that is enough to stop the vehicle it stops (stiction
    included: at rest it stays at rest while |F_horizontal| <= mu N), otherwise it takes that much speed off
    against the direction of motion. The position moves with the mean of the velocities at both ends."""
    vx, vy = x[3], x[4]
    wx, wy = vx + dt * rates[3], vy + dt * rates[4]
    brake = ground.friction * rates[5] * dt
    speed = math.sqrt(wx * wx + wy * wy)
    if speed <= brake:
        ux = uy = 0.0
    else:
        keep = 1.0 - brake / speed
        ux, uy = wx * keep, wy * keep
    return [x[0] + 0.5 * dt * (vx + ux), x[1] + 0.5 * dt * (vy + uy), ground.z, ux, uy, 0.0,
            x[6], x[7], x[8], x[9], 0.0, 0.0, 0.0]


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
