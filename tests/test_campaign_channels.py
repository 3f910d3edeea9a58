"""Campaigns over channel parameters (issue 14 §3): the delay search on a link with a channel, a search over a
channel parameter (the loss rate) instead of the delay, Monte-Carlo repetitions over seeds, the margin-versus-loss
report, kill -9 and resume.

The loop is the scalar validation system of Section 4.2.2, x' = -x - 2 x(t - D), with the delayed connection
feedback.y -> plant.u going over a named channel "radio" (Bernoulli loss, the receiver holding the last value
received). The independent expectation: on the 10 ms grid the age of the held value is D + h G, G the number of
packets lost in a row before it, geometric with P(G = g) = (1 - p) p^g. The losses that decide G at time t are of
packets sent after t - D - h G, independent of x(t - D - h G) (which depends only on packets sent before
t - 2D - ...), so the mean E[x] obeys x' = -x - 2 sum_g P(G = g) x(t - D - h g) exactly: characteristic equation
s + 1 + 2 e^{-sD} (1 - p) / (1 - p e^{-sh}) = 0. Its crossing, less the hold's h/2 (the master's zero-order
hold, as in the validation campaign), is the margin the sample paths must show on the grid.
"""
import math
import random
import re
import sqlite3
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from tests.conftest import ROOT
from tests.helpers import campaign_cli, kill9_campaign_after, read_csv

SCALAR = ROOT / "scenarios" / "validation" / "scalar_delay_stable.yaml"
H = 0.01  # base step = delay grid
LOSS_RATES = [0.0, 0.5, 0.8]
STABILITY = """stability:
  signals: ["plant.x[1]"]
  diverge_above: 10.0
  window: 10.0
  bound: 1.0
  growth: 1.0
  growth_stop: {factor: 1.1, windows: 2, window: 2.5, after: 5.0}
"""


def mean_margin(p: float) -> float:
    """The delay D at which the mean loop's characteristic equation (module docstring) first has a root on the
    imaginary axis, less the hold h/2: the margin in base delay at Bernoulli loss rate p."""
    kernel = lambda w: (1 - p) / (1 - p * np.exp(-1j * w * H))  # noqa: E731
    w = brentq(lambda w: 2 * abs(kernel(w)) - abs(1 + 1j * w), 0.1, 5.0)  # |e^{-iwD}| = 1
    phase = np.angle(-(1 + 1j * w) / 2 / kernel(w))  # e^{-iwD} = -(1 + iw) / (2 K(iw))
    return (-phase) % (2 * math.pi) / w - H / 2


def report_files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((folder / "report").iterdir())}


def store_rows(folder: Path) -> list[tuple]:
    conn = sqlite3.connect(f"file:{folder / 'campaign.sqlite'}?mode=ro", uri=True)
    try:
        return conn.execute("SELECT variation, delay_units, repetition, verdict FROM runs ORDER BY 1, 2, 3").fetchall()
    finally:
        conn.close()


@pytest.fixture(scope="module")
def radio(tmp_path_factory):
    """The scalar scenario with its delayed connection over the named channel radio (1.0 s, no loss)."""
    text = SCALAR.read_text()
    assert "    delay: 1.0\n    initial: 0.0" in text
    text = text.replace("    delay: 1.0\n    initial: 0.0", "    channel: radio\n    initial: 0.0")
    text = text.replace("connections:\n", "channels:\n  radio: {delay: 1.0, loss: {model: bernoulli, rate: 0.0}}\n"
                                          "\nconnections:\n", 1)
    folder = tmp_path_factory.mktemp("radio")
    path = folder / "scalar_radio.yaml"
    path.write_text(text)
    return path


def write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def loss_sweep(radio):
    """Margin in base delay against the loss rate, and the same search on the plain-delay scenario."""
    folder = radio.parent
    sweep = write(folder, "sweep.yaml", f"""
name: scalar-margin-vs-loss
scenario: {radio}
set: {{stop_time: 60.0}}
delay: {{links: [1], range: [0.0, 2.0], tolerance: 0.001}}
variations:
  grid:
    channels.radio.loss.rate: {LOSS_RATES}
{STABILITY}""")
    plain = write(folder, "plain.yaml", f"""
name: scalar-plain
scenario: {SCALAR}
set: {{stop_time: 60.0}}
delay: {{links: [1], range: [0.0, 2.0], tolerance: 0.001}}
{STABILITY}""")
    outs = {}
    for name, campaign in (("sweep", sweep), ("plain", plain)):
        outs[name] = folder / f"out_{name}"
        res = campaign_cli("campaign", "run", campaign, "--out", outs[name], "--workers", 2, "--no-progress")
        assert res.returncode == 0, res.stdout + res.stderr
    return outs["sweep"], outs["plain"]


