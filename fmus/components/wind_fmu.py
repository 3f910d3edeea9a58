"""FMU shell of the wind model of Section 3.4 (fmus.models.turbulence: formulas, units and decisions there)."""
import numpy as np
from pythonfmu.enums import Fmi2Status

from fmus.models.turbulence import GUST_SHAPES, MODELS, WindModel
from fmus.shell import FmuShell


class Wind(FmuShell):
    """Mean wind plus von Karman / Dryden turbulence (MIL-F-8785C, Table 3.2 defaults) or a 1-cosine gust.

    Outputs at the end of each step, no inputs: gust_velocity (air velocity in N, the plant's wind_velocity),
    rate_disturbance (the plant's wind_rate) and uvw (gust components along the mean-wind axes).

    ``enabled`` (tunable: wind switched on or off in flight, from the next step): off, all three outputs are
    zero (no mean wind, turbulence or gust). The turbulence filters and their noise keep running while off, so
    the wind switched on at t is, from then on, exactly the wind of a run that had it on all along (a stationary
    process, no start-up transient of the filters). Every other parameter is fixed.
    """

    description = "Wind of Section 3.4: von Karman or Dryden turbulence (MIL-F-8785C), mean wind, 1-cosine gust"
    default_step = 0.001
    list_ports = True  # outputs as floats (the plant reads floats)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_parameter("model", "von_karman", " | ".join(MODELS), allowed=MODELS)
        self.add_parameter("W20", 3.0, "wind speed at 20 ft [m/s] (Table 3.2); sigma_w = 0.1 W20", unit="m/s", min=0.0)
        self.add_parameter("V", 0.05, "airspeed V of the filters [m/s] (Table 3.2)",
                           unit="m/s", min=0.0, exclusive_min=True)
        self.add_parameter("height", 1.2, "height for L and sigma [m], magnitude used (Table 3.2: L_w = 1.2 m)",
                           unit="m")
        self.add_parameter("L_u", 0.0, "scale length of u [m]; 0 = from height (MIL-F-8785C)", unit="m", min=0.0)
        self.add_parameter("L_v", 0.0, "scale length of v [m]; 0 = from height", unit="m", min=0.0)
        self.add_parameter("L_w", 0.0, "scale length of w [m]; 0 = height", unit="m", min=0.0)
        self.add_parameter("sigma_u", 0.0, "intensity of u [m/s]; 0 = from height and W20", unit="m/s", min=0.0)
        self.add_parameter("sigma_v", 0.0, "intensity of v [m/s]; 0 = from height and W20", unit="m/s", min=0.0)
        self.add_parameter("sigma_w", 0.0, "intensity of w [m/s]; 0 = 0.1 W20", unit="m/s", min=0.0)
        self.add_parameter("normalize_variance", False, "scale the von Karman filters to variance sigma^2 exactly")
        self.add_parameter("heading", 0.0, "direction of u (mean wind) from n1 toward n2 [rad]", unit="rad")
        self.add_array_parameter("mean_wind", np.zeros(3), "mean wind in N [m/s]", unit="m/s")
        self.add_parameter("span", 0.5, "span b of the angular-rate forms [m] (rotor span 2 l)",
                           unit="m", min=0.0, exclusive_min=True)
        self.add_array_parameter("gust_amplitude", np.zeros(3), "discrete gust amplitude along u, v, w [m/s]",
                                 unit="m/s")
        self.add_parameter("gust_start", 1.0, "discrete gust start time [s]", unit="s")
        self.add_parameter("gust_duration", 1.0, "discrete gust rise (rise_hold) or whole (pulse) time [s]",
                           unit="s", min=0.0, exclusive_min=True)
        self.add_parameter("gust_shape", "rise_hold", "rise_hold (MIL-F-8785C) | pulse (rise and fall)",
                           allowed=GUST_SHAPES)
        self.add_parameter("seed", 0, "seed of the white noise (set per component by the master)", min=0)
        self.add_vector_output("gust_velocity", 3, "air velocity in N incl. mean wind [m/s]", depends_on=[], unit="m/s")
        self.add_vector_output("rate_disturbance", 3, "angular-rate disturbance p_g, q_g, r_g [rad/s]",
                               depends_on=[], unit="rad/s")
        self.add_vector_output("uvw", 3, "gust components u, v, w along the mean-wind axes [m/s]", depends_on=[],
                               unit="m/s")
        # declared last, so that the value references of the older variables stay as they were
        self.add_parameter("enabled", True, "wind on; off: the outputs are zero while the turbulence filters go on "
                           "(tunable: switched in flight from the next step)", tunable=True)
        self.hidden_state = ("model_state", "start_time", "stop_time")
        self.model_state = None
        self.start_time = 0.0
        self.stop_time = None

    def setup_experiment(self, start_time, stop_time, tolerance):
        self.start_time = float(start_time)
        self.stop_time = None if stop_time is None else float(stop_time)

    def initialize(self):
        self.model_state = WindModel(
            self.model, W20=self.W20, V=self.V, height=self.height, L=(self.L_u, self.L_v, self.L_w),
            sigma=(self.sigma_u, self.sigma_v, self.sigma_w), heading=self.heading, mean_wind=self.mean_wind,
            span=self.span, gust_amplitude=self.gust_amplitude, gust_start=self.gust_start,
            gust_duration=self.gust_duration, gust_shape=self.gust_shape,
            normalize_variance=bool(self.normalize_variance), seed=int(self.seed))
        m = self.model_state
        if m.scales is not None:
            s = m.scales
            self.log(f"Wind: {self.model}, L_u = {s.L_u:.6g} m, L_v = {s.L_v:.6g} m, L_w = {s.L_w:.6g} m, "
                     f"sigma_u = {s.sigma_u:.6g}, sigma_v = {s.sigma_v:.6g}, sigma_w = {s.sigma_w:.6g} m/s, "
                     f"correlation time L/V = {m.correlation_time:.6g} s", Fmi2Status.ok)
        duration = None if self.stop_time is None else self.stop_time - self.start_time
        for message in m.warnings(duration):
            self.log(f"Wind: {message}", Fmi2Status.warning)
        m.start(self.start_time)
        self._update_outputs()

    def step(self, current_time, step_size):
        self.model_state.step(current_time, step_size)
        self._update_outputs()

    def retune(self, changed):
        """``enabled`` is read at every step: nothing to rebuild."""

    def _update_outputs(self):
        m = self.model_state
        if self.enabled:
            self.gust_velocity[:], self.rate_disturbance[:], self.uvw[:] = \
                m.air_velocity.tolist(), m.rates.tolist(), m.uvw.tolist()
        else:
            self.gust_velocity[:] = self.rate_disturbance[:] = self.uvw[:] = (0.0, 0.0, 0.0)
