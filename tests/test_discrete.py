"""Integer and Boolean variables in the master: connected (same type at both ends), delayed, recorded, with
initial and start values (issue 12 §2)."""
import json
from pathlib import Path

import numpy as np
import pytest

from orchestrator.cli import main
from orchestrator.engine.results import read_series
from orchestrator.engine.simulation import run_scenario
from tests.helpers import run_cli

ROOT = Path(__file__).resolve().parent.parent
PROBE = ROOT / "tests" / "fmu_sources" / "discrete_probe_fmu.py"


@pytest.fixture(scope="module")
def discrete_fmu(fmu_cache):
    from orchestrator.fmi.build import build_fmu

    return build_fmu(PROBE).path


def _scenario(fmu, algorithm="gauss-seidel", delay=0.03, initial="", extra=""):
    return f"""
stop_time: 0.2
base_step: 0.01
algorithm: {algorithm}
components:
  a: {{fmu: {fmu}, start: {{n_in: 5}}}}
  b: {{fmu: {fmu}, parameters: {{offset: 100}}}}
connections:
  - {{from: a.steps, to: b.n_in, delay: {delay}{initial}}}
  - {{from: a.parity, to: b.b_in, delay: {delay}}}
{extra}"""


@pytest.mark.parametrize("algorithm, lag", [("gauss-seidel", 0), ("jacobi", 1)])
def test_integer_and_boolean_through_a_delay(write_scenario, discrete_fmu, algorithm, lag):
    result = run_scenario(write_scenario(_scenario(discrete_fmu, algorithm)), write=False)
    assert result.outcome.status == "completed"
    labels = result.labels
    # record: all takes every Integer and Boolean output
    assert {"a.n_out", "a.b_out", "a.steps", "a.parity", "b.n_out", "b.b_out"} <= set(labels)
    k = np.arange(len(result.rows))
    steps = result.column("a.steps")
    assert np.array_equal(steps, k)  # a counts its steps
    assert np.array_equal(result.column("a.n_out"), np.full(len(k), 6.0))  # start value n_in = 5, + offset 1
    assert np.array_equal(result.column("a.parity"), (k % 2).astype(float))
    # b sees a's count 3 steps (0.03 s) late, plus the algorithm's lag on a feedthrough input; before the first
    # sample arrives it has the source's output after initialization (0)
    seen = np.maximum(k - 3 - lag, 0)
    assert np.array_equal(result.column("b.n_out"), seen + 100)
    assert np.array_equal(result.column("b.b_out"), 1.0 - (seen % 2))


def test_integer_initial_value_and_the_csv(write_scenario, discrete_fmu, tmp_path):
    path = write_scenario(_scenario(discrete_fmu, initial=", initial: 40"))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    labels, rows = read_series(out)
    n_out = rows[:, labels.index("b.n_out")]
    # until t = D = 0.03 s the input has the connection's initial value; then a's count from t = 0 on
    assert n_out[:6].tolist() == [140.0, 140.0, 140.0, 100.0, 101.0, 102.0]
    text = (out / "timeseries.csv").read_text().splitlines()
    assert text[6].split(",")[labels.index("b.n_out")] == "102"  # integers are written as integers


@pytest.mark.parametrize("connection, expected", [
    ("{from: a.steps, to: b.b_in}", "a.steps is Integer and b.b_in is Boolean: only variables of the same type"),
    ("{from: a.parity, to: b.n_in}", "a.parity is Boolean and b.n_in is Integer"),
    ("{from: a.steps, to: b.n_in, delay: 0.02, initial: 2.5}", "expected an integer for Integer variable 'n_in', "
                                                               "got 2.5"),
    ("{from: a.parity, to: b.b_in, delay: 0.02, initial: 3.0}", "expected true or false for Boolean variable "
                                                                "'b_in', got 3.0"),
])
def test_type_errors_are_exit_2(write_scenario, discrete_fmu, capsys, connection, expected):
    path = write_scenario(f"""
stop_time: 0.1
base_step: 0.01
components:
  a: {{fmu: {discrete_fmu}}}
  b: {{fmu: {discrete_fmu}}}
connections:
  - {connection}
""")
    assert main(["run", str(path), "--out", str(path.parent / "o")]) == 2
    err = capsys.readouterr().err
    assert expected in err and "Traceback" not in err


