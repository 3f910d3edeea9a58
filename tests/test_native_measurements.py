"""MeasurementsC (fmus/native/measurements), the native C twin of the pythonfmu Measurements: the same model
description; the same samples bit for bit, noise included (its random numbers are numpy's, drawn by
fmus/native/common/qcs_numpy_random.h from the same seeds and spawned streams), for every sensor option (sample
rates that the step does or does not divide, the velocity filter and the plain difference, biases and their
random walks, noise off, angles wrapped); the same warnings and refusals with the same messages; an FMU state
that restores the random streams; and the shipped scenarios that use Measurements, bit for bit, with it in place.
Bit-identical, not merely close: the twin performs the Python model's float operations in their order."""
import math

import numpy as np
import pytest

from orchestrator.fmi.build import build_fmu, builtin_components, builtin_fmu_path
from tests.conftest import ROOT
from tests.native_twins import (assert_refused_as_python, assert_same_runs, assert_state_restores,
                                compare_descriptions, compile_sources_alone, pair, run_completed, run_swapped)

SOURCE = ROOT / "fmus" / "native" / "measurements"
PYTHON, NATIVE = "Measurements", "MeasurementsC"
OUTPUTS = [f"{n}[{i}]" for n in ("p_meas", "v_meas", "eta_meas", "omega_meas") for i in (1, 2, 3)] + ["psi_dot_meas"]
INPUTS = [f"{n}[{i}]" for n in ("p", "eta", "omega") for i in (1, 2, 3)]


@pytest.fixture(scope="module")
def paths(fmu_cache):
    return {name: builtin_fmu_path(name) for name in (PYTHON, NATIVE)}


# ---------------------------------------------------------------------------------------------- the FMU itself
def test_it_is_a_builtin_with_the_variables_of_the_python_measurements(paths):
    assert builtin_components()[NATIVE] == SOURCE
    assert build_fmu(SOURCE).path == paths[NATIVE]
    assert compare_descriptions(paths[PYTHON], paths[NATIVE]) == 51


def test_its_sources_compile_on_their_own(paths, tmp_path):
    compile_sources_alone(paths[NATIVE], tmp_path)


# ---------------------------------------------------------------------------------------------- every option
SENSORS = {
    "defaults": {},  # Vicon 100 Hz with noise and filter, the AHRS at every step, seed 0
    "biases_and_walks": {"seed": 7, "ahrs_rate": 250.0, "eta_bias": [0.01, -0.02, 0.03],
                         "omega_bias": [-0.001, 0.002, 0.0], "eta_bias_random_walk": [0.002, 0.0, 0.004],
                         "omega_bias_random_walk": [0.01, 0.02, 0.03], "position_noise": [0.002, 0.0, 0.005]},
    "plain_difference": {"seed": 2**31 - 1, "vicon_rate": 200.0, "velocity_filter_time_constant": 0.0,
                         "v0": [0.1, -0.2, 0.3], "eta_noise": [0.05, 0.05, 0.05]},
    "jittered_rates": {"seed": 12, "vicon_rate": 30.0, "ahrs_rate": 70.0, "omega_noise": [0.0, 0.1, 0.2]},
    "fast_vicon": {"seed": 3, "vicon_rate": 250.0},  # above the 200 Hz of Section 2.2: a warning
    "noise_off": {"noise": False, "eta_bias": [0.1, 0.1, 0.1], "omega_bias_random_walk": [1.0, 1.0, 1.0]},
}


def _inputs(rng, steps):
    """Inputs for each step: a drifting position, and angles that wander across +-pi (yaw from 3.0 rad, roll
    with jumps to +-7 rad), so the wrap of roll and yaw runs both ways."""
    x = np.zeros((steps + 1, 9))
    x[0] = [0.4, -0.3, -1.0, 0.1, -0.05, 3.0, 0.2, -0.1, 0.05]
    for k in range(1, steps + 1):
        x[k] = x[k - 1] + rng.normal(0.0, [0.01, 0.01, 0.01, 0.05, 0.02, 0.05, 0.1, 0.1, 0.1])
        if k % 97 == 0:
            x[k, 3] = rng.choice([-7.0, 7.0, math.pi, -math.pi])
    return x


