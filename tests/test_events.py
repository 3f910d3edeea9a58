"""Scenario events (orchestrator/scenario/events.py): when they fire, what each action does, what is recorded."""
from __future__ import annotations

import copy
import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

import orchestrator
from orchestrator.errors import UserError
from orchestrator.scenario.schema import load_yaml_file
from tests.test_channels import H, ramp_scenario, samples

ROOT = Path(__file__).resolve().parents[1]
CLI = str(Path(sys.executable).with_name("orchestrator"))


def run(sc, **kw):
    result = orchestrator.run(sc, **kw)
    assert result.outcome.status in ("completed", "stopped"), result.outcome.reason
    return result


def at(result, t: float) -> np.ndarray:
    return result.rows[int(round(t / H))]


# ---------------------------------------------------------------------- firing
def test_a_timed_event_fires_once_at_the_first_communication_point_at_or_after_its_time():
    sc = ramp_scenario(delay=0.05)
    sc["events"] = [{"at": 1.004, "description": "bias", "fault": {"connection": 0, "kind": "bias", "value": 100.0}}]
    result = run(sc)
    fired = result.summary["events"]
    assert [(e["step"], e["time"], e["description"]) for e in fired] == [(101, 1.01, "bias")]
    k, u = np.rint(result.rows[:, 0] / H).astype(int), result.rows[:, 1]
    # the receiver's step from t_101 reads row 102 (feedthrough under Gauss-Seidel): biased from there on
    assert np.all(u[k <= 101] < 50) and np.all(u[k >= 102] > 50)


def test_an_event_after_the_end_is_a_note_not_an_error():
    sc = ramp_scenario(delay=0.0)
    sc["events"] = [{"at": 9.0, "stop": True}]
    result = run(sc)
    assert result.outcome.status == "completed" and result.summary["events"] == []
    assert any("after the end of the run" in note for note in result.summary["notes"])


def test_a_periodic_event_and_a_repeating_condition():
    sc = ramp_scenario(delay=0.0, stop=2.0)
    sc["components"]["src"]["parameters"].update(shape="sine", frequency=1.0)
    sc["events"] = [
        {"at": 0.5, "repeat": 0.5, "description": "tick", "reset": ["rx0.u[1]"]},
        {"when": "src.y > 0.9", "repeat": True, "description": "high", "reset": ["rx0.u[1]"]},
        {"when": "src.y < -0.9", "description": "low once", "reset": ["rx0.u[1]"]}]
    result = run(sc)
    fired = [(e["description"], round(e["time"], 6)) for e in result.summary["events"]]
    assert [t for d, t in fired if d == "tick"] == [0.5, 1.0, 1.5, 2.0]
    highs = [t for d, t in fired if d == "high"]
    assert len(highs) == 2 and 0.1 < highs[0] < 0.25 and 1.1 < highs[1] < 1.25  # each time it becomes true
    assert len([t for d, t in fired if d == "low once"]) == 1


