"""Thesis-style figures of a results folder: synthetic hover and tracking runs, missing data, the CLI."""
import json
import logging
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.image  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from orchestrator.cli import main  # noqa: E402
from orchestrator.errors import UserError  # noqa: E402
from orchestrator.analysis.plots import DPI, FIGSIZE, deviation_radius, make_figures, plot_results  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
ALL = ["trajectory_3d", "plane_p1p2", "positions", "tracking_error", "euler_angles", "thrust"]
KINDS = {"plant": "QuadrotorPlant", "ref": "Reference", "outer": "OuterLoop", "att": "AttitudeController"}


def _vec(comp, name, values):
    return {f"{comp}.{name}[{i + 1}]": v for i, v in enumerate(values)}


def _signals(kind: str, t: np.ndarray) -> dict[str, np.ndarray]:
    """A hover at [0, 0, -1] m (Figures 5.2, 5.6) or a line from [0.5, 0.5, -1] at 0.1 m/s (Figure 5.7)."""
    one = np.ones_like(t)
    if kind == "hover":
        p_d = [0 * t, 0 * t, -one]
    else:
        s = np.minimum(0.1 * t / np.sqrt(2), 1.0)
        p_d = [0.5 - s, 0.5 - s, -one]
    decay = np.exp(-0.8 * t)
    p = [p_d[0] + 0.4 * decay + 0.03 * np.sin(2.1 * t), p_d[1] - 0.3 * decay + 0.02 * np.cos(1.7 * t),
         p_d[2] + 0.5 * decay]
    cols = {**_vec("plant", "p", p), **_vec("ref", "p_d", p_d), "ref.psi_d": 0 * t}
    cols.update(_vec("plant", "eta", [0.05 * decay * np.sin(3 * t), -0.04 * decay * np.cos(3 * t), 0.01 * decay]))
    cols.update({"outer.phi_d": 0.06 * decay * np.sin(3 * t - 0.2), "outer.theta_d": -0.05 * decay * np.cos(3 * t),
                 "outer.psi_d_out": 0 * t, "outer.phi_m": np.radians(31.1) * one,
                 "outer.theta_m": np.radians(27.3) * one, "outer.T": 14.0 + 6.0 * decay, "outer.T_max": 22.9 * one})
    cols.update(_vec("att", "tau", [0.01 * decay, -0.01 * decay, 0 * t]))
    return cols


def write_results(folder, kind="hover", *, drop=(), components=KINDS, status="completed", stop=10.0):
    """A results folder as `orchestrator run` writes it: timeseries.csv and summary.json."""
    folder.mkdir(parents=True, exist_ok=True)
    t = np.round(np.arange(0.0, stop + 1e-9, 0.02), 10)
    cols = {k: v for k, v in _signals(kind, t).items()
            if k.split(".")[0] in components and not any(k.startswith(d) for d in drop)}
    np.savetxt(folder / "timeseries.csv", np.column_stack([t, *cols.values()]), delimiter=",",
               header=",".join(["time", *cols]), comments="", fmt="%.17g")
    summary = {"scenario": {"name": f"synthetic-{kind}"},
               "outcome": {"status": status, "reason": "", "time_s": float(t[-1])},
               "components": {name: {"model_identifier": mi, "fmu": f"{mi}.fmu"} for name, mi in components.items()}}
    (folder / "summary.json").write_text(json.dumps(summary))
    return folder, t, cols


def _is_png(path):
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    h, w = matplotlib.image.imread(path).shape[:2]
    assert (w, h) == (round(FIGSIZE[0] * DPI), round(FIGSIZE[1] * DPI))


def _all_figures_written_as_png(folder):
    files = plot_results(folder)
    assert [f.name for f in files] == [f"{n}.png" for n in ALL]
    for f in files:
        _is_png(f)
    assert not list(folder.glob(".*partial"))
    return files


def test_all_figures_written_as_png(tmp_path):
    """The hover; test_replot_is_byte_identical_and_user_files_are_kept checks the tracking run's figures."""
    folder, _, _ = write_results(tmp_path / "hover", "hover")
    _all_figures_written_as_png(folder)


def test_missing_components_are_skipped_and_logged(tmp_path, caplog):
    folder, _, _ = write_results(tmp_path / "r", components={"uav": "LinearStateSpace", "plant": "QuadrotorPlant"})
    with caplog.at_level(logging.INFO, logger="orchestrator.analysis.plots"):
        files = plot_results(folder)
    assert [f.name for f in files] == ["trajectory_3d.png", "plane_p1p2.png", "positions.png", "euler_angles.png"]
    assert "tracking_error: skipped, no Reference component" in caplog.text
    assert "thrust: skipped, no OuterLoop component" in caplog.text
    assert "no deviation circle" in caplog.text


def test_unrecorded_columns_are_skipped(tmp_path, caplog):
    folder, _, _ = write_results(tmp_path / "r", drop=("plant.eta", "outer.T_max"))
    with caplog.at_level(logging.INFO, logger="orchestrator.analysis.plots"):
        files = plot_results(folder, only=["euler_angles", "thrust.png"])
    assert [f.name for f in files] == ["thrust.png"]
    assert "euler_angles: skipped, plant.eta[1..3] not recorded" in caplog.text


