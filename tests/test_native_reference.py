"""ReferenceC (fmus/native/reference), the native C twin of the pythonfmu Reference: the same model description,
the same samples bit for bit for every trajectory (its arithmetic is the Python model's, operation for
operation), the same refusals with the same messages, the same tunables in Step Mode, an FMU state that
restores, and the shipped scenarios of Chapters 3, 4 and 5 unchanged, bit for bit, with it in place of Reference."""
import math

import numpy as np
import pytest

from orchestrator.fmi.build import build_fmu, builtin_components, builtin_fmu_path
from tests.conftest import ROOT
from tests.native_twins import assert_state_restores, compare_descriptions, compile_sources_alone, pair, run_swapped

SOURCE = ROOT / "fmus" / "native" / "reference"
PYTHON, NATIVE = "Reference", "ReferenceC"
OUTPUTS = [f"{n}[{i}]" for n in ("p_d", "v_d", "a_d") for i in (1, 2, 3)] + ["psi_d", "psi_d_dot", "psi_d_ddot"]


@pytest.fixture(scope="module")
def paths(fmu_cache):
    return {name: builtin_fmu_path(name) for name in (PYTHON, NATIVE)}


# ---------------------------------------------------------------------------------------------- the FMU itself
def test_it_is_a_builtin_with_the_variables_of_the_python_reference(paths):
    assert builtin_components()[NATIVE] == SOURCE
    assert build_fmu(SOURCE).path == paths[NATIVE]
    assert compare_descriptions(paths[PYTHON], paths[NATIVE]) == 58


def test_its_sources_compile_on_their_own(paths, tmp_path):
    compile_sources_alone(paths[NATIVE], tmp_path)


# ---------------------------------------------------------------------------------------------- every trajectory
SQUARE = [[0.5, 0.5, -1.0], [-0.5, 0.5, -1.1], [-0.5, -0.5, -1.3], [0.7, -0.4, -0.9], [0.3, 0.2, -1.0]]
TRAJECTORIES = {
    "hover": {"trajectory": "hover", "point": [0.1, -0.2, -1.2], "yaw": math.radians(17)},
    "hover_sinusoids": {"trajectory": "hover", "point": [0.0, 0.0, -1.0], "yaw": 0.2, "yaw_amplitude": 0.2,
                        "yaw_omega": 0.3, "height_amplitude": 0.15, "height_omega": 0.7, "start_time": 0.37},
    "line_back_and_forth": {"trajectory": "line", "point": [0.5, 0.5, -1.0], "end_point": [-0.5, -0.5, -1.0],
                            "speed": 0.9, "repeat": "back_and_forth"},
    "line_hold": {"trajectory": "line", "point": [0.5, 0.5, -1.0], "end_point": [-0.5, -0.3, -1.4], "speed": 0.7,
                  "repeat": "hold", "start_time": 0.25},
    "line_loop": {"trajectory": "line", "point": [0.0, 0.0, -1.0], "end_point": [1.0, 0.0, -1.0], "speed": 1.3,
                  "repeat": "loop"},
    "triangle": {"trajectory": "triangle", "speed": 0.8, "repeat": "loop", "yaw": 0.1},
    "polyline_hold": {"trajectory": "polyline", "vertices": SQUARE + [[0.0] * 3] * 3, "n_vertices": 5,
                      "speed": 1.1, "repeat": "hold"},
    "polyline_back_and_forth": {"trajectory": "polyline", "vertices": SQUARE + [[0.0] * 3] * 3, "n_vertices": 5,
                                "speed": 1.7, "repeat": "back_and_forth", "height_amplitude": 0.1,
                                "height_omega": 2.0},
    "polyline_loop_8": {"trajectory": "polyline", "n_vertices": 8, "speed": 2.3, "repeat": "loop",
                        "vertices": SQUARE + [[0.1, 0.9, -1.0], [-0.8, 0.0, -1.2], [0.0, -0.9, -1.1]]},
    "circle": {"trajectory": "circle", "radius": 1.0, "speed": 0.2828, "center": [0.0, 0.0, -1.2],
               "height_amplitude": 0.2, "height_omega": 0.4, "yaw": 0.2, "yaw_amplitude": 0.2, "yaw_omega": 0.3},
    "circle_backwards": {"trajectory": "circle", "radius": 0.3, "speed": 0.04 * math.pi, "center": [0.2, -0.1, -1.0],
                         "phase0": 1.1, "direction": -1, "start_time": 0.5},
}


