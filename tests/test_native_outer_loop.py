"""OuterLoopC (fmus/native/outer_loop), the native C twin of the pythonfmu OuterLoop: the same model description,
the same outputs bit for bit for every controller of Chapters 3-5 (both saturations, with and without the
integrator, scripted inputs deep into the saturations), the same tunables in Step Mode, the same refusals and
design warnings, an FMU state that restores the integrator, and the shipped scenarios of Chapters 3, 4 and 5
unchanged, bit for bit, with it in place of OuterLoop."""
import math

import numpy as np
import pytest

from orchestrator.fmi.build import build_fmu, builtin_components, builtin_fmu_path
from tests.conftest import ROOT
from tests.native_twins import assert_state_restores, compare_descriptions, compile_sources_alone, pair, run_swapped

SOURCE = ROOT / "fmus" / "native" / "outer_loop"
PYTHON, NATIVE = "OuterLoop", "OuterLoopC"
VECTORS = ("p", "v", "eta", "omega", "p_d", "v_d", "a_d", "u_offset")
INPUTS = [f"{n}[{i}]" for n in VECTORS for i in (1, 2, 3)] + ["psi_dot", "psi_d"]
OUTPUTS = ["T", "phi_d", "theta_d", "psi_d_out", "phi_m", "theta_m", "T_max", "u[1]", "u[2]", "u[3]"]

# Table 3.4 levels of the shipped Section 3.5 scenarios, and Table 5.1 (hard, L = M, Remark 5.6)
TABLE_3_4 = {"k1": [1.0] * 3, "k2": [0.8] * 3, "k3": [3.6] * 3, "M3": [4.5] * 3, "L3": [4.2749999999999995] * 3,
             "M2": [0.6895574999999999] * 3, "L2": [0.6550796249999999] * 3, "M1": [0.1056643435125] * 3,
             "L1": [0.10038112633687499] * 3}
TABLE_5_1 = {"k1": [1.0] * 3, "k2": [1.0] * 3, "M2": [5.0] * 3, "L2": [5.0] * 3, "M1": [0.72] * 3, "L1": [0.72] * 3}


@pytest.fixture(scope="module")
def paths(fmu_cache):
    return {name: builtin_fmu_path(name) for name in (PYTHON, NATIVE)}


def test_it_is_a_builtin_with_the_variables_of_the_python_outer_loop(paths, tmp_path):
    assert builtin_components()[NATIVE] == SOURCE
    assert build_fmu(SOURCE).path == paths[NATIVE]
    assert compare_descriptions(paths[PYTHON], paths[NATIVE]) == 86
    compile_sources_alone(paths[NATIVE], tmp_path)


# ---------------------------------------------------------------------------------------------- every variant
def _random_levels(rng, levels, corner=False):
    """Per-axis levels, innermost first, with M_i below L_(i+1) (sometimes L = M: a hard corner in (3.18))."""
    out, outer = {}, rng.uniform(2.0, 5.0, 3)
    for level in range(levels, 0, -1):
        m = outer if level == levels else rng.uniform(0.1, 0.2, 3) * out[f"L{level + 1}"]
        ratio = np.ones(3) if corner else rng.uniform(0.8, 0.99, 3)
        out[f"M{level}"], out[f"L{level}"] = m.tolist(), (ratio * m).tolist()
    for level in range(1, levels + 1):
        out[f"k{level}"] = rng.uniform(0.5, 4.0, 3).tolist()
    return out


def _inputs(rng, k):
    """Errors of metres (into the saturations) and small ones (their linear regions), rates that make the
    integrator's rotation both tiny (its series) and large."""
    scale = 3.0 if k % 50 < 10 else 0.05
    eta = rng.normal(0.0, 0.2, 3)
    eta[2] += rng.choice([0.0, 2 * math.pi, -3.0])
    omega = rng.normal(0.0, 0.5 if k % 3 else 1e-4, 3)
    return np.concatenate([rng.normal(0.0, scale, 3), rng.normal(0.0, scale, 3), eta, omega,
                           rng.normal(0.0, 1.0, 3), rng.normal(0.0, 0.5, 3), rng.normal(0.0, 0.5, 3),
                           rng.normal(0.0, 0.3, 3), [rng.normal(0.0, 0.8) if k % 3 else 1e-4, rng.normal(0.0, 1.0)]])


