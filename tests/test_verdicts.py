"""Results a user can trust at a glance (issue 23, items 1-3): inputs recorded at the row they are applied, one
rule for off-grid delays, and a verdict (tracking error, distance, tilt, divergence criteria) in every run."""
import csv
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import orchestrator
from orchestrator.errors import UserError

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
