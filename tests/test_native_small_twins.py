"""GainSumC, LinearStateSpaceC and SignalSourceC (fmus/native/{gain_sum,linear_state_space,signal_source}), the native
C twins of the pythonfmu GainSum, LinearStateSpace and SignalSource: the same model descriptions, the same results
bit for bit (every operation is the Python model's, in its order: the twins compute on the same IEEE doubles, the
products and the matrix exponential of LinearStateSpace's zero-order hold included), the same parameter refusals,
and FMU states that restore the run."""
import math
import zipfile

import numpy as np
import pytest
import yaml

from orchestrator.fmi.build import build_fmu, builtin_components, builtin_fmu_path, validate
from tests.conftest import ROOT
from tests import native_twins
from tests.native_twins import (assert_refused_as_python, assert_same_runs, assert_state_round_trip,
                                 compare_descriptions, compile_sources_alone, description, run_completed)

NATIVE = ROOT / "fmus" / "native"
TWINS = {"GainSum": ("GainSumC", "gain_sum"), "LinearStateSpace": ("LinearStateSpaceC", "linear_state_space"),
         "SignalSource": ("SignalSourceC", "signal_source")}
VALIDATION = sorted((ROOT / "scenarios" / "validation").glob("*.yaml"))


@pytest.fixture(scope="module")
def paths(fmu_cache):
    return {name: builtin_fmu_path(name) for pair in TWINS.items() for name in (pair[0], pair[1][0])}


# ---------------------------------------------------------------------------------------------- the FMUs
@pytest.mark.parametrize("python", TWINS)
def test_the_twin_is_a_builtin_next_to_its_python_fmu_and_carries_its_sources(python, paths):
    native, folder = TWINS[python]
    components = list(builtin_components())
    assert builtin_components()[native] == NATIVE / folder
    assert components.index(native) == components.index(python) + 1
    result = build_fmu(NATIVE / folder)
    assert result.model_identifier == native and result.path == paths[native]
    assert validate(result.path) == []
    with zipfile.ZipFile(result.path) as z:
        names = set(z.namelist())
    # one model source (the equations, no FMI) and a thin FMI 2 wrapper over it
    assert {f"sources/{folder}_model.c", f"sources/{folder}_model.h", f"sources/fmi2_{folder}.c",
            "sources/qcs_fmi2_common.h", f"binaries/linux64/{native}.so"} <= names
    model_source = (NATIVE / folder / f"{folder}_model.c").read_text()
    assert "fmi2" not in model_source


@pytest.mark.parametrize("python", TWINS)
def test_its_sources_compile_from_the_fmu_alone_without_warnings(python, paths, tmp_path):
    compile_sources_alone(paths[TWINS[python][0]], tmp_path)


@pytest.mark.parametrize("python", TWINS)
def test_its_variables_are_those_of_the_python_fmu(python, paths):
    native = TWINS[python][0]
    assert compare_descriptions(paths[python], paths[native]) == {"GainSum": 90, "LinearStateSpace": 291,
                                                                  "SignalSource": 7}[python]
    py, c = description(paths[python]), description(paths[native])
    for flag in ("canGetAndSetFMUstate", "canSerializeFMUstate"):
        assert c.find("CoSimulation").get(flag) == py.find("CoSimulation").get(flag) == "true"


# ---------------------------------------------------------------------------------------------- scenarios, swapped
def _bitwise(raw, swap, settings=None):
    """Run with the Python FMUs and with the twins swapped in: every recorded signal has the same bits."""
    python = run_completed(raw, {}, settings)
    assert_same_runs(python, run_completed(raw, swap, settings))
    return python


@pytest.mark.parametrize("scenario", VALIDATION, ids=[p.stem for p in VALIDATION])
def test_the_validation_scenarios_with_the_twins_are_bit_identical(scenario):
    """Section 4.2.2's x' = -x - 2 x(t - D), 40 s, both blocks native: the same bits in every sample."""
    raw = yaml.safe_load(scenario.read_text())
    python = _bitwise(raw, {"plant": "LinearStateSpaceC", "feedback": "GainSumC"})
    x = np.asarray(python["plant.x[1]"])
    assert python.rows[-1][0] == 40.0
    early, late = np.abs(x[:1000]).max(), np.abs(x[-1000:]).max()  # the first and the last 10 s
    assert (late < 0.5 * early) if "unstable" not in scenario.stem else (late > 2.0 * early)  # the thesis' verdict


