"""A failing FMU or a diverging run ends cleanly with the reason, and keeps what was recorded."""
import json

import numpy as np

from orchestrator.cli import main
from orchestrator.engine.results import read_series
from tests.helpers import run_cli


def _probe_scenario(probe_fmu, **params):
    p = ", ".join(f"{k}: {v}" for k, v in params.items())
    return f"""
stop_time: 1.0
base_step: 0.01
components:
  ramp:
    fmu: SignalSource
    parameters: {{shape: ramp}}
  probe:
    fmu: {probe_fmu}
    parameters: {{{p}}}
connections:
  - {{from: ramp.y, to: "probe.u[1]"}}
record:
  variables: [ramp.y, "probe.y[1]"]
"""


def test_fmu_exception_ends_run_with_results_so_far(write_scenario, probe_fmu, tmp_path):
    path = write_scenario(_probe_scenario(probe_fmu, fail_at=0.5))
    out = tmp_path / "out"
    res = run_cli("run", str(path), "--out", str(out))
    assert res.returncode == 1
    assert "Traceback (most recent call last)" not in res.stderr.split("FMU log")[0]
    assert "failed" in res.stderr and "probe" in res.stderr
    assert "probe failure requested at t=0.5" in res.stderr  # the FMU's own log text
    labels, rows = read_series(out)
    assert rows[-1, 0] == np.float64(0.49)  # every communication point before the failing step is kept
    assert np.allclose(rows[:, labels.index("probe.y[1]")], rows[:, labels.index("ramp.y")])
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"]["status"] == "failed"
    assert summary["outcome"]["component"] == "probe"
    assert summary["outcome"]["time_s"] == 0.49
    assert any("RuntimeError" in line for line in summary["outcome"]["fmu_log"])


def test_nan_output_ends_run(write_scenario, probe_fmu, tmp_path):
    path = write_scenario(_probe_scenario(probe_fmu, nan_at=0.3))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 1
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"]["status"] == "failed"
    assert "non-finite value nan in probe.y[1] at t = 0.3" in summary["outcome"]["reason"]
    labels, rows = read_series(out)
    assert np.isfinite(rows[:-1, 1:]).all() and rows[-1, 0] == np.float64(0.3)


def test_failure_during_initialization(write_scenario, probe_fmu, tmp_path):
    path = write_scenario(_probe_scenario(probe_fmu, fail_in_init="true"))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 1
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"]["status"] == "failed"
    assert "probe asked to fail in initialization" in "\n".join(summary["outcome"]["fmu_log"])


def test_divergence_limit(write_scenario, tmp_path):
    path = write_scenario("""
stop_time: 10.0
base_step: 0.01
divergence_limit: 100.0
components:
  plant:
    fmu: LinearStateSpace
    parameters: {A: [[1.0]], B: [[0.0]], C: [[1.0]], x0: [1.0]}
""")
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 1
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"]["status"] == "diverged"
    # e^t crosses 100 at t = ln 100 = 4.605; the guard checks every recorded step
    assert 4.6 <= summary["outcome"]["time_s"] <= 4.62


def test_existing_results_are_not_overwritten(write_scenario, tmp_path, capsys):
    path = write_scenario("""
stop_time: 0.1
base_step: 0.01
components:
  src: {fmu: SignalSource}
""")
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    marker = out / "my_notes.txt"
    marker.write_text("mine")
    assert main(["run", str(path), "--out", str(out)]) == 2
    assert "already exists" in capsys.readouterr().err
    assert marker.read_text() == "mine"
    # --force replaces what this tool wrote, never a file the user put there
    assert main(["run", str(path), "--out", str(out), "--force"]) == 2
    assert "my_notes.txt" in capsys.readouterr().err
    assert marker.read_text() == "mine"
    marker.unlink()
    (out / "summary.json").write_text("stale")
    assert main(["run", str(path), "--out", str(out), "--force"]) == 0
    assert json.loads((out / "summary.json").read_text())["outcome"]["status"] == "completed"
