"""Results folders: the recorded time series (CSV, Parquet when pyarrow is installed) and summary.json.

A results folder that exists is never written into unless the user says --force; the run writes whatever it
recorded even when it failed, diverged or was interrupted, and summary.json says how it ended.
"""
from __future__ import annotations

import json
import os
import platform
import sys
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from orchestrator.errors import InputFileError, UserError
from orchestrator.files import MAX_TABLE_BYTES, check_regular, memory_bytes, read_bounded

SERIES_FILE = "timeseries.csv"
SUMMARY_FILE = "summary.json"


#: Written first into every results folder: --force clears only folders holding it, and only what it lists
#: (plus the figures `orchestrator plot` wrote, which carry their own mark), never a file a user put there.
MARKER_FILE = ".orchestrator-results.json"
_KNOWN = (SERIES_FILE, SUMMARY_FILE, "timeseries.parquet", MARKER_FILE)


def prepare_output_dir(path: Path, force: bool, files: list[str] | tuple[str, ...] = _KNOWN) -> Path:
    """Create (or, with ``force``, clear) a results folder and mark it as ours. A folder that is not empty is
    refused without --force, and with --force unless this tool wrote it and everything in it is ours."""
    path = Path(path)
    try:
        if path.is_symlink():
            raise UserError(f"--out {path} is a symbolic link; give the folder itself")
        if path.exists():
            if not path.is_dir():
                raise UserError(f"--out {path} exists and is not a folder")
            entries = sorted(path.iterdir())
            if entries:
                if not force:
                    raise UserError(f"results folder {path} already exists and is not empty; choose another with "
                                    f"--out or pass --force to replace its contents")
                _clear_ours(path, entries)
        path.mkdir(parents=True, exist_ok=True)
        _replace_atomically(path / MARKER_FILE, (json.dumps({"written_by": "orchestrator run", "files": list(files)},
                                                            indent=1) + "\n").encode())
    except OSError as exc:
        raise UserError(f"cannot use {path} as the results folder: {exc.strerror or exc}") from None
    return path


#: larger than any marker or figure this tool writes: a bigger file in a results folder is not ours
MAX_MARKER_BYTES = 1 << 20
MAX_FIGURE_BYTES = 64 << 20

#: the mark `orchestrator plot` puts in the metadata of every figure it writes (orchestrator/analysis/plots.py)
PLOT_MARK = "orchestrator.analysis.plots"


def written_by_plot(path: Path) -> bool:
    if path.suffix not in (".png", ".svg", ".pdf") or path.is_symlink():
        return False
    try:
        return PLOT_MARK.encode() in read_bounded(path, MAX_FIGURE_BYTES, "figure")
    except InputFileError:  # not a regular file, or larger than any figure of ours
        return False


def _clear_ours(path: Path, entries: list[Path]) -> None:
    marker = path / MARKER_FILE
    if not marker.is_file() or marker.is_symlink():
        raise UserError(f"--force: {path} was not written by orchestrator run (it has no {MARKER_FILE}), so it "
                        f"is not cleared; choose another --out or empty it yourself")
    try:
        listed = set(json.loads(read_bounded(marker, MAX_MARKER_BYTES, "results marker"))["files"]) | {MARKER_FILE}
        listed |= {partial_name(name) for name in listed}  # left by a run the disk or a kill cut short
    except (ValueError, KeyError, TypeError, UnicodeDecodeError):  # (an InputFileError is a ValueError)
        raise UserError(f"--force: {marker} is not a marker this tool wrote; {path} is not cleared") from None
    foreign = [e.name for e in entries
               if e.is_symlink() or not e.is_file() or not (e.name in listed or written_by_plot(e))]
    if foreign:
        shown = ", ".join(foreign[:5]) + (f" and {len(foreign) - 5} more" if len(foreign) > 5 else "")
        raise UserError(f"--force: {path} holds entries orchestrator did not write ({shown}); they are never "
                        f"deleted: move them away or choose another --out")
    for e in entries:
        e.unlink()