# A third-order plant with two inputs, feedthrough and a lightly damped mode, driven by every signal shape
# through a gain-and-bias block; the plant at 0.02 s and the sources at 0.01 s (its own ZOH grid), the gain at
# the base step: the discretisation, the products and each shape's arithmetic all show in the record.
MIXED = {
    "name": "native-small-twins", "stop_time": 6.0, "base_step": 0.01, "algorithm": "gauss-seidel",
    "components": {
        "sine": {"fmu": "SignalSource", "parameters": {"shape": "sine", "amplitude": 0.7, "offset": 0.1,
                                                        "start_time": 0.25, "frequency": 1.3, "phase": 0.4}},
        "square": {"fmu": "SignalSource", "parameters": {"shape": "square", "amplitude": 2.0, "offset": -0.5,
                                                          "start_time": 1.0, "frequency": 0.9}},
        "ramp": {"fmu": "SignalSource", "parameters": {"shape": "ramp", "amplitude": -0.3, "start_time": 0.5}},
        "step": {"fmu": "SignalSource", "parameters": {"shape": "step", "amplitude": 1.5, "offset": 0.2,
                                                        "start_time": 0.3}},
        "constant": {"fmu": "SignalSource", "parameters": {"shape": "constant", "amplitude": 0.25,
                                                            "offset": 0.5}},
        "mix": {"fmu": "GainSum", "parameters": {
            "nu": 5, "ny": 2, "K": [[1.0, 0.5, -1.0, 0.0, 0.3], [0.2, -0.7, 0.0, 1.1, 1.0 / 3.0]],
            "c": [0.125, -0.0625]}},
        "plant": {"fmu": "LinearStateSpace", "step": 0.02, "parameters": {
            "nx": 3, "nu": 2, "ny": 2,
            "A": [[0.0, 1.0, 0.0], [-40.0, -0.9, 2.0], [0.3, 0.0, -25.0]],
            "B": [[0.0, 0.1], [1.0, 0.0], [0.5, -2.0]],
            "C": [[1.0, 0.0, 0.5], [0.0, 0.1, -1.0]],
            "D": [[0.0, 0.01], [0.2, 0.0]],
            "x0": [0.3, -0.1, 0.05]}},
    },
    "connections": [
        {"from": "sine.y", "to": "mix.u[1]"}, {"from": "square.y", "to": "mix.u[2]"},
        {"from": "ramp.y", "to": "mix.u[3]"}, {"from": "step.y", "to": "mix.u[4]"},
        {"from": "constant.y", "to": "mix.u[5]"},
        {"from": "mix.y[1]", "to": "plant.u[1]"}, {"from": "mix.y[2]", "to": "plant.u[2]"},
    ],
    "record": {"interval": 0.01, "variables": ["sine.y", "square.y", "ramp.y", "step.y", "constant.y", "mix.y",
                                               "plant.x", "plant.y"]},
}
ALL_NATIVE = {name: TWINS[spec["fmu"]][0] for name, spec in MIXED["components"].items()}


def test_every_shape_through_a_gain_into_a_third_order_plant_is_bit_identical():
    python = _bitwise(MIXED, ALL_NATIVE)
    square = np.asarray(python["square.y"])
    assert set(np.unique(square)) == {-0.5, 1.5, -2.5}  # before the start, then both halves of the period
    assert np.ptp(np.asarray(python["plant.x[3]"])) > 0.01  # the third state moves: its row of the products ran


def test_the_twins_mix_with_the_python_fmus_in_one_run():
    """Each twin alone in the otherwise Python run: its outputs feed Python inputs and back, same bits."""
    for component in ("mix", "plant", "square"):
        _bitwise(MIXED, {component: ALL_NATIVE[component]}, {"stop_time": 2.0})


