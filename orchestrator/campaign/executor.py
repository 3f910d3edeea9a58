"""Where campaign runs execute: a local pool of worker processes (default), or a Dask distributed cluster.

Runs are processes, not threads: pythonfmu FMUs share one interpreter and its GIL per process. Both executors
take jobs with ``submit(key, job)`` and hand back finished ``(key, result)`` pairs from ``poll``. A worker runs
each simulation in a child process of its own (orchestrator/campaign/worker.py), which is what a hanging FMU
(``run_timeout``) or a crashing one takes down; should a worker process itself die (killed from outside), the
runs it had are retried once alone and then recorded as error results, so that never stops the campaign either.
"""
from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
import signal
import socket
import threading
import time
from pathlib import Path
from typing import Any

from orchestrator.errors import UserError
from orchestrator.campaign.worker import execute

Key = tuple[int, ...]  # (variation, grid index, repetition)


#: the worker process itself (not its simulation process, which worker.py replaces) died twice on this run
WORKER_DIED = ("the worker process died while running this delay, and again when it was run once more: killed "
               "from outside (the out-of-memory killer?)")


def _crash_result(job: dict[str, Any], reason: str, error: str | None = None) -> dict[str, Any]:
    return {"variation": job["variation"], "units": job["units"], "repetition": job.get("repetition", 0),
            "delay_s": job["delay_s"], "verdict": "error",
            "status": "error", "reason": reason, "error": error or reason, "metrics": {}, "time_reached_s": None,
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
        try:
            self._futures[self._pool.submit(execute, job)] = (key, job)
        except cf.process.BrokenProcessPool:  # a worker died since the last poll: nothing in flight is known good
            self._suspects.append((key, job))
            self._replace_broken_pool()

    def _replace_broken_pool(self) -> None:
        """Every job in flight is suspect: restart the pool, rerun them one by one in a pool of their own."""
        for key, job in self._futures.values():
            self._suspects.append((key, job))
        self._futures.clear()
        self._pool.shutdown(wait=False, cancel_futures=True)
        self._pool = self._new_pool(self.workers)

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
            self._replace_broken_pool()
        return out

    def _poll_solo(self) -> list[tuple[Key, dict]]:
        out = []
        if self._solo is not None:
            pool, fut, key, job = self._solo
            if fut.done():
                try:
                    out.append((key, fut.result()))
                except cf.process.BrokenProcessPool:
                    out.append((key, _crash_result(job, WORKER_DIED)))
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


class SchedulerLost(UserError):
    """The Dask scheduler went away in the middle of a campaign (exit 2, like an unreachable one)."""


def _check_address(address: str, timeout: float) -> tuple[str, str, int]:
    """(scheme, host, port) of a scheduler address that can be reached, or a one-paragraph UserError: Dask's
    own errors for bad addresses are tracebacks of its internals, and a refused port costs it the whole
    connect timeout."""
    scheme, sep, rest = address.partition("://")
    if not sep:
        scheme, rest = "tcp", address  # Dask's default protocol
    if scheme not in ("tcp", "tls"):
        raise UserError(f"--scheduler {address}: unsupported protocol {scheme + '://'!r}; give tcp://HOST:PORT, or "
                        f"tls://HOST:PORT with --tls-ca-file, --tls-cert and --tls-key")
    host, colon, port_text = rest.rpartition(":")
    host = host.strip("[]")
    if not colon or not host or not port_text.isdigit() or not 1 <= int(port_text) <= 65535 or "/" in host:
        raise UserError(f"--scheduler {address}: expected {scheme}://HOST:PORT with a port from 1 to 65535, e.g. "
                        f"{scheme}://127.0.0.1:8786")
    port = int(port_text)
    found: list = []

    def lookup() -> None:
        try:
            found.append(socket.getaddrinfo(host, port, type=socket.SOCK_STREAM))
        except OSError as exc:
            found.append(exc)

    looker = threading.Thread(target=lookup, daemon=True, name="qcs-resolve")  # DNS can take longer than allowed
    looker.start()
    looker.join(timeout)
    if not found or isinstance(found[0], OSError):
        why = f" ({found[0].strerror or found[0]})" if found else f" (no answer within {timeout:g} s)"
        raise UserError(f"--scheduler {address}: unknown host {host!r}{why}; check the address")
    return scheme, host, port


def _probe(address: str, host: str, port: int, timeout: float, security) -> None:
    """Connect as Dask would (TLS included) and wait for the scheduler's greeting: Dask itself waits forever on a
    port that accepts but does not answer, and reports a refused port or a bad certificate as a traceback."""
    import ssl

    start = ("Start one (dask scheduler --host 127.0.0.1; dask worker ADDRESS --nthreads 1), check the address, or "
             "leave out --scheduler to run on local processes")
    try:
        sock = socket.create_connection((host, port), timeout=timeout)
    except ConnectionRefusedError:
        raise UserError(f"--scheduler {address}: cannot reach a Dask scheduler there: connection refused (nothing "
                        f"listens on {host} port {port}). {start}") from None
    except OSError as exc:
        raise UserError(f"--scheduler {address}: cannot reach a Dask scheduler there within {timeout:g} s "
                        f"({exc.strerror or type(exc).__name__}). {start}") from None
    try:
        if security is not None:
            context = security.get_connection_args("client")["ssl_context"]
            try:
                sock = context.wrap_socket(sock)
            except ssl.SSLError as exc:
                raise UserError(f"--scheduler {address}: the TLS handshake failed ({exc.reason or exc}): the "
                                f"scheduler's certificate must be signed by the CA of --tls-ca-file, and this "
                                f"client's (--tls-cert) by the CA the scheduler trusts") from None
        greeting = sock.recv(8)  # a Dask scheduler sends its handshake as soon as it accepts
    except (socket.timeout, TimeoutError):
        raise UserError(f"--scheduler {address}: something listens there but sent no Dask handshake within "
                        f"{timeout:g} s: not a Dask scheduler"
                        f"{', or one that expects TLS (tls://)' if security is None else ''}? {start}") from None
    except OSError as exc:
        raise UserError(f"--scheduler {address}: the connection was closed at once "
                        f"({exc.strerror or type(exc).__name__}): not a Dask scheduler"
                        f"{', or one that expects TLS (tls://)' if security is None else ''}? {start}") from None
    finally:
        sock.close()
    if not greeting:
        raise UserError(f"--scheduler {address}: the connection was closed at once: not a Dask scheduler"
                        f"{', or one that expects TLS (tls://)' if security is None else ''}? {start}")


def _security(address: str, scheme: str, tls: dict[str, str | None] | None):
    """Dask Security for a tls:// scheduler, from the --tls-* flags or else Dask's own configuration
    (distributed.comm.tls.*), checked by building the client's SSL context here."""
    import ssl

    given = {k: v for k, v in (tls or {}).items() if v}
    if scheme != "tls":
        if given:
            raise UserError(f"--scheduler {address}: --tls-ca-file, --tls-cert and --tls-key need a tls:// address")
        return None
    from distributed.security import Security

    if given:
        missing = [f"--tls-{name.replace('_', '-')}" for name in ("ca_file", "cert", "key") if name not in given]
        if missing:
            raise UserError(f"--scheduler {address}: TLS needs all of --tls-ca-file, --tls-cert and --tls-key "
                            f"(missing: {', '.join(missing)})")
        for name, path in given.items():
            if not Path(path).is_file():
                raise UserError(f"--tls-{name.replace('_', '-')} {path}: no such file")
        security = Security(tls_ca_file=given["ca_file"], tls_client_cert=given["cert"],
                            tls_client_key=given["key"], require_encryption=True)
    else:
        security = Security()
        if not (security.tls_ca_file and security.tls_client_cert):
            raise UserError(f"--scheduler {address}: a tls:// scheduler needs certificates: give --tls-ca-file, "
                            f"--tls-cert and --tls-key (or set Dask's distributed.comm.tls.ca-file and "
                            f"distributed.comm.tls.client.cert/key)")
    try:
        security.get_connection_args("client")
    except (OSError, ssl.SSLError, ValueError) as exc:
        raise UserError(f"--scheduler {address}: the TLS certificate files cannot be used: {exc}") from None
    return security


class DaskExecutor:
    kind = "Dask"

    def __init__(self, address: str, timeout: float, limit: int | None = None,
                 tls: dict[str, str | None] | None = None):
        from orchestrator.extras import require

        Client = require("distributed", "campaign run --scheduler").Client
        import logging

        scheme, host, port = _check_address(address, timeout)
        security = _security(address, scheme, tls)
        _probe(address, host, port, timeout, security)
        # what goes wrong is reported here, once, in a sentence; Dask's loggers (each configured with its own
        # level) and the event loop's would add tracebacks to stderr
        for name in [n for n in logging.root.manager.loggerDict if n.startswith("distributed.")] + [
                "distributed", "tornado", "asyncio"]:
            logging.getLogger(name).setLevel(logging.CRITICAL + 1)
        self.address = address
        self.timeout = timeout
        made: list = []

        class _Client(Client):  # to hold the instance even when its constructor fails, and close it
            def start(self, **kwargs):
                made.append(self)
                return super().start(**kwargs)

        # in a thread of its own, bounded: should the scheduler stop answering half-way, Client() waits forever
        outcome: list = []

        def connect() -> None:
            try:
                outcome.append(_Client(address, timeout=f"{timeout}s", set_as_default=False, security=security))
            except Exception as exc:
                outcome.append(exc)

        connecting = threading.Thread(target=connect, daemon=True, name="qcs-dask-connect")
        connecting.start()
        connecting.join(2 * timeout + 5)
        if not outcome or isinstance(outcome[0], Exception):
            for client in made:
                _discard(client)
            why = (f"{type(outcome[0]).__name__}: {str(outcome[0]).splitlines()[0][:200] if str(outcome[0]) else ''}"
                   if outcome else f"no answer within {2 * timeout + 5:g} s")
            raise UserError(f"--scheduler {address}: the Dask scheduler there did not accept this client ({why})")
        self.client = outcome[0]
        try:
            self.client.wait_for_workers(1, timeout=timeout)
        except Exception:
            _discard(self.client)
            raise UserError(f"--scheduler {address}: the scheduler answers but has no workers after {timeout:g} s; "
                            f"start some with: dask worker {address} --nthreads 1") from None
        self.workers = len(self.client.scheduler_info().get("workers", {})) or 1
        self.limit = limit
        self._futures: dict[Any, tuple[Key, dict]] = {}
        self._cut_since: float | None = None

    @property
    def capacity(self) -> int:
        n = len(self.client.scheduler_info().get("workers", {})) or self.workers
        self.workers = n
        return (self.limit or n) + 1

    def in_flight(self) -> int:
        return len(self._futures)

    def submit(self, key: Key, job: dict) -> None:
        self._check_connected()
        # the task key only has to be unique on the scheduler; it never reaches a result (reports are identical
        # to a local campaign's)
        task = f"qcs-run-{job['campaign'][:12]}-{'-'.join(map(str, key))}-{time.monotonic_ns()}"
        fut = self.client.submit(execute, job, pure=False, key=task)
        self._futures[fut] = (key, job)

    def _check_connected(self) -> None:
        status = getattr(self.client, "status", "running")
        if status == "running":
            self._cut_since = None
            return
        now = time.monotonic()
        if self._cut_since is None:
            self._cut_since = now
        if status in ("closed", "closing", "failed") or now - self._cut_since > self.timeout:
            raise self._lost()

    def _lost(self) -> SchedulerLost:
        return SchedulerLost(f"lost the connection to the Dask scheduler {self.address} with {len(self._futures)} "
                             f"run(s) in flight; the runs finished before are stored: rerun the same command to "
                             f"resume (on a scheduler, or on local processes without --scheduler)")

    def poll(self, timeout: float) -> list[tuple[Key, dict]]:
        out: list[tuple[Key, dict]] = []
        deadline = time.monotonic() + timeout
        while True:
            self._check_connected()
            for fut in [f for f in self._futures if f.done()]:
                key, job = self._futures[fut]
                if fut.status == "finished":
                    try:
                        out.append((key, fut.result(timeout=self.timeout)))
                    except Exception:
                        raise self._lost() from None
                    del self._futures[fut]
                    continue
                try:
                    exc = fut.exception(timeout=self.timeout)
                except Exception:
                    exc = None
                if type(exc).__name__ == "KilledWorker":
                    del self._futures[fut]
                    # the same result as the local pool's for a worker process that dies twice: no worker
                    # address or task key in it, so that the report does not depend on where it ran
                    out.append((key, _crash_result(job, WORKER_DIED, f"Dask: {type(exc).__name__}: {exc}")))
                elif exc is None:  # "lost" or "cancelled": the scheduler forgot it, it went away
                    raise self._lost()
                else:
                    raise RuntimeError(f"Dask: {type(exc).__name__}: {exc}")
            if out or time.monotonic() >= deadline or not self._futures:
                return out
            time.sleep(0.02)

    def close(self, cancel: bool = False) -> None:
        try:
            if cancel and self._futures and self.client.status == "running":
                self.client.cancel(list(self._futures))
        except Exception:
            pass
        _discard(self.client)


def _discard(client) -> None:
    """Close a Dask client, whatever state its connection is in, without it printing a traceback later from
    its finalizer (which closes again and times out when the scheduler is gone)."""
    try:
        client.close(timeout=2)
    except Exception:
        pass
    try:
        client._loop_runner.stop()
    except Exception:
        pass
    client.__dict__["_Client__loop"] = None  # Client.__del__ closes only a client that has a loop


def make_executor(workers: int | None, scheduler: str | None, connect_timeout: float,
                  tls: dict[str, str | None] | None = None):
    if scheduler:
        return DaskExecutor(scheduler, connect_timeout, workers, tls)
    if tls and any(tls.values()):
        raise UserError("--tls-ca-file, --tls-cert and --tls-key apply to a tls:// --scheduler only")
    if workers:
        n = workers
    else:
        n = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    return LocalExecutor(max(1, n))
