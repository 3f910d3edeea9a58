"""Overlays of several runs (orchestrator plot --overlay / --compare, plots.make_overlays) and the plot cosmetics
of issues 23 and 24: legends, plotted data equal to the CSV columns, shipped comparison files, event labels
that do not overlap, the m g line, a deviation circle one can see."""
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from orchestrator.analysis import plots  # noqa: E402
from orchestrator.api import compare  # noqa: E402
from orchestrator.cli import main  # noqa: E402
from orchestrator.errors import UserError  # noqa: E402
from orchestrator.engine.results import read_series  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
NO_DELAY = ROOT / "scenarios" / "chapter4" / "section_4_5_1_no_delay.yaml"
COMPARISONS = ROOT / "scenarios" / "comparisons"


def _columns(folder: Path) -> dict[str, np.ndarray]:
    labels, rows = read_series(folder)
    return {label: rows[:, i] for i, label in enumerate(labels)}


def _comparison(tmp_path: Path) -> Path:
    """Two short runs of the no-delay hover, one from another start, labelled and styled (1 s: the flights differ
    from the first step)."""
    text = f"""
name: two-starts
title: two starts
runs:
  - scenario: {NO_DELAY}
    set: {{stop_time: 1.0}}
    label: from -0.8 m
    style: {{color: tab:red, linestyle: "-"}}
  - scenario: {NO_DELAY}
    set: {{stop_time: 1.0, plant.p0: [0.3, -0.2, -0.6]}}
    label: from (0.3, -0.2, -0.6) m
"""
    path = tmp_path / "two.yaml"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("overlay")
    out = tmp / "out"
    files = compare(_comparison(tmp), out=out)
    return tmp, out, files


def _legend_texts(ax) -> list[str]:
    return [t.get_text() for t in ax.get_legend().get_texts()]


def test_compare_runs_the_runs_and_writes_one_png_per_shared_figure(compared):
    _, out, files = compared
    assert sorted(p.name for p in files) == sorted(f"{n}.png" for n in plots.OVERLAY_FIGURES)
    for path in files:
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in out.iterdir() if p.is_dir()) == ["01-from-0.8-m", "02-from-0.3-0.2-0.6-m"]


def test_overlay_legends_carry_the_labels_and_lines_the_csv_columns(compared):
    _, out, _ = compared
    folders = [out / "01-from-0.8-m", out / "02-from-0.3-0.2-0.6-m"]
    labels = ["from -0.8 m", "from (0.3, -0.2, -0.6) m"]
    figures = plots.make_overlays(folders, labels=labels)
    columns = [_columns(f) for f in folders]
    assert not np.allclose(columns[0]["plant.p[1]"], columns[1]["plant.p[1]"])  # two different flights

    ax3d = figures["trajectory_3d"].axes[0]
    lines = {line.get_label(): line for line in ax3d.get_lines()}
    assert set(labels) <= set(_legend_texts(ax3d))
    for label, cols in zip(labels, columns):
        x, y, z = lines[label].get_data_3d()
        np.testing.assert_array_equal(x, cols["plant.p[1]"])
        np.testing.assert_array_equal(y, cols["plant.p[2]"])
        np.testing.assert_array_equal(z, -cols["plant.p[3]"])

    axes = figures["positions"].axes
    assert set(labels) <= set(_legend_texts(axes[0]))
    for i, ax in enumerate(axes):
        lines = {line.get_label(): line for line in ax.get_lines()}
        for label, cols in zip(labels, columns):
            np.testing.assert_array_equal(lines[label].get_xdata(), cols["time"])
            np.testing.assert_array_equal(lines[label].get_ydata(), cols[f"plant.p[{i + 1}]"])

    thrust = {line.get_label(): line for line in figures["thrust"].axes[0].get_lines()}
    for label, cols in zip(labels, columns):
        np.testing.assert_array_equal(thrust[label].get_ydata(), cols["outer.T"])


