"""Shared test helpers."""
import os
import sys
from pathlib import Path


def run_cli(*args: str, cwd: Path | None = None):
    """Run the orchestrator CLI in a subprocess (real exit code, real stderr)."""
    import subprocess

    return subprocess.run([sys.executable, "-m", "orchestrator.cli", *args], capture_output=True, text=True,
                          cwd=cwd, env=os.environ.copy(), timeout=300)


def campaign_cli(*args, timeout=300):
    """Run the campaign CLI in a subprocess."""
    import subprocess

    return subprocess.run([sys.executable, "-m", "orchestrator.cli.campaign", *map(str, args)], capture_output=True,
                          text=True, env=os.environ.copy(), timeout=timeout)


def read_csv(path: Path) -> list[dict]:
    """The rows of a CSV file with a header, as dictionaries."""
    import csv

    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def wait_until(condition, seconds: float = 60.0, poll: float = 0.05) -> bool:
    """Poll ``condition()`` until it is true (True) or ``seconds`` pass (False): a generous deadline, so that a
    busy machine makes a test slower, never wrong."""
    import time

    deadline = time.monotonic() + seconds
    while not condition():
        if time.monotonic() >= deadline:
            return False
        time.sleep(poll)
    return True


def lines_in(path: Path) -> int:
    """Lines in a file that may still be being written (0 while it does not exist)."""
    try:
        with open(path, "rb") as f:
            return sum(chunk.count(b"\n") for chunk in iter(lambda: f.read(1 << 16), b""))
    except FileNotFoundError:
        return 0


def fmu_in_initialization(path, name, values=None, stop_time=10.0, start_time=0.0):
    """(model, instance) of an FMU file, parameters set, in initialization mode (call exit_initialization_mode)."""
    from orchestrator.fmi.fmu import FmuInstance, load_model

    model = load_model(path)
    inst = FmuInstance(model, name)
    inst.setup_experiment(start_time, stop_time)
    inst.set_values(values or {})
    inst.enter_initialization_mode()
    return model, inst


def real_port(model, names):
    """A RealPort of the named variables of a model."""
    from orchestrator.fmi.fmu import RealPort

    return RealPort([model.variables[n].vr for n in names])


def scalar_loop_with(scenario_text: str, name: str, fmu) -> str:
    """The scalar-delay validation scenario's text with a component ``name`` (an echo FMU y = u) put between
    plant.y[1] and feedback.u[1]."""
    return scenario_text.replace("""  feedback:
    fmu: GainSum""", f"""  {name}:
    fmu: {fmu}
  feedback:
    fmu: GainSum""").replace("""  - from: plant.y[1]
    to: feedback.u[1]""", f"""  - from: plant.y[1]
    to: {name}.u[1]
  - from: {name}.y[1]
    to: feedback.u[1]""")


def stored_runs(folder: Path) -> int:
    """Runs in a campaign's store, read without disturbing the campaign writing it (0 while there is none)."""
    import sqlite3

    try:
        conn = sqlite3.connect(f"file:{folder / 'campaign.sqlite'}?mode=ro", uri=True, timeout=5)
        try:
            return conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
        finally:
            conn.close()
    except sqlite3.Error:
        return 0


def kill9_campaign_after(campaign, out: Path, stored_target: int, workers: int = 2, timeout: float = 120.0) -> int:
    """Start ``orchestrator campaign run`` on ``campaign`` into ``out``, kill -9 it once its store holds at least
    ``stored_target`` runs, check that its worker processes exit by themselves, and return the runs stored."""
    import signal
    import subprocess
    import time

    import psutil

    def stored() -> int:
        return stored_runs(out)

    proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli.campaign", "campaign", "run", str(campaign),
                             "--out", str(out), "--workers", str(workers), "--no-progress"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=os.environ.copy())
    deadline = time.monotonic() + timeout
    while stored() < stored_target and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    children = psutil.Process(proc.pid).children(recursive=True) if proc.poll() is None else []
    assert proc.poll() is None, f"the campaign ended before the kill: {proc.stderr.read().decode()}"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    proc.stderr.close()
    # the pool's workers notice that the coordinator is gone and exit by themselves
    gone, alive = psutil.wait_procs(children, timeout=15)
    for p in alive:  # our own processes, by pid, should the watchdog fail
        p.kill()
    assert not alive, "worker processes outlived the killed campaign"
    return stored()
