"""Channel models: delay lines whose delay varies, jitters, loses samples, drops rate or reorders.

A plain connection reads its source a fixed number of rows back in the signal history (signal_history.py). A
connection with a ``channel`` instead gets a *link*: a small runner the master steps every base step, just before
the receiving component, which writes the value the receiver holds into a column of its own. Its semantics
(README.md, "Communication channels", says the same for users):

* The source is sampled on its own grid (every ``every``-th communication step of the source); each sample is a
  packet. Sample j is the value the source shows at row j of the base grid.
* Nominal arrival: a channel with delay d(t) delivers at receive time t the newest sample sent at or before
  t - d(t), i.e. sample j arrives at the first grid point m with t_m - d(t_m) >= t_j. With a constant delay D
  that is t_j + D, the plain delay line; with a delay that never grows faster than time (d' <= 1, the sampled
  network's sawtooth) the receiver sees exactly src(t - d(t)) on the grid.
* Jitter adds a random amount to each packet's delay (arrival rounded up to the grid, kept within
  [t_j, t_j + max_delay]); loss drops packets (Bernoulli, or the bursty two-state Gilbert-Elliott chain).
* The receiver holds the last value it accepted. ``order: in_order`` accepts a packet only if it is newer than
  the one held (a late sample never overtakes a newer one); ``order: reorder`` accepts every arrival (of packets
  arriving together, the newest).
* The random draws belong to the channel, per packet number, from a stream seeded by the scenario's seed and the
  channel's name: connections naming the same channel share one realisation (one radio), and jitter and loss
  have separate streams, so changing one leaves the other's draws alone.

Faults (sensor faults and overrides from scenario events) act on the value a link delivers. What a channel is
(its delay schedule, jitter, loss, the resolved Channel) is orchestrator/scenario/channels.py; this module steps it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from orchestrator.scenario.channels import Channel, ChannelModel, Fault, Jitter, Loss
from orchestrator.scenario.values import GRID_TOL

BLOCK = 1024  # packets drawn at once


class _LossStream:
    """Lost / not lost per packet, in order; the Gilbert-Elliott state carries across blocks."""

    def __init__(self, loss: Loss | None, rng: np.random.Generator):
        self.loss, self.rng = loss, rng
        self.bad = None

    def draw(self, n: int) -> tuple[np.ndarray, np.ndarray | None]:
        """(lost, the chain's state after each packet) for the next n packets; the states are None for a model
        without memory."""
        loss = self.loss
        if loss is None:
            return np.zeros(n, dtype=bool), None
        u = self.rng.random(n)
        if loss.model == "bernoulli":
            return u < loss.rate, None
        switch = self.rng.random(n)
        bad = self.bad
        if bad is None:
            bad = bool(self.rng.random() < loss.p / (loss.p + loss.r))
        out = np.empty(n, dtype=bool)
        after = np.empty(n, dtype=bool)
        p, r, lg, lb = loss.p, loss.r, loss.loss_good, loss.loss_bad
        for i in range(n):
            out[i] = u[i] < (lb if bad else lg)
            bad = (switch[i] >= r) if bad else (switch[i] < p)
            after[i] = bad
        self.bad = bad
        return out, after


# ---------------------------------------------------------------------- one realisation per channel
class Realisation:
    """The per-packet draws of one channel (jitter [s] and lost), shared by every link that names it. Links ask
    for packets in increasing order; blocks no link can ask for again are dropped. Packets are drawn a block
    ahead; a change of model (an event) redraws those not asked for yet, so it applies from the next packet."""

    def __init__(self, channel: Channel):
        self.channel = channel
        jitter_seq, loss_seq, spare_seq = np.random.SeedSequence(channel.seed).spawn(3)
        self._jitter_rng = np.random.Generator(np.random.PCG64(jitter_seq))
        self._redraw_rng = np.random.Generator(np.random.PCG64(spare_seq))
        self._loss = _LossStream(channel.model.loss, np.random.Generator(np.random.PCG64(loss_seq)))
        self._blocks: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray | None]] = {}
        self._next_block = 0
        self._asked = -1  # the newest packet a link has asked for
        self._truncated: dict[int, float] = {}  # packets whose normal jitter was redrawn, for every link alike

    def _draw(self, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        model = self.channel.model
        jit = model.jitter.draw(self._jitter_rng, n) if model.jitter is not None else np.zeros(n)
        return (jit,) + self._loss.draw(n)

    def set_model(self, model: ChannelModel) -> None:
        """Packets after the newest one asked for follow the new model: the rest of its block is redrawn (the
        Gilbert-Elliott chain going on from that packet's state), later blocks are drawn anew."""
        old_loss = self.channel.model.loss
        self.channel.model = model
        self._loss.loss = model.loss
        b, i = divmod(self._asked, BLOCK) if self._asked >= 0 else (-1, BLOCK - 1)
        for later in [k for k in self._blocks if k > b]:
            del self._blocks[later]
        self._next_block = b + 1
        gilbert = model.loss is not None and model.loss.model == "gilbert_elliott"
        same_chain = gilbert and old_loss is not None and old_loss.model == "gilbert_elliott"
        if b >= 0:
            jit, lost, after = self._blocks[b]
            self._loss.bad = bool(after[i]) if same_chain and after is not None else None
            if i + 1 < BLOCK:
                tail = self._draw(BLOCK - i - 1)
                jit, lost = jit.copy(), lost.copy()
                jit[i + 1:], lost[i + 1:] = tail[0], tail[1]
                if tail[2] is not None:
                    full = np.zeros(BLOCK, dtype=bool) if after is None else after.copy()
                    full[i + 1:] = tail[2]
                    after = full
                self._blocks[b] = (jit, lost, after)
        elif not same_chain:
            self._loss.bad = None

    def packet(self, p: int) -> tuple[float, bool]:
        self._asked = max(self._asked, p)
        b, i = divmod(p, BLOCK)
        while b >= self._next_block:
            self._blocks[self._next_block] = self._draw(BLOCK)
            self._blocks.pop(self._next_block - 3, None)
            self._next_block += 1
        jit, lost, _ = self._blocks[b]
        return float(jit[i]), bool(lost[i])

    def truncated(self, p: int, jitter_s: float, jitter: Jitter, low: float, high: float) -> float:
        """Packet p's jitter redrawn until it lies in [low, high] (the whole delay within [0, max_delay]), once
        for all the links of the channel; deterministic: its own stream, used in packet order."""
        if low <= jitter_s <= high:
            return jitter_s
        if p not in self._truncated:
            tries = 0
            while not (low <= jitter_s <= high) and tries < 1000:
                jitter_s = float(jitter.draw(self._redraw_rng, 1)[0])
                tries += 1
            self._truncated[p] = min(max(jitter_s, low), high)
            if len(self._truncated) > 4 * BLOCK:  # links ask in order: the oldest are never asked again
                for old in sorted(self._truncated)[:2 * BLOCK]:
                    del self._truncated[old]
        return self._truncated[p]


# ---------------------------------------------------------------------- the runner of one connection
@dataclass
class LinkStats:
    sent: int = 0
    lost: int = 0
    dropped_by_fault: int = 0
    accepted: int = 0
    stale: int = 0  # in-order: arrived after a newer packet, discarded
    reordered: int = 0  # reorder: accepted although older than the packet held before
    delay_sum: float = 0.0
    delay_min: float = math.inf
    delay_max: float = -math.inf
    burst: int = 0
    longest_burst: int = 0
    age_sum: float = 0.0  # age of the held value, summed over receive steps
    rows: int = 0

    def report(self, h: float) -> dict[str, Any]:
        acc = self.accepted
        return {
            "packets_sent": self.sent, "packets_lost": self.lost, "loss_rate": self.lost / self.sent if self.sent else None,
            "longest_loss_burst": self.longest_burst, "dropped_by_fault": self.dropped_by_fault,
            "packets_accepted": acc, "stale_discarded": self.stale, "reordered": self.reordered,
            "delay_s": {"mean": self.delay_sum * h / acc if acc else None,
                        "min": self.delay_min * h if acc else None, "max": self.delay_max * h if acc else None},
            "mean_age_s": self.age_sum * h / self.rows if self.rows else None,
        }


class Link:
    """The runner of one scenario connection with a channel (all its elements together: one packet carries the
    whole vector). Stepped by the master with the same call signature as a component (``call(state, k, t)``),
    it computes row ``k + read_offset``, the row its receiver reads in macro step k."""

    __slots__ = ("name", "ratio", "publish_later", "inst", "call", "state", "label", "channel", "realisation",
                 "ring", "mask", "src_cols", "out_cols", "read_offset", "n_send", "phase", "t0", "h", "max_steps",
                 "held", "held_j", "m_done", "slot_j", "nominal_j", "nominal_m", "stats", "faults", "_const",
                 "_next_send", "target", "index", "source_ratio", "target_ratio")

    def __init__(self, label: str, channel: Channel, realisation: Realisation, ring: np.ndarray, mask: int,
                 src_cols: np.ndarray, out_cols: np.ndarray, read_offset: int, source_ratio: int, phase: int,
                 t0: float, h: float, initial: np.ndarray):
        self.name, self.label = f"link {label}", label
        self.ratio, self.publish_later, self.inst = 1, False, None
        self.call, self.state = None, self
        self.channel, self.realisation = channel, realisation
        self.ring, self.mask, self.src_cols, self.out_cols = ring, mask, src_cols, out_cols
        self.read_offset, self.source_ratio, self.phase, self.t0, self.h = read_offset, source_ratio, phase, t0, h
        self.n_send = source_ratio * channel.model.every
        self.max_steps = max(0, math.ceil(channel.max_delay / h - GRID_TOL))
        self.held = np.array(initial, dtype=float)
        self.held_j = -(1 << 62)
        self.m_done = -1
        # arrivals: slot (row & smask) -> newest sample arriving at that row (-1: none)
        size = 1
        while size < self.max_steps + 2:
            size *= 2
        self.slot_j = np.full(size, -1, dtype=np.int64)
        self.nominal_j, self.nominal_m = -1, 0  # the last sample whose nominal arrival is known, and that arrival
        self.stats = LinkStats()
        self.faults: list[Fault] = []
        self._const = None
        self._next_send = 0  # the source's output after initialization is the first packet, then the grid
        self.target, self.index, self.target_ratio = None, None, 1  # receiving component and scenario connection (set by the master)
        self._plan_constant()

    def _plan_constant(self) -> None:
        d = self.channel.model.delay
        self._const = math.ceil(d.value / self.h - GRID_TOL) if d.kind == "constant" else None
        # a constant delay without loss or jitter on a source that publishes every row is the plain delay line:
        # stepped without packets (what a connection becomes for an event's fault or override)
        # (until the model changes: from then on packets of two models may be in flight, which the packet model orders)
        plain = self.channel.model.is_plain and self.n_send == 1 and self.call is not _link_step
        self.call = _plain_link_step if plain else _link_step

    def model_changed(self) -> None:
        """The channel's model was swapped (an event): forget what was derived from the old one, and put the
        samples a plain link has in flight into its arrival slots, where the packet model finds them."""
        if self.call is _plain_link_step:
            for j in range(max(0, self.m_done - self._const + 1), self.m_done + 1):
                self.slot_j[(j + self._const) & (len(self.slot_j) - 1)] = j
        self.n_send = self.source_ratio * self.channel.model.every
        self._next_send = self.next_send(self.m_done + 1)
        self.call = _link_step
        self.nominal_j, self.nominal_m = -1, 0
        self._plan_constant()

    def _nominal_arrival(self, j: int) -> int:
        """The first row m >= j with t_m - d(t_m) >= t_j (receive-time delay, rounded onto the grid)."""
        if self._const is not None:
            return j + self._const
        d, t0, h = self.channel.model.delay, self.t0, self.h
        m = max(j, self.nominal_m if j >= self.nominal_j else j)
        limit = j + self.max_steps
        while m < limit and m - math.ceil(d.at(t0 + m * h) / h - GRID_TOL) < j:
            m += 1
        self.nominal_j, self.nominal_m = j, m
        return m

    def send(self, j: int) -> None:
        st = self.stats
        p = st.sent  # packet numbers count sends: the same packet on every link of a channel
        st.sent += 1
        jitter_s, lost = self.realisation.packet(p)
        if lost:
            st.lost += 1
            st.burst += 1
            st.longest_burst = max(st.longest_burst, st.burst)
            return
        st.burst = 0
        a = self._nominal_arrival(j)
        model = self.channel.model
        jit = model.jitter
        if jit is not None:
            constant = model.delay.kind == "constant"
            base = model.delay.value if constant else (a - j) * self.h
            if jit.distribution == "normal":  # truncated: the whole delay within [0, max_delay], redrawn
                jitter_s = self.realisation.truncated(p, jitter_s, jit, -base, self.channel.max_delay - base)
            if constant:  # the whole delay rounded up onto the grid once
                a = j + math.ceil((base + jitter_s) / self.h - GRID_TOL)
            else:  # the nominal arrival is on the grid already (receive-time d(t)); the jitter on top
                a += math.ceil(jitter_s / self.h - GRID_TOL)
        a = min(max(a, j), j + self.max_steps)
        slot = a & (len(self.slot_j) - 1)
        if self.slot_j[slot] >= 0:  # two packets arrive at the same row: the older is superseded at once
            st.stale += 1
        if j > self.slot_j[slot]:
            self.slot_j[slot] = j

    def next_send(self, m: int) -> int:
        """The first row at or after m on the send grid: the rows the source publishes at, every `every`-th."""
        if m <= 0:
            return 0
        if m <= self.phase:
            return self.phase
        return self.phase + -(-(m - self.phase) // self.n_send) * self.n_send

    def receive(self, m: int) -> None:
        slot = m & (len(self.slot_j) - 1)
        j = int(self.slot_j[slot])
        if j < 0:
            return
        self.slot_j[slot] = -1
        st = self.stats
        if self.faults and any(f.kind == "dropout" and f.start <= m < f.end for f in self.faults):
            st.dropped_by_fault += 1
            return
        if j <= self.held_j:
            if self.channel.model.order == "in_order":
                st.stale += 1
                return
            st.reordered += 1
        self.held = self.ring[j & self.mask, self.src_cols]
        self.held_j = j
        st.accepted += 1
        age = m - j
        st.delay_sum += age
        st.delay_min = min(st.delay_min, age)
        st.delay_max = max(st.delay_max, age)

    def value(self, m: int) -> np.ndarray:
        if any(f.end <= m for f in self.faults):
            self.faults = [f for f in self.faults if f.end > m]
        out = self.held
        for f in self.faults:
            if m < f.start:
                continue
            if f.kind == "stuck":
                if f.frozen is None:
                    f.frozen = out.copy()
                out = f.frozen
            elif f.kind == "bias":
                out = out + f.value
            elif f.kind == "noise":
                out = out + f.rng.normal(0.0, 1.0, len(out)) * f.value
            elif f.kind == "override":
                out = f.value if f.mask is None else np.where(f.mask, f.value, out)
        return out

    def report(self) -> dict[str, Any]:
        ch = self.channel
        return {"connection": self.label, "channel": ch.name if ch.shared else None,
                **self.stats.report(self.h)}


def _plain_link_step(s: Link, k: int, t: float) -> int:
    """_link_step for a plain link: sample m - D arrives at row m, every one."""
    m_to = k + s.read_offset
    d = s._const
    st = s.stats
    for m in range(s.m_done + 1, m_to + 1):
        j = m - d
        st.sent += 1
        if j >= 0:
            if s.faults and any(f.kind == "dropout" and f.start <= m < f.end for f in s.faults):
                st.dropped_by_fault += 1
            else:
                s.held = s.ring[j & s.mask, s.src_cols]
                s.held_j = j
                st.accepted += 1
                st.delay_sum += d
                st.delay_min = min(st.delay_min, d)
                st.delay_max = max(st.delay_max, d)
        if s.held_j >= 0:
            st.age_sum += m - s.held_j
            st.rows += 1
        s.ring[m & s.mask, s.out_cols] = s.value(m) if s.faults else s.held
    s.m_done = m_to
    return 0


def _link_step(s: Link, k: int, t: float) -> int:
    m_to = k + s.read_offset
    m = s.m_done + 1
    while m <= m_to:
        if m == s._next_send:
            s.send(m)
            s._next_send = s.next_send(m + 1)
        s.receive(m)
        st = s.stats
        if s.held_j >= 0:
            st.age_sum += m - s.held_j
            st.rows += 1
        s.ring[m & s.mask, s.out_cols] = s.value(m) if s.faults else s.held
        m += 1
    s.m_done = m_to
    return 0