def test_default_labels_are_the_scenario_names_told_apart_by_overrides(compared):
    _, out, _ = compared
    figures = plots.make_overlays([out / "01-from-0.8-m", out / "02-from-0.3-0.2-0.6-m"], only=["positions"])
    texts = _legend_texts(figures["positions"].axes[0])
    runs = [t for t in texts if t.startswith("section-4.5.1-no-delay")]
    assert len(runs) == 2 and len(set(runs)) == 2
    assert any("plant.p0" in t for t in runs)


def test_compare_reuses_finished_runs_and_reruns_a_changed_one(compared):
    tmp, out, _ = compared
    first = out / "01-from-0.8-m" / "timeseries.csv"
    before = first.stat().st_mtime_ns, first.read_bytes()
    compare(_comparison(tmp), out=out)
    assert (first.stat().st_mtime_ns, first.read_bytes()) == before
    changed = tmp / "changed.yaml"
    changed.write_text(_comparison(tmp).read_text().replace("stop_time: 1.0}", "stop_time: 0.5}", 1))
    compare(changed, out=out)
    assert _columns(out / "01-from-0.8-m")["time"][-1] == pytest.approx(0.5)


def test_cli_overlay_with_labels_and_refusals(compared, tmp_path, capsys):
    _, out, _ = compared
    a, b = out / "01-from-0.8-m", out / "02-from-0.3-0.2-0.6-m"
    target = tmp_path / "ov"
    assert main(["plot", str(a), str(b), "--overlay", "--label", "A", "--label", "B", "--out", str(target),
                 "--only", "positions"]) == 0
    assert (target / "positions.png").is_file()
    assert main(["plot", str(a), str(b), "--overlay", "--label", "A", "--out", str(target)]) == 2
    assert "2 results folders" in capsys.readouterr().err
    assert main(["plot", str(a), "--overlay", "--out", str(target)]) == 2
    (target / "thrust.png").write_text("mine")
    assert main(["plot", str(a), str(b), "--overlay", "--out", str(target)]) == 2
    assert (target / "thrust.png").read_text() == "mine"
    assert "not replacing" in capsys.readouterr().err


@pytest.mark.parametrize("text, key", [
    ("runs: [{scenario: a.yaml, label: x}]", "runs"),
    ("runs: [{scenario: a.yaml, label: x}, {scenario: b.yaml, lable: y}]", "lable"),
    ("runs: [{scenario: a.yaml, label: x}, {scenario: b.yaml, label: y, style: {color: notacolour}}]", "color"),
    ("figures: [image_points]\nruns: [{scenario: a.yaml, label: x}, {scenario: b.yaml, label: y}]", "figures"),
])
def test_bad_comparison_files_name_file_and_key(tmp_path, capsys, text, key):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(UserError, match=key):
        plots.load_comparison(path)
    assert main(["plot", "--compare", str(path)]) == 2
    err = capsys.readouterr().err
    assert str(path) in err and key in err and "Traceback" not in err


@pytest.mark.parametrize("name, labels", [
    ("figure_4_4.yaml", ["predictor (4.14a), D = 0.2 s", "no delay", "no predictor, D = 0.2 s"]),
    ("figure_4_13.yaml", ["with predictor (Figure 4.12)", "without predictor (Figure 4.11)"]),
    ("figure_5_6.yaml", ["D = 0.025 s", "D = 0.125 s", "D = 0.225 s"]),
    ("section_4_5_1_predictor_switch.yaml", ["predictor from t = 0", "no predictor", "predictor on at t = 0.25 s"]),
])
def test_shipped_comparisons_name_existing_scenarios(name, labels):
    from orchestrator.api import load

    spec = plots.load_comparison(COMPARISONS / name)
    assert [r.label for r in spec.runs] == labels
    hashes = {load(r.scenario, r.overrides).hash() for r in spec.runs}
    assert len(hashes) == len(spec.runs)  # every run a different experiment