def test_stop_event_ends_the_run_normally_with_its_reason_and_the_rows_so_far(tmp_path):
    sc = ramp_scenario(delay=0.0)
    sc["events"] = [{"when": "src.y >= 1.5", "stop": "reached 1.5"}]
    path = tmp_path / "stop.yaml"
    path.write_text(yaml.safe_dump(sc))
    out = tmp_path / "out"
    proc = subprocess.run([CLI, "run", str(path), "--out", str(out)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"]["status"] == "stopped" and summary["outcome"]["reason"] == "reached 1.5"
    assert summary["outcome"]["time_s"] == pytest.approx(1.5)
    rows = np.loadtxt(out / "timeseries.csv", delimiter=",", skiprows=1)
    assert rows[-1, 0] == pytest.approx(1.5)
    with open(out / "events.csv") as f:
        log = list(csv.DictReader(f))
    assert [(r["step"], r["actions"]) for r in log] == [("150", "stop")] and float(log[0]["time"]) == 1.5
    assert "events.csv" in summary["files"]


# ---------------------------------------------------------------------- mode switches
def _predictor(enabled: bool, stop: float = 4.0):
    raw, _ = load_yaml_file(ROOT / "scenarios/chapter4/section_4_5_1_known_delay_predictor.yaml")
    raw["stop_time"] = stop
    raw["components"]["pred"]["parameters"]["enabled"] = enabled
    raw["record"] = {"variables": ["plant.p", "pred.p_pred"]}
    return raw


@pytest.mark.slow
def test_predictor_switched_on_in_flight_changes_the_trajectory_from_that_point_only():
    off = run(_predictor(False))
    switched = _predictor(False)
    switched["events"] = [{"at": 2.0, "description": "DLY_PRED_ON", "set": {"pred.enabled": True}}]
    sw = run(switched)
    t = off.rows[:, 0]
    before = t <= 2.0 + 1e-12
    assert np.array_equal(off.rows[before], sw.rows[before])
    assert not np.allclose(off.rows[t >= 2.1, 1:], sw.rows[t >= 2.1, 1:], rtol=0, atol=1e-9)
    # on at t = 0 is the always-on run, bit for bit: an event at 0 acts before the first step
    on = run(_predictor(True, stop=1.0))
    at0 = _predictor(False, stop=1.0)
    at0["events"] = [{"at": 0.0, "set": {"pred.enabled": True}}]
    assert np.array_equal(on.rows, run(at0).rows)


def test_a_fixed_parameter_cannot_be_set_and_the_error_lists_the_tunable_ones():
    raw = _predictor(False)
    raw["events"] = [{"at": 1.0, "set": {"pred.form": "pv_correction"}}]
    with pytest.raises(UserError, match=r"pred\.form is a fixed parameter.*tunable parameters: .*enabled"):
        orchestrator.run(raw)


def test_set_refuses_an_input_a_connection_drives():
    sc = ramp_scenario(delay=0.0)
    sc["events"] = [{"at": 1.0, "set": {"rx0.u[1]": 3.0}}]
    with pytest.raises(UserError, match="driven by a connection.*override"):
        orchestrator.run(sc)


# ---------------------------------------------------------------------- override, bias, reset
def test_output_override_and_bias_are_seen_by_every_reader_and_the_recording_until_reset():
    sc = ramp_scenario(delay=0.05)
    sc["record"]["variables"].append("src.y")
    sc["events"] = [{"at": 1.0, "override": {"src.y": 5.0}}, {"at": 2.0, "bias": {"src.y": 10.0}},
                    {"at": 3.0, "reset": ["src.y"]}]
    result = run(sc)
    t, u, y = result.rows[:, 0], result.rows[:, 1], result.rows[:, 2]
    k = np.rint(t / H).astype(int)
    # the source publishes row k + 1 in the step from t_k: the row at 1.01 is the first one changed
    assert np.all(y[(k >= 101) & (k <= 200)] == 5.0) and np.allclose(y[(k >= 201) & (k <= 300)],
                                                                     t[(k >= 201) & (k <= 300)] + 10.0)
    assert np.allclose(y[k >= 301], t[k >= 301]) and np.allclose(y[k <= 100], t[k <= 100])
    # the receiver gets the manipulated samples 50 ms later, as it would any sample
    assert np.array_equal(u[k >= 5], y[k[k >= 5] - 5])


def test_bias_on_a_slow_source_is_applied_once_per_value():
    sc = ramp_scenario(delay=0.0)
    sc["components"]["src"]["step"] = 0.05  # publishes every 5 base steps, holds in between
    sc["record"]["variables"].append("src.y")
    sc["events"] = [{"at": 1.0, "bias": {"src.y": 1.0}}]
    result = run(sc)
    t, y = result.rows[:, 0], result.rows[:, 2]
    plain = run(ramp_scenario(delay=0.0) | {"components": sc["components"], "record": sc["record"]})
    diff = y - plain.rows[:, 2]
    assert np.allclose(diff[t > 1.06], 1.0) and np.allclose(diff[t < 1.0], 0.0)


def test_input_override_on_a_connected_input_replaces_what_its_connection_delivers():
    sc = ramp_scenario(delay=0.1)
    sc["events"] = [{"at": 1.0, "override": {"rx0.u[1]": -1.0}}, {"at": 1.5, "reset": ["rx0.u[1]"]}]
    result = run(sc)
    k, u = np.rint(result.rows[:, 0] / H).astype(int), result.rows[:, 1]
    assert np.all(u[(k >= 101) & (k <= 150)] == -1.0)  # the receiver's steps from t = 1.0 to 1.5
    assert np.allclose(u[k >= 151], (k[k >= 151] - 10) * H) and np.allclose(u[(k >= 10) & (k <= 100)],
                                                                          (k[(k >= 10) & (k <= 100)] - 10) * H)


# ---------------------------------------------------------------------- faults and link changes
def test_sensor_faults_stuck_dropout_noise():
    sc = ramp_scenario(delay=0.05, stop=6.0)
    sc["events"] = [{"at": 1.0, "fault": {"connection": 0, "kind": "stuck", "duration": 0.5}},
                    {"at": 2.0, "fault": {"connection": 0, "kind": "dropout", "duration": 0.3}},
                    {"at": 3.0, "fault": {"connection": 0, "kind": "noise", "sigma": 0.5, "duration": 1.0}}]
    result = run(sc)
    k, u = np.rint(result.rows[:, 0] / H).astype(int), result.rows[:, 1]
    ok = (k - 5) * H
    stuck = (k >= 101) & (k <= 150)
    assert np.all(u[stuck] == u[100]) and u[100] == pytest.approx(ok[100])  # the value given before the fault
    drop = (k >= 201) & (k <= 230)
    assert np.all(u[drop] == u[200])
    assert np.allclose(u[k == 231], ok[k == 231])  # the next sample after the window arrives as usual
    noise = u[(k >= 301) & (k <= 400)] - ok[(k >= 301) & (k <= 400)]
    assert 0.35 < noise.std() < 0.65 and abs(noise.mean()) < 0.2
    assert np.allclose(u[k >= 401], ok[k >= 401]) and np.allclose(u[(k >= 5) & (k <= 100)], ok[(k >= 5) & (k <= 100)])
    assert result.summary["links"][0]["dropped_by_fault"] == 30
    again = run(copy.deepcopy(sc))
    assert np.array_equal(again.rows, result.rows)  # the noise is seeded from the scenario


def test_a_link_change_applies_to_samples_sent_from_then_on():
    sc = ramp_scenario(delay=0.05)
    sc["events"] = [{"at": 2.0, "link": {"connection": "src.y -> rx0.u[1]", "delay": 0.2}},
                    {"at": 3.0, "link": {"connection": 0, "delay": 0.05}}]
    result = run(sc)
    k, j = samples(result)
    assert np.all(j[(k >= 5) & (k <= 205)] == k[(k >= 5) & (k <= 205)] - 5)
    assert np.all(j[(k > 205) & (k <= 220)] == 200)  # nothing newer arrives until the first slow sample
    assert np.all(j[(k > 220) & (k <= 300)] == k[(k > 220) & (k <= 300)] - 20)
    # shortening the delay: the newer samples overtake those still in flight, which in-order delivery drops
    assert np.all(j[k >= 306] == k[k >= 306] - 5) and np.all(np.diff(j) >= 0)


def test_a_channel_change_beyond_its_max_delay_is_refused():
    sc = ramp_scenario({"delay": 0.05})
    sc["events"] = [{"at": 2.0, "link": {"connection": 0, "delay": 0.2}}]
    with pytest.raises(UserError, match="above the channel's max_delay 0.05 s; raise max_delay"):
        orchestrator.run(sc)


# ---------------------------------------------------------------------- libcosim's scenario files
def test_a_libcosim_scenario_file_drives_the_same_events(tmp_path):
    (tmp_path / "scenario.json").write_text(json.dumps({
        "description": "bias then reset", "defaults": {"model": "src", "variable": "y", "action": "bias"},
        "events": [{"time": 1.0, "value": 2.0}, {"time": 2.0, "action": "override", "value": -3.0},
                   {"time": 3.0, "action": "reset"}], "end": 4.0}))
    sc = ramp_scenario(delay=0.0)
    sc["events_file"] = "scenario.json"
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(sc))
    from_file = orchestrator.run(path)
    ours = ramp_scenario(delay=0.0)
    ours["events"] = [{"at": 1.0, "bias": {"src.y": 2.0}}, {"at": 2.0, "override": {"src.y": -3.0}},
                      {"at": 3.0, "reset": ["src.y"]}]
    assert np.array_equal(from_file.rows, run(ours).rows)
    assert len(from_file.summary["events"]) == 3


# ---------------------------------------------------------------------- errors
@pytest.mark.parametrize("event, message", [
    ({"at": -1.0, "stop": True}, "before the run starts"),
    ({"at": 1.0}, "the event does nothing"),
    ({"at": 1.0, "when": "src.y > 1", "stop": True}, "either at"),
    ({"when": "src.y >> 1", "stop": True}, "expected SIGNAL OP NUMBER"),
    ({"when": "src.y > 1.2.3", "stop": True}, "expected SIGNAL OP NUMBER"),
    ({"when": "rx0.u[1] > 1", "stop": True}, "expected output"),
    ({"when": "src.yy > 1", "stop": True}, "did you mean 'y'"),
    ({"at": 1.0, "fault": {"connection": 3, "kind": "stuck"}}, "connection 3 does not exist"),
    ({"at": 1.0, "fault": {"connection": "src.y -> rx1.u[1]", "kind": "stuck"}}, "no connection"),
    ({"at": 1.0, "fault": {"connection": 0, "kind": "bias"}}, "a bias fault needs value"),
    ({"at": 1.0, "link": {"delay": 0.1}}, "name either connection"),
])
def test_bad_events_are_clear_errors(tmp_path, capsys, event, message):
    from orchestrator.cli import main

    sc = ramp_scenario(delay=0.0)
    sc["events"] = [event]
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(sc))
    code = main(["run", str(path), "--out", str(tmp_path / "o")])  # in this process: a traceback would raise here
    err = capsys.readouterr().err
    assert code == 2 and message in err and "bad.yaml" in err, err
    assert "Traceback" not in err


