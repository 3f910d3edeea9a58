"""What a channel is: its delay schedule d(t), jitter, loss and rate (a ChannelModel), the resolved Channel of a
scenario with its seed, the faults events put on a link, and resolve_channel, which makes a Channel of a scenario's
channel mapping. orchestrator/engine/channel_models.py steps them (its docstring states the semantics)."""
from __future__ import annotations

import bisect
import hashlib
import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from orchestrator.files import read_csv_table
from orchestrator.scenario.schema import LoadedScenario
from orchestrator.scenario.values import GRID_TOL, _multiple


# ---------------------------------------------------------------------- delay schedules d(t)
@dataclass(frozen=True)
class DelaySchedule:
    """d(t) in seconds: constant, a table (hold or linear interpolation between its points, held beyond its
    ends), or a periodic sawtooth rising from ``low`` to ``high`` over each period."""

    kind: str = "constant"  # constant | table | sawtooth
    value: float = 0.0
    times: tuple[float, ...] = ()
    delays: tuple[float, ...] = ()
    interpolation: str = "hold"
    low: float = 0.0
    high: float = 0.0
    period: float = 0.0
    phase: float = 0.0

    def at(self, t: float) -> float:
        if self.kind == "constant":
            return self.value
        if self.kind == "sawtooth":
            x = (t - self.phase) / self.period
            frac = max(0.0, x - math.floor(x + GRID_TOL))  # a grid time at a period's start is its start
            return self.low + (self.high - self.low) * frac
        i = bisect.bisect_right(self.times, t) - 1
        if i < 0:
            return self.delays[0]
        if i >= len(self.times) - 1 or self.interpolation == "hold":
            return self.delays[i]
        t0, t1 = self.times[i], self.times[i + 1]
        return self.delays[i] + (self.delays[i + 1] - self.delays[i]) * (t - t0) / (t1 - t0)

    @property
    def bounds(self) -> tuple[float, float]:
        if self.kind == "constant":
            return self.value, self.value
        if self.kind == "sawtooth":
            return self.low, self.high
        return min(self.delays), max(self.delays)


# ---------------------------------------------------------------------- jitter and loss
@dataclass(frozen=True)
class Jitter:
    """An extra delay per packet [s]: uniform on [-spread, spread], normal(0, sigma) truncated so that the
    packet's whole delay stays within [0, max_delay] (redrawn, not clipped), or drawn from an empirical
    histogram (values and weights)."""

    distribution: str  # uniform | normal | histogram
    spread: float = 0.0
    sigma: float = 0.0
    values: tuple[float, ...] = ()
    weights: tuple[float, ...] = ()

    @cached_property
    def bounds(self) -> tuple[float, float]:
        if self.distribution == "uniform":
            return -self.spread, self.spread
        if self.distribution == "normal":
            return -math.inf, math.inf
        return min(self.values), max(self.values)

    @cached_property
    def _histogram(self) -> tuple[np.ndarray, np.ndarray]:
        """(values, cumulative distribution) once: a measured histogram can have millions of rows, and each
        block of packets would otherwise rebuild both."""
        p = np.asarray(self.weights, dtype=float)
        cdf = np.cumsum(p / p.sum())
        return np.asarray(self.values, dtype=float), cdf / cdf[-1]

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        if self.distribution == "uniform":
            return rng.uniform(-self.spread, self.spread, n)
        if self.distribution == "normal":
            return rng.normal(0.0, self.sigma, n)
        values, cdf = self._histogram
        # what rng.choice(len(p), n, p=p) does (the same draws), without its per-call O(len(p)) checks
        return values[cdf.searchsorted(rng.random(n), side="right")]


@dataclass(frozen=True)
class Loss:
    """Packet loss. Bernoulli: each packet lost with probability ``rate``. Gilbert-Elliott: a good and a bad
    state, P(good -> bad) = p and P(bad -> good) = r per packet, loss probability loss_good / loss_bad in each;
    the chain starts in its stationary distribution. Its mean loss rate is (p loss_bad + r loss_good) / (p + r)
    and the mean stay in the bad state 1 / r packets."""

    model: str  # bernoulli | gilbert_elliott
    rate: float = 0.0
    p: float = 0.0
    r: float = 1.0
    loss_good: float = 0.0
    loss_bad: float = 1.0

    @property
    def mean_rate(self) -> float:
        if self.model == "bernoulli":
            return self.rate
        return (self.p * self.loss_bad + self.r * self.loss_good) / (self.p + self.r)


@dataclass(frozen=True)
class ChannelModel:
    """What a channel does to the packets sent from now on (events may swap it during a run)."""

    delay: DelaySchedule = DelaySchedule()
    jitter: Jitter | None = None
    loss: Loss | None = None
    every: int = 1
    order: str = "in_order"  # in_order | reorder

    def delay_bounds(self) -> tuple[float, float]:
        """The smallest and largest delay a packet can have [s] (before max_delay, which bounds it anyway)."""
        lo, hi = self.delay.bounds
        if self.jitter is not None:
            jlo, jhi = self.jitter.bounds
            lo, hi = max(0.0, lo + jlo), hi + jhi
        return lo, hi

    @property
    def is_plain(self) -> bool:
        return self.delay.kind == "constant" and self.jitter is None and self.loss is None and self.every == 1


