"""QuadrotorPlantC (fmus/native/quadrotor_plant), the native C twin of the pythonfmu QuadrotorPlant: the same model
description, the same results bit for bit (the C model performs CPython's float operations in the Python model's
order, so every comparison here is bitwise: none needs the 1e-12 allowance), in every input mode, with and without
the rotors, motor lag, limits, drag, wind, external force, ideal attitude, RK4 sub-steps and the ground contact;
the same parameter refusals and warning; FMU state save/restore; shipped scenarios with the plant swapped."""
import math
import zipfile

import numpy as np
import pytest
import yaml

from orchestrator.fmi.build import build_fmu, builtin_components, builtin_fmu_path
from tests.conftest import ROOT
from tests.helpers import fmu_in_initialization
from tests.native_twins import (assert_refused_as_python, assert_same_runs, assert_state_round_trip,
                                 compare_descriptions, run_completed)

SOURCE = ROOT / "fmus" / "native" / "quadrotor_plant"
PYTHON, NATIVE = "QuadrotorPlant", "QuadrotorPlantC"
MASS, G = 1.6, 9.8
VECTORS = {"p": 3, "v": 3, "eta": 3, "omega": 3, "eta_dot": 3, "rotor_speed": 4}
OUTPUTS = [f"{name}[{i}]" for name, n in VECTORS.items() for i in range(1, n + 1)]


def _flat(values):
    """Vector values by element name: {"p0": [a, b, c]} -> {"p0[1]": a, "p0[2]": b, "p0[3]": c}."""
    out = {}
    for name, value in values.items():
        if isinstance(value, list):
            out.update({f"{name}[{i}]": float(x) for i, x in enumerate(value, 1)})
        else:
            out[name] = value
    return out


@pytest.fixture(scope="module")
def paths(fmu_cache):
    return {name: builtin_fmu_path(name) for name in (PYTHON, NATIVE)}


# ---------------------------------------------------------------------------------------------- the FMU itself
def test_it_is_a_builtin_registered_after_its_python_twin(paths):
    components = builtin_components()
    assert components[NATIVE] == SOURCE
    names = list(components)
    assert names.index(NATIVE) == names.index(PYTHON) + 1
    result = build_fmu(SOURCE)
    assert result.model_identifier == NATIVE and result.path == paths[NATIVE]
    with zipfile.ZipFile(paths[NATIVE]) as z:  # the sources a foreign build needs travel with it
        assert {"sources/quadrotor_plant_model.c", "sources/quadrotor_plant_model.h",
                "sources/fmi2_quadrotor_plant.c"} <= set(z.namelist())


def test_its_variables_are_those_of_the_python_plant(paths):
    assert compare_descriptions(paths[PYTHON], paths[NATIVE]) == 72


# ---------------------------------------------------------------------------------------------- the plant alone
class Plant:
    """One plant FMU in Initialization Mode with its parameters set (tests.helpers.fmu_in_initialization)."""

    def __init__(self, path, name, parameters):
        self.model, self.inst = fmu_in_initialization(path, name, _flat(parameters))
        self.landed_vr = self.model.variables["landed"].vr

    def outputs(self):
        landed = self.inst._slave.getBoolean([self.landed_vr])[0]
        return np.array(self.inst.get_real_by_name(OUTPUTS) + [float(landed)])

    def errors(self):
        return [line for line in self.inst.log if line.startswith(("[error]", "[warning]"))]


def _fly(paths, name, parameters, inputs, steps):
    """Both plants side by side on the same inputs; the outputs (read in Initialization Mode, then after every
    step) of each, equal bit for bit, and their logs."""
    plants = [Plant(paths[kind], f"{kind}_{name}", parameters) for kind in (PYTHON, NATIVE)]
    trajectories = [[p.outputs()] for p in plants]
    for p in plants:
        p.inst.exit_initialization_mode()
    t = 0.0
    for values, h in zip(inputs, steps):
        for p, out in zip(plants, trajectories):
            p.inst.set_values(values)
            p.inst.do_step(t, h)
            out.append(p.outputs())
        t += h
    python, native = np.array(trajectories[0]), np.array(trajectories[1])
    assert python.shape == native.shape
    assert np.all(np.isfinite(python))
    assert python.tobytes() == native.tobytes(), np.abs(python - native).max(axis=0)
    logs = [p.errors() for p in plants]
    assert logs[1] == [m.replace(f"{PYTHON}: ", f"{NATIVE}: ") for m in logs[0]]
    for p in plants:
        p.inst.close()
    return python, logs[1]


