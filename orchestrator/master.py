"""The co-simulation master: how a resolved system is stepped.

Semantics (README.md, "How the master steps", says the same for users):

* Base grid t_k = t0 + k h. A component with step n h is stepped at every k divisible by n, from t_k to t_k + n h,
  with its inputs held over the step (zero-order hold).
* Every connected output is a *channel* of the signal history. After a component steps in macro step k its
  outputs are published at t_{k+1} if it has direct feedthrough (a controller computes and applies at once),
  or at t_{k+n} if it has none (its outputs are states at the end of its step); until then the previous value
  is held.
* An input that does *not* feed through reads its source as it was at the start of the step, t_k; one that
  feeds through reads it at the end, t_{k+1} (Gauss-Seidel, which is why such sources are stepped first) or at
  t_k (Jacobi: one base step of lag). A connection delay of d base steps reads d steps further back; before the
  first sample arrives the input gets the connection's initial value.
* Gauss-Seidel therefore reproduces the sampled-data interconnection exactly: its algorithmic lag is zero on
  every connection, and the only latency is the configured delay plus the hold.

The loop is written for speed: per component step it does one fancy-index gather, one comparison (inputs
whose value did not change are not set again), the FMI calls through pre-built ctypes arrays, and one slice
write. Observers are called only at the steps they ask for.
"""
from __future__ import annotations

import ctypes
import time
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from .fmu import FmuCallError, FmuInstance, RealPort
from .signal_history import SignalHistory
from .system import Component, System, describe_connection


class Observer(Protocol):
    def start(self, master: "Master") -> None: ...
    def next_step(self, k: int) -> int | None: ...  # next macro step index (after k) it wants to see, or None
    def observe(self, master: "Master", k: int) -> None: ...
    def finish(self, master: "Master", outcome: "Outcome") -> None: ...


class StopRun(Exception):
    """Raised by an observer to end the run (diverged, user limit) with a status and reason."""

    def __init__(self, status: str, reason: str, component: str | None = None, time: float | None = None):
        super().__init__(reason)
        self.status, self.reason, self.component, self.time = status, reason, component, time


@dataclass
class Outcome:
    status: str = "running"  # completed | failed | diverged | interrupted
    reason: str = ""
    component: str | None = None
    time: float | None = None
    steps: int = 0
    wall_time: float = 0.0
    fmu_log: list[str] = field(default_factory=list)


class _Runner:
    """Everything the loop needs to step one component, resolved once (FMI calls prebound)."""

    __slots__ = ("name", "comp", "inst", "ratio", "h", "in_port", "in_cols", "in_offsets", "uniform_offset",
                 "gather", "in_a", "in_b", "last", "changed", "out_port", "out_slice", "out_cols",
                 "publish_later", "record_port", "c", "set_real", "get_real", "do_step", "in_ptrs", "out_ptrs",
                 "last_bytes", "in_views")

    def __init__(self, comp: Component, inst: FmuInstance):
        self.name = comp.name
        self.comp = comp
        self.inst = inst
        self.ratio = comp.step_ratio
        self.h = comp.step
        self.publish_later = bool(comp.step_ratio > 1 and not comp.feedthrough_inputs)
        self.record_port = None
        self.c, self.set_real, self.get_real, self.do_step = inst.raw_calls()