# ---------------------------------------------------------------------------------------------- fmpy, random
class Slave(native_twins.Slave):
    """With parameters set by name: a scalar, a string, an integer or an array of Reals (row by row)."""

    def set_parameters(self, values):
        for name, value in values.items():
            if isinstance(value, str):
                self.slave.setString([self.vr[name]], [value])
            elif isinstance(value, int):
                self.slave.setInteger([self.vr[name]], [value])
            elif np.ndim(value) == 0:
                self.slave.setReal([self.vr[name]], [float(value)])
            else:
                array = np.asarray(value, dtype=float)
                names = [f"{name}[{','.join(str(i + 1) for i in index)}]" for index in np.ndindex(*array.shape)]
                self.slave.setReal([self.vr[n] for n in names], array.ravel().tolist())


def _random_system(rng, nx, nu, ny):
    a = rng.normal(0.0, 3.0, (nx, nx)) - 2.0 * np.eye(nx)
    a[0, :] *= 20.0  # a large norm, so that expm scales and squares (s > 0) for the longer steps
    a[0, 0] -= 40.0
    return {"nx": nx, "nu": nu, "ny": ny, "A": a, "B": rng.normal(0.0, 1.0, (nx, nu)),
            "C": rng.normal(0.0, 1.0, (ny, nx)), "D": rng.normal(0.0, 0.5, (ny, nu)),
            "x0": rng.normal(0.0, 1.0, nx)}


@pytest.mark.parametrize("nx, nu, ny, seed", [(1, 1, 1, 1), (3, 2, 4, 2), (8, 8, 8, 3), (5, 1, 2, 4)])
def test_linear_state_space_on_random_systems_and_step_sizes(paths, tmp_path, nx, nu, ny, seed):
    """Both FMUs side by side in fmpy on a random system, random inputs and step sizes that change (each change
    discretises again, some with scaling and squaring): x and y after every step have the same bits."""
    from fmus.models.portable_linalg import norm1

    rng = np.random.default_rng(seed)
    system = _random_system(rng, nx, nu, ny)
    slaves = [Slave(paths[name], tmp_path, f"{name}_{seed}") for name in ("LinearStateSpace", "LinearStateSpaceC")]
    outputs = [[], []]
    for s in slaves:
        s.slave.setupExperiment(startTime=0.0)
        s.set_parameters(system)
        s.slave.enterInitializationMode()
    first = rng.normal(0.0, 1.0, nu).tolist()
    for s, out in zip(slaves, outputs):
        s.slave.setReal(s.refs("u", nu), first)
        out.append(s.slave.getReal(s.refs("y", 8) + s.refs("x", 8)))  # valid in Initialization Mode
        s.slave.exitInitializationMode()
    t, steps = 0.0, [0.001, 0.01, 0.01, 0.05, 0.2, 0.01]
    for k in range(60):
        h, u = steps[k % len(steps)], rng.normal(0.0, 1.0, nu).tolist()
        for s, out in zip(slaves, outputs):
            s.slave.setReal(s.refs("u", nu), u)
            s.slave.doStep(t, h)
            out.append(s.slave.getReal(s.refs("y", 8) + s.refs("x", 8)))
        t += h
    python, native = np.array(outputs[0]), np.array(outputs[1])
    assert python.tobytes() == native.tobytes()
    assert np.all(np.isfinite(python)) and np.all(python[:, ny:8] == 0.0) and np.all(python[:, 8 + nx:] == 0.0)
    block = np.zeros((nx + nu, nx + nu))
    block[:nx, :nx], block[:nx, nx:] = system["A"] * 0.2, system["B"] * 0.2
    assert norm1(block) > 5.371920351148152  # the 0.2 s step scaled and squared
    for s in slaves:
        assert s.log == []
        s.close()