def side_by_side(twins, rng, steps, changes=None):
    """Both FMUs fed the same random inputs over `steps` steps of random size; outputs in Initialization Mode
    and after each step (changes[k] set in Step Mode before step k). One array per FMU."""
    first = _inputs(rng, 0).tolist()
    for t in twins:
        t.slave.setReal([t.vars[n].valueReference for n in INPUTS], first)
    outputs = [[t.reals(OUTPUTS)] for t in twins]
    for t in twins:
        t.slave.exitInitializationMode()
    time = 0.0
    for k in range(steps):
        values = _inputs(rng, k).tolist()
        h = float(rng.choice([0.001, 0.002, 0.0005, 0.05]))
        for t, out in zip(twins, outputs):
            if changes and k in changes:
                t.set(changes[k])
            t.slave.setReal([t.vars[n].valueReference for n in INPUTS], values)
            t.slave.doStep(time, h)
            out.append(t.reals(OUTPUTS))
        time += h
    return [np.array(out) for out in outputs]


VARIANTS = [(c, s, i) for c in ("body_nested", "body_nested_integral", "body_tracking", "npsi_nested")
            for s in ("smooth", "hard") for i in (False, True) if not (c == "body_nested" and i)]


@pytest.mark.parametrize("controller, saturation, integral", VARIANTS)
@pytest.mark.parametrize("levels", ["random", "corner", "tables"])
def test_every_nested_controller_equals_the_python_one_bit_for_bit(paths, tmp_path, controller, saturation,
                                                                   integral, levels):
    seed = VARIANTS.index((controller, saturation, integral)) * 3 + ["random", "corner", "tables"].index(levels)
    rng = np.random.default_rng(seed)
    n = 3 if integral or controller == "body_nested_integral" else 2
    if levels == "tables":
        parameters = TABLE_3_4 if n == 3 else TABLE_5_1
    else:
        parameters = _random_levels(rng, n, corner=levels == "corner")
    parameters = {"controller": controller, "saturation": saturation, "integral": integral,
                  "mass": float(rng.uniform(1.0, 2.0)), **parameters}
    twins = pair(paths, tmp_path, f"{controller}_{saturation}_{integral}_{levels}", parameters)
    python, native = side_by_side(twins, rng, 600)
    assert python.tobytes() == native.tobytes()
    u = python[:, 7:10]
    assert np.any(np.abs(u) >= 0.9 * np.array(parameters[f"M{n}"]))  # the outer level saturated
    assert np.any(np.abs(u) < 0.5 * np.array(parameters[f"L{n}"]))  # and ran in its linear region
    for t in twins:
        assert t.messages(3) == []
        t.close()


@pytest.mark.parametrize("seed", [1, 2])
def test_the_linear_law_equals_the_python_one_bit_for_bit(paths, tmp_path, seed):
    rng = np.random.default_rng(100 + seed)
    K = np.hstack([-rng.uniform(0.5, 3.0) * np.eye(3), -rng.uniform(1.0, 4.0) * np.eye(3)])
    K += rng.normal(0.0, 0.1, (3, 6)) * (seed == 2)  # a full gain, every product summed
    twins = pair(paths, tmp_path, f"linear_{seed}", {"controller": "npsi_linear", "K": K.tolist(), "g": 9.81})
    python, native = side_by_side(twins, rng, 600)
    assert python.tobytes() == native.tobytes()
    assert np.all(python[:, 6] == 0.0) and np.all(python[:, 4] == math.pi / 2)  # no thrust bound
    for t in twins:
        t.close()


def test_tunables_in_step_mode_switch_as_in_python(paths, tmp_path):
    """The saturation switched with the integrator kept; the integral switched on (xi from 0) and off, the
    bounds following the levels in use; a refused switch (integral with body_nested) with the same message."""
    from fmpy.fmi1 import FMICallException

    twins = pair(paths, tmp_path, "tunables", {"controller": "npsi_nested", **TABLE_3_4})
    changes = {100: {"saturation": "hard"}, 200: {"integral": True}, 300: {"saturation": "smooth"},
               400: {"integral": False}, 500: {"integral": True}}
    python, native = side_by_side(twins, np.random.default_rng(7), 600, changes=changes)
    assert python.tobytes() == native.tobytes()
    assert python[150, 6] != python[250, 6]  # T_max of two levels, then of three
    body = pair(paths, tmp_path, "refused", {"controller": "body_nested"})
    for t in body:
        t.slave.exitInitializationMode()
        with pytest.raises(FMICallException):
            t.set({"integral": True})
        with pytest.raises(FMICallException):
            t.set({"mass": 2.0})
    assert body[0].messages(3) == body[1].messages(3) and len(body[0].messages(3)) == 2
    for t in twins + body:
        t.close()


