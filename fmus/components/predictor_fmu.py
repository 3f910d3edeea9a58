"""FMU shell of the synchronization-based predictor (fmus.models.predictor), Section 4.3 for the UAV outer loop."""
from fmus.models.predictor import (
    CONTROL_SOURCES, FMU_COORDINATES, FORMS, KE_4_5_1, KE_TILDE_4_5_1, K_4_5_1_PV, MotionControlPredictor, MotionSample)
from fmus.shell import FmuShell

_SAMPLE_INPUTS = ["p_D", "v_D", "psi", "p_d", "v_d"]  # read at the communication point the outputs describe


class Predictor(FmuShell):
    """Predictor between the delayed Vicon link and the OuterLoop (Figure 4.3); a sampled component.

    Wiring: plant p, v -> p_D, v_D over the delayed connection (D); plant eta[3] -> psi and eta_dot[3] -> psi_dot
    (undelayed, on board); reference p_d, v_d, a_d; OuterLoop u -> u (the applied virtual control u^psi).
    Outputs p_pred, v_pred -> OuterLoop p, v (with the predictor off they equal p_D, v_D); u_correction ->
    OuterLoop u_offset (forms (4.21), (4.25), (4.31); zero for (4.14a)). The OuterLoop must be an N^psi
    controller (npsi_linear or npsi_nested) and get the same yaw (plant eta) as psi here.

    Timing: each step integrates z over [t, t + step] with psi_dot, u and a_d as they were at t (these inputs do
    not feed through, so a Gauss-Seidel master delivers them at t) and the delayed correction of the sample at t;
    it then samples p_D, v_D, psi, p_d, v_d (which feed through: the values at t + step) and computes the
    outputs there. K, Ke, Ke_tilde are in the chosen ``coordinates``; K is used only with ``control_source =
    nominal``.

    ``enabled`` (DLY_PRED_ON) is tunable. On the platform DLY_PRED_ON is a parameter of the mc_delay module that
    "makes the comparison between the performance with and without the predictor very convenient" (Section 2.2.2),
    i.e. it is switched while flying. z keeps being integrated with the applied control while the predictor is
    off, so its error e = z - x obeys (4.15)/(4.22) whatever the controller does and, once the transient of the
    start has died out, switching on hands the OuterLoop a prediction already synchronized with the vehicle
    (freezing z, or restarting it from the delayed measurement, would hand over a stale state and a transient of
    its own). The change takes effect at the next step: the outputs at the communication point of the switch are
    those of the old mode; from the next one on they are those of a run that had the new mode all along (the
    same z).

    Step: the history of z is kept on the grid of the first ``fmi2DoStep`` (no step parameter to keep in sync
    with the host); every later step must have that size (canHandleVariableCommunicationStepSize="false"), and
    ``delay`` (known forms) or ``delay_estimate`` (unknown_delay) must be a multiple of it, checked at the first
    step. The outputs at the start do not depend on the grid (the histories before t0 hold the first sample), so
    they are computed in Initialization Mode on a provisional grid and the model is rebuilt on the host's grid,
    from the same first sample, at the first step.
    """

    constant_step = True

    description = "Synchronization-based predictor for a measurement delay (thesis Section 4.3, (4.14a)-(4.31))"
    default_step = 0.001

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_parameter("form", "known_delay", " | ".join(FORMS) + ": (4.14a) | (4.21) | (4.23)-(4.25) | "
                           "(4.30)-(4.31)", allowed=FORMS)
        self.add_parameter("enabled", True, "predictor on (DLY_PRED_ON); off: p_pred = p_D, v_pred = v_D, "
                           "u_correction = 0. Tunable: a change between steps takes effect at the next step; z is "
                           "integrated while off, so switching on gives a synchronized prediction", tunable=True)
        self.add_parameter("coordinates", "pv", " | ".join(FMU_COORDINATES) + ": x = [p; v] (4.43) | [p + v; v] "
                           "(4.44), errors in N^psi", allowed=FMU_COORDINATES)
        self.add_parameter("control_source", "applied", " | ".join(CONTROL_SOURCES) + ": integrate the applied "
                           "control input u | u(z) = K z", allowed=CONTROL_SOURCES)
        self.add_parameter("delay", 0.2, "known measurement delay D [s] (a multiple of the step)",
                           unit="s", min=0.0)
        self.add_parameter("delay_estimate", 0.18, "delay estimate D0 [s] for unknown_delay (a multiple of "
                           "the step)", unit="s", min=0.0)
        self.add_parameter("lambda_estimate", 1.0, "lambda of (4.11) (its estimate for unknown_lambda); 1 in (4.43)",
                           min=0.0, exclusive_min=True)
        self.add_parameter("mass", 1.6, "vehicle mass m [kg], for the (4.45) mapping of the applied control",
                           unit="kg", min=0.0, exclusive_min=True)
        self.add_parameter("g", 9.8, "gravity [m/s^2], for the (4.45) mapping of the applied control",
                           unit="m/s2", min=0.0, exclusive_min=True)
        self.add_array_parameter("Ke", KE_4_5_1, "K_e of (4.14a), 6 x 6 (default: Section 4.5.1, (4.43))")
        self.add_array_parameter("Ke_tilde", KE_TILDE_4_5_1, "K~_e of (4.21), (4.23), (4.30), 3 x 6 (default: "
                                 "Section 4.5.1, (4.44))")
        self.add_array_parameter("K", K_4_5_1_PV, "nominal gain u(z) = K z for control_source nominal, 3 x 6")
        self.add_vector_input("p_D", 3, "delayed measured position p(t - D) in N [m]", unit="m")
        self.add_vector_input("v_D", 3, "delayed measured velocity v(t - D) in N [m/s]", unit="m/s")
        self.add_input("psi", 0.0, "measured yaw (undelayed) [rad]", unit="rad")
        self.add_input("psi_dot", 0.0, "measured yaw rate chi = psi_dot (undelayed) [rad/s]", unit="rad/s")
        self.add_vector_input("p_d", 3, "reference position in N [m]", unit="m")
        self.add_vector_input("v_d", 3, "reference velocity in N [m/s]", unit="m/s")
        self.add_vector_input("a_d", 3, "reference acceleration in N [m/s^2] (removed from u: u - R_psi^T a_d)",
                              unit="m/s2")
        self.add_vector_input("u", 3, "applied virtual control u^psi (OuterLoop output u) [m/s^2]", unit="m/s2")
        self.add_vector_output("p_pred", 3, "predicted position in N [m] (p_D when off)", depends_on=_SAMPLE_INPUTS,
                               unit="m")
        self.add_vector_output("v_pred", 3, "predicted velocity in N [m/s] (v_D when off)",
                               depends_on=_SAMPLE_INPUTS, unit="m/s")
        self.add_vector_output("u_correction", 3, "-K~_e (z_D - x_D) in N^psi, for the OuterLoop's u_offset "
                               "[m/s^2]", depends_on=_SAMPLE_INPUTS, unit="m/s2")
        self.add_vector_output("z", 6, "prediction state z in the chosen coordinates", depends_on=[])
        self.add_vector_output("prediction_error", 6, "z(t - D) - x_D (z(t - D0) - x_D for unknown_delay)",
                               depends_on=_SAMPLE_INPUTS)
        self.hidden_state = ("model", "first_sample", "grid_step")
        self.model = None
        self.first_sample = None
        self.grid_step = None

    def _build(self, step: float) -> MotionControlPredictor:
        return MotionControlPredictor(
            form=str(self.form), coordinates=str(self.coordinates), delay=float(self.delay),
            delay_estimate=float(self.delay_estimate), lambda_estimate=float(self.lambda_estimate), Ke=self.Ke,
            Ke_tilde=self.Ke_tilde, K=self.K, step=step, enabled=bool(self.enabled),
            control_source=str(self.control_source), mass=float(self.mass), g=float(self.g))

    def initialize(self):
        delay = float(self.delay_estimate if self.form == "unknown_delay" else self.delay)
        self.grid_step = None
        self.first_sample = MotionSample(self.p_D.copy(), self.v_D.copy(), float(self.psi), self.p_d.copy(),
                                         self.v_d.copy())
        self.model = self._build(delay if delay > 0.0 else 1.0)  # provisional grid (class docstring)
        self._write(self.model.start(self.first_sample))

    def retune(self, changed):
        # z, the histories and the error e = z - x do not depend on the mode (the applied control is integrated
        # either way: (4.15)/(4.22) hold whatever the controller), so the switch only changes what the outputs
        # are made of, from the next step on; DLY_PRED_ON switched in flight (Figure 4.4's experiment).
        self.model.enabled = bool(self.enabled)

    def step(self, current_time, step_size):
        self.follow_host_grid(step_size)
        self.model.advance(float(self.psi_dot), self.u, self.a_d)
        self._write(self.model.sample(self._sample()))

    def _sample(self) -> MotionSample:
        return MotionSample(self.p_D, self.v_D, float(self.psi), self.p_d, self.v_d)

    def _write(self, out):
        self.p_pred[:] = out.p_pred
        self.v_pred[:] = out.v_pred
        self.u_correction[:] = out.u_correction
        self.z[:] = out.z
        self.prediction_error[:] = out.prediction_error
