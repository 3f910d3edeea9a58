"""AttitudeControllerC (fmus/native/attitude_controller), the native C twin of the pythonfmu AttitudeController:
the same model description, the same results (bit for bit where the Python model computes on floats, to 1e-12 in
virtual_control, whose 3x3 solve orders its operations otherwise there), the same parameter refusals, and it runs alone in
fmpy, in libcosim and in a scenario where it replaces `inner.fmu` in one line."""
import math

import numpy as np
import pytest
import yaml

from orchestrator.fmi.build import build_fmu, builtin_components, builtin_fmu_path
from tests.conftest import ROOT
from tests import native_twins
from tests.native_twins import (assert_refused_as_python, assert_same_runs, assert_state_round_trip,
                                 compare_descriptions, run_completed)

SOURCE = ROOT / "fmus" / "native" / "attitude_controller"
CHAPTER3 = ROOT / "scenarios" / "chapter3"
PYTHON, NATIVE = "AttitudeController", "AttitudeControllerC"
INPUTS = ("eta", "omega", "eta_d", "eta_d_dot", "eta_d_ddot")


@pytest.fixture(scope="module")
def paths(fmu_cache):
    return {name: builtin_fmu_path(name) for name in (PYTHON, NATIVE)}


# ---------------------------------------------------------------------------------------------- the FMU itself
def test_it_is_a_builtin(paths):
    # that it validates clean and carries sources that compile on their own: tests/test_native_fmus.py
    assert builtin_components()[NATIVE] == SOURCE
    result = build_fmu(SOURCE)
    assert result.model_identifier == NATIVE and result.path == paths[NATIVE]


def test_its_variables_are_those_of_the_python_inner_loop(paths):
    assert compare_descriptions(paths[PYTHON], paths[NATIVE]) == 37


# ---------------------------------------------------------------------------------------------- the hover, swapped
def _compare(scenario, settings, bitwise):
    raw = yaml.safe_load(scenario.read_text())
    python, native = (run_completed(raw, {"inner": fmu}, {"stop_time": 3.0, **settings})  # the one line a user changes
                      for fmu in (PYTHON, NATIVE))
    assert_same_runs(python, native, rows=301, bitwise=bitwise)  # every 10 ms over 3 s
    return python


PID = {"inner.ki": [2.0, 2.0, 1.0], "inner.integral_limit": [0.05, 0.05, 0.02],
       "inner.torque_limit": [0.3, 0.3, 0.02]}


@pytest.mark.parametrize("scenario, settings", [
    ("section_3_4_hover.yaml", {}),
    ("section_3_4_hover_disturbed.yaml", {}),
    pytest.param("section_3_5_1_hover_integral_disturbed.yaml", {}, marks=pytest.mark.slow),
    pytest.param("section_3_4_hover_disturbed.yaml", PID, marks=pytest.mark.slow),
    pytest.param("section_3_4_hover.yaml", {"inner.torque_mode": "simplified", "inner.kp": [133.0] * 3,
                                            "inner.kd": [40.0] * 3, **PID}, marks=pytest.mark.slow),
], ids=["hover", "hover_disturbed", "integral_disturbed", "pid_limits_disturbed", "simplified_pid_limits"])
def test_the_hover_with_the_native_inner_loop_equals_the_python_one_bit_for_bit(scenario, settings):
    python = _compare(CHAPTER3 / scenario, settings, bitwise=True)
    if "inner.torque_limit" in settings:  # the limits were really hit, so the anti-windup ran
        tau = np.column_stack([python[f"inner.tau[{i}]"] for i in (1, 2, 3)])
        assert np.any(np.isclose(np.abs(tau), settings["inner.torque_limit"], rtol=0, atol=0))


def test_the_hover_in_virtual_control_agrees_to_1e_12():
    _compare(CHAPTER3 / "section_3_4_hover.yaml",
             {"inner.torque_mode": "virtual_control", "inner.kp": [133.0] * 3, "inner.kd": [40.0] * 3, **PID},
             bitwise=False)


# ---------------------------------------------------------------------------------------------- fmpy, random inputs
class Slave(native_twins.Slave):
    """The twin or the Python inner loop, its inputs and torques by value reference, its parameters by name."""

    def __init__(self, path, tmp, name):
        super().__init__(path, tmp, name)
        self.inputs = [self.vr[f"{n}[{i}]"] for n in INPUTS for i in (1, 2, 3)]
        self.tau = self.refs("tau", 3)

    def set_parameters(self, parameters):
        for name, value in parameters.items():
            if name == "torque_mode":
                self.slave.setString([self.vr[name]], [value])
            else:
                self.slave.setReal([self.vr[f"{name}[{i + 1}]"] for i in range(3)], list(map(float, value)))


