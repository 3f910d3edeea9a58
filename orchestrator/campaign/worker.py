"""One campaign run, executed for a worker process (local pool or Dask): build the variation's scenario at the
given delay, simulate it with the stability monitor, classify it. Never raises: a failure is the run's result.

A job is a plain dict (picklable, self-contained: it carries the scenario text, so Dask workers need the
package but not the campaign's files, except FMU files a scenario names by path).

The simulation itself runs in a child process of the worker (:class:`SimulationProcess`), one per worker
process, kept across runs: an FMU that hangs in ``fmi2DoStep`` (a Python loop, a sleep, C code that never
returns and holds the GIL) cannot be interrupted from inside its own process, but its process can be killed.
A run with no result after ``job["timeout_s"]`` seconds of wall time is killed and returned as verdict
``timeout``; a child that dies (a segfaulting, aborting or exiting FMU) is replaced and the run tried once more
in the fresh child, then returned as an ``error``. Either way the worker itself survives, in the local pool and
on Dask alike, and the next run gets a fresh child (start-up, and loading the FMUs up to the first step, are not
counted in the timeout).
"""
from __future__ import annotations

import concurrent.futures as cf
import os
import signal
import socket
import subprocess
import sys
import threading
import time
import traceback
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

#: pythonfmu FMUs share one interpreter and its GIL: one simulation per process at a time (a Dask worker with
#: several threads still runs them one after the other; use more worker processes instead).
_lock = threading.Lock()
#: how long a fresh simulation process may take to import the package before it counts as broken, and how much
#: longer than run_timeout a run may take to load and initialize its FMUs before its first step
STARTUP_TIMEOUT_S = 120.0
_PACKAGE_ROOT = str(Path(__file__).resolve().parents[2])


def execute(job: dict[str, Any]) -> dict[str, Any]:
    """Run one job in this process's simulation child, within ``job["timeout_s"]`` (None: no limit)."""
    with _lock:
        return _simulation_process.run(job)


def _base_result(job: dict[str, Any]) -> dict[str, Any]:
    return {"variation": job["variation"], "units": job["units"], "repetition": job.get("repetition", 0),
            "delay_s": job["delay_s"], "verdict": "error",
            "status": "error", "reason": "", "error": None, "metrics": {}, "time_reached_s": None,
            "stop_time_s": None, "steps": 0, "worker": f"{socket.gethostname()}:{os.getpid()}"}


def _signal_text(returncode: int | None) -> str:
    if returncode is not None and returncode < 0:
        try:
            return f"killed by signal {signal.Signals(-returncode).name}"
        except ValueError:
            return f"killed by signal {-returncode}"
    return f"exit status {returncode}"


