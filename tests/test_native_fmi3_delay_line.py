"""DelayLine as FMI 3.0 (issue 22): fmus/native/delay_line/fmi3_delay_line.c over the same delay_line_model.c as
the FMI 2 wrapper, built by `orchestrator build --fmi 3 DelayLine` with the model description generated from
the FMI 2 one. It validates clean, runs in fmpy.simulate_fmu, delays exactly on its grid (y(t_k) = u(t_k - delay),
an independent expectation), equals the FMI 2 DelayLine bit for bit on scripted inputs, restores a state saved
mid-fill in a fresh instance, and refuses what the FMI 2 one refuses with the same messages (fmi2 -> fmi3).
(tests/test_native_fmi3_all.py adds it to its sweep of every FMI 3 native FMU, in the slow pass.)"""
import numpy as np
import pytest

from orchestrator.fmi import build

WIDTH, H = 16, 0.01


@pytest.fixture(scope="module")
def fmus():
    return build.builtin_fmu_path("DelayLine"), build.build_fmi3_fmu("DelayLine").path


@pytest.fixture(scope="module")
def unzipped(fmus, tmp_path_factory):
    from fmpy import extract

    return [extract(str(path), str(tmp_path_factory.mktemp(f"fmi{version}"))) for version, path in zip((2, 3), fmus)]


class _Log(list):
    def fmi3(self, env, status, category, message):
        self.append(message.decode())


def _fmi3_slave(fmus, unzipped, name, log=None):
    from fmpy import read_model_description
    from fmpy.fmi3 import FMU3Slave

    md = read_model_description(str(fmus[1]))
    slave = FMU3Slave(guid=md.guid, unzipDirectory=unzipped[1], modelIdentifier="DelayLine", instanceName=name)
    if log is None:
        slave.instantiate()
    else:
        slave.instantiate(loggingOn=True, logMessage=log.fmi3)
    return slave


def _fmi2_slave(fmus, unzipped, name):
    from fmpy import read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(fmus[0]))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped[0], modelIdentifier="DelayLine", instanceName=name)
    slave.instantiate()
    return slave, {v.name: v.valueReference for v in md.modelVariables}


