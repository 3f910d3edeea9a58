"""Wall time of each LMI solve of the delay analysis (issue 5 target: under 2 s each), Clarabel and SCS.

Run: python benchmarks/bench_lmi.py [--repeats 3] [--json out.json]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from benchmarks.report import emit  # noqa: E402
from orchestrator.analysis.emulation import emulation_bound  # noqa: E402
from orchestrator.analysis.lmi import chapter5_lmi, known_delay_lmi, unknown_delay_lmi, unknown_lambda_lmi  # noqa: E402

CASES = {
    "(4.19) known delay, eps 0.1": lambda solver: known_delay_lmi(0.1, solver=solver),
    "(4.29) unknown lambda [0.95, 1.05]": lambda solver: unknown_lambda_lmi(0.1, solver=solver),
    "(4.38) unknown delay D0 0.18, dD 0.02 (feasibility)": lambda solver: unknown_delay_lmi(0.18, 0.02, solver=solver),
    "(4.38) unknown delay D0 0.18, largest dD (search)": lambda solver: unknown_delay_lmi(0.18, solver=solver),
    "(5.9) chapter 5, eps 0.1": lambda solver: chapter5_lmi(0.1, solver=solver),
}


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--json", type=Path)
    args = p.parse_args()
    CASES["(4.19) known delay, eps 0.1"]("CLARABEL")  # warm-up: cvxpy's first canonicalisation is slow
    # no FMU is stepped here, so there is no kernel to check (the field keeps emit from reporting one)
    report: dict = {"target_s_per_solve": 2.0, "step_kernel": "not used (no FMU is stepped)", "cases": {}}
    for name, case in CASES.items():
        entry = {}
        for solver in ("CLARABEL", "SCS"):
            times, bound = [], None
            for _ in range(args.repeats):
                t0 = time.perf_counter()
                result = case(solver)
                times.append(time.perf_counter() - t0)
                bound = result.bound
            entry[solver] = {"best_s": round(min(times), 4), "bound": bound}
        report["cases"][name] = entry
    t0 = time.perf_counter()
    emulation = emulation_bound(0.0, 5.0, 0.72)
    report["emulation (5.5)-(5.8) M2 5, M1 0.72, eps 0 (bisection)"] = {
        "s": round(time.perf_counter() - t0, 4), "bound": float(emulation.d_max)}
    worst = max(v["best_s"] for e in report["cases"].values() for v in e.values())
    report["worst_s"] = worst
    report["all_under_target"] = worst < 2.0
    return emit(report, args.json)


if __name__ == "__main__":
    sys.exit(main())
