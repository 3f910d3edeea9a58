"""Results a user can trust at a glance (issue 23, items 1-3): inputs recorded at the row they are applied, one
rule for off-grid delays, and a verdict (tracking error, distance, tilt, divergence criteria) in every run."""
import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import orchestrator
from orchestrator.errors import UserError
from tests.helpers import run_cli

ROOT = Path(__file__).resolve().parent.parent
SCALAR = ROOT / "scenarios" / "validation" / "scalar_delay_stable.yaml"
HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
K = -2.0  # the scalar loop's feedback gain: u = K x(t - D)
H = 0.01  # its base step


def _scalar(delay=None, channel=None, stop_time=3.0, plant_step=None, rounding=None) -> dict:
    raw = yaml.safe_load(SCALAR.read_text())
    raw["stop_time"] = stop_time
    raw["record"]["variables"] = ["plant.x[1]", "plant.u[1]"]
    link = raw["connections"][1]
    if channel is not None:
        del link["delay"]
        link["channel"] = channel
    elif delay is not None:
        link["delay"] = delay
    if plant_step is not None:
        raw["components"]["plant"]["step"] = plant_step
    if rounding is not None:
        raw["delay_rounding"] = rounding
    return raw


def _csv_columns(folder: Path) -> dict[str, np.ndarray]:
    with open(folder / "timeseries.csv", newline="") as f:
        rows = list(csv.reader(f))
    data = np.array(rows[1:], dtype=float)
    return {name: data[:, i] for i, name in enumerate(rows[0])}


def _expected_u(x: np.ndarray, steps: int) -> np.ndarray:
    """u(t) = K x(t - D) on the grid, with the connection's initial 0 before the first sample arrives."""
    return np.concatenate([np.zeros(steps), K * x[: len(x) - steps]]) if steps else K * x


# ---------------------------------------------------------------------- item 2: inputs at the row they apply
@pytest.mark.parametrize("delay_steps", [0, 100])
def test_recorded_input_is_the_value_applied_from_that_row(tmp_path, delay_steps):
    """From timeseries.csv alone: u(t) = K x(t - D) at every row, exactly (the CSV has 17 digits)."""
    result = orchestrator.run(_scalar(delay=delay_steps * H), out=tmp_path / "run")
    assert result.outcome.status == "completed"
    cols = _csv_columns(tmp_path / "run")
    x, u = cols["plant.x[1]"], cols["plant.u[1]"]
    assert np.array_equal(u, _expected_u(x, delay_steps))
    if delay_steps:  # applied from t = D = 1.00 s, so the row at 1.00 shows it (not 1.01)
        first = cols["time"][np.flatnonzero(u)[0]]
        assert first == pytest.approx(1.0, abs=1e-12)


def test_recorded_input_at_t0_is_what_the_plant_integrated():
    """Without delay the plant integrates x' = -x + u with u = K x(0) = -2 over the first step: the row at t = 0
    shows -2, and x(h) is that held input's exact solution -2 + 3 e^-h."""
    result = orchestrator.run(_scalar(delay=0.0))
    u, x = result["plant.u[1]"], result["plant.x[1]"]
    assert u[0] == K * x[0] == -2.0
    assert x[1] == pytest.approx(-2.0 + 3.0 * math.exp(-H), rel=1e-12)


def test_slow_receiver_records_the_input_held_over_its_step():
    """A plant stepped every 3 base steps holds the input it got at the start of its step over all three rows."""
    result = orchestrator.run(_scalar(delay=0.0, plant_step=3 * H))
    u, x = result["plant.u[1]"], result["plant.x[1]"]
    held = np.repeat(K * x[::3], 3)[: len(u)]
    assert np.array_equal(u, held)


@pytest.mark.parametrize("write", [False, True])
def test_input_through_a_channel_is_recorded_where_applied(tmp_path, write):
    """A channel's link computes a row only in the step that applies it: still u(t) = K x(t - d) at every row,
    across the recorder's blocks and at the last row (a table delay of 0.25 s)."""
    channel = {"delay": {"table": [[0.0, 0.25]]}}
    raw = _scalar(channel=channel, stop_time=12.0)
    result = orchestrator.run(raw, out=tmp_path / "run" if write else None)
    assert result.outcome.status == "completed"
    cols = _csv_columns(tmp_path / "run") if write else {"plant.x[1]": result["plant.x[1]"],
                                                          "plant.u[1]": result["plant.u[1]"]}
    assert np.array_equal(cols["plant.u[1]"], _expected_u(cols["plant.x[1]"], 25))


# ---------------------------------------------------------------------- item 3: one rule for off-grid delays
@pytest.mark.parametrize("channel, key", [
    ({"delay": {"table": [[0.0, 0.1], [1.0, 0.123]]}}, r"connections\[1\]\.channel\.delay\.table\[1\]\[1\]"),
    ({"delay": {"sawtooth": {"low": 0.1, "high": 0.3, "period": 0.205}}},
     r"connections\[1\]\.channel\.delay\.sawtooth\.period"),
    ({"delay": 0.123}, r"connections\[1\]\.channel\.delay"),
])
def test_off_grid_channel_delay_is_an_error_naming_the_key(channel, key):
    with pytest.raises(UserError, match=key + r".*not a multiple of base_step 0.01 s.*delay_rounding: nearest"):
        orchestrator.run(_scalar(channel=channel))