class SimulationProcess:
    """A child Python process that runs simulations one at a time for this worker, reused across runs and
    replaced after it was killed or died. It is started with ``subprocess`` rather than ``multiprocessing``
    because Dask's worker processes are daemonic and may not have multiprocessing children; the two talk over
    a socket pair (multiprocessing's Connection framing), so what the FMUs print cannot garble the protocol."""

    def __init__(self) -> None:
        self.proc: subprocess.Popen | None = None
        self.conn: Connection | None = None
        # PR_SET_PDEATHSIG fires when the *thread* that forked the child ends: fork from one long-lived thread
        # of our own, not from whichever pool or Dask thread happens to run the job
        self._spawner = cf.ThreadPoolExecutor(max_workers=1, thread_name_prefix="qcs-sim-spawner")

    def _start(self) -> None:
        ours, theirs = socket.socketpair()
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join([_PACKAGE_ROOT] + [p for p in [env.get("PYTHONPATH")] if p])
        for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            env.setdefault(var, "1")  # one run per process: BLAS thread pools would only compete
        code = f"from orchestrator.campaign.worker import child_main; child_main({theirs.fileno()}, {os.getpid()})"
        try:
            self.proc = self._spawner.submit(
                subprocess.Popen, [sys.executable, "-P", "-c", code], pass_fds=(theirs.fileno(),),
                stdin=subprocess.DEVNULL, env=env).result()
        finally:
            theirs.close()
        self.conn = Connection(ours.detach())
        if not self.conn.poll(STARTUP_TIMEOUT_S):
            self.stop()
            raise RuntimeError(f"the simulation process did not start within {STARTUP_TIMEOUT_S:g} s")
        try:
            self.conn.recv()  # "ready": the package is imported
        except EOFError:
            code = self.proc.wait()
            self.stop()
            raise RuntimeError(f"the simulation process ended while starting ({_signal_text(code)})") from None

    def stop(self) -> None:
        """Kill the child (our own, by its handle) and forget it."""
        if self.proc is not None:
            if self.proc.poll() is None:
                self.proc.kill()
            self.proc.wait()
        if self.conn is not None:
            self.conn.close()
        self.proc = self.conn = None

    def run(self, job: dict[str, Any]) -> dict[str, Any]:
        timeout = job.get("timeout_s")
        deaths: list[str] = []
        while True:
            try:
                if self.proc is None or self.proc.poll() is not None:  # first run, or it died while idle
                    self.stop()
                    self._start()
                wall0 = time.perf_counter()
                # run_timeout counts from the first step: loading, extracting and instantiating the FMUs (longer
                # in a fresh process, and on a loaded machine) has STARTUP_TIMEOUT_S more
                deadline = None if timeout is None else time.monotonic() + STARTUP_TIMEOUT_S + timeout
                reached = None  # the last simulated time the child reported
                self.conn.send(job)
                while self.conn.poll(None if deadline is None else max(0.0, deadline - time.monotonic())):
                    message = self.conn.recv()
                    if not isinstance(message, tuple):
                        return message  # the result
                    if message[0] == "started" and timeout is not None:
                        deadline = time.monotonic() + timeout
                    reached = message[1]  # ("started" | "reached", t)
            except (EOFError, BrokenPipeError, ConnectionResetError):  # the child died during the run
                code = self.proc.wait() if self.proc is not None else None
                self.stop()
                deaths.append(_signal_text(code))
                if len(deaths) < 2:
                    continue  # once more in a fresh process: it may have been killed from outside
                result = _base_result(job)
                text = (f"the simulation process died while running this delay ({deaths[0]}), and again in a "
                        f"fresh process ({deaths[1]}): a crashing FMU")
                result.update(reason=text, error=text, wall_time_s=0.0)
                return result
            except (OSError, RuntimeError) as exc:  # the child could not be started: the run's failure
                self.stop()
                result = _base_result(job)
                result.update(reason=f"{exc}".splitlines()[0], error=traceback.format_exc(), wall_time_s=0.0)
                return result
            # no result within the limit: the FMU hangs (or the run is far slower than run_timeout allows)
            self.stop()
            result = _base_result(job)
            if reached is None:
                why = (f"the simulation did not start within {STARTUP_TIMEOUT_S + timeout:g} s of wall time (FMUs "
                       f"loading, instantiating or initializing); the simulation process was killed")
            else:
                why = (f"no result within run_timeout = {timeout:g} s of wall time (simulated time reached: "
                       f"t = {reached:.6g} s); the simulation process was killed")
            result.update(verdict="timeout", status="timeout", wall_time_s=time.perf_counter() - wall0,
                          reason=why, metrics={"run_timeout_s": timeout}, time_reached_s=reached)
            return result


_simulation_process = SimulationProcess()


def child_main(fd: int, parent: int) -> None:
    """The simulation process: receive jobs, run them, send the results back, until the worker closes."""
    _die_with(parent)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the coordinator's to handle
    conn = Connection(fd)
    # imported before "ready": start-up is not part of a run's time
    from orchestrator.campaign import spec  # noqa: F401
    from orchestrator.engine import simulation, stability  # noqa: F401
    from orchestrator.scenario import system  # noqa: F401

    conn.send("ready")
    while True:
        try:
            job = conn.recv()
        except EOFError:
            return
        conn.send(_execute(job, conn))


