"""Who watches a run: the recorder, the divergence guard and the progress bar.

An observer tells the master the next macro step it wants to see (``next_step``), so the hot loop runs
uninterrupted between observations; ``observe`` is then called with the master positioned at that step.
"""
from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass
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


@dataclass(frozen=True)
class RealTimeSettings:
    """``--realtime [FACTOR]`` with its strict options (RealTimePacer says what they do)."""

    factor: float = 1.0
    #: the largest fraction of the paced steps that may start more than one paced step late; beyond it the run fails
    overrun_budget: float | None = None
    #: wall seconds the pacer may be behind at most; a larger backlog is dropped
    max_catch_up: float | None = None


class RealTimePacer:
    """Paces the communication points to the wall clock: communication point k is passed no earlier than
    (k - k1) h / factor after k1, the end of the run's first step (factor 1 = real time, 2 = twice as fast). The
    clock starts there, not before the first step: that step does the FMUs' first-call work (a bridge waits for
    its peer in it) and would otherwise start the run late and make it race to catch up; set-up and the first step
    are not in the paced wall time. Each deadline is absolute, from that one clock reading, so sleeping late never
    adds up into drift; the master is asked to stop at every base step, which costs a few microseconds per step,
    nothing next to a real-time step.

    Lateness (how long after its deadline a communication point was passed) is measured at each of the
    ``paced_steps`` points after k1 and kept in a histogram of log-spaced bins, so memory does not grow with the
    run; ``report()`` gives the overruns (points more than one paced step late), the maximum, the mean and the 99th
    percentile (the upper edge of its bin, at most the maximum: an upper bound within 12 % of the exact value, or
    the maximum itself). The first time the run falls more than 10 paced steps behind, it says so on stderr.

    Strict options: with ``overrun_budget`` the run fails (status failed, rows kept) once more than that fraction
    of its paced steps have overrun: as soon as the count exceeds the fraction of the steps to stop_time, or at the
    end of a run that ended early. With ``max_catch_up`` the pacer is never more than that many wall seconds
    behind: after a stall it drops the backlog beyond it and restarts its clock there (the steps after a stall
    then run flat out for at most max_catch_up), counting the restarts and the time dropped (``dropped_s``: how
    much further behind the wall clock the simulation ends than the pacing alone would put it). ``clock`` and
    ``sleep`` stand in for time.monotonic and time.sleep (tests).
    """

    #: bin edges of the lateness histogram [s]: 0, then 1 us .. 100 s, 20 bins per decade
    EDGES = np.concatenate([[0.0], np.logspace(-6, 2, 161)])

    def __init__(self, factor: float, base_step: float, stream=None, *, n_steps: int | None = None,
                 overrun_budget: float | None = None, max_catch_up: float | None = None, clock=None, sleep=None):
        if not (factor > 0 and math.isfinite(factor)):
            raise ValueError(f"real-time factor must be a positive number, got {factor!r}")
        if overrun_budget is not None and not 0.0 <= overrun_budget <= 1.0:
            raise ValueError(f"the overrun budget is a fraction of the steps, 0 to 1, got {overrun_budget!r}")
        if max_catch_up is not None and not (max_catch_up >= 0 and math.isfinite(max_catch_up)):
            raise ValueError(f"the largest catch-up is a number of seconds >= 0, got {max_catch_up!r}")
        self.factor = factor
        self.base_step = base_step
        self.period = base_step / factor  # wall seconds per base step
        self.stream = stream if stream is not None else sys.stderr
        self.n_steps = n_steps
        self.overrun_budget = overrun_budget
        self.max_catch_up = max_catch_up
        self.clock = clock or time.monotonic
        self.sleep = sleep or time.sleep
        self.counts = np.zeros(len(self.EDGES), dtype=np.int64)
        self.steps = self.overruns = self.restarts = 0
        self.max = self.total = self.dropped = 0.0
        self.max_at = None
        self.warned = self.failed = False
        self.t0 = self.k0 = self.k1 = self.k_last = None
        self.first_step_wall = self.clock_start = None
        self.paced_wall = 0.0

    @classmethod
    def of(cls, realtime: "float | RealTimeSettings", base_step: float, n_steps: int | None = None,
           stream=None) -> "RealTimePacer":
        """The pacer of ``run(realtime=...)``: a factor, or RealTimeSettings with the strict options."""
        settings = realtime if isinstance(realtime, RealTimeSettings) else RealTimeSettings(realtime)
        return cls(settings.factor, base_step, stream, n_steps=n_steps, overrun_budget=settings.overrun_budget,
                   max_catch_up=settings.max_catch_up)

    def start(self, master: "Master") -> None:
        self.k0 = master.k
        self._started = self.clock()

    def next_step(self, k: int) -> int | None:
        return k + 1

    def observe(self, master: "Master", k: int) -> None:
        if k == self.k0:  # the initial state: no step taken yet
            return
        now = self.clock()
        if self.t0 is None:  # the end of the first step starts the clock
            self.t0, self.k1, self.clock_start = now, k, master.time(k)
            self.first_step_wall = now - self._started
            self.k_last = k
            return
        deadline = self.t0 + (k - self.k1) * self.period
        if now < deadline:
            self.sleep(deadline - now)
            now = self.clock()
        late = max(0.0, now - deadline)
        self.counts[np.searchsorted(self.EDGES, late, side="right") - 1] += 1
        self.steps += 1
        self.total += late
        if late > self.max:
            self.max, self.max_at = late, master.time(k)
        self.k_last = k
        if self.max_catch_up is not None and late > self.max_catch_up:
            drop = late - self.max_catch_up
            self.t0 += drop  # the clock restarts max_catch_up behind: the rest of the backlog is not caught up
            self.dropped += drop
            self.restarts += 1
        self.paced_wall = now - self.t0 + self.dropped
        if late > self.period:
            self.overruns += 1
            if not self.warned and late > 10 * self.period:
                self.warned = True
                print(f"warning: --realtime {self.factor:g}: the simulation is {late:.3g} s behind the wall clock at "
                      f"t = {master.time(k):.6g} s; this machine cannot keep up", file=self.stream)
            if self.overrun_budget is not None and self.n_steps is not None and \
                    self.overruns > self.overrun_budget * self._planned():
                self.failed = True
                raise StopRun("failed", self._over_budget(self._planned()), None, master.time(k))

    def _planned(self) -> int:
        """The paced steps of the whole run: every communication point after the end of the first step."""
        return self.n_steps - self.k1

    def _over_budget(self, paced: int) -> str:
        return (f"--realtime-overrun-budget {self.overrun_budget:g} exceeded: {self.overruns} of the run's {paced} "
                f"paced steps started more than one step ({self.period:.3g} s of wall time at --realtime "
                f"{self.factor:g}) late, more than {self.overrun_budget:g} of them "
                f"({math.floor(self.overrun_budget * paced)}); the worst was {self.max:.3g} s late, at t = "
                f"{self.max_at:.6g} s: this machine could not keep up")

    def p99(self) -> float | None:
        """The 99th percentile of the lateness (nearest rank): its bin's upper edge, at most the maximum."""
        if not self.steps:
            return None
        rank = int(math.ceil(0.99 * self.steps))
        index = int(np.searchsorted(np.cumsum(self.counts), rank))
        upper = self.EDGES[index + 1] if index + 1 < len(self.EDGES) else math.inf
        return float(min(upper, self.max))

    def report(self) -> dict:
        sim = (self.k_last - self.k1) * self.base_step if self.k1 is not None else 0.0
        return {"factor": self.factor, "paced_wall_time_s": self.paced_wall, "paced_steps": self.steps,
                "clock_start_s": self.clock_start,
                "first_step_wall_s": self.first_step_wall,
                # simulated over wall seconds from the clock's start: what the pacing achieved, set-up excluded
                "real_time_factor": sim / self.paced_wall if self.paced_wall > 0 else None,
                "overruns": self.overruns, "overrun_threshold_s": self.period, "max_lateness_s": self.max,
                "mean_lateness_s": self.total / self.steps if self.steps else None, "p99_lateness_s": self.p99(),
                "overrun_budget": self.overrun_budget, "max_catch_up_s": self.max_catch_up,
                "clock_restarts": self.restarts, "dropped_s": self.dropped}

    def finish(self, master: "Master", outcome: Outcome) -> None:
        budget = self.overrun_budget
        if budget is not None and self.steps and self.overruns > budget * self.steps and \
                outcome.status in ("completed", "stopped", "terminated"):
            # a run that ended before its stop_time, over its budget of the steps it ran
            self.failed = True
            outcome.status, outcome.reason, outcome.component = "failed", self._over_budget(self.steps), None
        if not self.failed and self.steps and self.overruns > 0.01 * self.steps:
            print(f"warning: --realtime {self.factor:g}: {self.overruns} of {self.steps} steps started more than one "
                  f"step late (max {self.max:.3g} s): this machine could not keep up", file=self.stream)
