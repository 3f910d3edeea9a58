"""The shipped Section 3.4 hover all Python, all native through the block stepper, all native through the per-step
Python loop, and the plain C loop of the same equations (benchmarks/plain_c_baseline.c), measured in one run
(issue 21, "A master that keeps up").

* python: every component its pythonfmu FMU, the master as shipped (block stepper with the compiled kernel);
* native_block: ``implementation: native``, the block stepper (_fmi_step.advance runs blocks of macro steps in C);
* native_per_step: ``implementation: native``, today's Python loop calling the compiled kernel per FMU step
  (QCS_STEP_KERNEL=c-step: Master(stepping="per-step"));
* c_loop: the plain C loop alone, best of several repeats in its own process.

Each master variant is run through Master.run with the recording and the divergence guard (as benchmarks/
bench_native_twin.run_hover does), best of ``--repeats``, interleaved. Two times per variant: ``run`` (the whole of
Master.run: instantiation, initialization, stepping, closing) and ``stepping`` (Master.advance_to only, wall and
CPU time of the process: on a loaded machine the CPU time is the steadier figure). Reported:
the ratios python / native_block (the issue's target: >= 20) and native_block / c_loop (target: <= 3), for both
times, and the per-step variant for comparison. Before reporting, the two native runs must agree bit for bit and
the native run must equal the Python one to 1e-12 (relative, per recorded value).

Run: python benchmarks/bench_native_hover.py [--stop 20] [--repeats 3] [--c-repeats 20] [--json out.json]
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from benchmarks.bench_plain_c_baseline import compile_baseline, run_baseline  # noqa: E402
from benchmarks.report import check_step_kernel, emit  # noqa: E402
from orchestrator.engine.master import Master  # noqa: E402
from orchestrator.engine.observers import DivergenceGuard, Recorder  # noqa: E402
from orchestrator.scenario.schema import load_scenario  # noqa: E402
from orchestrator.scenario.system import resolve  # noqa: E402

SCENARIO = HERE.parent / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
TIMES = ("run_s", "stepping_s", "stepping_cpu_s")
VARIANTS = {"python": ("python", "block"), "native_block": ("native", "block"),
            "native_per_step": ("native", "per-step")}


def run_variant(path: Path, stepping: str) -> tuple[float, float, float, np.ndarray, int]:
    """(wall seconds of Master.run, wall and CPU seconds in Master.advance_to, the recorded rows, base steps)."""
    system = resolve(load_scenario(path))
    labels = [f"{c}.{v.name}" for c, v in system.record]
    recorder = Recorder(system.record_every, system.n_steps, labels)
    master = Master(system, [DivergenceGuard(system.scenario.spec.divergence_limit, recorder)], recorder,
                    stepping=stepping)
    stepping_seconds = stepping_cpu = 0.0
    advance_to = master.advance_to

    def timed(n: int) -> None:
        nonlocal stepping_seconds, stepping_cpu
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            advance_to(n)
        finally:
            stepping_seconds += time.perf_counter() - t0
            stepping_cpu += time.process_time() - c0

    master.advance_to = timed
    t0 = time.perf_counter()
    outcome = master.run()
    wall = time.perf_counter() - t0
    if outcome.status != "completed":
        raise RuntimeError(f"{path.name} ({stepping}): {outcome.status}: {outcome.reason}")
    return wall, stepping_seconds, stepping_cpu, recorder.data[:recorder.count].copy(), system.n_steps


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--stop", type=float, default=20.0, help="hover length [s] (default 20, the scenario's)")
    p.add_argument("--repeats", type=int, default=3, help="repeats of each master variant (best is reported)")
    p.add_argument("--c-repeats", type=int, default=20)
    p.add_argument("--json", type=Path)
    args = p.parse_args()
    kernel = check_step_kernel("bench_native_hover.py")
    best: dict[str, dict] = {}
    rows: dict[str, np.ndarray] = {}
    with tempfile.TemporaryDirectory(prefix="qcs_native_hover_") as tmp:
        paths = {}
        for implementation in ("python", "native"):
            raw = yaml.safe_load(SCENARIO.read_text())
            raw["stop_time"] = args.stop
            raw["implementation"] = implementation
            paths[implementation] = Path(tmp) / f"hover_{implementation}.yaml"
            paths[implementation].write_text(yaml.safe_dump(raw))
        executable = Path(tmp) / "plain_c_baseline"
        compile_baseline(executable)
        rows_c, c_seconds = run_baseline(executable, args.stop, args.c_repeats)
        n_steps = 0
        for _ in range(args.repeats):
            for name, (implementation, stepping) in VARIANTS.items():
                wall, stepping_s, cpu_s, rows[name], n_steps = run_variant(paths[implementation], stepping)
                b = best.setdefault(name, {"run_s": wall, "stepping_s": stepping_s, "stepping_cpu_s": cpu_s})
                b["run_s"], b["stepping_s"] = min(b["run_s"], wall), min(b["stepping_s"], stepping_s)
                b["stepping_cpu_s"] = min(b["stepping_cpu_s"], cpu_s)
    python, native = rows["python"], rows["native_block"]
    same_native = native.tobytes() == rows["native_per_step"].tobytes()
    close = python.shape == native.shape and bool(np.all(np.abs(native - python) <=
                                                         1e-12 * np.maximum(1.0, np.abs(python))))

    def ratio(a: float, b: float) -> float:
        return round(a / b, 2)

    report = {
        "benchmark": "native_hover",
        "scenario": str(SCENARIO.relative_to(HERE.parent)),
        "stop_time_s": args.stop,
        "base_steps": n_steps,
        "seconds": {**{name: {k: round(v, 4) for k, v in b.items()} for name, b in best.items()},
                    "c_loop": round(c_seconds, 5)},
        "us_per_base_step": {**{name: round(b["stepping_s"] / n_steps * 1e6, 3) for name, b in best.items()},
                             "c_loop": round(c_seconds / n_steps * 1e6, 4)},
        "python_over_native_block": {k: ratio(best["python"][k], best["native_block"][k]) for k in TIMES},
        "native_block_over_c_loop": {k: ratio(best["native_block"][k], c_seconds) for k in TIMES},
        "native_per_step_over_native_block": {k: ratio(best["native_per_step"][k], best["native_block"][k])
                                              for k in TIMES},
        "targets": {"python_over_native_block_at_least": 20, "native_block_over_c_loop_at_most": 3},
        "native_block_equals_per_step_bitwise": same_native,
        "native_equals_python_to_1e-12": close,
        "c_loop_equals_python_bitwise": rows_c.shape == python.shape and rows_c[:, 1:].tobytes() == python[:, 1:].tobytes(),
        "step_kernel": kernel,
    }
    if not (same_native and close):
        print("bench_native_hover.py: the runs it timed do not agree", file=sys.stderr)
    emit(report, args.json)
    return 0 if same_native and close else 1


if __name__ == "__main__":
    sys.exit(main())
