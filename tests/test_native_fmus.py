"""The native C FMUs the build compiles: DelayLine (fmus/native/delay_line) and the Counter test FMU
(tests/fmu_sources/counter), in fmpy's low-level FMU2Slave, in libcosim and in the master."""
import shutil
import subprocess
from pathlib import Path
import zipfile

import numpy as np
import pytest

from orchestrator.fmi import build
from orchestrator.fmi.build import build_fmu, builtin_components, source_hash, validate
from orchestrator.errors import UserError
from tests.conftest import ROOT

COUNTER_SOURCE = ROOT / "tests" / "fmu_sources" / "counter"
DELAY_LINE_SOURCE = ROOT / "fmus" / "native" / "delay_line"
WIDTH = 16


class Slave:
    """An FMU2Slave on an extracted FMU, with its log and the value references by name."""

    def __init__(self, extracted, md, name):
        from fmpy.fmi2 import FMU2Slave

        from orchestrator.fmi.fmu import callback_functions

        self.md = md
        self.log = []
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=str(extracted),
                               modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)

        def logger(env, instance, status, category, message):
            self.log.append((status, message.decode().replace("%%", "%")))

        self._callbacks = callback_functions(logger)
        self.slave.instantiate(callbacks=self._callbacks)
        self.vars = {v.name: v for v in md.modelVariables}

    def set(self, values):
        for name, value in values.items():
            v = self.vars[name]
            setter = {"Real": self.slave.setReal, "Integer": self.slave.setInteger,
                      "Boolean": self.slave.setBoolean}[v.type]
            setter([v.valueReference], [value])

    def get(self, name):
        v = self.vars[name]
        getter = {"Real": self.slave.getReal, "Integer": self.slave.getInteger,
                  "Boolean": self.slave.getBoolean}[v.type]
        return getter([v.valueReference])[0]

    def reals(self, prefix):
        return [self.vars[f"{prefix}[{i}]"].valueReference for i in range(1, WIDTH + 1)]

    def errors(self):
        return [message for status, message in self.log if status == 3]  # fmi2Error

    def close(self):
        self.slave.terminate()
        self.slave.fmi2FreeInstance(self.slave.component)


class Extracted:
    def __init__(self, path, tmp):
        from fmpy import extract, read_model_description

        self.path = path
        self.md = read_model_description(str(path))
        self.dir = extract(str(path), str(tmp))
        self.slaves = []

    def open(self, name="inst"):
        slave = Slave(self.dir, self.md, name)
        self.slaves.append(slave)
        return slave


@pytest.fixture(scope="module")
def delay_line(fmu_cache, tmp_path_factory):
    return Extracted(build_fmu(builtin_components()["DelayLine"]).path, tmp_path_factory.mktemp("delay_line"))


@pytest.fixture(scope="module")
def counter(fmu_cache, tmp_path_factory):
    return Extracted(build_fmu(COUNTER_SOURCE).path, tmp_path_factory.mktemp("counter"))


# ---------------------------------------------------------------------------------------------- the build
@pytest.mark.parametrize("source, model_id", [(DELAY_LINE_SOURCE, "DelayLine"), (COUNTER_SOURCE, "Counter"),
                                             (ROOT / "fmus" / "native" / "attitude_controller", "AttitudeControllerC")])
