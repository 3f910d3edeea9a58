"""Inputs from a CSV table in the FMI cross-check layout (issue 12 §2): interpolation, hold, events, errors."""
from pathlib import Path

import numpy as np
import pytest

from orchestrator.cli import main
from orchestrator.scenario.input_table import read_input_table
from orchestrator.engine.simulation import run_scenario

ROOT = Path(__file__).resolve().parent.parent
DISCRETE = ROOT / "tests" / "fmu_sources" / "discrete_probe_fmu.py"

TABLE = """time,"u[1]",u[2]
0.0,0.0,10.0
0.1,1.0,10.0
0.1,5.0,20.0
0.3,7.0,20.0
"""


def _probe_scenario(probe_fmu, table="probe_in.csv", algorithm="gauss-seidel"):
    return f"""
stop_time: 0.5
base_step: 0.01
algorithm: {algorithm}
components:
  probe:
    fmu: {probe_fmu}
    inputs_from: {table}
record:
  variables: ["probe.y[1]", "probe.y[2]", "probe.u[3]"]
"""


def _expected(t: float) -> tuple[float, float]:
    """The table by hand: u[1] interpolated (an event at 0.1 s: 1 before, 5 from then on), u[2] as well."""
    if t < 0.1:
        return 10 * t, 10.0
    if t < 0.3:
        return 5 + 10 * (t - 0.1), 20.0
    return 7.0, 20.0


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_probe_sees_the_table_at_the_start_of_each_step(write_scenario, probe_fmu, tmp_path, algorithm):
    path = write_scenario(_probe_scenario(probe_fmu, algorithm=algorithm))
    (path.parent / "probe_in.csv").write_text(TABLE)
    result = run_scenario(path, write=False)
    assert result.outcome.status == "completed"
    t = result.time
    y1, y2 = result.column("probe.y[1]"), result.column("probe.y[2]")
    # the probe echoes u as set before its step: the row at t_(k+1) holds the table at t_k, under both algorithms
    for k in range(len(t) - 1):
        e1, e2 = _expected(t[k])
        assert y1[k + 1] == pytest.approx(e1, abs=1e-12) and y2[k + 1] == e2
    assert y1[0] == 0.0 and y2[0] == 10.0  # set in Initialization Mode: the table at t0
    assert np.isnan(result.column("probe.u[3]")).sum() == 0  # a column the table does not have keeps its start


def test_integer_and_boolean_columns_are_held(write_scenario, tmp_path):
    from orchestrator.fmi.build import build_fmu

    fmu = build_fmu(DISCRETE).path
    path = write_scenario(f"""
stop_time: 0.1
base_step: 0.01
components:
  d: {{fmu: {fmu}, inputs_from: d_in.csv, parameters: {{offset: 0}}}}
""")
    (path.parent / "d_in.csv").write_text("time,n_in,b_in\n0,1,0\n0.035,4,1\n0.06,9,0\n")
    result = run_scenario(path, write=False)
    n_out, b_out = result.column("d.n_out"), result.column("d.b_out")
    # row k+1 holds the inputs at t_k: 1 until 0.03, 4 from 0.04, 9 from 0.06 (no interpolation)
    assert n_out.tolist() == [1, 1, 1, 1, 1, 4, 4, 9, 9, 9, 9]
    assert b_out.tolist() == [1, 1, 1, 1, 1, 0, 0, 1, 1, 1, 1]


@pytest.mark.parametrize("table, expected", [
    ("t,u[1]\n0,1\n", "the first column must be 'time'"),
    ("time,v[1]\n0,1\n", "column 'v[1]' is not an input of the component"),
    ("time,u[1]\n0.2,1\n0.1,2\n", "the time column must be finite and non-decreasing"),
    ("time,u[1]\n0,abc\n", "is not a CSV table of numbers"),
    ("time\n0\n", "the table has a time column but no input columns"),
])
def test_bad_tables(write_scenario, probe_fmu, capsys, table, expected):
    path = write_scenario(_probe_scenario(probe_fmu))
    (path.parent / "probe_in.csv").write_text(table)
    assert main(["run", str(path), "--out", str(path.parent / "o")]) == 2
    err = capsys.readouterr().err
    assert "components.probe.inputs_from" in err and expected in err and "Traceback" not in err


