"""A simulation in a child process, watched by the command that started it.

An FMU is foreign code in our process: it can segfault, abort, call ``exit`` or hang in ``fmi2DoStep``, and a
signal that arrives while it runs Python code (pythonfmu FMUs run in our interpreter) is raised inside it. So
``orchestrator run`` forks the simulation off and watches it:

* the child writes its results as it goes (the CSV in blocks, see results.CsvSink) and keeps a small page of
  memory shared with the parent current: the macro step, the component being stepped, how much of the CSV is
  complete (``Progress``);
* SIGINT, SIGTERM and SIGHUP reaching either process become a request to stop at the next block of steps
  (Master.request_stop): the run ends cleanly with status ``interrupted``; a second SIGINT, or a child that does
  not stop within ``grace`` seconds, is killed; a signal inherited as ignored (nohup, a background job) stays
  ignored;
* a wall-clock ``timeout`` is a request to stop with status ``timeout``, then a kill after ``grace``;
* a child that dies (by a signal or an exit code, without its result) is reported with the signal, the component
  and the time it was at, and the parent cuts the CSV back to its last complete block.

Where ``os.fork`` does not exist the function runs in-process, with the same signal handling.
"""
from __future__ import annotations

import faulthandler
import json
import mmap
import os
import select
import signal
import sys
import threading
import time
import traceback
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

#: fields of the shared progress page (int64 each): the macro step and component being stepped, the phase, the
#: complete part of the CSV, and the rows the recorder holds in its (shared) buffer after the ones in the CSV
K, COMPONENT, PHASE, CSV_BYTES, CSV_ROWS, REC_COUNT, REC_FLUSHED = range(7)
PHASES = {0: "initializing", 1: "stepping"}
_FIELDS = 8
#: signals that stop a run cleanly; their exit codes are 128 + the signal number (130, 143, 129)
STOP_SIGNALS = tuple(s for s in (getattr(signal, n, None) for n in ("SIGINT", "SIGTERM", "SIGHUP")) if s)
_TIMEOUT_SIGNAL = getattr(signal, "SIGUSR1", None)


def signal_name(number: int) -> str:
    try:
        name = signal.Signals(number).name
    except ValueError:
        return f"signal {number}"
    text = {"SIGSEGV": "segmentation fault", "SIGABRT": "abort", "SIGBUS": "bus error", "SIGFPE":
            "floating-point exception", "SIGILL": "illegal instruction"}.get(name)
    return f"{name} ({text})" if text else name


def catchable(sig: int) -> bool:
    """False for a stop signal this process inherited as ignored (``nohup`` ignores SIGHUP, shells start
    background jobs with SIGINT ignored): it stays ignored, as Unix tools leave it."""
    return signal.getsignal(sig) is not signal.SIG_IGN


class Interrupted(KeyboardInterrupt):
    """A stop signal as an exception, where no FMU code runs (the campaign coordinator): exit 128 + signal."""

    def __init__(self, sig: int):
        super().__init__(f"interrupted by {signal_name(sig)}")
        self.signal = sig


class RaiseOnStopSignals:
    """Within ``with``: SIGINT, SIGTERM and SIGHUP (those not inherited as ignored) raise Interrupted in the main
    thread; the handlers before are restored after. Elsewhere than in the main thread it does nothing."""

    def __enter__(self) -> "RaiseOnStopSignals":
        self._previous = {}
        if threading.current_thread() is threading.main_thread():
            self._previous = {sig: signal.signal(sig, self._raise) for sig in STOP_SIGNALS if catchable(sig)}
        return self

    def __exit__(self, *exc) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)

    @staticmethod
    def _raise(sig, frame) -> None:
        raise Interrupted(sig)


class Progress:
    """The int64 page shared between the simulation and its watcher (anonymous shared memory, kept by fork)."""

    def __init__(self):
        self._map = mmap.mmap(-1, 8 * _FIELDS)
        self.array = np.frombuffer(self._map, dtype=np.int64)
        self.array[:] = -1
        self.array[CSV_BYTES:] = 0

    def commit(self, nbytes: int, rows: int) -> None:
        self.array[CSV_BYTES], self.array[CSV_ROWS] = nbytes, rows

    def snapshot(self) -> dict[str, int]:
        a = self.array
        return {"k": int(a[K]), "component": int(a[COMPONENT]), "phase": int(a[PHASE]),
                "csv_bytes": int(a[CSV_BYTES]), "csv_rows": int(a[CSV_ROWS]), "rec_count": int(a[REC_COUNT]),
                "rec_flushed": int(a[REC_FLUSHED])}


