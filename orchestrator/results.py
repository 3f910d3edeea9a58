"""Results folders: the recorded time series (CSV, Parquet when pyarrow is installed) and summary.json.

A results folder that exists is never written into unless the user says --force; the run writes whatever it
recorded even when it failed, diverged or was interrupted, and summary.json says how it ended.
"""
from __future__ import annotations

import json
import os
import platform
import sys
from pathlib import Path
from typing import Any

import numpy as np

from .errors import UserError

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
        (path / MARKER_FILE).write_text(json.dumps({"written_by": "orchestrator run", "files": list(files)},
                                                   indent=1) + "\n", encoding="utf-8")
    except OSError as exc:
        raise UserError(f"cannot use {path} as the results folder: {exc.strerror or exc}") from None
    return path


#: the mark `orchestrator plot` puts in the metadata of every figure it writes (orchestrator/plots.py)
PLOT_MARK = "orchestrator.plots"


def written_by_plot(path: Path) -> bool:
    return (path.suffix in (".png", ".svg", ".pdf") and path.is_file() and not path.is_symlink()
            and PLOT_MARK.encode() in path.read_bytes())


def _clear_ours(path: Path, entries: list[Path]) -> None:
    marker = path / MARKER_FILE
    if not marker.is_file() or marker.is_symlink():
        raise UserError(f"--force: {path} was not written by orchestrator run (it has no {MARKER_FILE}), so it "
                        f"is not cleared; choose another --out or empty it yourself")
    try:
        listed = set(json.loads(marker.read_text(encoding="utf-8"))["files"]) | {MARKER_FILE}
    except (ValueError, KeyError, TypeError, UnicodeDecodeError):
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
    partial = Path(path) / ".timeseries.parquet.partial"
    with pq.ParquetWriter(partial, reader.schema) as writer:
        for batch in reader:
            writer.write_batch(batch)
    os.replace(partial, Path(path) / "timeseries.parquet")
    return ["timeseries.parquet"]


def read_series(path: Path) -> tuple[list[str], np.ndarray]:
    """Labels and rows of a results folder's CSV (also accepts the CSV path itself)."""
    path = Path(path)
    csv = path / SERIES_FILE if path.is_dir() else path
    with open(csv, encoding="utf-8") as f:
        labels = f.readline().strip().split(",")
    data = np.loadtxt(csv, delimiter=",", skiprows=1, ndmin=2)
    return labels, data


def write_summary(path: Path, summary: dict[str, Any]) -> None:
    """summary.json, replaced atomically: a reader sees the old or the new one, never half of it."""
    partial = path / f".{SUMMARY_FILE}.partial"
    partial.write_text(json.dumps(summary, indent=2, default=_jsonable) + "\n", encoding="utf-8")
    os.replace(partial, path / SUMMARY_FILE)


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
