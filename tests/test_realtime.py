"""`orchestrator run --realtime [FACTOR]`: communication points paced to the wall clock, lateness reported
(issue 13 §1)."""
import json
import time
from pathlib import Path

import pytest

from orchestrator.cli import main
from orchestrator.engine.observers import RealTimePacer

ROOT = Path(__file__).resolve().parent.parent
HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"


@pytest.mark.slow
def test_a_5_s_hover_at_1_khz_takes_5_s_of_wall_time(tmp_path, capsys):
    out = tmp_path / "out"
    t0 = time.monotonic()
    assert main(["run", str(HOVER), "--out", str(out), "--set", "stop_time=5", "--realtime"]) == 0
    took = time.monotonic() - t0
    rt = json.loads((out / "summary.json").read_text())["realtime"]
    # every communication point after the first step (which starts the clock), t = 0.002 .. 5 s at 1 ms
    assert rt["factor"] == 1.0 and rt["paced_steps"] == 4999 and rt["clock_start_s"] == 0.001
    # never ahead of the wall clock; behind it only by the lateness it reports (a busy machine cannot keep up)
    assert 4.999 - 1e-9 <= rt["paced_wall_time_s"] <= 4.999 + rt["max_lateness_s"] + 1e-9
    assert took >= 5.0  # the whole command, with the FMUs' start-up
    for key in ("overruns", "max_lateness_s", "mean_lateness_s", "p99_lateness_s"):
        assert rt[key] is not None and rt[key] >= 0
    assert rt["p99_lateness_s"] <= rt["max_lateness_s"]


def test_a_factor_runs_faster_than_real_time(tmp_path):
    out = tmp_path / "out"
    assert main(["run", str(HOVER), "--out", str(out), "--set", "stop_time=2", "--realtime", "4"]) == 0
    rt = json.loads((out / "summary.json").read_text())["realtime"]
    assert rt["factor"] == 4.0 and rt["paced_steps"] == 1999
    assert 1.999 / 4 - 1e-9 <= rt["paced_wall_time_s"] <= 1.999 / 4 + rt["max_lateness_s"] + 1e-9


class _Clock:
    """A fake monotonic clock: sleeping advances it, and each step costs ``cost`` seconds."""

    def __init__(self, cost):
        self.now, self.cost = 100.0, cost

    def monotonic(self):
        return self.now

    def sleep(self, s):
        self.now += s


class _Master:
    k = 0

    @staticmethod
    def time(k):
        return k * 0.001


@pytest.mark.parametrize("cost, overruns", [(0.0005, 0), (0.003, 98)])
def test_deadlines_are_absolute_and_overruns_are_counted(monkeypatch, cost, overruns):
    from orchestrator.engine import observers

    clock = _Clock(cost)
    monkeypatch.setattr(observers.time, "monotonic", clock.monotonic)
    monkeypatch.setattr(observers.time, "sleep", clock.sleep)
    messages = []
    pacer = RealTimePacer(1.0, 0.001, stream=type("S", (), {"write": lambda self, s: messages.append(s),
                                                            "flush": lambda self: None})())
    pacer.start(_Master())
    for k in range(100):
        pacer.observe(_Master(), k)
        clock.now += cost  # the step itself
    report = pacer.report()
    # k = 2 .. 99: the first step starts the clock
    assert report["paced_steps"] == 98 and report["overruns"] == overruns
    if overruns:  # 3 ms per 1 ms step: step k starts 2 (k - 1) ms late
        assert report["max_lateness_s"] == pytest.approx(0.196)
        assert any("cannot keep up" in m for m in messages)
    else:  # faster than real time: every step starts on its deadline, no drift after 100 steps
        assert report["max_lateness_s"] == pytest.approx(0.0, abs=1e-12)
        assert clock.now == pytest.approx(100.0 + cost + 0.098 + cost)


def test_campaigns_refuse_realtime(capsys):
    campaign = ROOT / "scenarios" / "campaigns" / "validation_scalar_delay.yaml"
    assert main(["campaign", "run", str(campaign), "--realtime"]) == 2
    assert "campaigns run as fast as the machine allows" in capsys.readouterr().err


@pytest.mark.parametrize("value", ["0", "-1", "fast", "inf"])
def test_bad_factor(capsys, value):
    with pytest.raises(SystemExit) as exc:
        main(["run", str(HOVER), "--realtime", value])
    assert exc.value.code == 2
    assert "--realtime" in capsys.readouterr().err
