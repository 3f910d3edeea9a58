"""Reference trajectories: analytic derivatives, the thesis' trajectories, parameter checks, and the FMU."""
import math
from pathlib import Path

import numpy as np
import pytest

from fmus.models.references import Circle, Hover, PolylinePath, build_reference

ROOT = Path(__file__).resolve().parent.parent
H = 1e-4  # central-difference step [s]

# Section 3.5.2: triangle vertices [m] and speed 0.08 m/s
TRIANGLE = [[0.5, 0.5, -1.2], [-0.5, 0.5, -1.2], [-0.5, -0.5, -1.2]]
# Section 5.4: line between [0.5, 0.5, -1] and [-0.5, -0.5, -1] at 0.1 m/s
LINE = [[0.5, 0.5, -1.0], [-0.5, -0.5, -1.0]]
# Section 4.5.1: p3_d = -1.2 + 0.2 sin(0.4 t), psi_d = 0.2 + 0.2 sin(0.3 t)
SINES = dict(height_amplitude=0.2, height_omega=0.4, yaw=0.2, yaw_amplitude=0.2, yaw_omega=0.3)


def thesis_circle(**kw):
    # Section 4.5.1: unit circle centred at the origin, 0.2828 m/s, with the height and yaw sinusoids
    return Circle(1.0, 0.2828, center=[0.0, 0.0, -1.2], **{**SINES, **kw})


def assert_derivatives_match(ref, times):
    """v, a and psi_dot, psi_ddot equal central differences of p and psi (and of v, psi_dot)."""
    for t in times:
        lo, mid, hi = ref.sample(t - H), ref.sample(t), ref.sample(t + H)
        assert np.allclose((hi.p - lo.p) / (2 * H), mid.v, atol=1e-8), t
        assert np.allclose((hi.v - lo.v) / (2 * H), mid.a, atol=1e-8), t
        assert (hi.psi - lo.psi) / (2 * H) == pytest.approx(mid.psi_dot, abs=1e-8)
        assert (hi.psi_dot - lo.psi_dot) / (2 * H) == pytest.approx(mid.psi_ddot, abs=1e-8)


def away_from(times, corners, margin=10 * H):
    return [t for t in times if np.min(np.abs(np.asarray(corners) - t)) > margin]


# ---------------------------------------------------------------------- derivatives
def test_circle_derivatives_are_exact():
    assert_derivatives_match(thesis_circle(start_time=0.5, phase0=0.7, direction=-1),
                             np.linspace(0.6, 60.0, 37))


@pytest.mark.parametrize("repeat", ["hold", "loop", "back_and_forth"])
def test_polyline_derivatives_are_exact_away_from_corners(repeat):
    ref = PolylinePath(TRIANGLE, 0.08, repeat, start_time=1.0, **SINES)
    corners = np.concatenate([ref.route_times() + k * ref.period for k in range(3)])
    assert_derivatives_match(ref, away_from(np.linspace(1.1, 100.0, 61), corners))


# ---------------------------------------------------------------------- the thesis' trajectories
def test_hover_sections_3_4_and_5_4():
    s = Hover([0.0, 0.0, -1.2], yaw=math.radians(17.0)).sample(12.3)  # Section 3.4
    assert np.array_equal(s.p, [0.0, 0.0, -1.2]) and not s.v.any() and not s.a.any()
    assert (s.psi, s.psi_dot, s.psi_ddot) == (math.radians(17.0), 0.0, 0.0)
    assert np.array_equal(build_reference("hover", point=[0, 0, -1]).sample(3.0).p, [0, 0, -1])  # Section 5.4


def test_circle_radius_speed_and_centripetal_acceleration():
    ref = thesis_circle(height_amplitude=0.0)
    for t in np.linspace(0.0, 30.0, 41):
        s = ref.sample(t)
        assert np.hypot(*s.p[:2]) == pytest.approx(1.0, abs=1e-12)
        assert np.linalg.norm(s.v) == pytest.approx(0.2828, abs=1e-12)
        assert np.linalg.norm(s.a) == pytest.approx(0.2828 ** 2 / 1.0, abs=1e-12)
        assert np.dot(s.a, s.p - [0, 0, -1.2]) < 0  # towards the centre
    assert ref.sample(2 * math.pi / 0.2828).p == pytest.approx(ref.sample(0.0).p, abs=1e-12)