@pytest.mark.slow
def test_figure_4_4_overlay_with_its_no_delay_curve(tmp_path):
    """The shipped Figure 4.4 comparison, shortened: the predictor run equals the no-delay run (the predictor
    (4.14a) removes the delay exactly from this loop) and the one without predictor differs."""
    spec = (COMPARISONS / "figure_4_4.yaml").read_text().replace("../chapter4/", f"{ROOT}/scenarios/chapter4/")
    spec = spec.replace(".yaml\n", ".yaml\n    set: {stop_time: 2.0}\n")
    path = tmp_path / "figure_4_4.yaml"
    path.write_text(spec)
    files = compare(path, out=tmp_path / "out")
    assert {p.name for p in files} == {"positions.png", "tracking_error.png"}
    folders = sorted(p for p in (tmp_path / "out").iterdir() if p.is_dir())
    runs = plots.load_comparison(path).runs
    figure = plots.make_overlays(folders, labels=[r.label for r in runs], styles=[r.style for r in runs],
                                 only=["positions"])["positions"]
    lines = {line.get_label(): line for line in figure.axes[2].get_lines()}
    pred, free, nopred = (lines[k].get_ydata() for k in ("predictor (4.14a), D = 0.2 s", "no delay",
                                                        "no predictor, D = 0.2 s"))
    np.testing.assert_allclose(pred, free, atol=1e-6)
    assert np.max(np.abs(nopred - free)) > 0.01
    assert lines["no delay"].get_linestyle() == ":" and lines["no delay"].get_color() == "k"


def test_event_labels_do_not_overlap(tmp_path):
    from tests.test_plots import write_results

    folder = tmp_path / "r"
    write_results(folder)
    (folder / "events.csv").write_text("time,step,event,description,actions\n" + "".join(
        f"{t},{int(t * 1000)},{i},a rather long event description {i},set\n"
        for i, t in enumerate((2.0, 2.05, 2.1, 2.15, 6.0))))
    with plots._style():
        fig = plots.make_figures(folder, only=["positions"])["positions"]
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        texts = [t for t in fig.axes[0].texts if t.get_text().startswith("a rather long")]
        assert len(texts) == 5
        boxes = [t.get_window_extent(renderer) for t in texts]
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            assert not a.overlaps(b)


def test_thrust_plot_has_the_hover_thrust_line(tmp_path):
    folder = tmp_path / "r"
    from orchestrator.api import run

    run(NO_DELAY, set={"stop_time": 0.5, "plant.mass": 1.5}, out=folder)
    ax = plots.make_figures(folder, only=["thrust"])["thrust"].axes[0]
    mg = [line for line in ax.get_lines() if line.get_label().startswith("$m g$")]
    assert len(mg) == 1
    np.testing.assert_allclose(mg[0].get_ydata(), 1.5 * 9.8)


def test_small_deviation_circle_gets_a_zoom_inset(tmp_path):
    """A hover that converged from 0.5 m away to within a few centimetres: the circle is drawn again in an inset
    where it spans most of the axes."""
    from tests.test_plots import write_results

    folder, _, cols = write_results(tmp_path / "r")
    p = np.column_stack([cols["plant.p[1]"], cols["plant.p[2]"]])
    p_d = np.column_stack([cols["ref.p_d[1]"], cols["ref.p_d[2]"]])
    r = plots.deviation_radius(np.round(np.arange(0.0, 10.0 + 1e-9, 0.02), 10), p, p_d)
    span = max(np.ptp(p[:, 0]), np.ptp(p[:, 1]))
    assert r < plots.ZOOM_BELOW * span  # small in the main axes: else this test shows nothing
    fig = plots.make_figures(folder, only=["plane_p1p2"])["plane_p1p2"]
    insets = [ax for ax in fig.axes[0].child_axes if ax.get_label() == plots.ZOOM_LABEL]
    assert len(insets) == 1
    assert 2 * r / np.ptp(insets[0].get_xlim()) > 0.5
    circle = [line for line in insets[0].get_lines() if len(line.get_xdata()) == 241]
    assert len(circle) == 1
    np.testing.assert_allclose(np.hypot(circle[0].get_xdata(), circle[0].get_ydata()), r)
