"""The Python API: what ``orchestrator run`` does, for notebooks and scripts.

    import orchestrator

    result = orchestrator.run("scenarios/chapter3/section_3_4_hover.yaml", set={"stop_time": 5})
    result.outcome.status, result.time, result["plant.p[3]"]     # numpy arrays
    result.frame()                                                  # a pandas DataFrame (the frame extra)
    result.figures()                                                # the thesis figures (matplotlib)
    result.save("results/hover")                                    # the folder `orchestrator run` writes

Nothing is written unless asked (``out=`` or ``save``). A scenario is a file or a mapping with the keys of a
scenario file; ``set`` takes what ``--set`` takes, as a mapping ``{"outer.k1": [0.9, 0.9, 0.9], "stop_time": 5}``
or as ``"KEY=VALUE"`` strings. Bad input raises ``orchestrator.UserError`` with the same one-paragraph message
the CLI prints. The CLI's ``run`` command calls :func:`run`.
"""
from __future__ import annotations

import copy
import json
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from orchestrator.errors import UserError
from orchestrator.engine.master import Outcome
from orchestrator.engine.results import SERIES_FILE, SUMMARY_FILE, prepare_output_dir, write_series, write_summary
from orchestrator.scenario.schema import LoadedScenario, load_scenario, merge_bases, scenario_from_mapping, set_value

Overrides = Mapping[str, Any] | Sequence[str] | None


def load(scenario: str | Path | Mapping[str, Any] | LoadedScenario, set: Overrides = None,
         base_dir: str | Path | None = None) -> LoadedScenario:
    """A validated scenario from a file or a mapping, with overrides applied. A mapping's relative FMU paths are
    taken from ``base_dir`` (default: the current folder)."""
    if isinstance(scenario, LoadedScenario):
        if set:
            raise UserError("load: overrides apply to a scenario file or mapping, not to an already loaded scenario")
        return scenario
    strings, values = _split(set)
    if isinstance(scenario, Mapping):
        raw = copy.deepcopy(dict(scenario))
        where = Path(base_dir or ".").resolve() / "<scenario mapping>"
        lines, bases = {}, []
        if "base" in raw:  # (relative to base_dir) merged before the overrides, as for a file
            raw, lines, bases = merge_bases(raw, {}, where)
        for target, value in values.items():
            set_value(raw, target, value, str(where))
        loaded = scenario_from_mapping(raw, where, lines, strings, bases)
    else:
        loaded = load_scenario(scenario, strings)
        for target, value in values.items():
            set_value(loaded.raw, target, value, str(loaded.path))
        if values:
            loaded = scenario_from_mapping(loaded.raw, loaded.path, loaded.lines, None, loaded.bases)
            loaded.overrides = strings
    loaded.overrides = list(loaded.overrides) + [f"{k}={json.dumps(v, default=str)}" for k, v in values.items()]
    return loaded


def _split(set: Overrides) -> tuple[list[str], dict[str, Any]]:
    if set is None:
        return [], {}
    if isinstance(set, Mapping):
        return [], dict(set)
    if isinstance(set, str):
        return [set], {}
    return list(set), {}


def run(scenario: str | Path | Mapping[str, Any] | LoadedScenario, *, set: Overrides = None,
        out: str | Path | None = None, force: bool = False, timeout: float | None = None,
        isolate: bool | None = None, progress: bool | None = False, fmu_cache: str | Path | None = None,
        observers: list | None = None, realtime: float | None = None) -> "Result":
    """Run a scenario. Without ``out`` the results stay in memory; with it they are streamed into that folder
    as ``orchestrator run`` does. ``isolate`` (default: when writing) runs the simulation in a watched child
    process, so a crashing FMU is reported instead of taking this process down; ``timeout`` is a wall-clock limit
    in seconds (status ``timeout``); ``realtime`` paces the run to the wall clock at that factor (1 = real time),
    as ``orchestrator run --realtime`` does (summary["realtime"] reports the lateness per step)."""
    from orchestrator.engine.simulation import run_scenario

    loaded = load(scenario, set)
    isolate = (out is not None) if isolate is None else isolate
    result = run_scenario(loaded, out=None if out is None else Path(out), force=force, progress=progress,
                          fmu_cache=None if fmu_cache is None else Path(fmu_cache), write=out is not None,
                          observers=observers, isolate=isolate, timeout=timeout, realtime=realtime)
    return Result(result)


