"""One simulation run: scenario file -> system -> master with observers -> results folder.

``run_scenario`` is what ``orchestrator run`` does. With ``isolate=True`` (the CLI) the simulation runs in a
child process watched by this one (orchestrator/fmi/isolation.py), so that a crashing or hanging FMU, a signal or a
timeout ends the run with a reason and the rows recorded so far. The results folder is written as the run goes:
``summary.json`` first with status ``running``, the CSV in blocks, then the final summary.
"""
from __future__ import annotations

import os
import shutil
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from orchestrator.fmi import isolation
from orchestrator.errors import UserError
from orchestrator.engine.events import EVENTS_FILE, EventRunner
from orchestrator.files import memory_bytes
from orchestrator.engine.hil_report import HilReport
from orchestrator.fmi.fmu import extraction_root, step_kernel_implementation, step_kernel_note
from orchestrator.engine.master import Master, Outcome
from orchestrator.engine.observers import (DivergenceGuard, FlightVerdict, ProgressBar, RealTimePacer,
                                           RealTimeSettings, Recorder)
from orchestrator.engine.results import (MARKER_FILE, SERIES_FILE, SUMMARY_FILE, CsvSink, environment, failed_for, prepare_output_dir,
                      read_series, reserve_summary_space, summary_write_problem, write_final_summary,
                      write_parquet_copy, write_summary)
from orchestrator.scenario.schema import LoadedScenario, load_scenario
from orchestrator.scenario.system import System, describe_connection, resolve

#: written by the simulation process's fault handler (a Python traceback on SIGSEGV/SIGABRT); read and removed
FAULT_FILE = ".faulthandler.log"
#: the scenario as it ran, one self-contained file (base chain merged, overrides applied): a run's folder alone
#: reproduces it (`orchestrator run results/NAME/scenario.yaml`)
SCENARIO_COPY = "scenario.yaml"
RESULT_FILES = (SERIES_FILE, SUMMARY_FILE, "timeseries.parquet", MARKER_FILE, FAULT_FILE, EVENTS_FILE, SCENARIO_COPY)


@dataclass
class RunResult:
    system: System
    outcome: Outcome
    labels: list[str]
    _rows: np.ndarray | None
    summary: dict
    out_dir: Path | None
    _loaded: bool = field(default=False, repr=False)

    @property
    def rows(self) -> np.ndarray:
        """The recorded rows (read back from the results folder when the run streamed them there)."""
        if self._rows is None and self.out_dir is not None:
            self._rows = read_series(self.out_dir)[1]
        return self._rows if self._rows is not None else np.zeros((0, 1 + len(self.labels)))

    def column(self, label: str) -> np.ndarray:
        return self.rows[:, 1 + self.labels.index(label)]

    @property
    def time(self) -> np.ndarray:
        return self.rows[:, 0]


def simulate(system: System, progress: bool | None = False, observers: list | None = None, *, sink=None,
             shared_progress: np.ndarray | None = None, record_buffer: np.ndarray | None = None,
             stop: isolation.StopHandlers | None = None,
             realtime: float | RealTimeSettings | None = None,
             events_log: Path | None = None) -> tuple[Master, Recorder, Outcome]:
    """Run a resolved system. ``observers`` are added after the divergence guard and the progress bar; they
    find the recording as ``master.recorder`` (a campaign's stability monitor ends diverging runs early).
    With ``sink`` the recording is handed to it in blocks instead of being kept in memory (in
    ``record_buffer`` if given); ``shared_progress`` is the isolation.Progress page to keep current; ``stop``
    receives the master's request_stop (signal handlers)."""
    extra = list(observers or [])
    labels = [f"{c}.{v.name}" for c, v in system.record]
    published = None if shared_progress is None else shared_progress[isolation.REC_COUNT: isolation.REC_FLUSHED + 1]
    recorder = Recorder(system.record_every, system.n_steps, labels, sink=sink, buffer=record_buffer,
                        published=published)
    observers = [DivergenceGuard(system.scenario.spec.divergence_limit, recorder)]
    if system.vehicle is not None:
        observers.append(FlightVerdict(system))
    if HilReport(system).bridges:
        observers.append(HilReport(system))
    if progress is not False:
        observers.append(ProgressBar(system.n_steps, progress))
    if system.events:  # who changes the run, before those who only watch it are last
        observers.append(EventRunner(system.events, events_log))
    observers.extend(extra)
    if realtime is not None:  # last: it waits, after the others have looked at the step
        observers.append(RealTimePacer.of(realtime, system.base_step, system.n_steps))
    master = Master(system, observers, recorder)
    master.progress = shared_progress
    if stop is not None:
        stop.attach(master.request_stop)
    outcome = master.run()
    if stop is not None and outcome.status == "interrupted" and stop.signal is not None:
        outcome.signal = stop.signal
    return master, recorder, outcome


