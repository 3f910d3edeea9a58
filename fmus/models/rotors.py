"""Rotors of the x-configuration quadrotor, Section 2.1.2: thrust/torque mixer (2.7), its inverse, motor lag,
and the rotor-inertia torques tau_g and tau_r the thesis adds in simulation (Section 3.4, "Unmodelled dynamics").

Rotor i produces f_i = c_f Omega_i^2 along -b3 and a drag torque c_tau Omega_i^2 about b3 whose sign delta_i is
+1 for the counter-clockwise rotors 3, 4 and -1 for rotors 1, 2, as the third row of (2.7) implies.
c_f and c_tau are not given in the thesis; the defaults (c_f = 8.5e-6 N s^2, c_tau/c_f = 0.016 m) are typical of
a 1.6 kg quadrotor and put hover near 680 rad/s. Both are parameters.
"""
from __future__ import annotations

import math

import numpy as np

from .portable_linalg import inv

DELTA = np.array([-1.0, -1.0, 1.0, 1.0])  # drag-torque sign of each rotor, from the third row of (2.7)


def mixer_matrix(arm_length: float, alpha: float) -> np.ndarray:
    """[T, tau1, tau2, tau3] = M f for rotor thrusts f, (2.7) with alpha_i = alpha for all rotors."""
    a = arm_length / math.sqrt(2.0)
    return np.array([[1.0, 1.0, 1.0, 1.0],
                     [-a, a, a, -a],  # (2.7) first row: (f2 + f3 - f1 - f4) l / sqrt 2
                     [a, -a, a, -a],  # (2.7) second row: (f1 + f3 - f2 - f4) l / sqrt 2
                     [-alpha, -alpha, alpha, alpha]])  # (2.7) third row: alpha3 f3 + alpha4 f4 - alpha1 f1 - alpha2 f2