def _sample_both(twins, rng, steps):
    """The outputs in Initialization Mode and after each of `steps` steps of random size (0.5 ms to 37 ms, most
    1 ms, the first 1 ms), the inputs set before each step. Returns the inputs and one array of outputs per FMU."""
    inputs = _inputs(rng, steps)
    sizes = rng.choice([0.001, 0.001, 0.001, 0.0005, 0.002, 0.0013, 0.037], size=steps)
    sizes[0] = 0.001
    outputs = []
    for t in twins:
        t.set(dict(zip(INPUTS, inputs[0])))
        out = [t.reals(OUTPUTS)]
        t.slave.exitInitializationMode()
        time = 0.0
        for k in range(steps):
            t.set(dict(zip(INPUTS, inputs[k + 1])))
            t.slave.doStep(time, float(sizes[k]))
            out.append(t.reals(OUTPUTS))
            time += float(sizes[k])
        outputs.append(np.array(out))
    return inputs, outputs


@pytest.mark.parametrize("name", sorted(SENSORS))
def test_every_sensor_option_samples_bit_for_bit_as_the_python_model(paths, tmp_path, name):
    twins = pair(paths, tmp_path, name, SENSORS[name])
    inputs, (python, native) = _sample_both(twins, np.random.default_rng(sorted(SENSORS).index(name)), 600)
    assert python.tobytes() == native.tobytes()
    warnings = [t.messages(1) for t in twins]
    assert warnings[1] == warnings[0]
    assert all(m.startswith("vicon rate") or m.startswith("ahrs rate") or m.startswith("vicon_rate")
               for m in warnings[0])
    for t in twins:
        assert t.messages(3) == []
        t.close()
    p_meas, eta_meas = python[:, 0:3], python[:, 6:9]
    held = np.all(np.diff(p_meas, axis=0) == 0.0, axis=1)
    assert held.any() and not held.all()  # the Vicon held between samples and sampled
    assert np.all((eta_meas[:, [0, 2]] > -math.pi) & (eta_meas[:, [0, 2]] <= math.pi))
    assert (np.abs(inputs[:, [3, 5]]) > math.pi).any()  # and the wrap had work to do
    if name == "noise_off":
        assert np.array_equal(python[:, 6:9][:, 1], inputs[:, 4])  # pitch passes through, bit for bit
    else:
        assert not np.array_equal(python[:, 7], inputs[:, 4])  # the noise is on
    if name == "fast_vicon":
        assert warnings[0][0] == "vicon_rate 250 Hz exceeds the 200 Hz of the Vicon system (Section 2.2)"
    if name == "jittered_rates":  # the first step, 1 ms, divides neither period: each clock says so once
        assert warnings[0] == [f"{sensor} rate {rate} Hz: the step 0.001 s does not divide the sample period {period} "
                               f"s; each sample is taken at the first step boundary at or after its instant, so the "
                               f"sampling jitters by up to one step" for sensor, rate, period in
                               (("vicon", 30, "0.0333333"), ("ahrs", 70, "0.0142857"))]


# ---------------------------------------------------------------------------------------------- bad parameters
@pytest.mark.parametrize("values", [
    {"vicon_rate": 0.0},
    {"vicon_rate": float("inf")},
    {"vicon_rate": float("nan")},
    {"position_noise[2]": -0.1},
    {"position_noise[2]": float("inf")},
    {"velocity_filter_time_constant": -0.01},
    {"velocity_filter_time_constant": float("inf")},
    {"v0[3]": float("nan")},
    {"ahrs_rate": -1.0},
    {"ahrs_rate": float("inf")},
    {"eta_noise[1]": float("inf")},
    {"omega_noise[3]": -1e-3},
    {"eta_bias[2]": float("-inf")},
    {"omega_bias[1]": float("nan")},
    {"eta_bias_random_walk[1]": float("inf")},
    {"omega_bias_random_walk[2]": -0.5},
    {"seed": -3},
    {"omega_bias[2]": float("inf"), "v0[1]": float("-inf")},  # the first the Python model checks is reported
])
def test_bad_parameters_are_refused_with_the_python_message(paths, values):
    assert_refused_as_python(paths, PYTHON, NATIVE, values)