def test_build_fmi3_delay_line_on_the_command_line(fmus, capsys, tmp_path):
    from orchestrator.cli import main

    assert main(["build", "--fmi", "3", "DelayLine", "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out.splitlines()
    assert [line.split()[:3] for line in printed] == [["DelayLine", "FMI", "3.0"]]
    assert printed[0].endswith(str(fmus[1]))
    assert "DelayLine" in build.fmi3_components()


def test_it_validates_and_declares_arrays_at_the_fmi2_first_elements(fmus):
    from fmpy import read_model_description
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(fmus[1])) == []
    md3, md2 = read_model_description(str(fmus[1])), read_model_description(str(fmus[0]))
    vr2 = {v.name: v.valueReference for v in md2.modelVariables}
    arrays = {v.name: v for v in md3.modelVariables}
    for name in ("initial", "u", "y"):
        assert [int(d.start) for d in arrays[name].dimensions] == [WIDTH]
        assert arrays[name].valueReference == vr2[f"{name}[1]"] and arrays[name].type == "Float64"
    assert (arrays["n"].type, arrays["hold_first_sample"].type) == ("Int32", "Boolean")
    assert arrays["time"].valueReference == 1 + max(vr2.values())


def test_fmpy_simulate_fmu_sees_the_initial_values_then_the_input_delay_seconds_later(fmus):
    import fmpy

    initial = -np.arange(1.0, WIDTH + 1)
    u = np.linspace(0.5, 2.0, WIDTH)
    result = fmpy.simulate_fmu(str(fmus[1]), stop_time=0.1, step_size=H, output_interval=H, output=["y"],
                               start_values={"n": 3, "delay": 0.04, "hold_first_sample": False,
                                             "initial": initial, "u": u})
    y = result["y"]
    assert y.shape == (11, WIDTH) and np.allclose(result["time"], np.arange(11) * H, rtol=0, atol=1e-15)
    zeros = np.zeros(WIDTH - 3)  # beyond n
    assert np.array_equal(y[:4], np.tile(np.concatenate([initial[:3], zeros]), (4, 1)))  # t < delay: initial
    assert np.array_equal(y[4:], np.tile(np.concatenate([u[:3], zeros]), (7, 1)))  # then the input of t - delay


def test_it_equals_the_fmi2_delay_line_bit_for_bit_and_delays_exactly(fmus, unzipped):
    n, delay, steps = 5, 0.07, 30
    d = round(delay / H)
    inputs = np.random.default_rng(22).normal(size=(steps + 1, n))
    fmi3 = _fmi3_slave(fmus, unzipped, "fmi3")
    fmi2, vr2 = _fmi2_slave(fmus, unzipped, "fmi2")
    u2 = [vr2[f"u[{i + 1}]"] for i in range(n)]
    y2 = [vr2[f"y[{i + 1}]"] for i in range(WIDTH)]
    fmi3.setInt32([1], [n])
    fmi3.setFloat64([3], [delay])
    fmi2.setInteger([vr2["n"]], [n])
    fmi2.setReal([vr2["delay"]], [delay])
    fmi2.setupExperiment(startTime=0.0)
    fmi2.enterInitializationMode()
    fmi3.enterInitializationMode(startTime=0.0)
    rows3, rows2 = [], []

    def feed(k):
        fmi3.setFloat64([201], list(inputs[k]) + [0.0] * (WIDTH - n))
        fmi2.setReal(u2, list(inputs[k]))

    feed(0)
    fmi2.exitInitializationMode()
    fmi3.exitInitializationMode()
    for k in range(steps):
        rows3.append(fmi3.getFloat64([301], WIDTH))
        rows2.append(fmi2.getReal(y2))
        if k:
            feed(k)  # u_k, held over the step from t_k
        fmi3.doStep(k * H, H)
        fmi2.doStep(k * H, H)
    rows3, rows2 = np.array(rows3), np.array(rows2)
    assert rows3.tobytes() == rows2.tobytes()
    assert np.array_equal(rows3[d:, :n], inputs[:steps - d, :n])  # y(t_k) = u_(k-d), the set values exactly
    assert np.array_equal(rows3[:d, :n], np.tile(inputs[0], (d, 1)))  # the first input held until then
    assert not rows3[:, n:].any()
    assert fmi3.getFloat64([317], 1)[0] == (steps - 1) * H + H  # the time
    for slave in (fmi3, fmi2):
        slave.terminate()
        slave.freeInstance()


def test_a_state_saved_mid_fill_restores_in_a_fresh_instance(fmus, unzipped):
    inputs = np.random.default_rng(3).normal(size=(30, WIDTH))
    first = _fmi3_slave(fmus, unzipped, "first")
    first.setFloat64([3], [0.08])
    first.enterInitializationMode(startTime=0.0)
    first.exitInitializationMode()

    def run(slave, ks):
        out = []
        for k in ks:
            slave.setFloat64([201], list(inputs[k]))
            slave.doStep(k * H, H)
            out.append(slave.getFloat64([301], WIDTH))
        return np.array(out)

    run(first, range(5))  # the line is half full: the state holds the pending samples
    serialized = first.serializeFMUState(first.getFMUState())
    reference = run(first, range(5, 30))
    fresh = _fmi3_slave(fmus, unzipped, "fresh")
    state = fresh.deserializeFMUState(serialized)
    fresh.setFMUState(state)
    fresh.freeFMUState(state)
    assert run(fresh, range(5, 30)).tobytes() == reference.tobytes()
    for slave in (first, fresh):
        slave.terminate()
        slave.freeInstance()


def test_its_refusals_are_the_fmi2_ones(fmus, unzipped):
    from fmpy.fmi1 import FMICallException

    log = _Log()
    slave = _fmi3_slave(fmus, unzipped, "refusals", log)
    with pytest.raises(FMICallException):
        slave.setInt32([1], [17])
    with pytest.raises(FMICallException):
        slave.setFloat64([3], [-0.1])
    with pytest.raises(FMICallException):
        slave.getFloat64([301], 15)
    assert log == ["DelayLine: parameter n = 17: must be in 1..16",
                   "DelayLine: parameter delay = -0.1 s: must be >= 0 and finite",
                   "DelayLine: fmi3GetFloat64: nValues = 15, but the value references hold 16 values"]
    slave.setFloat64([3], [0.25])
    slave.enterInitializationMode(startTime=0.0)
    slave.exitInitializationMode()
    with pytest.raises(FMICallException):
        slave.setFloat64([3], [0.5])
    with pytest.raises(FMICallException):
        slave.doStep(0.0, 0.1)
    assert log[3:] == ["DelayLine: the parameters delay and initial are fixed after initialization",
                       "DelayLine: delay = 0.25 s is not a positive multiple of the step size 0.1 s (the first "
                       "fmi3DoStep sets the grid; delay / step = 2.5)"]
    assert slave.getFloat64([3], 1) == [0.25]  # nothing changed
    slave.terminate()
    slave.freeInstance()