def test_height_and_yaw_sinusoids_of_section_4_5_1():
    ref = thesis_circle()
    for t in np.linspace(0.0, 40.0, 23):
        s = ref.sample(t)
        assert s.p[2] == pytest.approx(-1.2 + 0.2 * math.sin(0.4 * t), abs=1e-14)
        assert s.psi == pytest.approx(0.2 + 0.2 * math.sin(0.3 * t), abs=1e-14)
    # the overlay works on any trajectory
    line = PolylinePath(LINE, 0.1, "back_and_forth", **SINES)
    assert line.sample(5.0).p[2] == pytest.approx(-1.0 + 0.2 * math.sin(2.0))
    assert line.sample(5.0).psi == pytest.approx(0.2 + 0.2 * math.sin(1.5))


def test_triangle_visits_vertices_at_perimeter_over_speed():
    ref = PolylinePath(TRIANGLE, 0.08, "loop", start_time=19.0)  # Section 3.5.2: switched on at t = 19 s
    perimeter = 1.0 + 1.0 + math.sqrt(2.0)
    assert ref.period == pytest.approx(perimeter / 0.08)
    edge_times = np.array([0.0, 1.0, 2.0, perimeter]) / 0.08
    for lap in range(2):
        for k, vertex in enumerate(TRIANGLE + TRIANGLE[:1]):
            assert ref.sample(19.0 + lap * ref.period + edge_times[k]).p == pytest.approx(vertex, abs=1e-12)
    # constant speed and zero acceleration along the edges (Corollary 3.5)
    for t in away_from(np.linspace(19.0, 19.0 + 2 * ref.period, 200), 19.0 + edge_times):
        s = ref.sample(t)
        assert np.linalg.norm(s.v) == pytest.approx(0.08, abs=1e-14)
        assert not s.a.any()
    # before the start time it holds the first vertex
    s = ref.sample(10.0)
    assert np.array_equal(s.p, TRIANGLE[0]) and not s.v.any()
    # at a corner the outgoing edge's velocity is given (right-continuous)
    assert ref.sample(19.0 + edge_times[1]).v == pytest.approx([0.0, -0.08, 0.0])


def test_line_back_and_forth_reverses_at_the_ends():
    ref = build_reference("line", point=LINE[0], end_point=LINE[1], speed=0.1, repeat="back_and_forth")
    t_end = math.sqrt(2.0) / 0.1  # Section 5.4: |[1, 1, 0]| / 0.1 m/s
    u = np.array([-1.0, -1.0, 0.0]) / math.sqrt(2.0)
    assert ref.sample(t_end - 1.0).v == pytest.approx(0.1 * u)
    assert ref.sample(t_end).p == pytest.approx(LINE[1], abs=1e-12)
    assert ref.sample(t_end + 1.0).v == pytest.approx(-0.1 * u)
    assert ref.sample(2 * t_end).p == pytest.approx(LINE[0], abs=1e-12)
    assert ref.sample(2.5 * t_end).p == pytest.approx([0.0, 0.0, -1.0], abs=1e-12)


def test_line_hold_stops_at_the_end_point():
    ref = PolylinePath(LINE, 0.1, "hold")
    s = ref.sample(100.0)
    assert np.array_equal(s.p, LINE[1]) and not s.v.any() and not s.a.any()