@pytest.mark.slow
def test_margin_in_base_delay_versus_loss_rate(loss_sweep):
    sweep, plain = loss_sweep
    rows = {float(r["channels.radio.loss.rate"]): r for r in read_csv(sweep / "report" / "margins.csv")}
    (ref,) = read_csv(plain / "report" / "margins.csv")
    assert sorted(rows) == LOSS_RATES and all(r["status"] == "found" for r in rows.values())
    # no loss: the channel is the plain delay line, run for run (the same delays tried, the same verdicts)
    for key in ("margin_s", "bracket_lo_s", "bracket_hi_s", "total_latency_s", "runs", "n_stable", "n_undecided"):
        assert rows[0.0][key] == ref[key], key
    runs = read_csv(sweep / "report" / "runs.csv")
    strip = lambda r: {k: v for k, v in r.items() if k not in ("variation", "label")}  # noqa: E731
    assert [strip(r) for r in runs if r["variation"] == "0"] == [strip(r) for r in read_csv(plain / "report" /
                                                                                            "runs.csv")]
    for p, r in rows.items():
        margin, upper = float(r["margin_s"]), float(r["bracket_hi_s"])
        assert upper - margin == pytest.approx(H)
        expected = mean_margin(p)  # 1.2042, 1.1948, 1.1701 s
        assert margin <= expected + 0.002 and upper >= expected - 0.002, (p, margin, upper, expected)
    margins = [float(rows[p]["margin_s"]) for p in LOSS_RATES]
    assert margins == sorted(margins, reverse=True) and margins[-1] < margins[0]  # loss costs margin
    md = (sweep / "report" / "margins.md").read_text()
    assert "Varied delay: feedback.y[1] -> plant.u[1] (x1, the base delay of channel radio)" in md
    assert "Margin in delay against channels.radio.loss.rate:" in md
    assert "| 0.8 | found | 1.17 | 1.17 .. 1.18 |" in md
    assert (sweep / "report" / "margin_vs_channels_radio_loss_rate.png").stat().st_size > 10000


# ------------------------------------------------------------------------------------------ loss-rate search
@pytest.fixture(scope="module")
def monte_carlo(radio):
    """The largest loss rate at base delay 1.15 s, three seeds per value, two of three stable suffice."""
    campaign = write(radio.parent, "loss_search.yaml", f"""
name: scalar-loss-search
scenario: {radio}
set: {{stop_time: 60.0, channels.radio.delay: 1.15}}
search: {{parameter: channels.radio.loss.rate, range: [0.0, 0.95], tolerance: 0.05}}
repetitions: {{count: 3, stable_fraction: 0.6}}
{STABILITY}""")
    out = radio.parent / "out_loss_search"
    res = campaign_cli("campaign", "run", campaign, "--out", out, "--workers", 2, "--no-progress")
    assert res.returncode == 0, res.stdout + res.stderr
    return campaign, out, res


@pytest.mark.slow
def test_loss_rate_search_with_repetitions(monte_carlo):
    campaign, out, res = monte_carlo
    (row,) = read_csv(out / "report" / "margins.csv")
    assert row["status"] == "found" and row["repetitions"] == "3" and row["stable_fraction"] == "0.6"
    assert "margin_s" not in row and "total_latency_s" not in row  # a loss rate has no unit and no latency
    margin, upper = float(row["margin"]), float(row["bracket_hi"])
    # the mean loop at D = 1.15 s loses stability at p = 0.877 (mean_margin(p) = 1.15)
    critical = brentq(lambda p: mean_margin(p) - 1.15, 0.5, 0.94)
    assert margin <= critical <= upper, (margin, critical, upper)
    assert "base: found, margin 0.85, bracket [0.85, 0.9], 15 runs" in res.stdout
    # every value tried has all three repetitions stored, seeds 0, 1, 2
    stored = store_rows(out)
    values = sorted({u for _, u, _, _ in stored})
    assert len(stored) == 3 * len(values) == int(row["runs"])
    assert all(sorted(r for _, u2, r, _ in stored if u2 == u) == [0, 1, 2] for u in values)
    runs = read_csv(out / "report" / "runs.csv")
    assert {(r["repetition"], r["seed"]) for r in runs} == {("0", "0"), ("1", "1"), ("2", "2")}
    fractions = read_csv(out / "report" / "fractions.csv")
    assert [int(f["grid_index"]) for f in fractions] == values
    for f in fractions:
        n, k, frac = int(f["runs"]), int(f["n_stable"]), float(f["fraction_stable"])
        assert n == 3 and 0.0 <= frac <= 1.0 and frac == pytest.approx(k / n)
        assert f["counts_as"] == ("stable" if k >= 2 else "unstable")
        assert k == sum(1 for r in runs if r["grid_index"] == f["grid_index"] and r["verdict"] == "stable")
    at_margin = next(f for f in fractions if float(f["channels.radio.loss.rate"]) == margin)
    assert at_margin["counts_as"] == "stable" and float(row["fraction_stable_at_margin"]) == float(
        at_margin["fraction_stable"])
    assert next(f for f in fractions if float(f["channels.radio.loss.rate"]) == upper)["counts_as"] == "unstable"
    md = (out / "report" / "margins.md").read_text()
    assert "# Margins in channels.radio.loss.rate: scalar-loss-search" in md
    assert "Each value runs 3 times (seeds 0 .. 2" in md
    assert "Fraction of stable repetitions per channels.radio.loss.rate tried" in md
    assert (out / "report" / "fraction_stable.png").stat().st_size > 10000


