"""Results folders: the recorded time series (CSV, Parquet when pyarrow is installed) and summary.json.

A results folder that exists is never written into unless the user says --force; the run writes whatever it
recorded even when it failed, diverged or was interrupted, and summary.json says how it ended.
"""
from __future__ import annotations

import json
import platform
import shutil
import sys
from pathlib import Path
from typing import Any

import numpy as np

from .errors import UserError

SERIES_FILE = "timeseries.csv"
SUMMARY_FILE = "summary.json"


def prepare_output_dir(path: Path, force: bool) -> Path:
    path = Path(path)
    if path.exists():
        if not path.is_dir():
            raise UserError(f"--out {path} exists and is not a folder")
        if any(path.iterdir()):
            if not force:
                raise UserError(f"results folder {path} already exists and is not empty; choose another with "
                                f"--out or pass --force to replace its contents")
            for child in path.iterdir():
                shutil.rmtree(child) if child.is_dir() else child.unlink()
    path.mkdir(parents=True, exist_ok=True)
    return path


def write_series(path: Path, labels: list[str], rows: np.ndarray) -> list[str]:
    """CSV with a ``time`` column; %.17g round-trips every double, so a rerun can be compared bit for bit."""
    written = [SERIES_FILE]
    header = ",".join(["time"] + labels)
    np.savetxt(path / SERIES_FILE, rows, delimiter=",", header=header, comments="", fmt="%.17g")
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return written
    table = pa.table({name: rows[:, i] for i, name in enumerate(["time"] + labels)})
    pq.write_table(table, path / "timeseries.parquet")
    written.append("timeseries.parquet")
    return written


def read_series(path: Path) -> tuple[list[str], np.ndarray]:
    """Labels and rows of a results folder's CSV (also accepts the CSV path itself)."""
    path = Path(path)
    csv = path / SERIES_FILE if path.is_dir() else path
    with open(csv, encoding="utf-8") as f:
        labels = f.readline().strip().split(",")
    data = np.loadtxt(csv, delimiter=",", skiprows=1, ndmin=2)
    return labels, data


def write_summary(path: Path, summary: dict[str, Any]) -> None:
    (path / SUMMARY_FILE).write_text(json.dumps(summary, indent=2, default=_jsonable) + "\n", encoding="utf-8")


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
