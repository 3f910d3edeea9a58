"""FMU shell of the outer-loop controllers (fmus.models.outer_loop): thrust and roll/pitch references."""
import math

import numpy as np
from pythonfmu.enums import Fmi2Status

from fmus.models.outer_loop import (
    CONTROLLERS, NPsiLinearController, OuterLoopInputs, check_nested_conditions, make_controller)
from fmus.models.saturation import KINDS
from fmus.shell import FmuShell

# Table 3.3 (k1, k2, M2, b = 0.1613 rather than the printed 0.1614, L = 0.99 M) and, for the third level of the
# integral controller, Table 3.4 (k3, M3, L3 = 0.95 M3); K = -[2I, 3I] of Section 4.5.1 in coordinates (4.43).
_M2 = 3.8163
_M1 = 0.1613 * 0.99 * _M2
_M3 = 4.5
_CONTROL_DEPS = ["p", "v", "eta", "p_d", "v_d", "a_d", "u_offset"]


class OuterLoop(FmuShell):
    """Nested-saturation (Chapters 3 and 5) or linear (Chapter 4) outer loop; a sampled controller.

    Each step advances the integrator (if any) over the step with the inputs held, then computes the outputs
    from the current inputs (zero computation delay). omega and psi_dot only drive the integrator, so no output
    depends on them directly. ``u_offset`` is added to the N^psi virtual control before (4.45) (the Predictor's
    u_correction; no effect on the body-frame controllers). For the integral controllers set all three levels
    (Table 3.4 with property 5: M2 = b L3, M1 = b L2); failed design conditions of Theorem 3.1 / Remark 3.3 are
    logged as warnings.
    T_max is 0 for npsi_linear, which has no thrust bound.

    Tunable in flight (set between steps, used from the next step): ``saturation`` (the levels' saturation
    function; no state involved, the integrator is kept) and ``integral`` (the platform's user controller
    engaged with or without the integral term of (3.11)/Section 5.4 "to remove steady error"): switched on, the
    integrator starts at xi = 0, as when a controller is engaged (a bumpless xi would need the law inverted
    through the saturations, which the thesis does not do); switched off, xi is dropped. The bounds phi_m,
    theta_m, T_max change with the levels in use at once. ``integral`` with body_nested is refused (use
    body_nested_integral). Every other parameter is fixed.
    """

    description = "Outer-loop controller: nested saturation in B or N^psi, or u = Kx in N^psi (thesis Ch. 3-5)"
    default_step = 0.001
    list_ports = True  # the model reads and returns floats

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_parameter("controller", "body_nested",
                           "body_nested | body_nested_integral | body_tracking | npsi_nested | npsi_linear",
                           allowed=CONTROLLERS)
        self.add_parameter("saturation", "smooth", "smooth (3.18) | hard; tunable (from the next step)",
                           allowed=KINDS, tunable=True)
        self.add_parameter("mass", 1.6, "vehicle mass m [kg]", unit="kg", min=0.0, exclusive_min=True)
        self.add_parameter("g", 9.8, "gravity [m/s^2]", unit="m/s2", min=0.0, exclusive_min=True)
        self.add_parameter("integral", False, "integral term for npsi_nested and body_tracking (Remark 3.3); "
                           "tunable: switched on, the integrator starts from xi = 0 at the next step",
                           tunable=True)
        for name, value, what in (("k1", 0.9, "innermost gain"), ("k2", 0.8, "middle gain"),
                                  ("k3", 3.6, "outer gain (integral controllers)")):
            self.add_array_parameter(name, np.full(3, value), f"{what}, per axis (Remark 3.4)", min=0.0,
                                     exclusive_min=True)
        for level, m in ((1, _M1), (2, _M2), (3, _M3)):
            ratio = 0.95 if level == 3 else 0.99
            self.add_array_parameter(f"M{level}", np.full(3, m), f"bound of Sigma_{level}, per axis", min=0.0,
                                     exclusive_min=True)
            self.add_array_parameter(f"L{level}", np.full(3, ratio * m), f"linear bound of Sigma_{level}, per axis",
                                     min=0.0, exclusive_min=True)
        self.add_array_parameter("K", np.hstack([-2.0 * np.eye(3), -3.0 * np.eye(3)]),
                                 "gain of npsi_linear, u = K [p^psi; v^psi] (4.43)")
        self.add_vector_input("p", 3, "measured position in N [m]", unit="m")
        self.add_vector_input("v", 3, "measured velocity in N [m/s]", unit="m/s")
        self.add_vector_input("eta", 3, "measured attitude [phi, theta, psi] [rad]", unit="rad")
        self.add_vector_input("omega", 3, "measured body rates omega^b [rad/s] (body-frame integrator)", unit="rad/s")
        self.add_input("psi_dot", 0.0, "measured yaw rate [rad/s] (N^psi integrator)", unit="rad/s")
        self.add_vector_input("p_d", 3, "reference position in N [m]", unit="m")
        self.add_vector_input("v_d", 3, "reference velocity in N [m/s]", unit="m/s")
        self.add_vector_input("a_d", 3, "reference acceleration in N [m/s^2]", unit="m/s2")
        self.add_input("psi_d", 0.0, "reference yaw [rad]", unit="rad")
        self.add_vector_input("u_offset", 3, "N^psi virtual-control offset added to u^psi before (4.45), e.g. the "
                              "Predictor's u_correction [m/s^2]; ignored by the body-frame controllers", unit="m/s2")
        self.add_output("T", "thrust [N]", depends_on=_CONTROL_DEPS, unit="N")
        self.add_output("phi_d", "roll reference [rad]", depends_on=_CONTROL_DEPS, unit="rad")
        self.add_output("theta_d", "pitch reference [rad]", depends_on=_CONTROL_DEPS, unit="rad")
        self.add_output("psi_d_out", "yaw reference passed to the inner loop [rad]", depends_on=["psi_d"], unit="rad")
        self.add_output("phi_m", "roll bound implied by the saturation levels [rad]", depends_on=[], unit="rad")
        self.add_output("theta_m", "pitch bound implied by the saturation levels [rad]", depends_on=[], unit="rad")
        self.add_output("T_max", "thrust bound implied by the saturation levels [N] (0: none)", depends_on=[], unit="N")
        self.add_vector_output("u", 3, "virtual control of the controller's frame [m/s^2]", depends_on=_CONTROL_DEPS,
                               unit="m/s2")
        self.hidden_state = ("model",)
        self.model = None

    def initialize(self):
        self._use(self._make_model())
        # the inputs as the model reads them: the port lists themselves (set in place) and the two scalars
        self._model_inputs = OuterLoopInputs(p=self.p, v=self.v, eta=self.eta, omega=self.omega, psi_dot=0.0,
                                       p_d=self.p_d, v_d=self.v_d, a_d=self.a_d, psi_d=0.0, u_offset=self.u_offset)
        self._update_outputs(self._inputs_now())

    def retune(self, changed):
        model = self._make_model()  # refuses (ValueError) before anything changes, e.g. integral with body_nested
        if hasattr(model, "xi") and hasattr(self.model, "xi") and model.integral and self.model.integral:
            model.xi = self.model.xi.copy()  # only the saturation changed: the integrator goes on
        self._use(model)

    def _make_model(self):
        gains = [self.k1, self.k2, self.k3]
        M, L = [self.M1, self.M2, self.M3], [self.L1, self.L2, self.L3]
        model = make_controller(str(self.controller), gains=gains, M=M, L=L, K=self.K,
                                saturation=str(self.saturation), mass=float(self.mass), g=float(self.g),
                                integral=bool(self.integral))
        if not isinstance(model, NPsiLinearController):
            n = len(model.k)
            design = check_nested_conditions(M[:n], L[:n], gains[:n])
            for c in design.failed():
                self.log(f"OuterLoop: design condition {c}", Fmi2Status.warning)
        return model

    def _use(self, model):
        self.model = model
        self.phi_m, self.theta_m = model.phi_m, model.theta_m
        self.T_max = model.T_max if math.isfinite(model.T_max) else 0.0

    def step(self, current_time, step_size):
        inputs = self._inputs_now()  # the same inputs for the integrator over the step and the outputs at its end
        self.model.step(step_size, inputs)
        self._update_outputs(inputs)

    def _inputs_now(self) -> OuterLoopInputs:
        inputs = self._model_inputs
        inputs.psi_dot, inputs.psi_d = float(self.psi_dot), float(self.psi_d)
        return inputs

    def _update_outputs(self, inputs):
        self.T, self.phi_d, self.theta_d, self.u[:] = self.model.references(inputs)
        self.psi_d_out = inputs.psi_d