@pytest.mark.slow
def test_kill9_mid_campaign_and_resume(monte_carlo, tmp_path):
    campaign, ref_out, _ = monte_carlo
    total = len(store_rows(ref_out))
    out = tmp_path / "killed"
    target = random.Random().randint(1, total - 2)
    print(f"killing after {target} of {total} stored runs")
    at_kill = kill9_campaign_after(campaign, out, target)
    assert target <= at_kill < total
    before = store_rows(out)
    res = campaign_cli("campaign", "run", campaign, "--out", out, "--workers", 1, "--no-progress")
    assert res.returncode == 0, res.stdout + res.stderr
    assert f"resuming scalar-loss-search in {out}: {at_kill} runs stored" in res.stdout
    assert f"{total - at_kill} run(s) this time, {at_kill} stored before" in res.stdout  # nothing ran twice
    after = store_rows(out)
    assert set(before) <= set(after) and after == store_rows(ref_out)
    assert report_files(out) == report_files(ref_out)


@pytest.mark.slow
def test_a_version_1_store_is_resumed(loss_sweep, tmp_path):
    """A store written before repetitions existed (no repetition column) is migrated on resume: nothing runs
    again and the report is the same."""
    import shutil

    sweep, _ = loss_sweep
    out = tmp_path / "v1"
    shutil.copytree(sweep, out)
    conn = sqlite3.connect(out / "campaign.sqlite")
    cols = ("variation, delay_units, delay_s, verdict, status, reason, metrics, error, time_reached_s, stop_time_s, "
            "steps, wall_time_s, worker, session, finished_at")
    conn.executescript(f"""
        CREATE TABLE runs_v1 AS SELECT {cols} FROM runs; DROP TABLE runs; ALTER TABLE runs_v1 RENAME TO runs;
        UPDATE meta SET value = '1' WHERE key = 'schema_version';""")
    conn.close()
    res = campaign_cli("report", out)  # read as it is
    assert res.returncode == 0, res.stderr
    assert report_files(out) == report_files(sweep)
    res = campaign_cli("campaign", "run", sweep.parent / "sweep.yaml", "--out", out, "--workers", 1, "--no-progress")
    assert res.returncode == 0, res.stdout + res.stderr
    assert "0 run(s) this time, 24 stored before" in res.stdout
    assert report_files(out) == report_files(sweep)
    conn = sqlite3.connect(out / "campaign.sqlite")
    assert conn.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone() == ("2",)
    conn.close()


# ------------------------------------------------------------------------------------------ bad input
HEAD = """
scenario: {radio}
set: {{stop_time: 30.0}}
"""
DELAY = "delay: {links: [1], range: [0.0, 2.0], tolerance: 0.01}\n"
SEARCH = "search: {parameter: channels.radio.loss.rate, range: [0.0, 0.9], tolerance: 0.05}\n"
SHORT_STABILITY = 'stability: {signals: ["plant.x[1]"], diverge_above: 10.0, window: 5.0, bound: 1.0}\n'


