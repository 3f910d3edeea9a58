"""Campaign reports claim only what was checked (issue 23, item 4): monotonicity is "not checked" without spot
checks, a stable verdict within 10 % of its bound carries a note, the columns of runs.csv say what they hold, and
a campaign stopped before its margin was found says so instead of printing an empty value.

The campaigns search the delay of Section 4.2.2's scalar loop x' = -x - 2 x(t - D) over 20 s on a 0.01 s grid: 5
runs of a few milliseconds each. At D = 1.12 s the final 5 s envelope of |x| is 0.421, which is 94 % of a 0.45
bound (noted) and 84 % of a 0.5 bound (not noted).
"""
import shutil
from pathlib import Path

import pytest

from orchestrator.campaign.store import Store
from tests.conftest import ROOT
from tests.helpers import campaign_cli, read_csv

SCALAR = ROOT / "scenarios" / "validation" / "scalar_delay_stable.yaml"
RESOLUTION = 0.01  # the scenario's base step: the delay grid


def run_campaign(folder: Path, name: str, *, bound: float, spot_check: int = 0, search: bool = False):
    scenario = SCALAR
    if search:  # the same loop with its delayed link over a named channel, whose delay a search: campaign varies
        text = SCALAR.read_text().replace("    delay: 1.0\n    initial: 0.0", "    channel: link\n    initial: 0.0")
        text = text.replace("connections:\n", "channels:\n  link: {delay: 1.0}\n\nconnections:\n", 1)
        scenario = folder / f"{name}_scenario.yaml"
        scenario.write_text(text)
    what = ("search: {parameter: channels.link.delay, range: [0.0, 1.5], tolerance: 0.05, resolution: 0.01}\n"
            "repetitions: 2" if search else
            f"delay: {{links: [1], range: [0.0, 1.5], tolerance: 0.05, spot_check: {spot_check}}}")
    campaign = folder / f"{name}.yaml"
    campaign.write_text(f"""
name: {name}
scenario: {scenario}
set: {{stop_time: 20.0}}
{what}
stability: {{signals: ["plant.x[1]"], diverge_above: 10.0, window: 5.0, bound: {bound}, growth: 2.0}}
""")
    out = folder / f"out_{name}"
    res = campaign_cli("campaign", "run", campaign, "--out", out, "--workers", 1, "--no-progress")
    assert res.returncode == 0, res.stdout + res.stderr
    return out, res


@pytest.fixture(scope="module")
def narrow(tmp_path_factory):
    return run_campaign(tmp_path_factory.mktemp("narrow"), "narrow", bound=0.45)


def near_bound(run: dict, bound: float) -> bool:
    return run["verdict"] == "stable" and float(run["final_envelope"]) >= 0.9 * bound


def test_stable_verdicts_within_ten_percent_of_the_bound_carry_a_note(narrow):
    out, res = narrow
    runs = read_csv(out / "report" / "runs.csv")
    noted = [r for r in runs if near_bound(r, 0.45)]
    assert [r["delay_s"] for r in noted] == ["1.12"]  # the margin itself passed at 94 % of the bound
    for r in runs:
        assert bool(r["note"]) == near_bound(r, 0.45), r
    assert "final envelope 0.4209 is 94 % of bound 0.45" in noted[0]["note"]
    (row,) = read_csv(out / "report" / "margins.csv")
    assert row["margin_s"] == "1.12" and row["n_stable_near_bound"] == "1" and row["margin_near_bound"] == "true"
    md = (out / "report" / "margins.md").read_text()
    assert "| 1.12 (near bound) |" in md
    assert f"- {row['label']}, delay 1.12 s: stable within 10 % of its bound: final envelope 0.4209" in md
    assert "1 stable run(s) within 10 % of the bound, the margin's among them" in res.stdout


def test_monotone_is_not_claimed_without_spot_checks(narrow, tmp_path):
    out, res = narrow
    (row,) = read_csv(out / "report" / "margins.csv")
    assert row["monotone"] == "not checked" and row["spot_checks"] == "0"
    md = (out / "report" / "margins.md").read_text()
    assert "| not checked (no spot_check) |" in md and "| yes" not in md
    assert "monotone not checked (no spot_check)" in res.stdout
    # with spot checks below the margin, all stable, the same search says yes; at bound 0.5 nothing is near it
    checked, res = run_campaign(tmp_path, "checked", bound=0.5, spot_check=2)
    (row,) = read_csv(checked / "report" / "margins.csv")
    runs = read_csv(checked / "report" / "runs.csv")
    spots = [r for r in runs if float(r["delay_s"]) < 1.12 and r["delay_s"] != "0.75"]
    assert len(spots) == 2 and all(r["verdict"] == "stable" for r in spots)
    assert row["margin_s"] == "1.12" and row["monotone"] == "yes" and row["spot_checks"] == "2"
    assert "| yes (2 spot checks) |" in (checked / "report" / "margins.md").read_text()
    assert "monotone in 2 spot checks" in res.stdout
    assert row["n_stable_near_bound"] == "0" and not any(r["note"] for r in runs)
    assert not any(near_bound(r, 0.5) for r in runs)


