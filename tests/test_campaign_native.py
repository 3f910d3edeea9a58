"""Campaigns on the native twins (issue 21): ``orchestrator campaign run ... --set implementation=native`` runs
every run on the C twins, the report says which implementation ran, and the verdicts and margins are those of
the Python FMUs; ``--repetitions N`` shortens a Monte-Carlo campaign; the shipped Section 4.5.1 Monte-Carlo
campaign plans its 10 000 runs in one round, and its report gives deviation quantiles per loss rate.

The quick tests run the campaign's own worker path in this process (prepare, then one job per delay), on the
scalar delay loop of the validation campaign cut to a short run; the end-to-end runs through the command line
are marked slow.
"""
import csv
import math

import numpy as np
import pytest

from orchestrator.campaign.report_fractions import DEVIATION_QUANTILES, deviation_rows, deviations_md
from orchestrator.campaign.search import SearchSpec, plan, value_verdicts
from orchestrator.campaign.spec import MAX_REPETITIONS, expand_variations, load_campaign, prepare
from orchestrator.campaign.worker import _execute
from tests.conftest import ROOT
from tests.helpers import campaign_cli, read_csv

VALIDATION = ROOT / "scenarios" / "campaigns" / "validation_scalar_delay.yaml"
MONTE_CARLO = ROOT / "scenarios" / "campaigns" / "section_4_5_1_monte_carlo.yaml"
EXACT = 2 * math.pi / (3 * math.sqrt(3))  # margin of x' = -x - 2 x(t - D), (4.3)
SHORT = ["stop_time=12.0"]  # with 5 s windows (below): enough to tell 0.8 s from 1.6 s


def _jobs(prepared, delays_s: list[float]) -> list[dict]:
    var = prepared.variations[0]
    return [{"campaign": prepared.hash, "variation": 0, "units": round(d / var.resolution),
             "delay_s": d, "base": var.base, "criterion": prepared.criterion.as_dict(), "fmus": prepared.fmus,
             "timeout_s": None, "repetition": 0, "seed": None} for d in delays_s]


@pytest.fixture(scope="module")
def both():
    """The validation campaign prepared for Python and for native, one variation (Gauss-Seidel)."""
    out = {}
    for implementation in ("python", "native"):
        loaded = load_campaign(VALIDATION, SHORT + [f"implementation={implementation}"])
        del loaded.spec.variations.grid["algorithm"]  # one variation: the worker path is what is compared
        loaded.spec.stability.window = 5.0
        out[implementation] = prepare(loaded)
    return out


def test_the_native_campaign_runs_the_twins_and_says_so(both):
    native, python = both["native"].implementations(), both["python"].implementations()
    assert native == {"plant": "native (LinearStateSpaceC)", "feedback": "native (GainSumC)"}
    assert python == {"plant": "python (LinearStateSpace)", "feedback": "python (GainSum)"}
    # another campaign: its store is not the Python one's
    assert both["native"].hash != both["python"].hash
    assert both["native"].fmus != both["python"].fmus


def test_native_runs_give_the_python_verdicts_and_metrics(both):
    delays = [0.8, 1.6]  # below and above the exact margin 1.2092 s
    results = {impl: [_execute(job) for job in _jobs(prep, delays)] for impl, prep in both.items()}
    verdicts = {impl: [r["verdict"] for r in rs] for impl, rs in results.items()}
    assert verdicts["python"][0] == "stable" and verdicts["python"][1] != "stable", results["python"]
    assert verdicts["native"] == verdicts["python"]
    for py, c in zip(results["python"], results["native"]):
        assert c["status"] == py["status"] and c["steps"] == py["steps"]
        assert c["time_reached_s"] == py["time_reached_s"]
        for key, value in py["metrics"].items():
            if isinstance(value, float):
                assert c["metrics"][key] == pytest.approx(value, rel=1e-12, abs=1e-15), key
            else:
                assert c["metrics"][key] == value, key


def test_a_grid_over_the_implementation_runs_both_in_one_campaign():
    loaded = load_campaign(VALIDATION, SHORT)
    loaded.spec.variations.grid = {"implementation": ["python", "native"]}
    loaded.spec.stability.window = 5.0
    prepared = prepare(loaded)
    python, native = prepared.variations
    assert prepared.implementations()["plant"] == ("python (LinearStateSpace) or native (LinearStateSpaceC) (by "
                                                   "variation)")
    assert native.fmus != python.fmus == prepared.fmus
    job = _jobs(prepared, [0.8])[0] | {"variation": 1, "base": native.base, "fmus": native.fmus}
    assert _execute(job)["verdict"] == "stable"
    # the campaign's first FMUs are not the native variation's: checked against them, its run would be stale
    assert _execute(job | {"fmus": prepared.fmus})["verdict"] == "stale"


def test_a_bad_command_line_set_names_itself(tmp_path, capsys):
    from orchestrator.cli.campaign import main

    for args, named in ((["--set", "implementaton=native"], "--set 'implementaton=native'"),
                        (["--set", "implementation=fortran"], "implementation"),
                        (["--repetitions", str(MAX_REPETITIONS + 1)], "--repetitions")):
        assert main(["campaign", "run", str(VALIDATION), "--out", str(tmp_path / "x"), *args]) == 2
        err = capsys.readouterr().err
        assert named in err and "Traceback" not in err, err
    assert not (tmp_path / "x").exists()  # refused before anything was written


