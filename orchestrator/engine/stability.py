"""Stability classification of one run, and the observer that ends a diverging run as soon as that is certain.

The error e(t) is the 2-norm over the campaign's ``signals`` (recorded variables, or differences ``A - B`` such
as ``plant.p - ref.p_d``, vectors element by element). With the final window (T - W, T] and the window before it:

* **diverged**: e beyond ``diverge_above`` (the run stops at the first recorded row beyond it), a NaN/inf, the
  scenario's own ``divergence_limit``, the optional ``growth_stop`` rule (the envelope grew at least ``factor``
  times over each of ``windows`` consecutive windows: exponential growth, for loops that are linear), or an FMU
  failure after the envelope of e over the last window reached ``failure_divergence`` x ``diverge_above``;
* **stable** (converged or bounded): the run completed, the envelope max e over the final window is at most
  ``bound`` and at most ``growth`` times the envelope over the window before;
* **undecided**: the run completed otherwise (still above the bound, or still growing: it ran out of time);
* **error**: the run could not be set up, or an FMU failed with no sign of divergence;
* **timeout** (set by the worker, orchestrator/campaign/worker.py): no result within ``run_timeout`` seconds of wall
  time, the simulation process was killed; the search counts it like an error (``on_error``).
"""
from __future__ import annotations

import math
import re
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from orchestrator.engine.master import StopRun
from orchestrator.scenario.values import parse_signal

if TYPE_CHECKING:
    from orchestrator.engine.master import Master, Outcome

_ELEM = re.compile(r"^(?P<base>.+)\[(?P<i>\d+)\]$")
TIME_TOL = 1e-9


def _expand(name: str, labels: list[str]) -> list[int]:
    if name in labels:
        return [labels.index(name)]
    members = []
    for j, label in enumerate(labels):
        m = _ELEM.match(label)
        if m and m.group("base") == name:
            members.append((int(m.group("i")), j))
    if not members:
        raise ValueError(f"{name} is not among the recorded variables ({', '.join(labels)})")
    return [j for _, j in sorted(members)]


@dataclass(frozen=True)
class Criterion:
    signals: tuple[str, ...]
    diverge_above: float
    window: float
    bound: float
    growth: float = 1.0
    check_every: float | None = None
    growth_factor: float | None = None
    growth_windows: int = 2
    growth_window: float | None = None
    growth_after: float = 0.0
    failure_divergence: float = 0.1
    deviation_signals: tuple[str, ...] | None = None
    deviation_fraction: float = 0.5

    @classmethod
    def from_spec(cls, s) -> "Criterion":
        g = s.growth_stop
        return cls(tuple(s.signals), s.diverge_above, s.window, s.bound, s.growth, s.check_every,
                   g.factor if g else None, g.windows if g else 2, (g.window if g and g.window else None),
                   g.after if g else 0.0, s.failure_divergence,
                   tuple(s.deviation.signals) if s.deviation else None,
                   s.deviation.fraction if s.deviation else 0.5)

    @classmethod
    def from_dict(cls, d: dict) -> "Criterion":
        d = dict(d)
        d["signals"] = tuple(d["signals"])
        if d.get("deviation_signals") is not None:
            d["deviation_signals"] = tuple(d["deviation_signals"])
        return cls(**d)

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)

    def variables(self) -> list[str]:
        """What a campaign run records: every variable the signals name."""
        out: list[str] = []
        for s in self.signals + (self.deviation_signals or ()):
            for name in parse_signal(s):
                if name is not None and name not in out:
                    out.append(name)
        return out

    def columns(self, labels: list[str]) -> tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
        """Row columns (1 + label index) of the error and of the deviation: (plus, minus), minus -1 for none."""
        return _columns(self.signals, labels), _columns(self.deviation_signals or self.signals, labels)


def _columns(signals, labels) -> tuple[np.ndarray, np.ndarray]:
    plus: list[int] = []
    minus: list[int] = []
    for s in signals:
        a, b = parse_signal(s)
        ca = _expand(a, labels)
        cb = _expand(b, labels) if b is not None else [-2] * len(ca)
        if len(ca) != len(cb):
            raise ValueError(f"signal {s!r}: {a} has {len(ca)} element(s) but {b} has {len(cb)}")
        plus += [c + 1 for c in ca]
        minus += [c + 1 for c in cb]
    return np.array(plus, dtype=np.intp), np.array(minus, dtype=np.intp)


