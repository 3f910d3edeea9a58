"""Every YAML and Python snippet of the docs site is a real file under docs/snippets/, and each does what its
recipe says: the scenarios are loaded with the project's loader and flown for a short stop time (the API's
``set=``), and the property the recipe claims is checked against an expectation worked out independently (a
count in the summary, the recorded signals, the exact delay margin of the linear loop, a steady state by hand)."""
import csv
import math
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import numpy as np
import pytest
import yaml

import orchestrator
from tests.conftest import ROOT

DOCS = ROOT / "docs"
SNIPPETS = DOCS / "snippets"
# the loop e'' = -2 e(t - D) - 3 e'(t - D) of vicon_hover.yaml: s^2 + (3 s + 2) exp(-s D) = 0 crosses the
# imaginary axis at w^4 = 9 w^2 + 4, where w D = atan2(3 w, 2)
_W = math.sqrt((9 + math.sqrt(81 + 16)) / 2)
EXACT_MARGIN = math.atan2(3 * _W, 2) / _W  # 0.4420 s (orchestrator lmi margin --npsi 2 3)
INCLUDE = re.compile(r'--8<-- "([^":]+)(?::[^"]*)?"')


def _run(name: str, **overrides):
    return orchestrator.run(SNIPPETS / name, set=overrides)


def _link(result, connection: str) -> dict:
    return next(link for link in result.summary["links"] if link["connection"] == connection)


def _campaign(campaign: Path, out: Path, workers: int = 1) -> Path:
    res = subprocess.run([sys.executable, "-m", "orchestrator.cli.campaign", "campaign", "run", str(campaign),
                          "--out", str(out), "--workers", str(workers), "--no-progress"],
                         capture_output=True, text=True, env=os.environ.copy(), timeout=900)
    assert res.returncode == 0, res.stdout + res.stderr
    return out / "report"


