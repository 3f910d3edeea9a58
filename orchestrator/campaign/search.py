"""Margin search on the delay grid, as a pure function of the verdicts known so far.

``plan(spec, known)`` replays the whole search from the start against the verdicts in ``known`` (grid index ->
"stable" | "unstable" | "error") and returns the delays it needs next, or the result when it has finished.
Because nothing else is kept, a campaign resumed from its store takes exactly the steps an uninterrupted one
takes, whatever order the runs finished in and however many workers ran them.

The search (delays are integers on the grid, ``lo`` .. ``hi`` the range):

* the bracket starts as [lo, hi], lo presumed stable and hi unstable (neither is run unless the search ends
  next to it);
* each round tests ``points`` delays evenly inside the bracket (1: bisection; more: multisection, one round
  keeps that many workers busy); the new upper end is the smallest unstable delay, the new lower end the
  largest stable delay below it;
* it stops when the bracket is at most ``tol`` wide; an end still presumed is then run: hi stable means the
  margin is beyond the range ("above_range"), lo unstable that it is below ("below_range");
* ``spot_check`` delays evenly below the margin are run, and every run below the margin that was not stable
  (and every stable run above the bracket) is reported as non-monotone instead of being hidden.

Bisection of a range of n grid steps to tolerance t takes ceil(log2(n / t)) runs, plus at most one for an end.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping


@dataclass(frozen=True)
class SearchSpec:
    lo: int
    hi: int
    tol: int
    points: int = 1
    spot_check: int = 0
    extra: tuple[int, ...] = ()

    def key(self) -> tuple:
        return (self.lo, self.hi, self.tol, self.points, self.spot_check, self.extra)


@dataclass
class SearchState:
    needed: list[int] = field(default_factory=list)  # delays to run next (empty when done)
    done: bool = False
    status: str = "incomplete"  # found | above_range | below_range | error | incomplete
    margin: int | None = None  # largest stable delay found (grid index)
    bracket: tuple[int | None, int | None] = (None, None)  # (largest stable, smallest unstable) it ended on
    used: list[int] = field(default_factory=list)  # delays the search itself consumed, in order
    spot: list[int] = field(default_factory=list)
    non_monotone: list[int] = field(default_factory=list)
    error_at: int | None = None
    remaining: int = 0  # estimate of runs still to come


def _round_points(lo: int, hi: int, k: int) -> list[int]:
    pts = []
    for i in range(1, k + 1):
        p = lo + ((hi - lo) * i) // (k + 1)
        if lo < p < hi and p not in pts:
            pts.append(p)
    return pts


def plan(spec: SearchSpec, known: Mapping[int, str]) -> SearchState:
    st = SearchState()
    extras_missing = [d for d in spec.extra if d not in known]
    lo, hi = spec.lo, spec.hi

    def waiting(missing: list[int], estimate: int) -> SearchState:
        st.needed = sorted(set(missing) | set(extras_missing))
        st.bracket = (lo, hi)
        st.remaining = estimate + len(extras_missing)
        return st

    def stop_on_error(d: int) -> SearchState:
        st.status, st.error_at, st.bracket = "error", d, (lo, hi)
        st.done = not extras_missing
        st.needed = list(extras_missing)
        st.remaining = len(extras_missing)
        return st

    while hi - lo > spec.tol:
        pts = _round_points(lo, hi, spec.points)
        missing = [p for p in pts if p not in known]
        if missing:
            left = max(0, math.ceil(math.log((hi - lo) / spec.tol, spec.points + 1) - 1e-12) - 1)
            return waiting(missing, len(missing) + left * spec.points + spec.spot_check + 1)
        st.used += pts
        errors = [p for p in pts if known[p] == "error"]
        if errors:
            return stop_on_error(errors[0])
        new_hi = min([p for p in pts if known[p] == "unstable"] + [hi])
        lo = max([p for p in pts if known[p] == "stable" and p < new_hi] + [lo])
        hi = new_hi
    ends = [d for d in (hi if hi == spec.hi else None, lo if lo == spec.lo else None)
            if d is not None and d not in known]
    if ends:
        return waiting(ends, len(ends) + spec.spot_check)
    st.used += [d for d in (hi, lo) if d in (spec.hi, spec.lo) and d in known and d not in st.used]
    for d in (hi, lo):
        if d in (spec.hi, spec.lo) and known.get(d) == "error":
            return stop_on_error(d)
    if hi == spec.hi and known.get(hi) == "stable":
        st.status, st.margin, st.bracket = "above_range", hi, (hi, None)
    elif lo == spec.lo and known.get(lo) == "unstable":
        st.status, st.margin, st.bracket = "below_range", None, (None, lo)
    else:
        st.status, st.margin, st.bracket = "found", lo, (lo, hi)
    if st.margin is not None and spec.spot_check:
        n = spec.spot_check
        st.spot = sorted({spec.lo + ((st.margin - spec.lo) * i) // (n + 1) for i in range(1, n + 1)}
                         - {st.margin})
    missing = [d for d in st.spot if d not in known]
    if missing or extras_missing:
        st.needed = sorted(set(missing) | set(extras_missing))
        st.remaining = len(st.needed)
        return st
    st.done = True
    upper = st.bracket[1]
    st.non_monotone = sorted(d for d, v in known.items() if
                             (st.margin is not None and d < st.margin and v != "stable") or
                             (upper is not None and d > upper and v == "stable"))
    return st


def as_search(verdict: str, undecided: str = "unstable", on_error: str = "stop") -> str:
    """What a run's verdict means to the search: stable | unstable | error."""
    if verdict == "stable":
        return "stable"
    if verdict == "undecided":
        return "stable" if undecided == "stable" else "unstable"
    if verdict in ("error", "timeout"):  # a run killed past run_timeout is a failed run like an error
        return "error" if on_error == "stop" else "unstable"
    return "unstable"  # diverged


def value_verdicts(runs: Mapping[int, Mapping[int, str]], count: int = 1, stable_fraction: float = 1.0
                   ) -> dict[int, str]:
    """What each value means to the search once all ``count`` repetitions of it are known, from the search
    verdicts of its runs (grid index -> repetition -> stable | unstable | error): error if any run is one (it
    stops the search, as stability.on_error says), stable if at least ``stable_fraction`` of the runs are,
    else unstable. A value with repetitions still to come is left out: the search waits for it."""
    out = {}
    for units, reps in runs.items():
        verdicts = [reps[r] for r in range(count) if r in reps]
        if len(verdicts) < count:
            continue
        if "error" in verdicts:
            out[units] = "error"
        else:
            stable = verdicts.count("stable")
            out[units] = "stable" if stable >= stable_fraction * count - 1e-9 else "unstable"
    return out
