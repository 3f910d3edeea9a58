"""Where campaign runs execute: a local pool of worker processes (default), or a Dask distributed cluster.

Runs are processes, not threads: pythonfmu FMUs share one interpreter and its GIL per process. Both executors
take jobs with ``submit(key, job)`` and hand back finished ``(key, result)`` pairs from ``poll``; a run that
kills its worker process (a crashing FMU) is retried once alone and then recorded as an error result, so it
never stops the campaign.
"""
from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
import signal
import threading
import time
from typing import Any

from ..errors import UserError
from .worker import execute

Key = tuple[int, int]


def _crash_result(job: dict[str, Any], text: str) -> dict[str, Any]:
    return {"variation": job["variation"], "units": job["units"], "delay_s": job["delay_s"], "verdict": "error",
            "status": "error", "reason": text, "error": text, "metrics": {}, "time_reached_s": None,
            "stop_time_s": None, "steps": 0, "worker": "", "wall_time_s": 0.0}


def _worker_init(parent: int) -> None:
    """In each worker process: leave Ctrl-C to the coordinator, and exit when the coordinator is gone (killed
    with -9, its pool cannot tell the workers)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # one run per process: BLAS thread pools would only compete with the other workers (and OpenBLAS threads
    # spin); numpy is not imported yet here, so this takes effect
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")

    def watch() -> None:
        while True:
            if os.getppid() != parent:
                os._exit(0)
            time.sleep(0.5)

    threading.Thread(target=watch, daemon=True, name="qcs-parent-watch").start()


class LocalExecutor:
    kind = "local processes"

    def __init__(self, workers: int):
        self.workers = workers
        self._ctx = multiprocessing.get_context("spawn")
        self._pool = self._new_pool(workers)
        self._futures: dict[cf.Future, tuple[Key, dict]] = {}
        self._suspects: list[tuple[Key, dict]] = []  # jobs in flight when a worker died: rerun one at a time
        self._retried: set[Key] = set()
        self._solo: tuple[cf.ProcessPoolExecutor, cf.Future, Key, dict] | None = None

    def _new_pool(self, n: int) -> cf.ProcessPoolExecutor:
        return cf.ProcessPoolExecutor(max_workers=n, mp_context=self._ctx, initializer=_worker_init,
                                      initargs=(os.getpid(),))

    @property
    def capacity(self) -> int:
        return self.workers + 1  # one queued, so a worker never waits for the coordinator

    def in_flight(self) -> int:
        return len(self._futures) + len(self._suspects) + (1 if self._solo else 0)

    def submit(self, key: Key, job: dict) -> None:
        self._futures[self._pool.submit(execute, job)] = (key, job)

    def poll(self, timeout: float) -> list[tuple[Key, dict]]:
        out: list[tuple[Key, dict]] = []
        out += self._poll_solo()
        if not self._futures:
            if self._solo:
                time.sleep(min(timeout, 0.05))
            return out
        done, _ = cf.wait(list(self._futures), timeout=timeout, return_when=cf.FIRST_COMPLETED)
        broken = False
        for fut in done:
            key, job = self._futures.pop(fut)
            try:
                out.append((key, fut.result()))
            except cf.process.BrokenProcessPool:
                broken = True
                self._suspects.append((key, job))
            except Exception as exc:  # execute() never raises; a pickling problem would land here
                out.append((key, _crash_result(job, f"{type(exc).__name__}: {exc}")))
        if broken:
            # every job in flight is suspect: restart the pool, rerun them one by one in a pool of their own
            for fut, (key, job) in list(self._futures.items()):
                self._suspects.append((key, job))
            self._futures.clear()
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = self._new_pool(self.workers)
        return out

    def _poll_solo(self) -> list[tuple[Key, dict]]:
        out = []
        if self._solo is not None:
            pool, fut, key, job = self._solo
            if fut.done():
                try:
                    out.append((key, fut.result()))
                except cf.process.BrokenProcessPool:
                    out.append((key, _crash_result(job, "the worker process died while running this delay "
                                                        "(twice, the second time alone): a crashing FMU")))
                pool.shutdown(wait=False)
                self._solo = None
        if self._solo is None and self._suspects:
            key, job = self._suspects.pop(0)
            pool = self._new_pool(1)
            self._solo = (pool, pool.submit(execute, job), key, job)
        return out

    def close(self, cancel: bool = False) -> None:
        pools = [self._pool] + ([self._solo[0]] if self._solo else [])
        for pool in pools:
            if cancel:
                for p in list(getattr(pool, "_processes", {}).values()):  # our own workers, by handle
                    try:
                        p.terminate()
                    except Exception:
                        pass
            pool.shutdown(wait=not cancel, cancel_futures=cancel)


class DaskExecutor:
    kind = "Dask"

    def __init__(self, address: str, timeout: float, limit: int | None = None):
        try:
            from distributed import Client
        except ImportError:
            raise UserError("--scheduler needs the Dask distributed package: pip install 'dask[distributed]'") from None
        self.address = address
        try:
            self.client = Client(address, timeout=f"{timeout}s", set_as_default=False)
        except (OSError, TimeoutError, ValueError) as exc:
            raise UserError(f"--scheduler {address}: cannot reach a Dask scheduler there within {timeout:g} s "
                            f"({type(exc).__name__}: {exc}). Start one (dask scheduler; dask worker ADDRESS "
                            f"--nthreads 1), check the address (tcp://HOST:8786), or leave out --scheduler to run "
                            f"on local processes") from None
        except Exception as exc:
            raise UserError(f"--scheduler {address}: {type(exc).__name__}: {exc}") from None
        try:
            self.client.wait_for_workers(1, timeout=timeout)
        except Exception:
            self.client.close()
            raise UserError(f"--scheduler {address}: the scheduler answers but has no workers after {timeout:g} s; "
                            f"start some with: dask worker {address} --nthreads 1") from None
        self.workers = len(self.client.scheduler_info().get("workers", {})) or 1
        self.limit = limit
        self._futures: dict[Any, tuple[Key, dict]] = {}

    @property
    def capacity(self) -> int:
        n = len(self.client.scheduler_info().get("workers", {})) or self.workers
        self.workers = n
        return (self.limit or n) + 1

    def in_flight(self) -> int:
        return len(self._futures)

    def submit(self, key: Key, job: dict) -> None:
        fut = self.client.submit(execute, job, pure=False, key=f"qcs-run-{job['campaign'][:12]}-{key[0]}-{key[1]}-"
                                                                f"{time.monotonic_ns()}")
        self._futures[fut] = (key, job)

    def poll(self, timeout: float) -> list[tuple[Key, dict]]:
        out: list[tuple[Key, dict]] = []
        deadline = time.monotonic() + timeout
        while True:
            for fut in [f for f in self._futures if f.done()]:
                key, job = self._futures.pop(fut)
                if fut.status == "finished":
                    out.append((key, fut.result()))
                else:
                    try:
                        exc = fut.exception()
                    except Exception as e:  # cancelled, or the scheduler went away
                        exc = e
                    name = type(exc).__name__
                    if name == "KilledWorker":
                        out.append((key, _crash_result(job, f"the Dask worker died while running this delay "
                                                            f"({exc}): a crashing FMU?")))
                    else:
                        raise RuntimeError(f"Dask: {name}: {exc}")
            if out or time.monotonic() >= deadline or not self._futures:
                return out
            time.sleep(0.02)

    def close(self, cancel: bool = False) -> None:
        try:
            if cancel and self._futures:
                self.client.cancel(list(self._futures))
            self.client.close()
        except Exception:
            pass


def make_executor(workers: int | None, scheduler: str | None, connect_timeout: float):
    if scheduler:
        return DaskExecutor(scheduler, connect_timeout, workers)
    if workers:
        n = workers
    else:
        n = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    return LocalExecutor(max(1, n))