def summarize(system: System, master: Master | None, outcome: Outcome) -> dict:
    sim_time = outcome.steps * system.base_step
    pacer = next((o for o in (master.observers if master is not None else []) if isinstance(o, RealTimePacer)), None)
    # remote components measure the round trip of every step (orchestrator/fmi/remote.py)
    remote = {name: inst.round_trip_stats() for name, inst in (master.instances if master is not None else {}).items()
              if hasattr(inst, "round_trip_stats")}
    verdict = next((o for o in (master.observers if master is not None else []) if isinstance(o, FlightVerdict)),
                   None)
    hil = next((o for o in (master.observers if master is not None else []) if isinstance(o, HilReport)), None)
    return {
        **({"realtime": pacer.report()} if pacer is not None else {}),
        **({"verdict": verdict.report()} if verdict is not None else {}),
        **({"remote": remote} if remote else {}),
        **({"hil": hil.report()} if hil is not None else {}),
        "scenario": {"name": system.scenario.name, "file": str(system.scenario.path),
                     "sha256": system.scenario.hash(), "overrides": system.scenario.overrides,
                     "thesis": system.scenario.spec.thesis,
                     **({"bases": [str(p) for p in system.scenario.bases]} if system.scenario.bases else {})},
        "outcome": {"status": outcome.status, "reason": outcome.reason, "component": outcome.component,
                    "time_s": outcome.time, "signal": outcome.signal, "fmu_log": outcome.fmu_log[-50:],
                    **({"terminated_by": outcome.component} if outcome.status == "terminated" else {}),
                    **({"traceback": outcome.traceback} if outcome.traceback else {})},
        "algorithm": system.algorithm,
        "step_kernel": master.step_kernel if master is not None else step_kernel_implementation(),
        "execution_order": system.order,
        "base_step_s": system.base_step,
        "start_time_s": system.start_time,
        "stop_time_s": system.start_time + system.n_steps * system.base_step,
        "steps": outcome.steps,
        "seed": system.scenario.spec.seed,
        "wall_time_s": outcome.wall_time,
        "real_time_factor": (sim_time / outcome.wall_time) if outcome.wall_time > 0 else None,
        "components": {
            name: {"fmu": str(c.remote or c.model.path), "model_identifier": c.model.model_identifier, "guid": c.model.guid,
                   "fmi_version": c.model.fmi_version,
                   "generation_tool": c.model.generation_tool, "implementation": c.implementation,
                   "step_s": c.step, "seed": c.seed,
                   "feedthrough_inputs": sorted(c.feedthrough_inputs)}
            for name, c in system.components.items()},
        "connections": [describe_connection(system, c) for c in system.connections],
        **({"events": next((o.fired for o in master.observers if isinstance(o, EventRunner)), [])}
           if master is not None and system.events else {}),
        # what the channel models realised, per connection with a channel (orchestrator/engine/channel_models.py)
        **({"links": [link.report() for link in master.links]} if master is not None and master.links else {}),
        **({"delay_rounding": {"mode": system.scenario.spec.delay_rounding,
                               "largest_s": max(abs(r["rounding_s"]) for r in system.roundings),
                               "rounded": system.roundings}} if system.roundings else {}),
        "notes": system.notes,
        **({"warnings": system.warnings} if system.warnings else {}),
        "versions": environment(),
    }


#: a %.17g value with its comma is at most 24 bytes, typically 20-23
_CSV_BYTES_PER_VALUE = 24


def check_recording_size(system: System, out_dir: Path | None) -> None:
    """Refuse a recording that cannot fit, before anything runs: on disk (streamed) or in memory."""
    spec = system.scenario.spec
    rows = system.n_steps // system.record_every + 1
    cols = 1 + len(system.record)
    err = system.scenario.error
    key = ("record", "interval") if spec.record.interval is not None else ("stop_time",)
    if out_dir is not None:
        need = rows * cols * _CSV_BYTES_PER_VALUE
        try:
            usage = shutil.disk_usage(out_dir if out_dir.exists() else _existing_parent(out_dir))
        except OSError:
            return
        free = usage.free
        if usage.total and need > free:  # (a pseudo file system, /proc, reports no size: creating the folder fails)
            raise err(key, f"the recording of {cols - 1} variables every {system.record_every * system.base_step:g}"
                           f" s over {system.n_steps * system.base_step:g} s is {rows:.3g} rows, about "
                           f"{need / 2 ** 30:.3g} GiB of CSV, and the disk of {out_dir} has {free / 2 ** 30:.3g} GiB free; "
                           "record less often (record.interval), fewer variables, or a shorter run")
    else:
        need = rows * cols * 8
        limit = memory_bytes() // 2
        if limit and need > limit:
            raise err(key, f"the recording of {cols - 1} variables over {system.n_steps * system.base_step:g} s is "
                           f"{rows:.3g} rows, {need / 2 ** 30:.3g} GiB in memory (more than half of this machine's "
                           f"{2 * limit / 2 ** 30:.3g} GiB); record less often or write it to a results folder")


