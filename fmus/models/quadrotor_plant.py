"""The quadrotor plant of Section 2.1 with the options a simulation study switches on one at a time.

Driven by thrust T and body torque tau^b (the thesis' control inputs), or by the four rotor speeds through the
x-configuration mixer (2.7). Options, each off by default: rotor-inertia torques tau_g and tau_r (Section 3.4,
"Unmodelled dynamics"; rotor speeds then come from the inverse mixer when driven by T and tau), body drag
kappa, first-order motor lag with rotor-speed limits, wind (air velocity for the drag, and the angular-rate
disturbance Section 3.4 adds), an external force, and the ideal-attitude mode in which the attitude equals the
commanded [phi_d, theta_d, psi_d] exactly: the outer-loop model the theorems of Chapters 3-5 are proved on.
"""
from __future__ import annotations

import math

import numpy as np

from .rigid_body import RigidBody, euler_rate_matrix, quaternion_from_euler
from .rotors import Rotors

INPUT_MODES = ("thrust_torque", "rotor_speeds")


def _wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


class QuadrotorPlantModel:
    def __init__(self, body: RigidBody, rotors: Rotors, *, input_mode: str = "thrust_torque",
                 rotor_torques: bool = False, drag: float = 0.0, ideal_attitude: bool = False,
                 motor_model: bool = False):
        if input_mode not in INPUT_MODES:
            raise ValueError(f"input_mode {input_mode!r} is not one of {', '.join(INPUT_MODES)}")
        if drag < 0:
            raise ValueError(f"drag_coefficient must be >= 0, got {drag}")
        self.body, self.rotors = body, rotors
        self.input_mode = input_mode
        self.rotor_torques = rotor_torques
        self.drag = float(drag)
        self.ideal_attitude = ideal_attitude
        # Rotor speeds are simulated when something depends on them. The rotors *produce* the forces only when
        # driven by speeds or when a motor model (lag, limits) is on; driven by T and tau, the commanded T and tau
        # act exactly and the speeds of the inverse mixer only feed tau_g and tau_r, which is how Section 3.4 adds
        # them to the model ("this model error is included in the simulation by including tau_g and tau_r").
        self.uses_rotors = (input_mode == "rotor_speeds" or rotor_torques or motor_model) and not ideal_attitude
        self.rotors_actuate = (input_mode == "rotor_speeds" or motor_model) and not ideal_attitude
        self._first_step = True
        self.rate_disturbance = np.zeros(3)
        self.eta_dot_ideal = np.zeros(3)
        if self.uses_rotors:
            # the vehicle starts hovering (Section 3.4: "initially hovering"), its rotors at hover speed
            self.rotors.speeds = self.rotors.hold_speeds(body.m * body.g)
            self.rotors.mean_speeds = self.rotors.speeds.copy()

    def step(self, h: float, thrust: float, torque, rotor_command, eta_command, force_n, wind_velocity,
             wind_rate) -> None:
        body = self.body
        self.rate_disturbance = np.asarray(wind_rate, dtype=float)
        if self.ideal_attitude:
            # The attitude follows the command exactly and at once; the Euler rates are those of the held command.
            eta_command = np.asarray(eta_command, dtype=float)
            previous = body.eta
            body.state[6:10] = quaternion_from_euler(*eta_command)
            body.state[10:13] = 0.0
            self.eta_dot_ideal = _wrap(eta_command - previous) / h
            body.advance(h, thrust, (0.0, 0.0, 0.0), force_n, drag=self.drag, air_velocity_n=wind_velocity)
            return
        gyro = 0.0
        if self.uses_rotors:
            r = self.rotors
            command = (np.asarray(rotor_command, dtype=float) if self.input_mode == "rotor_speeds"
                       else r.speeds_for(thrust, torque))
            if self._first_step and r.tau_m == 0.0:
                # the rotors were spinning for the first command already: no start-up impulse in tau_r
                r.speeds = np.clip(command, r.speed_min, r.speed_max)
            self._first_step = False
            r.advance(command, h)
            end = r.speeds
            r.speeds = r.mean_speeds  # the mean speed over the step (exact without lag, O(h^2) with it)
            if self.rotors_actuate:
                thrust, torque = r.thrust_and_torque()
            if self.rotor_torques:
                gyro = r.gyroscopic_momentum()
                torque = np.asarray(torque, dtype=float) + r.reaction_torque()
            r.speeds = end
        body.advance(h, thrust, torque, force_n, gyro_momentum=gyro, rate_disturbance=self.rate_disturbance,
                     drag=self.drag, air_velocity_n=wind_velocity)

    # ---------------------------------------------------------------- measured outputs
    @property
    def omega(self) -> np.ndarray:
        """Body rates as a rate gyro sees them, wind rate disturbance included."""
        if self.ideal_attitude:
            phi, theta, _ = self.body.eta
            return np.linalg.solve(euler_rate_matrix(phi, theta), self.eta_dot_ideal)
        return self.body.omega + self.rate_disturbance

    @property
    def eta_dot(self) -> np.ndarray:
        if self.ideal_attitude:
            return self.eta_dot_ideal.copy()
        phi, theta, _ = self.body.eta
        return euler_rate_matrix(phi, theta) @ self.omega  # (2.8)
