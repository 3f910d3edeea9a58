"""Bounded inputs: every file a scenario, campaign or the command line names is read only when it is a regular
file, within a size limit, at a cost proportional to its size; a full disk ends a run cleanly; non-finite and
out-of-range numbers are refused before the run (exit 2) or, inside an FMU, by checks overflow cannot fool."""
import errno
import json
import math
import os
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml

from orchestrator.engine import results
from orchestrator.cli import main
from orchestrator.files import MAX_TABLE_BYTES, read_bounded, read_csv_table
from orchestrator.errors import InputFileError
from tests.test_bad_input import _bounded, _one_paragraph, _small_blocks
from tests.test_scenario_errors import GOOD

ROOT = Path(__file__).resolve().parent.parent
HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"

HISTOGRAM = GOOD.replace("    delay: 0.1\n", "    channel: {delay: 0.1, jitter: {distribution: histogram, file: FILE}, "
                                              "max_delay: 1.0}\n")
PROBE = """
stop_time: 0.5
base_step: 0.01
components:
  probe: {{fmu: {fmu}, inputs_from: FILE}}
"""
EVENTS = GOOD + "events_file: FILE\n"


def _hostile(tmp_path, kind: str) -> tuple[str, str]:
    """(a path that is not a regular file, what the error must call it)."""
    if kind == "device":
        return "/dev/zero", "/dev/zero is a character device, not a regular file"
    if kind == "fifo":
        fifo = tmp_path / "pipe.csv"
        os.mkfifo(fifo)
        return str(fifo), f"{fifo} is a FIFO (named pipe), not a regular file"
    folder = tmp_path / "folder.csv"
    folder.mkdir()
    return str(folder), f"{folder} is a directory, not a regular file"


@pytest.mark.parametrize("kind", ["device", "fifo", "directory"])
@pytest.mark.parametrize("where, key", [("histogram", "connections[1].channel.jitter.file"),
                                        ("inputs_from", "components.probe.inputs_from"),
                                        ("events_file", "events_file")])
def test_a_file_that_is_not_regular_is_refused_without_reading_it(tmp_path, probe_fmu, kind, where, key):
    """/dev/zero grew to 3 GB (MemoryError traceback), a FIFO blocked forever, events_file said 'does not exist':
    now one paragraph naming the key and what the path is, exit 2, in a process limited to 500 MB."""
    path, expected = _hostile(tmp_path, kind)
    text = {"histogram": HISTOGRAM, "inputs_from": PROBE.format(fmu=probe_fmu), "events_file": EVENTS}[where]
    scenario = tmp_path / "s.yaml"
    scenario.write_text(text.replace("FILE", path))
    code, err = _bounded(["run", str(scenario), "--out", str(tmp_path / "out")], tmp_path)
    assert code == 2, err
    _one_paragraph(err)
    assert key in err and expected in err and "does not exist" not in err
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("kind", ["device", "fifo"])
def test_scenario_and_campaign_files_that_are_not_regular(tmp_path, kind):
    path, expected = _hostile(tmp_path, kind)
    for args in (["run", path, "--out", str(tmp_path / "out")], ["campaign", "run", path, "--out",
                                                                str(tmp_path / "cout")]):
        code, err = _bounded(args, tmp_path)
        assert code == 2, err
        _one_paragraph(err)
        assert expected in err