class CsvSink:
    """Appends blocks of rows to a results CSV as the run goes: one write per block, %.17g so every double
    round-trips. ``committed`` is the length of the file up to the last complete block, which a watching
    process truncates to if the writer dies mid-block (``on_commit(bytes, rows)`` tells it)."""

    def __init__(self, path: Path, labels: list[str], on_commit=None):
        self.path = Path(path)
        self.columns = 1 + len(labels)
        self.on_commit = on_commit
        self.rows = 0
        self.committed = 0
        self._fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        self._write((",".join(["time"] + labels) + "\n").encode())
        if on_commit is not None:
            on_commit(self.committed, 0)

    @staticmethod
    def format_rows(rows: np.ndarray) -> bytes:
        # one % over the whole block formats in C; np.savetxt would call Python once per row
        row_format = ",".join(["%.17g"] * rows.shape[1]) + "\n"
        return ((row_format * len(rows)) % tuple(rows.ravel().tolist())).encode()

    def write(self, rows: np.ndarray) -> None:
        self._write(self.format_rows(rows))
        self.rows += len(rows)
        if self.on_commit is not None:
            self.on_commit(self.committed, self.rows)

    #: the system call that writes (a seam for the tests' full disk)
    _write_fd = staticmethod(os.write)

    def _write(self, data: bytes) -> None:
        view = memoryview(data)
        try:
            while view:
                view = view[self._write_fd(self._fd, view):]
        except OSError:
            # a full disk can take part of a block: cut the file back to its last complete row
            try:
                os.ftruncate(self._fd, self.committed)
                os.lseek(self._fd, self.committed, os.SEEK_SET)
            except OSError:
                pass
            raise
        self.committed += len(data)

    def close(self) -> None:
        if self._fd is not None:
            fd, self._fd = self._fd, None
            os.close(fd)


def write_series(path: Path, labels: list[str], rows: np.ndarray) -> list[str]:
    """The CSV of a finished recording in one go, then the Parquet copy when pyarrow is installed."""
    sink = CsvSink(Path(path) / SERIES_FILE, labels)
    try:
        if len(rows):
            sink.write(rows)
    finally:
        sink.close()
    return [SERIES_FILE] + write_parquet_copy(path)


def write_parquet_copy(path: Path) -> list[str]:
    """timeseries.parquet from the finished CSV, streamed (bounded memory), when pyarrow is installed."""
    try:
        import pyarrow.csv as pacsv
        import pyarrow.parquet as pq
    except ImportError:
        return []
    reader = pacsv.open_csv(Path(path) / SERIES_FILE)
    partial = Path(path) / partial_name("timeseries.parquet")
    try:
        with pq.ParquetWriter(partial, reader.schema) as writer:
            for batch in reader:
                writer.write_batch(batch)
        os.replace(partial, Path(path) / "timeseries.parquet")
    except OSError:
        _remove(partial)
        raise
    return ["timeseries.parquet"]


