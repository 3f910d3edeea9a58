"""The shipped Section 3.4 hover with every component its pythonfmu FMU as FMI 2.0 (the baseline) and as FMI 3.0
(fmi_version: 3: the same Python slaves behind qcs_fmi3_python.c, stepped by the master's FMI 3 import,
orchestrator/fmi/fmi3.py), measured in one run, interleaved, best of ``--repeats``; also with
implementation: native (the C twins as FMI 2.0 and FMI 3.0). Reported: wall and CPU seconds of each whole run
(orchestrator.run: resolution, instantiation, stepping, results) and the ratio FMI 3 / FMI 2 of each pair. Before
reporting, each FMI 3.0 run must equal its FMI 2.0 run bit for bit.

Run: python benchmarks/bench_python_fmi3.py [--stop 10] [--repeats 3] [--json out.json]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import orchestrator  # noqa: E402
from benchmarks.report import emit  # noqa: E402

SCENARIO = HERE.parent / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
VARIANTS = {"python_fmi2": ("python", 2), "python_fmi3": ("python", 3),
            "native_fmi2": ("native", 2), "native_fmi3": ("native", 3)}


def run_variant(implementation: str, fmi_version: int, stop: float) -> tuple[float, float, np.ndarray]:
    settings = [f"stop_time={stop}", f"implementation={implementation}", f"fmi_version={fmi_version}"]
    t0, c0 = time.perf_counter(), time.process_time()
    result = orchestrator.run(SCENARIO, set=settings)  # in memory, in this process (its CPU time counts)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    if result.outcome.status != "completed":
        raise SystemExit(f"{implementation} FMI {fmi_version}: {result.outcome.status}: {result.outcome.reason}")
    return wall, cpu, np.asarray(result.rows, dtype=float)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--stop", type=float, default=10.0, help="simulated seconds of the hover (default 10)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    best = {name: [float("inf"), float("inf")] for name in VARIANTS}
    rows: dict[str, np.ndarray] = {}
    for name, (implementation, version) in VARIANTS.items():  # builds and warms the caches
        rows[name] = run_variant(implementation, version, args.stop)[2]
    for pair in ("python", "native"):
        if rows[f"{pair}_fmi2"].tobytes() != rows[f"{pair}_fmi3"].tobytes():
            raise SystemExit(f"{pair}: the FMI 3.0 run differs from the FMI 2.0 run")
    for _ in range(args.repeats):
        for name, (implementation, version) in VARIANTS.items():
            wall, cpu, _ = run_variant(implementation, version, args.stop)
            best[name] = [min(best[name][0], wall), min(best[name][1], cpu)]
    result = {"scenario": SCENARIO.name, "stop_time_s": args.stop, "repeats": args.repeats,
              "runs": {name: {"wall_s": w, "cpu_s": c} for name, (w, c) in best.items()},
              "ratios_fmi3_over_fmi2": {pair: {"wall": best[f"{pair}_fmi3"][0] / best[f"{pair}_fmi2"][0],
                                               "cpu": best[f"{pair}_fmi3"][1] / best[f"{pair}_fmi2"][1]}
                                        for pair in ("python", "native")}}
    emit(result, args.json)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
