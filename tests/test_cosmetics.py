"""What a user sees: the `orchestrator fmus` columns and start values, event labels and the deviation zoom in the
figures (asserted on the matplotlib artists), and the message of an interrupted run."""
import json
import os
import re
import signal
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from orchestrator.analysis import plots  # noqa: E402
from orchestrator.fmi.build import builtin_components, builtin_fmu_path  # noqa: E402
from orchestrator.cli import main  # noqa: E402
from tests.helpers import wait_until  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
TYPES = ("Real", "Integer", "Boolean", "String", "Enumeration")


# ------------------------------------------------------------------------------------------ orchestrator fmus
def _sections(out: str) -> dict[str, list[str]]:
    """The variable rows of each FMU in the text listing."""
    sections: dict[str, list[str]] = {}
    name = None
    for line in out.splitlines():
        if not line.startswith(" "):
            name = line.split()[0]
            sections[name] = []
        elif line.startswith("    "):
            sections[name].append(line)
    return sections


def test_fmus_columns_line_up_with_long_names(capsys):
    assert main(["fmus"]) == 0
    sections = _sections(capsys.readouterr().out)
    assert set(sections) == set(builtin_components())
    longest = max(len(row.split()[0]) for rows in sections.values() for row in rows)
    assert longest >= 20  # rotor_speed_cmd[1..4], thrust_coefficient ...: longer than the old 14-column field
    for name, rows in sections.items():
        type_columns = {re.search(r"\S+\s+(" + "|".join(TYPES) + r")\s", row).start(1) for row in rows}
        assert len(type_columns) == 1, (name, type_columns)
        described = {re.match(r"(\s+\S+\s+\S+\s+(= \S+\s+)?)", row).end() for row in rows}
        assert len(described) == 1, (name, described)  # the descriptions start in one column too


def _xml_starts(fmu: Path) -> dict[str, str]:
    root = ET.fromstring(zipfile.ZipFile(fmu).read("modelDescription.xml"))
    return {sv.get("name"): child.get("start") for sv in root.iter("ScalarVariable") for child in sv
            if child.tag == "Real" and child.get("start") is not None}


def test_fmus_prints_the_shortest_text_of_each_real_start_value(capsys):
    """pythonfmu writes 16 significant digits (9.800000000000001); the listing prints the shortest text that reads
    back as the same float64 (FMI 2.0 Real is a C double): 9.8."""
    assert main(["fmus", "QuadrotorPlant"]) == 0
    out = capsys.readouterr().out
    assert re.search(r"^\s+g\s+Real\s+= 9\.8\s", out, re.MULTILINE)
    assert "9.800000000000001" not in out
    xml = _xml_starts(builtin_fmu_path("QuadrotorPlant"))
    assert xml["g"] == "9.800000000000001"  # what the model description holds: else this test shows nothing
    assert main(["fmus", "--json"]) == 0
    listing = json.loads(capsys.readouterr().out)
    for name, info in listing.items():
        if info["path"] is None:
            continue
        xml = _xml_starts(Path(info["path"]))
        for v in info["variables"]:
            if v["type"] == "Real" and v["start"] is not None:
                assert float(v["start"]) == float(xml[v["name"]]), (name, v["name"])  # the same double
                assert v["start"] == repr(float(xml[v["name"]])).removesuffix(".0"), (name, v["name"])


# ------------------------------------------------------------------------------------------ figures
def _folder_with_events(tmp_path: Path, events) -> Path:
    from tests.test_plots import write_results

    folder, _, _ = write_results(tmp_path / "r")
    (folder / "events.csv").write_text("time,step,event,description,actions\n" + "".join(
        f"{t},{int(t * 1000)},{i},{text},set\n" for i, (t, text) in enumerate(events)))
    return folder


@pytest.mark.parametrize("figure", ["positions", "thrust", "euler_angles"])
def test_event_labels_stay_in_the_plot_clear_of_each_other_and_the_legend(tmp_path, figure):
    events = [(2.0, "wind gust starts"), (2.04, "Vicon link degraded to 100 Hz"), (2.08, "sensor bias on p"),
              (2.12, "gust ends"), (9.96, "a late event just before the end of the run")]
    folder = _folder_with_events(tmp_path, events)
    with plots._style():
        fig = plots.make_figures(folder, only=[figure])[figure]
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        top = fig.axes[0]
        labels = [t for t in top.texts if t.get_text() in dict(events).values()]
        assert len(labels) == len(events)
        boxes = [t.get_window_extent(renderer) for t in labels]
        frame = top.get_window_extent(renderer)
        legend = top.get_legend()
        legend_box = legend.get_window_extent(renderer) if legend is not None else None
    for i, box in enumerate(boxes):
        assert frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 and box.y1 <= frame.y1, \
            labels[i].get_text()
        for other in boxes[i + 1:]:
            assert not box.overlaps(other)
        if legend_box is not None:
            assert not box.overlaps(legend_box), labels[i].get_text()
    # a backing the curves and the other events' lines do not run through
    assert all(t.get_bbox_patch() is not None and t.get_bbox_patch().get_facecolor()[:3] == (1.0, 1.0, 1.0)
               for t in labels)