# ---------------------------------------------------------------------------------------------- refusals, warnings
@pytest.mark.parametrize("values", [
    {"controller": "pid"},
    {"saturation": "soft"},
    {"mass": 0.0},
    {"g": float("nan")},
    {"k2[3]": -0.8},
    {"L1[2]": 0.0},
    {"k1[1]": float("inf")},
    {"M2[3]": float("inf")},
    {"L1[1]": 0.7},  # L > M, smooth
    {"L2": [4.0, 3.9, 3.0], "saturation": "hard"},  # L > M, hard
    {"M2[1]": 1e160},  # levels too far apart for (3.18)
    {"M3[2]": 1.7e308, "L3[2]": 1.7e308, "integral": True, "controller": "npsi_nested"},  # T_max not finite
    {"M2": [1.7e308] * 3, "L2": [1.7e308] * 3, "controller": "body_tracking"},
    {"controller": "npsi_linear", "integral": True},
    {"controller": "npsi_linear", "K[2,5]": float("nan")},
    {"controller": "body_nested", "integral": True},
])
def test_bad_parameters_are_refused_with_the_python_message(paths, tmp_path, values):
    from fmpy.fmi1 import FMICallException

    tag = "bad_" + "_".join(f"{k}{v}" for k, v in values.items()).replace("[", "").replace("]", "").replace(",", "")
    messages = []
    for t in pair(paths, tmp_path, tag.replace(" ", ""), values):
        with pytest.raises(FMICallException):
            t.slave.exitInitializationMode()
        messages.append(t.messages(3))
    assert len(messages[0]) == 1 and messages[1] == messages[0], messages


@pytest.mark.parametrize("values", [
    {},  # Table 3.3: every condition holds
    {"M1": [0.3, 0.3, 0.25], "L1": [0.24] * 3},  # property 5 fails: unequal ratios M_1j / L_2j
    {"controller": "body_nested_integral", **TABLE_3_4},
    {"controller": "body_nested_integral", "k3": [0.01] * 3, "M2": [0.9, 0.8, 0.7], "L2": [0.6] * 3},  # (3.12), [2,3]
    {"controller": "npsi_nested", "k1": [1.0] * 3, "k2": [0.2] * 3, "L2": [3.0, 3.5, 3.7]},  # k2 > k1/4
    {"M2": [1e300] * 3, "L2": [1e300] * 3, "M1": [1e299] * 3, "L1": [1e299] * 3},  # overflowed: all fail
])
def test_design_warnings_are_those_of_the_python_model(paths, tmp_path, values):
    twins = pair(paths, tmp_path, f"design_{len(values)}_{sorted(values)}".replace(" ", "").replace("'", ""), values)
    for t in twins:
        t.reals(OUTPUTS)  # a trial initialization: its messages wait for the one that stands
        t.slave.exitInitializationMode()
    python, native = (t.messages(1) for t in twins)
    assert native == python
    assert (python == []) == (values in ({}, {"controller": "body_nested_integral", **TABLE_3_4}))


# ---------------------------------------------------------------------------------------------- FMU state
def test_fmu_state_and_its_serialization_restore_the_integrator(paths, tmp_path):
    rng = np.random.default_rng(21)
    inputs = [_inputs(rng, k).tolist() for k in range(300)]

    def step(twin, k):
        twin.slave.setReal([twin.vars[n].valueReference for n in INPUTS], inputs[k])
        twin.slave.doStep(k * 0.01, 0.01)
        return twin.reals(OUTPUTS)

    reference, unrestored = assert_state_restores(paths[NATIVE], tmp_path, {"controller": "body_tracking",
                                                                            "integral": True, **TABLE_3_4},
                                                  step, 100, 300)
    assert reference.tobytes() != unrestored.tobytes()  # the integrator of the first 100 steps is in the state