class _TimeReporter:
    """Observer in the simulation process: sends the simulated time whenever the master notifies its observers
    (at every stability check), so that a run killed past run_timeout says where it hung. Sent at every
    notification, not throttled by wall time, so that what a killed run reports does not depend on the machine."""

    def __init__(self, conn: Connection):
        self.conn = conn

    def start(self, master) -> None:
        self.conn.send(("started", master.time(0)))  # instantiated and initialized: run_timeout starts now

    def next_step(self, k: int) -> int | None:
        return None  # the stability monitor's checks are often enough

    def observe(self, master, k: int) -> None:
        self.conn.send(("reached", master.time(k)))

    def finish(self, master, outcome) -> None:
        pass


def _die_with(parent: int) -> None:
    """End this process when the worker that started it ends, even from kill -9: the kernel's parent-death
    signal (Linux), and a watching thread for other systems (which a hang that holds the GIL would stall)."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        PR_SET_PDEATHSIG = 1
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):
        pass
    if os.getppid() != parent:  # the worker died before the signal was armed
        os._exit(0)

    def watch() -> None:
        while True:
            if os.getppid() != parent:
                os._exit(0)
            time.sleep(0.5)

    threading.Thread(target=watch, daemon=True, name="qcs-worker-watch").start()


def _execute(job: dict[str, Any], conn: Connection | None = None) -> dict[str, Any]:
    from orchestrator.campaign.spec import build_scenario
    from orchestrator.engine.simulation import simulate
    from orchestrator.scenario.system import resolve
    from orchestrator.engine.stability import Criterion, StabilityMonitor, classify

    wall0 = time.perf_counter()
    result = _base_result(job)
    try:
        criterion = Criterion.from_dict(job["criterion"])
        loaded = build_scenario(job["base"], job["delay_s"], seed=job.get("seed"))
        cache = os.environ.get("QCS_FMU_CACHE")
        system = resolve(loaded, Path(cache) if cache else None)
        changed = {n: c.model.guid for n, c in system.components.items()
                   if n in job.get("fmus", {}) and c.model.guid != job["fmus"][n]}
        if changed:  # an FMU was rebuilt from changed sources since the campaign started: not this campaign
            result.update(verdict="stale", reason=f"FMU GUIDs changed since the campaign started: {changed}")
            result["wall_time_s"] = time.perf_counter() - wall0
            return result
        labels = [f"{c}.{v.name}" for c, v in system.record]
        cols, dev_cols = criterion.columns(labels)
        monitor = StabilityMonitor(criterion, cols, system.base_step, system.start_time)
        master, recorder, outcome = simulate(system, False, [monitor] + ([_TimeReporter(conn)] if conn else []))
        stop = system.start_time + system.n_steps * system.base_step
        why = outcome.reason or ""
        if outcome.status == "terminated" and outcome.fmu_log:  # what the FMU logged is why it ended the run
            why += "; FMU log:\n" + "\n".join(outcome.fmu_log[-30:])
        verdict, reason, metrics = classify(criterion, outcome.status, why, recorder.rows, cols, dev_cols,
                                            system.start_time, stop)
        result.update(verdict=verdict, status=outcome.status, reason=reason, metrics=metrics,
                      time_reached_s=outcome.time, stop_time_s=stop, steps=outcome.steps)
        if outcome.status in ("failed", "terminated"):
            result["error"] = outcome.reason + ("\n" + "\n".join(outcome.fmu_log[-30:]) if outcome.fmu_log else "")
    except Exception as exc:  # the run's own failure: recorded, never the campaign's
        result.update(verdict="error", status="error", reason=f"{type(exc).__name__}: {exc}".splitlines()[0],
                      error=traceback.format_exc())
    result["wall_time_s"] = time.perf_counter() - wall0
    return result
