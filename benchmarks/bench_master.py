"""Per FMU-step cost of the master against the bare FMI calls, a naive FMPy loop, and libcosim.

Setup (issue 2): one pythonfmu FMU with 12 inputs fed by its own 12 outputs through a one-step delayed
connection (so the inputs change every step) and all 12 outputs recorded every step. Baselines, measured in
the same process and run, interleaved, best of several repeats:

* bare:  set 12 + doStep + get 12 through pre-built ctypes arrays, calling FMPy's loaded C functions directly;
* naive: FMPy's setReal/getReal with Python lists, and doStep;
* master: orchestrator.master.Master (delay lines, scheduling, changed-only setting, recording, divergence
  guard, all included), per macro step;
* master_loop_without_fmi: the master loop with the FMI calls replaced by no-ops. The values then never
  change, so the changed-input detection takes its fast path (one bytes comparison): a lower bound of the
  master's own cost, not all of it;
* libcosim: the same FMU and self-connection under libcosim (C++), for comparison.

Run: python benchmarks/bench_master.py [--steps 20000] [--repeats 5] [--json out.json]
"""
from __future__ import annotations

import argparse
import ctypes
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from benchmarks.report import emit  # noqa: E402
from orchestrator.build import build_fmu  # noqa: E402
from orchestrator.fmu import FmuInstance, load_model  # noqa: E402

N = 12
H = 0.001


def scenario_text(fmu: Path, stop: float) -> str:
    return f"""
stop_time: {stop}
base_step: {H}
components:
  echo:
    fmu: {fmu}
connections:
  - {{from: echo.y, to: echo.u, delay: {H}}}
record:
  interval: {H}
  variables: [echo.y]
"""


def _initialized(model, name: str):
    inst = FmuInstance(model, name)
    inst.setup_experiment(0.0, 1e9)
    inst.enter_initialization_mode()
    inst.exit_initialization_mode()
    vr_in = [model.variables[f"u[{i + 1}]"].vr for i in range(N)]
    vr_out = [model.variables[f"y[{i + 1}]"].vr for i in range(N)]
    return inst, vr_in, vr_out


def bench_bare(model, steps: int) -> float:
    inst, vr_in, vr_out = _initialized(model, "bare")
    vr_in = (ctypes.c_uint * N)(*vr_in)
    vr_out = (ctypes.c_uint * N)(*vr_out)
    buf = (ctypes.c_double * N)()
    set_real, get_real, do_step, c = inst._set_real, inst._get_real, inst._do_step, inst._component
    t = 0.0
    t0 = time.perf_counter()
    for _ in range(steps):
        set_real(c, vr_in, N, buf)  # feed back the outputs, as the master's delayed self-connection does
        do_step(c, t, H, 1)
        get_real(c, vr_out, N, buf)
        t += H
    dt = time.perf_counter() - t0
    inst.close()
    return dt / steps


def bench_naive(model, steps: int) -> float:
    inst, vr_in, vr_out = _initialized(model, "naive")
    s = inst._slave
    values = [0.0] * N
    t = 0.0
    t0 = time.perf_counter()
    for _ in range(steps):
        s.setReal(vr_in, values)
        s.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        values = s.getReal(vr_out)
        t += H
    dt = time.perf_counter() - t0
    inst.close()
    return dt / steps