# ---------------------------------------------------------------------- parameter checks
@pytest.mark.parametrize("make, message", [
    (lambda: PolylinePath(LINE, 0.0), "speed must be a positive number"),
    (lambda: PolylinePath(LINE, float("nan")), "speed must be a finite number"),
    (lambda: PolylinePath(LINE[:1], 0.1), r"n >= 2 vertices, got shape \(1, 3\)"),
    (lambda: PolylinePath([[0, 0, 0], [0, 0, np.inf]], 0.1), "vertices must be finite"),
    (lambda: PolylinePath(LINE, 0.1, "bounce"), "repeat must be one of hold, back_and_forth, loop"),
    (lambda: PolylinePath(TRIANGLE + TRIANGLE[:1], 0.1, "loop"), "closes by itself"),
    (lambda: Circle(-1.0, 0.2828), "radius must be a positive number"),
    (lambda: Circle(1.0, 0.2828, center=[0, 0]), "circle center must be 3 finite numbers"),
    (lambda: Circle(1.0, 0.2828, direction=0), r"direction must be \+1 or -1"),
    (lambda: Hover([0, 0, -1], yaw_amplitude=0.2), "yaw omega must be a positive angular frequency"),
    (lambda: Hover([0, 0, -1], height_amplitude=0.2, height_omega=-1), "height omega must be a positive"),
    (lambda: build_reference("spiral"), "trajectory must be one of hover, line, triangle, polyline, circle"),
    (lambda: build_reference("line"), "line needs end_point different from point"),
    (lambda: build_reference("polyline", vertices=LINE, n_vertices=3), "n_vertices must be between 2 and 2"),
    (lambda: build_reference("triangle", vertices=TRIANGLE * 2, n_vertices=4), "triangle needs n_vertices = 3"),
])
def test_bad_parameters_raise_clear_errors(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def test_shell_rejects_unknown_strings_in_initialize():
    from fmus.components.reference_fmu import Reference

    for name, value, message in [("trajectory", "spiral", "trajectory must be one of"),
                                 ("repeat", "once", "repeat must be one of hold, back_and_forth, loop"),
                                 ("n_vertices", 9, "n_vertices must be between 2 and 8")]:
        shell = Reference(instance_name="ref")
        setattr(shell, name, value)
        with pytest.raises(ValueError, match=message):
            shell.initialize()


# ---------------------------------------------------------------------- the FMU
@pytest.fixture(scope="module")
def reference_model():
    from orchestrator.fmi.build import build_fmu, validate
    from orchestrator.fmi.fmu import load_model

    result = build_fmu(ROOT / "fmus" / "components" / "reference_fmu.py")
    assert validate(result.path) == []
    return load_model(result.path)


OUTPUTS = [f"p_d[{i}]" for i in (1, 2, 3)] + [f"v_d[{i}]" for i in (1, 2, 3)] + \
          [f"a_d[{i}]" for i in (1, 2, 3)] + ["psi_d", "psi_d_dot", "psi_d_ddot"]


def flat(s):
    return np.concatenate([s.p, s.v, s.a, [s.psi, s.psi_dot, s.psi_ddot]])


@pytest.mark.parametrize("fmu_values, model", [
    ({}, Hover([0.0, 0.0, -1.2])),  # the defaults
    ({"trajectory": "circle", "speed": 0.2828, "phase0": 0.3, "start_time": 0.1, **SINES},
     thesis_circle(phase0=0.3, start_time=0.1)),
    ({"trajectory": "polyline", "n_vertices": 4, "speed": 2.0, "repeat": "back_and_forth",
      **{f"vertices[{i + 1},{j + 1}]": x for i, v in enumerate(TRIANGLE + [[0.5, -0.5, -1.0]])
         for j, x in enumerate(v)}},
     PolylinePath(TRIANGLE + [[0.5, -0.5, -1.0]], 2.0, "back_and_forth")),
])
def test_fmu_outputs_equal_the_model_at_step_end(reference_model, fmu_values, model):
    from orchestrator.fmi.fmu import FmuInstance, RealPort

    inst = FmuInstance(reference_model, "ref")
    try:
        inst.setup_experiment(0.0, 10.0)
        inst.set_values(fmu_values)
        inst.enter_initialization_mode()
        inst.exit_initialization_mode()
        port = RealPort([reference_model.variables[n].vr for n in OUTPUTS])
        assert np.allclose(inst.read(port), flat(model.sample(0.0)), rtol=0, atol=1e-15)
        h = 0.25
        for k in range(6):
            inst.do_step(k * h, h)
            assert np.allclose(inst.read(port), flat(model.sample((k + 1) * h)), rtol=0, atol=1e-15), k
    finally:
        inst.close()