def _existing_parent(path: Path) -> Path:
    path = path.absolute()
    while not path.exists() and path != path.parent:
        path = path.parent
    return path


def run_scenario(path: str | Path | LoadedScenario, *, out: Path | None = None, force: bool = False,
                 overrides: list[str] | None = None, progress: bool | None = None,
                 fmu_cache: Path | None = None, write: bool = True, observers: list | None = None,
                 isolate: bool = False, timeout: float | None = None, grace: float = 5.0,
                 realtime: float | RealTimeSettings | None = None) -> RunResult:
    """Load, resolve and run a scenario. ``write``: stream the results into a folder (``out``, default
    results/<file name>); otherwise keep them in memory. ``isolate``: run the simulation in a watched child
    process (needs ``write``); ``timeout``: a wall-clock limit in seconds (status ``timeout``); ``realtime``: pace
    the communication points to the wall clock at this factor (1 = real time), or as RealTimeSettings say (with
    the strict options: an overrun budget, a largest catch-up)."""
    loaded: LoadedScenario = path if isinstance(path, LoadedScenario) else load_scenario(path, overrides)
    system = resolve(loaded, fmu_cache)
    out_dir = Path(out) if out is not None else Path("results") / loaded.path.stem
    if not write:
        if isolate:
            raise ValueError("an isolated run writes its results: pass write=True")
        out_dir = None
    check_recording_size(system, out_dir)
    if out_dir is not None:
        out_dir = prepare_output_dir(out_dir, force, RESULT_FILES)
    model_notes = list(dict.fromkeys(n for c in system.components.values() for n in c.model.notes))
    for note in system.notes + model_notes + [n for n in [step_kernel_note()] if n]:
        print(f"note: {note}", file=sys.stderr)
    for warning in system.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    labels = [f"{c}.{v.name}" for c, v in system.record]
    if out_dir is None:
        master, recorder, outcome = _in_memory(system, progress, observers, timeout, realtime)
        summary = summarize(system, master, outcome)
        return RunResult(system, outcome, labels, recorder.rows, summary, None)

    started = Outcome(status="running", reason="the simulation is running")
    summary0 = summarize(system, None, started)
    summary0["files"] = [SERIES_FILE, SUMMARY_FILE, SCENARIO_COPY]
    try:
        write_summary(out_dir, summary0)
        (out_dir / SCENARIO_COPY).write_text(loaded.resolved_text(), encoding="utf-8")
    except OSError as exc:
        raise UserError(f"cannot write into {out_dir}: {exc.strerror or exc}") from None
    reserve_summary_space(out_dir)
    extraction_root()  # made here, so a child that dies cannot leave its own behind: this process removes it
    # the recorder's buffer in memory shared with this process: the rows not yet in the CSV survive a crash
    buffer = isolation.shared_rows(*Recorder.buffer_shape(system.n_steps, system.record_every, labels)) \
        if isolate else None

    def work(shared: np.ndarray, handlers: isolation.StopHandlers) -> dict:
        def commit(nbytes: int, rows: int) -> None:
            shared[isolation.CSV_BYTES], shared[isolation.CSV_ROWS] = nbytes, rows

        sink = CsvSink(out_dir / SERIES_FILE, labels, on_commit=commit)
        master, _, outcome = simulate(system, progress, observers, sink=sink, shared_progress=shared,
                                      record_buffer=buffer, stop=handlers, realtime=realtime,
                                      events_log=out_dir / EVENTS_FILE if system.events else None)
        files = [SERIES_FILE]
        try:
            files += write_parquet_copy(out_dir)
        except OSError as exc:  # a full disk: the outcome still reaches the user, and the CSV is whole
            outcome.status, outcome.reason = failed_for(outcome.status, outcome.reason, "timeseries.parquet "
                                                        f"could not be written: {exc.strerror or exc}")
        summary = summarize(system, master, outcome)
        summary["files"] = files + [SUMMARY_FILE, SCENARIO_COPY] + ([EVENTS_FILE] if system.events else [])
        try:
            shortened = write_final_summary(out_dir, summary)
        except OSError as exc:
            shortened = None
            outcome.status, outcome.reason = failed_for(outcome.status, outcome.reason, "summary.json could not "
                                                        f"be written: {exc.strerror or exc}")
        if shortened is not None:
            outcome.status, outcome.reason = failed_for(outcome.status, outcome.reason,
                                                        summary_write_problem(shortened))
        summary = summarize(system, master, outcome) | {"files": summary["files"]}
        return {"outcome": asdict(outcome), "summary": summary}

    wall0 = time.perf_counter()
    if isolate:
        end = isolation.run_watched(work, timeout=timeout, grace=grace, fault_file=out_dir / FAULT_FILE)
    else:
        end = isolation.run_watched_here(work, timeout)
    if end.result is not None:
        outcome = Outcome(**end.result["outcome"])
        summary = end.result["summary"]
    else:
        outcome, summary = _after_death(system, out_dir, end, time.perf_counter() - wall0, timeout, grace,
                                        buffer, labels)
    return RunResult(system, outcome, labels, None, summary, out_dir)


