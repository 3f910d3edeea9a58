"""Shared output of the benchmarks: the report as JSON on stdout, and into a file when asked; and the check
that the FMU steps a benchmark times run through the compiled step kernel.

Every benchmark puts the checkout first on ``sys.path`` (so that it measures the sources next to it), which
also means that after a plain ``pip install .`` it imports ``orchestrator`` from the source tree, where the
compiled kernel ``orchestrator.fmi._fmi_step`` only exists if it was built in place: the steps would silently run
through the Python fallback. ``check_step_kernel`` refuses that (exit 2) unless the fallback is asked for
with ``QCS_STEP_KERNEL=python``, and ``emit`` writes which kernel was importable into every report.
"""
from __future__ import annotations

import json
import os
import sys
from pathlib import Path


def step_kernel_info() -> dict:
    """Which step kernel ``orchestrator.fmi.fmu.StepKernel`` uses in this process, and where it comes from."""
    import orchestrator
    from orchestrator.fmi import fmu

    package = Path(orchestrator.__file__).resolve().parent
    info = {"implementation": fmu.step_kernel_implementation(),
            "compiled_module": getattr(fmu._fmi_step, "__file__", None),
            "orchestrator": str(package)}
    if os.environ.get("QCS_STEP_KERNEL", "").lower() == "python":
        info["chosen_by"] = "QCS_STEP_KERNEL=python"
    if fmu._fmi_step is None:
        info["shadowed_compiled_kernels"] = [str(p) for p in _compiled_kernels_elsewhere(package)]
    return info


def _compiled_kernels_elsewhere(package: Path) -> list[Path]:
    """Compiled kernels of other copies of orchestrator on sys.path (an installed one the checkout shadows)."""
    found = []
    for entry in sys.path:
        candidate = Path(entry or ".").resolve() / "orchestrator"
        if candidate != package and candidate.is_dir():
            found.extend(sorted(candidate.glob("fmi/_fmi_step*.so")) + sorted(candidate.glob("fmi/_fmi_step*.pyd")))
    return found


def check_step_kernel(program: str, *, needs_kernel: bool = True) -> dict:
    """The step kernel info; exit 2 with one paragraph when ``needs_kernel`` and the FMU steps would run through
    the Python fallback without QCS_STEP_KERNEL=python asking for it (timings of the wrong code)."""
    info = step_kernel_info()
    if not needs_kernel or info["implementation"] == "c" or "chosen_by" in info:
        return info
    shadowed = info["shadowed_compiled_kernels"]
    where = (f"; the installed copy {shadowed[0]} has it, but the checkout comes first on sys.path and shadows it"
             if shadowed else "")
    print(f"{program}: refusing to run: the compiled step kernel orchestrator.fmi._fmi_step is not importable, so "
          f"every FMU step would run through its Python fallback and the timings would not be those of the "
          f"compiled master. orchestrator is imported from {info['orchestrator']} (the benchmarks import the "
          f"source tree next to them){where}. Build the kernel into the checkout (pip install -e . with a C "
          f"compiler, or python setup.py build_ext --inplace), or set QCS_STEP_KERNEL=python to time the "
          f"fallback on purpose.", file=sys.stderr)
    raise SystemExit(2)


def seconds_per_step(kernel, inst, steps: int, h: float) -> float:
    """Wall seconds per call of a StepKernel in a bare loop (steps k = 0 .. steps-1 at t = k h); closes inst."""
    import time

    call, state = kernel.call, kernel.state
    t0 = time.perf_counter()
    for k in range(steps):
        if call(state, k, k * h):
            raise RuntimeError(inst.log)
    dt = time.perf_counter() - t0
    inst.close()
    return dt / steps


def emit(report: dict, json_path: Path | None) -> int:
    """Print the report (with the step kernel that was importable added as ``step_kernel``) and write it to
    ``json_path``; a Python-fallback kernel nobody asked for is also said loudly on stderr."""
    if "step_kernel" not in report:
        report = {**report, "step_kernel": step_kernel_info()}
    kernel = report["step_kernel"]
    if isinstance(kernel, dict) and kernel.get("implementation") == "python" and "chosen_by" not in kernel:
        print("WARNING: these timings ran the Python fallback of the step kernel (orchestrator.fmi._fmi_step is not "
              f"importable from {kernel.get('orchestrator')}); they are not those of the compiled master.",
              file=sys.stderr)
    text = json.dumps(report, indent=2)
    print(text)
    if json_path:
        json_path.write_text(text + "\n")
    return 0