def error_norm(rows: np.ndarray, cols: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    plus, minus = cols
    e = rows[:, plus].copy()
    has = minus >= 0
    if has.any():
        e[:, has] -= rows[:, minus[has]]
    return np.sqrt(np.einsum("ij,ij->i", e, e))


class StabilityMonitor:
    """Observer: checks the recorded error every ``check_every`` seconds and ends the run (StopRun "diverged")
    at the first row beyond ``diverge_above`` or non-finite, or when the growth_stop rule holds."""

    def __init__(self, criterion: Criterion, cols, base_step: float, start_time: float):
        self.c = criterion
        self.cols = cols
        self.t0 = start_time
        every = criterion.check_every if criterion.check_every is not None else criterion.window / 10
        self.every = max(1, int(round(every / base_step)))
        self.gw = criterion.growth_window or criterion.window
        self.blocks: list[float] = []  # envelope of each growth window so far (the last one still open)
        self._checked = 0
        self.rec = None

    def start(self, master: "Master") -> None:
        self.rec = master.recorder
        self._checked = 0
        self.blocks = []

    def next_step(self, k: int) -> int | None:
        return (k // self.every + 1) * self.every

    def observe(self, master: "Master", k: int) -> None:
        rec = self.rec
        if rec is None or rec.count <= self._checked:
            return
        rows = rec.data[self._checked: rec.count]
        e = error_norm(rows, self.cols)
        bad = ~np.isfinite(e) | (e > self.c.diverge_above)
        if bad.any():
            i = int(np.argmax(bad))
            t = float(rows[i, 0])
            rec.count = self._checked + i + 1
            what = (f"error {e[i]} is not finite" if not math.isfinite(e[i]) else
                    f"error {e[i]:.6g} exceeds diverge_above {self.c.diverge_above:g}")
            raise StopRun("diverged", f"{what} at t = {t:.6g} s", None, t)
        self._checked = rec.count
        if self.c.growth_factor is not None:
            self._growth(rows[:, 0], e)

    def _growth(self, t: np.ndarray, e: np.ndarray) -> None:
        idx = np.floor((t - self.t0) / self.gw + TIME_TOL).astype(np.intp)
        for j in np.unique(idx):
            peak = float(e[idx == j].max())
            while len(self.blocks) <= j:
                self.blocks.append(0.0)
            self.blocks[j] = max(self.blocks[j], peak)
        complete = len(self.blocks) - 1  # blocks 0 .. complete-1 are closed
        n = self.c.growth_windows
        first = complete - 1 - n
        if first < 0 or first * self.gw < self.c.growth_after - TIME_TOL:
            return
        env = self.blocks[first:complete]
        if all(env[i] > 0 and env[i + 1] >= self.c.growth_factor * env[i] for i in range(n)):
            t_end = self.t0 + complete * self.gw
            ratio = (env[-1] / env[0]) ** (1 / n)
            raise StopRun("diverged", f"error envelope grew {ratio:.3g}-fold per {self.gw:g} s window over "
                                      f"{n} windows (growth_stop factor {self.c.growth_factor:g}) by t = "
                                      f"{t_end:.6g} s", None, t_end)

    def finish(self, master: "Master", outcome: "Outcome") -> None:
        pass


def _window(t: np.ndarray, e: np.ndarray, t_from: float, t_to: float) -> float:
    tol = TIME_TOL * max(1.0, abs(t_to))
    sel = (t > t_from + tol) & (t <= t_to + tol)
    return float(e[sel].max()) if sel.any() else float("nan")


def failure_summary(reason: str) -> str:
    """One line for a failed run: the failing call and the FMU's last exception line (the log follows the
    first line of the master's reason)."""
    lines = [line.strip() for line in (reason or "").splitlines() if line.strip()]
    if not lines:
        return "failed"
    head = lines[0].removesuffix("; FMU log:").removesuffix("FMU log:").rstrip("; ")
    tail = next((line for line in reversed(lines[1:])
                 if not line.startswith(("File ", "Traceback", "[", "^", "~", "self.", "raise "))), None)
    return f"{head}: {tail}" if tail else head


def classify(c: Criterion, status: str, reason: str, rows: np.ndarray, cols, dev_cols, start_time: float,
             stop_time: float) -> tuple[str, str, dict[str, float | None]]:
    """(verdict, reason, metrics) of a finished run from the master's outcome and the recording."""
    t = rows[:, 0]
    e = error_norm(rows, cols) if len(rows) else np.zeros(0)
    t_end = float(t[-1]) if len(t) else start_time
    finite = e[np.isfinite(e)]
    metrics: dict[str, float | None] = {
        "t_end": t_end, "fraction_run": (t_end - start_time) / (stop_time - start_time),
        "peak": float(finite.max()) if finite.size else None,
        "final_envelope": None, "previous_envelope": None, "growth_ratio": None, "deviation": None}
    if len(rows):
        d = error_norm(rows, dev_cols)
        sel = t >= t_end - c.deviation_fraction * (t_end - start_time) - TIME_TOL
        dd = d[sel & np.isfinite(d)]
        metrics["deviation"] = float(dd.max()) if dd.size else None
    if status == "completed":
        final = _window(t, e, stop_time - c.window, stop_time)
        prev = _window(t, e, stop_time - 2 * c.window, stop_time - c.window)
        metrics["final_envelope"], metrics["previous_envelope"] = final, prev
        metrics["growth_ratio"] = final / prev if prev > 0 else (1.0 if final == 0 else math.inf)
        if not (math.isfinite(final) and math.isfinite(prev)):
            return "diverged", "non-finite error in the final windows", metrics
        if final <= c.bound and final <= c.growth * prev:
            return "stable", (f"envelope {final:.4g} <= bound {c.bound:g} over the final {c.window:g} s, "
                              f"{metrics['growth_ratio']:.4g} x the window before"), metrics
        if final > c.bound:
            return "undecided", f"envelope {final:.4g} over the final {c.window:g} s exceeds bound {c.bound:g}", metrics
        return "undecided", (f"envelope still growing: {metrics['growth_ratio']:.4g} x the window before "
                             f"(> growth {c.growth:g})"), metrics
    if status == "diverged":
        return "diverged", reason, metrics
    if status in ("failed", "terminated"):  # terminated: an FMU ended the run early (fmi2Discard), not judgeable
        if reason.startswith("non-finite"):
            return "diverged", reason, metrics
        recent = _window(t, e, t_end - c.window, t_end) if len(t) else float("nan")
        metrics["final_envelope"] = recent if math.isfinite(recent) else None
        if math.isfinite(recent) and recent >= c.failure_divergence * c.diverge_above:
            return "diverged", (f"FMU failure after the error envelope reached {recent:.4g} (>= "
                                f"{c.failure_divergence:g} x diverge_above): {failure_summary(reason)}"), metrics
        return "error", failure_summary(reason), metrics
    return status, reason, metrics  # interrupted
