"""Campaigns on the native twins (issue 21): ``orchestrator campaign run ... --set implementation=native`` runs
every run on the C twins, the report says which implementation ran, and the verdicts and margins are those of
the Python FMUs.

The quick tests run the campaign's own worker path in this process (prepare, then one job per delay), on the
scalar delay loop of the validation campaign cut to a short run; the end-to-end runs through the command line
are marked slow.
"""
import csv
import math

import pytest

from orchestrator.campaign.spec import MAX_REPETITIONS, load_campaign, prepare
from orchestrator.campaign.worker import _execute
from tests.conftest import ROOT
from tests.helpers import campaign_cli

VALIDATION = ROOT / "scenarios" / "campaigns" / "validation_scalar_delay.yaml"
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
