"""The shipped Section 3.4 hover as one plain C loop (benchmarks/plain_c_baseline.c) against the co-simulation
with the Python FMUs, measured in one run (issue 21, "How it is shown").

* c_loop: the C loop alone (compiled with the project's compiler flags, the flags of orchestrator.fmi.build less the
  shared-library ones), best of several repeats inside one process, printing excluded: the physical limit of this
  machine for this model;
* python: the shipped scenario through the full master (recording, divergence guard), every component the pythonfmu
  FMU, best of a few repeats;
* the ratio python / c_loop, and each real-time factor.

Before reporting, the C trajectory is compared with the master's recording: it must be bit-identical (the C loop
performs the Python models' operations in their order; tests/test_plain_c_baseline.py checks the same).

Run: python benchmarks/bench_plain_c_baseline.py [--stop 20] [--c-repeats 20] [--python-repeats 3] [--json out.json]
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from benchmarks.report import check_step_kernel, emit  # noqa: E402

SOURCE = HERE / "plain_c_baseline.c"
SCENARIO = HERE.parent / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
_LIBRARY_ONLY = ("-shared", "-fPIC", "-fvisibility=hidden")


def compile_baseline(target: Path) -> list[str]:
    """Compile plain_c_baseline.c into the executable ``target`` with the project's compiler and flags (those
    orchestrator.fmi.build compiles the native FMUs with, less the shared-library ones); the command used."""
    from orchestrator.fmi import build

    flags = [f for f in build.C_FLAGS if f not in _LIBRARY_ONLY]
    cmd = [*build._compiler(), *flags, "-Wall", "-Wextra", "-Werror", str(SOURCE), "-o", str(target),
           *build.NATIVE_LIBRARIES]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{proc.stderr}")
    return cmd


def run_baseline(executable: Path, stop_time: float, repeats: int = 1) -> tuple[np.ndarray, float]:
    """(the recorded rows: time and the scenario's 26 recorded values, best loop seconds of ``repeats``)."""
    proc = subprocess.run([str(executable), repr(stop_time), str(repeats)], capture_output=True, text=True,
                          timeout=600, check=True)
    rows = np.array([[float(x) for x in line.split()] for line in proc.stdout.splitlines()])
    (seconds,) = [float(line.split()[1]) for line in proc.stderr.splitlines() if line.startswith("loop_seconds ")]
    return rows, seconds


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--stop", type=float, default=20.0, help="hover length [s] (default 20, the scenario's)")
    p.add_argument("--c-repeats", type=int, default=20)
    p.add_argument("--python-repeats", type=int, default=3)
    p.add_argument("--json", type=Path)
    args = p.parse_args()
    kernel = check_step_kernel("bench_plain_c_baseline.py")
    import yaml

    from benchmarks.bench_native_twin import run_hover

    with tempfile.TemporaryDirectory(prefix="qcs_plain_c_") as tmp:
        executable = Path(tmp) / "plain_c_baseline"
        command = compile_baseline(executable)
        rows_c, c_seconds = run_baseline(executable, args.stop, args.c_repeats)
        raw = yaml.safe_load(SCENARIO.read_text())
        raw["stop_time"] = args.stop
        scenario = Path(tmp) / SCENARIO.name
        scenario.write_text(yaml.safe_dump(raw))
        walls, rows_python, n_steps = [], None, 0
        for _ in range(args.python_repeats):
            wall, rows_python, n_steps = run_hover(scenario)
            walls.append(wall)
    python_wall = min(walls)
    same = rows_python.shape == rows_c.shape and rows_python[:, 1:].tobytes() == rows_c[:, 1:].tobytes()
    report = {
        "benchmark": "plain_c_baseline",
        "scenario": str(SCENARIO.relative_to(HERE.parent)),
        "stop_time_s": args.stop,
        "base_steps": n_steps,
        "c_compile": " ".join(Path(a).name if "/" in a else a for a in command),
        "c_loop_s": c_seconds,
        "python_wall_s": round(python_wall, 4),
        "python_over_c": round(python_wall / c_seconds, 1),
        "real_time_factor": {"c_loop": round(args.stop / c_seconds, 1), "python": round(args.stop / python_wall, 1)},
        "us_per_base_step": {"c_loop": round(c_seconds / n_steps * 1e6, 4),
                             "python": round(python_wall / n_steps * 1e6, 3)},
        "trajectories_bit_identical": same,
        "step_kernel": kernel,
    }
    if not same:
        print("bench_plain_c_baseline.py: the C loop's trajectory differs from the co-simulation's", file=sys.stderr)
    emit(report, args.json)
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
