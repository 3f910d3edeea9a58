"""The Chapter 5 hover campaign on the native twins (issue 21): wall time on 2 workers, native against Python, the
same margins, and where a native run's time goes.

Workload: scenarios/campaigns/chapter5_hover_margin.yaml as shipped (12 variations, 156 runs of 20 s at 1 kHz),
run from the command line's code path (run_campaign) on the local pool with 2 workers, once with ``--set
implementation=native`` (every component with a C twin runs it) and once as shipped (Python). Reported:

* wall time of each campaign (preparation, worker start-up and the report included), their ratio, and whether
  the two margins tables agree (every variation: status, margin, bracket, runs); the issue's target is native at
  most 15 s;
* the CPU seconds of one native run, and from them what the campaign's runs cost two idle cores (the machine
  is shared: wall times under load say little);
* the split of one native run, measured in this process with cProfile over ``--split-runs`` jobs of the worker
  path (orchestrator.campaign.worker._execute) at delays across the range: set-up (building the scenario,
  resolving the system: FMU lookup and model descriptions; instantiating and initializing the FMUs) against
  stepping (the master's loop, observers included) and classifying.

Run: python benchmarks/bench_campaign_native.py [--json out.json] [--skip-python] [--split-runs N]
"""
from __future__ import annotations

import argparse
import cProfile
import csv
import os
import pstats
import shutil
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from benchmarks.report import check_step_kernel, emit  # noqa: E402

CAMPAIGN = HERE.parent / "scenarios" / "campaigns" / "chapter5_hover_margin.yaml"
WORKERS = 2
TARGET_S = 15.0
#: the margins.csv columns that must agree between the implementations
COMPARED = ("variation", "label", "status", "margin_s", "bracket_lo_s", "bracket_hi_s", "runs", "search_runs",
            "n_stable", "n_undecided", "n_diverged", "non_monotone_s")


def run(out: Path, overrides: list[str]) -> dict:
    from orchestrator.campaign.engine import run_campaign

    result = run_campaign(CAMPAIGN, out=out, workers=WORKERS, progress=False, echo=lambda text: None,
                          overrides=overrides)
    with open(out / "report" / "margins.csv", newline="") as f:
        rows = [{k: r.get(k) for k in COMPARED} for r in csv.DictReader(f)]
    md = (out / "report" / "margins.md").read_text()
    implementations = next((line for line in md.splitlines() if line.startswith("Implementations: ")), "")
    return {"wall_s": round(result.wall_time, 2), "runs": result.ran, "margins": rows,
            "implementations": implementations}


#: (label, the functions whose cumulative time it is) of the split; stepping is what remains of simulate()
_SETUP = {"build_scenario": ("spec.py", "build_scenario"), "resolve": ("system.py", "resolve"),
          "instantiate_initialize": ("master.py", "start")}


def split(n: int) -> dict:
    """Seconds per native run: set-up parts, stepping, the rest (classify, result), over n worker-path jobs."""
    from orchestrator.campaign.spec import load_campaign, prepare
    from orchestrator.campaign.worker import _execute

    prepared = prepare(load_campaign(CAMPAIGN, ["implementation=native"]))
    crit = prepared.criterion.as_dict()
    jobs = []
    for i in range(n):
        v = prepared.variations[i % len(prepared.variations)]
        units = v.search.lo + (v.search.hi - v.search.lo) * (i % 5 + 1) // 8  # delays across the range
        jobs.append({"campaign": prepared.hash, "variation": v.index, "units": units,
                     "delay_s": float(f"{units * v.resolution:.12g}"), "base": v.base, "criterion": crit,
                     "fmus": prepared.fmus, "timeout_s": None, "repetition": 0, "seed": None})
    _execute(jobs[0])  # extraction and the first dlopen of each FMU: once per worker, not per run
    wall0, cpu0 = time.perf_counter(), time.process_time()
    plain = [_execute(job) for job in jobs]
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    profile = cProfile.Profile()
    t0 = time.perf_counter()
    profile.enable()
    results = [_execute(job) for job in jobs]
    profile.disable()
    total = time.perf_counter() - t0
    stats = pstats.Stats(profile).stats  # (file, line, name) -> (cc, nc, tt, ct, callers)

    def cumulative(file: str, name: str) -> float:
        return sum(v[3] for (f, _, fn), v in stats.items() if fn == name and f.endswith(file))

    parts = {label: cumulative(*where) for label, where in _SETUP.items()}
    simulate = cumulative("simulation.py", "simulate")
    parts["stepping"] = simulate - parts["instantiate_initialize"]
    parts["classify_and_rest"] = cumulative("worker.py", "_execute") - simulate - parts["build_scenario"] \
        - parts["resolve"]
    profiled = sum(parts.values())
    steps = sum(r["steps"] for r in results)
    assert [r["verdict"] for r in plain] == [r["verdict"] for r in results]
    return {"runs": n, "wall_s_per_run": round(wall / n, 4), "cpu_s_per_run": round(cpu / n, 4),
            "wall_s_per_run_profiled": round(total / n, 4),
            "base_steps_per_run": round(steps / n),
            "s_per_run": {k: round(v / n, 4) for k, v in parts.items()},
            "share": {k: round(v / profiled, 3) for k, v in parts.items()},
            "setup_share": round(sum(parts[k] for k in _SETUP) / profiled, 3),
            "note": "cProfile adds its own cost to every Python call, so the shares matter more than the seconds"}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--json", type=Path)
    parser.add_argument("--skip-python", action="store_true", help="native campaign only (no margins comparison)")
    parser.add_argument("--split-runs", type=int, default=10, help="native runs profiled for the split")
    parser.add_argument("--keep", type=Path, help="keep the campaign folders here")
    args = parser.parse_args()
    kernel = check_step_kernel("bench_campaign_native.py")
    with tempfile.TemporaryDirectory(prefix="qcs_bench_campaign_native_") as tmp:
        report = measure(Path(tmp), kernel, args.skip_python, args.split_runs)
        if args.keep:
            shutil.copytree(tmp, args.keep, dirs_exist_ok=True)
    return emit(report, args.json)


def measure(work: Path, kernel: dict, skip_python: bool, split_runs: int) -> dict:
    report = {"workload": f"{CAMPAIGN.relative_to(HERE.parent)} (156 runs of 20 s at 1 kHz), {WORKERS} local "
                          f"workers", "step_kernel": kernel, "cpus": len(os.sched_getaffinity(0)),
              "load_average_before": os.getloadavg()}
    native = run(work / "native", ["implementation=native"])
    report["native"] = {k: v for k, v in native.items() if k != "margins"}
    report["native"]["target_s"] = f"<= {TARGET_S:g}"
    report["native"]["within_target"] = native["wall_s"] <= TARGET_S
    if not skip_python:
        python = run(work / "python", [])
        report["python"] = {k: v for k, v in python.items() if k != "margins"}
        report["speedup_native_over_python"] = round(python["wall_s"] / native["wall_s"], 2)
        report["same_margins"] = native["margins"] == python["margins"]
        report["margins_differ"] = [(n, p) for n, p in zip(native["margins"], python["margins"]) if n != p]
    report["margins"] = native["margins"]
    report["native_run_split"] = split(split_runs)
    # what the two workers would take on two idle cores: the runs' CPU, split evenly (start-up not included)
    report["native"]["cpu_bound_estimate_s"] = round(
        native["runs"] * report["native_run_split"]["cpu_s_per_run"] / WORKERS, 1)
    report["load_average_after"] = os.getloadavg()
    return report


if __name__ == "__main__":
    sys.exit(main())
