"""Cost per step of the native inner loop AttitudeControllerC against the pythonfmu AttitudeController (issue 13 §3).

Measured in the same process and run, interleaved, best of several repeats:

* kernel_alone: each inner-loop FMU by itself, stepped through the master's compiled step kernel in a bare loop
  (no master): set its 15 inputs (which change every step: 1024 rows of a slow attitude manoeuvre with noise)
  + fmi2DoStep + get tau[1..3]; microseconds per FMU step. The Python figure is the pythonfmu call path plus
  the model math on floats; the native one is the FMI call itself;
* hover: the Section 3.4 hover (scenarios/chapter3/section_3_4_hover.yaml, reference, outer loop, inner loop
  and plant at 1 ms) with `inner.fmu` set to each, through the full master (recording, divergence guard):
  wall time, real-time factor, and the saving per inner-loop step (the difference of the two walls over the
  number of steps), which the kernel-alone difference predicts.

Both inner loops give the same trajectory bit for bit (tests/test_native_attitude_controller.py); this
benchmark checks that the two hover runs it times agree too before reporting them.

Run: python benchmarks/bench_native_twin.py [--stop 20] [--steps 4000] [--repeats 15] [--json out.json]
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

from benchmarks.report import check_step_kernel, emit, seconds_per_step  # noqa: E402
from orchestrator.fmi.build import builtin_fmu_path  # noqa: E402
from orchestrator.fmi.fmu import FmuInstance, RealPort, StepKernel, load_model  # noqa: E402
from orchestrator.engine.master import Master  # noqa: E402
from orchestrator.engine.observers import DivergenceGuard, Recorder  # noqa: E402
from orchestrator.scenario.schema import load_scenario  # noqa: E402
from orchestrator.scenario.system import resolve  # noqa: E402

SCENARIO = HERE.parent / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
INNER_LOOPS = ("AttitudeController", "AttitudeControllerC")
INPUTS = ("eta", "omega", "eta_d", "eta_d_dot", "eta_d_ddot")
H = 0.001
ROWS = 1024


def input_rows(seed: int = 13) -> np.ndarray:
    """ROWS x 15 inputs of a slow attitude manoeuvre with noise (seeded), and 3 columns for tau."""
    rng = np.random.default_rng(seed)
    k = np.arange(ROWS)[:, None]
    ring = np.zeros((ROWS, 18))
    ring[:, 0:3] = 0.2 * np.sin(0.01 * k + np.arange(3)) + rng.normal(0.0, 0.01, (ROWS, 3))
    ring[:, 3:6] = rng.normal(0.0, 0.3, (ROWS, 3))
    ring[:, 6:9] = 0.1 * np.cos(0.01 * k + np.arange(3))
    ring[:, 9:15] = rng.normal(0.0, 0.1, (ROWS, 6))
    return ring


def bench_kernel_alone(model, steps: int) -> float:
    inst = FmuInstance(model, "inner")
    inst.setup_experiment(0.0, 1e9)
    inst.enter_initialization_mode()
    inst.exit_initialization_mode()
    vr_in = [model.variables[f"{n}[{i}]"].vr for n in INPUTS for i in (1, 2, 3)]
    vr_out = [model.variables[f"tau[{i}]"].vr for i in (1, 2, 3)]
    ring = input_rows()
    kernel = StepKernel(inst, RealPort(vr_in), RealPort(vr_out), H, ring, np.zeros(15), np.arange(15),
                        np.arange(15, 18), np.zeros(15), np.zeros(15, bool))
    return seconds_per_step(kernel, inst, steps, H)


def hover_variant(folder: Path, inner: str, stop: float) -> Path:
    raw = yaml.safe_load(SCENARIO.read_text())
    raw["stop_time"] = stop
    raw["components"]["inner"]["fmu"] = inner  # the one line that swaps the inner loop
    path = folder / f"hover_{inner}.yaml"
    path.write_text(yaml.safe_dump(raw))
    return path


def run_hover(path: Path) -> tuple[float, np.ndarray, int]:
    """(wall time of the master's run, the recorded rows, the number of base steps)."""
    system = resolve(load_scenario(path))
    labels = [f"{c}.{v.name}" for c, v in system.record]
    recorder = Recorder(system.record_every, system.n_steps, labels)
    master = Master(system, [DivergenceGuard(system.scenario.spec.divergence_limit, recorder)], recorder)
    t0 = time.perf_counter()
    outcome = master.run()
    wall = time.perf_counter() - t0
    if outcome.status != "completed":
        raise RuntimeError(f"{path.name}: {outcome.status}: {outcome.reason}")
    return wall, recorder.data[:recorder.count].copy(), system.n_steps


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--stop", type=float, default=20.0, help="hover length [s] (default 20)")
    p.add_argument("--hover-repeats", type=int, default=3)
    p.add_argument("--steps", type=int, default=4000, help="kernel-alone steps per repeat")
    p.add_argument("--repeats", type=int, default=15, help="kernel-alone repeats")
    p.add_argument("--json", type=Path)
    args = p.parse_args()
    kernel = check_step_kernel("bench_native_twin.py")
    models = {name: load_model(builtin_fmu_path(name)) for name in INNER_LOOPS}
    alone: dict[str, list[float]] = {name: [] for name in INNER_LOOPS}
    for name in INNER_LOOPS:
        bench_kernel_alone(models[name], 500)  # warm-up: extraction, first instantiation
    for _ in range(args.repeats):
        for name in INNER_LOOPS:
            alone[name].append(bench_kernel_alone(models[name], args.steps))
    walls: dict[str, list[float]] = {name: [] for name in INNER_LOOPS}
    rows: dict[str, np.ndarray] = {}
    with tempfile.TemporaryDirectory() as tmp:
        paths = {name: hover_variant(Path(tmp), name, args.stop) for name in INNER_LOOPS}
        for name in INNER_LOOPS:
            run_hover(paths[name])  # warm-up
        for _ in range(args.hover_repeats):
            for name in INNER_LOOPS:
                wall, rows[name], n_steps = run_hover(paths[name])
                walls[name].append(wall)
    python, native = INNER_LOOPS
    same = rows[python].tobytes() == rows[native].tobytes()
    best_alone = {name: min(v) for name, v in alone.items()}
    best_wall = {name: min(v) for name, v in walls.items()}
    report = {
        "kernel_alone": {
            "steps": args.steps, "repeats": args.repeats,
            "us_per_fmu_step": {name: round(v * 1e6, 3) for name, v in best_alone.items()},
            "us_per_fmu_step_median": {name: round(sorted(v)[len(v) // 2] * 1e6, 3) for name, v in alone.items()},
            "python_over_native": round(best_alone[python] / best_alone[native], 1),
            "saving_us_per_step": round((best_alone[python] - best_alone[native]) * 1e6, 3)},
        "hover_section_3_4": {
            "stop_time_s": args.stop, "base_step_s": H, "steps": n_steps, "repeats": args.hover_repeats,
            "wall_s": {name: round(v, 3) for name, v in best_wall.items()},
            "real_time_factor": {name: round(args.stop / v, 1) for name, v in best_wall.items()},
            "us_per_base_step": {name: round(v / n_steps * 1e6, 3) for name, v in best_wall.items()},
            "saving_us_per_inner_step": round((best_wall[python] - best_wall[native]) / n_steps * 1e6, 3),
            "python_over_native": round(best_wall[python] / best_wall[native], 3),
            "results_bit_identical": same},
        "step_kernel": kernel,
    }
    if not same:
        print("bench_native_twin.py: the two hover runs differ; the inner loops are not twins", file=sys.stderr)
    emit(report, args.json)
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