@pytest.mark.slow
def test_the_campaign_command_runs_native_with_the_python_margins(tmp_path):
    rows = {}
    for implementation in ("python", "native"):
        out = tmp_path / implementation
        res = campaign_cli("campaign", "run", VALIDATION, "--out", out, "--workers", 2, "--no-progress",
                           "--set", "stop_time=25.0", "--set", f"implementation={implementation}")
        assert res.returncode == 0, res.stdout + res.stderr
        with open(out / "report" / "margins.csv", newline="") as f:
            rows[implementation] = list(csv.DictReader(f))
        md = (out / "report" / "margins.md").read_text()
        twin = "C" if implementation == "native" else ""
        assert (f"Implementations: feedback {implementation} (GainSum{twin}); plant {implementation} "
                f"(LinearStateSpace{twin})") in md
    assert rows["native"] == rows["python"]
    gs = next(r for r in rows["native"] if r["algorithm"] == "gauss-seidel")
    assert abs(float(gs["total_latency_s"]) - EXACT) <= 0.001 + 0.01


def test_the_monte_carlo_campaign_plans_ten_thousand_runs():
    loaded = load_campaign(MONTE_CARLO)
    spec = loaded.spec
    d = spec.searched
    values = round((d.range[1] - d.range[0]) / d.resolution) + 1
    assert spec.repetitions.count * values * len(expand_variations(loaded)) == 10_000  # every value, every seed
    # the first round asks for every value of the grid: the whole campaign is one round of 10 000 runs
    search = prepare_search(loaded)
    first = plan(search, {})
    assert sorted(first.needed) == list(range(search.lo, search.hi + 1))
    # whatever the verdicts, nothing more is asked for once every value has its runs
    for pattern in (["stable"] * values, ["stable"] * 3 + ["unstable"] * (values - 3), ["unstable"] * values):
        known = {u: {r: v for r in range(2)} for u, v in zip(first.needed, pattern)}
        assert plan(search, value_verdicts(known, 2, spec.repetitions.stable_fraction)).done


def prepare_search(loaded):
    """The search of the Monte-Carlo file's one variation, from the file alone (no FMU resolved)."""
    d = loaded.spec.searched
    lo, hi = round(d.range[0] / d.resolution), round(d.range[1] / d.resolution)
    extra = tuple(sorted(round(x / d.resolution) for x in d.extra))
    return SearchSpec(lo, hi, max(1, math.floor(d.tolerance / d.resolution + 1e-9)), d.points, d.spot_check, extra)


def test_deviation_quantiles_per_value_are_numpys():
    rng = np.random.default_rng(7)
    devs = {0: rng.exponential(0.01, 40), 3: rng.exponential(0.05, 40)}
    run_list = [{"delay_units": u, "delay_s": u * 0.1, "metrics": {"deviation": float(x)}}
                for u, xs in devs.items() for x in xs]
    run_list.append({"delay_units": 3, "delay_s": 0.3, "metrics": {"deviation": None}})  # diverged early
    fractions = [{"units": 0, "value": 0.0, "runs": 40, "stable": 40, "fraction": 1.0},
                 {"units": 3, "value": 0.3, "runs": 41, "stable": 39, "fraction": 39 / 41}]
    rows = [{"variation": 0, "label": "base", "params": {}, "fractions": fractions, "run_list": run_list}]
    out = deviation_rows(rows)
    assert [(d["value"], d["runs"], d["with_deviation"]) for d in out] == [(0.0, 40, 40), (0.3, 41, 40)]
    for d in out:
        expected = np.quantile(devs[d["units"]], DEVIATION_QUANTILES)
        assert d["quantiles"] == pytest.approx(expected, rel=1e-12)
        assert d["quantiles"][-1] == max(devs[d["units"]])
    md = "\n".join(deviations_md(rows, ("loss rate", ""), ["plant.p - ref.p_d"], 1 / 3))
    assert "| 0.3 | 41 | 0.9512 | 40 |" in md


@pytest.mark.slow
def test_the_monte_carlo_file_runs_with_a_handful_of_repetitions(tmp_path):
    out = tmp_path / "mc"
    res = campaign_cli("campaign", "run", MONTE_CARLO, "--out", out, "--workers", 2, "--no-progress",
                       "--repetitions", 2, timeout=1200)  # 2: fewer is no Monte-Carlo (no fractions)
    assert res.returncode == 0, res.stdout + res.stderr
    loaded = load_campaign(MONTE_CARLO)
    d = loaded.spec.searched
    values = round((d.range[1] - d.range[0]) / d.resolution) + 1
    n_var = len(expand_variations(loaded))
    assert f"{2 * values * n_var} run(s) this time" in res.stdout
    fractions = read_csv(out / "report" / "fractions.csv")
    assert len(fractions) == values * n_var and all(r["runs"] == "2" for r in fractions)
    md = (out / "report" / "margins.md").read_text()
    assert "Implementations: " in md and "native (QuadrotorPlantC)" in md
    assert "Deviation over the repetitions" in md
    assert len(read_csv(out / "report" / "deviations.csv")) == values * n_var
