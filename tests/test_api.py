"""The Python API (import orchestrator): the same runs as the CLI, in memory unless asked, and the
tutorial's example as written."""
import json
import re
from pathlib import Path

import numpy as np
import pytest

import orchestrator
from orchestrator.cli import main
from orchestrator.engine.results import read_series

ROOT = Path(__file__).resolve().parent.parent
HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"

SCALAR = {
    "stop_time": 3.0, "base_step": 0.01,
    "components": {
        "plant": {"fmu": "LinearStateSpace", "direct_feedthrough": False,
                  "parameters": {"A": [[-1.0]], "B": [[1.0]], "C": [[1.0]], "x0": [1.0]}},
        "ctrl": {"fmu": "GainSum", "parameters": {"K": [[-2.0]]}},
    },
    "connections": [{"from": "plant.y[1]", "to": "ctrl.u[1]"},
                    {"from": "ctrl.y[1]", "to": "plant.u[1]", "delay": 1.0}],
    "record": {"variables": ["plant.x[1]"]},
}


def test_run_keeps_results_in_memory_and_matches_the_cli(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = orchestrator.run(HOVER, set={"stop_time": 2.0})
    assert result.ok and result.out_dir is None
    assert list(tmp_path.iterdir()) == []  # nothing written
    out = tmp_path / "cli"
    assert main(["run", str(HOVER), "--out", str(out), "--set", "stop_time=2.0"]) == 0
    labels, rows = read_series(out)
    assert labels[1:] == result.labels
    assert rows.tobytes() == result.rows.tobytes()
    assert np.array_equal(result["plant.p[3]"], rows[:, labels.index("plant.p[3]")])
    assert result.time[-1] == 2.0
    # the summary names the overrides, like the CLI's
    assert result.summary["scenario"]["overrides"] == ["stop_time=2.0"]
    assert json.loads((out / "summary.json").read_text())["scenario"]["sha256"] == result.summary["scenario"]["sha256"]


def test_run_a_mapping_with_overrides(tmp_path):
    result = orchestrator.run(SCALAR, set={"ctrl.K": [[-1.0]]})
    # x' = -x + u, u(t) = -x(t - 1); until t = 1 the delayed input holds the controller's initial output -x(0):
    # x' = -x - 1, x(0) = 1, so x(1) = 2/e - 1
    assert result["plant.x[1]"][100] == pytest.approx(2 / np.e - 1, rel=1e-9)
    assert SCALAR["components"]["ctrl"]["parameters"]["K"] == [[-2.0]]  # the caller's mapping is not changed
    strings = orchestrator.run(SCALAR, set=["ctrl.K=[[-1.0]]"])
    assert strings.rows.tobytes() == result.rows.tobytes()


def test_bad_input_raises_the_cli_message():
    with pytest.raises(orchestrator.UserError, match=r"has no variable 'KK\[1,1\]'"):
        orchestrator.run(SCALAR, set={"ctrl.KK": [[1.0]]})
    with pytest.raises(orchestrator.UserError, match="stop_time: Input should be greater than 0"):
        orchestrator.run(SCALAR, set={"stop_time": -1})
    result = orchestrator.run(SCALAR)
    with pytest.raises(KeyError, match=r"'plant.x\[2\]' was not recorded \(did you mean 'plant.x\[1\]'"):
        result["plant.x[2]"]


def test_out_streams_the_folder_the_cli_writes(tmp_path):
    result = orchestrator.run(SCALAR, out=tmp_path / "r")
    assert result.ok and (tmp_path / "r" / "timeseries.csv").exists()
    assert json.loads((tmp_path / "r" / "summary.json").read_text())["outcome"]["status"] == "completed"
    in_memory = orchestrator.run(SCALAR)
    assert result.rows.tobytes() == in_memory.rows.tobytes()
    saved = in_memory.save(tmp_path / "saved")
    assert read_series(saved)[1].tobytes() == in_memory.rows.tobytes()


def test_frame_and_figures(tmp_path):
    result = orchestrator.run(HOVER, set={"stop_time": 1.0})
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(orchestrator.UserError, match="needs pandas"):
            result.frame()
    else:
        frame = result.frame()
        assert frame.index.name == "time" and np.array_equal(frame["plant.p[1]"].to_numpy(), result["plant.p[1]"])
    figures = result.figures(only=["positions", "thrust"])
    assert sorted(figures) == ["positions", "thrust"]
    assert figures["positions"].axes  # a drawn matplotlib figure
    files = result.plot(tmp_path / "plots", only=["positions"])
    assert [f.name for f in files] == ["positions.png"] and files[0].stat().st_size > 1000


def test_the_tutorials_python_example_runs_as_written(tmp_path, monkeypatch):
    page = (ROOT / "docs" / "tutorial" / "first-flight.md").read_text(encoding="utf-8")
    section = page[page.index("## The same from Python"):]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    monkeypatch.chdir(ROOT)
    namespace: dict = {}
    exec(compile(code, "docs/tutorial/first-flight.md (The same from Python)", "exec"), namespace)
    result = namespace["result"]
    assert result.ok and result.time[-1] == 5.0
    assert namespace["distance"][-1] < namespace["distance"][0]  # the hover converges towards p_d
    assert sorted(namespace["figures"]) == ["positions"]