def _random_parameters(rng, mode):
    gains = (4.0, 1.2) if mode == "pd_feedforward" else (133.0, 40.0)
    return {"torque_mode": mode, "J": rng.uniform(0.01, 0.08, 3).tolist(),
            "kp": (gains[0] * rng.uniform(0.5, 1.5, 3)).tolist(), "ki": rng.uniform(0.0, 30.0, 3).tolist(),
            "kd": (gains[1] * rng.uniform(0.5, 1.5, 3)).tolist(),
            "integral_limit": [0.0, rng.uniform(0.001, 0.02), rng.uniform(0.001, 0.02)],  # 0 = none
            "torque_limit": [rng.uniform(0.05, 0.5), 0.0, rng.uniform(0.005, 0.05)]}


@pytest.mark.parametrize("mode, seed", [("pd_feedforward", 1), ("simplified", 2), ("virtual_control", 3),
                                        ("pd_feedforward", 4)])
def test_pid_with_anti_windup_and_torque_limits_on_random_inputs(paths, tmp_path, mode, seed):
    """Both FMUs side by side in fmpy, fed the same random inputs (angles beyond +-pi for the wrap, steps of
    varying size): tau after every step equals, bit for bit (virtual_control: to 1e-12), and the limits bind."""
    rng = np.random.default_rng(seed)
    parameters = _random_parameters(rng, mode)
    slaves = [Slave(paths[name], tmp_path, f"{name}_{seed}") for name in (PYTHON, NATIVE)]
    first = rng.uniform(-0.5, 0.5, 15).tolist()
    for s in slaves:
        s.slave.setupExperiment(startTime=0.0)
        s.set_parameters(parameters)
        s.slave.enterInitializationMode()
        s.slave.setReal(s.inputs, first)
    initial = [np.array(s.slave.getReal(s.tau)) for s in slaves]  # outputs valid in Initialization Mode
    for s in slaves:
        s.slave.exitInitializationMode()
    outputs = [[initial[0]], [initial[1]]]
    t, bound = 0.0, np.zeros(3, dtype=bool)
    for k in range(400):
        # a slow attitude error with noise, so the integral both winds into the limits and comes back
        eta = 0.6 * np.sin(0.02 * k + np.arange(3)) + rng.normal(0.0, 0.05, 3)
        eta[2] += rng.choice([0.0, 2 * math.pi, -4 * math.pi])  # yaw wrapped the short way round
        values = np.concatenate([eta, rng.normal(0.0, 0.5, 3), rng.uniform(-0.3, 0.3, 3),
                                 rng.normal(0.0, 0.2, 3), rng.normal(0.0, 1.0, 3)]).tolist()
        h = float(rng.choice([0.001, 0.002, 0.0005]))
        for s, out in zip(slaves, outputs):
            s.slave.setReal(s.inputs, values)
            s.slave.doStep(t, h)
            out.append(np.array(s.slave.getReal(s.tau)))
        bound |= np.isclose(np.abs(outputs[1][-1]), [parameters["torque_limit"][0], np.inf,
                                                     parameters["torque_limit"][2]], rtol=0, atol=0)
        t += h
    python, native = np.array(outputs[0]), np.array(outputs[1])
    if mode == "virtual_control":
        assert np.all(np.abs(python - native) <= 1e-12 * np.maximum(1.0, np.abs(python)))
    else:
        assert python.tobytes() == native.tobytes()
    assert bound[0] and bound[2]  # both limited axes hit their limit at some step
    assert np.any(np.abs(python[:, 1]) > parameters["torque_limit"][0])  # the unlimited one is not clamped
    for s in slaves:
        assert s.log == []
        s.close()


def test_fmu_state_and_its_serialization_restore_the_integral(paths, tmp_path):
    s = Slave(paths[NATIVE], tmp_path, "state")
    rng = np.random.default_rng(11)
    s.slave.setupExperiment(startTime=0.0)
    s.set_parameters({"ki": [5.0, 5.0, 5.0], "torque_limit": [0.1, 0.1, 0.1]})
    s.slave.enterInitializationMode()
    s.slave.exitInitializationMode()
    inputs = rng.uniform(-0.4, 0.4, (60, 15))

    def run(s, first, last):
        out = []
        for k in range(first, last):
            s.slave.setReal(s.inputs, inputs[k].tolist())
            s.slave.doStep(k * 0.001, 0.001)
            out.append(s.slave.getReal(s.tau))
        return np.array(out)

    _, fresh = assert_state_round_trip(s, lambda: Slave(paths[NATIVE], tmp_path, "restored"), run, 20, 60)
    s.close()
    fresh.close()


