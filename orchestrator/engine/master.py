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

The loop is written for speed. Per component step it makes one call of the instance's StepKernel (in C when
compiled), which reads the inputs from the history, sets those whose bits changed, calls fmi2DoStep, gets the
outputs and writes them to the next row; the recorded channels are copied out of the history in one block per
run of steps. Observers are called only at the steps they ask for. With the compiled kernel the whole block of
steps runs in C (_fmi_step.advance, Master._advance_block), which calls the Python-side runners back at their
points; the per-step Python loop (_advance_per_step) is its reference, with the same bits.
"""
from __future__ import annotations

import ctypes
import math
import os
import time
from dataclasses import dataclass, field, replace
from typing import Any, Protocol

import numpy as np

from orchestrator.fmi import fmu as _fmu
from orchestrator.fmi.fmi3 import open_instance
from orchestrator.fmi.fmu import (DISCRETE_TYPES, BlockPlan, BlockRead, BlockUnit, FmuCallError, FmuInstance, RealPort,
                                  StepKernel, TypedPort, check_block_layout, step_kernel_implementation)
from orchestrator.engine.channel_models import Link, Realisation
from orchestrator.engine.manipulators import OutputManipulator
from orchestrator.scenario.events import OutputChange
from orchestrator.fmi.remote import RemoteInstance
from orchestrator.engine.signal_history import BLOCK_ROWS, MIN_ROWS, SignalHistory
from orchestrator.scenario.system import VEHICLE_OUTPUTS, Component, System, describe_connection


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
    status: str = "running"  # completed | stopped | terminated | failed | diverged | interrupted | timeout | crashed
    reason: str = ""
    component: str | None = None
    time: float | None = None
    steps: int = 0
    wall_time: float = 0.0
    fmu_log: list[str] = field(default_factory=list)
    signal: int | None = None  # the signal that interrupted the run (exit code 128 + it)
    traceback: list[str] = field(default_factory=list)  # Python stack of a crashed simulation process


class _Runner:
    """Everything the loop needs to step one component, resolved once."""

    __slots__ = ("name", "comp", "inst", "ratio", "in_port", "in_cols", "in_offsets", "known", "out_port",
                 "out_cols", "publish_later", "record_port", "kernel", "call", "state", "ins", "discrete_in",
                 "discrete_out")

    def __init__(self, comp: Component, inst: FmuInstance):
        self.name = comp.name
        self.comp = comp
        self.inst = inst
        self.ratio = comp.step_ratio
        self.record_port = None


STEPPINGS = ("block", "per-step")


def stepping_implementation() -> str:
    """"block" when the compiled kernel is in use (the default), else "per-step"; QCS_STEP_KERNEL=c-step keeps
    the compiled kernel per FMU step under today's Python loop (the reference the block stepper is tested
    against) and QCS_STEP_KERNEL=python runs both the loop and the kernel in Python."""
    if step_kernel_implementation() != "c" or os.environ.get("QCS_STEP_KERNEL", "").lower() == "c-step":
        return "per-step"
    return "block"


class Master:
    def __init__(self, system: System, observers: list[Observer] | None = None, recorder=None,
                 stepping: str | None = None):
        self.system = system
        self.observers = list(observers or [])
        #: Recording is part of the loop rather than an observer: it may happen every step, and a Python call
        #: per step and variable would cost more than the FMU step itself.
        self.recorder = recorder
        self.instances: dict[str, FmuInstance] = {}
        self.outcome = Outcome()
        self.k = 0
        #: "c" or "python": which StepKernel implementation steps the FMUs (the results are the same bits)
        self.step_kernel = step_kernel_implementation()
        #: "block": the compiled kernel runs whole blocks of macro steps (_fmi_step.advance, calling Python back
        #: only for the Python-side runners); "per-step": the Python loop calls the kernel per FMU step. Same bits.
        self.stepping = stepping or stepping_implementation()
        if self.stepping not in STEPPINGS:
            raise ValueError(f"stepping must be one of {', '.join(STEPPINGS)}, not {self.stepping!r}")
        if self.stepping == "block":
            if self.step_kernel != "c":
                raise ValueError("block stepping needs the compiled step kernel (orchestrator.fmi._fmi_step)")
            check_block_layout()
        #: [BlockPlan, its address, _fmi_step.advance, the recording buffer it points into, what it points into],
        #: made at the first block
        self._block: list | None = None
        #: None, or an int64 array [k, component index, phase, ...] the master and the step kernel keep current
        #: (phase 0 initialization, 1 stepping): it lives in memory shared with a watching process, which can
        #: then tell where a crashed simulation was (orchestrator/fmi/isolation.py)
        self.progress: np.ndarray | None = None
        self._stop_request: tuple[str, str] | None = None
        self.links: list[Link] = []  # the runners of connections with a channel model
        self.link_of: dict[int, Link] = {}  # by scenario connection
        self.manipulators: dict[str, OutputManipulator] = {}  # by component, for events' override and bias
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
        # Input tables are sources of their own: a channel per column, written one step ahead by a table runner,
        # read at the start of the consumer's step (offset 0) whatever the algorithm
        self.tables: list[tuple[str, Any, np.ndarray]] = []
        for name, comp in sys_.components.items():
            if comp.inputs_from is None:
                continue
            cols = []
            for var in comp.inputs_from.variables:
                key = (f"{name}.inputs_from", var.name, None)
                channel_of[key] = len(self.channels)
                self.channels.append(key)
                cols.append(channel_of[key])
                self.inputs[name].append((channel_of[key], 0, _TableFeed(key[0], var)))
            self.tables.append((name, comp.inputs_from, np.array(cols, dtype=np.intp)))
        #: links (orchestrator/engine/channel_models.py), by scenario connection: [(source channel, link column, connection)]
        self._link_parts: dict[int, list[tuple[int, int, Any]]] = {}
        for c in sys_.connections:
            if c.channel is not None:  # the receiver reads the link's own column, which the link writes each row
                src = channel(c.source, c.source_var.name, None)
                key = (f"link{c.index}", c.target_var.name, None)
                channel_of[key] = len(self.channels)
                self.channels.append(key)
                self._link_parts.setdefault(c.index, []).append((src, channel_of[key], c))
                self.inputs[c.target].append((channel_of[key], 1 if (gs and c.feedthrough) else 0, c))
                continue
            explicit = c.initial if c.delay_steps > 0 else None
            ch = channel(c.source, c.source_var.name, explicit)
            offset = (1 if (gs and c.feedthrough) else 0) - c.delay_steps
            self.inputs[c.target].append((ch, offset, c))
        # Outputs that events override or bias get a channel, where the manipulator changes them for every reader;
        # those a condition reads get one too, so that it sees them as the rest of the system does (published)
        self._manipulated: dict[str, list[str]] = {}
        for event in sys_.events:
            for comp, var in event.condition.signals if event.condition is not None else ():
                channel(comp, var, None)
            for action in event.actions:
                if isinstance(action, OutputChange):
                    names = self._manipulated.setdefault(action.component, [])
                    for var in action.variables:
                        if var not in names:
                            names.append(var)
                            channel(action.component, var, None)
        if sys_.vehicle is not None:  # what the flight verdict reads (observers.FlightVerdict)
            for comp, outputs in zip(sys_.vehicle, VEHICLE_OUTPUTS.values()):
                for var in outputs:
                    channel(comp, var, None)
        # Recorded outputs of slow components without feedthrough are published like connected ones, so that a
        # recording shows what the rest of the system saw; other recorded-only outputs are read at record time.
        recorded_only: dict[str, list] = {n: [] for n in sys_.components}
        self.record_sources: list[tuple[str, Any, int | None, int]] = []
        # A Real input without feedthrough is recorded at row k as the value set before the doStep from t_k
        # (applied over the step starting at t_k), read from the history at the row its step kernel reads, not
        # from the FMU after the step (which is the value applied over the step ending at t_k). A link (channel
        # model) computes that row only in step k itself: its column of the last row of a block is filled in
        # after the next block's first step (Master._fill_deferred); computing it earlier would move events on
        # the link by one row.
        applied: dict[tuple[str, str], tuple[int, int, bool]] = {}
        for comp, ins in self.inputs.items():
            for ch, off, c in ins:
                if c.target_var.type == "Real" and not c.feedthrough:
                    applied[(comp, c.target_var.name)] = (ch, off, c.channel is not None)
        #: recorded applied inputs: [(position in the row, history column, row offset, receiver's step ratio,
        #: fed by a link)]
        self.record_applied: list[tuple[int, int, int, int, bool]] = []
        for comp, var in sys_.record:
            key = (comp, var.name, None)
            if var.causality == "input" and (comp, var.name) in applied:
                ch, off, linked = applied[(comp, var.name)]
                self.record_applied.append((1 + len(self.record_sources), ch, off, sys_.components[comp].step_ratio,
                                            linked))
                self.record_sources.append((comp, var, ch, -2))
                continue
            slow_state = sys_.components[comp].step_ratio > 1 and not sys_.components[comp].feedthrough_inputs
            # Integer and Boolean outputs are always published: they are read with their own FMI call
            discrete = var.type in DISCRETE_TYPES and var.causality == "output"
            if key in channel_of or (slow_state and var.causality == "output") or discrete:
                self.record_sources.append((comp, var, channel(comp, var.name, None), -1))
            else:
                recorded_only[comp].append(var)
                self.record_sources.append((comp, var, None, len(recorded_only[comp]) - 1))
        self._recorded_only = recorded_only
        self._channel_of = channel_of
        self._per_comp = per_comp
        lookback = max([1 - off for ins in self.inputs.values() for _, off, _ in ins] + [1] +
                       [math.ceil(parts[0][2].channel.max_delay / sys_.base_step) + 2
                        for parts in self._link_parts.values()])
        # an applied input of the last recorded row of a block is read up to ratio - 1 - offset rows further back
        reach = max([ratio - 1 - off for _, _, off, ratio, _ in self.record_applied] + [0])
        # the block stepper leaves C only between blocks, so it gets a deeper ring and longer blocks
        self.history = SignalHistory(len(self.channels), lookback + reach,
                                     BLOCK_ROWS if self.stepping == "block" else MIN_ROWS)
        #: _advance never runs more steps than the ring holds, so recorded rows are still there at its end
        self.chunk = self.history.size - 1 - reach

    def lags(self) -> list[dict[str, Any]]:
        return [describe_connection(self.system, c) for c in self.system.connections]

    # ------------------------------------------------------------------ lifecycle
    def _instantiate(self) -> None:
        for name in self.system.order:
            comp = self.system.components[name]
            self.instances[name] = open_instance(comp.model, name) if comp.remote is None else \
                RemoteInstance(comp.model, name, comp.remote)
            if hasattr(self.instances[name], "clock_step"):  # FMI 3.0: a fixed clock's ticks are checked on it
                self.instances[name].clock_step(comp.step, self.system.base_step)
        self.runners: list[_Runner] = []
        for name in self.system.order:
            comp = self.system.components[name]
            r = _Runner(comp, self.instances[name])
            ins = [i for i in self.inputs[name] if i[2].target_var.type == "Real"]
            r.ins = ins
            r.in_port = RealPort([c.target_var.vr for _, _, c in ins])
            r.in_cols = np.array([ch for ch, _, _ in ins], dtype=np.intp)
            r.in_offsets = np.array([off for _, off, _ in ins], dtype=np.intp)
            r.known = np.zeros(len(ins), dtype=bool)  # inputs given a value during initialization
            variables = comp.model.variables
            chans = [ch for ch in self._per_comp[name] if variables[self.channels[ch][1]].type == "Real"]
            r.out_port = RealPort([variables[self.channels[ch][1]].vr for ch in chans])
            r.out_cols = np.array(chans, dtype=np.intp)
            r.discrete_in = _discrete_ports([i for i in self.inputs[name] if i[2].target_var.type != "Real"],
                                            lambda i: i[2].target_var)
            r.discrete_out = _discrete_ports([ch for ch in self._per_comp[name]
                                              if variables[self.channels[ch][1]].type != "Real"],
                                             lambda ch: variables[self.channels[ch][1]])
            # a slow component without feedthrough: its outputs stay in its port until they are due
            r.publish_later = bool(r.ratio > 1 and not comp.feedthrough_inputs and r.out_port.n)
            rec = self._recorded_only[name]
            if rec:
                r.record_port = RealPort([v.vr for v in rec])
            self.runners.append(r)
        self._runner_of = {r.name: r for r in self.runners}
        self._pending: dict[int, list] = {}
        # Holding values from one row to the next is needed only for components slower than the base step.
        self._carry = any(r.ratio > 1 and (r.out_port.n or r.discrete_out) for r in self.runners)
        self._plan_recording()

    def _initialize(self) -> None:
        t0 = self.system.start_time
        t_end = t0 + self.system.n_steps * self.system.base_step
        row0 = np.zeros(self.history.data.shape[1])
        done: set[str] = set()
        for name, table, cols in self.tables:
            row0[cols] = table.at(t0)
            done.add(f"{name}.inputs_from")
        progress = self.progress
        link_source = {col: src for parts in self._link_parts.values() for src, col, _ in parts}
        for index, r in enumerate(self.runners):
            self.k = 0
            if progress is not None:
                progress[0], progress[1], progress[2] = 0, index, 0
            inst = r.inst
            inst.setup_experiment(t0, t_end)
            if r.comp.values:
                inst.set_values(r.comp.values)
            inst.enter_initialization_mode()
            ins = r.ins

            def initial_value(ch, c):
                if c.delay_steps > 0 and c.initial is not None:
                    return c.initial
                if c.source in done:
                    return row0[link_source.get(ch, ch)]
                return None  # source not initialized yet: the input keeps its start value until the first step

            for j, (ch, off, c) in enumerate(ins):
                value = initial_value(ch, c)
                if value is not None:
                    r.in_port.values[j] = value
                    r.known[j] = True
            if r.known.all():
                if len(ins):
                    inst.write(r.in_port)
            elif r.known.any():
                inst.write_subset(r.in_port, np.flatnonzero(r.known))
            for port in r.discrete_in:
                port.initialize(inst, [initial_value(ch, c) for ch, _, c in port.items])
            inst.exit_initialization_mode()
            if r.out_port.n:
                row0[r.out_cols] = inst.read(r.out_port)
            for port in r.discrete_out:
                row0[port.cols] = inst.read_typed(port.port)
            done.add(r.name)
        for parts in self._link_parts.values():  # what a receiver holds until its first packet arrives: as on a
            for src, col, c in parts:          # plain connection, `initial` when no packet can arrive at once
                row0[col] = c.initial if c.initial is not None and c.delay_steps > 0 else row0[src]
        self.history.fill_before_start(row0, self.explicit_initial)
        self._plan_links(row0)
        for index, r in enumerate(self.runners):
            r.kernel = StepKernel(r.inst, r.in_port, r.out_port, r.comp.step, self.history.data, r.in_offsets,
                                  r.in_cols, None if r.publish_later else r.out_cols, r.in_port.values,
                                  r.known, self.step_kernel, progress, index)
            r.call, r.state = r.kernel.call, r.kernel.state
            if r.discrete_in or r.discrete_out:  # Integer/Boolean around the Real kernel, same call signature
                slow_state = r.ratio > 1 and not r.comp.feedthrough_inputs
                r.state = _DiscreteStep(r, self.history.data, self.history.mask, self._pending if slow_state else None,
                                        progress, index)
                r.call = _discrete_step
        if progress is not None:
            progress[2] = 1
        # the tables go first in every macro step: they write the next row, as a source without feedthrough does;
        # a link goes just before its receiver (after its source, when the packet can arrive in the same step)
        self._step_order = [_TableRunner(name, table, cols, self.history.data, self.history.mask,
                                         self.system.start_time, self.system.base_step)
                            for name, table, cols in self.tables]
        self.manipulators: dict[str, OutputManipulator] = {}
        for r in self.runners:
            self._step_order += [link for link in self.links if link.target == r.name] + [r]
            if r.name in self._manipulated:
                names = self._manipulated[r.name]
                publish_later = r.ratio > 1 and not r.comp.feedthrough_inputs
                m = OutputManipulator(r.name, names, np.array([self._channel_of[(r.name, v, None)] for v in names],
                                                              dtype=np.intp),
                                      self.history.data, self.history.mask, r.ratio,
                                      0 if (publish_later or r.ratio == 1) else 1)
                self.manipulators[r.name] = m
                self._step_order.append(m)

    def _plan_links(self, row0: np.ndarray) -> None:
        sys_ = self.system
        realisations: dict[str, Realisation] = {}
        self.links: list[Link] = []
        for index, parts in sorted(self._link_parts.items()):
            c = parts[0][2]
            ch = c.channel
            if ch.name not in realisations:
                realisations[ch.name] = Realisation(ch)
            source = sys_.components[c.source]
            phase = 1 if source.step_ratio > 1 and source.feedthrough_inputs else 0  # rows it publishes at
            read_offset = max(off for col, off, conn in self.inputs[c.target] if conn in [p[2] for p in parts])
            src_cols = np.array([p[0] for p in parts], dtype=np.intp)
            out_cols = np.array([p[1] for p in parts], dtype=np.intp)
            label = sys_.scenario.spec.connections[index]
            link = Link(f"{label.source} -> {label.to}", ch, realisations[ch.name], self.history.data,
                        self.history.mask, src_cols, out_cols, read_offset, source.step_ratio, phase,
                        sys_.start_time, sys_.base_step, row0[out_cols])
            link.target, link.index = c.target, index
            link.target_ratio = sys_.components[c.target].step_ratio
            self.links.append(link)
        self.link_of = {link.index: link for link in self.links}

    # ------------------------------------------------------------------ run
    def run(self) -> Outcome:
        out = self.outcome
        wall0 = time.perf_counter()
        try:
            self.start()
            self.advance_to(self.system.n_steps)
            out.status = "completed"
        except FmuCallError as exc:
            inst = self.instances.get(exc.instance)
            if exc.function in ("fmi2DoStep", "fmi3DoStep") and exc.status == 2 and inst is not None \
                    and inst.terminated():
                # fmi2Discard with fmi2Terminated, or fmi3DoStep's terminateSimulation: the FMU asks to end the
                # simulation, a normal end (FMI 2.0 4.2.3, FMI 3.0 4.2.1)
                flag = "terminateSimulation" if exc.function == "fmi3DoStep" else "fmi2Terminated"
                out.status, out.component = "terminated", exc.instance
                out.reason = f"{exc.instance} asked to end the simulation ({flag}) in the step from " \
                             f"t = {self.time(self.k):.6g} s"
            else:
                out.status, out.reason, out.component = "failed", str(exc), exc.instance
            out.fmu_log = list(exc.log)
            out.time = self.time(self.k)
        except StopRun as exc:
            out.status, out.reason, out.component = exc.status, exc.reason, exc.component
            out.time = exc.time if exc.time is not None else self.time(self.k)
        except KeyboardInterrupt:
            out.status, out.reason = "interrupted", "interrupted by the user (Ctrl-C)"
            out.time = self.time(self.k)
        except OSError as exc:  # the recording's file: a full disk, a removed folder
            out.status, out.reason = "failed", f"writing the results failed: {exc.strerror or exc}" + (
                f" ({exc.filename})" if getattr(exc, "filename", None) else "")
            out.time = self.time(self.k)
        finally:
            out.steps = self.k
            out.wall_time = time.perf_counter() - wall0
            if out.time is None:
                out.time = self.time(self.k if out.status != "completed" else self.system.n_steps)
            for obs in self.observers:
                try:
                    obs.finish(self, out)
                except Exception:  # an observer failing at the end must not hide the run's own outcome
                    pass
            for inst in self.instances.values():
                inst.close()
            if self.recorder is not None:
                try:
                    self._fill_deferred(finished=True)
                except Exception:  # a link that cannot step any more: the row keeps its held value
                    pass
                try:
                    self.recorder.close()
                except OSError as exc:
                    if out.status == "completed":
                        out.status = "failed"
                    out.reason = (out.reason + "; " if out.reason else "") + \
                        f"writing the results failed: {exc.strerror or exc}"
        return out

    def request_stop(self, status: str, reason: str) -> None:
        """End the run at the next block boundary (at most ``chunk`` steps on) with this status: what a signal
        handler calls. It does not raise, so it is safe to call while an FMU is executing Python code."""
        if self._stop_request is None:
            self._stop_request = (status, reason)

    def start(self) -> None:
        """Instantiate and initialize every FMU, record the initial state and show it to the observers."""
        self._instantiate()
        self._initialize()
        rec = self.recorder
        if rec is not None:
            rec.count = rec.flushed = rec.checked = 0
            if rec.sink is not None:  # a block of steps must fit the recorder's buffer, with room to spare
                self.chunk = max(1, min(self.chunk, (len(rec.data) // 2) * rec.every))
            self.record_now(0)
        for obs in self.observers:
            obs.start(self)
        self._notify(0)

    def advance_to(self, n: int) -> None:
        """Step from the current macro step to n, stopping where an observer asks (and at least every
        ``chunk`` steps, so that the recording can be copied out of the history before it is overwritten)."""
        k = self.k
        rec = self.recorder
        while k < n:
            if self._stop_request is not None:
                raise StopRun(*self._stop_request, time=self.time(k))
            stop = min([n, k + self.chunk] + [s for s in (o.next_step(k) for o in self.observers) if s is not None])
            stop = max(stop, k + 1)
            self._advance(k, stop)
            k = self.k
            self._notify(k)
            if rec is not None:
                rec.tick()
        if self._stop_request is not None and k < self.system.n_steps:
            raise StopRun(*self._stop_request, time=self.time(k))

    def time(self, k: int) -> float:
        return self.system.start_time + k * self.system.base_step

    def _notify(self, k: int) -> None:
        for obs in self.observers:
            obs.observe(self, k)

    def _advance(self, k0: int, k1: int) -> None:
        """Macro steps k0 .. k1-1 (k1 - k0 <= chunk)."""
        if self.stepping == "block":
            self._advance_block(k0, k1)
        else:
            self._advance_per_step(k0, k1)

    def _advance_block(self, k0: int, k1: int) -> None:
        """_advance_per_step in C: _fmi_step.advance runs the block with the plan made by _plan_blocks."""
        if self._block is None:
            self._block = self._plan_blocks()
        plan, address, advance = self._block[:3]
        rec = self.recorder
        if rec is not None:  # the loop writes the recording rows of this block straight into the buffer
            rec.reserve((k1 - k0) // rec.every + 1)
            data = rec.data
            if data is not self._block[3]:  # a new buffer (the recorder grew it): check it and point there
                if data.dtype != np.float64 or not data.flags.c_contiguous or not data.flags.writeable:
                    raise RuntimeError("the block stepper records into a writeable C-contiguous float64 buffer")
                plan.rec_data, plan.rec_cols = data.ctypes.data, data.shape[1]
                self._block[3] = data
            plan.rec_row, plan.rec_total = rec.count, rec.flushed + rec.count
        try:
            code = advance(address, k0, k1)
            if code:
                failed = plan.failed
                unit = self._step_order[failed] if failed >= 0 else self._rec_only[-1 - failed][0]
                unit.inst.fail(code)
        except BaseException:
            self.k = plan.k  # the failing macro step: its start time is when the run ended
            self._record_rows(k0, plan.k, written=True)  # the rows of the steps that completed
            raise
        self._record_rows(k0, k1, written=True)
        self.k = k1

    def _plan_blocks(self) -> list:
        """The BlockPlan of the step order: StepState runners are stepped in C, the others called back."""
        data, mask = self.history.data, self.history.mask
        pending = self._pending
        keep: list = []
        units = (BlockUnit * max(len(self._step_order), 1))()
        for unit, r in zip(units, self._step_order):
            unit.runner = r
            unit.ratio = r.ratio
            unit.kernel = r.state if r.call is _fmu._fmi_step.step else None
            unit.pub_due = -1
            if r.publish_later:
                cols = np.ascontiguousarray(r.out_cols, dtype=np.int64)
                held = np.zeros(r.out_port.n)
                keep += [cols, held]
                unit.n_pub, unit.pub_from = r.out_port.n, r.out_port.values.ctypes.data
                unit.pub_cols, unit.pub_values = cols.ctypes.data, held.ctypes.data

        def apply_pending(k: int) -> None:
            row_next = (k + 1) & mask
            for cols, values in pending.pop(k + 1, ()):
                data[row_next, cols] = values

        reads = (BlockRead * max(len(self._rec_only), 1))()
        for read, (r, positions) in zip(reads, self._rec_only):
            port, inst = r.record_port, r.inst
            if getattr(inst, "NATIVE_CALLS", True):
                where = np.ascontiguousarray(positions, dtype=np.int64)
                keep.append(where)
                read.get_real, read.component = ctypes.cast(inst._get_real, ctypes.c_void_p), inst._component
                read.vrs, read.n = ctypes.cast(port.vr_array, ctypes.c_void_p), port.n
                read.values, read.positions = ctypes.cast(port.buffer, ctypes.c_void_p), where.ctypes.data
            else:
                def python_read(row: int, inst=inst, port=port, positions=positions) -> None:
                    self.recorder.data[row][positions] = inst.read(port)
                read.python_read = python_read
        rec = self.recorder
        rec_channels = np.ascontiguousarray(self._rec_cols, dtype=np.int64)
        rec_positions = np.ascontiguousarray(self._rec_pos, dtype=np.int64)
        keep += [rec_channels, rec_positions]
        plan = BlockPlan(ring=data.ctypes.data, ring_cols=data.shape[1], ring_mask=mask,
                         t0=self.system.start_time, h=self.system.base_step, carry=int(bool(self._carry)),
                         n_units=len(self._step_order), units=ctypes.addressof(units), pending=pending,
                         apply_pending=apply_pending, rec_data=None, rec_every=rec.every if rec is not None else 1,
                         n_rec_channels=len(rec_channels), rec_channels=rec_channels.ctypes.data,
                         rec_positions=rec_positions.ctypes.data,
                         n_reads=len(self._rec_only) if rec is not None else 0, reads=ctypes.addressof(reads),
                         k=0, failed=0)
        return [plan, ctypes.addressof(plan), _fmu._fmi_step.advance, None, units, reads, keep]

    def _advance_per_step(self, k0: int, k1: int) -> None:
        """Macro steps k0 .. k1-1 (k1 - k0 <= chunk), one Python iteration per macro step: the reference of the
        block stepper, and what runs without the compiled kernel. The hot loop of the whole tool: every lookup is local, reads
        and writes go straight between FMU and history where the columns allow it, and the recorded channels
        are copied out of the history in one block at the end."""
        data = self.history.data
        mask = self.history.mask
        runners = self._step_order
        t0 = self.system.start_time
        h = self.system.base_step
        pending = self._pending
        carry = self._carry
        rec = self.recorder
        if rec is not None:  # room for every row of this block, before the loop writes into it
            rec.reserve((k1 - k0) // rec.every + 1)
        reads = self._rec_only if rec is not None else ()  # recorded variables that are read from an FMU
        if reads:
            rec_every, rec_data, rec_row = rec.every, rec.data, rec.count
            rec_next = (k0 // rec_every + 1) * rec_every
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
                    if code := r.call(r.state, k, t):  # reads its inputs from the history, writes row k + 1
                        r.inst.fail(code)
                    if r.publish_later:
                        pending.setdefault(k + r.ratio, []).append((r.out_cols, r.out_port.values.copy()))
                if reads and k + 1 == rec_next:
                    row = rec_data[rec_row]
                    for r, positions in reads:
                        row[positions] = r.inst.read(r.record_port)
                    rec_row += 1
                    rec_next += rec_every
        except BaseException:
            self.k = k  # the failing macro step: its start time is when the run ended
            self._record_rows(k0, k)  # the rows of the steps that completed
            raise
        self._record_rows(k0, k1)
        self.k = k1

    def _record_rows(self, k_from: int, k_to: int, written: bool = False) -> None:
        """Copy the recorded channels of the steps after k_from up to k_to (still in the ring) to the recording,
        or with ``written`` only the recorded inputs (the block stepper wrote the rest of those rows)."""
        rec = self.recorder
        if rec is None:
            return
        if k_to > k_from:  # the step of the deferred row has run
            self._fill_deferred()
        every = rec.every
        first = (k_from // every + 1) * every
        if first > k_to:
            return
        m = (k_to - first) // every + 1
        rec.reserve(m)
        block = rec.data[rec.count: rec.count + m]
        # row i of the whole recording is at t0 + (i every) h, with i an integer: no accumulated rounding
        row0 = rec.total
        if not written:
            block[:, 0] = self.system.start_time + (np.arange(row0, row0 + m) * every) * self.system.base_step
        data, size = self.history.data, self.history.size
        a = first & self.history.mask
        if written or not len(self._rec_cols):
            pass  # the block stepper copied them, or everything recorded is read from the FMUs, in the loop
        elif self._rec_slices is not None and a + (m - 1) * every < size:  # the rows do not wrap: a strided slice
            block[:, self._rec_slices[0]] = data[a: a + (m - 1) * every + 1: every, self._rec_slices[1]]
        else:
            rows = np.arange(first, k_to + 1, every) & self.history.mask
            block[:, self._rec_pos] = data[rows[:, None], self._rec_cols]
        if self._applied is not None:
            block[:, self._applied[0]] = self._applied_values(np.arange(first, k_to + 1, every), k_to - 1)
        rec.count += m
        rec.publish()

    def _plan_recording(self) -> None:
        rec_cols, rec_pos = [], []
        only: dict[str, list[int]] = {}
        for i, (comp, var, ch, pos) in enumerate(self.record_sources):
            if pos == -2:
                continue  # an applied input (self.record_applied)
            if ch is not None:
                rec_cols.append(ch)
                rec_pos.append(1 + i)
            else:
                only.setdefault(comp, []).append(1 + i)
        self._rec_cols = np.array(rec_cols, dtype=np.intp)
        self._rec_pos = np.array(rec_pos, dtype=np.intp)
        self._rec_only = [(self._runner_of[c], np.array(p, dtype=np.intp)) for c, p in only.items()]
        applied = self.record_applied
        self._applied = tuple(np.array([a[i] for a in applied], dtype=np.intp) for i in range(4)) if applied else None
        self._linked = np.array([a[4] for a in applied], dtype=bool) if any(a[4] for a in applied) else None
        self._deferred: tuple[int, int] | None = None  # (recording row, macro step) whose link columns wait
        self._rec_slices = None
        if rec_cols and rec_cols == list(range(rec_cols[0], rec_cols[0] + len(rec_cols))) and \
                rec_pos == list(range(rec_pos[0], rec_pos[0] + len(rec_pos))):
            self._rec_slices = (slice(rec_pos[0], rec_pos[-1] + 1), slice(rec_cols[0], rec_cols[-1] + 1))

    def record_now(self, k: int) -> None:
        """Record step k outside the loop (the initial state)."""
        rec = self.recorder
        rec.reserve(1)
        row = rec.data[rec.count]
        row[0] = self.system.start_time + (rec.total * rec.every) * self.system.base_step
        row[self._rec_pos] = self.history.row(k)[self._rec_cols]
        if self._applied is not None:
            row[self._applied[0]] = self._applied_values(np.array([k]), k - 1)[0]
        for r, positions in self._rec_only:
            row[positions] = r.inst.read(r.record_port)
        rec.count += 1
        rec.publish()

    def _applied_values(self, steps: np.ndarray, links_done: int) -> np.ndarray:
        """The applied inputs at macro steps ``steps``: what each receiver's step kernel set before the doStep of
        its step containing t_k (a slow receiver holds its inputs over its step). A link column beyond
        ``links_done`` (the last row the links have computed) holds the previous row's value until
        _fill_deferred puts the right one there."""
        _, cols, offsets, ratios = self._applied
        rows = (steps[:, None] // ratios) * ratios + offsets
        if self._linked is not None:
            late = self._linked & (rows > links_done)
            if late.any():
                rows = np.where(late, np.maximum(links_done, 0), rows)
                self._deferred = (self.recorder.total + len(steps) - 1, int(steps[-1]))
                self.recorder.hold = 1
        return self.history.data[rows & self.history.mask, cols]

    def _fill_deferred(self, finished: bool = False) -> None:
        """Put the link columns of the deferred recording row in, once its links have computed that row (at the
        end of the run, by stepping them once more: no event can come after it; their statistics are kept)."""
        if self._deferred is None:
            return
        total, k = self._deferred
        rec = self.recorder
        i = total - rec.flushed
        self._deferred, rec.hold = None, 0
        if not 0 <= i < rec.count:
            return
        if finished:
            for link in self.links:
                if link.m_done < k + link.read_offset:
                    stats = replace(link.stats)
                    link.call(link, k, self.time(k))
                    link.stats = stats
        pos, cols, offsets, ratios = self._applied
        linked = self._linked
        rows = ((k // ratios) * ratios + offsets)[linked]
        rec.data[i, pos[linked]] = self.history.data[rows & self.history.mask, cols[linked]]

    def channel_row(self, k: int) -> np.ndarray:
        return self.history.row(k)

    def channel_of(self, comp: str, var: str) -> int | None:
        """The history column of an output the system reads (connected, published or manipulated), or None."""
        return self._channel_of.get((comp, var, None))

    def channel_label(self, ch: int) -> str:
        comp, var, _ = self.channels[ch]
        return f"{comp}.{var}"


class _DiscretePort:
    """The Integer (or Boolean) inputs or outputs of one component that share a type, with their history columns."""

    def __init__(self, items: list, variables: list):
        self.items = items
        self.kind = "Boolean" if variables[0].type == "Boolean" else "Integer"
        self.port = TypedPort([v.vr for v in variables], self.kind)
        if items and isinstance(items[0], tuple):  # inputs: (channel, row offset, connection)
            self.cols = np.array([ch for ch, _, _ in items], dtype=np.intp)
            self.offsets = np.array([off for _, off, _ in items], dtype=np.intp)
        else:
            self.cols = np.array(items, dtype=np.intp)
            self.offsets = None
        self.last: np.ndarray | None = None  # the values last set (None: never)

    def initialize(self, inst: FmuInstance, values: list) -> None:
        known = np.array([v is not None for v in values], dtype=bool)
        if known.any():
            self.port.values[known] = [_as_int(v, self.kind) for v in values if v is not None]
            status = inst.write_typed_status(self.port, None if known.all() else np.flatnonzero(known))
            if status > 1:
                inst.fail(((4 if self.kind == "Integer" else 5) << 4) | status)
        # never-set inputs hold a value no FMU can have been given, so the first step sets them
        self.last = np.where(known, self.port.values, np.iinfo(np.int64).min).astype(np.int64)


def _as_int(value, kind: str) -> int:
    return int(value != 0) if kind == "Boolean" else int(value)


def _discrete_ports(items: list, var_of) -> list[_DiscretePort]:
    by_kind: dict[str, list] = {}
    for item in items:
        by_kind.setdefault("Boolean" if var_of(item).type == "Boolean" else "Integer", []).append(item)
    return [_DiscretePort(group, [var_of(i) for i in group]) for group in by_kind.values()]


class _DiscreteStep:
    """A component step with Integer/Boolean ports: they are set and got with their own FMI calls, around the
    Real step kernel (which knows only fmi2Real). The history holds their values as doubles, exactly."""

    __slots__ = ("inst", "call", "state", "ins", "outs", "ring", "mask", "pending", "ratio", "progress", "ident")

    def __init__(self, r, ring: np.ndarray, mask: int, pending: dict | None, progress, ident: int):
        self.inst, self.call, self.state = r.inst, r.call, r.state
        self.ins, self.outs, self.ring, self.mask = r.discrete_in, r.discrete_out, ring, mask
        self.pending, self.ratio, self.progress, self.ident = pending, r.ratio, progress, ident


def _discrete_step(s: _DiscreteStep, k: int, t: float) -> int:
    if s.progress is not None:
        s.progress[0], s.progress[1] = k, s.ident
    for port in s.ins:
        values = s.ring[(k + port.offsets) & s.mask, port.cols]
        if port.kind == "Boolean":
            values = values != 0.0
        values = values.astype(np.int64)
        changed = values != port.last
        if changed.any():
            port.port.values[:] = values
            status = s.inst.write_typed_status(port.port, None if changed.all() else np.flatnonzero(changed))
            if status > 1:
                return ((4 if port.kind == "Integer" else 5) << 4) | status
            port.last[:] = values
    code = s.call(s.state, k, t)
    if code:
        return code
    for port in s.outs:
        status = s.inst._typed["get", port.kind](s.inst._component, port.port.vr_array, port.port.n, port.port.buffer)
        if status > 1:
            return ((6 if port.kind == "Integer" else 7) << 4) | status
        if s.pending is not None:  # a slow state component: published when its step ends
            s.pending.setdefault(k + s.ratio, []).append((port.cols, port.port.values.astype(np.float64)))
        else:
            s.ring[(k + 1) & s.mask, port.cols] = port.port.values
    return 0


@dataclass
class _TableFeed:
    """What the master needs of a connection, for an input fed from an input table."""

    source: str
    target_var: Any
    delay_steps: int = 0
    initial: float | None = None
    feedthrough: bool = False
    channel: None = None


class _TableRunner:
    """Steps an input table: writes its values at t_(k+1) into the next row of the history."""

    __slots__ = ("name", "ratio", "publish_later", "inst", "call", "state", "table", "cols", "ring", "mask", "t0",
                 "h")

    def __init__(self, name, table, cols, ring, mask, t0, h):
        self.name, self.table, self.cols, self.ring, self.mask, self.t0, self.h = name, table, cols, ring, mask, t0, h
        self.ratio, self.publish_later, self.inst = 1, False, None
        self.call, self.state = _table_step, self


def _table_step(s: _TableRunner, k: int, t: float) -> int:
    s.ring[(k + 1) & s.mask, s.cols] = s.table.at(s.t0 + (k + 1) * s.h)
    return 0
