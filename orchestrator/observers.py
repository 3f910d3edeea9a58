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
    """Holds the recording: System.record every ``every`` base steps, in a preallocated array.

    The master fills it from inside its loop (see Master._advance), so recording every step costs one
    vectorized copy per step, not a Python call per variable.
    """

    def __init__(self, every: int, n_steps: int, labels: list[str]):
        self.every = every
        self.labels = labels
        self.data = np.full((n_steps // every + 1, 1 + len(labels)), np.nan)
        self.count = 0

    @property
    def rows(self) -> np.ndarray:
        return self.data[: self.count]


class DivergenceGuard:
    """Ends the run when a connected or recorded value is NaN/inf (failed) or beyond a limit (diverged).

    Every ``every`` base steps it checks all recorded rows since its last check (so the reported time is exact
    to the recording interval) and the current value of every connection channel.
    """

    def __init__(self, limit: float | None, recorder: Recorder | None, every: int = 50):
        self.every = every
        self.limit = limit
        self.recorder = recorder
        self._checked = 0

    def start(self, master: "Master") -> None:
        self._checked = 0

    def next_step(self, k: int) -> int | None:
        return _next_multiple(k, self.every)

    def observe(self, master: "Master", k: int) -> None:
        rec = self.recorder
        if rec is not None and rec.count > self._checked:
            block = rec.data[self._checked: rec.count, 1:]
            try:
                self._check_block(master, block, rec.data[self._checked: rec.count, 0], rec.labels)
            except StopRun as stop:
                # keep the recording up to and including the first bad row; what follows is its aftermath
                rec.count = self._checked + stop.row + 1
                raise
            self._checked = rec.count
        row = master.channel_row(k)
        self._check_block(master, row[None, :], np.array([master.time(k)]), None)

    def _check_block(self, master, block: np.ndarray, times: np.ndarray, labels) -> None:
        if not block.size:
            return
        peak = float(np.abs(block).max())
        if math.isfinite(peak) and (self.limit is None or peak <= self.limit):
            return
        bad = ~np.isfinite(block)
        if not bad.any():
            bad = np.abs(block) > self.limit
        i, j = np.argwhere(bad)[0]
        label = master.channel_label(j) if labels is None else labels[j]
        value, t = block[i, j], times[i]
        component = label.split(".")[0]
        if not math.isfinite(value):
            stop = StopRun("failed", f"non-finite value {value} in {label} at t = {t:.6g} s", component, t)
        else:
            stop = StopRun("diverged", f"|{label}| = {abs(value):.6g} exceeds divergence_limit {self.limit:g} at "
                                       f"t = {t:.6g} s", component, t)
        stop.row = int(i)
        raise stop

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
            self.bar.update(k - self.bar.n)  # update() honours mininterval; refresh() would redraw each time

    def finish(self, master: "Master", outcome: Outcome) -> None:
        if self.bar is not None:
            self.bar.close()