def _csv(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# -------------------------------------------------------------------------------------------- the site's files

def test_every_included_snippet_exists_and_every_snippet_is_shown():
    pages = {p: p.read_text(encoding="utf-8") for p in DOCS.rglob("*.md")}
    included = {m.group(1) for text in pages.values() for m in INCLUDE.finditer(text)}
    assert included, "no page includes a snippet"
    for name in included:
        assert (SNIPPETS / name).is_file(), f"a page includes docs/snippets/{name}, which does not exist"
    for path in SNIPPETS.iterdir():
        assert path.name in included, f"docs/snippets/{path.name} is shown on no page"


@pytest.mark.parametrize("path", sorted(p.name for p in SNIPPETS.glob("*.yaml")
                                        if "base:" not in p.read_text() and "scenario:" not in p.read_text()))
def test_every_scenario_snippet_loads(path):
    loaded = orchestrator.load(SNIPPETS / path)
    assert loaded.spec.components


# -------------------------------------------------------------------------------------------- recipes

def test_lossy_vicon_link_drops_packets_and_the_hover_still_settles():
    result = _run("lossy_vicon_link.yaml", stop_time=10.0)
    assert result.outcome.status == "completed"
    position, velocity = _link(result, "plant.p -> outer.p"), _link(result, "plant.v -> outer.v")
    assert position["packets_sent"] == 1001  # 10 s at the plant's 10 ms step, and its initial output
    # 10 % asked; over 1001 packets in bursts of 3 the realised rate is within a few per cent of it
    assert 0.05 < position["loss_rate"] < 0.15 and position["packets_lost"] > 0
    assert position["longest_loss_burst"] > 1  # bursts, not independent losses
    assert position["packets_lost"] == velocity["packets_lost"]  # one radio: the same packets lost on both links
    assert position["delay_s"]["min"] == position["delay_s"]["max"] == 0.05
    error = np.hypot(result["plant.p[1]"] - result["ref.p_d[1]"], result["plant.p[2]"] - result["ref.p_d[2]"])
    assert error[-1] < 0.01 < error[0]


def test_slow_vicon_link_delivers_at_100_hz():
    result = _run("slow_vicon_link.yaml", stop_time=2.0)
    link = _link(result, "plant.p -> outer.p")
    assert link["packets_sent"] == 201  # 2 s at 100 Hz, and the initial output
    # the controller holds each sample for 10 base steps: its age is the delay plus 0 .. 9 ms, 4.5 ms on average
    assert link["mean_age_s"] == pytest.approx(0.02 + 0.0045, abs=2e-4)
    received = result["outer.p[1]"]
    changes = np.flatnonzero(np.diff(received)) + 1  # rows (1 ms apart) where the received position changed
    assert len(changes) > 50
    assert len(set(changes % 10)) == 1, "the received position changed between two 100 Hz samples"
    truth = result["plant.p[1]"]
    assert len(np.flatnonzero(np.diff(truth))) > 5 * len(changes)  # while the plant moves every millisecond


def test_sensor_fault_freezes_then_biases_the_position_the_controller_receives():
    result = _run("sensor_fault.yaml", stop_time=5.0)
    k, received, truth = np.round(result.time / 0.01), result["outer.p[1]"], result["plant.p[1]"]
    # a row at t holds the position the controller computed its output at t from: under Gauss-Seidel the one
    # delivered at t, so a fault from t0 for d seconds shows in the rows after t0 up to t0 + d
    before = k <= 100
    frozen = (k >= 100) & (k <= 200)
    biased = (k > 300) & (k <= 400)
    after = (k > 400) | ((k > 200) & (k <= 300))
    assert np.array_equal(received[before], truth[before])
    assert np.all(received[frozen] == received[frozen][0]) and np.ptp(truth[frozen]) > 0.01
    assert np.allclose(received[biased] - truth[biased], 0.1, atol=1e-12)
    assert np.array_equal(received[after], truth[after])
    fired = [event["description"] for event in result.summary["events"]]
    assert fired == ["Vicon markers lost", "Vicon calibration off by 10 cm in p1"]


def test_wind_gust_pushes_the_hover_off_by_the_drag_over_the_gain():
    result = _run("wind_gust.yaml")
    t = result.time
    assert np.all(result["wind.gust_velocity[1]"][t < 2.0] == 0.0)
    assert result["wind.gust_velocity[1]"][-1] == pytest.approx(3.0)
    # at rest in a steady 3 m/s wind the drag kappa W = 0.9 N is what u = -2 e balances: e = kappa W / (m 2)
    offset = result["plant.p[1]"][-1] - result["ref.p_d[1]"][-1]
    assert offset == pytest.approx(0.3 * 3.0 / (1.6 * 2.0), rel=0.01)
    assert abs(result["plant.v[1]"][-1]) < 1e-3


def test_remote_outer_loop_flies_the_same_bits_as_the_local_one():
    server = subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "serve", "OuterLoop", "--bind",
                               "127.0.0.1:0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              env=os.environ.copy())
    try:
        line = server.stdout.readline()
        address = re.search(r" at (tcp://\S+)", line)
        assert address, line + server.stderr.read()
        raw = yaml.safe_load((SNIPPETS / "remote_component.yaml").read_text())
        assert raw["components"]["outer"]["remote"] == "tcp://127.0.0.1:5555"  # what the recipe serves at
        raw["components"]["outer"]["remote"] = address.group(1)  # a free port: other tests may serve too
        raw["stop_time"] = 3.0
        remote = orchestrator.run(raw)
        local = _run("vicon_hover.yaml", stop_time=3.0)
        assert remote.outcome.status == local.outcome.status == "completed"
        assert remote.summary["remote"]  # it was stepped remotely
        assert np.array_equal(remote.rows, local.rows)
    finally:
        server.terminate()
        server.wait(30)
        server.stdout.close()
        server.stderr.close()


def test_export_recipe_writes_delay_lines_for_libcosim(tmp_path):
    from orchestrator.cli import main

    out = tmp_path / "osp"
    assert main(["export", "scenarios/chapter4/section_4_5_1_known_delay_predictor.yaml", "--format", "osp",
                 str(out)]) == 0
    root = ElementTree.parse(out / "OspSystemStructure.xml").getroot()
    names = [s.get("name") for s in root.iter() if s.tag.endswith("Simulator")]
    delay_lines = [n for n in names if n.startswith("delay_")]
    assert len(delay_lines) == 2  # the two 0.2 s Vicon links
    assert {"plant", "outer", "pred", "ref"} <= set(names)


@pytest.mark.slow
def test_libcosim_snippet_gives_this_masters_jacobi_positions(tmp_path):
    from orchestrator.cli import main

    scenario = "scenarios/chapter4/section_4_5_1_known_delay_predictor.yaml"
    assert main(["export", scenario, "--format", "osp", str(tmp_path / "osp")]) == 0
    res = subprocess.run([sys.executable, str(SNIPPETS / "run_osp_export.py"), str(tmp_path / "osp"), "2.0"],
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-2000:]
    libcosim = np.array([float(x) for x in res.stdout.split()])
    ours = orchestrator.run(ROOT / scenario, set={"stop_time": 2.0, "algorithm": "jacobi"})
    expected = np.array([ours[f"plant.p[{i}]"][-1] for i in (1, 2, 3)])
    assert np.abs(libcosim - expected).max() <= 1e-9
    assert abs(expected[2] - ours["plant.p[3]"][0]) > 0.1  # the vehicle moved


# -------------------------------------------------------------------------------------------- campaigns

@pytest.mark.slow
def test_delay_margin_campaign_brackets_the_exact_margin(tmp_path):
    report = _campaign(SNIPPETS / "delay_margin_campaign.yaml", tmp_path / "margin")
    (row,) = _csv(report / "margins.csv")
    assert row["status"] == "found" and row["monotone"] == "yes"
    hold = float(row["hold_s"])  # the 10 ms sample-and-hold adds half a step of latency
    resolution = float(row["resolution_s"])
    assert float(row["bracket_lo_s"]) + hold - resolution <= EXACT_MARGIN <= float(row["bracket_hi_s"]) + hold
    assert float(row["theory_exact_linear_s"]) == pytest.approx(EXACT_MARGIN, abs=5e-5)


def test_too_loose_criterion_overstates_the_margin_with_runs_that_diverge(tmp_path):
    report = _campaign(SNIPPETS / "too_loose_criterion.yaml", tmp_path / "loose")
    (row,) = _csv(report / "margins.csv")
    loose = float(row["margin_s"])
    assert loose > EXACT_MARGIN + 0.02  # the page's point: the criterion calls unstable delays stable
    stable_above = [r for r in _csv(report / "runs.csv")
                    if r["verdict"] == "stable" and float(r["delay_s"]) > EXACT_MARGIN]
    assert stable_above and all(float(r["growth_ratio"]) > 1.0 for r in stable_above)  # growing, yet "stable"
    # flown longer, the delay the loose criterion accepted diverges
    raw = yaml.safe_load((SNIPPETS / "vicon_hover.yaml").read_text())
    for connection in raw["connections"][:2]:
        connection["delay"] = loose
    result = orchestrator.run(raw, set={"stop_time": 20.0})
    assert result.outcome.status == "diverged"


@pytest.mark.slow
def test_monte_carlo_campaign_counts_seeds_and_fractions(tmp_path):
    report = _campaign(SNIPPETS / "monte_carlo_campaign.yaml", tmp_path / "mc", workers=2)
    fractions = _csv(report / "fractions.csv")
    assert fractions
    for row in fractions:
        assert int(row["runs"]) == 8
        assert row["counts_as"] == ("stable" if int(row["n_stable"]) >= 7 else "unstable")
    first = orchestrator.load(SNIPPETS / "lossy_vicon_link.yaml").spec.seed
    seeds = {(r["delay_s"], int(r["seed"])) for r in _csv(report / "runs.csv")}
    for delay in {d for d, _ in seeds}:  # the scenario's seed and the next 7, the same at every delay
        assert {s for d, s in seeds if d == delay} == set(range(first, first + 8))
    (row,) = _csv(report / "margins.csv")
    # losing packets only makes the held sample older: no better than the loss-free margin
    assert float(row["bracket_lo_s"]) + float(row["hold_s"]) <= EXACT_MARGIN


# -------------------------------------------------------------------------------------------- variants (base:)

def test_variant_changes_one_gain_and_keeps_the_rest():
    base = orchestrator.load(ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml").raw
    variant = orchestrator.load(SNIPPETS / "variant_gain.yaml").raw
    assert variant["components"]["outer"]["parameters"]["k1"] == [0.7, 0.7, 0.7]
    for key, value in base["components"]["outer"]["parameters"].items():
        if key != "k1":
            assert variant["components"]["outer"]["parameters"][key] == value
    assert variant["connections"] == base["connections"]


def test_lossy_variant_replaces_the_vicon_links_and_loses_packets():
    base = orchestrator.load(ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml").raw
    variant = orchestrator.load(SNIPPETS / "variant_lossy_hover.yaml").raw
    assert len(variant["connections"]) == len(base["connections"])  # replaced by their `to` end, not appended
    result = orchestrator.run(SNIPPETS / "variant_lossy_hover.yaml", set={"stop_time": 2.0})
    link = _link(result, "plant.p -> outer.p")
    assert link["channel"] == "vicon_radio" and link["packets_lost"] > 0


def test_chained_variant_appends_events_and_recorded_variables():
    chained = orchestrator.load(SNIPPETS / "variant_chain.yaml").raw
    assert "vicon_radio" in chained["channels"]  # from the middle file
    assert [e["at"] for e in chained["events"]] == [8.0]
    assert "outer.p" in chained["record"]["variables"] and "plant.p" in chained["record"]["variables"]