@pytest.mark.parametrize("what", ["histogram", "inputs_from"])
def test_a_table_over_the_limit_is_refused_naming_the_limit(tmp_path, probe_fmu, capsys, what):
    big = tmp_path / "big.csv"
    with open(big, "wb") as f:  # a sparse file: its size is over the limit, its content never read
        f.truncate(MAX_TABLE_BYTES + 1)
    text = HISTOGRAM if what == "histogram" else PROBE.format(fmu=probe_fmu)
    scenario = tmp_path / "s.yaml"
    scenario.write_text(text.replace("FILE", str(big)))
    assert main(["run", str(scenario), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    _one_paragraph(err)
    assert f"{big}: {MAX_TABLE_BYTES + 1} bytes is too large" in err and f"(limit {MAX_TABLE_BYTES} bytes)" in err


def test_read_bounded_refuses_a_file_that_grows_past_the_limit(tmp_path, monkeypatch):
    """The size is checked before reading and again while reading: a file growing meanwhile stops at limit + 1."""
    path = tmp_path / "growing.csv"
    path.write_bytes(b"x" * 10)
    real_read = os.read
    monkeypatch.setattr(os, "read", lambda fd, n: real_read(fd, n) or b"y" * n)  # never ends, as /dev/zero
    with pytest.raises(InputFileError, match=r"more than 100 bytes \(it grows while being read\)"):
        read_bounded(path, 100, "histogram file")


def test_a_large_histogram_is_parsed_into_arrays_and_drawn_from_in_proportion(tmp_path):
    """1.8 M rows (18 MB) took 740 MB and 95 s: a list of rows of strings, and the whole distribution rebuilt for
    every block of packets. Now numpy parses it, and a draw costs a binary search (the same draws as
    rng.choice(p=...), checked against it)."""
    from orchestrator.scenario.channels import Jitter, read_histogram

    rng = np.random.default_rng(3)
    values, weights = rng.random(200_000) * 0.05, rng.integers(0, 5, 200_000).astype(float)
    path = tmp_path / "hist.csv"
    path.write_text("delay_s,weight\n" + "".join(f"{v!r},{w!r}\n" for v, w in zip(values.tolist(), weights.tolist())))
    read_values, read_weights = read_histogram(path)
    assert np.array_equal(read_values, values) and np.array_equal(read_weights, weights)
    jitter = Jitter("histogram", values=read_values, weights=read_weights)
    a, b = np.random.default_rng(11), np.random.default_rng(11)
    expected = values[a.choice(len(weights), size=5000, p=weights / weights.sum())]
    assert np.array_equal(jitter.draw(b, 5000), expected)
    assert a.random() == b.random()  # the stream is left where rng.choice leaves it


@pytest.mark.parametrize("table, expected", [
    ("d\n0.01\n\n0.02,3\n", ":4: '0.02,3' has 2 value(s); the header names 1 column(s)"),
    ("d,w\n0.01,1\n0.02,x\n", ":3: the histogram file is not a CSV table of numbers: '0.02,x' is not 2 number(s)"),
    ("d\n0.01\nnan\n", "data row 2 is [nan]; expected 1 finite number(s)"),
    ("d,w\n0.01,-1\n0.02,2\n", "weights must be >= 0 with a positive finite sum"),
    ("d,w,x\n1,2,3\n", "expected one column (observed values) or two (value, weight), the header has 3"),
    ("d\n", "expected a header line and at least one row of values"),
    (b"d\n0.\xe9\n", ":2: the histogram file is not UTF-8 text (byte 0xe9"),
])
def test_bad_histograms_name_file_line_and_problem(tmp_path, capsys, table, expected):
    hist = tmp_path / "h.csv"
    hist.write_bytes(table if isinstance(table, bytes) else table.encode())
    scenario = tmp_path / "s.yaml"
    scenario.write_text(HISTOGRAM.replace("FILE", "h.csv"))
    assert main(["run", str(scenario), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    _one_paragraph(err)
    assert "connections[1].channel.jitter.file" in err and expected in err


def test_csv_tables_keep_quoted_names_crlf_and_a_byte_order_mark(tmp_path):
    path = tmp_path / "t.csv"
    path.write_bytes('\ufefftime,"u[1]"\r\n0,1.5\r\n\r\n0.1,2.5\r\n'.encode())
    names, rows = read_csv_table(path, "inputs_from table")
    assert names == ["time", "u[1]"] and rows.tolist() == [[0.0, 1.5], [0.1, 2.5]]


@pytest.mark.parametrize("value, expected", [
    (".nan", "u[1] = nan: expected a finite number"),
    ("inf", "u[1] = inf: expected a finite number"),
])
def test_non_finite_values_in_an_input_table_are_refused(tmp_path, probe_fmu, capsys, value, expected):
    (tmp_path / "in.csv").write_text(f"time,u[1]\n0,1\n0.1,{value.lstrip('.')}\n")
    scenario = tmp_path / "s.yaml"
    scenario.write_text(PROBE.format(fmu=probe_fmu).replace("FILE", "in.csv"))
    assert main(["run", str(scenario), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "components.probe.inputs_from" in err and "column 'u[1]', data row 2" in err and expected in err


# ---------------------------------------------------------------------------------------------- a full disk
class FullDisk:
    """A disk with ``free`` bytes left under ``folder``: writing past a file's end takes from them, writing into
    blocks the file already has (overwritten, or reserved with fallocate) does not; once they are gone a write
    takes what fits, then fails with ``error``. Files elsewhere are written as usual."""

    def __init__(self, folder: Path, free: float, error: int = errno.ENOSPC):
        self.folder, self.free, self.error = str(folder.resolve()), free, error
        self.written: list[tuple[str, int]] = []  # (file name, bytes) of every write under the folder
        self._write = os.write

    def write(self, fd, data):
        path = os.readlink(f"/proc/self/fd/{fd}")
        if not path.startswith(self.folder + os.sep):
            return self._write(fd, data)
        inside = max(0, min(len(data), os.fstat(fd).st_size - os.lseek(fd, 0, os.SEEK_CUR)))
        n = inside + int(min(len(data) - inside, self.free))
        if n == 0:
            raise OSError(self.error, os.strerror(self.error))
        self.free -= n - inside
        self.written.append((os.path.basename(path), n))
        return self._write(fd, bytes(data[:n]))

    def write_bytes(self, path, data):
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        try:
            view = memoryview(data)
            while view:
                view = view[self.write(fd, view):]
        finally:
            os.close(fd)
        return len(data)

    def install(self, monkeypatch):
        monkeypatch.setattr(os, "write", self.write)
        monkeypatch.setattr(results.CsvSink, "_write_fd", staticmethod(self.write))
        # the Python file objects the results may be written with go through the same disk
        monkeypatch.setattr(Path, "write_bytes", lambda p, data: self.write_bytes(p, data))
        monkeypatch.setattr(Path, "write_text", lambda p, text, encoding=None, errors=None, newline=None:
                            self.write_bytes(p, text.encode(encoding or "utf-8")))


LONG = GOOD.replace("stop_time: 1.0", "stop_time: 100.0")


def _leftovers(out: Path) -> list[str]:
    return sorted(p.name for p in out.iterdir() if p.name.endswith(".partial"))


@pytest.mark.parametrize("error, message", [(errno.ENOSPC, "No space left on device"),
                                            (errno.EIO, "Input/output error")])
def test_a_write_failure_mid_run_ends_it_failed_with_a_final_summary(write_scenario, capsys, tmp_path,
                                                                      monkeypatch, error, message):
    """The CSV fills the disk mid-run: status failed with the reason in summary.json (not 'running'), the CSV cut
    back to whole rows, no partial file left, and --force can replace the folder afterwards."""
    path = write_scenario(LONG)
    out = tmp_path / "out"
    disk = FullDisk(tmp_path, free=60_000, error=error)
    with monkeypatch.context() as patch:
        disk.install(patch)
        patch.setattr(results.CsvSink, "write", _small_blocks(results.CsvSink.write))
        assert main(["run", str(path), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert f"failed: writing the results failed: {message}" in err and "Traceback" not in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"]["status"] == "failed"
    assert f"writing the results failed: {message}" in summary["outcome"]["reason"]
    assert 0 < summary["steps"] < 10_000
    labels, rows = results.read_series(out)
    assert 0 < len(rows) < 10_001 and (out / "timeseries.csv").read_bytes().endswith(b"\n")
    assert _leftovers(out) == []
    assert main(["run", str(path), "--out", str(out), "--force"]) == 0
    assert json.loads((out / "summary.json").read_text())["outcome"]["status"] == "completed"


def test_a_disk_full_at_the_summary_keeps_its_essentials(write_scenario, capsys, tmp_path, monkeypatch):
    """The CSV fits but the final summary does not (reserve smaller than it, no byte free): summary.json says
    failed with the reason, the CSV is complete, nothing is left over, exit 1."""
    path = write_scenario(GOOD)
    measure = FullDisk(tmp_path, free=math.inf)
    with monkeypatch.context() as patch:
        measure.install(patch)
        assert main(["run", str(path), "--out", str(tmp_path / "mea")]) == 0  # as long a name as "out"
    # what the run writes before the final summary: the marker, the first summary and the scenario copy (this
    # process) and the whole CSV (the simulation process, whose writes this one does not see)
    first_summary = next(n for name, n in measure.written if name == ".summary.json.partial")
    measured = tmp_path / "mea"
    before_end = first_summary + sum((measured / name).stat().st_size for name in (results.MARKER_FILE,
                                                                                   results.SERIES_FILE,
                                                                                   "scenario.yaml"))
    capsys.readouterr()
    out = tmp_path / "out"
    assert (measured / results.SUMMARY_FILE).stat().st_size > 2048  # the reserve below cannot take it
    monkeypatch.setattr(results, "SUMMARY_RESERVE_BYTES", 2048)
    disk = FullDisk(tmp_path, free=before_end)
    disk.install(monkeypatch)
    assert main(["run", str(path), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert "summary.json could not be written in full: No space left on device" in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"]["status"] == "failed" and summary["steps"] == 100
    assert "summary.json could not be written in full: No space left on device" in summary["outcome"]["reason"]
    assert len(results.read_series(out)[1]) == 101
    assert _leftovers(out) == []


def test_force_clears_the_partial_files_of_a_cut_short_run_but_nothing_else(write_scenario, capsys, tmp_path):
    """A run killed or starved of disk leaves .summary.json.partial (the reserve) or .timeseries.parquet.partial:
    --force refused the folder as 'not written by orchestrator'. They are ours; a foreign partial is not."""
    path = write_scenario(GOOD)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    for name in (".summary.json.partial", ".timeseries.parquet.partial"):
        (out / name).write_bytes(b"\0" * 100)
    assert main(["run", str(path), "--out", str(out), "--force"]) == 0
    assert _leftovers(out) == []
    (out / ".thesis.tex.partial").write_text("mine")
    capsys.readouterr()
    assert main(["run", str(path), "--out", str(out), "--force"]) == 2
    assert "holds entries orchestrator did not write (.thesis.tex.partial)" in capsys.readouterr().err
    assert (out / ".thesis.tex.partial").read_text() == "mine"


# ---------------------------------------------------------------------------------------------- numbers
@pytest.mark.parametrize("override, expected", [
    ("outer.g=.inf", "components.outer.parameters.g: g = inf: expected a finite number"),
    ("outer.k1=[.inf, 0.9, 0.9]", "components.outer.parameters.k1: k1[1] = inf: expected a finite number"),
    ("outer.M1=[0.6, .nan, 0.6]", "components.outer.parameters.M1: M1[2] = nan: expected a finite number"),
    ("outer.mass=-.inf", "components.outer.parameters.mass: mass = -inf: expected a finite number"),
    ("outer.mass=" + "9" * 400, "mass: expected a finite number, got an integer of 1329 bits"),
])
def test_non_finite_parameters_are_refused_before_the_run(tmp_path, capsys, override, expected):
    """They reached the FMU and ended the run with exit 1 (11 of 225 mutants of the probe)."""
    assert main(["run", str(HOVER), "--out", str(tmp_path / "o"), "--set", override]) == 2
    err = capsys.readouterr().err
    _one_paragraph(err)
    assert expected in err and str(HOVER) in err
    assert not (tmp_path / "o").exists()


def test_non_finite_values_in_a_scenario_file_and_in_events(write_scenario, capsys, tmp_path):
    text = GOOD.replace("x0: [1.0]", "x0: [.nan]")
    assert main(["run", str(write_scenario(text)), "--out", str(tmp_path / "o")]) == 2
    assert "components.plant.parameters.x0: x0[1] = nan: expected a finite number" in capsys.readouterr().err
    events = GOOD + "events:\n  - {at: 0.5, override: {plant.y: .inf}}\n"
    assert main(["run", str(write_scenario(events)), "--out", str(tmp_path / "o")]) == 2
    assert "events[0].override.plant.y: y[1] = inf: expected a finite number" in capsys.readouterr().err
    events = GOOD + "events:\n  - {at: 0.5, bias: {plant.y: abc}}\n"
    assert main(["run", str(write_scenario(events)), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "bias plant.y: expected a number for y[1], got 'abc'" in err and "Traceback" not in err


def test_an_infinity_passes_where_the_fmu_declares_it_as_a_bound():
    from orchestrator.fmi.fmu import Variable
    from orchestrator.scenario.values import check_finite

    open_ended = Variable("limit", 0, "Real", "parameter", "fixed", "exact", "1", "no limit: inf", min=0.0,
                          max=math.inf)
    check_finite(open_ended, math.inf)
    with pytest.raises(ValueError, match="limit = -inf: expected a finite number"):
        check_finite(open_ended, -math.inf)
    with pytest.raises(ValueError, match="limit = nan"):
        check_finite(open_ended, math.nan)


@pytest.mark.parametrize("fault, expected", [
    ({"kind": "noise", "sigma": -1.0}, "sigma: Input should be greater than or equal to 0"),
    ({"kind": "noise", "sigma": [0.1, -0.5]}, "sigma[1]: Input should be greater than or equal to 0"),
])
def test_a_noise_fault_needs_a_non_negative_sigma(write_scenario, capsys, tmp_path, fault, expected):
    events = {"events": [{"at": 0.5, "fault": {"connection": 1, **fault}}]}
    path = write_scenario(GOOD + yaml.safe_dump(events))
    assert main(["run", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    _one_paragraph(err)
    assert "events[0].fault.sigma" in err and expected.split(": ", 1)[1] in err


def test_a_negative_channel_seed_is_refused(write_scenario, capsys, tmp_path):
    text = GOOD.replace("    delay: 0.1\n", "    channel: {delay: 0.1, seed: -1}\n")
    assert main(["run", str(write_scenario(text)), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "connections[1].channel.seed" in err and "greater than or equal to 0" in err and "Traceback" not in err


def test_a_matrix_with_a_non_finite_entry_says_which_entry():
    """'K must be a finite 3x6 matrix, got shape (3, 6)' contradicted itself."""
    from fmus.models.outer_loop import NPsiLinearController
    from fmus.models.predictor import SynchronizationPredictor  # noqa: F401  (its matrices use the same check)

    K = np.hstack([-2.0 * np.eye(3), -3.0 * np.eye(3)])
    K[1, 4] = np.inf
    with pytest.raises(ValueError, match=r"^K must be finite: K\[2,5\] = inf$"):
        NPsiLinearController(K)
    with pytest.raises(ValueError, match=r"K must be a finite 3 x 6 matrix, got shape \(3, 5\)"):
        NPsiLinearController(K[:, :5])


@pytest.mark.parametrize("levels, expected", [
    (dict(M=[1e308, 3.8163], L=[0.6, 3.778137]), "saturation levels too far apart: M - L = 1e+308"),
    (dict(M=[0.6094, 1.5e308], L=[0.6033, 1.5e308]), "the bounds they imply are not finite (T_max = inf)"),
])
def test_huge_levels_are_refused_by_checks_overflow_cannot_pass(levels, expected):
    """outer.M1 = 1e308 printed numpy overflow warnings and flew into nan: every check now compares without
    overflowing, and no warning is raised."""
    from fmus.models.outer_loop import BodyFrameNestedSaturation

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError) as exc:
            BodyFrameNestedSaturation([[0.9] * 3, [0.8] * 3], [[m] * 3 for m in levels["M"]],
                                      [[li] * 3 for li in levels["L"]], mass=1.6)
    assert expected in str(exc.value)


def test_design_conditions_fail_when_their_quantities_overflow():
    """A hard corner (L = M) of 1e200 passes the level checks; the design conditions square it: each condition
    built on an overflowed quantity must fail, silently (no RuntimeWarning)."""
    from fmus.models.outer_loop import check_nested_conditions

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        design = check_nested_conditions([[1e200] * 3, [3.8163] * 3], [[1e200] * 3, [3.778137] * 3],
                                         [[0.9] * 3, [0.8] * 3])
    assert not math.isfinite(design.a_range[0])
    assert {c.name for c in design.failed()} >= {"b bound", "(3.7)", "(3.8)", "(3.9)"}
    assert design.condition("k2 > k1/4").holds


# ---------------------------------------------------------------- the reads of plot, lmi --write-params, serve, export
def _plottable(tmp_path) -> Path:
    from tests.test_plots import write_results

    folder, _, _ = write_results(tmp_path / "res")
    return folder


def _sparse(path: Path, size: int) -> Path:
    with open(path, "wb") as f:  # its size is over the limit, its content never read
        f.truncate(size)
    return path


@pytest.mark.parametrize("case", ["device", "summary fifo", "summary 100 MB", "summary a list", "series fifo"])
def test_plot_refuses_a_results_folder_whose_files_are_not_regular_or_too_large(tmp_path, case):
    """Before: /dev/zero was 'no results folder', a FIFO summary.json or timeseries.csv 'has no ...', a 100 MB
    summary.json was read whole, a JSON list gave an AttributeError traceback."""
    from orchestrator.analysis.plots import MAX_SUMMARY_BYTES

    folder = _plottable(tmp_path)
    summary, series = folder / "summary.json", folder / "timeseries.csv"
    if case == "device":
        folder, expected = Path("/dev/zero"), "/dev/zero is a character device, not a results folder"
    elif case == "summary fifo":
        summary.unlink()
        os.mkfifo(summary)
        expected = f"run summary {summary} is a FIFO (named pipe), not a regular file"
    elif case == "summary 100 MB":
        _sparse(summary, 100 << 20)
        expected = f"{summary}: {100 << 20} bytes is too large for a run summary (limit {MAX_SUMMARY_BYTES} bytes)"
    elif case == "summary a list":
        summary.write_text("[1, 2]")
        expected = f"{summary}: expected the JSON object 'orchestrator run' writes, not a list"
    else:
        series.unlink()
        os.mkfifo(series)
        expected = f"results CSV {series} is a FIFO (named pipe), not a regular file"
    code, err = _bounded(["plot", str(folder)], tmp_path)
    assert code == 2, err
    _one_paragraph(err)
    assert expected in err
    assert not list(Path(tmp_path / "res").glob("*.png"))


def test_plot_does_not_read_a_figure_of_its_names_it_cannot_bound(tmp_path):
    """A 1 GB file named positions.png was read whole to look for the plot mark (MemoryError under 500 MB)."""
    folder = _plottable(tmp_path)
    _sparse(folder / "positions.png", 1 << 30)
    code, err = _bounded(["plot", str(folder)], tmp_path)
    assert code == 2, err
    _one_paragraph(err)
    assert f"not replacing {folder / 'positions.png'}: not written by orchestrator plot" in err
    assert (folder / "positions.png").stat().st_size == 1 << 30


def test_an_events_log_over_its_limit_is_left_out_of_the_figures_with_a_note(tmp_path, capsys):
    folder = _plottable(tmp_path)
    log = _sparse(folder / "events.csv", MAX_TABLE_BYTES + 1)
    assert main(["plot", str(folder), "--only", "positions"]) == 0
    err = capsys.readouterr().err
    assert (f"note: the events are not marked: {log}: {MAX_TABLE_BYTES + 1} bytes is too large for a table of "
            f"fired events (limit {MAX_TABLE_BYTES} bytes)") in err
    assert (folder / "positions.png").is_file()


CAMERA_SCENARIO = """
stop_time: 1.0
base_step: 0.01
components:
  cam:
    fmu: Camera
    parameters: {desired_image: [[0.1, 0.2, 1.0], [-0.3, 0.4, 1.0]]}
"""


def _data_naming(scenario_file: Path):
    from orchestrator.analysis import plots

    t = np.zeros(1)
    return plots._Data(scenario_file.parent, t, {"time": t}, {}, {}, "s", "",
                       summary={"scenario": {"file": str(scenario_file)}, "components": {}})


def test_the_desired_image_points_come_from_the_scenario_file_named_in_the_summary(tmp_path):
    from orchestrator.analysis.plots import _desired_image

    scenario = tmp_path / "camera.yaml"
    scenario.write_text(CAMERA_SCENARIO)
    assert _desired_image(_data_naming(scenario), "cam").tolist() == [[0.1, 0.2], [-0.3, 0.4]]


@pytest.mark.parametrize("case", ["directory", "too large"])
def test_a_scenario_file_in_the_summary_that_cannot_be_read_leaves_out_the_desired_points(tmp_path, caplog, case):
    """Before: read without a limit or a check (a FIFO blocked the plot, /dev/zero filled the memory), any failure
    silently dropped the desired points; now within the scenario files' limits, and the note says why."""
    from orchestrator.analysis.plots import _desired_image
    from orchestrator.scenario.schema import MAX_FILE_BYTES

    scenario = tmp_path / "camera.yaml"
    if case == "directory":
        scenario.mkdir()
        expected = f"scenario file {scenario} is a directory, not a regular file"
    else:
        _sparse(scenario, MAX_FILE_BYTES + 1)
        expected = f"{scenario}: {MAX_FILE_BYTES + 1} bytes is too large for a scenario file"
    with caplog.at_level("INFO", logger="orchestrator.analysis.plots"):
        assert _desired_image(_data_naming(scenario), "cam") is None
    assert f"image_points: no desired image points drawn: {expected}" in caplog.text


@pytest.mark.parametrize("kind", ["device", "fifo", "directory", "too large", "alias bomb"])
def test_write_params_reads_its_scenario_within_the_scenario_limits(tmp_path, kind):
    """Before: /dev/zero, a FIFO and a folder 'did not exist', a large file was read whole and an alias bomb
    was expanded by yaml.safe_dump into the copy."""
    from orchestrator.scenario.schema import MAX_FILE_BYTES
    from tests.test_bad_input import BOMB

    if kind == "too large":
        path = str(_sparse(tmp_path / "big.yaml", MAX_FILE_BYTES + 1))
        expected = f"{path}: {MAX_FILE_BYTES + 1} bytes is too large for a scenario file"
    elif kind == "alias bomb":
        path = tmp_path / "bomb.yaml"
        path.write_text(BOMB)
        expected = "expands to more than 100000 values (YAML aliases"
    else:
        path, expected = _hostile(tmp_path, kind)
        expected = "scenario file " + expected
    out = tmp_path / "copy.yaml"
    code, err = _bounded(["lmi", "known-delay", "--no-cross-check", "--write-params", str(path),
                             "--component", "pred", "--out", str(out)], tmp_path)
    assert code == 2, err
    _one_paragraph(err)
    assert "--write-params: " in err and expected in err
    assert not out.exists()


@pytest.mark.parametrize("which", ["secret", "client"])
@pytest.mark.parametrize("kind", ["device", "fifo"])
def test_serve_refuses_curve_key_files_that_are_not_regular(tmp_path, which, kind):
    """Before: zmq read a FIFO or /dev/zero as a key file forever."""
    hostile, expected = _hostile(tmp_path, kind)
    keys = tmp_path / "keys"
    assert main(["serve", "--generate-keys", str(keys)]) == 0
    secret = hostile if which == "secret" else str(keys / "server.key_secret")
    client = hostile if which == "client" else str(keys / "client.key")
    code, err = _bounded(["serve", "GainSum", "--curve-secret-key", secret, "--curve-client-key", client],
                            tmp_path)
    assert code == 2, err
    _one_paragraph(err)
    assert f"CURVE key file {expected}" in err


def test_export_force_over_a_fifo_refuses_without_opening_it(tmp_path):
    """Before: --force opened the FIFO as a zip archive to see whether it was an earlier export, and blocked."""
    fifo = tmp_path / "old.ssp"
    os.mkfifo(fifo)
    code, err = _bounded(["export", str(HOVER), str(fifo), "--format", "ssp", "--force"], tmp_path)
    assert code == 2, err
    _one_paragraph(err)
    assert f"{fifo} exists and is not an SSP archive written by this tool" in err
    assert fifo.is_fifo()
