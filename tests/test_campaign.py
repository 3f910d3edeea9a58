"""Delay-margin campaigns (orchestrator/campaign): the validation margin under Gauss-Seidel and Jacobi, kill -9
and resume, a local Dask cluster against the process pool, bad input, and failing runs.

The shipped validation campaign (scenarios/campaigns/validation_scalar_delay.yaml) is run once from the command
line and serves as the reference the other end-to-end tests compare their reports with, byte for byte.
"""
import csv
import math
import os
import random
import re
import socket
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from orchestrator.campaign.search import SearchSpec, plan
from tests.conftest import ROOT
from tests.helpers import kill9_campaign_after, scalar_loop_with, stored_runs

CAMPAIGN = ROOT / "scenarios" / "campaigns" / "validation_scalar_delay.yaml"
SCALAR = ROOT / "scenarios" / "validation" / "scalar_delay_stable.yaml"
EXACT = 2 * math.pi / (3 * math.sqrt(3))  # 1.2092 s
BASE_STEP = 0.01
TOLERANCE = 0.001


def campaign_cli(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "orchestrator.cli.campaign", *map(str, args)], capture_output=True,
                          text=True, env=os.environ.copy(), timeout=timeout)


def report_files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((folder / "report").iterdir())}


def margins(folder: Path) -> dict[str, dict]:
    with open(folder / "report" / "margins.csv", newline="") as f:
        return {row["algorithm"]: row for row in csv.DictReader(f)}


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The validation campaign, uninterrupted, on the local process pool with 2 workers."""
    out = tmp_path_factory.mktemp("campaign") / "reference"
    res = campaign_cli("campaign", "run", CAMPAIGN, "--out", out, "--workers", 2, "--no-progress")
    assert res.returncode == 0, res.stdout + res.stderr
    return out, res


# ------------------------------------------------------------------------------------------ validation margin
@pytest.mark.slow
def test_validation_margin_gauss_seidel_and_jacobi(reference):
    out, res = reference
    rows = margins(out)
    gs, jac = rows["gauss-seidel"], rows["jacobi"]
    for row in (gs, jac):
        assert row["status"] == "found" and row["non_monotone_s"] == ""
        lo, hi = float(row["bracket_lo_s"]), float(row["bracket_hi_s"])
        assert hi - lo <= max(TOLERANCE, BASE_STEP) + 1e-12
        assert float(row["margin_s"]) == lo
        # the margin, with the master's lag, is the exact one within the tolerance plus one base step
        assert abs(float(row["margin_s"]) + float(row["lag_s"]) - EXACT) <= TOLERANCE + BASE_STEP
        assert abs(float(row["total_latency_s"]) - EXACT) <= TOLERANCE + BASE_STEP
        assert float(row["hold_s"]) == BASE_STEP / 2
        assert float(row["theory_exact_linear_s"]) == 1.2092
    # Gauss-Seidel has no algorithmic lag; Jacobi adds one base step on the feedthrough link plant.y -> feedback.u
    assert float(gs["lag_s"]) == 0.0 and float(jac["lag_s"]) == BASE_STEP
    assert float(jac["margin_s"]) == pytest.approx(float(gs["margin_s"]) - BASE_STEP, abs=1e-12)
    assert float(jac["total_latency_s"]) == pytest.approx(float(gs["total_latency_s"]), abs=1e-12)
    # bisection of [0, 2] s on the 0.01 s grid: ceil(log2(200)) = 8 runs, plus the 3 spot checks
    assert int(gs["search_runs"]) <= 8 and int(gs["runs"]) == 11
    assert "algorithm=gauss-seidel: margin 1.2 s" in res.stdout
    for name in ("margins.csv", "margins.md", "runs.csv", "margin_vs_algorithm.png", "theory_comparison.png",
                 "deviation_vs_delay.png"):
        assert (out / "report" / name).stat().st_size > 0
    md = (out / "report" / "margins.md").read_text()
    assert "| algorithm=jacobi | found | 1.19 | 1.19 .. 1.2 | 0.01 | 0.005 | 1.205 |" in md


@pytest.mark.slow
def test_report_command_rewrites_the_same_files(reference, tmp_path):
    out, _ = reference
    before = report_files(out)
    res = campaign_cli("report", out)
    assert res.returncode == 0, res.stderr
    assert "margins.csv" in res.stdout
    assert report_files(out) == before


@pytest.mark.slow
def test_rerun_of_a_finished_campaign_runs_nothing(reference):
    out, _ = reference
    before = report_files(out)
    res = campaign_cli("campaign", "run", CAMPAIGN, "--out", out, "--workers", 1, "--no-progress")
    assert res.returncode == 0, res.stderr
    assert "resuming" in res.stdout and "0 run(s) this time, 22 stored before" in res.stdout
    assert report_files(out) == before


# ------------------------------------------------------------------------------------------ kill -9 and resume
@pytest.mark.slow
def test_kill_at_a_random_moment_and_resume(reference, tmp_path):
    ref_out, _ = reference
    total = stored_runs(ref_out)
    out = tmp_path / "killed"
    target = random.Random().randint(1, total - 2)  # stored runs at the moment of the kill
    print(f"killing after {target} of {total} stored runs")
    # the pool's workers notice that the coordinator is gone and exit by themselves (the helper checks it)
    at_kill = kill9_campaign_after(CAMPAIGN, out, target)
    assert target <= at_kill < total
    # resume, with a different number of workers: results do not depend on it
    res = campaign_cli("campaign", "run", CAMPAIGN, "--out", out, "--workers", 1, "--no-progress")
    assert res.returncode == 0, res.stdout + res.stderr
    assert f"resuming validation-scalar-delay in {out}: {at_kill} runs stored" in res.stdout
    assert f"{total - at_kill} run(s) this time, {at_kill} stored before" in res.stdout  # nothing ran twice
    assert stored_runs(out) == total
    assert report_files(out) == report_files(ref_out)


@pytest.mark.slow
def test_a_worker_killed_from_outside_costs_nothing(reference, tmp_path):
    """A worker process dying (a crashing FMU, the OOM killer) breaks the pool: the runs in flight are rerun one
    at a time in a fresh pool, and the campaign ends with the same report."""
    import psutil

    ref_out, _ = reference
    out = tmp_path / "crash"
    proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli.campaign", "campaign", "run", str(CAMPAIGN),
                             "--out", str(out), "--workers", "2", "--no-progress"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=os.environ.copy())
    deadline = time.monotonic() + 120
    while stored_runs(out) < 3 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    workers = [p for p in psutil.Process(proc.pid).children()
               if "spawn_main" in " ".join(p.cmdline()) and "resource_tracker" not in " ".join(p.cmdline())]
    assert workers and proc.poll() is None
    workers[0].kill()
    stdout, stderr = proc.communicate(timeout=180)
    assert proc.returncode == 0, stdout + stderr
    assert report_files(out) == report_files(ref_out)


@pytest.mark.slow
def test_a_changed_fmu_is_not_mixed_into_a_campaign():
    from orchestrator.campaign.spec import load_campaign, prepare
    from orchestrator.campaign.worker import execute

    prepared = prepare(load_campaign(CAMPAIGN))
    v = prepared.variations[0]
    job = {"campaign": prepared.hash, "variation": 0, "units": 100, "delay_s": 1.0, "base": v.base,
           "criterion": prepared.criterion.as_dict(), "fmus": dict(prepared.fmus, plant="another-guid")}
    result = execute(job)
    assert result["verdict"] == "stale" and "GUIDs changed" in result["reason"]
    job["fmus"] = prepared.fmus
    assert execute(job)["verdict"] == "stable"


# ------------------------------------------------------------------------------------------ Dask
@pytest.mark.slow
def test_local_dask_cluster_gives_the_same_report(reference, tmp_path):
    from distributed import LocalCluster

    ref_out, _ = reference
    out = tmp_path / "dask"
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=40) as cluster:
        res = campaign_cli("campaign", "run", CAMPAIGN, "--out", out, "--scheduler", cluster.scheduler_address,
                           "--no-progress")
    assert res.returncode == 0, res.stdout + res.stderr
    assert "on 2 worker(s) (Dask)" in res.stdout
    assert report_files(out) == report_files(ref_out)


@pytest.mark.slow
def test_unreachable_scheduler_exits_2(tmp_path):
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    res = campaign_cli("campaign", "run", CAMPAIGN, "--out", tmp_path / "x", "--scheduler",
                       f"tcp://127.0.0.1:{port}", "--connect-timeout", 1)
    assert res.returncode == 2
    assert f"--scheduler tcp://127.0.0.1:{port}: cannot reach a Dask scheduler" in res.stderr
    assert "Traceback" not in res.stderr
    assert not (tmp_path / "x").exists()


# ------------------------------------------------------------------------------------------ bad input
BASE = f"""
scenario: {SCALAR}
delay: {{links: [1], range: [0.0, 2.0], tolerance: 0.01}}
stability: {{signals: ["plant.x[1]"], diverge_above: 10.0, window: 5.0, bound: 1.0}}
"""


@pytest.mark.parametrize("text,expected", [
    (BASE.replace("tolerance", "tolerence"), r"bad\.yaml:3: delay\.tolerence: unknown key \(did you mean "
                                             r"'tolerance'\?\)"),
    (BASE.replace("links: [1]", "links: [7]"), r"bad\.yaml:3: delay\.links\[0\]\.connection: connection index 7 "
                                               r"is out of range"),
    (BASE.replace("links: [1]", "links: ['feedback.y[1] -> plant.u[2]']"),
     r"no connection 'feedback.y\[1\] -> plant.u\[2\]' .*did you mean 'feedback.y\[1\] -> plant.u\[1\]'"),
    (BASE.replace("range: [0.0, 2.0]", "range: [2.0, 1.0]"), r"bad\.yaml:3: delay: range must be"),
    (BASE.replace('"plant.x[1]"', '"plant.z[1]"'), r"bad\.yaml:4: stability\.signals\[0\]: signal 'plant.z\[1\]'.*"
                                                   r"did you mean"),
    (BASE.replace(str(SCALAR), "missing.yaml"), r"bad\.yaml:2: scenario: scenario file .*missing.yaml does not "
                                               r"exist"),
    (BASE + "variations:\n  grid:\n    feedback.KK: [[[-2.0]], [[-3.0]]]\n",
     r"bad\.yaml:7: variations\.grid\.feedback\.KK\[0\]: variation feedback\.KK=.*no variable 'KK\[1,1\]' "
     r"\(did you mean 'K'\?\)"),
    (BASE + "variations:\n  grid:\n    gain: [1, 2]\n",
     r"bad\.yaml:7: variations\.grid\.gain: 'gain' is neither COMPONENT.PARAMETER nor a top-level scenario key"),
    (BASE.replace("window: 5.0", "window: 30.0"), r"stability\.window: .*shorter than two windows"),
    (BASE + "theory:\n  - {when: {gian: 1}, values: {lmi: 0.2}}\n", r"theory\[0\]\.when\.gian: 'gian' is not a "
                                                                    r"variation dimension"),
    ("- just\n- a list\n", r"bad\.yaml: expected a mapping of campaign keys"),
])
def test_bad_campaign_file_exits_2_with_file_line_and_key(tmp_path, capsys, text, expected):
    from orchestrator.cli.campaign import main

    path = tmp_path / "bad.yaml"
    path.write_text(text)
    code = main(["campaign", "run", str(path), "--out", str(tmp_path / "out"), "--workers", "1", "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("orchestrator campaign run: error: ")
    assert re.search(expected, err), err
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_results_folder_is_never_silently_overwritten(reference, tmp_path, capsys):
    from orchestrator.cli.campaign import main

    ref_out, _ = reference
    user = tmp_path / "mine"
    user.mkdir()
    (user / "notes.txt").write_text("keep me")
    assert main(["campaign", "run", str(CAMPAIGN), "--out", str(user)]) == 2
    assert "exists, is not empty and holds no campaign" in capsys.readouterr().err
    assert (user / "notes.txt").read_text() == "keep me"
    assert main(["campaign", "run", str(CAMPAIGN), "--out", str(tmp_path / "none"), "--resume"]) == 2
    assert "--resume: " in capsys.readouterr().err
    other = tmp_path / "other.yaml"  # a different campaign (another tolerance) in the reference's folder
    other.write_text(CAMPAIGN.read_text().replace("scenario: ../validation", f"scenario: {SCALAR.parent}")
                     .replace("tolerance: 0.001", "tolerance: 0.02"))
    assert main(["campaign", "run", str(other), "--out", str(ref_out)]) == 2
    assert "holds a different campaign ('validation-scalar-delay'" in capsys.readouterr().err


def test_bad_flags_exit_2(tmp_path):
    res = campaign_cli("campaign", "run", CAMPAIGN, "--workers", 0)
    assert res.returncode == 2 and "expected at least 1 worker" in res.stderr
    res = campaign_cli("report", tmp_path)
    assert res.returncode == 2 and "is not a campaign results folder" in res.stderr


# ------------------------------------------------------------------------------------------ failing runs
@pytest.mark.slow
def test_fmu_failure_is_that_runs_result(probe_fmu, tmp_path):
    """A probe FMU in the loop that fails at t = 3 s in one variation: the run is stored as an error with the FMU's
    message, that variation's search stops, and the other variation still finds its margin."""
    scenario = tmp_path / "probe_loop.yaml"
    scenario.write_text(scalar_loop_with(SCALAR.read_text(), "probe", probe_fmu))
    campaign = tmp_path / "probe.yaml"
    campaign.write_text(f"""
scenario: {scenario}
set: {{stop_time: 20.0}}
delay: {{links: ["feedback.y[1] -> plant.u[1]"], range: [0.0, 2.0], tolerance: 0.05}}
variations:
  grid:
    probe.fail_at: [-1.0, 3.0]
stability: {{signals: ["plant.x[1]"], diverge_above: 100.0, window: 5.0, bound: 1.0}}
""")
    out = tmp_path / "out"
    res = campaign_cli("campaign", "run", campaign, "--out", out, "--workers", 2, "--no-progress")
    assert res.returncode == 1, res.stdout + res.stderr  # a search stopped by a failed run
    assert "1 variation(s) stopped by a failed run" in res.stderr
    with open(out / "report" / "margins.csv", newline="") as f:
        rows = {r["probe.fail_at"]: r for r in csv.DictReader(f)}
    ok, failing = rows["-1.0"], rows["3.0"]
    assert ok["status"] == "found" and abs(float(ok["margin_s"]) - 1.2) <= 0.05 + 0.01
    assert failing["status"] == "error" and failing["n_error"] == "1"
    assert "probe failure requested at t=3.0" in failing["error_text"]
    conn = sqlite3.connect(out / "campaign.sqlite")
    verdict, status, error = conn.execute("SELECT verdict, status, error FROM runs WHERE variation = 1").fetchone()
    conn.close()
    assert (verdict, status) == ("error", "failed") and "probe failure requested" in error
    assert "probe failure requested" in (out / "report" / "margins.md").read_text()