def test_one_libcosim_scenario_file_drives_libcosim_and_this_master_alike(tmp_path):
    """The same JSON file, given to libcosim's scenario manager on the OSP export and to this master as
    events_file (under Jacobi, the algorithm libcosim steps): the same values at every step."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver

    from orchestrator.cli import main as cli

    sc = ramp_scenario(delay=0.0, stop=4.0, algorithm="jacobi")
    sc["record"]["variables"] = ["src.y", "rx0.u[1]", "rx0.y[1]"]
    (tmp_path / "ev.json").write_text(json.dumps({
        "description": "bias, override, reset", "defaults": {"model": "src", "variable": "y"},
        "events": [{"time": 1.0, "action": "bias", "value": 2.0}, {"time": 2.0, "action": "override", "value": -3.0},
                   {"time": 3.0, "action": "reset"}], "end": 4.0}))
    plain = tmp_path / "plain.yaml"
    plain.write_text(yaml.safe_dump(sc))
    assert cli(["export", str(plain), str(tmp_path / "osp"), "--format", "osp"]) == 0
    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_osp_config_file(str(tmp_path / "osp" / "OspSystemStructure.xml"))
    observer = CosimObserver.create_time_series(buffer_size=500)
    ex.add_observer(observer)
    manipulator = CosimManipulator.create_scenario_manager()
    ex.add_manipulator(manipulator)
    assert ex.load_scenario(manipulator, str(tmp_path / "ev.json"))
    signals = [("src", "y"), ("rx0", "u[1]"), ("rx0", "y[1]")]
    index = {n: ex.slave_index_from_instance_name(n) for n, _ in signals}
    refs = {n: {(v.name.decode() if isinstance(v.name, bytes) else v.name): v.reference
                for v in ex.slave_variables(i)} for n, i in index.items()}
    for n, v in signals:
        assert observer.start_time_series(index[n], refs[n][v], CosimVariableType.REAL)
    assert ex.step(401)
    theirs = np.column_stack([np.asarray(observer.time_series_real_samples(index[n], refs[n][v], 0, 450)[2][:401])
                              for n, v in signals])
    sc["events_file"] = "ev.json"
    with_events = tmp_path / "events.yaml"
    with_events.write_text(yaml.safe_dump(sc))
    ours = orchestrator.run(with_events).rows[:, 1:]
    assert ours.shape == theirs.shape == (401, 3)
    assert np.abs(ours - theirs).max() <= 1e-12
    assert ours[150, 0] == pytest.approx(3.5) and ours[250, 0] == -3.0  # the events acted


def test_the_time_plots_mark_the_events(tmp_path):
    from orchestrator.analysis.plots import EVENT, make_figures

    out = tmp_path / "freeze"
    result = orchestrator.run(ROOT / "scenarios/chapter3/section_3_4_hover_vicon_freeze.yaml", set={"stop_time": 8.5},
                              out=out)
    assert result.outcome.status == "completed" and len(result.summary["events"]) == 1
    figures = make_figures(out, only=["positions"])
    fig = next(iter(figures.values()))
    for ax in fig.axes:
        marks = [line for line in ax.get_lines() if line.get_linestyle() == EVENT["linestyle"]
                 and line.get_color() == EVENT["color"]]
        assert len(marks) == 1 and list(marks[0].get_xdata()) == [8.0, 8.0]
    assert "Vicon position freezes" in " ".join(t.get_text() for t in fig.axes[0].texts)
    # a run that died keeps events.csv, written as the events fired; the markers come from it
    summary = json.loads((out / "summary.json").read_text())
    summary.pop("events")
    (out / "summary.json").write_text(json.dumps(summary))
    fig = next(iter(make_figures(out, only=["positions"]).values()))
    assert "Vicon position freezes" in " ".join(t.get_text() for t in fig.axes[0].texts)


# ---------------------------------------------------------------------- found in review
def test_a_condition_sees_a_slow_output_as_published_whether_or_not_it_is_recorded():
    def stop_time(record_it: bool) -> float:
        sc = ramp_scenario(delay=0.0)
        sc["components"]["src"]["step"] = 0.1
        if record_it:
            sc["record"]["variables"].append("src.y")
        sc["events"] = [{"when": "src.y > 0.5", "stop": True}]
        return run(sc).outcome.time
    assert stop_time(False) == stop_time(True) == pytest.approx(0.6)


def test_a_repeating_event_fires_at_the_first_point_after_each_exact_multiple():
    sc = ramp_scenario(delay=0.0, stop=0.6)
    sc["events"] = [{"at": 0.5, "repeat": 0.015, "reset": ["rx0.u[1]"]}]
    times = [round(e["time"], 9) for e in run(sc).summary["events"]]
    assert times == [0.5, 0.52, 0.53, 0.55, 0.56, 0.58, 0.59]


def test_stuck_on_a_slow_receiver_keeps_the_value_it_last_read():
    sc = ramp_scenario(delay=0.05)
    sc["components"]["rx0"]["step"] = 0.05
    sc["events"] = [{"at": 1.0, "fault": {"connection": 0, "kind": "stuck", "duration": 0.5}}]
    result = run(sc)
    k, u = np.rint(result.rows[:, 0] / H).astype(int), result.rows[:, 1]
    assert u[100] == pytest.approx(0.91)  # read in its step from 0.95 (the sample of 0.91)
    assert np.all(u[(k > 100) & (k <= 150)] == u[100])


def test_integer_and_boolean_signals_in_conditions_and_faults(write_scenario, tmp_path):
    from orchestrator.fmi.build import build_fmu

    probe = build_fmu(ROOT / "tests" / "fmu_sources" / "discrete_probe_fmu.py").path
    base = f"""
stop_time: 0.2
base_step: 0.01
components:
  a: {{fmu: {probe}}}
  b: {{fmu: {probe}}}
connections:
  - {{from: a.parity, to: b.b_in, delay: 0.03}}
"""
    # a condition on an Integer output no connection reads (it is given a channel of its own)
    stop = write_scenario(base + "events:\n  - {when: 'b.steps > 5', stop: true}\n", "stop.yaml")
    result = orchestrator.run(stop)
    assert result.outcome.status == "stopped" and result.summary["events"][0]["step"] == 6
    bias = write_scenario(base + "events:\n  - {at: 0.1, fault: {connection: 0, kind: bias, value: 1}}\n",
                          "bias.yaml")
    with pytest.raises(UserError, match="carries Boolean values; use stuck or dropout"):
        orchestrator.run(bias)
