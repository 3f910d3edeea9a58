"""benchmarks/report.py: the benchmarks say which step kernel they ran, and refuse to time the Python fallback
nobody asked for (a checkout without the compiled kernel shadowing an installed package that has it)."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from benchmarks import report

ROOT = Path(__file__).resolve().parent.parent


def test_with_the_compiled_kernel_the_check_passes_and_says_so(monkeypatch):
    monkeypatch.delenv("QCS_STEP_KERNEL", raising=False)
    info = report.check_step_kernel("bench_x.py")
    assert info["implementation"] == "c"
    assert info["compiled_module"].endswith(".so") and info["orchestrator"] == str(ROOT / "orchestrator")


def test_without_it_the_check_refuses_naming_the_shadowed_installed_kernel(monkeypatch, tmp_path, capsys):
    from orchestrator.fmi import fmu

    installed = tmp_path / "site-packages" / "orchestrator" / "fmi"
    installed.mkdir(parents=True)
    (installed / "_fmi_step.cpython-311-x86_64-linux-gnu.so").write_bytes(b"")
    monkeypatch.setattr(fmu, "_fmi_step", None)
    monkeypatch.setattr(sys, "path", sys.path + [str(installed.parent.parent)])
    monkeypatch.delenv("QCS_STEP_KERNEL", raising=False)
    with pytest.raises(SystemExit) as exit_:
        report.check_step_kernel("bench_x.py")
    assert exit_.value.code == 2
    message = capsys.readouterr().err
    assert message.startswith("bench_x.py: refusing to run: the compiled step kernel orchestrator.fmi._fmi_step is "
                              "not importable") and message.count("\n") == 1
    assert f"the installed copy {installed / '_fmi_step.cpython-311-x86_64-linux-gnu.so'} has it" in message
    assert "QCS_STEP_KERNEL=python" in message
    # asked for on purpose: measured, and the report says so
    monkeypatch.setenv("QCS_STEP_KERNEL", "python")
    info = report.check_step_kernel("bench_x.py")
    assert info["implementation"] == "python" and info["chosen_by"] == "QCS_STEP_KERNEL=python"
    # a benchmark that needs no kernel is not refused
    monkeypatch.delenv("QCS_STEP_KERNEL")
    assert report.check_step_kernel("bench_x.py", needs_kernel=False)["implementation"] == "python"


def test_every_report_carries_the_kernel_and_a_fallback_is_said_loudly(monkeypatch, tmp_path, capsys):
    from orchestrator.fmi import fmu

    monkeypatch.delenv("QCS_STEP_KERNEL", raising=False)
    report.emit({"x": 1}, tmp_path / "r.json")
    written = json.loads((tmp_path / "r.json").read_text())
    assert written["step_kernel"]["implementation"] == "c" and "WARNING" not in capsys.readouterr().err
    monkeypatch.setattr(fmu, "_fmi_step", None)
    report.emit({"x": 1}, None)
    captured = capsys.readouterr()
    assert json.loads(captured.out)["step_kernel"]["implementation"] == "python"
    assert captured.err.startswith("WARNING: these timings ran the Python fallback of the step kernel")
    report.emit({"x": 1, "step_kernel": "not used (no FMU is stepped)"}, None)
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("script", ["bench_master.py", "bench_campaign.py", "bench_native_twin.py",
                                    "bench_closed_loop.py"])
def test_the_benchmarks_refuse_before_timing_anything(script):
    code = ("import runpy, sys; import orchestrator.fmi.fmu as fmu; fmu._fmi_step = None; "
            f"sys.argv = [{script!r}]; runpy.run_path({str(ROOT / 'benchmarks' / script)!r}, run_name='__main__')")
    env = {k: v for k, v in os.environ.items() if k != "QCS_STEP_KERNEL"}
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=ROOT,
                          env=env)
    assert proc.returncode == 2, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert proc.stderr.startswith(f"{script}: refusing to run") and "Traceback" not in proc.stderr
    assert proc.stdout == ""
