"""Wall time of the Section 3.4 hover with the native outer-loop twins (issue 21): all pythonfmu components, the
native inner loop alone (AttitudeControllerC), and with it the native outer loop and reference (OuterLoopC,
ReferenceC), through the full master, interleaved, best of several repeats. The runs must agree bit for bit
(tests/test_native_outer_loop.py, tests/test_native_reference.py); this checks it again before reporting.

Run: python benchmarks/bench_native_outer.py [--stop 20] [--repeats 3] [--json out.json]
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from benchmarks.bench_native_twin import H, SCENARIO, run_hover  # noqa: E402
from benchmarks.report import check_step_kernel, emit  # noqa: E402
from orchestrator.scenario.schema import load_scenario  # noqa: E402

#: configuration -> the components swapped for their twins
CONFIGURATIONS = {
    "python": {},
    "native_inner": {"inner": "AttitudeControllerC"},
    "native_inner_outer_reference": {"inner": "AttitudeControllerC", "outer": "OuterLoopC", "ref": "ReferenceC"},
}


def variant(folder: Path, name: str, stop: float) -> Path:
    raw = load_scenario(SCENARIO).raw  # the base chain merged
    raw["stop_time"] = stop
    for component, fmu in CONFIGURATIONS[name].items():
        raw["components"][component]["fmu"] = fmu
    path = folder / f"hover_{name}.yaml"
    path.write_text(yaml.safe_dump(raw))
    return path


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--stop", type=float, default=20.0, help="hover length [s] (default 20)")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--json", type=Path)
    args = p.parse_args()
    kernel = check_step_kernel("bench_native_outer.py")
    walls = {name: [] for name in CONFIGURATIONS}
    rows = {}
    with tempfile.TemporaryDirectory() as tmp:
        paths = {name: variant(Path(tmp), name, args.stop) for name in CONFIGURATIONS}
        for name in CONFIGURATIONS:
            run_hover(paths[name])  # warm-up: builds, extraction
        for _ in range(args.repeats):
            for name in CONFIGURATIONS:
                wall, rows[name], n_steps = run_hover(paths[name])
                walls[name].append(wall)
    same = all(r.tobytes() == rows["python"].tobytes() for r in rows.values())
    best = {name: min(v) for name, v in walls.items()}
    report = {"hover_section_3_4": {
        "stop_time_s": args.stop, "base_step_s": H, "steps": n_steps, "repeats": args.repeats,
        "wall_s": {name: round(v, 3) for name, v in best.items()},
        "real_time_factor": {name: round(args.stop / v, 1) for name, v in best.items()},
        "us_per_base_step": {name: round(v / n_steps * 1e6, 3) for name, v in best.items()},
        "python_over_configuration": {name: round(best["python"] / v, 2) for name, v in best.items()},
        "results_bit_identical": same}, "step_kernel": kernel}
    if not same:
        print("bench_native_outer.py: the runs differ; the components are not twins", file=sys.stderr)
    emit(report, args.json)
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