# ---------------------------------------------------------------------------------------------- bad parameters
@pytest.mark.parametrize("values", [
    {"torque_mode": "pid"},
    {"torque_mode": "it's"},
    {"J[2]": 0.0},
    {"J[3]": -0.05},
    {"kp[1]": -1.0},
    {"ki[3]": -2.5e-7},
    {"kd[2]": float("nan")},
    {"integral_limit[1]": -0.1},
    {"torque_limit[3]": -1e20},
    {"kp[2]": -1234.5678, "J[1]": 0.0},  # the first in declaration order is the one reported
])
def test_bad_parameters_are_refused_with_the_python_ones_message(paths, values):
    assert_refused_as_python(paths, PYTHON, NATIVE, values, begins="parameter ")


def test_a_refused_initialization_leaves_the_instance_usable(paths, tmp_path):
    s = Slave(paths[NATIVE], tmp_path, "retry")
    s.slave.setupExperiment(startTime=0.0)
    s.set_parameters({"torque_mode": "virtual"})
    s.slave.enterInitializationMode()
    with pytest.raises(Exception):
        s.slave.getReal(s.tau)  # a read in Initialization Mode initializes, and is refused the same way
    assert s.log == [f"{NATIVE}: parameter torque_mode = 'virtual': allowed values are virtual_control, "
                     "simplified, pd_feedforward"]
    s.set_parameters({"torque_mode": "simplified"})
    s.slave.exitInitializationMode()
    s.slave.doStep(0.0, 0.001)
    assert s.slave.getString([s.vr["torque_mode"]]) == [b"simplified"]
    with pytest.raises(Exception):
        s.set_parameters({"kp": [1.0, 1.0, 1.0]})  # fixed parameters stay fixed in Step Mode
    assert s.log[-1] == (f"{NATIVE}: fmi2SetReal: kp[1] (value reference 4) is a fixed parameter: it can only be set "
                         "before fmi2ExitInitializationMode (tunable parameters of this FMU: none)")  # the shell's
    s.close()


# ---------------------------------------------------------------------------------------------- libcosim
def test_libcosim_runs_it_and_gets_the_python_models_torques(paths):
    """libcosim (C++) steps AttitudeControllerC with constant inputs; tau equals the Python model's."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    from fmus.models.attitude_pid import AttitudePid

    log_output_level(CosimLogLevel.ERROR)
    h, steps = 0.001, 250
    ex = CosimExecution.from_step_size(int(round(h * 1e9)))
    idx = ex.add_local_slave(CosimLocalSlave(fmu_path=str(paths[NATIVE]), instance_name="inner"))
    refs = {(v.name.decode() if isinstance(v.name, bytes) else v.name): v.reference for v in ex.slave_variables(idx)}
    inputs = {"eta": [0.2, -0.1, 3.0], "omega": [0.3, 0.1, -0.2], "eta_d": [0.0, 0.05, -3.0],
              "eta_d_dot": [0.0, 0.0, 0.1], "eta_d_ddot": [0.0, 0.0, 0.2]}
    ex.string_initial_value(idx, refs["torque_mode"], "pd_feedforward")
    for name, value in {**inputs, "ki": [3.0, 3.0, 3.0], "torque_limit": [0.5, 0.5, 0.5]}.items():
        for i, x in enumerate(value):
            ex.real_initial_value(idx, refs[f"{name}[{i + 1}]"], x)
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    assert ex.step(steps)
    tau = observer.last_real_values(idx, [refs[f"tau[{i}]"] for i in (1, 2, 3)])

    model = AttitudePid([4.0] * 3, [3.0] * 3, [1.2] * 3, (0.03, 0.03, 0.05), "pd_feedforward",
                        (math.inf,) * 3, (0.5,) * 3)
    args = [np.array(inputs[n]) for n in INPUTS]
    model.torque(*args)  # as in Initialization Mode: the limits hit there decide the first step's integration
    for _ in range(steps):
        model.advance(h, *args[:4])
        expected = model.torque(*args)
    assert np.array(tau).tobytes() == np.asarray(expected).tobytes()
    assert np.any(np.abs(expected) == 0.5)