def _small_hover(folder: Path) -> Path:
    """A hover that arrives from 1.4 m away and stays within about 6 mm of the point (the Section 3.4 hover's
    0.0057 m): millimetre ticks in the zoom."""
    folder.mkdir(parents=True)
    t = np.round(np.arange(0.0, 20.0 + 1e-9, 0.02), 10)
    decay = np.exp(-0.9 * t)
    p = [-decay + 0.004 * np.sin(2.1 * t), -decay + 0.004 * np.cos(1.7 * t), -1.2 + 0.4 * decay]
    cols = {**{f"plant.p[{i + 1}]": x for i, x in enumerate(p)},
            **{f"ref.p_d[{i + 1}]": x for i, x in enumerate([0 * t, 0 * t, -1.2 + 0 * t])}}
    np.savetxt(folder / "timeseries.csv", np.column_stack([t, *cols.values()]), delimiter=",",
               header=",".join(["time", *cols]), comments="", fmt="%.17g")
    (folder / "summary.json").write_text(json.dumps({
        "scenario": {"name": "small-hover"}, "outcome": {"status": "completed", "reason": "", "time_s": 20.0},
        "components": {"plant": {"model_identifier": "QuadrotorPlant", "fmu": "QuadrotorPlant.fmu"},
                       "ref": {"model_identifier": "Reference", "fmu": "Reference.fmu"}}}))
    return folder


def _tick_boxes(axis, renderer):
    return [label.get_window_extent(renderer) for label in axis.get_ticklabels()
            if label.get_visible() and label.get_text()]


def test_a_millimetre_deviation_circle_is_readable(tmp_path):
    folder = _small_hover(tmp_path / "r")
    with plots._style():
        fig = plots.make_figures(folder, only=["plane_p1p2"])["plane_p1p2"]
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        main_axes = fig.axes[0]
        circle = next(line for line in main_axes.get_lines() if line.get_label().startswith("max deviation"))
        r = float(np.max(np.hypot(circle.get_xdata(), circle.get_ydata())))
        assert 0.004 < r < 0.008
        assert 2 * r / np.ptp(main_axes.get_xlim()) < 0.01  # invisible in the main axes: the zoom must show it
        (inset,) = [ax for ax in main_axes.child_axes if ax.get_label() == plots.ZOOM_LABEL]
        assert 2 * r / np.ptp(inset.get_xlim()) > 0.5 and 2 * r / np.ptp(inset.get_ylim()) > 0.5
        for axis in (inset.xaxis, inset.yaxis):
            boxes = _tick_boxes(axis, renderer)
            assert len(boxes) >= 2
            for i, box in enumerate(boxes):
                for other in boxes[i + 1:]:
                    assert not box.overlaps(other), [t.get_text() for t in axis.get_ticklabels()]


# ------------------------------------------------------------------------------------------ an interrupted run
def test_an_interrupted_run_says_so_in_one_phrase(tmp_path):
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "run",
                             str(ROOT / "scenarios" / "validation" / "scalar_delay_stable.yaml"), "--set",
                             "stop_time=1e6", "--out", str(out), "--no-progress"], stderr=subprocess.PIPE,
                            stdout=subprocess.PIPE, text=True, env=os.environ.copy())
    try:
        assert wait_until(lambda: _size(out / "timeseries.csv") > 20_000 or proc.poll() is not None, 120)
        assert proc.poll() is None, proc.communicate()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 130, err
    assert "orchestrator run: interrupted by SIGINT" in err
    assert "interrupted: interrupted" not in err and "Traceback" not in err


def _size(path: Path) -> int:
    try:
        return path.stat().st_size
    except FileNotFoundError:
        return 0


# ------------------------------------------------------------------------------------------ a closed pipe
def test_output_into_a_pipe_closed_early_ends_quietly():
    """`orchestrator fmus --json | head -1`: the listing (hundreds of kB, more than a pipe holds) meets a closed
    pipe; the command ends as a process killed by SIGPIPE would (141), without a traceback."""
    proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "fmus", "--json"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=os.environ.copy())
    try:
        assert proc.stdout.readline().strip() == "{"
        proc.stdout.close()
        err = proc.stderr.read()
        proc.wait(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 141, err
    assert err == ""