class Rotors:
    """Rotor speeds as a state (with optional first-order motor lag and speed limits) and the forces they make."""

    def __init__(self, arm_length: float = 0.25, thrust_coefficient: float = 8.5e-6, torque_ratio: float = 0.016,
                 rotor_inertia: float = 2e-4, time_constant: float = 0.0, speed_min: float = 0.0,
                 speed_max: float = math.inf, initial_speeds=None):
        if thrust_coefficient <= 0:
            raise ValueError(f"thrust_coefficient must be positive, got {thrust_coefficient}")
        if time_constant < 0 or speed_min < 0 or speed_max <= speed_min:
            raise ValueError(f"need motor_time_constant >= 0 and 0 <= rotor_speed_min < rotor_speed_max, got "
                             f"{time_constant}, {speed_min}, {speed_max}")
        self.c_f = float(thrust_coefficient)
        self.mix = mixer_matrix(arm_length, torque_ratio)
        self.unmix = inv(self.mix)
        self._mix, self._unmix = self.mix.tolist(), self.unmix.tolist()
        self.J_r = float(rotor_inertia)
        self.tau_m = float(time_constant)
        self.speed_min, self.speed_max = float(speed_min), float(speed_max)
        # speeds, their step means and accelerations as lists of floats (the per-step path); the properties below
        # give callers numpy copies
        self._speeds = [0.0] * 4 if initial_speeds is None else [float(a) for a in initial_speeds]
        self._accelerations = [0.0] * 4
        self._mean_speeds = list(self._speeds)

    @property
    def speeds(self) -> np.ndarray:
        return np.array(self._speeds)

    @speeds.setter
    def speeds(self, value) -> None:
        self._speeds = np.asarray(value, dtype=float).reshape(4).tolist()

    @property
    def mean_speeds(self) -> np.ndarray:
        return np.array(self._mean_speeds)

    @mean_speeds.setter
    def mean_speeds(self, value) -> None:
        self._mean_speeds = np.asarray(value, dtype=float).reshape(4).tolist()

    @property
    def accelerations(self) -> np.ndarray:
        return np.array(self._accelerations)

    def speeds_for(self, thrust: float, torque) -> np.ndarray:
        """Inverse mixer: rotor speeds that produce (T, tau^b); negative thrusts are clipped to zero."""
        return np.array(self.speeds_for_floats(float(thrust), *(float(t) for t in torque[:3])))

    def speeds_for_floats(self, thrust: float, t1: float, t2: float, t3: float) -> list:
        """:meth:`speeds_for` on floats: f = M^-1 [T, tau] (2.7), Omega_i = sqrt(f_i / c_f)."""
        c_f, sqrt = self.c_f, math.sqrt
        (a0, b0, c0, d0), (a1, b1, c1, d1), (a2, b2, c2, d2), (a3, b3, c3, d3) = self._unmix  # written out: per step
        return [sqrt(max(a0 * thrust + b0 * t1 + c0 * t2 + d0 * t3, 0.0) / c_f),
                sqrt(max(a1 * thrust + b1 * t1 + c1 * t2 + d1 * t3, 0.0) / c_f),
                sqrt(max(a2 * thrust + b2 * t1 + c2 * t2 + d2 * t3, 0.0) / c_f),
                sqrt(max(a3 * thrust + b3 * t1 + c3 * t2 + d3 * t3, 0.0) / c_f)]

    def hold_speeds(self, thrust: float) -> np.ndarray:
        return self.speeds_for(thrust, (0.0, 0.0, 0.0))

    def clipped(self, command) -> list:
        lo, hi = self.speed_min, self.speed_max
        return [min(max(float(c), lo), hi) for c in command]

    def advance(self, command, h: float) -> None:
        """Move the speeds toward the (limited) command over h: exact first-order lag, or at once without lag."""
        target = self.clipped(command)
        before = self._speeds
        if self.tau_m > 0.0:
            decay = math.exp(-h / self.tau_m)
            ratio = self.tau_m / h
            self._speeds = [t + (b - t) * decay for t, b in zip(target, before)]
            # the exact mean of the exponential approach over the step: what the forces see on average
            self._mean_speeds = [t + (b - t) * ratio * (1.0 - decay) for t, b in zip(target, before)]
        else:
            self._speeds = target
            self._mean_speeds = list(target)
        # the mean acceleration over the step drives the reaction torque tau_r
        self._accelerations = [(s - b) / h for s, b in zip(self._speeds, before)]

    def thrust_and_torque_floats(self, speeds=None) -> tuple[float, list]:
        """(T, [tau1, tau2, tau3]) of the speeds (default: the current ones) through f_i = c_f Omega_i^2 and (2.7)."""
        c_f = self.c_f
        f0, f1, f2, f3 = (c_f * (w * w) for w in (self._speeds if speeds is None else speeds))
        out = [a * f0 + b * f1 + c * f2 + d * f3 for a, b, c, d in self._mix]
        return out[0], out[1:]

    def thrust_and_torque(self) -> tuple[float, np.ndarray]:
        """(T, tau_f^b) produced by the current speeds, through f_i = c_f Omega_i^2 and (2.7)."""
        thrust, torque = self.thrust_and_torque_floats()
        return thrust, np.array(torque)

    def gyroscopic_momentum(self, speeds=None) -> float:
        """sum_i delta_i J_r Omega_i: tau_g^b = h [theta_dot, -phi_dot, 0] (Section 2.1.2)."""
        w0, w1, w2, w3 = self._speeds if speeds is None else speeds
        return self.J_r * (-w0 - w1 + w2 + w3)  # delta = DELTA

    def reaction_torque_z(self) -> float:
        """tau_r^b = sum_i delta_i J_r Omega_i_dot b3 (Section 2.1.2): its b3 component."""
        a0, a1, a2, a3 = self._accelerations
        return self.J_r * (-a0 - a1 + a2 + a3)  # delta = DELTA

    def reaction_torque(self) -> np.ndarray:
        """tau_r^b = sum_i delta_i J_r Omega_i_dot b3 (Section 2.1.2)."""
        return np.array([0.0, 0.0, self.reaction_torque_z()])

    def step_floats(self, command: list, h: float, actuate: bool, torques: bool, thrust: float, torque: list):
        """One plant step of the rotors on floats: :meth:`advance` to the command, then what the body sees.

        Returns (T, tau, sum_i delta_i J_r Omega_i): T and tau from the mean speeds over the step through (2.7)
        when ``actuate`` (else the given ones), tau_r^b added and the gyroscopic momentum of tau_g^b when
        ``torques`` (else 0). The same operations as advance, thrust_and_torque, gyroscopic_momentum and
        reaction_torque, without the lists in between.
        """
        lo, hi, before = self.speed_min, self.speed_max, self._speeds
        c0, c1, c2, c3 = command
        c0, c1, c2, c3 = min(max(c0, lo), hi), min(max(c1, lo), hi), min(max(c2, lo), hi), min(max(c3, lo), hi)
        b0, b1, b2, b3 = before
        if self.tau_m > 0.0:
            decay = math.exp(-h / self.tau_m)
            ratio = self.tau_m / h
            e0, e1, e2, e3 = c0 + (b0 - c0) * decay, c1 + (b1 - c1) * decay, c2 + (b2 - c2) * decay, \
                c3 + (b3 - c3) * decay
            # the exact mean of the exponential approach over the step: what the forces see on average
            rest = 1.0 - decay
            m0, m1, m2, m3 = c0 + (b0 - c0) * ratio * rest, c1 + (b1 - c1) * ratio * rest, \
                c2 + (b2 - c2) * ratio * rest, c3 + (b3 - c3) * ratio * rest
        else:
            e0, e1, e2, e3 = m0, m1, m2, m3 = c0, c1, c2, c3
        self._speeds = [e0, e1, e2, e3]
        self._mean_speeds = [m0, m1, m2, m3]
        # the mean acceleration over the step drives the reaction torque tau_r
        a0, a1, a2, a3 = (e0 - b0) / h, (e1 - b1) / h, (e2 - b2) / h, (e3 - b3) / h
        self._accelerations = [a0, a1, a2, a3]
        if actuate:
            c_f = self.c_f
            f0, f1, f2, f3 = c_f * (m0 * m0), c_f * (m1 * m1), c_f * (m2 * m2), c_f * (m3 * m3)
            (p0, p1, p2, p3), (q0, q1, q2, q3), (r0, r1, r2, r3), (s0, s1, s2, s3) = self._mix
            thrust = p0 * f0 + p1 * f1 + p2 * f2 + p3 * f3  # (2.7)
            torque = [q0 * f0 + q1 * f1 + q2 * f2 + q3 * f3, r0 * f0 + r1 * f1 + r2 * f2 + r3 * f3,
                      s0 * f0 + s1 * f1 + s2 * f2 + s3 * f3]
        if not torques:
            return thrust, torque, 0.0
        j_r = self.J_r
        # tau_r^b = sum_i delta_i J_r Omega_i_dot b3 and tau_g's momentum, delta = DELTA
        return thrust, [torque[0] + 0.0, torque[1] + 0.0, torque[2] + j_r * (-a0 - a1 + a2 + a3)], \
            j_r * (-m0 - m1 + m2 + m3)