def test_off_grid_table_delay_with_nearest_rounding_acts_rounded_and_is_reported():
    """0.123 s rounds to 0.12 s (as a plain delay does), acts so, and summary.json gives the largest rounding."""
    result = orchestrator.run(_scalar(channel={"delay": {"table": [[0.0, 0.123]]}}, rounding="nearest"))
    assert np.array_equal(result["plant.u[1]"], _expected_u(result["plant.x[1]"], 12))
    report = result.summary["delay_rounding"]
    assert report["mode"] == "nearest"
    assert report["largest_s"] == pytest.approx(0.003, abs=1e-12)
    assert [r["key"] for r in report["rounded"]] == ["connections.1.channel.delay.table.0.1"]


def test_plain_delay_rounding_is_in_the_same_report():
    result = orchestrator.run(_scalar(delay=1.004, rounding="nearest"))
    report = result.summary["delay_rounding"]
    assert report["rounded"][0]["used_s"] == pytest.approx(1.0)
    assert report["largest_s"] == pytest.approx(0.004, abs=1e-12)


def test_sawtooth_period_rounded_gives_one_hold():
    """A period of 0.207 s, rounded to 0.21 s: the receiver's held sample ages by the same saw every period."""
    result = orchestrator.run(_scalar(channel={"delay": {"sawtooth": {"low": 0.1, "high": 0.31,
                                                                     "period": 0.207}}}, rounding="nearest"))
    assert result.summary["delay_rounding"]["rounded"][0]["used_s"] == pytest.approx(0.21)
    x, u = result["plant.x[1]"], result["plant.u[1]"]
    # the age of the sample applied at each row, from the recording: u(t_m) = K x(t_m - age_m)
    ages = [next(a for a in range(0, 40) if m - a >= 0 and u[m] == K * x[m - a]) for m in range(40, 250)]
    assert set(np.diff(np.flatnonzero(np.diff(ages) < 0))) == {21}  # the saw drops every 21 rows, always


# ---------------------------------------------------------------------- item 1: a verdict in every run
def _hover(**changes) -> dict:
    raw = yaml.safe_load(HOVER.read_text())
    raw.update(changes)
    return raw


def _tilt_deg(roll, pitch):
    return np.degrees(np.arccos(np.cos(roll) * np.cos(pitch)))


def test_hover_verdict_agrees_with_its_own_recording():
    """Final tracking error, largest distance and tilt from every base step; the recording (every 10th step)
    gives the same final value and bounds the extremes from below (the distance at t = 0 is sqrt(2.16) m)."""
    raw = _hover(stop_time=3.0)
    raw.pop("divergence", None)
    result = orchestrator.run(raw)
    v = result.summary["verdict"]
    p = np.column_stack([result[f"plant.p[{i}]"] for i in (1, 2, 3)])
    p_d = np.column_stack([result[f"ref.p_d[{i}]"] for i in (1, 2, 3)])
    distance = np.linalg.norm(p - p_d, axis=1)
    tilt = _tilt_deg(result["plant.eta[1]"], result["plant.eta[2]"])
    assert v["final_tracking_error_m"] == pytest.approx(distance[-1], rel=1e-12)
    assert v["max_distance_m"] == pytest.approx(math.sqrt(2.16), rel=1e-12) and v["max_distance_at_s"] == 0.0
    assert tilt.max() <= v["max_tilt_deg"] <= tilt.max() * 1.01
    assert v["min_height_m"] == pytest.approx(0.8) and v["criteria"] is None


def test_tilt_criterion_ends_the_run_at_the_first_step_beyond_it():
    """divergence.tilt of 2 deg on the hover (which reaches 3.45 deg): diverged at the first base step whose
    recorded tilt exceeds 2 deg, the rows up to then kept."""
    free = _hover(stop_time=1.0, record={"interval": 0.001, "variables": ["plant.eta"]})
    free.pop("divergence", None)
    reference = orchestrator.run(free)
    tilt = _tilt_deg(reference["plant.eta[1]"], reference["plant.eta[2]"])
    first = reference.time[np.flatnonzero(tilt > 2.0)[0]]
    result = orchestrator.run({**free, "divergence": {"tilt": 2.0}})
    assert result.outcome.status == "diverged"
    assert result.outcome.time == pytest.approx(first, abs=1e-12)
    assert "divergence.tilt 2 deg" in result.outcome.reason and result.outcome.component == "plant"
    assert result.time[-1] >= first


