"""The recording streams to disk in blocks: memory does not grow with the stop time, and the streamed CSV holds
the same bits as a recording kept in memory."""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from orchestrator.cli import main
from orchestrator.engine.observers import Recorder
from orchestrator.engine.results import read_series
from orchestrator.engine.simulation import run_scenario

ROOT = Path(__file__).resolve().parent.parent
HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"

LONG = """
stop_time: 60.0
base_step: 0.001
components:
  plant:
    fmu: LinearStateSpace
    parameters: {A: [[-1.0]], B: [[1.0]], C: [[1.0]], x0: [1.0]}
"""


class _ListSink:
    def __init__(self):
        self.blocks = []

    def write(self, rows):
        self.blocks.append(rows.copy())

    def close(self):
        pass


def test_a_streaming_recorder_holds_one_block_whatever_the_stop_time():
    sink = _ListSink()
    rec = Recorder(1, 10 ** 9, ["a", "b"], sink=sink)
    assert rec.data.shape == (Recorder.BLOCK_ROWS, 3)
    kept = Recorder(1, 999, ["a", "b"])
    assert kept.data.shape == (1000, 3)  # without a sink every row stays in memory


def test_rows_the_guard_has_not_checked_are_not_handed_on():
    sink = _ListSink()
    rec = Recorder(1, 100, ["a"], sink=sink, block_rows=8)
    rec.guarded = True
    rec.data[:5, 0] = np.arange(5)
    rec.count, rec.checked = 5, 3
    rec.reserve(6)  # no room for 6 more: the 3 checked rows go, the 2 unchecked stay
    assert [b[:, 0].tolist() for b in sink.blocks] == [[0.0, 1.0, 2.0]]
    assert rec.count == 2 and rec.checked == 0 and rec.flushed == 3
    assert rec.data[:2, 0].tolist() == [3.0, 4.0]
    rec.close()
    assert sink.blocks[-1][:, 0].tolist() == [3.0, 4.0]


@pytest.mark.slow
def test_peak_memory_of_a_600_s_run_is_that_of_a_60_s_run(write_scenario, tmp_path):
    """1 kHz, every step recorded (16 variables): the 600 s run keeps 82 MB of rows in memory without streaming."""
    path = write_scenario(LONG)
    peaks = {}
    for stop in (60, 600):
        proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "run", str(path), "--out",
                                 str(tmp_path / f"out_{stop}"), "--set", f"stop_time={stop}"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=os.environ.copy())
        _, status, usage = os.wait4(proc.pid, 0)
        assert os.waitstatus_to_exitcode(status) == 0, proc.stderr.read()
        peaks[stop] = usage.ru_maxrss  # the largest of the command and the simulation it forked (KiB)
    assert (tmp_path / "out_600" / "timeseries.csv").stat().st_size > 50e6
    assert peaks[600] <= 1.10 * peaks[60], peaks


def test_streamed_csv_has_the_bits_of_the_in_memory_recording(tmp_path, monkeypatch):
    """The Section 3.4 hover for 2 s, streamed in blocks of 7 rows with the guard cutting blocks at odd places,
    against the same run kept in memory."""
    monkeypatch.setattr(Recorder, "BLOCK_ROWS", 7)
    overrides = ["stop_time=2.0"]
    in_memory = run_scenario(HOVER, write=False, overrides=overrides, progress=False)
    out = tmp_path / "out"
    assert main(["run", str(HOVER), "--out", str(out), "--no-progress", *[a for o in overrides for a in ("--set", o)]]) == 0
    labels, rows = read_series(out)
    assert labels[1:] == in_memory.labels
    assert rows.shape == in_memory.rows.shape == (201, len(labels))  # recorded every 10 ms
    assert rows.tobytes() == in_memory.rows.tobytes()


@pytest.mark.parametrize("every", [1, 3])
def test_recording_interval_and_block_boundaries(write_scenario, tmp_path, monkeypatch, every):
    monkeypatch.setattr(Recorder, "BLOCK_ROWS", 5)
    path = write_scenario(LONG.replace("stop_time: 60.0", "stop_time: 0.5") +
                          f"record:\n  interval: {every * 0.001}\n")
    in_memory = run_scenario(path, write=False, progress=False)
    streamed = run_scenario(path, out=tmp_path / "out", isolate=True, progress=False)
    assert streamed.outcome.status == "completed"
    assert len(streamed.rows) == 500 // every + 1
    assert streamed.rows.tobytes() == in_memory.rows.tobytes()