def test_folder_without_quadrotor_data_is_a_user_error(tmp_path):
    folder, _, _ = write_results(tmp_path / "r", components={"ref": "Reference", "att": "AttitudeController"})
    with pytest.raises(UserError) as exc:
        plot_results(folder)
    msg = str(exc.value)
    assert "\n" not in msg and str(folder) in msg and "nothing to plot" in msg and "QuadrotorPlant" in msg
    assert not list(folder.glob("*.png"))
    with pytest.raises(UserError, match="has no timeseries.csv"):
        plot_results(tmp_path)
    with pytest.raises(UserError, match="no figure 'thrusts'.*did you mean 'thrust'"):
        plot_results(folder, only=["thrusts"])


def test_failed_run_is_plotted_with_its_status(tmp_path):
    folder, _, _ = write_results(tmp_path / "r", status="diverged", stop=3.0)
    figs = make_figures(folder, only=["positions", "trajectory_3d"])
    titles = [ax.get_title() for fig in figs.values() for ax in fig.axes if ax.get_title()]
    assert len(titles) == 2 and all("synthetic-hover" in s and "(diverged at t = 3 s)" in s for s in titles)


def test_several_plants_use_the_first_or_the_override(tmp_path, caplog):
    comps = {"plant": "QuadrotorPlant", "outer": "OuterLoop", "att": "QuadrotorPlant"}
    folder, _, _ = write_results(tmp_path / "r", components=comps)
    with caplog.at_level(logging.INFO, logger="orchestrator.analysis.plots"):
        assert len(make_figures(folder, only=["positions"])) == 1
    assert "2 QuadrotorPlant components (plant, att); plotting the first, 'plant'" in caplog.text
    with pytest.raises(UserError, match=r"att\.p\[1\.\.3\] not recorded"):  # the override is used
        make_figures(folder, only=["positions"], components={"QuadrotorPlant": "att"})
    with pytest.raises(UserError, match="no component 'plnt'"):
        make_figures(folder, components={"QuadrotorPlant": "plnt"})


def test_replot_is_byte_identical_and_user_files_are_kept(tmp_path):
    folder, _, _ = write_results(tmp_path / "r", "tracking")
    first = {f.name: f.read_bytes() for f in _all_figures_written_as_png(folder)}
    second = {f.name: f.read_bytes() for f in plot_results(folder)}
    assert first == second
    (folder / "thrust.png").write_bytes(b"my own figure")
    with pytest.raises(UserError, match="not replacing .*thrust.png"):
        plot_results(folder)
    assert (folder / "thrust.png").read_bytes() == b"my own figure"
    assert [f.name for f in plot_results(folder, only=["positions"])] == ["positions.png"]


def test_deviation_radius(tmp_path, caplog):
    assert deviation_radius([0, 1, 2, 3, 4], [[5, 0], [0, 3], [0, 2], [1, 1], [0, 0]], [0, 0]) == 2.0
    assert deviation_radius([0, 1, 2, 3], [1.0, -4.0, 0.5, -1.5], [0.0] * 4, final_fraction=0.25) == 1.5
    folder, t, cols = write_results(tmp_path / "r", "hover")
    final = t >= t[-1] / 2
    expected = np.max(np.hypot(cols["plant.p[1]"] - cols["ref.p_d[1]"], cols["plant.p[2]"] - cols["ref.p_d[2]"])[final])
    p = np.column_stack([cols["plant.p[1]"], cols["plant.p[2]"]])
    assert deviation_radius(t, p, np.column_stack([cols["ref.p_d[1]"], cols["ref.p_d[2]"]])) == pytest.approx(expected)
    with caplog.at_level(logging.INFO, logger="orchestrator.analysis.plots"):
        (fig,) = make_figures(folder, only=["plane_p1p2"]).values()
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert f"max deviation, final half: r = {expected:.3g} m" in legend
    assert f"deviation radius {expected:.6g} m" in caplog.text


def test_cli_plot(tmp_path, capsys):
    folder, _, _ = write_results(tmp_path / "r", "hover")
    assert main(["plot", str(folder), "--only", "thrust", "positions"]) == 0
    out = capsys.readouterr().out.split()
    assert out == [str(folder / "positions.png"), str(folder / "thrust.png")]
    assert main(["plot", str(tmp_path / "nowhere")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("orchestrator plot: error: no results folder") and "Traceback" not in err
    empty, _, _ = write_results(tmp_path / "e", components={"x": "GainSum"})
    assert main(["plot", str(empty)]) == 2
    err = capsys.readouterr().err
    assert "nothing to plot" in err and err.count("\n") == 1  # one paragraph, no per-figure notes


def test_run_plot_without_quadrotor_components_completes(tmp_path, capsys):
    out = tmp_path / "out"
    scenario = ROOT / "scenarios" / "validation" / "scalar_delay_stable.yaml"
    assert main(["run", str(scenario), "--out", str(out), "--plot", "--no-progress"]) == 0
    captured = capsys.readouterr()
    assert "completed" in captured.out
    assert "note: nothing plotted:" in captured.err and "nothing to plot" in captured.err
    assert (out / "summary.json").is_file() and not list(out.glob("*.png"))


def test_run_plot_after_a_failed_run_keeps_exit_code_1(write_scenario, probe_fmu, tmp_path, capsys):
    from tests.test_failures import _probe_scenario

    path = write_scenario(_probe_scenario(probe_fmu, fail_at=0.5))
    assert main(["run", str(path), "--out", str(tmp_path / "out"), "--plot", "--no-progress"]) == 1
    err = capsys.readouterr().err
    assert "note: nothing plotted:" in err and "orchestrator run: failed" in err
