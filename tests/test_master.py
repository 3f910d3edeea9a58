"""Master semantics: delays arrive exactly on time, initial values, Jacobi lag, multi-rate hold, vectors,
and inputs set only when they change."""
import numpy as np
import pytest

from orchestrator.engine.simulation import run_scenario
from tests.helpers import fmu_in_initialization, real_port

STEP_AT = 0.5


def _step_through_gain(write_scenario, *, delay, base=0.01, gain_step=None, algorithm="gauss-seidel",
                       initial=None, rounding="error"):
    gain_step_line = f"    step: {gain_step}\n" if gain_step else ""
    conn_extra = f"    initial: {initial}\n" if initial is not None else ""
    path = write_scenario(f"""
stop_time: 2.0
base_step: {base}
algorithm: {algorithm}
delay_rounding: {rounding}
components:
  src:
    fmu: SignalSource
    parameters: {{shape: step, amplitude: 1.0, start_time: {STEP_AT}}}
  gain:
    fmu: GainSum
{gain_step_line}    parameters: {{nu: 1, ny: 1, K: [[1.0]]}}
  integrator:
    fmu: LinearStateSpace
    direct_feedthrough: false
    parameters: {{A: [[0.0]], B: [[1.0]], C: [[1.0]]}}
connections:
  - from: src.y
    to: gain.u[1]
    delay: {delay}
{conn_extra}  - from: src.y
    to: integrator.u[1]
    delay: {delay}
record:
  variables: ["src.y", "gain.y[1]", "integrator.x[1]"]
""")
    return run_scenario(path, write=False)


def _first_time(result, label, value=1.0):
    col = result.column(label)
    return result.time[np.flatnonzero(col == value)[0]]


@pytest.mark.parametrize("base", [0.01, 0.002])
@pytest.mark.parametrize("delay_steps", [0, 1, 7, 25])
def test_step_arrives_exactly_delay_later(write_scenario, base, delay_steps):
    delay = delay_steps * base
    r = _step_through_gain(write_scenario, delay=delay, base=base)
    assert r.outcome.status == "completed"
    assert _first_time(r, "src.y") == pytest.approx(STEP_AT, abs=1e-12)
    assert _first_time(r, "gain.y[1]") == pytest.approx(STEP_AT + delay, abs=1e-9)
    # a dynamic receiver integrates the delayed step exactly: x(t) = max(0, t - 0.5 - D)
    x = r.column("integrator.x[1]")
    assert np.allclose(x, np.maximum(0.0, r.time - STEP_AT - delay), atol=1e-9)


def test_initial_value_before_arrival(write_scenario):
    r = _step_through_gain(write_scenario, delay=0.3, initial=7.0)
    y = r.column("gain.y[1]")
    t = r.time
    assert np.all(y[t < 0.3 - 1e-9] == 7.0)
    assert np.all(y[(t > 0.3 - 1e-9) & (t < 0.8 - 1e-9)] == 0.0)  # the source's value before its step
    assert np.all(y[t > 0.8 - 1e-9] == 1.0)


def test_jacobi_adds_exactly_one_step_on_feedthrough_inputs(write_scenario):
    gs = _step_through_gain(write_scenario, delay=0.1)
    jac = _step_through_gain(write_scenario, delay=0.1, algorithm="jacobi")
    assert _first_time(jac, "gain.y[1]") - _first_time(gs, "gain.y[1]") == pytest.approx(0.01, abs=1e-12)
    # the integrator's input does not feed through: both algorithms sample it at the start of the step
    assert np.array_equal(gs.column("integrator.x[1]"), jac.column("integrator.x[1]"))
    lags = {(c["to"], c["algorithmic_lag_steps"]) for c in jac.summary["connections"]}
    assert lags == {("gain.u[1]", 1), ("integrator.u[1]", 0)}
    assert all(c["algorithmic_lag_steps"] == 0 for c in gs.summary["connections"])
    assert {c["to"]: c["total_latency_s"] for c in jac.summary["connections"]}["gain.u[1]"] == pytest.approx(0.11)


def test_slow_component_holds_its_output(write_scenario):
    path = write_scenario("""
stop_time: 1.0
base_step: 0.01
components:
  ramp:
    fmu: SignalSource
    step: 0.1
    parameters: {shape: ramp}
  gain:
    fmu: GainSum
    parameters: {nu: 1, ny: 1, K: [[2.0]]}
connections:
  - {from: ramp.y, to: "gain.u[1]"}
""")
    r = run_scenario(path, write=False)
    t, ramp, gain = r.time, r.column("ramp.y"), r.column("gain.y[1]")
    # a source without feedthrough, stepped every 0.1 s, shows y(t_j) from t_j on and holds it until t_j + 0.1
    held = np.floor(t / 0.1 + 1e-9) * 0.1
    assert np.allclose(ramp, held, atol=1e-12)
    assert len(np.unique(ramp)) == 11
    assert np.allclose(gain, 2.0 * held, atol=1e-12)


def test_slow_controller_samples_and_applies_every_step(write_scenario):
    r = _step_through_gain(write_scenario, delay=0.0, gain_step=0.05)
    y = r.column("gain.y[1]")
    changes = r.time[1:][np.diff(y) != 0]
    # the gain runs at 0.05 s: its output can change only one base step after each of its grid points
    assert np.allclose(((changes - 0.01) / 0.05) % 1.0, 0.0, atol=1e-9)
    assert _first_time(r, "gain.y[1]") == pytest.approx(0.51)