@dataclass
class Channel:
    """A resolved channel: its model, the bound that sizes its delay line, and its seed."""

    name: str
    model: ChannelModel
    max_delay: float
    seed: int
    shared: bool  # declared under channels: and named by connections (one realisation for all of them)
    index: int | None = None  # the scenario connection of an inline channel


    def describe(self) -> dict[str, Any]:
        """The channel as summary.json states it (only the fields its model uses)."""
        m = self.model
        d = m.delay
        delay = {"kind": d.kind, **({"value_s": d.value} if d.kind == "constant" else {}),
                 **({"table": [list(r) for r in zip(d.times, d.delays)], "interpolation": d.interpolation}
                    if d.kind == "table" else {}),
                 **({"low_s": d.low, "high_s": d.high, "period_s": d.period, "phase_s": d.phase}
                    if d.kind == "sawtooth" else {})}
        jitter = None if m.jitter is None else {
            "distribution": m.jitter.distribution,
            **({"spread_s": m.jitter.spread} if m.jitter.distribution == "uniform" else {}),
            **({"sigma_s": m.jitter.sigma} if m.jitter.distribution == "normal" else {}),
            **({"values": len(m.jitter.values)} if m.jitter.distribution == "histogram" else {})}
        loss = None if m.loss is None else (
            {"model": "bernoulli", "rate": m.loss.rate} if m.loss.model == "bernoulli" else
            {"model": "gilbert_elliott", "p": m.loss.p, "r": m.loss.r, "loss_good": m.loss.loss_good,
             "loss_bad": m.loss.loss_bad, "mean_rate": m.loss.mean_rate, "mean_burst": 1.0 / m.loss.r})
        return {"name": self.name, "shared": self.shared, "delay": delay, "jitter": jitter, "loss": loss,
                "every": m.every, "order": m.order, "max_delay_s": self.max_delay, "seed": self.seed}


def channel_seed(scenario_seed: int, name: str) -> int:
    digest = hashlib.sha256(f"{scenario_seed}:channel:{name}".encode()).digest()
    return int.from_bytes(digest[:8], "little")


def read_histogram(path: Path) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """An empirical delay histogram: a CSV with a header and one column of observed values [s], or two columns
    (value [s], weight >= 0). Raises ValueError saying what is wrong."""
    names, rows = read_csv_table(path, "histogram file")
    if len(names) not in (1, 2):
        raise ValueError(f"{path}: expected one column (observed values) or two (value, weight), "
                         f"the header has {len(names)}")
    if not len(rows):
        raise ValueError(f"{path}: expected a header line and at least one row of values")
    finite = np.isfinite(rows).all(axis=1)
    if not finite.all():
        i = int(np.flatnonzero(~finite)[0])
        raise ValueError(f"{path}: data row {i + 1} is {rows[i].tolist()}; expected {len(names)} finite number(s)")
    values = rows[:, 0]
    weights = rows[:, 1] if len(names) == 2 else np.ones(len(rows))
    if weights.min() < 0 or not weights.sum() > 0 or not math.isfinite(weights.sum()):
        raise ValueError(f"{path}: weights must be >= 0 with a positive finite sum")
    return tuple(values.tolist()), tuple(weights.tolist())


# ---------------------------------------------------------------------- faults on a link
@dataclass
class Fault:
    """A change of the delivered value over rows [start, end): stuck (the value at onset), bias (added), noise
    (normal, seeded per fault), dropout (no packet accepted: the receiver holds), override (a fixed value)."""

    kind: str
    start: int
    end: float  # row; math.inf for no end
    value: np.ndarray | None = None  # bias, override value, or noise sigma per element
    rng: np.random.Generator | None = None
    frozen: np.ndarray | None = None
    mask: np.ndarray | None = None  # override: the elements it replaces (None: all)