def read_series(path: Path) -> tuple[list[str], np.ndarray]:
    """Labels and rows of a results folder's CSV (also accepts the CSV path itself)."""
    path = Path(path)
    csv = path / SERIES_FILE if path.is_dir() else path
    # read whole into memory: at about 3 bytes of text per byte of array, half the RAM of text still fits
    check_regular(csv, max(MAX_TABLE_BYTES, memory_bytes() // 2), "results CSV")
    with open(csv, encoding="utf-8") as f:
        labels = f.readline().strip().split(",")
        with warnings.catch_warnings():  # a run that ended before its first row: no rows, and no warning
            warnings.simplefilter("ignore", UserWarning)
            data = np.loadtxt(f, delimiter=",", ndmin=2)
    return labels, data if data.size else np.empty((0, len(labels)))


def partial_name(name: str) -> str:
    """The file a results file is written as before it replaces ``name`` in one rename."""
    return f".{name}.partial"


#: set aside on disk for the final summary.json when a run starts (reserve_summary_space): a full disk at the
#: end of the run must not keep the summary saying "running"
SUMMARY_RESERVE_BYTES = 256 << 10


def reserve_summary_space(path: Path) -> None:
    """Allocate the blocks the final summary.json will be written into (its partial file), now, while the disk
    has room. Where the file system cannot allocate ahead, the run goes on without a reserve."""
    partial = path / partial_name(SUMMARY_FILE)
    try:
        fd = os.open(partial, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_NOFOLLOW, 0o644)
        try:
            os.posix_fallocate(fd, 0, SUMMARY_RESERVE_BYTES)
        finally:
            os.close(fd)
    except (OSError, AttributeError):
        _remove(partial)


def write_summary(path: Path, summary: dict[str, Any]) -> None:
    """summary.json, replaced atomically: a reader sees the old or the new one, never half of it; no partial
    file is left behind when the write fails."""
    _replace_atomically(path / SUMMARY_FILE, _summary_bytes(summary))


def write_final_summary(path: Path, summary: dict[str, Any]) -> OSError | None:
    """The summary at the end of a run, written into the space reserve_summary_space set aside. When the disk
    takes less than the whole summary, summary.json gets its essentials (scenario, outcome, steps, files), with
    the outcome failed for that reason, and the error is returned; when it takes not even those, the error is
    raised. No partial file is left behind."""
    try:
        _replace_atomically(path / SUMMARY_FILE, _summary_bytes(summary), keep_partial=True)
        return None
    except OSError as exc:
        error = exc
    try:
        _replace_atomically(path / SUMMARY_FILE, _summary_bytes(summary_essentials(summary, error)))
    except OSError:
        raise error from None
    return error


def failed_for(status: str, reason: str | None, problem: str) -> tuple[str, str]:
    """(status, reason) of a run whose results could not all be written: a completed or running run failed,
    any other end kept; the problem appended to the reason."""
    return ("failed" if status in ("completed", "running") else status,
            (reason + "; " if reason else "") + problem)


def summary_write_problem(error: OSError) -> str:
    return f"summary.json could not be written in full: {error.strerror or error}; it holds the outcome only"


def summary_essentials(summary: dict[str, Any], error: OSError) -> dict[str, Any]:
    """What summary.json keeps when the disk cannot take the whole summary: a few kB."""
    outcome = {k: summary.get("outcome", {}).get(k) for k in ("status", "reason", "component", "time_s", "signal")}
    outcome["status"], outcome["reason"] = failed_for(outcome["status"], outcome["reason"],
                                                      summary_write_problem(error))
    outcome["reason"] = outcome["reason"][-8192:]
    return {"scenario": summary.get("scenario"), "outcome": outcome,
            **{k: summary.get(k) for k in ("steps", "start_time_s", "stop_time_s", "wall_time_s", "files")}}


def _summary_bytes(summary: dict[str, Any]) -> bytes:
    return (json.dumps(summary, indent=2, default=_jsonable) + "\n").encode()


def _replace_atomically(target: Path, data: bytes, keep_partial: bool = False) -> None:
    """``target`` replaced by ``data`` in one rename, through its partial file, which keeps its allocated blocks
    (a reserve) and is cut to the data's length. On failure the partial file is removed, unless
    ``keep_partial`` (its reserve is wanted for a shorter retry); either way it stays a file of ours."""
    partial = target.parent / partial_name(target.name)
    try:
        fd = os.open(partial, os.O_WRONLY | os.O_CREAT | os.O_NOFOLLOW, 0o644)
        try:
            view = memoryview(data)
            while view:
                view = view[os.write(fd, view):]
            os.ftruncate(fd, len(data))
        finally:
            os.close(fd)
        os.replace(partial, target)
    except OSError:
        if not keep_partial:
            _remove(partial)
        raise


def _remove(path: Path) -> None:
    try:
        path.unlink()
    except OSError:
        pass


def environment() -> dict[str, str]:
    versions = {"python": sys.version.split()[0], "platform": platform.platform()}
    for pkg in ("quadrotor-cosim", "fmpy", "pythonfmu", "numpy"):
        try:
            from importlib.metadata import version
            versions[pkg] = version(pkg)
        except Exception:
            versions[pkg] = "unknown"
    return versions


def _jsonable(value: Any) -> Any:
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")