def test_runs_csv_columns_say_what_they_hold(narrow, tmp_path):
    out, _ = narrow
    header = (out / "report" / "runs.csv").read_text().splitlines()[0].split(",")
    assert header[2:4] == ["grid_index", "delay_s"] and "units" not in header and "delay_units" not in header
    for r in read_csv(out / "report" / "runs.csv"):
        assert float(r["delay_s"]) == pytest.approx(int(r["grid_index"]) * RESOLUTION, abs=1e-12)
    # a search: campaign names the value column after the parameter it searches
    searched, _ = run_campaign(tmp_path, "searched", bound=0.5, search=True)
    (row,) = read_csv(searched / "report" / "margins.csv")
    for name in ("runs.csv", "fractions.csv"):
        rows = read_csv(searched / "report" / name)
        assert "units" not in rows[0] and "value" not in rows[0], name
        for r in rows:
            assert float(r["channels.link.delay"]) == pytest.approx(int(r["grid_index"]) * float(row["resolution"]),
                                                                   abs=1e-12)
    assert float(row["margin"]) == 1.12  # the same loop, the same margin as the delay: search


def test_an_interrupted_search_says_why_it_has_no_margin(narrow, tmp_path):
    """A store the campaign left before its search finished (interrupted, killed, or read mid-campaign)."""
    done, _ = narrow
    out = tmp_path / "partial"
    shutil.copytree(done, out, ignore=shutil.ignore_patterns("report", "campaign.lock"))
    store = Store.open(out)
    try:
        runs = store.runs()
        first = min(runs, key=lambda r: r["finished_at"])  # the search's first run: everything after it is needed
        store.forget([(r["variation"], r["delay_units"], r["repetition"]) for r in runs if r is not first])
    finally:
        store.close()
    res = campaign_cli("report", out)
    assert res.returncode == 0, res.stderr
    line = next(l for l in res.stdout.splitlines() if l.startswith("  "))
    assert "incomplete, margin not found (interrupted after 1 of about " in line, line
    assert "margin  s" not in line and "[, ]" not in line and ", ," not in line
    md = (out / "report" / "margins.md").read_text()
    table = [l for l in md.splitlines() if l.startswith("| ") and "incomplete" in l]
    assert table and "| not found |" in table[0] and "|  |" not in table[0] and "| |" not in table[0]
    assert "not checked (incomplete)" in table[0]
    assert "margin not found (interrupted after 1 of about" in md


# ---------------------------------------------------------------------- the export's warning (issue 23, item 5)
IBVS = ROOT / "scenarios" / "chapter4" / "section_4_5_2_visual_servoing.yaml"
HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"


def test_export_warns_where_libcosim_steps_a_slow_feedthrough_component_differently(tmp_path, capsys):
    """The camera (0.02 s step, feedthrough, 0.01 s base step) of the IBVS scenario: libcosim runs the export as
    this master's Jacobi run with every camera link 0.01 s longer, as the warning says, and not as the plain one."""
    import numpy as np

    from orchestrator.cli import main as cli
    from orchestrator.engine.simulation import run_scenario
    from tests.test_export import POSITIONS, _libcosim_positions

    out = tmp_path / "ibvs_osp"
    assert cli(["export", str(IBVS), str(out), "--format", "osp", "--set", "stop_time=2"]) == 0
    warnings = [l for l in capsys.readouterr().err.splitlines() if "warning" in l]
    assert len(warnings) == 1 and warnings[0].startswith("orchestrator export: warning: cam has direct feedthrough")
    assert "reaches its target 0.01 s later in libcosim" in warnings[0]
    libcosim = _libcosim_positions(out, "osp", steps=200, every=2)  # recorded every 0.02 s

    def jacobi(scenario: Path) -> np.ndarray:
        result = run_scenario(scenario, overrides=["algorithm=jacobi", "stop_time=2"], write=False)
        assert result.outcome.status == "completed", result.outcome.reason
        return result.rows[:, [1 + result.labels.index(p) for p in POSITIONS]]

    text = IBVS.read_text()
    later = text.replace("delay: 0.2}", "delay: 0.21}").replace("delay: 0.2, initial", "delay: 0.21, initial")
    assert later.count("0.21") == 3  # the three camera links, not the predictor's own delay parameter
    shifted = tmp_path / "ibvs_camera_later.yaml"
    shifted.write_text(later)
    assert np.abs(libcosim - jacobi(shifted)).max() <= 1e-9
    assert np.abs(libcosim - jacobi(IBVS)).max() > 1e-4


@pytest.mark.parametrize("slow, warned", [("plant", False), ("feedback", True)])
def test_export_warns_only_for_slow_components_with_feedthrough(tmp_path, capsys, slow, warned):
    """The scalar loop with one component at 0.02 s (2 base steps): the plant has no feedthrough (its outputs are
    states at the end of its step, published then by both hosts), the feedback gain has."""
    from orchestrator.cli import main as cli

    fmu = {"plant": "LinearStateSpace", "feedback": "GainSum"}[slow]
    text = SCALAR.read_text()
    assert text.count(f"  {slow}:\n    fmu: {fmu}\n") == 1
    scenario = tmp_path / "scalar_slow.yaml"
    scenario.write_text(text.replace(f"  {slow}:\n    fmu: {fmu}\n", f"  {slow}:\n    fmu: {fmu}\n    step: 0.02\n"))
    assert cli(["export", str(scenario), str(tmp_path / "scalar.ssp"), "--format", "ssp"]) == 0
    err = capsys.readouterr().err
    assert ("warning: feedback has direct feedthrough and a step of 0.02 s" in err) == warned, err
    assert err.count("warning") == int(warned)
