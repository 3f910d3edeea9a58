"""Per FMU-step cost of the master against the bare FMI calls, a naive FMPy loop, and libcosim.

Setup (issue 2): one pythonfmu FMU with 12 inputs fed by its own 12 outputs through a one-step delayed
connection (so the inputs change every step) and all 12 outputs recorded every step. Measured in the same
process and run, interleaved, best of several repeats:

* bare:  set 12 + doStep + get 12 through pre-built ctypes arrays, calling FMPy's loaded C functions directly
  (the issue's baseline);
* naive: FMPy's setReal/getReal with Python lists, and doStep;
* master: orchestrator.master.Master (delay lines, scheduling, changed-only setting, recording, divergence
  guard, all included), per macro step, with the compiled step kernel (orchestrator/_fmi_step.c) that makes
  the three FMI calls from C: it is cheaper than the bare ctypes loop, because ctypes' own argument
  conversion costs more than all of the master's bookkeeping;
* master_python_kernel: the same master with the kernel's Python implementation (QCS_STEP_KERNEL=python),
  what an installation without a C compiler gets;
* kernel_alone: the compiled kernel called in a bare Python loop, no master: the floor, so that
  master / kernel_alone is the master's own cost;
* libcosim: the same FMU and self-connection under libcosim (C++), for comparison.

Run: python benchmarks/bench_master.py [--steps 2000] [--repeats 40] [--json out.json]
"""
from __future__ import annotations

import argparse
import ctypes
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from benchmarks.report import emit  # noqa: E402
from orchestrator.build import build_fmu  # noqa: E402
from orchestrator.fmu import FmuInstance, RealPort, StepKernel, _fmi_step, load_model  # noqa: E402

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


def bench_kernel_alone(model, steps: int) -> float:
    inst, vr_in, vr_out = _initialized(model, "kernel")
    ring = np.zeros((2, N))  # the same self-connection: outputs to row k + 1, inputs from row k
    cols = np.arange(N)
    kernel = StepKernel(inst, RealPort(vr_in), RealPort(vr_out), H, ring, np.zeros(N), cols, cols, np.zeros(N),
                        np.zeros(N, bool), implementation="c")
    call, state = kernel.call, kernel.state
    t0 = time.perf_counter()
    for k in range(steps):
        if call(state, k, k * H):
            raise RuntimeError(inst.log)
    dt = time.perf_counter() - t0
    inst.close()
    return dt / steps


def bench_master(scenario: Path, steps: int, implementation: str = "c") -> float:
    """Per-step cost of the master's stepping loop (instantiation and initialization are per run: not timed)."""
    from orchestrator.master import Master
    from orchestrator.observers import DivergenceGuard, Recorder
    from orchestrator.scenario import load_scenario
    from orchestrator.system import resolve

    previous = os.environ.get("QCS_STEP_KERNEL")
    os.environ["QCS_STEP_KERNEL"] = implementation
    try:
        system = resolve(load_scenario(scenario))
        labels = [f"{c}.{v.name}" for c, v in system.record]
        recorder = Recorder(system.record_every, system.n_steps, labels)
        master = Master(system, [DivergenceGuard(None, recorder)], recorder)
        master.start()
        assert master.runners[0].kernel.implementation == implementation
        t0 = time.perf_counter()
        master.advance_to(system.n_steps)
        dt = time.perf_counter() - t0
    finally:
        if previous is None:
            del os.environ["QCS_STEP_KERNEL"]
        else:
            os.environ["QCS_STEP_KERNEL"] = previous
    # y = u + 1 fed back one step late: the outputs count the steps, so a wrong loop cannot go unnoticed
    assert recorder.count == steps + 1 and np.all(recorder.rows[-1, 1:] == recorder.rows[-2, 1:] + 1)
    for inst in master.instances.values():
        inst.close()
    return dt / steps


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
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--repeats", type=int, default=40)
    p.add_argument("--json", type=Path)
    args = p.parse_args()
    fmu = build_fmu(HERE / "fmu_sources" / "bench_echo_fmu.py").path
    model = load_model(fmu)
    with tempfile.TemporaryDirectory() as tmp:
        scenario = Path(tmp) / "bench.yaml"
        scenario.write_text(scenario_text(fmu, args.steps * H))
        names = ["bare", "naive", "master", "master_python_kernel", "kernel_alone", "libcosim"]
        results: dict[str, list[float]] = {k: [] for k in names}
        compiled = _fmi_step is not None
        bench_bare(model, 1000)  # warm-up: first instantiation in a process is slow
        for _ in range(args.repeats):
            results["bare"].append(bench_bare(model, args.steps))
            results["naive"].append(bench_naive(model, args.steps))
            if compiled:
                results["master"].append(bench_master(scenario, args.steps, "c"))
                results["kernel_alone"].append(bench_kernel_alone(model, args.steps))
            results["master_python_kernel"].append(bench_master(scenario, args.steps, "python"))
            if len(results["libcosim"]) < 3:  # about 10x slower; three repeats are plenty
                lc = bench_libcosim(fmu, args.steps)
                if lc is not None:
                    results["libcosim"].append(lc)
    # This machine's timings drift by +-30 % between runs (shared cores): the minimum over many short,
    # interleaved repeats is the stable estimate of each loop's own cost; the median is reported too.
    best = {k: min(v) for k, v in results.items() if v}
    report = {"steps": args.steps, "repeats": args.repeats, "compiled_step_kernel": compiled,
              "us_per_fmu_step": {k: round(v * 1e6, 2) for k, v in best.items()},
              "us_per_fmu_step_median": {k: round(sorted(v)[len(v) // 2] * 1e6, 2) for k, v in results.items() if v},
              "naive_over_bare": round(best["naive"] / best["bare"], 3),
              "master_python_kernel_over_bare": round(best["master_python_kernel"] / best["bare"], 3),
              "target_master_over_bare": 1.15}
    if compiled:
        report["master_over_bare"] = round(best["master"] / best["bare"], 3)
        report["master_over_kernel_alone"] = round(best["master"] / best["kernel_alone"], 3)
    if "libcosim" in best:
        report["libcosim_over_bare"] = round(best["libcosim"] / best["bare"], 3)
    return emit(report, args.json)


if __name__ == "__main__":
    sys.exit(main())
