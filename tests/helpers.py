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


# The CLI in one long-lived process (under RLIMIT_AS when asked), run once per invocation: a fresh interpreter per
# case cost about 1 s of CPU (imports), a refusal itself a few milliseconds.
_CLI_LOOP = r"""
import json, os, resource, sys, traceback
headroom = int(sys.argv[1])  # 0: no limit
hard = resource.getrlimit(resource.RLIMIT_AS)[1]
replies = os.fdopen(int(sys.argv[2]), "w")
from orchestrator.cli import main
home = os.getcwd()
for line in sys.stdin:
    request = json.loads(line)
    os.chdir(request["cwd"] or home)
    sys.argv = ["orchestrator", *request["args"]]
    # the limit counts from what earlier invocations left mapped (their imports), so each one gets the same room
    mapped = next(int(l.split()[1]) << 10 for l in open("/proc/self/status") if l.startswith("VmSize:"))
    with open(request["stdout"], "w") as out, open(request["stderr"], "w") as err:
        sys.stdout.flush(); sys.stderr.flush()
        saved = os.dup(1), os.dup(2)
        # the file descriptors, not only sys.stdout and sys.stderr: what C code or a child process writes counts too
        os.dup2(out.fileno(), 1)
        os.dup2(err.fileno(), 2)
        try:
            if headroom:
                resource.setrlimit(resource.RLIMIT_AS, (mapped + headroom, hard))
            code = main(request["args"])
        except SystemExit as exc:  # argparse's refusals
            code = exc.code if isinstance(exc.code, int) else 1
        except BaseException:  # what the interpreter would print and exit 1 with
            traceback.print_exc()
            code = 1
        finally:
            if headroom:
                resource.setrlimit(resource.RLIMIT_AS, (hard, hard))
            sys.stdout.flush(); sys.stderr.flush()
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0]); os.close(saved[1])
    replies.write(json.dumps({"code": code}) + "\n")
    replies.flush()
"""


class CliProcess:
    """`orchestrator ARGS`, one invocation after another in one process of its own; `run(args)` returns a
    subprocess.CompletedProcess (exit code, stdout, stderr) as run_cli does. For refusals, which end before a
    simulation starts. With `headroom`, each invocation may map at most that many bytes of address space
    (RLIMIT_AS) beyond what the process had mapped before: that shows that nothing was allocated, as the refused
    sizes need gigabytes, so allocating them ends in a MemoryError (exit 1 and its traceback), not in exit 2. An
    invocation that does not return within `timeout` seconds (a FIFO opened, a simulation started) fails the test;
    the process is then started afresh for the next one."""

    def __init__(self, headroom: int | None = None, timeout: float = 120.0):
        self.headroom, self.timeout = headroom or 0, timeout
        self.proc = self.replies = self.folder = None

    def _start(self):
        import atexit
        import subprocess
        import tempfile

        read_end, write_end = os.pipe()
        self.proc = subprocess.Popen([sys.executable, "-c", _CLI_LOOP, str(self.headroom), str(write_end)],
                                     stdin=subprocess.PIPE, text=True, env=os.environ.copy(), pass_fds=(write_end,))
        os.close(write_end)
        self.replies = os.fdopen(read_end)
        self.folder = Path(tempfile.mkdtemp(prefix="qcs_cli_process_"))
        atexit.register(self.close)  # ended and waited for: its CPU time is counted as this process's children's

    def run(self, args, cwd: Path | None = None):
        import json
        import select
        import subprocess

        if self.proc is None or self.proc.poll() is not None:
            self._start()
        args = [str(a) for a in args]
        files = {name: self.folder / f"{name}.txt" for name in ("stdout", "stderr")}
        self.proc.stdin.write(json.dumps({"args": args, "cwd": str(cwd) if cwd else None,
                                          **{name: str(path) for name, path in files.items()}}) + "\n")
        self.proc.stdin.flush()
        ready, _, _ = select.select([self.replies], [], [], self.timeout)
        line = self.replies.readline() if ready else ""
        out, err = (path.read_text() if path.exists() else "" for path in files.values())
        if not line:
            died = self.proc.poll()
            self.close()
            raise AssertionError(f"orchestrator {' '.join(args)} " + (
                f"killed its process (exit {died})" if died is not None else f"did not return in {self.timeout} s")
                + f"; stderr: {err}")
        return subprocess.CompletedProcess(["orchestrator", *args], json.loads(line)["code"], out, err)

    def close(self):
        import shutil

        if self.proc is not None:
            self.proc.kill()
            self.proc.wait()
            self.proc.stdin.close()
            self.replies.close()
            shutil.rmtree(self.folder, ignore_errors=True)
            self.proc = self.replies = self.folder = None
