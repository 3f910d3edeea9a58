"""FMU shell of the inner loop (fmus.models.attitude_pid)."""
import math

import numpy as np

from fmus.models.attitude_pid import TORQUE_MODES, AttitudePid
from fmus.shell import FmuShell


class AttitudeController(FmuShell):
    """Euler-angle PID inner loop (3.15)/(4.41a); defaults are the Section 3.4 PD gains k_eta = 4, k_omega = 1.2."""

    description = "Inner loop: PID on Euler angles (3.15), yaw PID (4.41a), Section 3.4 PD with feed-forward"
    default_step = 0.001
    list_ports = True  # the model reads and returns floats

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_parameter("torque_mode", "pd_feedforward", "pd_feedforward | simplified | virtual_control",
                           allowed=TORQUE_MODES)
        self.add_array_parameter("J", np.array([0.03, 0.03, 0.05]), "principal moments of inertia [kg m^2]",
                                 unit="kg.m2", min=0.0, exclusive_min=True)
        self.add_array_parameter("kp", np.array([4.0, 4.0, 4.0]), "proportional gains k_p^a (k_eta in Section 3.4)",
                                 min=0.0)
        self.add_array_parameter("ki", np.zeros(3), "integral gains k_i^a", min=0.0)
        self.add_array_parameter("kd", np.array([1.2, 1.2, 1.2]), "derivative gains k_d^a (k_omega in Section 3.4)",
                                 min=0.0)
        self.add_array_parameter("integral_limit", np.zeros(3), "anti-windup clamp of the integral; 0 = none", min=0.0)
        self.add_array_parameter("torque_limit", np.zeros(3), "torque limits [N m]; 0 = none", unit="N.m", min=0.0)
        self.add_vector_input("eta", 3, "measured roll, pitch, yaw [rad]", unit="rad")
        self.add_vector_input("omega", 3, "measured body rates [rad/s]", unit="rad/s")
        self.add_vector_input("eta_d", 3, "reference roll, pitch, yaw [rad]", unit="rad")
        self.add_vector_input("eta_d_dot", 3, "reference Euler rates [rad/s] (yaw from the reference)", unit="rad/s")
        self.add_vector_input("eta_d_ddot", 3, "reference Euler accelerations [rad/s^2] (feed-forward)", unit="rad/s2")
        self.add_vector_output("tau", 3, "body torque tau^b [N m]", depends_on=None, unit="N.m")
        self.hidden_state = ("model",)
        self.model = None

    def initialize(self):
        limit = lambda a: np.where(a > 0, a, math.inf)  # noqa: E731
        self.model = AttitudePid(self.kp, self.ki, self.kd, tuple(self.J), self.torque_mode,
                                 limit(self.integral_limit), limit(self.torque_limit))
        self._update_outputs()

    def step(self, current_time, step_size):
        self.model.advance(step_size, self.eta, self.omega, self.eta_d, self.eta_d_dot)
        self._update_outputs()

    def _update_outputs(self):
        self.tau[:] = self.model.torque_floats(self.eta, self.omega, self.eta_d, self.eta_d_dot, self.eta_d_ddot)