@pytest.mark.parametrize("body,expected", [
    (DELAY + SEARCH, r"give either delay: .* or search: .*, not both"),
    ("", r"give either delay: .* or search: "),
    (SEARCH.replace("channels.radio.loss.rate", "channels.radio.loss..rate"),
     r"search\.parameter: 'channels.radio.loss..rate' is neither COMPONENT.PARAMETER"),
    (SEARCH + "variations:\n  grid:\n    channels.radio.loss.rate: [0.1, 0.2]\n",
     r"variations\.grid\.channels\.radio\.loss\.rate\[0\]: variation .*: channels.radio.loss.rate is what the "
     r"parameter search sets"),
    (DELAY + "variations:\n  grid:\n    channels.radio.delay: [0.5]\n",
     r"channels.radio.delay is what the delay search sets"),
    (DELAY.replace("links: [1]", "links: [1], SAWTOOTH"),
     r"channel 'radio' has a time-varying delay .*search: \{parameter: channels.radio.delay.sawtooth.high"),
    (DELAY.replace("tolerance: 0.01", "tolerance: 0.01, resolution: 0.005"),
     r"delay\.resolution: .* is not a multiple of the base step \(a channel delay is rounded up to it\) 0.01 s"),
    (SEARCH.replace("[0.0, 0.9]", "[0.0, 1.0]"),
     r"bad\.yaml:4: search\.range: variation base: at the high end of the range, 1: .*channels\.radio\.loss\.rate: "
     r"Input should be less than 1"),
    (SEARCH + "repetitions: 3\nset: {stop_time: 30.0, channels.radio.seed: 7}\n",
     r"repetitions: variation base: channel 'radio' has a seed of its own"),
])
def test_bad_channel_campaigns_exit_2(radio, tmp_path, capsys, body, expected):
    from orchestrator.cli.campaign import main

    if "SAWTOOTH" in body:  # the scenario's channel has a time-varying delay
        body = body.replace(", SAWTOOTH", "")
        radio = write(tmp_path, "sawtooth.yaml", radio.read_text().replace(
            "radio: {delay: 1.0,", "radio: {delay: {sawtooth: {low: 0.1, high: 0.3}},"))
    text = HEAD.format(radio=radio) + body + SHORT_STABILITY
    if "\nset:" in body:  # the case gives its own set:
        text = text.replace("set: {stop_time: 30.0}\n", "", 1)
    path = write(tmp_path, "bad.yaml", text)
    code = main(["campaign", "run", str(path), "--out", str(tmp_path / "out"), "--workers", "1", "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.startswith("orchestrator campaign run: error: ") and "Traceback" not in err
    assert re.search(expected, err), err
    assert not (tmp_path / "out").exists()



# ------------------------------------------------------------------------------------------ where the delay goes
def prepared_campaign(folder: Path, scenario_text: str, delay: str = DELAY):
    from orchestrator.campaign.spec import load_campaign, prepare

    scenario = write(folder, "scenario.yaml", scenario_text)
    return prepare(load_campaign(write(folder, "c.yaml", HEAD.format(radio=scenario) + delay + SHORT_STABILITY)))


def test_the_delay_search_sets_an_inline_channels_delay(tmp_path):
    from orchestrator.campaign.spec import build_scenario

    text = SCALAR.read_text().replace("    delay: 1.0\n", "    channel: {delay: 1.0, loss: {model: bernoulli, "
                                                           "rate: 0.3}}\n")
    prepared = prepared_campaign(tmp_path, text)
    spec = build_scenario(prepared.variations[0].base, 1.37).spec
    channel = spec.connections[1].channel
    assert channel.delay == 1.37 and channel.loss.rate == 0.3 and spec.connections[1].delay == 0.0
    assert prepared.variations[0].info["links"][0]["channel"] == "connection 1"


def test_a_channel_delay_is_on_the_base_step_not_the_receivers(radio, tmp_path):
    """The plant steps every 20 ms: a plain delay into it must be a multiple of 20 ms, a channel's delay only of
    the 10 ms base step (the link delivers on the base grid, the plant reads what it holds at its own steps)."""
    slow = "  plant:\n    fmu: LinearStateSpace\n    step: 0.02\n"
    plain = SCALAR.read_text().replace("  plant:\n    fmu: LinearStateSpace\n", slow)
    assert prepared_campaign(tmp_path, plain).variations[0].resolution == 0.02
    over_radio = radio.read_text().replace("  plant:\n    fmu: LinearStateSpace\n", slow)
    assert over_radio != radio.read_text()
    assert prepared_campaign(tmp_path, over_radio).variations[0].resolution == 0.01


def test_repetitions_refuse_a_component_seed_set_by_hand(tmp_path, capsys):
    from orchestrator.cli.campaign import main

    scenario = write(tmp_path, "noisy.yaml", """
stop_time: 5.0
base_step: 0.01
components:
  wind: {fmu: Wind, parameters: {seed: 11}}
  sink: {fmu: GainSum, parameters: {nu: 1, ny: 1, K: [[1.0]]}}
connections:
  - {from: "wind.uvw[1]", to: "sink.u[1]", channel: {delay: 0.1}}
record: {variables: ["sink.y[1]"]}
""")
    campaign = write(tmp_path, "c.yaml", f"""
scenario: {scenario}
delay: {{links: [0], range: [0.0, 1.0], tolerance: 0.1}}
repetitions: 3
stability: {{signals: ["sink.y[1]"], diverge_above: 1.0e6, window: 1.0, bound: 1.0e6}}
""")
    code = main(["campaign", "run", str(campaign), "--out", str(tmp_path / "out"), "--workers", "1", "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2 and "component 'wind' has its seed parameter set" in err, err