def _sample_both(twins, rng, steps, start_time=0.0, changes=None):
    """Outputs in Initialization Mode, then after each of `steps` steps of random size (0.5..2 ms, sometimes a
    long one); changes[k] is set (in Step Mode) before step k. Returns one array per FMU."""
    outputs = [[t.reals(OUTPUTS)] for t in twins]
    for t in twins:
        t.slave.exitInitializationMode()
    time = start_time
    for k in range(steps):
        h = float(rng.choice([0.001, 0.0005, 0.002, 0.037]))
        for t, out in zip(twins, outputs):
            if changes and k in changes:
                t.set(changes[k])
            t.slave.doStep(time, h)
            out.append(t.reals(OUTPUTS))
        time += h
    return [np.array(out) for out in outputs]


@pytest.mark.parametrize("name", sorted(TRAJECTORIES))
def test_every_trajectory_samples_bit_for_bit_as_the_python_model(paths, tmp_path, name):
    rng = np.random.default_rng(sorted(TRAJECTORIES).index(name))
    start = 0.125 if name == "line_loop" else 0.0
    twins = pair(paths, tmp_path, name, TRAJECTORIES[name], start_time=start)
    python, native = _sample_both(twins, rng, 1500, start_time=start)
    assert python.tobytes() == native.tobytes()
    assert np.ptp(python[:, 0]) > 0.05 or name.startswith("hover")  # the path moves: corners and cycles ran
    for t in twins:
        assert t.messages(3) == []
        t.close()


def test_a_switch_in_step_mode_starts_the_new_trajectory_there_as_in_python(paths, tmp_path):
    """Hover, then the triangle from t_s (tau from the switch), a new point, a new yaw: the same samples."""
    twins = pair(paths, tmp_path, "switch", {"trajectory": "hover", "speed": 0.5})
    changes = {200: {"trajectory": "triangle"}, 900: {"yaw": 0.3},
               1200: {"point": [0.0, 0.1, -1.0], "trajectory": "line"}, 1300: {"point": [0.2, 0.1, -1.0]}}
    python, native = _sample_both(twins, np.random.default_rng(5), 1600, changes=changes)
    assert python.tobytes() == native.tobytes()
    assert python[150, 0] == 0.0 and python[-1, 0] != python[1250, 0]  # hovered, then moved
    for t in twins:
        assert t.messages(3) == []
        t.close()


@pytest.mark.parametrize("change", [{"point": [0.0, 0.0, -1.2]}, {"trajectory": "figure8"},
                                    {"end_point[1]": 1.0}, {"speed": 0.3}])
def test_a_refused_change_in_step_mode_says_the_same_and_keeps_the_trajectory(paths, tmp_path, change):
    """A line whose start becomes its end, an unknown trajectory, fixed parameters: refused with the Python
    message, and the samples go on unchanged."""
    from fmpy.fmi1 import FMICallException

    twins = pair(paths, tmp_path, "refused_" + "_".join(change).replace("[", "").replace("]", ""),
                 {"trajectory": "line", "point": [0.5, 0.5, -1.2], "end_point": [0.0, 0.0, -1.2]})
    outputs = [[] for _ in twins]
    for t in twins:
        t.slave.exitInitializationMode()
    for k in range(40):
        for t, out in zip(twins, outputs):
            if k == 20:
                with pytest.raises(FMICallException):
                    t.set(change)
            t.slave.doStep(k * 0.01, 0.01)
            out.append(t.reals(OUTPUTS))
    assert np.array(outputs[0]).tobytes() == np.array(outputs[1]).tobytes()
    python, native = (t.messages(3) for t in twins)
    assert len(python) == 1 and native == python, (python, native)
    for t in twins:
        t.close()


