"""Section 3.4 hover (reference, outer loop, inner loop, plant; 20 s): co-simulation against one Python loop.

The baseline (benchmarks/closed_loop_baseline.py) steps the same model classes at the same rates with the
master's Gauss-Seidel semantics in a single loop; tests/test_closed_loop.py checks that both give the same
trajectory. Two configurations (issue 3 targets):
  * every component at 1 ms             target: co-simulation <= 3x the baseline
  * outer loop and reference at 10 ms   target: co-simulation <= 2x the baseline at the same rates
Against the floor, benchmarks/plain_float_baseline.py (the same loop with rotor-inertia torques and motor lag
off, written as one plain-float Python loop; tests/test_plain_float_baseline.py checks it):
  * rotor torques off, all at 1 ms      target: co-simulation <= 4x the plain-float loop (issue 15)
and the real-time factors of the shipped files: section_3_4_hover.yaml >= 25, section_3_4_hover_disturbed.yaml
>= 15 (issue 15).
Where the co-simulation's time goes is measured in an extra, instrumented run: the time inside the FMI calls
(which includes the model math the FMUs run) and the master's own bookkeeping (everything else); the model
math alone is the baseline's time.

Run: python benchmarks/bench_closed_loop.py [--stop 20] [--repeats 3] [--json out.json]
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from benchmarks.closed_loop_baseline import section_3_4_hover  # noqa: E402
from benchmarks.plain_float_baseline import section_3_4_hover_plain  # noqa: E402
from benchmarks.report import check_step_kernel, emit  # noqa: E402
from orchestrator.engine.master import Master  # noqa: E402
from orchestrator.engine.observers import DivergenceGuard, Recorder  # noqa: E402
from orchestrator.scenario.schema import load_scenario  # noqa: E402
from orchestrator.scenario.system import resolve  # noqa: E402

SCENARIO = HERE.parent / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
DISTURBED = HERE.parent / "scenarios" / "chapter3" / "section_3_4_hover_disturbed.yaml"


def scenario_variant(tmp: Path, stop: float, slow: bool, source: Path = SCENARIO, rotor_torques: bool = True,
                     name: str | None = None) -> Path:
    raw = yaml.safe_load(source.read_text())
    raw["stop_time"] = stop
    if slow:
        raw["components"]["outer"]["step"] = 0.01
        raw["components"]["ref"]["step"] = 0.01
    if not rotor_torques:
        raw["components"]["plant"]["parameters"].update(rotor_inertia_torques=False, motor_time_constant=0.0)
    path = tmp / f"{name or 'hover_' + ('slow' if slow else 'fast')}.yaml"
    path.write_text(yaml.safe_dump(raw))
    return path


def run_cosim(path: Path, instrument: bool = False) -> tuple[float, float]:
    """(wall time of the run, time inside FMI calls if instrumented)."""
    system = resolve(load_scenario(path))
    labels = [f"{c}.{v.name}" for c, v in system.record]
    recorder = Recorder(system.record_every, system.n_steps, labels)
    master = Master(system, [DivergenceGuard(system.scenario.spec.divergence_limit, recorder)], recorder)
    inside = [0.0]
    if instrument:
        original = Master._initialize

        def initialize(self):
            original(self)
            for r in self.runners:  # time every step-kernel call: the FMI calls and nothing of the master
                def timed(*args, _f=r.call):
                    t0 = time.perf_counter()
                    try:
                        return _f(*args)
                    finally:
                        inside[0] += time.perf_counter() - t0
                r.call = timed
        master._initialize = initialize.__get__(master)
    t0 = time.perf_counter()
    outcome = master.run()
    wall = time.perf_counter() - t0
    assert outcome.status == "completed", outcome.reason
    return wall, inside[0]


def main() -> int:
    check_step_kernel("bench_closed_loop.py")
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--stop", type=float, default=20.0)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--json", type=Path)
    args = p.parse_args()
    report = {"stop_time_s": args.stop, "repeats": args.repeats}
    with tempfile.TemporaryDirectory() as tmp:
        for slow in (False, True):
            path = scenario_variant(Path(tmp), args.stop, slow)
            run_cosim(path)  # warm-up: FMU extraction and first instantiation
            cos, base = [], []
            for _ in range(args.repeats):
                cos.append(run_cosim(path)[0])
                base.append(section_3_4_hover(stop_time=args.stop, outer_ratio=10 if slow else 1).wall_time)
            wall_i, inside = run_cosim(path, instrument=True)
            c, b = min(cos), min(base)
            key = "outer_and_reference_10ms" if slow else "all_1ms"
            report[key] = {
                "cosim_wall_s": round(c, 3), "baseline_wall_s": round(b, 3), "ratio": round(c / b, 3),
                "target_ratio": 2.0 if slow else 3.0, "real_time_factor": round(args.stop / c, 2),
                "instrumented_run": {"wall_s": round(wall_i, 3), "inside_fmi_calls_s": round(inside, 3),
                                     "of_which_model_math_s (baseline)": round(b, 3),
                                     "fmi_and_pythonfmu_overhead_s": round(inside - b, 3),
                                     "master_bookkeeping_s": round(wall_i - inside, 3)},
            }
        report["all_1ms"]["target_real_time_factor"] = 25.0
        # the floor: rotor torques and motor lag off, against the same equations as one plain-float loop
        path = scenario_variant(Path(tmp), args.stop, False, rotor_torques=False, name="hover_plain")
        run_cosim(path)
        cos, plain = [], []
        for _ in range(args.repeats):
            cos.append(run_cosim(path)[0])
            plain.append(section_3_4_hover_plain(stop_time=args.stop)[2])
        c, b = min(cos), min(plain)
        report["rotor_torques_off_1ms_vs_plain_float"] = {
            "cosim_wall_s": round(c, 3), "plain_float_wall_s": round(b, 3), "ratio": round(c / b, 3),
            "target_ratio": 4.0, "real_time_factor": round(args.stop / c, 2)}
        path = scenario_variant(Path(tmp), args.stop, False, source=DISTURBED, name="hover_disturbed")
        run_cosim(path)
        c = min(run_cosim(path)[0] for _ in range(args.repeats))
        report["disturbed_1ms"] = {"cosim_wall_s": round(c, 3), "real_time_factor": round(args.stop / c, 2),
                                   "target_real_time_factor": 15.0}
    return emit(report, args.json)


if __name__ == "__main__":
    sys.exit(main())