@pytest.mark.parametrize("shape", ["constant", "step", "ramp", "sine", "square"])
def test_signal_source_at_random_communication_points(paths, tmp_path, shape):
    """Irregular steps that land just before, on and after the start time (the 1e-12 tolerance), and through
    many periods: y has the same bits."""
    rng = np.random.default_rng(len(shape))
    parameters = {"shape": shape, "amplitude": float(rng.normal()), "offset": float(rng.normal()),
                  "start_time": 0.3, "frequency": 2.7, "phase": float(rng.uniform(-4.0, 4.0))}
    slaves = [Slave(paths[name], tmp_path, f"{name}_{shape}") for name in ("SignalSource", "SignalSourceC")]
    outputs = [[], []]
    for s, out in zip(slaves, outputs):
        s.slave.setupExperiment(startTime=0.0)
        s.set_parameters(parameters)
        s.slave.enterInitializationMode()
        out.append(s.slave.getReal([s.vr["y"]]))
        s.slave.exitInitializationMode()
    points = np.concatenate([[0.1, 0.3 - 2e-13, 0.3 - 1e-11, 0.3, 0.3 + 1e-13],
                             np.cumsum(rng.uniform(0.0005, 0.05, 400)) + 0.3])
    t = 0.0
    for target in points:
        for s, out in zip(slaves, outputs):
            s.slave.doStep(t, float(target - t))
            out.append(s.slave.getReal([s.vr["y"]]))
        t = float(target)
    python, native = np.array(outputs[0]), np.array(outputs[1])
    assert python.tobytes() == native.tobytes()
    assert len(np.unique(python)) > {"constant": 0, "step": 1, "square": 2}.get(shape, 100)
    for s in slaves:
        assert s.log == []
        s.close()


def test_gain_sum_on_random_gains(paths, tmp_path):
    rng = np.random.default_rng(5)
    k = np.zeros((8, 8))
    k[:6, :7] = rng.normal(0.0, 2.0, (6, 7))
    k[2, 3] = -0.0  # a signed zero stays as numpy leaves it
    c = np.zeros(8)
    c[:6] = rng.normal(0.0, 1.0, 6)
    slaves = [Slave(paths[name], tmp_path, f"{name}_k") for name in ("GainSum", "GainSumC")]
    outputs = [[], []]
    for s in slaves:
        s.slave.setupExperiment(startTime=0.0)
        s.set_parameters({"nu": 7, "ny": 6, "K": k, "c": c})
        s.slave.enterInitializationMode()
        s.slave.exitInitializationMode()
    for step in range(200):
        u = (rng.normal(0.0, 1.0, 8) * 10.0 ** rng.integers(-8, 8, 8)).tolist()
        for s, out in zip(slaves, outputs):
            s.slave.setReal(s.refs("u", 8), u)
            s.slave.doStep(step * 0.01, 0.01)
            out.append(s.slave.getReal(s.refs("y", 8)))
    python, native = np.array(outputs[0]), np.array(outputs[1])
    assert python.tobytes() == native.tobytes()
    assert np.all(python[:, 6:] == 0.0) and np.all(python[:, :6] != 0.0)
    for s in slaves:
        s.close()


# ---------------------------------------------------------------------------------------------- FMU state
STATEFUL = {
    "LinearStateSpaceC": ({"nx": 2, "nu": 1, "ny": 1, "A": [[0.0, 1.0], [-4.0, -0.4]], "B": [[0.0], [1.0]],
                           "C": [[1.0, 0.0]], "D": [[0.5]], "x0": [1.0, 0.0]}, "u", 1, ["y[1]", "x[1]", "x[2]"]),
    "GainSumC": ({"nu": 2, "ny": 1, "K": [[1.0, -2.0]], "c": [0.5]}, "u", 2, ["y[1]"]),
    "SignalSourceC": ({"shape": "sine", "frequency": 0.7, "amplitude": 2.0}, None, 0, ["y"]),
}


def _padded(parameters):
    """Matrices to the FMU's 8x8 and vectors to 8, so that every entry is set."""
    out = {}
    for name, value in parameters.items():
        if isinstance(value, list):
            array = np.asarray(value, dtype=float)
            full = np.zeros((8, 8) if array.ndim == 2 else 8)
            full[tuple(slice(0, n) for n in array.shape)] = array
            value = full
        out[name] = value
    return out


