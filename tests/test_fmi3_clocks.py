"""FMI 3.0 time-based periodic clocks and Binary parameters in the master (issue 22, "Import": clocks mapped onto
the master's multi-rate steps, Binary variables).

Subject: SampledPI3, a discrete PI controller on a 50 Hz input clock with a 25 Hz output clock, written by hand
in C against the standard's headers (tests/fmi3_test_fmu_clocked/), which refuses an importer that misses a tick,
crosses one, sets its clocked input outside one, or steps on before the event it asked for. fmpy's simulate_fmu
never activates an input clock (its co-simulation loop calls no fmi3SetClock), so the independent references
are a loop written here on fmpy's FMU3Slave, calling the standard's Event Mode sequence itself, the controller's
equations stepped in numpy, and simulate_fmu for the output clock alone. Clock kinds the master does not
support, and a period its step cannot hit, are refused with one paragraph, exit 2."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import orchestrator
from orchestrator.errors import UserError
from orchestrator.fmi.fmu import load_model
from tests.fmi3_test_libraries import OSCILLATOR as OSCILLATOR_SOURCES, SAMPLER, compiled, zip_fmu

SOURCES = Path(__file__).parent / "fmi3_test_fmu_clocked"
OSCILLATOR = Path(__file__).parent / "fmi3_test_fmu"
H = 0.01
CLOCK = '<Clock name="tick" valueReference="1" causality="input" intervalVariability="constant" ' \
        'intervalDecimal="0.02"/>'
SLOW = '<Clock name="slow" valueReference="13" causality="output" intervalVariability="constant" ' \
       'intervalDecimal="0.04"\n      shiftDecimal="0.04"/>'


def _variant(xml: bytes, old: str, new: str) -> bytes:
    changed = xml.replace(old.encode(), new.encode())
    assert changed != xml
    return changed


@pytest.fixture(scope="module")
def fmus(tmp_path_factory) -> dict[str, Path]:
    tmp = tmp_path_factory.mktemp("fmi3_clocks")
    libs = {"SampledPI3": compiled(SAMPLER), "Oscillator3": compiled(OSCILLATOR_SOURCES)}
    xml = (SOURCES / "modelDescription.xml").read_bytes()
    assert CLOCK.encode() in xml and SLOW.encode() in xml
    variants = {
        "pi": xml,
        "fixed": _variant(xml, CLOCK, CLOCK.replace('"constant" intervalDecimal="0.02"', '"fixed"')),
        "shifted": _variant(xml, CLOCK, CLOCK.replace('"0.02"', '"0.02" shiftDecimal="0.01"')),
        "triggered": _variant(xml, CLOCK, CLOCK.replace('intervalVariability="constant" intervalDecimal="0.02"',
                                                        'intervalVariability="triggered"')),
        "countdown": _variant(xml, CLOCK, CLOCK.replace('"constant" intervalDecimal="0.02"', '"countdown"')),
        "changing": _variant(xml, CLOCK, CLOCK.replace('"constant" intervalDecimal="0.02"', '"changing"')),
        "tunable": _variant(xml, CLOCK, CLOCK.replace('"constant"', '"tunable"')),
        "late": _variant(xml, CLOCK, CLOCK.replace('"0.02"', '"0.02" shiftDecimal="10"')),
        "triggered_output": _variant(xml, SLOW, SLOW.replace('intervalVariability="constant" intervalDecimal="0.04"'
                                                             '\n      shiftDecimal="0.04"',
                                                             'intervalVariability="triggered"')),
        "no_event_mode": _variant(xml, 'hasEventMode="true"', 'hasEventMode="false"'),
    }
    paths = {key: zip_fmu(tmp / f"SampledPI3_{key}.fmu", text, libs["SampledPI3"], "SampledPI3")
             for key, text in variants.items()}
    paths["osc"] = zip_fmu(tmp / "Oscillator3.fmu", (OSCILLATOR / "modelDescription.xml").read_bytes(),
                            libs["Oscillator3"], "Oscillator3")
    paths["tmp"] = tmp
    return paths


def _scenario(tmp: Path, name: str, text: str, stop_time: float = 0.2) -> Path:
    path = tmp / f"{name}.yaml"
    path.write_text(f"name: {name}\ndescription: FMI 3 clocks test\nbase_step: {H!r}\nstop_time: {stop_time!r}\n"
                    f"{text}")
    return path


def _run(path: Path, *settings: str):
    result = orchestrator.run(path, set=list(settings))
    assert result.outcome.status == "completed", (result.outcome.reason, result.outcome.fmu_log)
    return result, np.asarray(result.rows, dtype=float)


def _pi_ticks(n_steps: int, every: int, first: int, u, r, kp: float, ki: float, period: float):
    """The controller in numpy, as the master sees it: at step k (t_k = k H) a tick when k = first + i every,
    sampling u(t_k), r(t_k); y is read at the end of each step (so y at t_k holds the ticks before t_k); z is the
    integral of the held y. Returns rows (y, ticks, z) at t_0..t_n."""
    y = integral = z = 0.0
    ticks = 0
    rows = [(y, ticks, z)]
    for k in range(n_steps):
        if k >= first and (k - first) % every == 0:
            e = r(k) - u(k)
            integral += period * e
            y = kp * e + ki * integral
            ticks += 1
        z += H * y
        rows.append((y, ticks, z))
    return np.array(rows)


def _fmpy_loop(path: Path, n_steps: int, every: int, parameters: dict, u: float) -> np.ndarray:
    """SampledPI3 co-simulated on fmpy's FMU3Slave directly, as FMI 3.0 (4.2) describes a clocked
    co-simulation: Event Mode after initialization, then at each input tick fmi3EnterEventMode, fmi3SetClock,
    fmi3UpdateDiscreteStates until none is needed, fmi3EnterStepMode, and after a fmi3DoStep that asks for it
    (eventHandlingNeeded) an Event Mode in which fmi3GetClock finds the output clock ticking. Rows
    (y, ticks, z, slow_ticks) read after each step, as the master records them."""
    from fmpy import extract, read_model_description
    from fmpy.fmi3 import FMU3Slave

    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    slave = FMU3Slave(guid=md.guid, unzipDirectory=extract(str(path)),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="reference")
    slave.instantiate(eventModeUsed=True)
    try:
        slave.enterInitializationMode(startTime=0.0, stopTime=n_steps * H)
        for name, value in parameters.items():
            slave.setFloat64([vr[name]], [value])
        slave.setFloat64([vr["u"]], [u])
        slave.exitInitializationMode()
        while slave.updateDiscreteStates()[0]:
            pass
        slave.enterStepMode()

        def outputs():
            return (slave.getFloat64([vr["y"]])[0], slave.getInt32([vr["ticks"]])[0], slave.getFloat64([vr["z"]])[0],
                    slave.getInt32([vr["slow_ticks"]])[0])

        def event_mode(clocks):
            """clocks: set these input clocks, or None: see which output clocks tick (the FMU's event)"""
            slave.enterEventMode()
            if clocks is None:
                assert slave.getClock([vr["slow"]]) == [True]
            else:
                slave.setClock([vr[c] for c in clocks], [True] * len(clocks))
            while slave.updateDiscreteStates()[0]:
                pass
            slave.enterStepMode()

        rows = [outputs()]
        for k in range(n_steps):
            if k % every == 0:
                event_mode(["tick"])
            if slave.doStep(k * H, H)[0]:  # eventHandlingNeeded
                event_mode(None)
            rows.append(outputs())
        slave.terminate()
    finally:
        slave.freeInstance()
    return np.array(rows, dtype=float)


def test_the_clocked_fmu_validates_clean(fmus):
    from fmpy.validation import validate_fmu

    for key in ("pi", "fixed", "shifted"):
        assert validate_fmu(str(fmus[key])) == [], key
    model = load_model(fmus["pi"])
    assert [(c.name, c.causality, c.interval_variability, c.interval, c.shift) for c in model.fmi3.clocks] == \
        [("tick", "input", "constant", 0.02, 0.0), ("slow", "output", "constant", 0.04, 0.04)]
    assert "tick" not in model.variables and "slow" not in model.variables  # clocks are not ports
    assert load_model(fmus["shifted"]).fmi3.clocks[0].shift == 0.01
    assert load_model(fmus["fixed"]).fmi3.clocks[0].interval is None


def test_a_constant_clock_ticks_on_every_second_step_as_fmpys_api_loop_and_numpy_say(fmus):
    path = _scenario(fmus["tmp"], "alone", f"""components:
  pi:
    fmu: {fmus['pi']}
    parameters: {{kp: 1.5, ki: 4.0}}
    start: {{u: 0.25}}
record:
  interval: {H}
  variables: [pi.y, pi.ticks, pi.z, pi.slow_ticks]
""")
    result, rows = _run(path)
    assert rows.shape == (21, 5)
    reference = _fmpy_loop(fmus["pi"], 20, 2, {"kp": 1.5, "ki": 4.0}, 0.25)
    assert rows[:, 1:].tobytes() == reference.tobytes()
    expected = _pi_ticks(20, 2, 0, lambda k: 0.25, lambda k: 1.0, 1.5, 4.0, 0.02)
    np.testing.assert_allclose(rows[:, 1:4], expected, rtol=0, atol=1e-12)
    # ten ticks at t = 0, 0.02, ..., 0.18, each seen one step later; y grows by ki T e per tick
    assert np.array_equal(rows[:, 2], np.r_[0, np.repeat(np.arange(1, 11), 2)])
    # the output clock ticks at t = 0.04, 0.08, ...: the step that reaches it asks for the Event Mode, seen at once
    assert np.array_equal(rows[:, 4], np.arange(21) // 4)


def test_an_output_clock_ticks_as_in_fmpys_simulate_fmu(fmus):
    """fmpy's simulate_fmu with Event Mode enters it when fmi3DoStep asks (it never activates an input clock:
    here the input clock's first tick is after the run)."""
    import fmpy

    path = _scenario(fmus["tmp"], "late", f"""components:
  pi:
    fmu: {fmus['late']}
    parameters: {{shift: 10.0}}
record:
  interval: {H}
  variables: [pi.ticks, pi.slow_ticks]
""")
    rows = _run(path)[1]
    reference = fmpy.simulate_fmu(str(fmus["late"]), stop_time=0.2, step_size=H, output_interval=H,
                                  use_event_mode=True, start_values={"shift": 10.0},
                                  output=["ticks", "slow_ticks"])
    # fmpy records an event's time twice, before and after the Event Mode: the master's row is the one after
    after = reference[np.r_[reference["time"][1:] != reference["time"][:-1], True]]
    assert len(reference) == 26 and len(after) == len(rows) == 21 and np.array_equal(after["time"], rows[:, 0])
    assert np.array_equal(rows[:, 1], after["ticks"]) and not rows[:, 1].any()
    assert np.array_equal(rows[:, 2], after["slow_ticks"]) and np.array_equal(rows[:, 2], np.arange(21) // 4)


def _closed_loop(fmus, name: str, pi_key: str, extra: str = "", stop_time: float = 0.2) -> np.ndarray:
    """The controller closing a loop around the oscillator: it samples x1 (its measurement u) and x2 (its clocked
    setpoint r, so the master sets a clocked input that changes every step) and drives the oscillator's u[2] (a
    part of an array: the Python kernel)."""
    path = _scenario(fmus["tmp"], name, f"""components:
  osc:
    fmu: {fmus['osc']}
    parameters: {{omega: 3.0, zeta: 0.2, x0: [0.5, 0.2]}}
  pi:
    fmu: {fmus[pi_key]}
    parameters: {{kp: 0.8, ki: 2.0{extra}}}
connections:
  - from: osc.x[1]
    to: pi.u
  - from: osc.x[2]
    to: pi.r
  - from: pi.y
    to: osc.u[2]
record:
  interval: {H}
  variables: [osc.x, pi.y, pi.ticks, pi.z]
""", stop_time)
    return _run(path)[1]


def _closed_loop_numpy(n_steps: int, every: int, first: int, period: float) -> np.ndarray:
    """The same loop in numpy: every input at t_k is its source's output at t_k (no output feeds through)."""
    from tests.test_fmi3_import import _oscillator_step

    x = np.array([0.5, 0.2])
    y = integral = z = 0.0
    ticks = 0
    rows = [(*x, y, ticks, z)]
    for k in range(n_steps):
        y_seen = y  # what the oscillator receives over this step: y as read at t_k
        if k >= first and (k - first) % every == 0:
            e = x[1] - x[0]
            integral += period * e
            y = 0.8 * e + 2.0 * integral
            ticks += 1
        z += H * y
        x = _oscillator_step(x, [0.0, y_seen], 0.0, 3.0, 0.2)
        rows.append((*x, y, ticks, z))
    return np.array(rows)


def test_a_clocked_controller_closes_a_loop_as_numpy_says(fmus, monkeypatch):
    rows = _closed_loop(fmus, "loop", "pi")
    expected = _closed_loop_numpy(20, 2, 0, 0.02)
    np.testing.assert_allclose(rows[:, 1:], expected, rtol=0, atol=1e-12)
    assert rows[-1, 4] == 10 and len(set(rows[:, 3])) > 5  # it ticked, and its output moved the loop
    monkeypatch.setenv("QCS_STEP_KERNEL", "c-step")  # the per-step loop: the same bits
    assert _closed_loop(fmus, "loop_per_step", "pi").tobytes() == rows.tobytes()


def test_a_shifted_clock_first_ticks_at_its_shift(fmus):
    rows = _closed_loop(fmus, "shifted", "shifted", ", shift: 0.01")
    np.testing.assert_allclose(rows[:, 1:], _closed_loop_numpy(20, 2, 1, 0.02), rtol=0, atol=1e-12)
    assert rows[1, 4] == 0 and rows[2, 4] == 1


def test_a_fixed_clock_takes_its_interval_from_the_fmu_after_initialization(fmus):
    rows = _closed_loop(fmus, "fixed", "fixed", ", period: 0.03")
    np.testing.assert_allclose(rows[:, 1:], _closed_loop_numpy(20, 3, 0, 0.03), rtol=0, atol=1e-12)
    assert rows[-1, 4] == 7  # t = 0, 0.03, ..., 0.18


def _cli(path: Path, tmp: Path) -> tuple[int, str]:
    import contextlib
    import io

    from orchestrator.cli import main

    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        code = main(["run", str(path), "--out", str(tmp / f"{path.stem}_out")])
    return code, err.getvalue().strip()


def test_a_period_the_components_step_misses_is_one_paragraph_exit_2(fmus):
    path = _scenario(fmus["tmp"], "slow", f"components:\n  pi:\n    fmu: {fmus['pi']}\n    step: 0.04\n")
    code, err = _cli(path, fmus["tmp"])
    assert code == 2 and "Traceback" not in err and "\n" not in err
    assert str(path) in err and "components.pi.step" in err
    assert "'pi'" in err and "'tick'" in err and "interval 0.02 s" in err and "step 0.04 s" in err
    # a fixed clock's interval is known after initialization only: the same check then fails the run there
    path = _scenario(fmus["tmp"], "fixed_off_grid", f"components:\n  pi:\n    fmu: {fmus['fixed']}\n"
                                                    f"    parameters: {{period: 0.025}}\n")
    out = orchestrator.run(path).outcome
    assert out.status == "failed" and out.component == "pi" and out.steps == 0 and "\n" not in out.reason
    assert "'tick'" in out.reason and "fixed interval 0.025 s" in out.reason and "step 0.01 s" in out.reason


@pytest.mark.parametrize("key, clock, what", [
    ("triggered", "'tick'", 'intervalVariability="triggered" (a triggered clock)'),
    ("countdown", "'tick'", 'intervalVariability="countdown" (a countdown aperiodic clock)'),
    ("changing", "'tick'", 'intervalVariability="changing" (a changing aperiodic clock)'),
    ("tunable", "'tick'", 'intervalVariability="tunable" (a tunable periodic clock)'),
    ("triggered_output", "'slow'", 'an output clock of intervalVariability="triggered"'),
    ("no_event_mode", "(tick, slow)", 'hasEventMode="true"')])
def test_every_other_clock_kind_is_refused_naming_it(fmus, key, clock, what):
    with pytest.raises(UserError) as raised:
        load_model(fmus[key])
    message = str(raised.value)
    assert clock in message and what in message and "not supported" in message and "\n" not in message


def test_binary_parameters_are_hex_strings_as_fmpy_reads_them(fmus):
    def run(tag: str | None):
        extra = "" if tag is None else f"\n    parameters: {{tag: {tag!r}}}"
        path = _scenario(fmus["tmp"], f"tag_{len(tag or '')}", f"""components:
  pi:
    fmu: {fmus['pi']}{extra}
record:
  interval: {H}
  variables: [pi.tag_sum]
""", stop_time=0.02)
        return _run(path)[1][:, 1]

    # tag_sum = sum of (i + 1) byte_i: the start value 0a0b0c, then bytes given in the scenario, in order
    assert list(run(None)) == [1 * 10 + 2 * 11 + 3 * 12] * 3
    assert list(run("ff 00 01")) == [255 + 0 + 3] * 3
    assert list(run("")) == [0] * 3
    path = _scenario(fmus["tmp"], "tag_bad", f"components:\n  pi:\n    fmu: {fmus['pi']}\n"
                                             f"    parameters: {{tag: 'xyz'}}\n")
    code, err = _cli(path, fmus["tmp"])
    assert code == 2 and "components.pi.parameters.tag" in err and "hexadecimal" in err and "\n" not in err
    path = _scenario(fmus["tmp"], "tag_recorded", f"components:\n  pi:\n    fmu: {fmus['pi']}\n"
                                                  f"record:\n  interval: {H}\n  variables: [pi.tag]\n")
    code, err = _cli(path, fmus["tmp"])
    assert code == 2 and "pi.tag is a Binary parameter" in err


def test_a_saved_state_restores_the_fmu_and_its_clocks_schedule(fmus):
    """FmuInstance3.get_state keeps the FMU state and the master's side of the clocks (the next tick of each, the
    clocked outputs last read): restored, the run goes on as it did after the save, bit for bit. The FMU itself
    refuses a tick at any other time than the one due, so a restored FMU with the master's schedule not restored
    would fail its next step."""
    from orchestrator.fmi.fmi3 import open_instance
    from tests.helpers import real_port

    model = load_model(fmus["pi"])
    inst = open_instance(model, "pi")
    inst.setup_experiment(0.0, 1.0)
    inst.clock_step(H, H)
    inst.set_values({"kp": 1.5, "ki": 4.0, "u": 0.25})
    inst.enter_initialization_mode()
    inst.exit_initialization_mode()
    port = real_port(model, ["y", "z", "ticks", "slow_ticks"])

    def steps(first: int, n: int) -> np.ndarray:
        rows = []
        for k in range(first, first + n):
            inst.do_step(k * H, H)
            rows.append(inst.read(port).copy())
        return np.array(rows)

    try:
        steps(0, 7)  # saved between two ticks (t = 0.06 and 0.08) and before the output clock's at 0.08
        state = inst.get_state()
        after_save = steps(7, 10)
        inst.set_state(state)
        after_restore = steps(7, 10)
    finally:
        inst.close()
    assert after_restore.tobytes() == after_save.tobytes()
    assert np.array_equal(after_save[:, 2], [4, 5, 5, 6, 6, 7, 7, 8, 8, 9])  # ticks at 0.08, 0.10, ... seen a step late
