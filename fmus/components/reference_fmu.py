"""FMU shell of the outer-loop reference trajectories (fmus.models.references)."""
import numpy as np

from fmus.models.references import REPEAT_MODES, TRAJECTORIES, build_reference
from fmus.shell import FmuShell

MAX_VERTICES = 8  # FMI variables are fixed at build time: vertices[1..8, 1..3], of which n_vertices are used

# Default vertices: the triangle of Section 3.5.2 (NED, m).
_TRIANGLE_3_5_2 = [[0.5, 0.5, -1.2], [-0.5, 0.5, -1.2], [-0.5, -0.5, -1.2]]


class Reference(FmuShell):
    """Reference p_d, v_d, a_d, psi_d, psi_d_dot, psi_d_ddot for the outer loop (NED, yaw in rad).

    trajectory: hover (point) | line (point -> end_point) | triangle (3 vertices) | polyline (n_vertices
    vertices) | circle (radius, center, phase0, direction); line/triangle/polyline/circle move at ``speed``.
    After a step ending at t the outputs are the reference at t; after initialization, at the start time.

    Tunable in flight (set between steps, used from the next step): ``trajectory`` (the platform hovered in
    position hold and was then switched to the tracking controller, Sections 3.5.2 and 2.2.2), ``point`` (a new
    hover set-point or line start) and ``yaw`` (the constant yaw reference). A new ``trajectory`` starts at the
    communication point of the switch, t_s: its tau = t - max(start_time, t_s) (before a later start_time it
    holds its first point), sinusoids included, so a switch from hover to the triangle at t_s sends the vehicle
    to the first vertex and round the triangle from there; the reference steps there (a set-point change, which
    the saturated controllers bound). A change of ``point`` or ``yaw`` alone keeps the time origin. Every other
    parameter is fixed (a changed speed or radius would make the path jump along itself).
    """

    description = "Outer-loop reference: hover, line, triangle, polyline or circle, with height and yaw sinusoids"
    default_step = 0.001
    list_ports = True  # the trajectory gives floats

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_parameter("trajectory", "hover", "hover | line | triangle | polyline | circle; tunable: a new "
                           "trajectory starts at the switch", allowed=TRAJECTORIES, tunable=True)
        self.add_array_parameter("point", np.array([0.0, 0.0, -1.2]), "hover point / line start [m] (NED); tunable",
                                 unit="m", tunable=True)
        self.add_array_parameter("end_point", np.array([0.0, 0.0, -1.2]), "line end point [m] (NED)", unit="m")
        vertices = np.zeros((MAX_VERTICES, 3))
        vertices[:3] = _TRIANGLE_3_5_2
        self.add_array_parameter("vertices", vertices, "polyline vertices [i, j]: vertex i, coordinate j [m]", unit="m")
        self.add_parameter("n_vertices", 3, f"number of vertices used (2..{MAX_VERTICES}; 3 for triangle)",
                           min=2, max=MAX_VERTICES)
        self.add_parameter("speed", 0.1, "speed along line, polyline and circle [m/s]", unit="m/s", min=0.0)
        self.add_parameter("repeat", "loop", "after the last vertex: hold | back_and_forth | loop",
                           allowed=REPEAT_MODES)
        self.add_parameter("radius", 1.0, "circle radius [m]", unit="m", min=0.0, exclusive_min=True)
        self.add_array_parameter("center", np.array([0.0, 0.0, -1.2]), "circle centre [m] (NED)", unit="m")
        self.add_parameter("phase0", 0.0, "circle start angle from n1 [rad]", unit="rad")
        self.add_parameter("direction", 1, "circle direction: +1 from n1 towards n2, -1 the other way", min=-1, max=1)
        self.add_parameter("start_time", 0.0, "the reference holds its first point before this time [s]", unit="s")
        self.add_parameter("height_amplitude", 0.0, "amplitude of the sinusoid added to p3 [m]", unit="m")
        self.add_parameter("height_omega", 0.0, "angular frequency of the height sinusoid [rad/s]", unit="rad/s")
        self.add_parameter("yaw", 0.0, "constant yaw reference (offset of the yaw sinusoid) [rad]; tunable",
                           unit="rad", tunable=True)
        self.add_parameter("yaw_amplitude", 0.0, "amplitude of the yaw sinusoid [rad]", unit="rad")
        self.add_parameter("yaw_omega", 0.0, "angular frequency of the yaw sinusoid [rad/s]", unit="rad/s")
        self.add_vector_output("p_d", 3, "reference position [m] (NED)", depends_on=[], unit="m")
        self.add_vector_output("v_d", 3, "reference velocity [m/s]", depends_on=[], unit="m/s")
        self.add_vector_output("a_d", 3, "reference acceleration [m/s^2] (zero on polyline edges)", depends_on=[],
                               unit="m/s2")
        self.add_output("psi_d", "reference yaw [rad]", depends_on=[], unit="rad")
        self.add_output("psi_d_dot", "reference yaw rate [rad/s]", depends_on=[], unit="rad/s")
        self.add_output("psi_d_ddot", "reference yaw acceleration [rad/s^2]", depends_on=[], unit="rad/s2")
        # the time of the outputs and the start of the trajectory in use (a switch moves it): FMU state
        self.hidden_state = ("model", "now", "origin", "published")
        self.model = None
        self._t0 = 0.0
        self.now = self.origin = 0.0
        self.published = False  # a constant reference's outputs are set: later steps leave them

    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        self._t0 = float(start_time)

    def initialize(self):
        self.origin = float(self.start_time)
        self.model = self._build(self.origin)
        self.published = False
        self._update_outputs(self._t0)

    def retune(self, changed):
        origin = max(float(self.start_time), self.now) if "trajectory" in changed else self.origin
        self.model = self._build(origin)  # a ValueError (e.g. a line whose end is its new start) refuses
        self.origin, self.published = origin, False

    def _build(self, origin):
        if not 2 <= int(self.n_vertices) <= MAX_VERTICES:
            raise ValueError(f"n_vertices must be between 2 and {MAX_VERTICES}, got {self.n_vertices}")
        return build_reference(
            self.trajectory, point=self.point, end_point=self.end_point, vertices=self.vertices,
            n_vertices=int(self.n_vertices), speed=self.speed, repeat=self.repeat, radius=self.radius,
            center=self.center, phase0=self.phase0, direction=int(self.direction), start_time=origin,
            yaw=self.yaw, yaw_amplitude=self.yaw_amplitude, yaw_omega=self.yaw_omega,
            height_amplitude=self.height_amplitude, height_omega=self.height_omega)

    def step(self, current_time, step_size):
        self._update_outputs(current_time + step_size)

    def _update_outputs(self, t):
        self.now = t
        if self.published:  # a constant reference (hover without sinusoids): every sample is the one published
            return
        self.p_d[:], self.v_d[:], self.a_d[:], self.psi_d, self.psi_d_dot, self.psi_d_ddot = self.model.sample_floats(t)
        self.published = self.model.constant
