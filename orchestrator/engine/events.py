"""The observer that fires a scenario's events (orchestrator/scenario/events.py) at their communication points,
logging each firing to ``events.csv`` as it happens."""
from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np

from orchestrator.engine.master import Master, StopRun
from orchestrator.scenario.events import Event, _first_step_at

EVENTS_FILE = "events.csv"
_OPS = {"<": np.less, "<=": np.less_equal, ">": np.greater, ">=": np.greater_equal}


# ---------------------------------------------------------------------- the observer that fires them
class EventRunner:
    """Fires the events at their communication points (an observer of the master, see master.Observer)."""

    def __init__(self, events: list[Event], log_path: Path | None = None):
        self.events = events
        self.log_path = log_path
        self.fired: list[dict[str, Any]] = []
        self._next = {e.index: e.at_step for e in events}
        self._armed = {e.index: True for e in events}
        self._fired = {e.index: 0 for e in events}  # firings of a repeating timed event so far
        self._readers: dict[int, list] = {}

    def start(self, master: Master) -> None:
        for e in self.events:
            if e.condition is not None:
                self._readers[e.index] = [_reader(master, comp, var) for comp, var in e.condition.signals]
        if self.log_path is not None:
            with open(self.log_path, "w", newline="") as f:
                csv.writer(f).writerow(["time", "step", "event", "description", "actions"])

    def next_step(self, k: int) -> int | None:
        steps = [s for s in self._next.values() if s is not None and s > k]
        if any(e.condition is not None and (self._armed[e.index] or e.repeat) for e in self.events):
            steps.append(k + 1)
        return min(steps) if steps else None

    def observe(self, master: Master, k: int) -> None:
        for e in self.events:
            if e.condition is None:
                if self._next[e.index] != k:
                    continue
                self._next[e.index] = None
                if e.period:
                    self._fired[e.index] += 1
                    sys_ = master.system
                    nxt = _first_step_at(e.at + self._fired[e.index] * e.period, sys_.start_time, sys_.base_step)
                    self._next[e.index] = max(nxt, k + 1) if nxt <= sys_.n_steps else None
            else:
                values = [read(k) for read in self._readers[e.index]]
                value = values[0] - values[1] if len(values) == 2 else values[0]
                holds = bool(_OPS[e.condition.op](value, e.condition.value))
                if not holds:
                    if e.repeat:
                        self._armed[e.index] = True
                    continue
                if not self._armed[e.index]:
                    continue
                self._armed[e.index] = False
            self._fire(master, e, k)

    def _fire(self, master: Master, e: Event, k: int) -> None:
        row = {"time": master.time(k), "step": k, "event": e.index, "description": e.description,
               "actions": "; ".join(a.text for a in e.actions)}
        self.fired.append(row)
        if self.log_path is not None:
            with open(self.log_path, "a", newline="") as f:
                csv.writer(f).writerow([repr(row["time"]), k, e.index, e.description, row["actions"]])
        for action in e.actions:
            action.apply(master, k, self)

    def stop(self, reason: str, t: float) -> None:
        """The ``stop`` action: the run ends here, status ``stopped`` (a normal end)."""
        raise StopRun("stopped", reason, time=t)

    def finish(self, master: Master, outcome) -> None:
        pass


def _reader(master: Master, comp: str, var: str):
    ch = master.channel_of(comp, var)  # the master gives every output a condition reads a channel
    return lambda k: float(master.history.row(k)[ch])
