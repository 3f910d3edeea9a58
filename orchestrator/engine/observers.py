"""Who watches a run: the recorder, the divergence guard and the progress bar.

An observer tells the master the next macro step it wants to see (``next_step``), so the hot loop runs
uninterrupted between observations; ``observe`` is then called with the master positioned at that step.
"""
from __future__ import annotations

import math
import sys
import time
from typing import TYPE_CHECKING

import numpy as np

from orchestrator.engine.master import Outcome, StopRun

if TYPE_CHECKING:
    from orchestrator.engine.master import Master


def _next_multiple(k: int, every: int) -> int:
    return (k // every + 1) * every


class Recorder:
    """The recording: System.record every ``every`` base steps.

    The master fills ``data[count:]`` from inside its loop (see Master._advance), so recording every step costs
    one vectorized copy per block of steps, not a Python call per variable. Without a sink every row stays in
    ``data`` (campaigns and the Python API read them there). With a sink (a results file) ``data`` is a buffer
    of at most ``block_rows`` rows that is handed to the sink in blocks as the run goes, so memory does not grow
    with the stop time and a run that is killed leaves its rows up to the last block on disk. Only rows the
    divergence guard has checked (``checked``) are handed on, because the guard may still cut the recording at
    the first bad row.
    """

    #: rows per block handed to a sink; also the most a sink waits for (besides FLUSH_SECONDS)
    BLOCK_ROWS = 4096
    FLUSH_SECONDS = 1.0

    def __init__(self, every: int, n_steps: int, labels: list[str], sink=None, block_rows: int | None = None,
                 buffer: np.ndarray | None = None, published: np.ndarray | None = None):
        """``buffer``: the array to use as ``data`` with a sink (shared memory, see isolation.shared_rows);
        ``published``: two int64 values kept equal to (count, flushed) after every block, for a watcher."""
        self.every = every
        self.labels = labels
        self.sink = sink
        if buffer is not None and sink is not None:
            self.data = buffer
        else:
            total = n_steps // every + 1
            rows = total if sink is None else min(total, block_rows or self.BLOCK_ROWS)
            self.data = np.full((max(rows, 1), 1 + len(labels)), np.nan)
        self.count = 0  # rows in data
        self.flushed = 0  # rows handed to the sink before data[0]
        self.checked = 0  # rows of data the divergence guard has passed (all of them when nobody guards)
        self.guarded = False
        #: rows at the end kept back from the sink: the master still fills a column of them in (Master._deferred)
        self.hold = 0
        self.published = published
        self._last_flush = time.monotonic()

    @staticmethod
    def buffer_shape(n_steps: int, every: int, labels: list[str], block_rows: int | None = None) -> tuple[int, int]:
        """The shape of ``data`` with a sink (to make a shared buffer for it)."""
        return max(1, min(n_steps // every + 1, block_rows or Recorder.BLOCK_ROWS)), 1 + len(labels)

    def publish(self) -> None:
        if self.published is not None:
            self.published[0], self.published[1] = self.count, self.flushed

    @property
    def rows(self) -> np.ndarray:
        """The rows still held (all of them without a sink)."""
        return self.data[: self.count]

    @property
    def total(self) -> int:
        """Rows recorded so far, handed on or held."""
        return self.flushed + self.count

    def reserve(self, m: int) -> None:
        """Room for m more rows: hand checked rows to the sink, or grow the buffer when that is not enough."""
        if self.count + m <= len(self.data):
            return
        if self.sink is not None:
            self.flush()
            if self.count + m > len(self.data):
                # unchecked rows fill the buffer (nothing guards every 50 steps): hand them on too
                self.flush(everything=True)
        if self.count + m > len(self.data):
            if self.sink is not None:
                raise ValueError(f"a block of {m} rows does not fit the recorder's buffer of {len(self.data)}")
            grown = np.full((max(2 * len(self.data), self.count + m), self.data.shape[1]), np.nan)
            grown[: self.count] = self.data[: self.count]
            self.data = grown

    def tick(self) -> None:
        """Called between blocks of steps: hand rows on at least every FLUSH_SECONDS of wall time."""
        if self.sink is not None and self.count and time.monotonic() - self._last_flush >= self.FLUSH_SECONDS:
            self.flush()

    def flush(self, everything: bool = False) -> None:
        n = self.count if (everything or not self.guarded) else min(self.checked, self.count)
        n = min(n, self.count - self.hold)
        self._last_flush = time.monotonic()
        if self.sink is None or n <= 0:
            return
        self.sink.write(self.data[:n])
        rest = self.count - n
        self.data[:rest] = self.data[n: self.count]
        self.count = rest
        self.checked = max(0, self.checked - n)
        self.flushed += n
        self.publish()

    def close(self) -> None:
        """Hand on what is left (the run is over: whatever the guard cut off is already gone) and close the sink."""
        if self.sink is not None:
            try:
                self.flush(everything=True)
            finally:
                self.sink.close()


class DivergenceGuard:
    """Ends the run when a connected or recorded value is NaN/inf (failed) or beyond a limit (diverged).

    Every ``every`` base steps it checks all recorded rows since its last check (so the reported time is exact
    to the recording interval) and the current value of every connection channel.
    """

    def __init__(self, limit: float | None, recorder: Recorder | None, every: int = 50):
        self.every = every
        self.limit = limit
        self.recorder = recorder

    def start(self, master: "Master") -> None:
        if self.recorder is not None:
            self.recorder.guarded = True
            self.recorder.checked = 0

    def next_step(self, k: int) -> int | None:
        return _next_multiple(k, self.every)

    def observe(self, master: "Master", k: int) -> None:
        rec = self.recorder
        if rec is not None and rec.count > rec.checked:
            first = rec.checked
            block = rec.data[first: rec.count, 1:]
            try:
                self._check_block(master, block, rec.data[first: rec.count, 0], rec.labels)
            except StopRun as stop:
                # keep the recording up to and including the first bad row; what follows is its aftermath
                rec.count = first + stop.row + 1
                rec.checked = rec.count
                raise
            rec.checked = rec.count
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


class FlightVerdict:
    """The verdict on a quadrotor flight (System.vehicle): the final tracking error |p - p_d|, the largest distance
    from the reference, the largest tilt acos(cos(roll) cos(pitch)) and the lowest height -p[3], over every base
    step as the rest of the system saw it; the run ends as diverged at the first step beyond the scenario's
    ``divergence`` criteria. It looks at the rows since its last look, every ``every`` steps (fewer than the
    history holds)."""

    def __init__(self, system, every: int = 50):
        self.every = every
        self.criteria = system.scenario.spec.divergence
        self.plant, self.reference = system.vehicle
        self.done = -1  # the last macro step looked at
        self.final = self.max_distance = self.max_tilt = self.min_height = None
        self.max_distance_at = self.max_tilt_at = self.min_height_at = self.final_at = None

    def start(self, master: "Master") -> None:
        from orchestrator.scenario.system import VEHICLE_OUTPUTS
        names = [(self.plant, v) for v in VEHICLE_OUTPUTS["plant"]] + \
                [(self.reference, v) for v in VEHICLE_OUTPUTS["reference"]]
        self.cols = np.array([master.channel_of(c, v) for c, v in names], dtype=np.intp)
        self._look(master, master.k)

    def next_step(self, k: int) -> int | None:
        return _next_multiple(k, self.every)

    def observe(self, master: "Master", k: int) -> None:
        self._look(master, k)

    def _look(self, master: "Master", k: int) -> None:
        if k <= self.done:
            return
        steps = np.arange(self.done + 1, k + 1)
        self.done = k
        v = master.history.data[(steps & master.history.mask)[:, None], self.cols]
        distance = np.sqrt(((v[:, :3] - v[:, 5:8]) ** 2).sum(axis=1))
        tilt = np.degrees(np.arccos(np.clip(np.cos(v[:, 3]) * np.cos(v[:, 4]), -1.0, 1.0)))
        height = -v[:, 2]
        times = master.system.start_time + steps * master.system.base_step
        self.final, self.final_at = float(distance[-1]), float(times[-1])
        for name, values, best in (("distance", distance, np.nanargmax), ("tilt", tilt, np.nanargmax),
                                   ("height", height, np.nanargmin)):
            if np.isnan(values).all():  # a NaN is the divergence guard's to report
                continue
            i = int(best(values))
            attr = ("max_" if name != "height" else "min_") + name
            old = getattr(self, attr)
            if old is None or (values[i] > old if name != "height" else values[i] < old):
                setattr(self, attr, float(values[i]))
                setattr(self, attr + "_at", float(times[i]))
        c = self.criteria
        if c is None:
            return
        beyond = np.zeros(len(steps), dtype=bool)
        if c.distance is not None:
            beyond |= distance > c.distance
        if c.tilt is not None:
            beyond |= tilt > c.tilt
        if c.ground is not None:
            beyond |= height < c.ground
        if beyond.any():
            i = int(np.argmax(beyond))
            why = [f"{distance[i]:.4g} m from the reference (divergence.distance {c.distance:g} m)"
                   if c.distance is not None and distance[i] > c.distance else None,
                   f"tilted {tilt[i]:.4g} deg (divergence.tilt {c.tilt:g} deg)"
                   if c.tilt is not None and tilt[i] > c.tilt else None,
                   f"at height {height[i]:.4g} m, below the ground (divergence.ground {c.ground:g} m)"
                   if c.ground is not None and height[i] < c.ground else None]
            raise StopRun("diverged", f"the vehicle {self.plant} is " + " and ".join(w for w in why if w) +
                          f" at t = {times[i]:.6g} s", self.plant, float(times[i]))

    def finish(self, master: "Master", outcome: Outcome) -> None:
        """The steps since the last look, at the end of the run, without stopping it again."""
        criteria, self.criteria = self.criteria, None
        try:
            self._look(master, master.k)
        finally:
            self.criteria = criteria

    def report(self) -> dict:
        c = self.criteria
        return {"final_tracking_error_m": self.final, "final_time_s": self.final_at,
                "max_distance_m": self.max_distance, "max_distance_at_s": self.max_distance_at,
                "max_tilt_deg": self.max_tilt, "max_tilt_at_s": self.max_tilt_at,
                "min_height_m": self.min_height, "min_height_at_s": self.min_height_at,
                "criteria": None if c is None else c.model_dump(exclude_none=True)}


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


class RealTimePacer:
    """Paces the communication points to the wall clock: step k is started no earlier than (k h) / factor after
    the first one (factor 1 = real time, 2 = twice as fast). Each deadline is absolute, from one monotonic clock
    reading at the start, so sleeping late never adds up into drift; the master is asked to stop at every base
    step, which costs a few microseconds per step, nothing next to a real-time step.

    Lateness (how long after its deadline a step started) is kept in a histogram of log-spaced bins, so memory
    does not grow with the run; ``report()`` gives the overruns (steps more than one paced step late), the
    maximum, mean and 99th percentile. The first time the run falls more than 10 paced steps behind, it says so
    on stderr: the machine cannot keep up.
    """

    #: bin edges of the lateness histogram [s]: 0, then 1 us .. 100 s, 20 bins per decade
    EDGES = np.concatenate([[0.0], np.logspace(-6, 2, 161)])

    def __init__(self, factor: float, base_step: float, stream=None):
        if not (factor > 0 and math.isfinite(factor)):
            raise ValueError(f"real-time factor must be a positive number, got {factor!r}")
        self.factor = factor
        self.period = base_step / factor  # wall seconds per base step
        self.stream = stream if stream is not None else sys.stderr
        self.counts = np.zeros(len(self.EDGES), dtype=np.int64)
        self.steps = self.overruns = 0
        self.max = self.total = 0.0
        self.warned = False
        self.t0 = None
        self.paced_wall = 0.0

    def start(self, master: "Master") -> None:
        self.t0 = time.monotonic()
        self.k0 = master.k

    def next_step(self, k: int) -> int | None:
        return k + 1

    def observe(self, master: "Master", k: int) -> None:
        deadline = self.t0 + (k - self.k0) * self.period
        now = time.monotonic()
        if now < deadline:
            time.sleep(deadline - now)
            now = time.monotonic()
        late = max(0.0, now - deadline)
        self.counts[np.searchsorted(self.EDGES, late, side="right") - 1] += 1
        self.steps += 1
        self.total += late
        if late > self.max:
            self.max = late
        if late > self.period:
            self.overruns += 1
            if not self.warned and late > 10 * self.period:
                self.warned = True
                print(f"warning: --realtime {self.factor:g}: the simulation is {late:.3g} s behind the wall clock at "
                      f"t = {master.time(k):.6g} s; this machine cannot keep up", file=self.stream)
        self.paced_wall = now - self.t0

    def report(self) -> dict:
        p99 = None
        if self.steps:
            rank = int(math.ceil(0.99 * self.steps))
            index = int(np.searchsorted(np.cumsum(self.counts), rank))
            p99 = float(self.EDGES[min(index + 1, len(self.EDGES) - 1)])  # the bin's upper edge
        return {"factor": self.factor, "paced_wall_time_s": self.paced_wall, "steps": self.steps,
                "overruns": self.overruns, "overrun_threshold_s": self.period, "max_lateness_s": self.max,
                "mean_lateness_s": self.total / self.steps if self.steps else None, "p99_lateness_s": p99}

    def finish(self, master: "Master", outcome: Outcome) -> None:
        if self.steps and self.overruns > 0.01 * self.steps:
            print(f"warning: --realtime {self.factor:g}: {self.overruns} of {self.steps} steps started more than one "
                  f"step late (max {self.max:.3g} s): this machine could not keep up", file=self.stream)