class Master:
    def __init__(self, system: System, observers: list[Observer] | None = None, recorder=None):
        self.system = system
        self.observers = list(observers or [])
        #: Recording is part of the loop rather than an observer: it may happen every step, and a Python call
        #: per step and variable would cost more than the FMU step itself.
        self.recorder = recorder
        self.instances: dict[str, FmuInstance] = {}
        self.outcome = Outcome()
        self.k = 0
        self._plan()

    # ------------------------------------------------------------------ planning
    def _plan(self) -> None:
        sys_ = self.system
        gs = sys_.algorithm == "gauss-seidel"
        # Channels: one per (source output, explicit initial) so a connection's own initial value can sit in
        # the rows before the start without disturbing other readers of the same output.
        self.channels: list[tuple[str, str, float | None]] = []
        channel_of: dict[tuple[str, str, float | None], int] = {}
        self.explicit_initial: dict[int, float] = {}
        per_comp: dict[str, list[int]] = {n: [] for n in sys_.components}

        def channel(comp: str, var: str, initial: float | None) -> int:
            key = (comp, var, initial)
            if key not in channel_of:
                channel_of[key] = len(self.channels)
                self.channels.append(key)
                per_comp[comp].append(channel_of[key])
                if initial is not None:
                    self.explicit_initial[channel_of[key]] = initial
            return channel_of[key]

        for name in sys_.order:  # plain channels of a component first, contiguous where possible
            for c in sys_.connections:
                if c.source == name:
                    channel(name, c.source_var.name, None)
        self.inputs: dict[str, list[tuple[int, int, Any]]] = {n: [] for n in sys_.components}
        for c in sys_.connections:
            explicit = c.initial if c.delay_steps > 0 else None
            ch = channel(c.source, c.source_var.name, explicit)
            offset = (1 if (gs and c.feedthrough) else 0) - c.delay_steps
            self.inputs[c.target].append((ch, offset, c))
        # Recorded outputs of slow components without feedthrough are published like connected ones, so that a
        # recording shows what the rest of the system saw; other recorded-only outputs are read at record time.
        recorded_only: dict[str, list] = {n: [] for n in sys_.components}
        self.record_sources: list[tuple[str, Any, int | None, int]] = []
        for comp, var in sys_.record:
            key = (comp, var.name, None)
            slow_state = sys_.components[comp].step_ratio > 1 and not sys_.components[comp].feedthrough_inputs
            if key in channel_of or (slow_state and var.causality == "output"):
                self.record_sources.append((comp, var, channel(comp, var.name, None), -1))
            else:
                recorded_only[comp].append(var)
                self.record_sources.append((comp, var, None, len(recorded_only[comp]) - 1))
        self._recorded_only = recorded_only
        self._channel_of = channel_of
        self._per_comp = per_comp
        lookback = max([1 - off for ins in self.inputs.values() for _, off, _ in ins] + [1])
        self.history = SignalHistory(len(self.channels), lookback)

    def lags(self) -> list[dict[str, Any]]:
        return [describe_connection(self.system, c) for c in self.system.connections]

    # ------------------------------------------------------------------ lifecycle
    def _instantiate(self) -> None:
        for name in self.system.order:
            comp = self.system.components[name]
            self.instances[name] = FmuInstance(comp.model, name)
        self.runners: list[_Runner] = []
        for name in self.system.order:
            comp = self.system.components[name]
            r = _Runner(comp, self.instances[name])
            ins = self.inputs[name]
            r.in_port = RealPort([c.target_var.vr for _, _, c in ins])
            r.in_cols = np.array([ch for ch, _, _ in ins], dtype=np.intp)
            r.in_offsets = np.array([off for _, off, _ in ins], dtype=np.intp)
            r.uniform_offset = int(r.in_offsets[0]) if len(ins) and np.all(r.in_offsets == r.in_offsets[0]) else None
            # gather: 0 no inputs, 1 one row and contiguous columns (a slice), 2 one row, 3 rows differ
            cols = [ch for ch, _, _ in ins]
            if not ins:
                r.gather = 0
            elif r.uniform_offset is not None and cols == list(range(cols[0], cols[0] + len(cols))):
                r.gather, r.in_a, r.in_b = 1, cols[0], cols[0] + len(cols)
            else:
                r.gather = 2 if r.uniform_offset is not None else 3
            r.last = np.full(len(ins), np.nan)
            r.changed = np.zeros(len(ins), dtype=bool)
            chans = self._per_comp[name]
            r.out_port = RealPort([comp.model.variables[self.channels[ch][1]].vr for ch in chans])
            r.out_cols = np.array(chans, dtype=np.intp)
            contiguous = len(chans) > 0 and chans == list(range(chans[0], chans[0] + len(chans)))
            r.out_slice = slice(chans[0], chans[0] + len(chans)) if contiguous else None
            rec = self._recorded_only[name]
            if rec:
                r.record_port = RealPort([v.vr for v in rec])
            self.runners.append(r)
        self._runner_of = {r.name: r for r in self.runners}
        self._pending: dict[int, list] = {}
        # FMI reads and writes go straight between the FMU and the rows of the history where the columns are
        # contiguous: one pointer per ring row, computed once (the history array is never reallocated).
        data = self.history.data
        dptr = ctypes.POINTER(ctypes.c_double)
        for r in self.runners:
            r.last_bytes = b""
            r.in_ptrs = ([ctypes.cast(data[i, r.in_a:].ctypes.data, dptr) for i in range(data.shape[0])]
                         if r.gather == 1 else None)
            # one persistent view per ring row: creating a numpy view each step costs more than reading it
            r.in_views = [data[i, r.in_a:r.in_b] for i in range(data.shape[0])] if r.gather == 1 else None
            r.out_ptrs = ([ctypes.cast(data[i, r.out_slice.start:].ctypes.data, dptr) for i in range(data.shape[0])]
                          if r.out_slice is not None and not r.publish_later else None)
        # Holding values from one row to the next is needed only for components slower than the base step.
        self._carry = any(r.ratio > 1 and r.out_port.n for r in self.runners)
        self._plan_recording()

    def _initialize(self) -> None:
        t0 = self.system.start_time
        t_end = t0 + self.system.n_steps * self.system.base_step
        row0 = np.zeros(self.history.data.shape[1])
        done: set[str] = set()
        for r in self.runners:
            self.k = 0
            inst = r.inst
            inst.setup_experiment(t0, t_end)
            if r.comp.values:
                inst.set_values(r.comp.values)
            inst.enter_initialization_mode()
            ins = self.inputs[r.name]
            for j, (ch, off, c) in enumerate(ins):
                if c.delay_steps > 0 and c.initial is not None:
                    value = c.initial
                elif c.source in done:
                    value = row0[ch]
                else:
                    continue  # source not initialized yet: the input keeps its start value until the first step
                r.in_port.values[j] = value
                r.last[j] = value
            if len(ins):
                known = ~np.isnan(r.last)
                if known.all():
                    inst.write(r.in_port)
                elif known.any():
                    inst.write_subset(r.in_port, np.flatnonzero(known))
            inst.exit_initialization_mode()
            if r.out_port.n:
                row0[r.out_cols] = inst.read(r.out_port)
            done.add(r.name)
        self.history.fill_before_start(row0, self.explicit_initial)

    # ------------------------------------------------------------------ run
    def run(self) -> Outcome:
        out = self.outcome
        wall0 = time.perf_counter()
        t_current = self.system.start_time
        try:
            self._instantiate()
            self._initialize()
            if self.recorder is not None:
                self.recorder.count = 0
                self.record_now(0)
            for obs in self.observers:
                obs.start(self)
            self._notify(0)
            n = self.system.n_steps
            k = 0
            while k < n:
                stop = min([n] + [s for s in (o.next_step(k) for o in self.observers) if s is not None])
                stop = max(stop, k + 1)
                self._advance(k, stop)
                k = stop
                self.k = k
                t_current = self.time(k)
                self._notify(k)
            out.status = "completed"
        except FmuCallError as exc:
            out.status, out.reason, out.component = "failed", str(exc), exc.instance
            out.fmu_log = list(exc.log)
            out.time = self.time(self.k)
        except StopRun as exc:
            out.status, out.reason, out.component = exc.status, exc.reason, exc.component
            out.time = exc.time if exc.time is not None else self.time(self.k)
        except KeyboardInterrupt:
            out.status, out.reason = "interrupted", "interrupted by the user (Ctrl-C)"
            out.time = self.time(self.k)
        finally:
            out.steps = self.k
            out.wall_time = time.perf_counter() - wall0
            if out.time is None:
                out.time = t_current if out.status != "completed" else self.time(self.system.n_steps)
            for obs in self.observers:
                try:
                    obs.finish(self, out)
                except Exception:  # an observer failing at the end must not hide the run's own outcome
                    pass
            for inst in self.instances.values():
                inst.close()
        return out

    def time(self, k: int) -> float:
        return self.system.start_time + k * self.system.base_step

    def _notify(self, k: int) -> None:
        for obs in self.observers:
            obs.observe(self, k)

    def _advance(self, k0: int, k1: int) -> None:
        """Macro steps k0 .. k1-1. The hot loop of the whole tool: every lookup is local, and reads and writes
        go straight between FMU and history where the columns allow it."""
        data = self.history.data
        mask = self.history.mask
        runners = self.runners
        t0 = self.system.start_time
        h = self.system.base_step
        pending = self._pending
        carry = self._carry
        not_equal, count_nonzero = np.not_equal, np.count_nonzero
        rec = self.recorder
        if rec is not None:
            rec_every, rec_data, rec_cols, rec_pos, rec_only = (rec.every, rec.data, self._rec_cols, self._rec_pos,
                                                                self._rec_only)
            rec_slices = self._rec_slices
            rec_next = (k0 // rec_every + 1) * rec_every
        else:
            rec_next = -1
        k = k0
        try:
            for k in range(k0, k1):
                row_next = (k + 1) & mask
                if carry:
                    data[row_next] = data[k & mask]
                if pending:
                    for cols, values in pending.pop(k + 1, ()):
                        data[row_next, cols] = values
                t = t0 + k * h
                for r in runners:
                    if r.ratio != 1 and k % r.ratio:
                        continue
                    g = r.gather
                    if g:
                        port = r.in_port
                        if g == 1:
                            row_in = (k + r.uniform_offset) & mask
                            vals = r.in_views[row_in]
                            source = r.in_ptrs[row_in]
                        else:
                            vals = port.values
                            source = port.buffer
                            if g == 2:
                                data[(k + r.uniform_offset) & mask].take(r.in_cols, out=vals)
                            else:
                                vals[:] = data[(k + r.in_offsets) & mask, r.in_cols]
                        current = vals.tobytes()
                        if current != r.last_bytes:  # something changed: set exactly what changed
                            if count_nonzero(not_equal(vals, r.last, out=r.changed)) == port.n:
                                status = r.set_real(r.c, port.vr_array, port.n, source)
                                if status > 1:
                                    r.inst.fail("fmi2SetReal", status)
                            else:
                                port.values[:] = vals
                                r.inst.write_subset(port, np.flatnonzero(r.changed))
                            r.last[:] = vals
                            r.last_bytes = current
                    status = r.do_step(r.c, t, r.h, 1)
                    if status > 1:
                        r.inst.fail("fmi2DoStep", status)
                    port = r.out_port
                    if port.n:
                        if r.out_ptrs is not None:
                            status = r.get_real(r.c, port.vr_array, port.n, r.out_ptrs[row_next])
                            if status > 1:
                                r.inst.fail("fmi2GetReal", status)
                            continue
                        status = r.get_real(r.c, port.vr_array, port.n, port.buffer)
                        if status > 1:
                            r.inst.fail("fmi2GetReal", status)
                        if r.publish_later:
                            pending.setdefault(k + r.ratio, []).append((r.out_cols, port.values.copy()))
                        else:
                            data[row_next, r.out_cols] = port.values
                if k + 1 == rec_next:
                    row = rec_data[rec.count]
                    row[0] = t0 + (k + 1) * h
                    if rec_slices is not None:
                        row[rec_slices[0]] = data[row_next, rec_slices[1]]
                    else:
                        row[rec_pos] = data[row_next, rec_cols]
                    for r, positions in rec_only:
                        row[positions] = r.inst.read(r.record_port)
                    rec.count += 1
                    rec_next += rec_every
        except BaseException:
            self.k = k  # the failing macro step: its start time is when the run ended
            raise
        self.k = k1

    def _plan_recording(self) -> None:
        rec_cols, rec_pos = [], []
        only: dict[str, list[int]] = {}
        for i, (comp, var, ch, pos) in enumerate(self.record_sources):
            if ch is not None:
                rec_cols.append(ch)
                rec_pos.append(1 + i)
            else:
                only.setdefault(comp, []).append(1 + i)
        self._rec_cols = np.array(rec_cols, dtype=np.intp)
        self._rec_pos = np.array(rec_pos, dtype=np.intp)
        self._rec_only = [(self._runner_of[c], np.array(p, dtype=np.intp)) for c, p in only.items()]
        self._rec_slices = None
        if rec_cols and rec_cols == list(range(rec_cols[0], rec_cols[0] + len(rec_cols))) and \
                rec_pos == list(range(rec_pos[0], rec_pos[0] + len(rec_pos))):
            self._rec_slices = (slice(rec_pos[0], rec_pos[-1] + 1), slice(rec_cols[0], rec_cols[-1] + 1))

    def record_now(self, k: int) -> None:
        """Record step k outside the loop (the initial state)."""
        rec = self.recorder
        row = rec.data[rec.count]
        row[0] = self.time(k)
        row[self._rec_pos] = self.history.row(k)[self._rec_cols]
        for r, positions in self._rec_only:
            row[positions] = r.inst.read(r.record_port)
        rec.count += 1

    def channel_row(self, k: int) -> np.ndarray:
        return self.history.row(k)

    def channel_label(self, ch: int) -> str:
        comp, var, _ = self.channels[ch]
        return f"{comp}.{var}"