def shared_rows(rows: int, columns: int) -> np.ndarray:
    """A float64 array in anonymous shared memory: the recorder's buffer, which the watcher can still read when
    the simulation process is gone (the rows recorded after the last block written to the CSV)."""
    buffer = mmap.mmap(-1, max(1, rows * columns) * 8)
    return np.frombuffer(buffer, dtype=np.float64).reshape(max(rows, 1), columns)


class StopHandlers:
    """Signal handlers of the process that runs the master: they only record the request and pass it to
    ``target`` (Master.request_stop) once there is one, so nothing is raised inside an FMU."""

    def __init__(self, timeout_s: float | None = None):
        self.target: Callable[[str, str], None] | None = None
        self.pending: tuple[str, str] | None = None
        self.signal: int | None = None
        self.timeout_s = timeout_s
        self._previous = {}

    def install(self) -> "StopHandlers":
        for sig in STOP_SIGNALS + ((_TIMEOUT_SIGNAL,) if _TIMEOUT_SIGNAL else ()):
            if catchable(sig):
                self._previous[sig] = signal.signal(sig, self._handle)
        return self

    def restore(self) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        self._previous.clear()

    def attach(self, request_stop: Callable[[str, str], None]) -> None:
        self.target = request_stop
        if self.pending is not None:
            request_stop(*self.pending)

    def _handle(self, sig, frame) -> None:
        if sig == _TIMEOUT_SIGNAL or sig is None:
            request = ("timeout", f"the wall-clock limit of {self.timeout_s:g} s (--timeout) was reached")
        else:
            if self.signal is None:
                self.signal = sig
            request = ("interrupted", f"interrupted by {signal.Signals(sig).name}")
        if self.pending is None:
            self.pending = request
        if self.target is not None:
            self.target(*request)


@dataclass
class ChildEnd:
    """How the child ended: its result when it delivered one, else how it died."""

    result: dict[str, Any] | None
    died: str | None = None  # "was killed by SIGSEGV (segmentation fault)", "exited with code 3 ...", ...
    signal: int | None = None  # a stop signal the parent received and passed on
    timed_out: bool = False
    progress: dict[str, int] = field(default_factory=dict)
    fault_log: list[str] = field(default_factory=list)


def run_watched(work: Callable[[np.ndarray, StopHandlers], dict[str, Any]], *, timeout: float | None = None,
                grace: float = 5.0, fault_file: Path | None = None) -> ChildEnd:
    """Run ``work(progress_array, handlers)`` in a forked child (it must return a JSON-able dict) and watch it;
    without fork, run it here. Memory that ``work`` should share with this process (shared_rows) must be made
    before the call."""
    if not hasattr(os, "fork"):
        return run_watched_here(work, timeout)
    progress = Progress()
    read_end, write_end = os.pipe()
    parent = os.getpid()
    with warnings.catch_warnings():  # Python >= 3.12 warns about fork in a threaded process: we exec nothing
        warnings.simplefilter("ignore", DeprecationWarning)
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
    if pid == 0:  # the child: never returns
        os.close(read_end)
        _child(work, progress, write_end, timeout, fault_file, parent, grace)
    os.close(write_end)
    return _watch(pid, read_end, progress, timeout, grace, fault_file)


def _die_with(parent: int, grace: float) -> None:
    """If the watching process is killed (kill -9), stop as if told to, and exit after ``grace`` seconds if the
    simulation does not stop (an FMU hanging): an orphaned simulation would run on forever."""
    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.5)
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(grace)
        os._exit(1)

    threading.Thread(target=watch, daemon=True, name="qcs-watcher-alive").start()