# ------------------------------------------------------------------------------------------ search
def oracle(margin: int):
    return lambda d: "stable" if d <= margin else "unstable"


def run_search(spec: SearchSpec, verdict) -> tuple:
    known: dict[int, str] = {}
    while True:
        st = plan(spec, known)
        if st.done:
            return st, known
        assert st.needed
        for d in st.needed:
            assert d not in known
            known[d] = verdict(d)


@pytest.mark.parametrize("margin", [0, 1, 137, 500, 998, 999, 1000])
def test_bisection_takes_at_most_11_runs_for_1_ms_in_1_s(margin):
    st, known = run_search(SearchSpec(0, 1000, 1), oracle(margin))
    assert len(known) <= 11
    if margin == 1000:
        assert st.status == "above_range" and st.margin == 1000
    else:
        assert st.status == "found" and st.bracket == (margin, margin + 1) and st.margin == margin


def test_below_range_and_multisection_agree():
    st, _ = run_search(SearchSpec(10, 1000, 1), oracle(5))
    assert st.status == "below_range" and st.bracket == (None, 10)
    for m in (3, 250, 777):
        st1, k1 = run_search(SearchSpec(0, 1000, 1), oracle(m))
        st4, k4 = run_search(SearchSpec(0, 1000, 1, points=4), oracle(m))
        assert st1.bracket == st4.bracket
        assert len(k4) > len(k1)  # more runs, in fewer rounds


