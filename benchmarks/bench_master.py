"""Per FMU-step cost of the master against the bare FMI calls, a naive FMPy loop, and libcosim.

Setup (issue 2): one pythonfmu FMU with 12 inputs fed by its own 12 outputs through a one-step delayed
connection (so the inputs change every step) and all 12 outputs recorded every step. Measured in the same
process and run, interleaved, best of several repeats:

* bare:  set 12 + doStep + get 12 through pre-built ctypes arrays, calling FMPy's loaded C functions directly
  (the issue's baseline);
* naive: FMPy's setReal/getReal with Python lists, and doStep;
* master: orchestrator.engine.master.Master (delay lines, scheduling, changed-only setting, recording, divergence
  guard, all included), per macro step, with the compiled step kernel (orchestrator/fmi/_fmi_step.c) that makes
  the three FMI calls from C: it is cheaper than the bare ctypes loop, because ctypes' own argument
  conversion costs more than all of the master's bookkeeping;
* master_python_kernel: the same master with the kernel's Python implementation (QCS_STEP_KERNEL=python),
  what an installation without a C compiler gets;
* kernel_alone: the compiled kernel called in a bare Python loop, no master: the floor, so that
  master / kernel_alone is the master's own cost;
* libcosim: the same FMU and self-connection under libcosim (C++), for comparison.

Issue 15, what one step of a pythonfmu FMU costs in itself (all through the compiled kernel, no master):

* kernel_alone_pythonfmu_binary: the echo FMU with pythonfmu 0.7.0's own binary put back (what a build without
  a C compiler ships): the FmuShell's access plans behind pythonfmu's get_real/set_real, without our binary's
  cached access functions;
* floor_null / floor_null_pythonfmu_binary: a plain pythonfmu slave with 12 inputs and 12 outputs whose
  get_real, set_real and do_step do nothing (benchmarks/fmu_sources/bench_null_fmu.py), set 12 + doStep +
  get 12: the price of the three calls themselves, through our binary and through pythonfmu's;
* floor_do_step_only / ..._pythonfmu_binary: the same FMU, doStep alone (no ports): one call.

The step kernel each figure ran is in "kernels"; without the compiled kernel the benchmark refuses to run
(benchmarks/report.py) unless QCS_STEP_KERNEL=python asks for the fallback.

Run: python benchmarks/bench_master.py [--steps 2000] [--repeats 40] [--json out.json]
"""
from __future__ import annotations

import argparse
import ctypes
import os
import sys
import tempfile
import time
import warnings
import zipfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from benchmarks.report import check_step_kernel, emit, seconds_per_step  # noqa: E402
from orchestrator.fmi.build import build_fmu, cache_dir, replace_linux_binary  # noqa: E402
from orchestrator.fmi.fmu import FmuInstance, RealPort, StepKernel, _fmi_step, load_model  # noqa: E402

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


def bench_kernel_alone(model, steps: int, ports: bool = True) -> float:
    """The compiled kernel in a bare loop; ``ports=False``: no inputs and outputs, doStep alone."""
    inst, vr_in, vr_out = _initialized(model, "kernel")
    ring = np.zeros((2, N))  # the same self-connection: outputs to row k + 1, inputs from row k
    n = N if ports else 0
    cols = np.arange(n)
    kernel = StepKernel(inst, RealPort(vr_in[:n]), RealPort(vr_out[:n]), H, ring, np.zeros(n), cols, cols,
                        np.zeros(n), np.zeros(n, bool), implementation="c")
    return seconds_per_step(kernel, inst, steps, H)


def with_pythonfmu_binary(fmu: Path, folder: Path) -> Path:
    """A copy of a built FMU with pythonfmu 0.7.0's own linux64 binary in place of ours (and without the
    resources/qcs_python.txt only ours reads): the FMU a build without a C compiler ships."""
    import pythonfmu

    stock = Path(pythonfmu.__file__).parent / "resources" / "binaries" / "linux64" / "libpythonfmu-export.so"
    folder.mkdir(parents=True, exist_ok=True)
    target = folder / fmu.name
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            if item.filename.startswith("binaries/linux64/"):
                dst.write(stock, item.filename)
            elif item.filename != "resources/qcs_python.txt":
                dst.writestr(item, src.read(item))
    return target


def build_null_fmu(folder: Path) -> Path:
    """The plain pythonfmu slave of benchmarks/fmu_sources/bench_null_fmu.py, with our binary (pythonfmu's
    when this machine cannot compile it: the build pipeline's own fallback, with its warning)."""
    from pythonfmu import FmuBuilder

    folder.mkdir(parents=True, exist_ok=True)
    sys_path = list(sys.path)
    try:
        FmuBuilder.build_FMU(HERE / "fmu_sources" / "bench_null_fmu.py", dest=folder, needsExecutionTool="false")
    finally:
        sys.path[:] = sys_path
    fmu = folder / "QcsBenchNull.fmu"
    replace_linux_binary(fmu, "QcsBenchNull", cache_dir())
    return fmu


