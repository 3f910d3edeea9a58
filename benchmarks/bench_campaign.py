"""Delay-margin campaign figures (issue 6): throughput with 1 and 2 workers, simulations per margin, early stopping.

Workload: the scalar delay system of Section 4.2.2 generalised to x' = -x - k x(t - D) (exact margin
D* = arccos(-1/k) / sqrt(k^2 - 1)), at base step 1 ms, 30 s per run, for k = 1.5, 3, 4, 6 under Gauss-Seidel and
Jacobi: 8 variations, each searched from a [0, 1 s] bracket to a 1 ms tolerance (k = 1.5 has its margin above
the range, so its search also runs the top of the range).

* throughput: the same campaign on the local process pool with 1 and with 2 workers (each worker running its
  simulations in a persistent child process, killed past run_timeout), runs per second of
  campaign wall time (preparation and worker start-up included) and between the first and the last result
  (steady state); the two stores must give byte-identical reports. For reference, the bare pool on 12
  independent full-length runs (what the hardware allows two processes, with nothing to wait for);
* simulations per variation: the runs each search needed (the target is at most 11);
* early stopping: the mean simulated fraction of the runs classified diverged (without early stopping each would
  run to the end: 100 %), and of the runs that were not stable at all (undecided ones run to the end).

Run: python benchmarks/bench_campaign.py [--json out.json] [--keep DIR]
"""
from __future__ import annotations

import argparse
import math
import shutil
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from benchmarks.report import check_step_kernel, emit  # noqa: E402

GAINS = [1.5, 3.0, 4.0, 6.0]


def exact_margin(k: float) -> float:
    return math.acos(-1.0 / k) / math.sqrt(k * k - 1.0)


def write_campaign(folder: Path) -> Path:
    scenario = (HERE.parent / "scenarios" / "validation" / "scalar_delay_stable.yaml").read_text()
    (folder / "scalar.yaml").write_text(scenario.replace("base_step: 0.01", "base_step: 0.001")
                                        .replace("interval: 0.01", "interval: 0.01"))
    gains = "\n".join(f"      - {{value: {k}, set: {{feedback.K: [[{-k}]]}}, theory: {{exact_linear: "
                      f"{exact_margin(k):.6f}}}}}" for k in GAINS)
    path = folder / "bench.yaml"
    path.write_text(f"""
name: bench-scalar-gains
scenario: scalar.yaml
set: {{stop_time: 30.0}}
delay: {{links: [1], range: [0.0, 1.0], tolerance: 0.001}}
variations:
  grid:
    algorithm: [gauss-seidel, jacobi]
    k:
{gains}
stability:
  signals: ["plant.x[1]"]
  diverge_above: 10.0
  window: 5.0
  bound: 1.0
  growth: 1.0
  growth_stop: {{factor: 1.1, windows: 2, window: 2.0, after: 4.0}}
""")
    return path


def run(campaign: Path, out: Path, workers: int) -> dict:
    from orchestrator.campaign.engine import run_campaign
    from orchestrator.campaign.store import Store

    result = run_campaign(campaign, out=out, workers=workers, progress=False, echo=lambda text: None)
    store = Store.open(out, readonly=True)
    runs = store.runs()
    sessions = store.conn.execute("SELECT started_at FROM sessions").fetchall()
    store.close()
    import datetime as dt

    times = sorted(dt.datetime.fromisoformat(r["finished_at"]) for r in runs)
    steady = (times[-1] - times[0]).total_seconds()
    return {"workers": workers, "runs": len(runs), "wall_s": result.wall_time,
            "runs_per_s": len(runs) / result.wall_time,
            "steady_runs_per_s": (len(runs) - 1) / steady if steady > 0 else None,
            "sim_cpu_s": sum(r["wall_time_s"] for r in runs), "sessions": len(sessions), "rows": result.rows,
            "all_runs": runs}


