"""Every script in examples/ and the quickstart notebook run, and do what they say they do."""
import json
import math
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import orchestrator

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
NOTEBOOK = EXAMPLES / "quickstart.ipynb"
STOP_TIME = 8.0  # s: the hover has come within a few cm of its point by then (Figure 3.3)
MASS, G = 1.6, 9.8  # Table 3.1, and the g of the Section 3.4 scenario
K1, K2 = 0.9, 0.8  # Table 3.3
SCRIPTS = ["01_run_scenario.py", "02_compare_gains.py", "03_delay_margin.py", "04_plot_signals.py",
           "05_read_results.py"]


def _linear_delay_margin(k1: float, k2: float) -> float:
    """Delay margin of (3.6) inside both saturations' linear regions: u = -(k1 k2 e + (k1 + k2) e'), the measured
    e and e' delayed by D, so s^2 + (b + a s) e^(-sD) = 0 with a = k1 + k2, b = k1 k2. On the imaginary axis
    |b + a j w| = w^2 and the phase atan(a w / b) = w D."""
    a, b = k1 + k2, k1 * k2
    w = math.sqrt((a * a + math.sqrt(a ** 4 + 4 * b * b)) / 2)
    return math.atan2(a * w, b) / w


def test_the_linear_margin_is_the_one_chapter_5_gives_for_k1_k2_1():
    # scenarios/campaigns/chapter5_hover_margin.yaml: s^2 + (2 s + 1) e^(-sD) = 0 crosses at D = 0.6474 s
    assert _linear_delay_margin(1.0, 1.0) == pytest.approx(0.6474, abs=5e-5)


def _launch(script: str, *args: str, cwd: Path, stop_time: float | None = STOP_TIME) -> subprocess.CompletedProcess:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    env.pop("QCS_EXAMPLE_STOP_TIME", None)
    if stop_time is not None:
        env["QCS_EXAMPLE_STOP_TIME"] = str(stop_time)
    return subprocess.run([sys.executable, str(EXAMPLES / script), *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=600)


def _run(script: str, *args: str, cwd: Path, stop_time: float | None = STOP_TIME) -> str:
    done = _launch(script, *args, cwd=cwd, stop_time=stop_time)
    assert done.returncode == 0, f"{script} exited {done.returncode}:\n{done.stdout}\n{done.stderr}"
    return done.stdout


def _series(folder: Path) -> dict[str, np.ndarray]:
    with open(folder / "timeseries.csv", encoding="utf-8") as handle:
        header = handle.readline().strip().split(",")
    data = np.loadtxt(folder / "timeseries.csv", delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, i] for i, name in enumerate(header)}


def _distance(series: dict[str, np.ndarray]) -> np.ndarray:
    return np.sqrt(sum((series[f"plant.p[{i}]"] - series[f"ref.p_d[{i}]"]) ** 2 for i in (1, 2, 3)))


def _png(path: Path) -> bool:
    return path.is_file() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def hover_folder(tmp_path_factory) -> tuple[Path, str]:
    cwd = tmp_path_factory.mktemp("example_01")
    return cwd / "results" / "examples" / "01_hover", _run("01_run_scenario.py", cwd=cwd)


def test_every_script_has_a_test():
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == SCRIPTS


def test_the_examples_index_links_every_example_file():
    linked = re.findall(r"\]\(([^)]+)\)", (EXAMPLES / "README.md").read_text(encoding="utf-8"))
    shipped = sorted(p.name for p in EXAMPLES.iterdir() if p.suffix in (".py", ".ipynb", ".yaml"))
    assert sorted(linked) == shipped


def test_01_runs_the_hover_into_a_results_folder(hover_folder):
    folder, output = hover_folder
    assert {"summary.json", "timeseries.csv"} <= {p.name for p in folder.iterdir()}
    series = _series(folder)
    assert series["time"][-1] == STOP_TIME
    end_error = _distance(series)[-1]
    assert end_error < 0.05  # 1.47 m away at the start
    printed = float(re.search(r"final error (\S+) m", output).group(1))
    assert printed == pytest.approx(end_error, rel=1e-2)
    assert "status completed" in output


def test_01_leaves_a_folder_of_the_users_alone(tmp_path):
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("my notes")
    done = _launch("01_run_scenario.py", "mine", cwd=tmp_path)
    assert done.returncode == 2
    assert done.stderr.startswith("error: ") and "mine" in done.stderr and "Traceback" not in done.stderr
    assert [p.name for p in (tmp_path / "mine").iterdir()] == ["notes.txt"]
    assert (tmp_path / "mine" / "notes.txt").read_text() == "my notes"