# ---------------------------------------------------------------------- from the scenario's mapping
def resolve_channel(loaded: LoadedScenario, key: tuple, name: str, cspec, index: int | None) -> Channel:
    """A channel mapping of the scenario as the model orchestrator/engine/channel_models.py steps, checked against what it can do."""
    err = loaded.error
    d = cspec.delay

    def on_grid(value: float, *where) -> float:
        return _channel_time_on_grid(loaded, key + ("delay",) + where, value)

    if isinstance(d, float):
        schedule = DelaySchedule("constant", value=_channel_time_on_grid(loaded, key + ("delay",), d))
    elif hasattr(d, "table"):
        times = tuple(on_grid(r[0], "table", i, 0) for i, r in enumerate(d.table))
        for i in range(1, len(times)):
            if times[i] <= times[i - 1]:
                raise err(key + ("delay", "table", i), f"times {d.table[i - 1][0]:g} s and {d.table[i][0]:g} s "
                                                       f"are the same point {times[i]:g} s of the base grid; "
                                                       "give rows at least one base step apart")
        schedule = DelaySchedule("table", times=times,
                                 delays=tuple(on_grid(r[1], "table", i, 1) for i, r in enumerate(d.table)),
                                 interpolation=d.interpolation)
    else:
        st = d.sawtooth
        low, high = on_grid(st.low, "sawtooth", "low"), on_grid(st.high, "sawtooth", "high")
        period = on_grid(st.period, "sawtooth", "period") if st.period is not None else high - low
        if high <= low or period <= 0:
            raise err(key + ("delay", "sawtooth"), f"on the base grid the sawtooth is low {low:g} s, high {high:g} s, "
                                                   f"period {period:g} s; choose values further apart")
        schedule = DelaySchedule("sawtooth", low=low, high=high, period=period,
                                 phase=on_grid(st.phase, "sawtooth", "phase"))
    jitter = None
    if cspec.jitter is not None:
        j = cspec.jitter
        if j.distribution == "histogram":
            path = Path(j.file).expanduser()
            if not path.is_absolute():
                path = loaded.path.parent / path
            try:
                values, weights = read_histogram(path)
            except ValueError as exc:
                raise err(key + ("jitter", "file"), str(exc)) from None
            jitter = Jitter("histogram", values=values, weights=weights)
        else:
            jitter = Jitter(j.distribution, spread=j.spread or 0.0, sigma=j.sigma or 0.0)
        low = schedule.bounds[0] + jitter.bounds[0]
        if j.distribution != "normal" and low < -GRID_TOL:
            raise err(key + ("jitter",), f"the jitter reaches {jitter.bounds[0]:g} s and the delay can be as small "
                                         f"as {schedule.bounds[0]:g} s: a packet would arrive before it was sent "
                                         "(make the base delay at least the jitter's reach)")
    loss = None
    if cspec.loss is not None:
        ls = cspec.loss
        if ls.model == "bernoulli":
            loss = Loss("bernoulli", rate=ls.rate)
        elif ls.rate is not None:  # rate and mean burst length: the simple Gilbert model (loss_bad 1, loss_good 0)
            if ls.loss_good != 0.0 or ls.loss_bad != 1.0:
                raise err(key + ("loss",), "rate and burst define the chain with loss_good 0 and loss_bad 1; "
                                           "give p and r to set loss_good or loss_bad")
            r = 1.0 / ls.burst
            p = ls.rate * r / (1.0 - ls.rate)
            if p > 1.0:
                raise err(key + ("loss",), f"rate {ls.rate:g} with bursts of {ls.burst:g} packets needs "
                                           f"P(good -> bad) = {p:.3g} > 1; use longer bursts or a lower rate")
            loss = Loss("gilbert_elliott", p=p, r=r)
        else:
            loss = Loss("gilbert_elliott", p=ls.p, r=ls.r, loss_good=ls.loss_good, loss_bad=ls.loss_bad)
    model = ChannelModel(schedule, jitter, loss, cspec.every, cspec.order)
    hi = model.delay_bounds()[1]
    if cspec.max_delay is None:
        if not math.isfinite(hi):
            raise err(key + ("max_delay",), "normal jitter has no largest delay: declare max_delay [s], which "
                                            "sizes the delay line and truncates the distribution")
        max_delay = hi
    else:
        max_delay = cspec.max_delay
        if math.isfinite(hi) and hi > max_delay * (1 + GRID_TOL):
            raise err(key + ("max_delay",), f"max_delay {max_delay:g} s is below the largest delay the channel "
                                            f"gives, {hi:g} s")
        if max_delay < schedule.bounds[1]:
            raise err(key + ("max_delay",), f"max_delay {max_delay:g} s is below the delay {schedule.bounds[1]:g} s")
    seed = cspec.seed if cspec.seed is not None else channel_seed(loaded.spec.seed, name)
    return Channel(name, model, max_delay, seed, shared=index is None, index=index)


def _channel_time_on_grid(loaded: LoadedScenario, key: tuple, value: float) -> float:
    """A time of a channel's delay schedule (a delay, a table time, a sawtooth's low, high, period or phase) on the
    base grid: links deliver on that grid, so an off-grid value would act rounded up, or alternate between two
    holds. The rule of plain delays: an error unless delay_rounding is nearest, which rounds and reports it."""
    base = loaded.spec.base_step
    n = _multiple(value, base)
    if n is not None:
        return value
    if loaded.spec.delay_rounding == "error":
        raise loaded.error(key, f"{value:g} s is not a multiple of base_step {base:g} s (a channel delivers on the "
                                f"base grid); change it or set delay_rounding: nearest")
    used = round(value / base) * base
    record_rounding(loaded, key, value, used, f"multiple of base_step {base:g} s")
    return used


def record_rounding(loaded: LoadedScenario, key: tuple, requested: float, used: float, grid: str) -> None:
    """Report a time put on the grid by delay_rounding: nearest (a note, and summary.json's delay_rounding)."""
    where = ".".join(str(k) for k in key)
    loaded.roundings.append({"key": where, "requested_s": requested, "used_s": used,
                             "rounding_s": used - requested})
    loaded.rounding_notes.append(f"{where}: {requested:g} s rounded to {used:g} s ({grid})")