# ---------------------------------------------------------------------------------------------- bad parameters
@pytest.mark.parametrize("values", [
    {"trajectory": "spiral"},
    {"repeat": "twice"},
    {"n_vertices": 9},
    {"n_vertices": 1},
    {"speed": -0.1},
    {"speed": float("nan")},
    {"radius": 0.0},
    {"direction": 2},
    {"trajectory": "circle", "direction": 0},
    {"trajectory": "circle", "radius": float("inf")},
    {"trajectory": "circle", "phase0": float("inf")},
    {"trajectory": "line", "speed": 0.0},
    {"trajectory": "line"},  # end_point = point
    {"trajectory": "triangle", "n_vertices": 4},
    {"trajectory": "polyline", "n_vertices": 5},  # vertex 4 = vertex 5 = 0: coincide
    {"trajectory": "polyline", "vertices[2,1]": 0.5, "vertices[2,2]": 0.5, "vertices[2,3]": -1.2},
    {"trajectory": "polyline", "repeat": "hold", "vertices[3,3]": float("inf")},
    {"yaw_amplitude": 0.1},
    {"height_amplitude": 0.1, "height_omega": -1.0},
    {"yaw": float("nan")},
    {"start_time": float("inf")},
    {"height_omega": float("-inf")},
    {"point[2]": float("nan")},  # numpy's repr of the array in the message
    {"trajectory": "circle", "center": [0.25, float("-inf"), -1.0]},
    {"trajectory": "line", "end_point[3]": float("inf")},
])
def test_bad_parameters_are_refused_with_the_python_message(paths, tmp_path, values):
    from fmpy.fmi1 import FMICallException

    tag = "bad_" + "_".join(f"{k}{v}" for k, v in values.items()).replace("[", "").replace("]", "").replace(",", "")
    messages = []
    for t in pair(paths, tmp_path, tag, values):
        with pytest.raises(FMICallException):
            t.slave.exitInitializationMode()
        messages.append(t.messages(3))
    assert len(messages[0]) == 1 and messages[1] == messages[0], messages


# ---------------------------------------------------------------------------------------------- FMU state
def test_fmu_state_and_its_serialization_restore_the_trajectory_and_its_switch(paths, tmp_path):
    def step(twin, k):
        if k == 30:
            twin.set({"trajectory": "triangle"})  # the origin of the switch is part of the state
        twin.slave.doStep(k * 0.01, 0.01)
        return twin.reals(OUTPUTS)

    reference, unrestored = assert_state_restores(paths[NATIVE], tmp_path, {"trajectory": "hover", "speed": 0.6},
                                                  step, 40, 400)
    assert reference.tobytes() != unrestored.tobytes()


# ---------------------------------------------------------------------------------------------- shipped scenarios
@pytest.mark.parametrize("scenario, stop_time", [
    ("chapter3/section_3_5_2_triangle.yaml", 14.0),  # past the first corner (12.5 s)
    ("chapter4/section_4_6_circle.yaml", 3.0),
    pytest.param("chapter4/section_4_5_1_known_delay_predictor.yaml", 3.0, marks=pytest.mark.slow),
    ("chapter5/section_5_4_line_delay_125.yaml", 6.0),
])
def test_shipped_scenarios_with_the_native_reference_equal_the_python_ones_bit_for_bit(scenario, stop_time):
    python, native = run_swapped(ROOT / "scenarios" / scenario, {PYTHON: NATIVE}, stop_time)
    assert python.shape == native.shape and python.shape[0] > 100
    assert python.tobytes() == native.tobytes()