def test_jacobi_hover_falls_and_ends_diverged(tmp_path):
    """The shipped Section 3.4 hover under Jacobi falls (204 m in 20 s without a criterion): its criterion ends
    it as diverged, exit 1, with the reason, the verdict and the rows recorded so far."""
    out = tmp_path / "jacobi"
    proc = run_cli("run", str(HOVER), "--set", "algorithm=jacobi", "--out", str(out))
    assert proc.returncode == 1, proc.stderr
    assert "diverged" in proc.stdout.splitlines()[0] and "largest tilt" in proc.stdout.splitlines()[0]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"]["status"] == "diverged"
    assert "divergence." in summary["outcome"]["reason"]
    assert summary["outcome"]["time_s"] < 20.0
    assert len(_csv_columns(out)["time"]) > 1


def test_delay_typed_in_milliseconds_warns_and_ends_diverged(tmp_path):
    """A position measurement delay of 50 (meant as ms) on the shipped hover: a warning that delays are in
    seconds (stderr and summary.json), and the vehicle, flying blind, ends diverged rather than completed."""
    raw = yaml.safe_load(HOVER.read_text())
    link = next(c for c in raw["connections"] if c["from"] == "plant.p")
    link["delay"] = 50
    scenario = tmp_path / "hover_ms.yaml"
    scenario.write_text(yaml.safe_dump(raw))
    proc = run_cli("run", str(scenario), "--out", str(tmp_path / "out"))
    assert proc.returncode == 1
    assert "warning: connections[0] (plant.p -> outer.p): the delay of 50 s is 250% of the run" in proc.stderr
    assert "delays are in seconds" in proc.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["outcome"]["status"] == "diverged"
    assert any("delays are in seconds" in w for w in summary["warnings"])


@pytest.mark.parametrize("delay, stop_time, warned", [(4.0, 40.0, False), (10.0, 40.0, True), (5.5, 100.0, True)])
def test_channel_delay_share_and_plausibility_warnings(delay, stop_time, warned):
    """A channel delay of at least 25 % of the run (10 s of 40 s) or above 5 s warns; 4 s of 40 s does not."""
    raw = _scalar(channel={"delay": {"table": [[0.0, 1.0], [2.0, delay]]}}, stop_time=stop_time)
    system = orchestrator.load(raw)
    from orchestrator.scenario.system import resolve
    warnings = resolve(system).warnings
    assert bool(warnings) == warned
    if warned:
        assert warnings[0].startswith(f"connections[1] (feedback.y[1] -> plant.u[1]): the channel delay (max_delay) "
                                      f"of {delay:g} s is") and "delays are in seconds" in warnings[0]


def test_no_verdict_without_a_quadrotor():
    result = orchestrator.run(_scalar())
    assert result.outcome.status == "completed" and "verdict" not in result.summary


def test_divergence_needs_a_quadrotor_and_valid_values():
    with pytest.raises(UserError, match=r"divergence: divergence criteria judge a quadrotor flight.*has 0 and 0"):
        orchestrator.run({**_scalar(), "divergence": {"distance": 1.0}})
    with pytest.raises(UserError, match=r"divergence\.tilt"):
        orchestrator.load(_hover(divergence={"tilt": -5.0}))
    with pytest.raises(UserError, match=r"divergence.*at least one of distance"):
        orchestrator.load(_hover(divergence={}))
    with pytest.raises(UserError, match=r"divergence.*height"):
        orchestrator.load(_hover(divergence={"height": 1.0}))


def test_every_shipped_quadrotor_scenario_has_a_divergence_criterion():
    """Every shipped scenario that flies a QuadrotorPlant after a Reference (read from the file, not resolved:
    resolving loads every FMU) carries all three criteria."""
    from orchestrator.scenario.schema import load_document

    judged = 0
    for path in sorted((ROOT / "scenarios").glob("chapter*/*.yaml")):
        raw, _, _ = load_document(path)  # a variant's components are in its base
        kinds = [c.get("fmu") for c in raw["components"].values()]
        if kinds.count("QuadrotorPlant") == 1 and kinds.count("Reference") == 1:
            judged += 1
            c = raw.get("divergence") or {}
            assert all(isinstance(c.get(k), (int, float)) for k in ("distance", "tilt", "ground")), path.name
    assert judged >= 30


def test_set_changes_one_criterion_or_removes_them():
    loaded = orchestrator.load(HOVER, set=["divergence.tilt=45"])
    assert loaded.spec.divergence.tilt == 45.0 and loaded.spec.divergence.distance == 3.0
    assert orchestrator.load(HOVER, set=["divergence=null"]).spec.divergence is None
    with pytest.raises(UserError, match=r"divergence.*height"):
        orchestrator.load(HOVER, set=["divergence.height=1"])


def test_input_from_a_table_is_recorded_as_the_table_at_that_row(tmp_path):
    """inputs_from a ramp u = t: the row at t shows t (the value applied over the step from t), not t - h."""
    (tmp_path / "ramp.csv").write_text('time,"u[1]"\n0.0,0.0\n1.0,1.0\n')
    raw = _scalar(delay=0.0, stop_time=1.0)
    raw["connections"] = [raw["connections"][0]]
    raw["components"]["plant"]["inputs_from"] = str(tmp_path / "ramp.csv")
    result = orchestrator.run(raw)
    assert result["plant.u[1]"] == pytest.approx(result.time, abs=1e-12)