def bench_master(scenario: Path, steps: int, implementation: str = "c") -> float:
    """Per-step cost of the master's stepping loop (instantiation and initialization are per run: not timed)."""
    from orchestrator.engine.master import Master
    from orchestrator.engine.observers import DivergenceGuard, Recorder
    from orchestrator.scenario.schema import load_scenario
    from orchestrator.scenario.system import resolve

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
    kernel = check_step_kernel("bench_master.py")
    compiled = _fmi_step is not None
    fmu = build_fmu(HERE / "fmu_sources" / "bench_echo_fmu.py").path
    model = load_model(fmu)
    with tempfile.TemporaryDirectory() as tmp:
        scenario = Path(tmp) / "bench.yaml"
        scenario.write_text(scenario_text(fmu, args.steps * H))
        models = {}
        if compiled:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # no compiler: pythonfmu's binary twice, said in "binaries"
                null = build_null_fmu(Path(tmp) / "null")
            echo_stock = load_model(with_pythonfmu_binary(fmu, Path(tmp) / "echo_stock"))
            null_ours, null_stock = load_model(null), load_model(with_pythonfmu_binary(null, Path(tmp) / "stock"))
            models = {"kernel_alone_pythonfmu_binary": (echo_stock, True),  # (model, with the 12 + 12 ports)
                      "floor_null": (null_ours, True), "floor_null_pythonfmu_binary": (null_stock, True),
                      "floor_do_step_only": (null_ours, False),
                      "floor_do_step_only_pythonfmu_binary": (null_stock, False)}
        names = ["bare", "naive", "master", "master_python_kernel", "kernel_alone", *models, "libcosim"]
        results: dict[str, list[float]] = {k: [] for k in names}
        bench_bare(model, 1000)  # warm-up: first instantiation in a process is slow
        for _ in range(args.repeats):
            results["bare"].append(bench_bare(model, args.steps))
            results["naive"].append(bench_naive(model, args.steps))
            if compiled:
                results["master"].append(bench_master(scenario, args.steps, "c"))
                results["kernel_alone"].append(bench_kernel_alone(model, args.steps))
                for name, (other, ports) in models.items():
                    results[name].append(bench_kernel_alone(other, args.steps, ports))
            results["master_python_kernel"].append(bench_master(scenario, args.steps, "python"))
            if len(results["libcosim"]) < 3:  # about 10x slower; three repeats are plenty
                lc = bench_libcosim(fmu, args.steps)
                if lc is not None:
                    results["libcosim"].append(lc)
        binaries = {"echo": _binary_kind(fmu)} | ({"null": _binary_kind(null)} if compiled else {})
    # This machine's timings drift by +-30 % between runs (shared cores): the minimum over many short,
    # interleaved repeats is the stable estimate of each loop's own cost; the median is reported too.
    best = {k: min(v) for k, v in results.items() if v}
    ran = {k: "c" for k in ("master", "kernel_alone", *models)} | {"master_python_kernel": "python"}
    report = {"steps": args.steps, "repeats": args.repeats, "compiled_step_kernel": compiled,
              "step_kernel": kernel, "kernels": {k: v for k, v in ran.items() if k in best},
              "binaries": binaries,
              "us_per_fmu_step": {k: round(v * 1e6, 2) for k, v in best.items()},
              "us_per_fmu_step_median": {k: round(sorted(v)[len(v) // 2] * 1e6, 2) for k, v in results.items() if v},
              "naive_over_bare": round(best["naive"] / best["bare"], 3),
              "master_python_kernel_over_bare": round(best["master_python_kernel"] / best["bare"], 3),
              "target_master_over_bare": 1.15, "target_kernel_alone_us": 4.0}
    if compiled:
        report["master_over_bare"] = round(best["master"] / best["bare"], 3)
        report["master_over_kernel_alone"] = round(best["master"] / best["kernel_alone"], 3)
        report["kernel_alone_within_target"] = best["kernel_alone"] * 1e6 <= 4.0
        report["kernel_alone_over_floor_null"] = round(best["kernel_alone"] / best["floor_null"], 3)
    if "libcosim" in best:
        report["libcosim_over_bare"] = round(best["libcosim"] / best["bare"], 3)
    return emit(report, args.json)


def _binary_kind(fmu: Path) -> str:
    """"ours" (fmus/native/pythonfmu_export) or "pythonfmu" (a build without a C compiler)."""
    with zipfile.ZipFile(fmu) as z:
        return "ours" if "resources/qcs_python.txt" in z.namelist() else "pythonfmu"


if __name__ == "__main__":
    sys.exit(main())