def _inputs(rng, n, *, thrust=1.0, rotors=False, eta_cmd=False):
    """Scripted inputs around hover: noisy thrust and torques, an external force, wind velocity and the rate
    disturbance, commanded angles wrapping past +-pi; rotor speed commands around the hover speed."""
    hover = math.sqrt(MASS * G / 4 / 8.5e-6)
    out = []
    for k in range(n):
        values = {"T": MASS * G * thrust * (1.0 + 0.05 * rng.standard_normal()),
                  "force": rng.normal(0.0, 0.3, 3).tolist(), "wind_velocity": rng.normal(0.0, 2.0, 3).tolist(),
                  "wind_rate": (rng.normal(0.0, 0.05, 3) * (k % 7 != 0)).tolist()}  # zero now and then
        values["tau"] = (0.01 * np.sin(0.01 * k + np.arange(3)) + rng.normal(0.0, 0.002, 3)).tolist()
        if rotors:
            values["rotor_speed_cmd"] = (hover * (1.0 + 0.02 * np.sin(0.02 * k + np.arange(4)))
                                         + rng.normal(0.0, 20.0, 4)).tolist()
        if eta_cmd:
            cmd = 0.4 * np.sin(0.01 * k + np.arange(3)) + rng.normal(0.0, 0.02, 3)
            cmd[0] += 2.4 * (k > n // 2)  # rolled over: cos(phi) < 0 pivots the solve of (2.8) otherwise
            cmd[2] += 2 * math.pi * rng.choice([0, 1, -2])  # the yaw rate taken the short way round
            values["eta_cmd"] = cmd.tolist()
        out.append(_flat({name: v if isinstance(v, list) else float(v) for name, v in values.items()}))
    return out


START = {"p0": [0.3, -0.2, -1.0], "v0": [0.2, 0.1, -0.1], "eta0": [0.05, -0.04, 2.9], "omega0": [0.1, -0.2, 0.05]}
CASES = {
    "thrust_torque": ({}, {}),
    "thrust_torque_start_drag_wind": ({**START, "drag_coefficient": 0.1}, {}),
    "section_3_4_rotor_torques_motor_lag": ({"rotor_inertia_torques": True, "motor_time_constant": 0.03,
                                             "drag_coefficient": 0.1, **START}, {}),
    "rotor_torques_without_motor_model": ({"rotor_inertia_torques": True}, {}),
    "thrust_torque_speed_limits": ({"rotor_speed_min": 600.0, "rotor_speed_max": 700.0}, {}),
    "rotor_speeds_lag_limits": ({"input_mode": "rotor_speeds", "motor_time_constant": 0.02, "rotor_speed_min": 100.0,
                                 "rotor_speed_max": 690.0, "rotor_inertia_torques": True, **START}, {"rotors": True}),
    "rotor_speeds_at_once": ({"input_mode": "rotor_speeds", "drag_coefficient": 0.05}, {"rotors": True}),
    "ideal_attitude": ({"ideal_attitude": True, "drag_coefficient": 0.1, "p0": [0.0, 0.0, -0.8]}, {"eta_cmd": True}),
    "ideal_attitude_ignores_rotors": ({"ideal_attitude": True, "rotor_inertia_torques": True,
                                       "motor_time_constant": 0.03, **START}, {"eta_cmd": True}),
}


@pytest.mark.parametrize("case", list(CASES))
def test_the_plant_alone_on_scripted_inputs_equals_the_python_one_bit_for_bit(paths, case):
    parameters, kinds = CASES[case]
    rng = np.random.default_rng(sorted(CASES).index(case))
    n = 400
    python, log = _fly(paths, case, {"mass": MASS, **parameters}, _inputs(rng, n, **kinds), [0.001] * n)
    speeds = python[:, 15:19]
    if parameters.get("rotor_inertia_torques") or "input_mode" in parameters or "rotor_speed_min" in parameters:
        if not parameters.get("ideal_attitude"):
            assert np.all(speeds[1:] > 0)  # the rotors are simulated
    else:
        assert np.all(speeds == 0)
    if "rotor_speed_max" in parameters:
        top = parameters["rotor_speed_max"]
        assert np.all(speeds <= top) and np.any(speeds[1:] > top - 5.0)  # the limit was reached
    if parameters.get("ideal_attitude"):
        assert np.any(np.abs(python[:, 9:12]) > 1.0)  # omega^b of the held command's rates, rolled over
    assert log == ([f"[warning] {NATIVE}: rotor_inertia_torques without a motor model (motor_time_constant = 0): "
                    "tau_r is an impulse per communication step; set motor_time_constant (e.g. 0.03 s)"]
                   if case == "rotor_torques_without_motor_model" else [])


@pytest.mark.parametrize("max_substep", [0.001, 0.0003, 0.002])
def test_rk4_sub_steps_on_varying_communication_steps_equal_the_python_ones(paths, max_substep):
    """Steps of 0.5, 1, 2.5 and 4 ms: from one to many equal RK4 sub-steps per communication step."""
    rng = np.random.default_rng(7)
    n = 300
    steps = [float(h) for h in rng.choice([0.0005, 0.001, 0.0025, 0.004], n)]
    parameters = {"max_substep": max_substep, "rotor_inertia_torques": True, "motor_time_constant": 0.03, **START}
    _fly(paths, f"substep_{max_substep}", parameters, _inputs(rng, n), steps)


# ---------------------------------------------------------------------------------------------- ground contact
def _schedule(n, phases, rng, **extra):
    """Inputs with the thrust (in weights m g) and horizontal force of each phase: [(steps, thrust, force_x)]."""
    out = []
    for steps, thrust, force_x in phases:
        for _ in range(steps):
            out.append(_flat({"T": MASS * G * thrust, "tau": rng.normal(0.0, 0.001, 3).tolist(),
                              "force": [force_x, 0.3 * force_x, 0.0], **extra}))
    assert len(out) == n
    return out


def test_take_off_hover_cut_fall_and_land_equal_the_python_plant(paths):
    """Set down on the ground (rotors stopped), idle below the weight (stays landed), climb, thrust cut (falls,
    lands inelastically, level), then pushed sideways: slides against friction, stops and stays."""
    rng = np.random.default_rng(3)
    phases = [(200, 0.5, 0.0), (400, 1.4, 0.0), (600, 0.0, 0.0), (300, 0.2, 8.0), (300, 0.2, 0.0)]
    n = sum(p[0] for p in phases)
    parameters = {"ground_contact": True, "ground_z": 0.0, "ground_friction": 0.5, "rotor_inertia_torques": True,
                  "motor_time_constant": 0.03, "eta0": [0.0, 0.0, 1.0]}
    python, log = _fly(paths, "take_off", parameters, _schedule(n, phases, rng), [0.001] * n)
    z, landed, speeds = python[:, 2], python[:, -1], python[:, 15:19]
    assert log == []
    assert np.all(z <= 0.0)  # never below the ground
    assert np.all(landed[:201] == 1.0) and np.all(speeds[0] == 0.0)  # at rest, rotors stopped at the start
    assert z[600] < -0.2 and np.all(landed[300:600] == 0.0)  # climbed
    touched = np.flatnonzero((z == 0.0) & (np.arange(n + 1) > 600))
    assert touched.size and np.all(python[touched[0]:, 5] == 0.0)  # landed: no vertical velocity, no bounce
    assert np.all(python[touched[0]:, 6:8] == 0.0)  # level at its heading
    pushed = python[1200:1500, 3]
    assert np.any(pushed != 0.0) and python[-1, 3] == 0.0 and landed[-1] == 1.0  # slid, stopped by friction


def test_falling_onto_a_raised_ground_with_sideways_speed_equals_the_python_plant(paths):
    rng = np.random.default_rng(4)
    n = 1500
    parameters = {"ground_contact": True, "ground_z": 2.0, "ground_friction": 0.35, "p0": [0.0, 0.0, 1.0],
                  "v0": [2.0, -1.0, 0.5], "eta0": [0.1, -0.05, 0.3], "input_mode": "rotor_speeds",
                  "rotor_speed_min": 50.0, "motor_time_constant": 0.02}
    hover = math.sqrt(MASS * G / 4 / 8.5e-6)
    inputs = _schedule(n, [(n, 0.0, 0.0)], rng, rotor_speed_cmd=[0.3 * hover] * 4)
    python, log = _fly(paths, "raised_ground", parameters, inputs, [0.001] * n)
    assert log == [] and np.all(python[:, 2] <= 2.0) and python[-1, 2] == 2.0
    assert python[-1, 3] == 0.0 and python[-1, 4] == 0.0 and python[-1, -1] == 1.0


# ---------------------------------------------------------------------------------------------- diverging flights
@pytest.mark.parametrize("parameters, inputs", [
    ({"rotor_inertia_torques": True, "motor_time_constant": 0.03},
     {"T": 1e5, "tau[1]": 1e4, "tau[2]": -3e3, "tau[3]": 5e3}),
    ({"input_mode": "rotor_speeds"}, {"rotor_speed_cmd[1]": 1e150, "rotor_speed_cmd[2]": 3.0}),
    ({"ground_contact": True}, {"T": 1e300, "force[1]": 1e300, "tau[1]": 1e300}),
    ({"ideal_attitude": True}, {"T": 1e200, "eta_cmd[1]": 1e300, "eta_cmd[2]": 0.3}),
], ids=["spin_up", "one_rotor_runaway", "ground_overflow", "ideal_overflow"])
def test_diverging_flights_overflow_the_same_way(paths, parameters, inputs):
    """A flight driven far beyond the doubles: the same values at every step, infinities and NaNs in the same
    places (the master's divergence_limit ends such a run long before). Only a NaN's sign may differ: x86 keeps
    the first operand's NaN when both are NaN, and the compiler may commute a sum or product of two NaNs."""
    plants = [Plant(paths[kind], f"{kind}_diverging", parameters) for kind in (PYTHON, NATIVE)]
    trajectories = [[], []]
    for p in plants:
        p.inst.exit_initialization_mode()
    for k in range(300):
        for p, out in zip(plants, trajectories):
            p.inst.set_values(inputs)
            p.inst.do_step(k * 0.001, 0.001)
            out.append(p.outputs())
    python, native = np.array(trajectories[0]), np.array(trajectories[1])
    assert np.array_equal(python, native, equal_nan=True)
    assert not np.all(np.isfinite(python)) or parameters.get("ideal_attitude")
    assert np.all(np.isinf(python) == np.isinf(native)) and np.all(np.signbit(python) | np.isnan(python)
                                                                    == np.signbit(native) | np.isnan(native))
    for p in plants:
        assert p.errors() == []
        p.inst.close()


def test_a_step_the_model_cannot_take_is_an_error_and_says_why(paths):
    from orchestrator.fmi.fmu import FmuCallError

    logs = {}
    for kind in (PYTHON, NATIVE):
        plant = Plant(paths[kind], f"{kind}_refused_step", {"ideal_attitude": True})
        plant.inst.exit_initialization_mode()
        plant.inst.set_values({"eta_cmd[2]": float("inf")})  # math.cos refuses it
        with pytest.raises(FmuCallError):
            plant.inst.do_step(0.0, 0.001)
        logs[kind] = plant.errors()
        plant.inst.close()
    assert logs[NATIVE] == [f"[error] {NATIVE}: do_step at t=0 failed: math domain error (eta_cmd is infinite)"]
    assert len(logs[PYTHON]) == 1 and logs[PYTHON][0].startswith(f"[error] {PYTHON}: do_step at t=0 failed:")
    assert logs[PYTHON][0].rstrip().endswith("ValueError: math domain error")


# ---------------------------------------------------------------------------------------------- the FMU state
def test_fmu_state_and_its_serialization_restore_the_flight(paths):
    rng = np.random.default_rng(12)
    parameters = {"ground_contact": True, "rotor_inertia_torques": True, "motor_time_constant": 0.03,
                  "input_mode": "rotor_speeds"}
    hover = math.sqrt(MASS * G / 4 / 8.5e-6)
    inputs = _schedule(600, [(300, 0.0, 0.0), (300, 0.0, 1.0)], rng, rotor_speed_cmd=[1.1 * hover] * 4)
    for k in range(300, 600):
        inputs[k].update(_flat({"rotor_speed_cmd": [0.5 * hover] * 4}))  # climb, then sink back to the ground
    plant = Plant(paths[NATIVE], "state", parameters)
    plant.inst.exit_initialization_mode()

    def run(p, first, last):
        out = []
        for k in range(first, last):
            p.inst.set_values(inputs[k])
            p.inst.do_step(k * 0.001, 0.001)
            out.append(p.outputs())
        return np.array(out)

    def reopened():
        fresh = Plant(paths[NATIVE], "restored", {})
        fresh.inst.exit_initialization_mode()
        return fresh

    # the state is taken at step 250: in the air, rotors lagging, contact left behind
    reference, fresh = assert_state_round_trip(plant, reopened, run, 250, 600, slave=lambda p: p.inst._slave,
                                               errors=lambda p: p.inst.log)
    assert reference[0, 2] < 0.0 and reference[-1, -1] == 1.0  # from the air back to landed
    plant.inst.close()
    fresh.inst.close()


# ---------------------------------------------------------------------------------------------- bad parameters
@pytest.mark.parametrize("values", [
    {"mass": 0.0},
    {"J[2]": -0.03},
    {"g": float("nan")},
    {"arm_length": -2.5e-7},
    {"input_mode": "speeds"},
    {"input_mode": "it's"},
    {"rotor_speed_max": 0.0, "motor_time_constant": -0.01},
    {"max_substep": 0.0},
    {"ground_friction": -0.1},
    {"rotor_speed_max": 500.0, "rotor_speed_min": 600.5},
    {"J[1]": float("inf")},
    {"arm_length": float("inf")},
    {"rotor_speed_min": float("inf")},
    {"eta0[3]": float("inf")},
    {"ground_contact": True, "ground_z": float("nan")},
    {"ground_contact": True, "ground_friction": float("inf")},
    {"ground_contact": True, "ground_z": -1.0, "p0[3]": -0.5},
    {"ground_contact": True, "eta0[1]": 0.1},
    {"ground_contact": True, "omega0[2]": -0.25, "v0[3]": 0.0},
    {"ground_contact": True, "ideal_attitude": True, "p0[3]": -1.0},
    {"thrust_coefficient": -1.0, "mass": -1.0},  # the first in declaration order is the one reported
])
def test_bad_parameters_are_refused_with_the_python_ones_message(paths, values):
    assert_refused_as_python(paths, PYTHON, NATIVE, values)


def test_a_refused_initialization_leaves_the_instance_usable_and_parameters_stay_fixed(paths):
    from orchestrator.fmi.fmu import FmuCallError

    _, inst = fmu_in_initialization(paths[NATIVE], "retry", {"input_mode": "speeds"})
    with pytest.raises(Exception):
        inst.get_real_by_name(["p[1]"])  # a read in Initialization Mode initializes, and is refused the same way
    assert inst.log == [f"[error] {NATIVE}: parameter input_mode = 'speeds': allowed values are thrust_torque, "
                        "rotor_speeds"]
    inst.set_values(_flat({"input_mode": "rotor_speeds", "p0": [1.0, 2.0, -3.0]}))
    assert inst.get_real_by_name(["p[1]", "p[2]", "p[3]"]) == [1.0, 2.0, -3.0]
    inst.exit_initialization_mode()
    inst.do_step(0.0, 0.001)
    logs = {}
    for name in (PYTHON, NATIVE):
        _, other = fmu_in_initialization(paths[name], f"fixed_{name}", {})
        other.exit_initialization_mode()
        with pytest.raises(FmuCallError):
            other.set_values({"mass": 2.0})
        with pytest.raises(FmuCallError):
            other.set_values({"ground_contact": True})
        logs[name] = [line for line in other.log if line.startswith("[error]")]
        other.close()
    assert len(logs[NATIVE]) == 2 and "is a fixed parameter" in logs[NATIVE][0]
    assert logs[NATIVE] == [m.replace(f"{PYTHON}: ", f"{NATIVE}: ") for m in logs[PYTHON]]
    inst.close()


# ---------------------------------------------------------------------------------------------- shipped scenarios
def _run(scenario, fmu, stop_time):
    from orchestrator.scenario.schema import merge_bases

    raw = yaml.safe_load(scenario.read_text())
    if "base" in raw:
        raw = merge_bases(raw, {}, scenario)[0]
    assert raw["components"]["plant"]["fmu"] == PYTHON
    # the divergence criteria find the vehicle by the model identifier QuadrotorPlant (orchestrator/scenario/system.py):
    # both runs go without them, on divergence_limit alone
    raw.pop("divergence", None)
    result = run_completed(raw, {"plant": fmu},  # the one line a user changes
                           None if stop_time is None else {"stop_time": stop_time})
    assert result.summary["components"]["plant"]["model_identifier"] == fmu
    return result


SCENARIOS = ["chapter3/section_3_4_hover.yaml", "chapter3/section_3_4_hover_disturbed.yaml",
             "chapter3/section_3_5_2_triangle_disturbed.yaml", "chapter4/section_4_6_hover.yaml",
             "chapter4/section_4_5_1_known_delay_predictor_full_plant.yaml",
             "chapter5/section_5_4_hover_delay_025_disturbed.yaml"]


def _compare(scenario, stop_time):
    python, native = _run(ROOT / "scenarios" / scenario, PYTHON, stop_time), \
        _run(ROOT / "scenarios" / scenario, NATIVE, stop_time)
    assert any(label.startswith("plant.") for label in python.labels)
    assert_same_runs(python, native)


# the hover's first 2 s are in the quick test of its whole 20 s below: the slow pass compares them again
@pytest.mark.parametrize("scenario", [pytest.param(s, marks=pytest.mark.slow) if s == "chapter3/section_3_4_hover.yaml"
                                      else s for s in SCENARIOS], ids=[s.split("/")[1][:-5] for s in SCENARIOS])
def test_shipped_scenarios_with_the_native_plant_equal_the_python_ones_bit_for_bit(scenario):
    _compare(scenario, 2.0)


def test_the_whole_section_3_4_hover_with_the_native_plant_equals_the_python_one_bit_for_bit():
    _compare("chapter3/section_3_4_hover.yaml", 20.0)


def _shipped_with_the_plant():
    out = []
    for path in sorted((ROOT / "scenarios").glob("chapter*/*.yaml")):
        text = path.read_text()
        if "fmu: QuadrotorPlant" in text or "base:" in text:
            out.append(str(path.relative_to(ROOT / "scenarios")))
    return out


@pytest.mark.exhaustive
@pytest.mark.slow
@pytest.mark.parametrize("scenario", _shipped_with_the_plant())
def test_every_shipped_thesis_scenario_with_the_native_plant_equals_the_python_one(scenario):
    """Each scenario of Chapters 3-5 (bases merged), every recorded signal bit for bit over its first 4 s: each
    scenario's plant options and input mode run from the first step, and the same operations every step after it
    (the 20 s hover runs whole above); all 37 whole cost nine minutes of CI, 4 s each about one."""
    _compare(scenario, 4.0)


# ---------------------------------------------------------------------------------------------- libcosim
def _libcosim_flight(path, steps, h):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_step_size(int(round(h * 1e9)))
    idx = ex.add_local_slave(CosimLocalSlave(fmu_path=str(path), instance_name="plant"))
    refs = {(v.name.decode() if isinstance(v.name, bytes) else v.name): v.reference for v in ex.slave_variables(idx)}
    inputs = {"T": 16.0, "tau[1]": 0.002, "tau[2]": -0.001, "tau[3]": 0.0005, "wind_rate[2]": 0.01,
              "motor_time_constant": 0.03, "p0[3]": -1.0, "eta0[3]": 0.3}
    for name, value in inputs.items():
        ex.real_initial_value(idx, refs[name], value)
    ex.boolean_initial_value(idx, refs["rotor_inertia_torques"], True)
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    assert ex.step(steps)
    return np.array(observer.last_real_values(idx, [refs[name] for name in OUTPUTS]))


def test_libcosim_flies_it_as_it_flies_the_python_plant(paths):
    """libcosim (C++) steps each plant with constant inputs and the Section 3.4 options (its step sizes are
    differences of its nanosecond clock's doubles, not all exactly 1 ms): the same state, bit for bit."""
    python, native = (_libcosim_flight(paths[name], 300, 0.001) for name in (PYTHON, NATIVE))
    assert native.tobytes() == python.tobytes()
    assert native[2] != -1.0 and native[15] != native[17]  # it moved, the rotors differ
