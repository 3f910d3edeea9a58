"""FMU shell of the image-based visual-servoing outer loop (fmus.models.ibvs), thesis Section 4.4.2 / 4.5.2."""
import numpy as np

from fmus.models.ibvs import IbvsControllerModel, IbvsInputs
from fmus.models.predictor import KE_TILDE_4_5_2, K_4_5_2_IMAGE
from fmus.shell import FmuShell

_SAMPLE = ["q", "features_valid", "alpha", "v", "eta", "psi_dot"]


class IbvsController(FmuShell):
    """IBVS outer loop on the virtual-camera image moments, (4.46)-(4.47), u = K (x - x*), K = [2I, -I], with the
    unknown-lambda predictor (4.23)-(4.25) (conventions, lost-feature behaviour: fmus/models/ibvs.py).

    Wiring: Camera q, features_valid, alpha -> q, features_valid, alpha over the delayed camera link (delay D =
    ``delay``, a multiple of the step); Measurements v_meas (or plant v) -> v (undelayed: the
    controller delays it internally to t - D unless ``velocity_delayed``); plant eta -> eta, eta_dot[3] ->
    psi_dot (undelayed). Outputs T, phi_d, theta_d -> AttitudeController, psi_d_out -> its yaw reference (the yaw
    at which alpha = alpha*). ``q_star``, ``alpha_star``: the Camera's outputs q_star, alpha_star (defaults:
    Section 4.5.2).

    Features lost (features_valid < 0.5): mode = 1, phi_d = theta_d = 0, T = m g, psi_d_out held, u = 0; the
    predictor restarts from the measurement when they return. Timing as the Predictor FMU: each step integrates
    z over [t, t + step] with the control and psi_dot held from t, then samples the inputs at t + step. The
    step is that of the first ``fmi2DoStep``, constant from then on, as in the Predictor FMU (the delay is checked
    against it at the first step).
    """

    constant_step = True

    description = "IBVS outer loop with the unknown-lambda predictor (thesis Section 4.4.2, (4.46)-(4.47), (4.23))"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_array_parameter("q_star", np.array([-0.1, 0.0, 1.0]), "desired features q* (Camera q_star; "
                                 "default Section 4.5.2)", unit="1")
        self.add_parameter("alpha_star", 0.884095943322389, "desired object orientation alpha* [rad] (Camera "
                           "alpha_star; default Section 4.5.2)", unit="rad")
        self.add_array_parameter("K", K_4_5_2_IMAGE, "u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])")
        self.add_array_parameter("Ke_tilde", KE_TILDE_4_5_2, "K~_e of (4.25), 3 x 6 (default: printed, Section "
                                 "4.5.2)")
        self.add_parameter("predictor_enabled", True, "predictor (4.23)-(4.25) on; off: u = K (x_D - x*). Tunable: "
                           "a change takes effect at the next step; z runs while off (synchronized when switched "
                           "on)", tunable=True)
        self.add_parameter("delay", 0.2, "camera-link delay D [s] (a multiple of the step)", unit="s", min=0.0)
        self.add_parameter("lambda_estimate", 1.05, "lambda^ = estimate of 1/z* (Section 4.5.2: upper bound 1.05)",
                           unit="1/m", min=0.0, exclusive_min=True)
        self.add_parameter("velocity_delayed", False, "the velocity input is already delayed by D")
        self.add_parameter("mass", 1.6, "vehicle mass m [kg] (4.45)", unit="kg", min=0.0, exclusive_min=True)
        self.add_parameter("g", 9.8, "gravity [m/s^2] (4.45)", unit="m/s2", min=0.0, exclusive_min=True)
        self.add_vector_input("q", 3, "image-moment features q(t - D) (Camera q, delayed link)", unit="1")
        self.add_input("features_valid", 1.0, "1: q, alpha valid (Camera features_valid, delayed link)", unit="1")
        self.add_input("alpha", 0.0, "object orientation alpha(t - D) [rad] (Camera alpha, delayed link)", unit="rad")
        self.add_vector_input("v", 3, "velocity in N [m/s] (Measurements v_meas or plant v)", unit="m/s")
        self.add_vector_input("eta", 3, "roll, pitch, yaw [rad] (plant eta)", unit="rad")
        self.add_input("psi_dot", 0.0, "yaw rate [rad/s] (plant eta_dot[3])", unit="rad/s")
        self.add_output("T", "thrust [N] (4.45a)", depends_on=_SAMPLE, unit="N")
        self.add_output("phi_d", "roll reference [rad] (4.45b)", depends_on=_SAMPLE, unit="rad")
        self.add_output("theta_d", "pitch reference [rad] (4.45c)", depends_on=_SAMPLE, unit="rad")
        self.add_output("psi_d_out", "yaw reference from alpha [rad]", depends_on=_SAMPLE, unit="rad")
        self.add_vector_output("u", 3, "virtual control u^v = u^psi [m/s^2]", depends_on=_SAMPLE, unit="m/s2")
        self.add_output("mode", "0 servoing, 1 features lost", depends_on=_SAMPLE)
        self.add_vector_output("z", 6, "predictor state z in x = [q - v^v; v^v]", depends_on=_SAMPLE)
        self.hidden_state = ("model", "first_sample", "grid_step")
        self.model = None
        self.first_sample = None
        self.grid_step = None

    def _build(self, step: float) -> IbvsControllerModel:
        return IbvsControllerModel(
            self.q_star, float(self.alpha_star), K=self.K, Ke_tilde=self.Ke_tilde, delay=float(self.delay),
            lambda_estimate=float(self.lambda_estimate), predictor_enabled=bool(self.predictor_enabled),
            velocity_delayed=bool(self.velocity_delayed), step=step, mass=float(self.mass), g=float(self.g))

    def initialize(self):
        # The outputs at the start do not depend on the grid (the histories hold the first sample): a provisional
        # grid until the first do_step, which rebuilds the model on the host's step from the same first sample.
        self.grid_step = None
        self.first_sample = self._sample()
        self.model = self._build(float(self.delay) if self.delay > 0.0 else 1.0)
        self._write(self.model.start(self.first_sample))

    def retune(self, changed):
        self.model.enabled = bool(self.predictor_enabled)  # z runs either way (fmus/models/ibvs.py)

    def step(self, current_time, step_size):
        self.follow_host_grid(step_size)
        self._write(self.model.step(self._sample()))

    def _sample(self):
        return IbvsInputs(self.q.copy(), self.features_valid >= 0.5, float(self.alpha), self.v.copy(),
                          float(self.eta[2]), float(self.psi_dot))

    def _write(self, out):
        self.T, self.phi_d, self.theta_d, self.psi_d_out = out.T, out.phi_d, out.theta_d, out.psi_d
        self.u[:] = out.u
        self.mode = float(out.mode)
        self.z[:] = out.z