def compare(comparison: str | Path, *, out: str | Path | None = None, rerun: bool = False,
            progress: bool | None = False, formats: Sequence[str] = ("png",)) -> list[Path]:
    """Draw the overlays of a comparison file (scenarios/comparisons/*.yaml) into ``out`` (default
    results/<file name>), running first each of its runs whose results folder (``out``/NN-label) is missing, did
    not finish, or holds another scenario than the file now gives (the scenario hash after overrides differs);
    ``rerun`` runs them all again. A failed or diverged run is drawn with its status in its label. Returns the
    figure files written."""
    from orchestrator.analysis.plots import load_comparison, plot_overlays

    spec = load_comparison(comparison)
    out = Path(out) if out is not None else Path("results") / spec.path.stem
    folders = []
    for entry in spec.runs:
        folder = out / entry.key
        loaded = load(entry.scenario, entry.overrides)
        if rerun or not _has_run(folder, loaded.hash()):
            run(loaded, out=folder, force=True, progress=progress)
        folders.append(folder)
    return plot_overlays(folders, out, labels=[e.label for e in spec.runs], styles=[e.style for e in spec.runs],
                         formats=formats, only=spec.figures, title=spec.title)


def _has_run(folder: Path, scenario_hash: str) -> bool:
    """Whether the folder holds a finished run of the scenario with this hash."""
    from orchestrator.analysis.plots import read_summary

    if not ((folder / SUMMARY_FILE).is_file() and (folder / SERIES_FILE).is_file()):
        return False
    summary = read_summary(folder / SUMMARY_FILE)
    return ((summary.get("scenario") or {}).get("sha256") == scenario_hash
            and (summary.get("outcome") or {}).get("status") not in (None, "running"))


class Result:
    """A finished run: its outcome, summary and recorded columns."""

    def __init__(self, run_result):
        self._run = run_result
        self.outcome: Outcome = run_result.outcome
        self.summary: dict = run_result.summary
        self.out_dir: Path | None = run_result.out_dir
        #: the recorded variables, "component.variable", in column order
        self.labels: list[str] = list(run_result.labels)

    @property
    def ok(self) -> bool:
        return self.outcome.status == "completed"

    @property
    def rows(self) -> np.ndarray:
        """time and every recorded variable, one row per recorded communication point"""
        return self._run.rows

    @property
    def time(self) -> np.ndarray:
        return self.rows[:, 0]

    def __getitem__(self, label: str) -> np.ndarray:
        if label == "time":
            return self.time
        if label not in self.labels:
            from orchestrator.errors import did_you_mean

            raise KeyError(f"{label!r} was not recorded{did_you_mean(label, self.labels)}")
        return self.rows[:, 1 + self.labels.index(label)]

    def columns(self) -> dict[str, np.ndarray]:
        return {"time": self.time, **{label: self.rows[:, 1 + i] for i, label in enumerate(self.labels)}}

    def frame(self):
        """The recording as a pandas DataFrame indexed by time (needs pandas: pip install 'quadrotor-cosim[frame]')."""
        from orchestrator.extras import require

        pd = require("pandas", "Result.frame()", instead="result.columns() gives the same columns as numpy arrays")
        return pd.DataFrame({label: self.rows[:, 1 + i] for i, label in enumerate(self.labels)},
                            index=pd.Index(self.time, name="time"))

    def save(self, folder: str | Path, force: bool = False) -> Path:
        """Write the results folder ``orchestrator run`` writes (CSV, summary.json and the scenario as run);
        returns it."""
        from orchestrator.engine.simulation import RESULT_FILES, SCENARIO_COPY

        folder = prepare_output_dir(Path(folder), force, RESULT_FILES)
        summary = dict(self.summary)
        summary["files"] = write_series(folder, self.labels, self.rows) + [SUMMARY_FILE, SCENARIO_COPY]
        write_summary(folder, summary)
        (folder / SCENARIO_COPY).write_text(self._run.system.scenario.resolved_text(), encoding="utf-8")
        return folder

    def figures(self, only: Sequence[str] | None = None) -> dict[str, Any]:
        """The thesis figures the recording allows (matplotlib Figures, by name), without leaving files."""
        from orchestrator.analysis.plots import make_figures

        if self.out_dir is not None and (self.out_dir / SERIES_FILE).exists():
            return make_figures(self.out_dir, only=only)
        with tempfile.TemporaryDirectory(prefix="qcs_figures_") as tmp:
            return make_figures(self.save(Path(tmp) / "results"), only=only)

    def plot(self, folder: str | Path | None = None, only: Sequence[str] | None = None) -> list[Path]:
        """Draw the figures as PNG files into the results folder (``folder``, or the run's own ``out``)."""
        from orchestrator.analysis.plots import plot_results

        target = Path(folder) if folder is not None else self.out_dir
        if target is None:
            raise UserError("Result.plot: this run kept its results in memory; give a folder (it is saved there "
                            "first) or use figures()")
        if not (target / SERIES_FILE).exists():
            self.save(target)
        return plot_results(target, only=only)

    def __repr__(self) -> str:
        return (f"<Result {self.summary['scenario']['name']}: {self.outcome.status} at t = {self.outcome.time} s, "
                f"{len(self.rows)} rows x {len(self.labels)} variables>")