def test_02_compares_two_gains_in_overlay_figures(tmp_path):
    _run("02_compare_gains.py", "cmp", cwd=tmp_path)
    overlay = tmp_path / "cmp" / "overlay"
    assert sorted(p.name for p in overlay.iterdir()) == ["positions.png", "tracking_error.png"]
    assert all(_png(p) for p in overlay.iterdir())
    stiff, soft = _series(tmp_path / "cmp" / "k1_0.9"), _series(tmp_path / "cmp" / "k1_0.5")
    # in the linear region the poles of (3.6) are -k1 and -k2: the slowest is 0.8 with k1 = 0.9 and 0.5 with
    # k1 = 0.5, so the softer loop is farther from the hover point mid-flight and its error decays more slowly
    half = np.searchsorted(stiff["time"], STOP_TIME / 2)
    e_stiff, e_soft = _distance(stiff), _distance(soft)
    assert e_soft[half] > 1.5 * e_stiff[half]

    def rate(e):
        return math.log(e[half] / e[-1]) / (STOP_TIME / 2)
    assert rate(e_soft) < rate(e_stiff)


@pytest.mark.slow
def test_03_finds_the_delay_margin_of_the_lossy_vicon_hover(tmp_path):
    output = _run("03_delay_margin.py", "margin", cwd=tmp_path, stop_time=None)
    found = re.search(r"status found, margin (\S+) s, bracket (\S+) \.\. (\S+) s", output)
    assert found, output
    margin, low, high = (float(x) for x in found.groups())
    assert low == margin and 0 < high - low <= 0.01  # the campaign's tolerance
    # the linear-region margin ignores the inner loop, the motor lag and the lost packets, which all cost margin
    linear = _linear_delay_margin(K1, K2)
    assert 0.5 * linear < margin < linear
    assert (tmp_path / "margin" / "report" / "margins.md").is_file()


def test_04_plots_height_and_thrust(tmp_path):
    output = _run("04_plot_signals.py", "figure.png", cwd=tmp_path)
    assert _png(tmp_path / "figure.png")
    thrust = float(re.search(r"final thrust (\S+) N", output).group(1))
    assert thrust == pytest.approx(MASS * G, rel=0.01)  # hovering: the thrust carries the weight


def test_05_reads_a_results_folder(hover_folder, tmp_path):
    folder, _ = hover_folder
    output = _run("05_read_results.py", str(folder), cwd=tmp_path)
    series = _series(folder)
    assert f"{len(series['time'])} rows of {len(series)} columns" in output
    printed = json.loads(re.search(r"p = (\[.*\]) m", output).group(1))
    assert printed == [float(series[f"plant.p[{i}]"][-1]) for i in (1, 2, 3)]
    summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    assert summary["scenario"]["sha256"][:12] in output and "completed at t = 8.0 s" in output


def _notebook() -> dict:
    return json.loads(NOTEBOOK.read_text(encoding="utf-8"))


def test_the_notebook_is_committed_without_outputs():
    code = [c for c in _notebook()["cells"] if c["cell_type"] == "code"]
    assert code and all(c["outputs"] == [] and c["execution_count"] is None for c in code)


@pytest.mark.slow
def test_the_notebook_runs_the_quickstart(tmp_path, monkeypatch):
    # the notebook runs from examples/ with the scenarios beside it, as in the repository
    shutil.copytree(EXAMPLES, tmp_path / "examples", ignore=shutil.ignore_patterns("results", "__pycache__"))
    shutil.copytree(ROOT / "scenarios", tmp_path / "scenarios")
    monkeypatch.chdir(tmp_path / "examples")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    namespace = {"__name__": "__main__"}
    for i, cell in enumerate(c for c in _notebook()["cells"] if c["cell_type"] == "code"):
        exec(compile("".join(cell["source"]), f"quickstart.ipynb, code cell {i + 1}", "exec"), namespace)
    import matplotlib.pyplot as plt
    plt.close("all")

    hover, soft, lossy, row = (namespace[k] for k in ("hover", "soft", "lossy", "row"))
    assert hover.ok and soft.ok and lossy.ok
    distance = namespace["distance_to_reference"]
    assert distance(soft)[-1] > distance(hover)[-1]
    assert 0.07 < lossy.summary["links"][0]["loss_rate"] < 0.13  # the file asks for 10 %
    assert 0.5 * _linear_delay_margin(K1, K2) < row["margin_s"] < _linear_delay_margin(K1, K2)
    assert (tmp_path / "results" / "campaigns" / "hover_lossy_vicon_margin" / "report" / "margins.md").is_file()