def test_recording_an_integer_input_is_refused(write_scenario, discrete_fmu, capsys):
    path = write_scenario(_scenario(discrete_fmu, extra="record:\n  variables: [b.n_in]\n"))
    assert main(["run", str(path), "--out", str(path.parent / "o")]) == 2
    assert "b.n_in is an Integer input; Real variables and Integer/Boolean outputs are recorded" in \
        capsys.readouterr().err


def test_a_slow_state_component_publishes_integers_when_its_step_ends(write_scenario, discrete_fmu):
    """Step 0.03 s with no feedthrough: its outputs are states at the end of its step, seen from t_(k+3) on."""
    path = write_scenario(f"""
stop_time: 0.2
base_step: 0.01
components:
  a: {{fmu: {discrete_fmu}, step: 0.03, direct_feedthrough: false}}
  b: {{fmu: {discrete_fmu}, parameters: {{offset: 100}}}}
connections:
  - {{from: a.steps, to: b.n_in}}
""")
    result = run_scenario(path, write=False)
    k = np.arange(len(result.rows))
    assert np.array_equal(result.column("a.steps"), k // 3)
    assert np.array_equal(result.column("a.parity"), ((k // 3) % 2).astype(float))
    # b's input does not change within a's step (the hold), and feeds straight through under Gauss-Seidel
    assert np.array_equal(result.column("b.n_out"), (k // 3) + 100)


COUNTER = ROOT / "tests" / "fmu_sources" / "counter"


@pytest.fixture(scope="module")
def counter_fmu(fmu_cache):
    from orchestrator.fmi.build import build_fmu

    return build_fmu(COUNTER).path


def test_an_fmu_that_asks_to_terminate_ends_the_run_normally(write_scenario, counter_fmu, discrete_fmu, tmp_path):
    """The native Counter returns fmi2Discard with fmi2Terminated at count = stop_at; its count also reaches a
    probe through a delayed Integer connection, and its odd flag a Boolean one."""
    path = write_scenario(f"""
stop_time: 1.0
base_step: 0.01
components:
  counter: {{fmu: {counter_fmu}, parameters: {{stop_at: 25}}, start: {{increment: 2}}}}
  probe: {{fmu: {discrete_fmu}, parameters: {{offset: 0}}}}
connections:
  - {{from: counter.count, to: probe.n_in, delay: 0.05, initial: -1}}
  - {{from: counter.odd, to: probe.b_in}}
""")
    out = tmp_path / "out"
    res = run_cli("run", str(path), "--out", str(out))
    assert res.returncode == 0, res.stderr
    assert "counter asked to end the simulation (fmi2Terminated) in the step from t = 0.12 s" in res.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"]["status"] == "terminated" and summary["outcome"]["terminated_by"] == "counter"
    labels, rows = read_series(out)
    count = rows[:, labels.index("counter.count")]
    k = np.arange(len(rows))
    # count += 2 every step; the step that would reach 26 >= 25 asks to stop: the run ends at t = 0.12 s
    assert rows[-1, 0] == pytest.approx(0.12) and np.array_equal(count, 2 * k)
    assert np.array_equal(rows[:, labels.index("counter.odd")], np.zeros(len(k)))
    n_out = rows[:, labels.index("probe.n_out")]
    assert np.array_equal(n_out, np.where(k < 5, -1, 2 * (k - 5)))  # 5 steps late, the initial before
    assert np.array_equal(rows[:, labels.index("probe.b_out")], np.ones(len(k)))