def test_an_input_from_a_table_and_a_connection_is_refused(write_scenario, probe_fmu, capsys):
    path = write_scenario(f"""
stop_time: 0.5
base_step: 0.01
components:
  probe: {{fmu: {probe_fmu}, inputs_from: probe_in.csv}}
  src: {{fmu: SignalSource}}
connections:
  - {{from: src.y, to: "probe.u[1]"}}
""")
    (path.parent / "probe_in.csv").write_text(TABLE)
    assert main(["run", str(path), "--out", str(path.parent / "o")]) == 2
    assert "input probe.u[1] is already driven by its inputs_from table probe_in.csv" in capsys.readouterr().err


def test_read_input_table_unit(tmp_path, probe_fmu):
    from orchestrator.fmi.fmu import load_model

    model = load_model(probe_fmu)
    csv = tmp_path / "t.csv"
    csv.write_text(TABLE)
    table = read_input_table(csv, {v.name: v for v in model.by_causality("input")})
    assert table.at(-1.0).tolist() == [0.0, 10.0]  # before the first row: the first row
    assert table.at(0.05).tolist() == pytest.approx([0.5, 10.0])
    assert table.at(0.1).tolist() == [5.0, 20.0]  # at an event: the value after it
    assert table.at(0.2).tolist() == pytest.approx([6.0, 20.0])
    assert table.at(9.0).tolist() == [7.0, 20.0]  # after the last row: held


def test_cross_check_style_delay_line_from_in_csv_matches_ref_csv(write_scenario, tmp_path):
    """The FMI cross-check way: the native DelayLine driven from DelayLine_in.csv, its result compared with
    DelayLine_ref.csv by fmpy's own validation (the reference is u(t - D), written independently here)."""
    from fmpy.util import read_csv, validate_result

    delay, stop = 0.25, 2.0
    t_in = np.round(np.arange(0.0, stop + 1e-9, 0.05), 10)
    u1 = np.sin(2 * np.pi * t_in)
    u2 = np.where(t_in < 1.0, 1.0, -1.0)  # a step: the cross-check's repeated time stamp at t = 1
    lines = ["time,u[1],u[2]"]
    for t, a, b in zip(t_in, u1, u2):
        if t == 1.0:
            lines.append(f"1.0,{np.sin(2 * np.pi):.17g},1.0")  # the value before the event ...
        lines.append(f"{t:.17g},{a:.17g},{b:.17g}")  # ... and after it
    (tmp_path / "DelayLine_in.csv").write_text("\n".join(lines) + "\n")
    path = tmp_path / "delay_line.yaml"
    path.write_text(f"""
stop_time: {stop}
base_step: 0.01
components:
  dl:
    fmu: DelayLine
    parameters: {{n: 2, delay: {delay}}}
    inputs_from: DelayLine_in.csv
record:
  variables: ["dl.y[1]", "dl.y[2]"]
""")
    result = run_scenario(path, write=False)
    assert result.outcome.status == "completed"

    def u_at(t):  # the input table as the cross-check defines it: linear in between, the later value at events
        return np.interp(t, t_in, u1), (1.0 if t < 1.0 else -1.0)

    t_ref = np.round(np.arange(0.0, stop + 1e-9, 0.02), 10)
    ref_rows = [(t, *u_at(max(t - delay, 0.0))) for t in t_ref]
    (tmp_path / "DelayLine_ref.csv").write_text("time,y[1],y[2]\n" + "".join(
        f"{t:.17g},{a:.17g},{b:.17g}\n" for t, a, b in ref_rows))
    reference = read_csv(tmp_path / "DelayLine_ref.csv")
    res = np.rec.fromarrays([result.time, result.column("dl.y[1]"), result.column("dl.y[2]")],
                            names=["time", "y[1]", "y[2]"])
    assert validate_result(res, reference) == 0  # no outliers beyond fmpy's tolerance band
    # and exactly on the grid: y(t_k) = u(t_k - D)
    k = np.arange(len(result.time))
    d = round(delay / 0.01)
    expect = np.array([u_at(result.time[max(i - d, 0)])[0] for i in k])
    assert np.allclose(result.column("dl.y[1]"), expect, rtol=0, atol=1e-15)
