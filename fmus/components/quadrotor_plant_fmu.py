"""FMU shell of the quadrotor plant (fmus.models.quadrotor_plant, rigid_body, rotors)."""
import math

import numpy as np
from pythonfmu import Boolean, Fmi2Causality, Fmi2Initial, Fmi2Variability
from pythonfmu.enums import Fmi2Status

from fmus.models.quadrotor_plant import INPUT_MODES, QuadrotorPlantModel
from fmus.models.rigid_body import Ground, RigidBody
from fmus.models.rotors import Rotors
from fmus.shell import FmuShell, ParameterError


class QuadrotorPlant(FmuShell):
    """Quadrotor rigid body (Section 2.1), NED frame, z down; defaults from Table 3.1 with g = 9.8."""

    description = "Quadrotor rigid-body plant of Section 2.1 (NED), optional rotors, drag, wind, ideal attitude, ground"
    default_step = 0.001
    list_ports = True  # the model steps and publishes floats

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_parameter("mass", 1.6, "mass m [kg] (Table 3.1)", unit="kg", min=0.0, exclusive_min=True)
        self.add_array_parameter("J", np.array([0.03, 0.03, 0.05]), "principal moments of inertia [kg m^2] (Table 3.1)",
                                 unit="kg.m2", min=0.0, exclusive_min=True)
        self.add_parameter("g", 9.8, "gravity [m/s^2] (9.8 reproduces the thesis' T_max and M)", unit="m/s2", min=0.0)
        self.add_parameter("arm_length", 0.25, "motor distance l to the centre of mass [m] (Table 3.1)",
                           unit="m", min=0.0, exclusive_min=True)
        self.add_parameter("rotor_inertia", 0.0002, "rotor inertia J_r [kg m^2] (Table 3.1)", unit="kg.m2", min=0.0)
        self.add_parameter("thrust_coefficient", 8.5e-6, "c_f in f_i = c_f Omega_i^2 [N s^2]",
                           unit="N.s2", min=0.0, exclusive_min=True)
        self.add_parameter("torque_ratio", 0.016, "alpha = c_tau / c_f of (2.7) [m]",
                           unit="m", min=0.0, exclusive_min=True)
        self.add_parameter("input_mode", "thrust_torque", "thrust_torque: inputs T, tau; rotor_speeds: Omega[1..4]",
                           allowed=INPUT_MODES)
        self.add_parameter("rotor_inertia_torques", False, "add tau_g and tau_r (Section 3.4 unmodelled dynamics)")
        self.add_parameter("drag_coefficient", 0.0, "kappa of the body drag F_drag [N s/m]; 0 = off",
                           unit="N.s/m", min=0.0)
        self.add_parameter("motor_time_constant", 0.0, "first-order motor lag [s]; 0 = off", unit="s", min=0.0)
        self.add_parameter("rotor_speed_min", 0.0, "rotor speed limit [rad/s]", unit="rad/s", min=0.0)
        self.add_parameter("rotor_speed_max", 0.0, "rotor speed limit [rad/s]; 0 = no limit", unit="rad/s", min=0.0)
        self.add_parameter("ideal_attitude", False, "the attitude follows eta_cmd exactly (outer-loop model)")
        self.add_parameter("ground_contact", False, "a flat ground at z = ground_z: inelastic contact, Coulomb "
                           "friction, held level while touching (fmus.models.rigid_body); false = no ground")
        self.add_parameter("ground_z", 0.0, "height of the ground in N, z down [m] (ground_contact)", unit="m")
        self.add_parameter("ground_friction", 0.5, "Coulomb friction coefficient mu of the ground (ground_contact)",
                           unit="1", min=0.0)
        self.add_parameter("max_substep", 0.001, "longest RK4 sub-step [s]", unit="s", min=0.0, exclusive_min=True)
        self.add_array_parameter("p0", np.zeros(3), "initial position in N [m]", unit="m")
        self.add_array_parameter("v0", np.zeros(3), "initial velocity in N [m/s]", unit="m/s")
        self.add_array_parameter("eta0", np.zeros(3), "initial roll, pitch, yaw [rad]", unit="rad")
        self.add_array_parameter("omega0", np.zeros(3), "initial body rates [rad/s]", unit="rad/s")
        self.add_input("T", 0.0, "thrust along -b3 [N]", unit="N")
        self.add_vector_input("tau", 3, "body torque tau^b [N m]", unit="N.m")
        self.add_vector_input("rotor_speed_cmd", 4, "rotor speed commands [rad/s] (input_mode rotor_speeds)",
                              unit="rad/s")
        self.add_vector_input("eta_cmd", 3, "commanded roll, pitch, yaw [rad] (ideal_attitude)", unit="rad")
        self.add_vector_input("force", 3, "external force in N [N] (disturbance)", unit="N")
        self.add_vector_input("wind_velocity", 3, "air velocity in N [m/s] (drag)", unit="m/s")
        self.add_vector_input("wind_rate", 3, "angular-rate disturbance [rad/s] (Section 3.4 wind)", unit="rad/s")
        self.add_vector_output("p", 3, "position in N [m]", unit="m")
        self.add_vector_output("v", 3, "velocity in N [m/s]", unit="m/s")
        self.add_vector_output("eta", 3, "roll, pitch, yaw [rad]", unit="rad")
        self.add_vector_output("omega", 3, "body rates [rad/s]", unit="rad/s")
        self.add_vector_output("eta_dot", 3, "Euler-angle rates [rad/s] (2.8)", unit="rad/s")
        self.add_vector_output("rotor_speed", 4, "rotor speeds [rad/s] (when simulated)", unit="rad/s")
        self.landed = False
        self._outputs["landed"] = ()
        self.register_variable(Boolean("landed", causality=Fmi2Causality.output,
                                       variability=Fmi2Variability.discrete, initial=Fmi2Initial.calculated,
                                       description="at rest on the ground: touching it, v = 0 (ground_contact)"))
        self.hidden_state = ("model",)
        self.model = None

    def initialize(self):
        if 0.0 < self.rotor_speed_max <= self.rotor_speed_min:
            raise ParameterError("rotor_speed_max", self.rotor_speed_max,
                                 f"must be > rotor_speed_min = {self.rotor_speed_min!r} (or 0: no limit)")
        ground = Ground(self.ground_z, self.ground_friction) if self.ground_contact else None
        body = RigidBody(self.mass, tuple(self.J), self.g, self.max_substep, self.p0, self.v0, self.eta0, self.omega0,
                         ground)
        speed_max = self.rotor_speed_max if self.rotor_speed_max > 0 else math.inf
        rotors = Rotors(self.arm_length, self.thrust_coefficient, self.torque_ratio, self.rotor_inertia,
                        self.motor_time_constant, self.rotor_speed_min, speed_max)
        motor_model = self.motor_time_constant > 0 or self.rotor_speed_max > 0 or self.rotor_speed_min > 0
        self.model = QuadrotorPlantModel(body, rotors, input_mode=self.input_mode,
                                         rotor_torques=bool(self.rotor_inertia_torques),
                                         drag=self.drag_coefficient, ideal_attitude=bool(self.ideal_attitude),
                                         motor_model=motor_model)
        if self.rotor_inertia_torques and self.motor_time_constant == 0 and self.input_mode == "thrust_torque":
            # Without motor dynamics the rotor speeds jump every step and tau_r = J_r sum delta dOmega/dt becomes a
            # momentum kick per step; with the Section 3.4 yaw gains that kick alone destabilises the loop.
            self.log("QuadrotorPlant: rotor_inertia_torques without a motor model (motor_time_constant = 0): "
                     "tau_r is an impulse per communication step; set motor_time_constant (e.g. 0.03 s)",
                     Fmi2Status.warning)
        self._update_outputs()

    def step(self, current_time, step_size):
        self.model.step(step_size, self.T, self.tau, self.rotor_speed_cmd, self.eta_cmd, self.force,
                        self.wind_velocity, self.wind_rate)
        self._update_outputs()

    def _update_outputs(self):
        m = self.model
        self.p[:], self.v[:], self.eta[:], self.omega[:], self.eta_dot[:] = m.outputs()  # floats into the lists
        self.rotor_speed[:] = m.rotors._speeds if m.uses_rotors else (0.0, 0.0, 0.0, 0.0)
        self.landed = m.body.landed