@pytest.mark.parametrize("native", STATEFUL)
def test_fmu_state_and_its_serialization_restore_the_run(paths, tmp_path, native):
    parameters, port, n_inputs, read = STATEFUL[native]
    s = Slave(paths[native], tmp_path, "state")
    rng = np.random.default_rng(11)
    s.slave.setupExperiment(startTime=0.0)
    s.set_parameters(_padded(parameters))
    s.slave.enterInitializationMode()
    s.slave.exitInitializationMode()
    inputs = rng.uniform(-1.0, 1.0, (60, max(n_inputs, 1)))
    outputs = [s.vr[n] for n in read]

    def run(s, first, last):
        out = []
        for k in range(first, last):
            if port:
                s.slave.setReal(s.refs(port, n_inputs), inputs[k].tolist())
            s.slave.doStep(k * 0.01, 0.01 if k % 7 else 0.02)  # step sizes that change (LSS discretises again)
            out.append(s.slave.getReal(outputs))
        return np.array(out)

    reference, fresh = assert_state_round_trip(s, lambda: Slave(paths[native], tmp_path, "restored"), run, 20, 60)
    assert len(np.unique(reference[:, 0])) > 30  # the state moved along
    s.close()
    fresh.close()


# ---------------------------------------------------------------------------------------------- bad parameters
BAD = [
    ("GainSum", {"nu": 0}),
    ("GainSum", {"ny": 9}),
    ("GainSum", {"nu": 2, "ny": -3}),
    ("GainSum", {"K[1,2]": 1.0}),
    ("GainSum", {"nu": 2, "K[2,1]": float("nan")}),
    ("GainSum", {"c[3]": -0.5, "ny": 2}),
    ("LinearStateSpace", {"nx": 0}),
    ("LinearStateSpace", {"nu": 12, "nx": -1}),  # the first in declaration order is the one reported
    ("LinearStateSpace", {"ny": 100}),
    ("LinearStateSpace", {"A[1,2]": 1.0}),
    ("LinearStateSpace", {"nx": 2, "B[2,2]": 3.0}),
    ("LinearStateSpace", {"nx": 3, "ny": 2, "C[3,1]": 1e-300}),
    ("LinearStateSpace", {"nu": 2, "ny": 2, "D[2,3]": float("nan"), "B[1,3]": 1.0}),
    ("SignalSource", {"shape": "triangle"}),
    ("SignalSource", {"shape": "it's"}),
    ("SignalSource", {"frequency": -1.0}),
    ("SignalSource", {"frequency": -2.5e-7}),
    ("SignalSource", {"frequency": float("nan"), "shape": "ramp"}),
    ("SignalSource", {"shape": "sine", "frequency": 0.0}),
    ("SignalSource", {"shape": "square", "frequency": -0.0}),
]


@pytest.mark.parametrize("python, values", BAD, ids=[f"{p}-{'-'.join(v)}" for p, v in BAD])
def test_bad_parameters_are_refused_with_the_python_ones_message(paths, python, values):
    assert_refused_as_python(paths, python, TWINS[python][0], values)


def test_a_refused_initialization_leaves_the_instance_usable(paths, tmp_path):
    s = Slave(paths["SignalSourceC"], tmp_path, "retry")
    s.slave.setupExperiment(startTime=0.0)
    s.set_parameters({"shape": "sine", "frequency": 0.0})
    s.slave.enterInitializationMode()
    with pytest.raises(Exception):
        s.slave.getReal([s.vr["y"]])  # a read in Initialization Mode initializes, and is refused the same way
    assert s.log == ["SignalSourceC: frequency must be positive for shape 'sine', got 0.0"]
    s.set_parameters({"frequency": 0.25, "phase": math.pi / 2})
    s.slave.exitInitializationMode()
    assert s.slave.getReal([s.vr["y"]]) == [math.sin(math.pi / 2)]
    with pytest.raises(Exception):
        s.set_parameters({"amplitude": 2.0})  # fixed parameters stay fixed in Step Mode
    assert s.log[-1] == ("SignalSourceC: fmi2SetReal: amplitude (value reference 1) is a fixed parameter: it can only "
                         "be set before fmi2ExitInitializationMode (tunable parameters of this FMU: none)")  # the shell's
    s.close()


