"""`--realtime` strict mode (issue 20, item 9): an overrun budget that fails the run, a bound on the catch-up after a
stall, consistent lateness statistics, the clock started after the first step, set-up out of the printed factor.
The pacer runs on an injected clock here: no assertion depends on this machine's speed."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from orchestrator.cli import main
from orchestrator.engine.master import Outcome, StopRun
from orchestrator.engine.observers import RealTimePacer
from tests.helpers import read_csv

ROOT = Path(__file__).resolve().parent.parent
HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
H = 0.001


class Clock:
    """A monotonic clock that only sleeping and the steps' costs advance."""

    def __init__(self):
        self.now = 1000.0
        self.slept = []

    def __call__(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        self.slept.append(seconds)
        self.now += seconds


class FakeMaster:
    def __init__(self):
        self.k = 0

    @staticmethod
    def time(k: int) -> float:
        return k * H


def paced(costs, *, setup=0.0, n_steps=None, **options):
    """Run a pacer over len(costs) steps of 1 ms, step k costing costs[k] wall seconds (after ``setup`` seconds
    before the first); returns (pacer, clock, the steps that started without waiting)."""
    clock, master = Clock(), FakeMaster()
    pacer = RealTimePacer(1.0, H, stream=_Sink(), n_steps=len(costs) if n_steps is None else n_steps,
                          clock=clock, sleep=clock.sleep, **options)
    clock.now += setup
    pacer.start(master)
    pacer.observe(master, 0)
    unslept = []
    for k, cost in enumerate(costs, start=1):
        clock.now += cost
        master.k = k
        before = len(clock.slept)
        pacer.observe(master, k)
        if len(clock.slept) == before and k > 1:
            unslept.append(k)
    return pacer, clock, unslept


class _Sink:
    def __init__(self):
        self.text = ""

    def write(self, s):
        self.text += s

    def flush(self):
        pass


def costs_for(lateness, period=1.0):
    """Step costs that make the pacer measure exactly ``lateness`` at the paced steps: late_k = max(0, late_(k-1) +
    cost_k - period), so cost_k = late_k - late_(k-1) + period (the first step, which starts the clock, costs 0)."""
    costs, before = [0.0], 0.0
    for late in lateness:
        costs.append(late - before + period)
        before = late
    return costs


def pacer_with_period(period):
    clock, master = Clock(), FakeMaster()
    pacer = RealTimePacer(1.0, period, stream=_Sink(), clock=clock, sleep=clock.sleep)
    return pacer, clock, master


def measured(lateness, period=1.0):
    pacer, clock, master = pacer_with_period(period)
    pacer.start(master)
    pacer.observe(master, 0)
    for k, cost in enumerate(costs_for(lateness, period), start=1):
        clock.now += cost
        pacer.observe(master, k)
    return pacer.report()


# ------------------------------------------------------------------ statistics
RNG = np.random.Generator(np.random.PCG64(20))
SEQUENCES = {
    "all on time": [0.0] * 500,
    "constant 1.5 ms (inside a bin)": [1.5e-3] * 500,
    "one outlier in 1000": [2e-5] * 999 + [0.4],
    "a heavy tail": RNG.lognormal(-9.0, 2.0, 3000).tolist(),
    "the top 1 % equal to the maximum": [1e-4] * 990 + [0.03] * 10,
    "beyond the histogram's last edge": [150.0] * 50 + [200.0] * 50,
    "a single step": [0.25],
}


@pytest.mark.parametrize("lateness", SEQUENCES.values(), ids=SEQUENCES.keys())
def test_the_p99_is_at_most_the_maximum_and_bounds_the_exact_percentile(lateness):
    period = 1000.0 if max(lateness) > 1 else 1.0
    report = measured(lateness, period)
    values = np.sort(np.array(lateness))
    exact_p99 = values[math.ceil(0.99 * len(values)) - 1]  # nearest rank
    assert report["paced_steps"] == len(lateness)
    assert report["max_lateness_s"] == pytest.approx(values[-1], rel=1e-9, abs=1e-9)
    assert report["mean_lateness_s"] == pytest.approx(values.mean(), rel=1e-6, abs=1e-9)
    p99 = report["p99_lateness_s"]
    assert p99 <= report["max_lateness_s"]
    assert p99 >= exact_p99 * (1 - 1e-9) - 1e-9
    assert p99 <= max(exact_p99 * 10 ** (1 / 20), 1e-6) * (1 + 1e-9) + 1e-9  # one bin: 20 per decade


# ------------------------------------------------------------------ the clock and the step count
def test_the_clock_starts_after_a_slow_set_up_and_first_step_and_counts_the_paced_steps():
    """3 s of set-up and a first step of 2 s (a bridge waiting for its peer), then 0.4 ms steps: nothing is late,
    nothing runs in a burst, and the paced wall time is the simulated time after the first step."""
    pacer, clock, unslept = paced([2.0] + [0.0004] * 999, setup=3.0)
    report = pacer.report()
    assert report["paced_steps"] == 999 and report["clock_start_s"] == H  # points 2 .. 1000
    assert report["first_step_wall_s"] == pytest.approx(2.0)
    assert report["overruns"] == 0 and report["max_lateness_s"] == pytest.approx(0.0, abs=1e-12) and not unslept
    assert report["paced_wall_time_s"] == pytest.approx(999 * H)
    assert report["real_time_factor"] == pytest.approx(1.0)  # set-up and the first step are not in it
    assert clock.now == pytest.approx(1000.0 + 3.0 + 2.0 + 999 * H)


def test_a_run_of_one_step_paces_nothing():
    report = paced([0.5])[0].report()
    assert report["paced_steps"] == 0 and report["p99_lateness_s"] is None and report["real_time_factor"] is None


# ------------------------------------------------------------------ overrun budget
def overrunning(n, every):
    """0.4 ms steps, but every ``every``-th step after the first takes 3 ms (2 ms late, an overrun; the next one
    or two steps start late too while the pacer catches up)."""
    return [0.0004] + [0.003 if k % every == 0 else 0.0004 for k in range(1, n)]


def test_within_its_budget_a_run_ends_normally():
    pacer, _, _ = paced(overrunning(2000, 100), overrun_budget=0.05)
    outcome = Outcome(status="completed")
    pacer.finish(FakeMaster(), outcome)
    report = pacer.report()
    assert 0 < report["overruns"] <= 0.05 * report["paced_steps"] and report["overrun_budget"] == 0.05
    assert outcome.status == "completed"


def test_over_its_budget_the_run_fails_at_the_first_overrun_beyond_it_naming_budget_and_measure():
    costs = overrunning(2000, 20)
    with pytest.raises(StopRun) as stop:
        paced(costs, overrun_budget=0.02)
    # 0.02 of the 1999 paced steps: 39 overruns are allowed, the 40th fails the run, before the end
    assert stop.value.status == "failed" and 0 < stop.value.time < 2.0
    reason = stop.value.reason
    assert "--realtime-overrun-budget 0.02 exceeded" in reason and "40 of the run's 1999 paced steps" in reason
    assert "(39)" in reason and "s late, at t = " in reason and "\n" not in reason


def test_a_run_that_ends_early_over_its_budget_fails_at_the_end():
    pacer, _, _ = paced(overrunning(500, 10), n_steps=100000, overrun_budget=0.05)  # stopped at 0.5 of 100 s
    outcome = Outcome(status="stopped", reason="an event stopped the run")
    pacer.finish(FakeMaster(), outcome)
    assert outcome.status == "failed" and "--realtime-overrun-budget 0.05 exceeded" in outcome.reason
    assert f"{pacer.overruns} of the run's 499 paced steps" in outcome.reason


# ------------------------------------------------------------------ catch-up after a stall
def stalled(stall=2.0, at=300, n=6000):
    return [0.0004] * at + [stall] + [0.0004] * (n - at - 1)


def test_without_a_bound_a_stall_is_caught_up_in_a_burst():
    """The documented default (no --realtime-max-catch-up): 1.999 s behind, the run races 1.999 s / 0.6 ms steps."""
    pacer, _, unslept = paced(stalled())
    assert len(unslept) == pytest.approx((2.0 - H) / 0.0006, abs=2)
    assert pacer.report()["clock_restarts"] == 0 and pacer.report()["dropped_s"] == 0.0


@pytest.mark.parametrize("bound", [0.05, 0.0])
def test_the_catch_up_after_a_stall_is_bounded_and_the_dropped_time_counted(bound):
    pacer, clock, unslept = paced(stalled(), max_catch_up=bound)
    report = pacer.report()
    # the point after the stalled step is passed 2 s - 1 ms late; everything beyond the bound is dropped, once
    late = 2.0 - H
    assert report["clock_restarts"] == 1 and report["dropped_s"] == pytest.approx(late - bound)
    assert report["max_lateness_s"] == pytest.approx(late) and report["max_catch_up_s"] == bound
    # the burst: only the bound's worth of backlog is run flat out (0.6 ms gained per step)
    assert len(unslept) <= bound / 0.0006 + 2
    # after it the pacing is on time again, and the wall time is the simulated time plus the dropped time
    assert unslept == [] or unslept[-1] < 302 + bound / 0.0006 + 2
    assert report["paced_wall_time_s"] == pytest.approx(5999 * H + report["dropped_s"], abs=1e-9)
    assert clock.now == pytest.approx(1000.0 + 0.0004 + 5999 * H + report["dropped_s"])


# ------------------------------------------------------------------ the command line
@pytest.mark.parametrize("option, value", [("--realtime-overrun-budget", "-0.1"), ("--realtime-overrun-budget", "1.5"),
                                           ("--realtime-overrun-budget", "nan"), ("--realtime-max-catch-up", "-1"),
                                           ("--realtime-max-catch-up", "inf"), ("--realtime-max-catch-up", "soon")])
def test_bad_strict_values_exit_2(capsys, option, value):
    with pytest.raises(SystemExit) as exc:
        main(["run", str(HOVER), "--realtime", option, value])
    assert exc.value.code == 2 and option in capsys.readouterr().err


def test_the_strict_options_need_realtime(capsys, tmp_path):
    assert main(["run", str(HOVER), "--out", str(tmp_path / "out"), "--realtime-overrun-budget", "0.1"]) == 2
    err = capsys.readouterr().err
    assert "--realtime-overrun-budget paces nothing without --realtime" in err and "\n" not in err.strip()
    assert not (tmp_path / "out").exists()


def test_a_run_over_its_budget_fails_with_exit_1_and_keeps_its_rows(tmp_path, capsys):
    """At --realtime 1e6 a 1 ms step has 1 ns of wall time: every step overruns on any machine, so a budget of
    half the steps is used up at the middle of the run (t = 1 s of 2 s)."""
    out = tmp_path / "out"
    code = main(["run", str(HOVER), "--out", str(out), "--set", "stop_time=2", "--realtime", "1e6",
                 "--realtime-overrun-budget", "0.5"])
    assert code == 1
    summary = json.loads((out / "summary.json").read_text())
    outcome, rt = summary["outcome"], summary["realtime"]
    assert outcome["status"] == "failed" and "--realtime-overrun-budget 0.5 exceeded" in outcome["reason"]
    assert "1000 of the run's 1999 paced steps" in outcome["reason"]
    assert rt["overruns"] == 1000 == rt["paced_steps"] and outcome["time_s"] == pytest.approx(1.001)
    rows = read_csv(out / "timeseries.csv")
    assert float(rows[-1]["time"]) == pytest.approx(1.0) and len(rows) == 101  # every 10 ms up to the failure
    printed = capsys.readouterr().out
    # the printed factor is the pacer's: from the end of the first step, set-up excluded
    assert f"real-time factor {rt['real_time_factor']:.1f}" in printed