# ---------------------------------------------------------------------------------------------- FMU state
def test_fmu_state_and_its_serialization_restore_the_random_streams(paths, tmp_path):
    """Restored at 0.3 s, the run draws the same Vicon and AHRS noise and bias walks again."""
    def step(twin, k):
        twin.set({"p[1]": 0.01 * k, "eta[3]": 3.1 + 0.001 * k, "omega[2]": math.sin(0.1 * k)})
        twin.slave.doStep(k * 0.001, 0.001)
        return twin.reals(OUTPUTS)

    parameters = {"seed": 99, "ahrs_rate": 500.0, "eta_bias_random_walk": [0.01, 0.01, 0.01]}
    reference, unrestored = assert_state_restores(paths[NATIVE], tmp_path, parameters, step, 300, 500)
    assert reference.tobytes() != unrestored.tobytes()


# ---------------------------------------------------------------------------------------------- shipped scenarios
DISTURBED = [f"chapter3/section_3_{s}_disturbed.yaml" for s in ("4_initial_velocity", "5_1_hover_integral",
                                                                  "5_2_triangle")]
DISTURBED += [f"chapter5/section_5_4_{s}_disturbed.yaml"
              for s in ("hover_delay_025", "hover_delay_125", "hover_delay_225", "line_delay_025", "line_delay_225")]


def test_the_disturbed_hover_with_implementation_native_sensors_equals_the_python_one_bit_for_bit():
    """The representative quick case, through the scenario's choice: `components.sensors.implementation: native`
    finds the twin (the top-level `implementation: native` is tested for every twin in
    tests/test_implementation_choice.py)."""
    import orchestrator

    raw = orchestrator.load(ROOT / "scenarios" / "chapter3" / "section_3_4_hover_disturbed.yaml").raw
    python = run_completed(raw, settings={"stop_time": 1.0})
    native = run_completed(raw, settings={"stop_time": 1.0, "components.sensors.implementation": "native"})
    assert native.summary["components"]["sensors"]["model_identifier"] == NATIVE
    assert python.summary["components"]["sensors"]["model_identifier"] == PYTHON
    a, _ = assert_same_runs(python, native)  # every recorded signal, bit for bit
    measured, true = (a[:, 1 + python.labels.index(f"{n}[1]")] for n in ("sensors.p_meas", "plant.p"))  # 0: time
    assert 1e-4 < np.std(measured - true) < 1e-2  # the Vicon noise (1 mm) is in it


@pytest.mark.parametrize("scenario, stop_time", [
    pytest.param("chapter5/section_5_4_line_delay_125_disturbed.yaml", 8.0, marks=pytest.mark.slow),
    *(pytest.param(s, 3.0, marks=[pytest.mark.slow, pytest.mark.exhaustive]) for s in DISTURBED),
])
def test_shipped_scenarios_with_the_native_measurements_equal_the_python_ones_bit_for_bit(scenario, stop_time):
    python, native = run_swapped(ROOT / "scenarios" / scenario, {PYTHON: NATIVE}, stop_time)
    assert python.shape == native.shape and python.shape[0] > 100
    assert python.tobytes() == native.tobytes()  # every recorded signal, the measured noisy ones included


def test_every_shipped_scenario_with_measurements_is_in_the_sweep():
    import yaml

    def uses_measurements(path):
        text = path.read_text()
        if PYTHON not in text and "base:" not in text:
            return False
        raw = yaml.safe_load(text)
        if not isinstance(raw, dict):
            return False
        if any(isinstance(c, dict) and c.get("fmu") == PYTHON for c in (raw.get("components") or {}).values()):
            return True
        return bool(raw.get("base")) and uses_measurements(path.parent / raw["base"])  # extends its base

    shipped = sorted(str(p.relative_to(ROOT / "scenarios")) for p in (ROOT / "scenarios").rglob("*.yaml")
                     if uses_measurements(p))
    assert shipped == sorted(DISTURBED + ["chapter3/section_3_4_hover_disturbed.yaml",
                                          "chapter5/section_5_4_line_delay_125_disturbed.yaml"])
