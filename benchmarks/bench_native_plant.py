"""Cost per step of the native plant QuadrotorPlantC against the pythonfmu QuadrotorPlant (issue 21).

Measured in the same process and run, interleaved, best of several repeats:

* kernel_alone: each plant FMU by itself with the Section 3.4 options (rotor-inertia torques, 30 ms motor lag, so
  the rotors, the inverse mixer and tau_g/tau_r all run), stepped through the master's compiled step kernel in a
  bare loop: set T and tau (1024 rows of a noisy hover command) + fmi2DoStep (one RK4 step of 1 ms) + get its 19
  Real outputs; microseconds per FMU step;
* hover: the Section 3.4 hover (scenarios/chapter3/section_3_4_hover.yaml) with `plant.fmu` set to each, through
  the full master: wall time, real-time factor, and the saving per plant step.

Both plants give the same trajectory bit for bit (tests/test_native_quadrotor_plant.py); this benchmark checks
that the two hover runs it times agree too before reporting them.

Run: python benchmarks/bench_native_plant.py [--stop 20] [--steps 4000] [--repeats 15] [--json out.json]
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np
import yaml

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from benchmarks.bench_native_twin import ROWS, SCENARIO, run_hover  # noqa: E402
from benchmarks.report import check_step_kernel, emit, seconds_per_step  # noqa: E402
from orchestrator.fmi.build import builtin_fmu_path  # noqa: E402
from orchestrator.fmi.fmu import FmuInstance, RealPort, StepKernel, load_model  # noqa: E402

PLANTS = ("QuadrotorPlant", "QuadrotorPlantC")
INPUTS = ("T", "tau[1]", "tau[2]", "tau[3]")
OUTPUTS = [f"{name}[{i}]" for name, n in (("p", 3), ("v", 3), ("eta", 3), ("omega", 3), ("eta_dot", 3),
                                           ("rotor_speed", 4)) for i in range(1, n + 1)]
SECTION_3_4 = {"rotor_inertia_torques": True, "motor_time_constant": 0.03}
H = 0.001


def input_rows(seed: int = 21) -> np.ndarray:
    """ROWS x 4 hover commands with noise (seeded), and the columns for the outputs."""
    rng = np.random.default_rng(seed)
    ring = np.zeros((ROWS, len(INPUTS) + len(OUTPUTS)))
    ring[:, 0] = 1.6 * 9.8 * (1.0 + rng.normal(0.0, 0.02, ROWS))
    ring[:, 1:4] = rng.normal(0.0, 0.002, (ROWS, 3))
    return ring


def bench_kernel_alone(model, steps: int) -> float:
    inst = FmuInstance(model, "plant")
    inst.setup_experiment(0.0, 1e9)
    inst.set_values(SECTION_3_4)
    inst.enter_initialization_mode()
    inst.exit_initialization_mode()
    n_in = len(INPUTS)
    kernel = StepKernel(inst, RealPort([model.variables[n].vr for n in INPUTS]),
                        RealPort([model.variables[n].vr for n in OUTPUTS]), H, input_rows(), np.zeros(n_in),
                        np.arange(n_in), np.arange(n_in, n_in + len(OUTPUTS)), np.zeros(n_in),
                        np.zeros(n_in, bool))
    return seconds_per_step(kernel, inst, steps, H)


def hover_variant(folder: Path, plant: str, stop: float) -> Path:
    raw = yaml.safe_load(SCENARIO.read_text())
    raw["stop_time"] = stop
    raw["components"]["plant"]["fmu"] = plant  # the one line that swaps the plant
    raw.pop("divergence", None)  # (it finds the vehicle by the identifier QuadrotorPlant) divergence_limit stays
    path = folder / f"hover_{plant}.yaml"
    path.write_text(yaml.safe_dump(raw))
    return path


def interleaved(repeats: int, measure) -> dict[str, list]:
    """measure(plant) for each plant in turn, ``repeats`` rounds, after one warm-up round (extraction, first
    instantiation): the results by plant."""
    for name in PLANTS:
        measure(name)
    results: dict[str, list] = {name: [] for name in PLANTS}
    for _ in range(repeats):
        for name in PLANTS:
            results[name].append(measure(name))
    return results


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--stop", type=float, default=20.0, help="hover length [s] (default 20)")
    p.add_argument("--hover-repeats", type=int, default=3)
    p.add_argument("--steps", type=int, default=4000, help="kernel-alone steps per repeat")
    p.add_argument("--repeats", type=int, default=15, help="kernel-alone repeats")
    p.add_argument("--json", type=Path)
    args = p.parse_args()
    kernel = check_step_kernel("bench_native_plant.py")
    models = {name: load_model(builtin_fmu_path(name)) for name in PLANTS}
    alone = interleaved(args.repeats, lambda name: bench_kernel_alone(models[name], args.steps))
    with tempfile.TemporaryDirectory() as tmp:
        paths = {name: hover_variant(Path(tmp), name, args.stop) for name in PLANTS}
        hovers = interleaved(args.hover_repeats, lambda name: run_hover(paths[name]))
    python, native = PLANTS
    n_steps = hovers[python][0][2]
    same = all(a[1].tobytes() == b[1].tobytes() for a, b in zip(hovers[python], hovers[native]))
    us = {name: min(v) * 1e6 for name, v in alone.items()}
    wall = {name: min(run[0] for run in v) for name, v in hovers.items()}
    report = {
        "kernel_alone": {"steps": args.steps, "repeats": args.repeats, "parameters": SECTION_3_4,
                         "us_per_fmu_step": {name: round(v, 3) for name, v in us.items()},
                         "python_over_native": round(us[python] / us[native], 1)},
        "hover_section_3_4": {"stop_time_s": args.stop, "steps": n_steps, "repeats": args.hover_repeats,
                              "wall_s": {name: round(v, 3) for name, v in wall.items()},
                              "real_time_factor": {name: round(args.stop / v, 1) for name, v in wall.items()},
                              "saving_us_per_plant_step": round((wall[python] - wall[native]) / n_steps * 1e6, 3),
                              "python_over_native": round(wall[python] / wall[native], 3),
                              "results_bit_identical": same},
        "step_kernel": kernel,
    }
    if not same:
        print("bench_native_plant.py: the two hover runs differ; the plants are not twins", file=sys.stderr)
    emit(report, args.json)
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