def test_native_fmus_validate_clean_and_carry_their_sources(source, model_id, tmp_path):
    result = build_fmu(source)
    assert result.model_identifier == model_id
    assert validate(result.path) == []
    c_files = sorted(p.name for p in source.glob("*.c") if not p.name.startswith("fmi3_"))  # FMI 3's: not here
    own_headers = sorted(p.name for p in source.glob("*.h"))  # a model's header beside its sources
    common = sorted(p.name for p in (ROOT / "fmus" / "native" / "common").glob("*.h"))
    assert {"qcs_fmi2_common.h", "qcs_libm.h"} <= set(common)  # and the twins' (qcs_fmi2_twin.h, qcs_python_text.h)
    with zipfile.ZipFile(result.path) as z:
        names = set(z.namelist())
        assert z.read("modelDescription.xml") == (source / "modelDescription.xml").read_bytes()
        z.extractall(tmp_path)
    assert names == {"modelDescription.xml", f"binaries/linux64/{model_id}.so",
                     *(f"sources/{n}" for n in c_files + own_headers + common), "sources/buildDescription.xml"}
    # the sources compile on their own, against the FMI headers only, as another platform's build would
    import fmpy

    sources = tmp_path / "sources"
    proc = subprocess.run(["gcc", "-shared", "-fPIC", "-std=gnu11", "-Wall", "-Wextra", "-Werror", "-I",
                           str(Path(fmpy.__file__).parent / "c-code"), "-I", str(sources),
                           *[str(sources / n) for n in c_files], "-o", str(tmp_path / "again.so"), "-lm"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


def test_delay_line_is_a_builtin_fmu():
    assert builtin_components()["DelayLine"] == DELAY_LINE_SOURCE
    assert build.builtin_fmu_path("DelayLine") == build_fmu(DELAY_LINE_SOURCE).path


def test_native_build_is_cached_and_rebuilt_when_a_source_changes(tmp_path, monkeypatch):
    folder = tmp_path / "delay_line"
    shutil.copytree(DELAY_LINE_SOURCE, folder)
    cache = tmp_path / "cache"
    first = build_fmu(folder, cache)
    assert first.rebuilt and first.source_hash == source_hash(folder)
    again = build_fmu(folder, cache)
    assert not again.rebuilt and again.path == first.path
    source = folder / "delay_line_model.c"
    source.write_text(source.read_text() + "\n/* edited */\n")
    edited = build_fmu(folder, cache)
    assert edited.rebuilt and edited.path != first.path and edited.path.exists()
    description = folder / "modelDescription.xml"
    description.write_text(description.read_text().replace('stopTime="1"', 'stopTime="2"'))
    assert source_hash(folder) != edited.source_hash
    # the compiler flags and the bundle format are part of the key as well
    before = source_hash(folder)
    monkeypatch.setattr(build, "C_FLAGS", build.C_FLAGS + ("-g",))
    assert source_hash(folder) != before
    monkeypatch.undo()
    monkeypatch.setattr(build, "BUNDLE_FORMAT", build.BUNDLE_FORMAT + 1)
    assert source_hash(folder) != before


def test_a_guid_that_the_c_code_does_not_check_is_refused(tmp_path):
    folder = tmp_path / "delay_line"
    shutil.copytree(DELAY_LINE_SOURCE, folder)
    description = folder / "modelDescription.xml"
    description.write_text(description.read_text().replace("{5f0c2a8e-", "{00000000-"))
    with pytest.raises(UserError, match="guid .* appears in none of the C sources"):
        build_fmu(folder, tmp_path / "cache")


def test_without_a_compiler_a_native_fmu_is_a_clear_error(tmp_path, monkeypatch):
    monkeypatch.setenv("CC", str(tmp_path / "no-such-compiler"))
    with pytest.raises(build.NoCompilerError, match="DelayLine is a native C FMU .* Install gcc"):
        build_fmu(DELAY_LINE_SOURCE, tmp_path / "cache")
    # `orchestrator build` still builds the pythonfmu FMUs (with pythonfmu's binary) and says what it left out
    monkeypatch.setattr(build, "builtin_components",
                        lambda: {"GainSum": builtin_components()["GainSum"], "DelayLine": DELAY_LINE_SOURCE})
    with pytest.warns(RuntimeWarning) as warned:
        results = build.build_all(tmp_path / "cache")
    assert [r.model_identifier for r in results] == ["GainSum"]
    assert any("DelayLine not built" in str(w.message) for w in warned)


def test_a_scenario_that_needs_a_native_fmu_without_a_compiler_exits_2(write_scenario, tmp_path, monkeypatch):
    from tests.helpers import run_cli

    path = write_scenario("""
stop_time: 0.1
base_step: 0.01
components:
  dl:
    fmu: DelayLine
""")
    monkeypatch.setenv("CC", str(tmp_path / "no-such-compiler"))
    monkeypatch.setenv("QCS_FMU_CACHE", str(tmp_path / "empty_cache"))
    proc = run_cli("run", str(path), "--out", str(tmp_path / "out"))
    assert proc.returncode == 2, proc.stderr
    assert "DelayLine is a native C FMU" in proc.stderr and "Install gcc" in proc.stderr
    assert "Traceback" not in proc.stderr


# ---------------------------------------------------------------------------------------------- DelayLine
def _run_delay_line(delay_line, parameters, inputs, h, name="run"):
    """Outputs y[1..16] after each step of a DelayLine fed inputs[k] before doStep(t_k, h) (Jacobi)."""
    s = delay_line.open(name)
    u_refs, y_refs = s.reals("u"), s.reals("y")
    s.slave.setupExperiment(startTime=0.0)
    s.set(parameters)
    s.slave.enterInitializationMode()
    s.slave.setReal(u_refs, list(inputs[0]))
    s.slave.exitInitializationMode()
    outputs = []
    for k, u in enumerate(inputs):
        s.slave.setReal(u_refs, list(u))
        s.slave.doStep(k * h, h)
        outputs.append(s.slave.getReal(y_refs))
    s.close()
    return np.array(outputs)


def _expected(inputs, d, n, before_first):
    """y(t_{k+1}) = u_{k+1-d}, or the value before the first delayed sample; 0 beyond n."""
    expected = np.zeros_like(inputs)
    for k in range(len(inputs)):
        expected[k, :n] = inputs[k + 1 - d, :n] if k + 1 - d >= 0 else before_first[:n]
    return expected


@pytest.mark.parametrize("delay, h, n", [(0.01, 0.01, 1), (0.3, 0.1, 2), (0.05, 0.01, 16), (0.2, 0.001, 3)])
def test_delay_is_exact_on_its_grid(delay_line, delay, h, n):
    d = round(delay / h)
    inputs = np.random.default_rng(7).normal(size=(d + 30, WIDTH))
    outputs = _run_delay_line(delay_line, {"n": n, "delay": delay}, inputs, h)
    assert outputs.tobytes() == _expected(inputs, d, n, before_first=inputs[0]).tobytes()  # bit for bit


def test_initial_values_until_the_first_delayed_sample(delay_line):
    inputs = np.random.default_rng(8).normal(size=(12, WIDTH))
    initial = np.arange(1.0, WIDTH + 1) * -1.5
    parameters = {"n": 4, "delay": 0.05, "hold_first_sample": False,
                  **{f"initial[{i + 1}]": initial[i] for i in range(WIDTH)}}
    outputs = _run_delay_line(delay_line, parameters, inputs, 0.01)
    assert outputs.tobytes() == _expected(inputs, 5, 4, before_first=initial).tobytes()
    assert outputs[3, 0] == initial[0] and outputs[4, 0] == inputs[0, 0]


def test_outputs_are_computed_in_initialization_mode(delay_line):
    for hold in (True, False):
        s = delay_line.open(f"init_{hold}")
        u_refs, y_refs = s.reals("u"), s.reals("y")
        s.slave.setupExperiment(startTime=0.0)
        s.set({"n": 3, "hold_first_sample": hold, "initial[1]": 4.0, "initial[2]": 5.0, "initial[4]": 6.0})
        s.slave.enterInitializationMode()
        first = np.arange(1.0, WIDTH + 1)
        s.slave.setReal(u_refs, list(first))
        during_first = s.slave.getReal(y_refs)
        s.slave.setReal(u_refs, list(-first))  # a host may set inputs again after reading
        during = s.slave.getReal(y_refs)
        s.slave.exitInitializationMode()
        after = s.slave.getReal(y_refs)
        expected = [-1.0, -2.0, -3.0] if hold else [4.0, 5.0, 0.0]
        assert during == after == expected + [0.0] * (WIDTH - 3)
        assert during_first[:3] == ([1.0, 2.0, 3.0] if hold else [4.0, 5.0, 0.0])
        s.close()


def test_step_sizes_it_cannot_delay_exactly_are_refused_naming_both(delay_line):
    from fmpy.fmi1 import FMICallException

    def stepping(name, delay):
        s = delay_line.open(name)
        s.slave.setupExperiment(startTime=0.0)
        s.set({"delay": delay})
        s.slave.enterInitializationMode()
        s.slave.exitInitializationMode()
        return s

    s = stepping("off_grid", 0.25)
    with pytest.raises(FMICallException):
        s.slave.doStep(0.0, 0.1)
    assert s.errors() == ["DelayLine: delay = 0.25 s is not a positive multiple of the step size 0.1 s (the "
                          "first fmi2DoStep sets the grid; delay / step = 2.5)"]
    s.close()
    s = stepping("zero", 0.0)
    with pytest.raises(FMICallException):
        s.slave.doStep(0.0, 0.1)
    assert "delay = 0 s is not a positive multiple of the step size 0.1 s" in s.errors()[0]
    s.close()

    s = stepping("changed", 0.2)
    u, y = s.vars["u[1]"].valueReference, s.vars["y[1]"].valueReference
    for k in range(3):
        s.slave.setReal([u], [float(k + 1)])
        s.slave.doStep(k * 0.05, 0.05)
    with pytest.raises(FMICallException):
        s.slave.doStep(0.15, 0.01)
    assert s.errors() == ["DelayLine: fmi2DoStep with step size 0.01 s, but the first step was 0.05 s (the delay "
                          "line's grid)"]
    # the refused step changed nothing: the line goes on where it was
    s.slave.setReal([u], [4.0])
    s.slave.doStep(0.15, 0.05)
    assert s.slave.getReal([y]) == [1.0]  # u_0 at t_4 = 0.2
    s.close()


def test_bad_parameters_are_refused_when_set(delay_line):
    from fmpy.fmi1 import FMICallException

    s = delay_line.open("bad")
    with pytest.raises(FMICallException):
        s.set({"n": 17})
    with pytest.raises(FMICallException):
        s.set({"delay": -0.1})
    assert s.errors() == ["DelayLine: parameter n = 17: must be in 1..16",
                          "DelayLine: parameter delay = -0.1 s: must be >= 0 and finite"]
    assert s.get("n") == 1 and s.get("delay") == 0.1
    s.slave.fmi2FreeInstance(s.slave.component)


def test_fmu_state_round_trip(delay_line):
    s = delay_line.open("state")
    u_refs, y_refs = s.reals("u")[:2], s.reals("y")[:2]
    s.slave.setupExperiment(startTime=0.0)
    s.set({"n": 2, "delay": 0.07})
    s.slave.enterInitializationMode()
    s.slave.exitInitializationMode()
    inputs = np.random.default_rng(9).normal(size=(40, 2))
    h = 0.01

    def run(first, last):
        out = []
        for k in range(first, last):
            s.slave.setReal(u_refs, list(inputs[k]))
            s.slave.doStep(k * h, h)
            out.append(s.slave.getReal(y_refs))
        return np.array(out)

    run(0, 5)  # mid-way through filling the line: the state holds the pending samples
    state = s.slave.getFMUstate()
    serialized = s.slave.serializeFMUstate(state)
    reference = run(5, 40)
    s.slave.setFMUstate(state)
    assert run(5, 40).tobytes() == reference.tobytes()
    s.slave.freeFMUstate(state)

    fresh = delay_line.open("restored")  # a serialized state restores into another instance
    restored = fresh.slave.deSerializeFMUstate(serialized)
    fresh.slave.setFMUstate(restored)
    fresh.slave.freeFMUstate(restored)
    s, before = fresh, s
    assert run(5, 40).tobytes() == reference.tobytes()
    before.close()
    fresh.close()
    with pytest.raises(Exception):
        delay_line.open("garbage").slave.deSerializeFMUstate(serialized[:-8])


@pytest.mark.parametrize("h, hold", [(0.001, False), (0.01, True)])
def test_delay_line_under_libcosim(h, hold):
    """libcosim (C++, Jacobi) feeds 2 + t through a 0.1 s DelayLine: y(t) = 2 + (t - 0.1), and before
    t = 0.1 initial[1] or (hold_first_sample) the source's value at the start."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_step_size(int(round(h * 1e9)))
    paths = {"src": build_fmu(builtin_components()["SignalSource"]).path, "dl": build_fmu(DELAY_LINE_SOURCE).path}
    idx = {n: ex.add_local_slave(CosimLocalSlave(fmu_path=str(p), instance_name=n)) for n, p in paths.items()}
    refs = {n: {(v.name.decode() if isinstance(v.name, bytes) else v.name): v.reference
                for v in ex.slave_variables(i)} for n, i in idx.items()}
    ex.string_initial_value(idx["src"], refs["src"]["shape"], "ramp")
    ex.real_initial_value(idx["src"], refs["src"]["offset"], 2.0)
    ex.real_initial_value(idx["dl"], refs["dl"]["delay"], 0.1)
    ex.boolean_initial_value(idx["dl"], refs["dl"]["hold_first_sample"], hold)
    ex.real_initial_value(idx["dl"], refs["dl"]["initial[1]"], -7.0)
    assert ex.connect_real_variables(idx["src"], refs["src"]["y"], idx["dl"], refs["dl"]["u[1]"]) == 0
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)

    def y():
        return obs.last_real_values(idx["dl"], [refs["dl"]["y[1]"]])[0]

    steps = round(0.1 / h)
    assert ex.step(steps - 1)
    assert y() == (2.0 if hold else -7.0)  # t = 0.1 - h: no delayed sample yet
    assert ex.step(1)
    assert y() == 2.0  # t = 0.1: the source at 0
    assert ex.step(round(0.4 / h))
    assert y() == pytest.approx(2.4, abs=1e-12)  # t = 0.5: the source at 0.4


def test_delay_line_in_fmpys_simulate_fmu():
    """fmpy's own co-simulation loop sets the input table's value at t_k and steps: y(t) = u(t - delay)."""
    from fmpy import simulate_fmu

    t = np.linspace(0.0, 1.0, 101)
    table = np.zeros(len(t), dtype=[("time", float)] + [(f"u[{i}]", float) for i in range(1, WIDTH + 1)])
    table["time"], table["u[1]"] = t, 1.0 + 3.0 * t
    result = simulate_fmu(str(build_fmu(DELAY_LINE_SOURCE).path), start_values={"delay": 0.2}, input=table,
                          output=["y[1]"], step_size=0.01, output_interval=0.01, stop_time=1.0)
    late = result["time"] >= 0.2 - 1e-9
    assert np.all(result["y[1]"][~late] == 1.0)  # the input at the start, held
    assert np.allclose(result["y[1]"][late], 1.0 + 3.0 * (result["time"][late] - 0.2), rtol=0, atol=1e-12)


def test_delay_line_in_a_scenario(write_scenario):
    from orchestrator.engine.simulation import run_scenario

    path = write_scenario("""
stop_time: 0.5
base_step: 0.01
algorithm: jacobi
components:
  src:
    fmu: SignalSource
    parameters: {shape: ramp}
  dl:
    fmu: DelayLine
    parameters: {n: 1, delay: 0.1, hold_first_sample: false, "initial[1]": -3.0}
connections:
  - {from: src.y, to: "dl.u[1]"}
record:
  variables: ["src.y", "dl.y[1]"]
""")
    r = run_scenario(path, write=False)
    t, y = r.time, r.column("dl.y[1]")
    # Jacobi: the DelayLine's input at t_k is the ramp at t_k, so its output is the ramp 0.1 s earlier
    late = t >= 0.1 - 1e-9
    assert np.all(y[~late] == -3.0)
    assert np.allclose(y[late], t[late] - 0.1, atol=1e-12)


# ---------------------------------------------------------------------------------------------- Counter
def _counter(counter, name, parameters=None, start=0.0):
    s = counter.open(name)
    s.slave.setupExperiment(startTime=start)
    s.set(parameters or {})
    s.slave.enterInitializationMode()
    return s


def test_counter_counts_with_its_integer_and_boolean_inputs(counter):
    from fmpy.fmi2 import fmi2Terminated

    s = _counter(counter, "counts", start=0.5)
    assert (s.get("count"), s.get("odd"), s.get("time")) == (0, False, 0.5)  # valid in Initialization Mode
    s.slave.exitInitializationMode()
    seen = []
    for k in range(6):
        if k == 2:
            s.set({"increment": 3})
        if k == 4:
            s.set({"enable": False})
        s.slave.doStep(0.5 + k * 0.25, 0.25)
        seen.append((s.get("count"), s.get("odd"), s.get("time")))
    assert seen == [(1, True, 0.75), (2, False, 1.0), (5, True, 1.25), (8, False, 1.5), (8, False, 1.75),
                    (8, False, 2.0)]
    assert s.slave.getBooleanStatus(fmi2Terminated) is False  # not asked
    s.close()


def test_counter_asks_to_terminate_with_discard(counter):
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import fmi2LastSuccessfulTime, fmi2Terminated

    s = _counter(counter, "stops", {"stop_at": 3})
    s.slave.exitInitializationMode()
    s.slave.doStep(0.0, 0.1)
    s.slave.doStep(0.1, 0.1)
    with pytest.raises(FMICallException) as discard:
        s.slave.doStep(0.2, 0.1)
    assert discard.value.status == 2  # fmi2Discard
    assert s.slave.getBooleanStatus(fmi2Terminated) is True
    assert s.slave.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(0.3)  # the step completed
    assert s.get("count") == 3 and s.get("time") == pytest.approx(0.3)
    with pytest.raises(FMICallException):
        s.slave.doStep(0.3, 0.1)
    assert "fmi2DoStep after count reached stop_at = 3" in s.errors()[-1]
    s.close()