def test_vector_connection_expands_elementwise(write_scenario, probe_fmu):
    path = write_scenario(f"""
stop_time: 0.1
base_step: 0.01
components:
  a:
    fmu: {probe_fmu}
    start: {{"u[1]": 1.0, "u[2]": 2.0, "u[3]": 3.0}}
  b:
    fmu: {probe_fmu}
connections:
  - {{from: a.y, to: b.u, delay: 0.02}}
record:
  variables: [b.y]
""")
    r = run_scenario(path, write=False)
    assert r.labels == ["b.y[1]", "b.y[2]", "b.y[3]"]
    assert np.allclose(r.rows[-1, 1:], [1.0, 2.0, 3.0])
    assert len(r.summary["connections"]) == 3


def test_inputs_are_set_only_when_they_change(write_scenario, probe_fmu):
    path = write_scenario(f"""
stop_time: 1.0
base_step: 0.01
components:
  const:
    fmu: SignalSource
    parameters: {{shape: constant, amplitude: 4.0}}
  ramp:
    fmu: SignalSource
    parameters: {{shape: ramp}}
  probe:
    fmu: {probe_fmu}
connections:
  - {{from: const.y, to: "probe.u[1]"}}
  - {{from: ramp.y, to: "probe.u[2]"}}
record:
  variables: [probe.sets, probe.y]
""")
    r = run_scenario(path, write=False)
    sets = r.rows[-1, 1:4]
    assert sets[0] == 1  # set once, during initialization
    assert sets[1] == 1 + 100  # initialization plus every one of the 100 steps (the ramp changes each step)
    assert sets[2] == 0  # unconnected: never set
    assert r.column("probe.y[1]")[-1] == 4.0


def test_delay_rounding_is_reported(write_scenario):
    r = _step_through_gain(write_scenario, delay=0.123, rounding="nearest")
    assert any("rounded to 0.12" in n for n in r.summary["notes"])
    assert _first_time(r, "gain.y[1]") == pytest.approx(0.62)


def test_same_inputs_same_bits(write_scenario):
    a = _step_through_gain(write_scenario, delay=0.07)
    b = _step_through_gain(write_scenario, delay=0.07)
    assert a.rows.tobytes() == b.rows.tobytes()


def test_fmu_state_restores_hidden_model_state():
    """getFMUstate/setFMUstate bring back the state-space block's integrator state, not only its variables."""
    from orchestrator.fmi.build import build_fmu, builtin_components

    model, inst = fmu_in_initialization(build_fmu(builtin_components()["LinearStateSpace"]).path, "lss",
                                        {"A[1,1]": -1.0, "B[1,1]": 1.0, "C[1,1]": 1.0, "x0[1]": 2.0})
    inst.exit_initialization_mode()
    u, x = real_port(model, ["u[1]"]), real_port(model, ["x[1]"])
    u.values[0] = 0.5
    inst.write(u)
    inst.do_step(0.0, 0.1)
    state = inst.get_state()
    inst.do_step(0.1, 0.1)
    after_two = inst.read(x)[0]
    inst.set_state(state)
    assert inst.read(x)[0] == pytest.approx(0.5 + 1.5 * np.exp(-0.1), rel=1e-12)
    inst.do_step(0.1, 0.1)
    assert inst.read(x)[0] == after_two
    inst.close()


def test_seeds_derive_from_the_scenario_seed(write_scenario, probe_fmu):
    def run(seed, explicit=""):
        path = write_scenario(f"""
stop_time: 0.02
base_step: 0.01
seed: {seed}
components:
  a: {{fmu: {probe_fmu}}}
  b: {{fmu: {probe_fmu}{explicit}}}
record:
  variables: [a.seed_seen, b.seed_seen]
""")
        r = run_scenario(path, write=False)
        return r.column("a.seed_seen")[-1], r.column("b.seed_seen")[-1]

    a1, b1 = run(1)
    assert a1 != b1  # one stream per component
    assert run(1) == (a1, b1)  # same scenario seed, same component seeds
    a2, b2 = run(2)
    assert a2 != a1 and b2 != b1
    assert run(1, ", parameters: {seed: 42}")[1] == 42  # an explicit seed is left alone


@pytest.mark.parametrize("interval", [0.01, 0.03, 0.25])
@pytest.mark.parametrize("variables", ['[ramp.y, "gain.y[1]"]', '["gain.y[1]", step.y, ramp.y]'])
def test_recording_survives_many_laps_of_the_history_ring(write_scenario, interval, variables):
    # 500 steps are about eight laps of the ring the recording is copied out of; the channels come out in
    # one slice or by index depending on the order of the recorded variables, and gain.y is read from the FMU
    path = write_scenario(f"""
stop_time: 5.0
base_step: 0.01
components:
  ramp: {{fmu: SignalSource, parameters: {{shape: ramp}}}}
  step: {{fmu: SignalSource, parameters: {{shape: step, start_time: 2.5}}}}
  gain: {{fmu: GainSum, parameters: {{nu: 2, ny: 1, K: [[2.0, 10.0]]}}}}
connections:
  - {{from: ramp.y, to: "gain.u[1]", delay: 0.05}}
  - {{from: step.y, to: "gain.u[2]"}}
record:
  interval: {interval}
  variables: {variables}
""")
    r = run_scenario(path, write=False)
    every = round(interval / 0.01)
    assert np.array_equal(r.time, np.arange(500 // every + 1) * every * 0.01)
    assert np.allclose(r.column("ramp.y"), r.time, rtol=0, atol=1e-9)
    step = (r.time >= 2.5 - 1e-9).astype(float)
    assert np.allclose(r.column("gain.y[1]"), 2 * np.maximum(r.time - 0.05, 0.0) + 10 * step, rtol=0, atol=1e-9)
    if "step.y" in variables:
        assert np.array_equal(r.column("step.y"), step)
