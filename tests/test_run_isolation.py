"""`orchestrator run` survives what its FMUs and its user do to it: crashes, hangs, signals, timeouts.

The simulation runs in a forked child (orchestrator/fmi/isolation.py); these tests run the real CLI in a subprocess
and check the exit code, the message, summary.json and that the CSV keeps the rows up to the end.
"""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from orchestrator.engine.results import read_series
from tests.helpers import lines_in, run_cli, wait_until

ROOT = Path(__file__).resolve().parent.parent
MISBEHAVING = ROOT / "tests" / "fmu_sources" / "misbehaving_fmu.py"


@pytest.fixture(scope="module")
def misbehaving_fmu(fmu_cache):
    from orchestrator.fmi.build import build_fmu

    return build_fmu(MISBEHAVING).path


def _scenario(write_scenario, fmu, how="segfault", at=10.0, stop=20.0, signal_file=""):
    return write_scenario(f"""
stop_time: {stop}
base_step: 0.001
components:
  ramp: {{fmu: SignalSource, parameters: {{shape: ramp}}}}
  bad:
    fmu: {fmu}
    parameters: {{at: {at}, how: {how}, signal_file: '{signal_file}'}}
connections:
  - {{from: ramp.y, to: "bad.u[1]"}}
record:
  variables: [ramp.y, "bad.y[1]"]
""")


def _extraction_folders(pid: int) -> list[str]:
    """The FMU extraction folders a process (and the simulation it forked) left behind."""
    import tempfile

    return [p.name for p in Path(tempfile.gettempdir()).glob(f"qcs_fmus_{pid}_*")]


def _cli(*args):
    proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=os.environ.copy())
    out, err = proc.communicate(timeout=300)
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err), proc.pid


@pytest.mark.parametrize("how, died", [("segfault", "was killed by SIGSEGV"), ("abort", "was killed by SIGABRT"),
                                       ("exit", "exited with code 3")])
def test_crashing_fmu_is_reported_and_rows_are_kept(write_scenario, misbehaving_fmu, tmp_path, how, died):
    out = tmp_path / "out"
    res, pid = _cli("run", str(_scenario(write_scenario, misbehaving_fmu, how)), "--out", str(out))
    assert res.returncode == 1, res.stderr
    assert f"crashed: the simulation process {died}" in res.stderr
    assert "component 'bad' (QcsTestMisbehaving) was stepping from t = 9.999 s" in res.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"]["status"] == "crashed"
    assert summary["outcome"]["component"] == "bad"
    assert summary["outcome"]["time_s"] == pytest.approx(9.999)
    labels, rows = read_series(out)
    # the rows up to the last block of steps the master completed (it copies the recording every <= 63 steps)
    assert 9.9 <= rows[-1, 0] < 10.0
    assert np.array_equal(rows[:, 0], np.arange(len(rows)) * 0.001)
    assert np.allclose(rows[:, 1], rows[:, 0], rtol=0, atol=1e-12)  # ramp.y = t: every row complete
    assert np.array_equal(rows[:, 2], rows[:, 1])
    assert f"keeps {len(rows)} rows" in res.stderr
    if how != "exit":  # the fault handler's Python stack names where it happened
        assert any("master.py" in line for line in summary["outcome"]["traceback"])
    assert not (out / ".faulthandler.log").exists()
    assert _extraction_folders(pid) == []  # the dead child left no extraction folder behind


def test_crash_during_initialization_names_the_phase(write_scenario, misbehaving_fmu, tmp_path):
    out = tmp_path / "out"
    path = write_scenario(f"""
stop_time: 1.0
base_step: 0.01
components:
  bad:
    fmu: {misbehaving_fmu}
    parameters: {{at: 0.0, how: segfault}}
""")
    # at: 0 misbehaves in the first step; the crash then happens at t = 0 with nothing but row 0 recorded
    res = run_cli("run", str(path), "--out", str(out))
    assert res.returncode == 1
    assert "'bad' (QcsTestMisbehaving) was stepping from t = 0 s" in res.stderr
    labels, rows = read_series(out)
    assert rows.shape[0] == 1 and rows[0, 0] == 0.0


@pytest.mark.slow
@pytest.mark.parametrize("how", ["sleep", "spin"])
def test_timeout_kills_a_hanging_fmu_and_keeps_rows(write_scenario, misbehaving_fmu, tmp_path, how):
    out = tmp_path / "out"
    # the hang 200 steps in, the limit seconds later: a busy machine still reaches the hang before the limit
    path = _scenario(write_scenario, misbehaving_fmu, how, at=0.2, stop=100.0)
    res = run_cli("run", str(path), "--out", str(out), "--timeout", "5")
    assert res.returncode == 1, res.stderr
    assert "timeout: the wall-clock limit of 5 s (--timeout) was reached" in res.stderr
    assert "did not stop within 5 s and was killed by SIGKILL" in res.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"]["status"] == "timeout"
    _, rows = read_series(out)
    assert 0.1 <= rows[-1, 0] < 0.2


