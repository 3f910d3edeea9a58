"""The quadrotor plant of Section 2.1 with the options a simulation study switches on one at a time.

Driven by thrust T and body torque tau^b (the thesis' control inputs), or by the four rotor speeds through the
x-configuration mixer (2.7). Options, each off by default: rotor-inertia torques tau_g and tau_r (Section 3.4,
"Unmodelled dynamics"; rotor speeds then come from the inverse mixer when driven by T and tau), body drag
kappa, first-order motor lag with rotor-speed limits, wind (air velocity for the drag, and the angular-rate
disturbance Section 3.4 adds), an external force, and the ideal-attitude mode in which the attitude equals the
commanded [phi_d, theta_d, psi_d] exactly: the outer-loop model the theorems of Chapters 3-5 are proved on.

Ground contact (off by default and in every thesis scenario; the body's ``ground``, fmus.models.rigid_body,
"Ground contact", says what it models: inelastic contact, the normal force until the net vertical force points up,
Coulomb friction, level-out): a vehicle rests on the ground, stays there at idle thrust below its weight, lifts
off when the thrust exceeds it, lands, and falls to the ground and stays when its thrust is cut in flight. A
vehicle that starts on the ground starts with its rotors stopped (at their lowest speed), not at hover speed. On
the ground the gyro reads the body's zero rates: the wind's rate disturbance (Section 3.4) turns a flying vehicle,
not one held by the ground. Not with the ideal-attitude mode, whose attitude is the command whatever touches it.
"""
from __future__ import annotations

import math

import numpy as np

from .portable_linalg import solve
from .rigid_body import RigidBody, euler_rate_matrix, euler_rates, quaternion_from_euler
from .rotors import Rotors

INPUT_MODES = ("thrust_torque", "rotor_speeds")


def _wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def _floats(v) -> list:
    """A new list of the floats of v (the FMU's list ports are copied, never kept)."""
    if v.__class__ is list:
        return v[:]
    return v.tolist() if isinstance(v, np.ndarray) else [float(a) for a in v]


class QuadrotorPlantModel:
    def __init__(self, body: RigidBody, rotors: Rotors, *, input_mode: str = "thrust_torque",
                 rotor_torques: bool = False, drag: float = 0.0, ideal_attitude: bool = False,
                 motor_model: bool = False):
        if input_mode not in INPUT_MODES:
            raise ValueError(f"input_mode {input_mode!r} is not one of {', '.join(INPUT_MODES)}")
        if drag < 0:
            raise ValueError(f"drag_coefficient must be >= 0, got {drag}")
        if ideal_attitude and body.ground is not None:
            raise ValueError("ground_contact needs ideal_attitude = false: the ideal attitude is the command, the "
                             "ground could not level it")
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
        self._rate_disturbance = [0.0, 0.0, 0.0]
        self._eta_dot_ideal = [0.0, 0.0, 0.0]
        if self.uses_rotors:
            # the vehicle starts hovering (Section 3.4: "initially hovering"), its rotors at hover speed; set down
            # on the ground, it starts with them stopped
            self.rotors.speeds = self.rotors.clipped([0.0] * 4) if body.contact else \
                self.rotors.hold_speeds(body.m * body.g)
            self.rotors.mean_speeds = self.rotors.speeds.copy()

    @property
    def rate_disturbance(self) -> np.ndarray:
        return np.array(self._rate_disturbance)

    @property
    def eta_dot_ideal(self) -> np.ndarray:
        return np.array(self._eta_dot_ideal)

    def step(self, h: float, thrust: float, torque, rotor_command, eta_command, force_n, wind_velocity,
             wind_rate) -> None:
        body = self.body
        self._rate_disturbance = _floats(wind_rate)
        if self.ideal_attitude:
            # The attitude follows the command exactly and at once; the Euler rates are those of the held command.
            eta_command = _floats(eta_command)
            previous = body.euler()
            body.x[6:10] = quaternion_from_euler(*eta_command).tolist()
            body.x[10:13] = [0.0, 0.0, 0.0]
            two_pi = 2.0 * math.pi
            self._eta_dot_ideal = [((c - b) + math.pi) % two_pi - math.pi for c, b in zip(eta_command, previous)]
            self._eta_dot_ideal = [d / h for d in self._eta_dot_ideal]
            body.advance(h, thrust, (0.0, 0.0, 0.0), force_n, drag=self.drag, air_velocity_n=wind_velocity)
            return
        thrust, torque, gyro = float(thrust), _floats(torque), 0.0
        if self.uses_rotors:
            r = self.rotors
            if self.input_mode == "rotor_speeds":
                command = _floats(rotor_command)
            else:
                command = r.speeds_for_floats(thrust, *torque)  # inverse of (2.7)
            if self._first_step and r.tau_m == 0.0:
                # the rotors were spinning for the first command already: no start-up impulse in tau_r
                r._speeds = r.clipped(command)
            self._first_step = False
            # the forces see the mean speed over the step (exact without lag, O(h^2) with it)
            thrust, torque, gyro = r.step_floats(command, h, self.rotors_actuate, self.rotor_torques, thrust, torque)
        body.advance_floats(h, thrust, torque, _floats(force_n), gyro, self._rate_disturbance, self.drag,
                            None if wind_velocity is None else _floats(wind_velocity))

    # ---------------------------------------------------------------- measured outputs
    def outputs(self) -> tuple[list, list, tuple, list, list]:
        """(p, v, eta, omega, eta_dot) as floats, the angles computed once: what the FMU publishes each step."""
        body = self.body
        x = body.x
        eta = body.euler()
        if self.ideal_attitude:
            return x[0:3], x[3:6], eta, self._omega_ideal(eta), list(self._eta_dot_ideal)
        if body.contact:  # held by the ground: nothing turns it
            return x[0:3], x[3:6], eta, x[10:13], [0.0, 0.0, 0.0]
        d = self._rate_disturbance
        omega = [x[10] + d[0], x[11] + d[1], x[12] + d[2]]
        return x[0:3], x[3:6], eta, omega, euler_rates(eta[0], eta[1], omega)  # (2.8)

    def _omega_ideal(self, eta) -> list:
        """omega^b = W^-1 eta_dot (2.8) with the Euler rates of the held command."""
        phi, theta = eta[0], eta[1]
        return solve(euler_rate_matrix(phi, theta), np.array(self._eta_dot_ideal)).tolist()

    @property
    def omega(self) -> np.ndarray:
        """Body rates as a rate gyro sees them, wind rate disturbance included."""
        return np.array(self.outputs()[3])

    @property
    def eta_dot(self) -> np.ndarray:
        return np.array(self.outputs()[4])
