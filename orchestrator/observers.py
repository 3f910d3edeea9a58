"""Who watches a run: the recorder, the divergence guard and the progress bar.

An observer tells the master the next macro step it wants to see (``next_step``), so the hot loop runs
uninterrupted between observations; ``observe`` is then called with the master positioned at that step.
"""
from __future__ import annotations

import math
import sys
from typing import TYPE_CHECKING

import numpy as np

from .master import Outcome, StopRun

if TYPE_CHECKING:
    from .master import Master


def _next_multiple(k: int, every: int) -> int:
    return (k // every + 1) * every


class Recorder:
    """Records System.record at every ``record_every`` base steps into a preallocated array."""

    def __init__(self, every: int, n_steps: int, labels: list[str]):
        self.every = every
        self.labels = labels
        self.data = np.full((n_steps // every + 1, 1 + len(labels)), np.nan)
        self.count = 0

    def start(self, master: "Master") -> None:
        self.count = 0

    def next_step(self, k: int) -> int | None:
        return _next_multiple(k, self.every)

    def observe(self, master: "Master", k: int) -> None:
        if k % self.every:
            return
        row = self.data[self.count]
        row[0] = master.time(k)
        master.record_frame(k, row[1:])
        self.count += 1

    def finish(self, master: "Master", outcome: Outcome) -> None:
        pass

    @property
    def rows(self) -> np.ndarray:
        return self.data[: self.count]


class DivergenceGuard:
    """Ends the run when a connected or recorded value is NaN/inf (failed) or beyond a limit (diverged).

    Checked every ``every`` base steps (the recording interval, at most 10 steps) on all channels and the
    latest recorded frame, so a blow-up is caught before it poisons the FMUs downstream for long.
    """

    def __init__(self, every: int, limit: float | None, recorder: Recorder | None):
        self.every = max(1, min(every, 10))
        self.limit = limit
        self.recorder = recorder

    def start(self, master: "Master") -> None:
        pass

    def next_step(self, k: int) -> int | None:
        return _next_multiple(k, self.every)

    def observe(self, master: "Master", k: int) -> None:
        row = master.channel_row(k)
        values = [(row, None)]
        if self.recorder is not None and self.recorder.count and k % self.recorder.every == 0:
            values.append((self.recorder.data[self.recorder.count - 1, 1:], self.recorder.labels))
        for vec, labels in values:
            if not vec.size:
                continue
            total = float(np.abs(vec).max()) if vec.size else 0.0
            if math.isfinite(total) and (self.limit is None or total <= self.limit):
                continue
            bad = ~np.isfinite(vec)
            if bad.any():
                i = int(np.flatnonzero(bad)[0])
                label = master.channel_label(i) if labels is None else labels[i]
                raise StopRun("failed", f"non-finite value {vec[i]} in {label} at t = {master.time(k):.6g} s",
                              label.split(".")[0])
            i = int(np.argmax(np.abs(vec)))
            label = master.channel_label(i) if labels is None else labels[i]
            raise StopRun("diverged", f"|{label}| = {abs(vec[i]):.6g} exceeds divergence_limit {self.limit:g} at "
                                      f"t = {master.time(k):.6g} s", label.split(".")[0])

    def finish(self, master: "Master", outcome: Outcome) -> None:
        pass


class ProgressBar:
    """tqdm progress on stderr for runs long enough to need one (about 200 updates per run)."""

    def __init__(self, n_steps: int, enabled: bool | None = None):
        self.n_steps = n_steps
        self.every = max(1, n_steps // 200)
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self.bar = None

    def start(self, master: "Master") -> None:
        if self.enabled:
            from tqdm import tqdm
            self.bar = tqdm(total=self.n_steps, unit="step", desc=master.system.scenario.name, file=sys.stderr,
                            mininterval=0.5, leave=False)

    def next_step(self, k: int) -> int | None:
        return _next_multiple(k, self.every) if self.bar is not None else None

    def observe(self, master: "Master", k: int) -> None:
        if self.bar is not None:
            self.bar.n = k
            self.bar.refresh()

    def finish(self, master: "Master", outcome: Outcome) -> None:
        if self.bar is not None:
            self.bar.close()
