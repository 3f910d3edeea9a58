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
    ``delay``, a multiple of ``communication_step``); Measurements v_meas (or plant v) -> v (undelayed: the
    controller delays it internally to t - D unless ``velocity_delayed``); plant eta -> eta, eta_dot[3] ->
    psi_dot (undelayed). Outputs T, phi_d, theta_d -> AttitudeController, psi_d_out -> its yaw reference (the yaw
    at which alpha = alpha*). ``q_star``, ``alpha_star``: the Camera's outputs q_star, alpha_star (defaults:
    Section 4.5.2).

    Features lost (features_valid < 0.5): mode = 1, phi_d = theta_d = 0, T = m g, psi_d_out held, u = 0; the
    predictor restarts from the measurement when they return. Timing as the Predictor FMU: each step integrates
    z over [t, t + step] with the control and psi_dot held from t, then samples the inputs at t + step.
    """

    description = "IBVS outer loop with the unknown-lambda predictor (thesis Section 4.4.2, (4.46)-(4.47), (4.23))"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_array_parameter("q_star", np.array([-0.1, 0.0, 1.0]), "desired features q* (Camera q_star; "
                                 "default Section 4.5.2)")
        self.add_parameter("alpha_star", 0.884095943322389, "desired object orientation alpha* [rad] (Camera "
                           "alpha_star; default Section 4.5.2)")
        self.add_array_parameter("K", K_4_5_2_IMAGE, "u = K (x - x*), x = [q - v^v; v^v] (Section 4.5.2: [2I, -I])")
        self.add_array_parameter("Ke_tilde", KE_TILDE_4_5_2, "K~_e of (4.25), 3 x 6 (default: printed, Section "
                                 "4.5.2)")
        self.add_parameter("predictor_enabled", True, "predictor (4.23)-(4.25) on; off: u = K (x_D - x*)")
        self.add_parameter("delay", 0.2, "camera-link delay D [s] (multiple of communication_step)")
        self.add_parameter("lambda_estimate", 1.05, "lambda^ = estimate of 1/z* (Section 4.5.2: upper bound 1.05)")
        self.add_parameter("velocity_delayed", False, "the velocity input is already delayed by D")
        self.add_parameter("communication_step", 0.01, "step [s] the FMU is stepped with")
        self.add_parameter("mass", 1.6, "vehicle mass m [kg] (4.45)")
        self.add_parameter("g", 9.8, "gravity [m/s^2] (4.45)")
        self.add_vector_input("q", 3, "image-moment features q(t - D) (Camera q, delayed link)")
        self.add_input("features_valid", 1.0, "1: q, alpha valid (Camera features_valid, delayed link)")
        self.add_input("alpha", 0.0, "object orientation alpha(t - D) [rad] (Camera alpha, delayed link)")
        self.add_vector_input("v", 3, "velocity in N [m/s] (Measurements v_meas or plant v)")
        self.add_vector_input("eta", 3, "roll, pitch, yaw [rad] (plant eta)")
        self.add_input("psi_dot", 0.0, "yaw rate [rad/s] (plant eta_dot[3])")
        self.add_output("T", "thrust [N] (4.45a)", depends_on=_SAMPLE)
        self.add_output("phi_d", "roll reference [rad] (4.45b)", depends_on=_SAMPLE)
        self.add_output("theta_d", "pitch reference [rad] (4.45c)", depends_on=_SAMPLE)
        self.add_output("psi_d_out", "yaw reference from alpha [rad]", depends_on=_SAMPLE)
        self.add_vector_output("u", 3, "virtual control u^v = u^psi [m/s^2]", depends_on=_SAMPLE)
        self.add_output("mode", "0 servoing, 1 features lost", depends_on=_SAMPLE)
        self.add_vector_output("z", 6, "predictor state z in x = [q - v^v; v^v]", depends_on=_SAMPLE)
        self.hidden_state = ("model",)
        self.model = None

    def initialize(self):
        self.model = IbvsControllerModel(
            self.q_star, float(self.alpha_star), K=self.K, Ke_tilde=self.Ke_tilde, delay=float(self.delay),
            lambda_estimate=float(self.lambda_estimate), predictor_enabled=bool(self.predictor_enabled),
            velocity_delayed=bool(self.velocity_delayed), step=float(self.communication_step),
            mass=float(self.mass), g=float(self.g))
        self._write(self.model.start(self._sample()))

    def step(self, current_time, step_size):
        if abs(step_size - self.communication_step) > 1e-9 * self.communication_step:
            raise ValueError(f"IbvsController: do_step with step size {step_size!r} s, but communication_step is "
                             f"{self.communication_step!r} s: set communication_step to the component's step")
        self._write(self.model.step(self._sample()))

    def _sample(self):
        return IbvsInputs(self.q.copy(), self.features_valid >= 0.5, float(self.alpha), self.v.copy(),
                          float(self.eta[2]), float(self.psi_dot))

    def _write(self, out):
        self.T, self.phi_d, self.theta_d, self.psi_d_out = out.T, out.phi_d, out.theta_d, out.psi_d
        self.u[:] = out.u
        self.mode = float(out.mode)
        self.z[:] = out.z