def test_non_monotone_cases_are_reported_not_hidden():
    # unstable in a pocket [200, 260] below the real transition at 600
    verdict = lambda d: "unstable" if 200 <= d <= 260 or d > 600 else "stable"  # noqa: E731
    st, _ = run_search(SearchSpec(0, 1000, 1, spot_check=9), verdict)
    assert st.status == "found" and st.margin == 600
    assert st.non_monotone and all(200 <= d <= 260 for d in st.non_monotone)


def test_search_replay_does_not_depend_on_arrival_order():
    spec = SearchSpec(0, 1000, 5, points=3, spot_check=2, extra=(25, 125))
    _, known = run_search(spec, oracle(321))
    items = list(known.items())
    for seed in range(5):
        random.Random(seed).shuffle(items)
        assert plan(spec, dict(items)).bracket == plan(spec, known).bracket


# ------------------------------------------------------------------------------------------ classification
def test_classification_and_early_stop():
    import numpy as np

    from orchestrator.engine.stability import Criterion, StabilityMonitor, classify
    from orchestrator.engine.master import StopRun

    c = Criterion(("a.x",), diverge_above=10.0, window=5.0, bound=1.0, growth=1.0, growth_factor=1.5,
                  growth_windows=2, growth_window=2.0)
    cols = (np.array([1]), np.array([-1]))
    t = np.arange(0, 20.001, 0.1)

    def rows(x):
        return np.column_stack([t, x])

    assert classify(c, "completed", "", rows(np.exp(-t)), cols, cols, 0.0, 20.0)[0] == "stable"
    assert classify(c, "completed", "", rows(0.5 + 0.01 * t), cols, cols, 0.0, 20.0)[0] == "undecided"  # growing
    assert classify(c, "completed", "", rows(2 + 0 * t), cols, cols, 0.0, 20.0)[0] == "undecided"  # above bound
    assert classify(c, "diverged", "beyond", rows(t), cols, cols, 0.0, 20.0)[0] == "diverged"
    assert classify(c, "failed", "fmi2DoStep returned error", rows(0.1 + 0 * t), cols, cols, 0.0, 20.0)[0] == "error"
    assert classify(c, "failed", "fmi2DoStep returned error", rows(5 + 0 * t), cols, cols, 0.0, 20.0)[0] == "diverged"

    class Rec:  # what the monitor reads: master.recorder
        def __init__(self, data):
            self.data, self.count = data, 0

    for x, reason in ((np.exp(0.5 * t) * 0.01, "grew"), (np.where(t > 7, 20.0, 0.1), "exceeds diverge_above")):
        rec = Rec(rows(x))
        mon = StabilityMonitor(c, cols, 0.1, 0.0)
        mon.start(type("M", (), {"recorder": rec})())
        with pytest.raises(StopRun) as stop:
            for k in range(1, len(t) + 1):
                rec.count = k
                mon.observe(None, k)
        assert stop.value.status == "diverged" and reason in stop.value.reason and stop.value.time < 12