def pool_throughput(campaign: Path, workers: int, n: int = 12) -> float:
    """Runs per second of the bare executor on n independent full-length runs (no search order to wait for)."""
    import time

    from orchestrator.campaign.executor import LocalExecutor
    from orchestrator.campaign.spec import load_campaign, prepare

    prepared = prepare(load_campaign(campaign))
    v = prepared.variations[1]
    jobs = [{"campaign": prepared.hash, "variation": v.index, "units": u, "delay_s": u * v.resolution,
             "base": v.base, "criterion": prepared.criterion.as_dict(), "fmus": prepared.fmus,
             "timeout_s": v.run_timeout}
            for u in range(100, 100 + 20 * n, 20)]
    ex = LocalExecutor(workers)
    try:
        warm = [ex.submit((0, -i), jobs[0]) for i in range(workers)]  # start the workers before timing
        got = 0
        while got < len(warm):
            got += len(ex.poll(1.0))
        t0 = time.perf_counter()
        for job in jobs:
            ex.submit((0, job["units"]), job)
        got = 0
        while got < len(jobs):
            got += len(ex.poll(1.0))
        return len(jobs) / (time.perf_counter() - t0)
    finally:
        ex.close()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--json", type=Path)
    parser.add_argument("--keep", type=Path, help="keep the campaign folders here")
    parser.add_argument("--repeats", type=int, default=2,
                        help="campaigns per worker count, alternating; the fastest counts (the machine is shared)")
    args = parser.parse_args()
    kernel = check_step_kernel("bench_campaign.py")  # the workers start with this sys.path: the same package
    work = Path(tempfile.mkdtemp(prefix="qcs_bench_campaign_"))
    try:
        campaign = write_campaign(work)
        bare = {w: max(pool_throughput(campaign, w) for _ in range(args.repeats)) for w in (1, 2)}
        best: dict[int, dict] = {}
        walls: dict[int, list[float]] = {1: [], 2: []}
        for rep in range(args.repeats):
            for w in (1, 2):
                out = work / f"w{w}_{rep}"
                r = run(campaign, out, w)
                walls[w].append(round(r["wall_s"], 2))
                if w not in best or r["wall_s"] < best[w]["wall_s"]:
                    best[w] = r | {"out": out}
        one, two = best[1], best[2]
        same = all((work / f"w{w}_{rep}" / "report" / p.name).read_bytes() == p.read_bytes()
                   for p in (work / "w1_0" / "report").iterdir() for w in (1, 2) for rep in range(args.repeats))
        per_var = []
        for r in two["rows"]:
            k = r["params"]["k"]
            total = r["total_latency_s"]
            per_var.append({"variation": r["label"], "status": r["status"], "margin_s": r["margin_s"],
                            "total_latency_s": total, "exact_s": round(exact_margin(k), 6),
                            "error_vs_exact_s": None if total is None else round(total - exact_margin(k), 6),
                            "simulations": r["runs"]})
        diverged = [x["metrics"]["fraction_run"] for x in two["all_runs"] if x["verdict"] == "diverged"]
        unstable = [x["metrics"]["fraction_run"] for x in two["all_runs"] if x["verdict"] in ("diverged",
                                                                                             "undecided")]
        ratio = two["runs_per_s"] / one["runs_per_s"]
        steady = (two["steady_runs_per_s"] / one["steady_runs_per_s"]
                  if one["steady_runs_per_s"] and two["steady_runs_per_s"] else None)
        report = {
            "workload": "x' = -x - k x(t-D), base step 1 ms, 30 s runs, k in {1.5, 3, 4, 6} x {GS, Jacobi}, "
                        "[0, 1] s to 1 ms",
            "step_kernel": kernel,
            "throughput": {"1_worker_runs_per_s": round(one["runs_per_s"], 3),
                           "2_workers_runs_per_s": round(two["runs_per_s"], 3), "speedup": round(ratio, 3),
                           "steady_state_speedup": None if steady is None else round(steady, 3),
                           "wall_s": {"1": round(one["wall_s"], 2), "2": round(two["wall_s"], 2)},
                           "all_wall_s": {"1": walls[1], "2": walls[2]},
                           "bare_pool_runs_per_s": {"1": round(bare[1], 3), "2": round(bare[2], 3)},
                           "bare_pool_speedup": round(bare[2] / bare[1], 3),
                           "target": ">= 1.8", "reports_identical": same},
            "simulations_per_variation": {"max": max(v["simulations"] for v in per_var), "target": "<= 11",
                                          "variations": per_var},
            "early_stopping": {"diverged_runs": len(diverged),
                               "mean_fraction_of_diverged_runs": round(sum(diverged) / len(diverged), 4)
                               if diverged else None,
                               "not_stable_runs": len(unstable),
                               "mean_fraction_of_not_stable_runs": round(sum(unstable) / len(unstable), 4)
                               if unstable else None,
                               "target": "< 0.40 (diverged runs)"},
        }
        if args.keep:
            shutil.copytree(work, args.keep, dirs_exist_ok=True)
        return emit(report, args.json)
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