def _child(work, progress: Progress, write_end: int, timeout, fault_file, parent: int, grace: float) -> None:
    code = 0
    try:
        handlers = StopHandlers(timeout).install()
        _die_with(parent, grace)
        if fault_file is not None:
            fault = open(fault_file, "w", encoding="utf-8")
            faulthandler.enable(fault, all_threads=False)
        result = work(progress.array, handlers)
        data = json.dumps(result, default=str).encode()
        view = memoryview(data)
        try:
            while view:
                view = view[os.write(write_end, view):]
        except BrokenPipeError:
            if os.getppid() == parent:
                raise
            # the watcher was killed (kill -9): the results folder is complete, summary.json included, and nobody
            # is left to read the result or the empty fault log
            if fault_file is not None:
                faulthandler.disable()
                Path(fault_file).unlink(missing_ok=True)
    except BaseException:
        traceback.print_exc()
        code = 70
    finally:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):  # a terminal or pipe that went away with the watcher
                pass
        # os._exit: no atexit handlers (they belong to the parent: its temporary folders) and no interpreter
        # teardown, where pythonfmu's export library has been seen to abort
        os._exit(code)


def _watch(pid: int, read_end: int, progress: Progress, timeout, grace, fault_file) -> ChildEnd:
    received: list[int] = []

    def forward(sig, frame):
        received.append(sig)
        try:
            os.kill(pid, signal.SIGKILL if (sig == signal.SIGINT and received.count(signal.SIGINT) > 1) else sig)
        except ProcessLookupError:
            pass

    previous = {sig: signal.signal(sig, forward) for sig in STOP_SIGNALS if catchable(sig)}
    chunks: list[bytes] = []
    deadline = None if timeout is None else time.monotonic() + timeout
    kill_at = None
    timed_out = False
    try:
        while True:
            now = time.monotonic()
            if received and kill_at is None:
                kill_at = now + grace
            if deadline is not None and now >= deadline and not timed_out:
                timed_out = True
                if _TIMEOUT_SIGNAL:
                    _kill(pid, _TIMEOUT_SIGNAL)
                kill_at = min(kill_at or float("inf"), now + grace)
            if kill_at is not None and now >= kill_at:
                _kill(pid, signal.SIGKILL)
                kill_at = float("inf")
            waits = [t for t in (deadline if not timed_out else None, kill_at) if t is not None and t != float("inf")]
            wait = max(0.0, min(waits) - now) if waits else None
            ready, _, _ = select.select([read_end], [], [], min(wait, 0.5) if wait is not None else 0.5)
            if ready:
                data = os.read(read_end, 1 << 16)
                if not data:
                    break
                chunks.append(data)
        _, status = os.waitpid(pid, 0)
    finally:
        os.close(read_end)
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    end = ChildEnd(None, signal=next((s for s in received), None), timed_out=timed_out,
                   progress=progress.snapshot(), fault_log=_read_fault_log(fault_file))
    text = b"".join(chunks)
    if os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0 and text:
        end.result = json.loads(text)
    elif os.WIFSIGNALED(status):
        end.died = f"was killed by {signal_name(os.WTERMSIG(status))}"
    else:
        code = os.WEXITSTATUS(status) if os.WIFEXITED(status) else status
        end.died = f"exited with code {code} before it finished (exit() or abort in an FMU?)"
    return end


def _kill(pid: int, sig: int) -> None:
    try:
        os.kill(pid, sig)
    except ProcessLookupError:
        pass


def _read_fault_log(fault_file: Path | None) -> list[str]:
    if fault_file is None:
        return []
    try:
        lines = Path(fault_file).read_text(encoding="utf-8", errors="replace").splitlines()
        Path(fault_file).unlink()
    except OSError:
        return []
    return [line for line in lines if line.strip()][-40:]


def run_watched_here(work: Callable[[np.ndarray, StopHandlers], dict[str, Any]],
                     timeout: float | None = None) -> ChildEnd:
    """``work`` in this process, with the same stop handling (signals and ``timeout`` end it cleanly between
    blocks of steps), but no protection from a crash."""
    progress = Progress()
    handlers = StopHandlers(timeout).install()
    timer = None
    if timeout is not None:
        timer = threading.Timer(timeout, lambda: handlers._handle(_TIMEOUT_SIGNAL, None))
        timer.daemon = True
        timer.start()
    try:
        return ChildEnd(work(progress.array, handlers), signal=handlers.signal, progress=progress.snapshot())
    finally:
        if timer is not None:
            timer.cancel()
        handlers.restore()
