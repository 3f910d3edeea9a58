"""FMU shell of the Vicon + AHRS measurements (fmus.models.sensors; thesis Sections 2.2 and 3.4)."""
import math

import numpy as np
from pythonfmu.enums import Fmi2Status

from fmus.models.sensors import MeasurementModel
from fmus.shell import FmuShell


class Measurements(FmuShell):
    """Vicon position (sample-and-hold, noise) and filtered-derivative velocity; AHRS angles and rates.

    Inputs p, eta, omega come from the QuadrotorPlant outputs of the same names. Each output depends directly on
    the inputs it measures: at a sample instant the output is the sample of the current input, so under
    Gauss-Seidel the measurement of p(t) is available at t. The one- and two-sample delays of Section 3.4 are
    connection delays in the scenario. Samples fall on t0 + k / rate, taken at the first step boundary at or
    after each instant (a warning, once, when the step does not divide the period).
    """

    description = "Vicon + AHRS measurements of Sections 2.2 and 3.4: noise, bias, sample-and-hold, velocity filter"
    default_step = 0.001
    list_ports = True  # the AHRS samples every step, on floats

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_parameter("vicon_rate", 100.0, "Vicon sample rate [Hz] (up to 200 Hz, Section 2.2)",
                           unit="Hz", min=0.0, exclusive_min=True)
        self.add_array_parameter("position_noise", np.full(3, 1e-3), "Vicon position noise std per axis [m]",
                                 unit="m", min=0.0)
        self.add_parameter("velocity_filter_time_constant", 0.02,
                           "tau of the velocity estimate v = s/(tau s + 1) p at the Vicon rate [s]; 0 = difference",
                           unit="s", min=0.0)
        self.add_array_parameter("v0", np.zeros(3), "velocity estimate at the start time [m/s]", unit="m/s")
        self.add_parameter("ahrs_rate", 0.0, "AHRS sample rate [Hz]; 0 = a sample at every FMU step",
                           unit="Hz", min=0.0)
        self.add_array_parameter("eta_noise", np.full(3, math.radians(0.5)), "AHRS angle noise std [rad]",
                                 unit="rad", min=0.0)
        self.add_array_parameter("omega_noise", np.full(3, 0.01), "AHRS body-rate noise std [rad/s]",
                                 unit="rad/s", min=0.0)
        self.add_array_parameter("eta_bias", np.zeros(3), "constant AHRS angle bias [rad]", unit="rad")
        self.add_array_parameter("omega_bias", np.zeros(3), "constant AHRS body-rate (gyro) bias [rad/s]", unit="rad/s")
        self.add_array_parameter("eta_bias_random_walk", np.zeros(3), "random-walk angle bias [rad/sqrt(s)]",
                                 unit="rad/s0.5", min=0.0)
        self.add_array_parameter("omega_bias_random_walk", np.zeros(3), "random-walk rate bias [rad/s/sqrt(s)]",
                                 unit="rad/s1.5", min=0.0)
        self.add_parameter("noise", True, "master switch: false turns all noise and bias off")
        self.add_parameter("seed", 0, "random seed (the master sets it per component from the scenario seed)", min=0)
        self.add_vector_input("p", 3, "true position in N [m]", unit="m")
        self.add_vector_input("eta", 3, "true roll, pitch, yaw [rad]", unit="rad")
        self.add_vector_input("omega", 3, "true body rates [rad/s]", unit="rad/s")
        self.add_vector_output("p_meas", 3, "Vicon position in N [m]", depends_on=["p"], unit="m")
        self.add_vector_output("v_meas", 3, "velocity estimate in N [m/s]", depends_on=["p"], unit="m/s")
        self.add_vector_output("eta_meas", 3, "AHRS roll, pitch, yaw [rad] (roll, yaw in (-pi, pi])",
                               depends_on=["eta"], unit="rad")
        self.add_vector_output("omega_meas", 3, "AHRS body rates [rad/s]", depends_on=["omega"], unit="rad/s")
        self.add_output("psi_dot_meas", "yaw rate of (2.8) from eta_meas, omega_meas [rad/s]",
                        depends_on=["eta", "omega"], unit="rad/s")
        self.hidden_state = ("model", "start_time")
        self.model = None
        self.start_time = 0.0

    def setup_experiment(self, start_time, stop_time, tolerance):
        self.start_time = float(start_time)

    def initialize(self):
        self.model = MeasurementModel(
            vicon_rate=self.vicon_rate, position_noise=self.position_noise,
            velocity_filter_time_constant=self.velocity_filter_time_constant, v0=self.v0, ahrs_rate=self.ahrs_rate,
            eta_noise=self.eta_noise, omega_noise=self.omega_noise, eta_bias=self.eta_bias,
            omega_bias=self.omega_bias, eta_bias_random_walk=self.eta_bias_random_walk,
            omega_bias_random_walk=self.omega_bias_random_walk, noise=bool(self.noise), seed=int(self.seed))
        for message in self.model.warnings:
            self.log(f"Measurements: {message}", Fmi2Status.warning)
        self.model.start(self.start_time, self.p, self.eta, self.omega)
        self._update_outputs()

    def step(self, current_time, step_size):
        m = self.model
        for message in m.step(current_time + step_size, step_size, self.p, self.eta, self.omega):
            self.log(f"Measurements: {message}", Fmi2Status.warning)
        self._update_outputs(*m.sampled)  # between samples the outputs hold

    def _update_outputs(self, vicon=True, ahrs=True):
        m = self.model
        if vicon:
            self.p_meas[:], self.v_meas[:] = m.p_meas.tolist(), m.v_meas.tolist()
        if ahrs:
            self.eta_meas[:], self.omega_meas[:], self.psi_dot_meas = m.eta_meas, m.omega_meas, m.psi_dot_meas