def bench_master(scenario: Path, steps: int, stub_fmi: bool = False) -> tuple[float, dict]:
    """Per-step cost of the master loop; with stub_fmi the three FMI calls are no-op Python functions, which
    isolates the master's own bookkeeping (the stubs' call cost, about 0.2 us, is included)."""
    from orchestrator.master import Master
    from orchestrator.observers import DivergenceGuard, Recorder
    from orchestrator.scenario import load_scenario
    from orchestrator.system import resolve

    system = resolve(load_scenario(scenario))
    labels = [f"{c}.{v.name}" for c, v in system.record]
    recorder = Recorder(system.record_every, system.n_steps, labels)
    master = Master(system, [DivergenceGuard(None, recorder)], recorder)
    # time the stepping loop only (instantiation and initialization are per run, not per step)
    master._instantiate()
    master._initialize()
    master.record_now(0)
    if stub_fmi:
        for r in master.runners:
            r.set_real = r.get_real = r.do_step = _no_op
    for obs in master.observers:
        obs.start(master)
    t0 = time.perf_counter()
    k = 0
    n = system.n_steps
    while k < n:
        stop = min([n] + [s for s in (o.next_step(k) for o in master.observers) if s is not None])
        master._advance(k, stop)
        k = stop
        master.k = k
        for o in master.observers:
            o.observe(master, k)
    dt = time.perf_counter() - t0
    counts = {"recorded_rows": recorder.count}
    for inst in master.instances.values():
        inst.close()
    return dt / steps, counts


def _no_op(*args) -> int:
    return 0


def bench_libcosim(fmu: Path, steps: int) -> float | None:
    try:
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
        from libcosimpy.CosimObserver import CosimObserver
        from libcosimpy.CosimSlave import CosimLocalSlave
    except ImportError:
        return None
    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_step_size(int(H * 1e9))
    i = ex.add_local_slave(CosimLocalSlave(fmu_path=str(fmu), instance_name="echo"))
    refs = {(v.name.decode() if isinstance(v.name, bytes) else v.name): v.reference for v in ex.slave_variables(i)}
    for k in range(N):
        ex.connect_real_variables(i, refs[f"y[{k + 1}]"], i, refs[f"u[{k + 1}]"])
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    ex.step(10)
    t0 = time.perf_counter()
    ex.step(steps)
    return (time.perf_counter() - t0) / steps


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=5000)
    p.add_argument("--repeats", type=int, default=20)
    p.add_argument("--json", type=Path)
    args = p.parse_args()
    fmu = build_fmu(HERE / "fmu_sources" / "bench_echo_fmu.py").path
    model = load_model(fmu)
    with tempfile.TemporaryDirectory() as tmp:
        scenario = Path(tmp) / "bench.yaml"
        scenario.write_text(scenario_text(fmu, args.steps * H))
        results: dict[str, list[float]] = {"bare": [], "naive": [], "master": [], "master_loop_without_fmi": [],
                                           "libcosim": []}
        bench_bare(model, 1000)  # warm-up: first instantiation in a process is slow
        for _ in range(args.repeats):
            results["bare"].append(bench_bare(model, args.steps))
            results["naive"].append(bench_naive(model, args.steps))
            results["master"].append(bench_master(scenario, args.steps)[0])
            results["master_loop_without_fmi"].append(bench_master(scenario, args.steps, stub_fmi=True)[0])
            if len(results["libcosim"]) < 3:  # about 10x slower; three repeats are plenty
                lc = bench_libcosim(fmu, args.steps)
                if lc is not None:
                    results["libcosim"].append(lc)
    # This machine's timings drift by +-30 % between runs (shared cores): the minimum over many short,
    # interleaved repeats is the stable estimate of each loop's own cost; the median is reported too.
    best = {k: min(v) for k, v in results.items() if v}
    report = {"steps": args.steps, "repeats": args.repeats,
              "us_per_fmu_step": {k: round(v * 1e6, 2) for k, v in best.items()},
              "us_per_fmu_step_median": {k: round(sorted(v)[len(v) // 2] * 1e6, 2) for k, v in results.items() if v},
              "master_over_bare": round(best["master"] / best["bare"], 3),
              "naive_over_bare": round(best["naive"] / best["bare"], 3),
              "target_master_over_bare": 1.15}
    if "libcosim" in best:
        report["libcosim_over_bare"] = round(best["libcosim"] / best["bare"], 3)
    return emit(report, args.json)


if __name__ == "__main__":
    sys.exit(main())