def test_a_singular_discretisation_fails_the_step_with_its_reason(paths, tmp_path):
    s = Slave(paths["LinearStateSpaceC"], tmp_path, "inf")
    s.slave.setupExperiment(startTime=0.0)
    s.set_parameters({"A[1,1]": -1.0, "B[1,1]": 1.0, "C[1,1]": 1.0})
    s.slave.enterInitializationMode()
    s.slave.exitInitializationMode()
    s.slave.doStep(0.0, 0.01)
    with pytest.raises(Exception):
        s.slave.doStep(0.01, math.inf)  # A h is not finite
    assert s.log == ["LinearStateSpaceC: do_step at t=0.01 failed: the matrix exponential needs a finite matrix"]
    s.close()


# ---------------------------------------------------------------------------------------------- libcosim
def test_libcosim_runs_the_scalar_delay_loop_of_twins_and_gets_the_python_models_state(paths):
    """libcosim (C++) steps LinearStateSpaceC and GainSumC in the loop x' = -x + u, u = -2 x (no delay: stable,
    x(t) ~ e^{-3t}) at 10 ms; x after 1 s equals the Python models' stepping of the same loop as libcosim
    exchanges it (Jacobi), bit for bit."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    from fmus.models.gain_sum import GainSum
    from fmus.models.linear_state_space import LinearStateSpace

    log_output_level(CosimLogLevel.ERROR)
    h, steps = 0.01, 100
    ex = CosimExecution.from_step_size(int(round(h * 1e9)))
    plant = ex.add_local_slave(CosimLocalSlave(fmu_path=str(paths["LinearStateSpaceC"]), instance_name="plant"))
    gain = ex.add_local_slave(CosimLocalSlave(fmu_path=str(paths["GainSumC"]), instance_name="feedback"))

    def refs(index):
        return {(v.name.decode() if isinstance(v.name, bytes) else v.name): v.reference
                for v in ex.slave_variables(index)}

    p, g = refs(plant), refs(gain)
    for name, value in (("A[1,1]", -1.0), ("B[1,1]", 1.0), ("C[1,1]", 1.0), ("x0[1]", 1.0)):
        ex.real_initial_value(plant, p[name], value)
    ex.real_initial_value(gain, g["K[1,1]"], -2.0)
    ex.connect_real_variables(plant, p["y[1]"], gain, g["u[1]"])
    ex.connect_real_variables(gain, g["y[1]"], plant, p["u[1]"])
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    assert ex.step(steps)
    (x,) = observer.last_real_values(plant, [p["x[1]"]])

    lss, fb = LinearStateSpace([[-1.0]], [[1.0]], [[1.0]], [[0.0]], [1.0]), GainSum([[-2.0]], [0.0])
    u = fb.output(lss.output(np.zeros(1)))  # the initial outputs libcosim exchanges before the first step
    for k in range(steps):  # libcosim's exchange: every slave steps on the others' outputs of the step's start
        y = lss.output(u)
        # libcosim's step: the difference of its nanosecond clock in seconds, so it varies in the last bits
        # and the plant discretises again whenever it does
        lss.advance(u, (k + 1) * 10**7 / 1e9 - k * 10**7 / 1e9)
        u = fb.output(y)
    assert np.float64(x).tobytes() == lss.x[0].tobytes()
    assert abs(x - math.exp(-3.0)) < 0.02  # the loop it is: sampled with one step of exchange lag


# ---------------------------------------------------------------------------------------------- a bare C host
def test_the_bare_c_host_runs_linear_state_space_c_with_an_empty_environment(paths, tmp_path):
    """tests/c_host/fmi2_host.c (no Python in the process, nothing in the environment) runs LinearStateSpaceC
    twice in one process, exits 0, and reads what fmpy reads from the Python LinearStateSpace, bit for bit."""
    from orchestrator.fmi.fmu import load_model
    from tests.test_c_host import FMI_HEADERS, _compile, _extract, _fmpy_run, assert_two_clean_rounds, run_fmi2_host

    host = _compile("fmi2_host.c", tmp_path / "fmi2_host", "-I", str(FMI_HEADERS), "-ldl")
    python = paths["LinearStateSpace"]
    rows = _fmpy_run(python, load_model(python), _extract(python, tmp_path / "python"))
    native = paths["LinearStateSpaceC"]
    proc = run_fmi2_host(host, load_model(native), _extract(native, tmp_path / "native"), env={})
    assert_two_clean_rounds(proc, rows)