def test_timeout_stops_a_healthy_run_cleanly(write_scenario, misbehaving_fmu, tmp_path):
    out = tmp_path / "out"
    path = _scenario(write_scenario, misbehaving_fmu, "none", at=-1.0, stop=1e5)
    res = run_cli("run", str(path), "--out", str(out), "--timeout", "3")  # time to start stepping, busy or not
    assert res.returncode == 1
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"]["status"] == "timeout"
    assert summary["steps"] > 0
    _, rows = read_series(out)
    # stopped between blocks by the master itself: the CSV ends where the run did
    assert rows[-1, 0] == pytest.approx(summary["outcome"]["time_s"])
    assert len(rows) == summary["steps"] + 1


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143), (signal.SIGHUP, 129)])
def test_signal_stops_the_run_cleanly(write_scenario, misbehaving_fmu, tmp_path, sig, code):
    out = tmp_path / "out"
    path = _scenario(write_scenario, misbehaving_fmu, "none", at=-1.0, stop=1e5)
    proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "run", str(path), "--out", str(out)],
                            stderr=subprocess.PIPE, text=True, env=os.environ.copy())
    summary_file = out / "summary.json"
    # the simulation runs: rows are streaming
    assert wait_until(lambda: _size(out / "timeseries.csv") > 100_000 or proc.poll() is not None)
    assert proc.poll() is None, proc.communicate()
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    assert f"orchestrator run: interrupted by {signal.Signals(sig).name}" in err
    assert "Traceback" not in err
    summary = json.loads(summary_file.read_text())
    assert summary["outcome"]["status"] == "interrupted"
    assert summary["outcome"]["signal"] == sig
    _, rows = read_series(out)
    assert len(rows) == summary["steps"] + 1 and rows[-1, 0] == pytest.approx(summary["outcome"]["time_s"])
    assert _extraction_folders(proc.pid) == []


def _size(path: Path) -> int:
    try:
        return path.stat().st_size
    except FileNotFoundError:
        return 0


def _status(out: Path) -> str | None:
    try:
        return json.loads((out / "summary.json").read_text())["outcome"]["status"]
    except (OSError, ValueError, KeyError):
        return None


def _start_and_wait_running(path, out):
    proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "run", str(path), "--out", str(out)],
                            stderr=subprocess.PIPE, text=True, env=os.environ.copy())
    wait_until(lambda: _status(out) == "running" or proc.poll() is not None)
    return proc, _status(out)


@pytest.mark.slow
@pytest.mark.parametrize("how", ["none", "sleep"])
def test_killing_the_command_stops_the_simulation_it_forked(write_scenario, misbehaving_fmu, tmp_path, how):
    """kill -9 of `orchestrator run`: a healthy simulation stops cleanly (status interrupted, every row kept); one
    hanging in an FMU exits after the grace period; either way no orphan runs on and the CSV stays valid."""
    out = tmp_path / "out"
    hanging = tmp_path / "hanging"  # the FMU creates it as it starts to sleep
    path = _scenario(write_scenario, misbehaving_fmu, how, at=1.0 if how == "sleep" else -1.0, stop=1e5,
                     signal_file=str(hanging))
    proc, status = _start_and_wait_running(path, out)
    try:
        assert status == "running"  # summary.json is written first, and says so while the run goes
        # killed once the healthy run has more than 1000 rows on disk, or once the other one hangs
        assert wait_until(hanging.exists if how == "sleep" else lambda: lines_in(out / "timeseries.csv") > 1002)
        proc.kill()
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    # the orphaned simulation notices within half a second and stops (the hanging one after the 5 s grace)
    assert wait_until(lambda: not _processes_running(path), poll=0.2)
    assert (out / "timeseries.csv").read_text().startswith("time,ramp.y,bad.y[1]\n")
    labels, rows = read_series(out)  # parses: whole rows only
    summary = json.loads((out / "summary.json").read_text())
    if how == "none":
        assert summary["outcome"]["status"] == "interrupted"
        assert summary["outcome"]["reason"] == "interrupted by SIGTERM"
        assert len(rows) == summary["steps"] + 1 > 1000
    else:  # nobody was left to finish the summary or save the rows not yet written
        assert summary["outcome"]["status"] == "running"


def _processes_running(scenario: Path) -> bool:
    res = subprocess.run(["pgrep", "-f", str(scenario)], capture_output=True, text=True)
    return bool(res.stdout.strip())


def test_stale_extraction_folders_of_dead_processes_are_swept(tmp_path):
    from orchestrator.fmi.fmu import sweep_stale_extractions

    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    stale = tmp_path / f"qcs_fmus_{dead.pid}_abcdefgh"
    (stale / "0_X").mkdir(parents=True)
    alive = tmp_path / f"qcs_fmus_{os.getpid()}_abcdefgh"
    alive.mkdir()
    legacy_new = tmp_path / "qcs_fmus_8_6z4ppe"  # old naming (no pid), recent: kept for a day
    legacy_new.mkdir()
    legacy_old = tmp_path / "qcs_fmus_k2po1vmx"
    legacy_old.mkdir()
    os.utime(legacy_old, (time.time() - 2 * 86400,) * 2)
    removed = sweep_stale_extractions(tmp_path)
    assert sorted(p.name for p in removed) == sorted([stale.name, legacy_old.name])
    assert alive.is_dir() and legacy_new.is_dir() and not stale.exists() and not legacy_old.exists()


def test_in_process_fallback_stops_on_timeout(write_scenario, misbehaving_fmu, tmp_path, monkeypatch):
    """Without fork (Windows) the run happens in this process, with the same clean stop."""
    from orchestrator.engine.simulation import run_scenario

    monkeypatch.delattr(os, "fork")
    path = _scenario(write_scenario, misbehaving_fmu, "none", at=-1.0, stop=1e5)
    result = run_scenario(path, out=tmp_path / "out", isolate=True, timeout=0.5, progress=False)
    assert result.outcome.status == "timeout"
    assert len(result.rows) == result.outcome.steps + 1