# ---------------------------------------------------------------------------------------------- shipped scenarios
# 2 s: every controller variant in flight, saturated at the start (the whole lengths: the exhaustive sweeps of
# tests/test_all_native.py and tests/test_native_quadrotor_plant.py)
@pytest.mark.parametrize("scenario, stop_time", [
    ("chapter3/section_3_4_hover.yaml", 2.0),  # body_nested, smooth
    ("chapter3/section_3_4_initial_velocity_disturbed.yaml", 2.0),
    ("chapter3/section_3_5_1_hover_integral_disturbed.yaml", 2.0),  # body_nested_integral
    ("chapter3/section_3_5_2_triangle.yaml", 2.0),  # body_tracking with the integral
    pytest.param("chapter4/section_4_5_1_known_delay_predictor.yaml", 3.0,  # npsi_linear, the predictor's offset
                 marks=pytest.mark.slow),
    ("chapter4/section_4_6_circle.yaml", 2.0),
    ("chapter5/section_5_4_hover_delay_125_disturbed.yaml", 2.0),  # npsi_nested, hard
    ("chapter5/section_5_4_line_delay_025.yaml", 2.0),
])
def test_shipped_scenarios_with_the_native_outer_loop_equal_the_python_ones_bit_for_bit(scenario, stop_time):
    python, native = run_swapped(ROOT / "scenarios" / scenario, {PYTHON: NATIVE}, stop_time)
    assert python.shape == native.shape and python.shape[0] > 100
    assert python.tobytes() == native.tobytes()


@pytest.mark.slow  # 14 s of tracking; both twins together fly in the quick pass in tests/test_all_native.py
@pytest.mark.parametrize("scenario", ["chapter3/section_3_5_2_triangle.yaml", "chapter5/section_5_4_line_delay_125.yaml"])
def test_both_twins_together_fly_the_tracking_scenarios_bit_for_bit(scenario):
    python, native = run_swapped(ROOT / "scenarios" / scenario, {PYTHON: NATIVE, "Reference": "ReferenceC"}, 14.0)
    assert python.tobytes() == native.tobytes()


# ---------------------------------------------------------------------------------------------- libcosim
def test_libcosim_runs_both_twins_connected_as_it_runs_the_python_fmus(paths):
    """libcosim (C++, its own FMI host) steps ReferenceC -> OuterLoopC (the triangle, body_tracking with the
    integral) and, apart, Reference -> OuterLoop: the outputs after 3 s are the same bits."""
    from tests.test_build import _libcosim_run

    connect = [(("ref", f"{n}[{i}]"), ("outer", f"{n}[{i}]")) for n in ("p_d", "v_d", "a_d") for i in (1, 2, 3)]
    measured = {"p[1]": 0.45, "p[2]": 0.52, "p[3]": -1.1, "v[1]": 0.02, "eta[3]": 0.1, "omega[3]": 0.3}

    def setup(ex, idx, refs):
        ex.string_initial_value(idx["ref"], refs["ref"]["trajectory"], "triangle")
        ex.real_initial_value(idx["ref"], refs["ref"]["speed"], 0.5)
        ex.string_initial_value(idx["outer"], refs["outer"]["controller"], "body_tracking")
        ex.boolean_initial_value(idx["outer"], refs["outer"]["integral"], True)
        for name, value in {**measured, **{f"{n}[{i}]": v for n, values in TABLE_3_4.items()
                                           for i, v in enumerate(values, 1)}}.items():
            ex.real_initial_value(idx["outer"], refs["outer"][name], value)

    values = []
    for outer, ref in ((PYTHON, "Reference"), (NATIVE, "ReferenceC")):
        value = _libcosim_run({"ref": builtin_fmu_path(ref), "outer": builtin_fmu_path(outer)}, setup, connect,
                              300)
        values.append([value("outer", name) for name in OUTPUTS])
    assert np.array(values[0]).tobytes() == np.array(values[1]).tobytes()
    assert values[0][0] > 10.0 and values[0][7] != 0.0  # a thrust near the weight, a horizontal command


def test_the_plots_of_a_run_with_the_twins_are_those_of_the_python_run(tmp_path):
    """orchestrator plot finds the reference, outer and inner loop also when they are native twins."""
    import orchestrator
    from orchestrator.analysis.plots import make_figures

    raw = orchestrator.load(ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml").raw
    figures = {}
    for tag, fmus in (("python", {}), ("native", {"ref": "ReferenceC", "outer": NATIVE,
                                                   "inner": "AttitudeControllerC"})):
        for name, fmu in fmus.items():
            raw["components"][name]["fmu"] = fmu
        orchestrator.run(raw, set={"stop_time": 1.0}, out=tmp_path / tag)
        figures[tag] = sorted(make_figures(tmp_path / tag))
    assert figures["native"] == figures["python"] and "thrust" in figures["python"]