def _in_memory(system, progress, observers, timeout, realtime=None):
    """A run kept in memory (no folder), in this process, with an optional wall-clock limit."""
    if timeout is None:
        return simulate(system, progress, observers, realtime=realtime)
    ran = {}

    def work(shared, handlers):
        ran["run"] = simulate(system, progress, observers, stop=handlers, realtime=realtime)
        return {}

    isolation.run_watched_here(work, timeout)
    return ran["run"]


def _after_death(system: System, out_dir: Path, end: isolation.ChildEnd, wall: float,
                 timeout: float | None, grace: float, buffer: np.ndarray | None,
                 labels: list[str]) -> tuple[Outcome, dict]:
    """The outcome and summary of a simulation process that died: where it was, and the rows it completed
    (the CSV up to its last complete block, then the rows still in the shared buffer)."""
    p = end.progress
    k = max(p.get("k", 0), 0)
    t = system.start_time + k * system.base_step
    component = system.order[p["component"]] if 0 <= p.get("component", -1) < len(system.order) else None
    where = ""
    if component is not None:
        model = system.components[component].model.model_identifier
        doing = "initializing" if p.get("phase") == 0 else f"stepping from t = {t:.6g} s"
        where = f" while component {component!r} ({model}) was {doing}"
    # the CSV up to the last complete block; a block cut off mid-write is dropped
    csv = out_dir / SERIES_FILE
    rows = max(p.get("csv_rows", 0), 0)
    try:
        if csv.exists() and p.get("csv_bytes", 0) > 0:
            os.truncate(csv, p["csv_bytes"])
            held = p.get("rec_count", 0)
            # the buffer is consistent with the CSV when the rows it follows are the ones the CSV has
            if buffer is not None and held > 0 and p.get("rec_flushed") == rows and held <= len(buffer):
                with open(csv, "ab") as f:
                    f.write(CsvSink.format_rows(buffer[:held]))
                rows += held
    except OSError:
        pass
    last = (system.start_time + ((rows - 1) * system.record_every) * system.base_step) if rows > 0 else None
    kept = (f"; timeseries.csv keeps {rows} rows, up to t = {last:.6g} s" if last is not None
            else "; nothing had been recorded yet")
    if end.timed_out:
        status = "timeout"
        reason = (f"the wall-clock limit of {timeout:g} s (--timeout) was reached{where}; the simulation did not "
                  f"stop within {grace:g} s and {end.died}{kept}")
    elif end.signal is not None:
        status = "interrupted"
        reason = (f"interrupted by {isolation.signal_name(end.signal)}{where}; the simulation did not stop in "
                  f"time and {end.died}{kept}")
    else:
        status = "crashed"
        reason = f"the simulation process {end.died}{where}{kept}"
    outcome = Outcome(status=status, reason=reason, component=component, time=t, steps=k, wall_time=wall,
                      signal=end.signal, traceback=end.fault_log)
    summary = summarize(system, None, outcome)
    summary["files"] = [SERIES_FILE, SUMMARY_FILE, SCENARIO_COPY]
    try:
        shortened = write_final_summary(out_dir, summary)
        if shortened is not None:
            outcome.reason += f"; {summary_write_problem(shortened)}"
    except OSError as exc:
        outcome.reason += f"; summary.json could not be written: {exc.strerror or exc}"
    return outcome, summary
