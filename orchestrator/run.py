"""One simulation run: scenario file -> system -> master with observers -> results folder."""
from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .fmu import step_kernel_note
from .master import Master, Outcome
from .observers import DivergenceGuard, ProgressBar, Recorder
from .results import environment, prepare_output_dir, write_series, write_summary
from .scenario import LoadedScenario, load_scenario
from .system import System, resolve


@dataclass
class RunResult:
    system: System
    outcome: Outcome
    labels: list[str]
    rows: np.ndarray
    summary: dict
    out_dir: Path | None

    def column(self, label: str) -> np.ndarray:
        return self.rows[:, 1 + self.labels.index(label)]

    @property
    def time(self) -> np.ndarray:
        return self.rows[:, 0]


def simulate(system: System, progress: bool | None = False,
             observers: list | None = None) -> tuple[Master, Recorder, Outcome]:
    """Run a resolved system. ``observers`` are added after the divergence guard and the progress bar; they
    find the recording as ``master.recorder`` (a campaign's stability monitor ends diverging runs early)."""
    extra = list(observers or [])
    labels = [f"{c}.{v.name}" for c, v in system.record]
    recorder = Recorder(system.record_every, system.n_steps, labels)
    observers = [DivergenceGuard(system.scenario.spec.divergence_limit, recorder)]
    if progress is not False:
        observers.append(ProgressBar(system.n_steps, progress))
    observers.extend(extra)
    master = Master(system, observers, recorder)
    outcome = master.run()
    return master, recorder, outcome


def summarize(system: System, master: Master, outcome: Outcome) -> dict:
    sim_time = outcome.steps * system.base_step
    return {
        "scenario": {"name": system.scenario.name, "file": str(system.scenario.path),
                     "sha256": system.scenario.hash(), "overrides": system.scenario.overrides,
                     "thesis": system.scenario.spec.thesis},
        "outcome": {"status": outcome.status, "reason": outcome.reason, "component": outcome.component,
                    "time_s": outcome.time, "fmu_log": outcome.fmu_log[-50:]},
        "algorithm": system.algorithm,
        "step_kernel": master.step_kernel,
        "execution_order": system.order,
        "base_step_s": system.base_step,
        "start_time_s": system.start_time,
        "stop_time_s": system.start_time + system.n_steps * system.base_step,
        "steps": outcome.steps,
        "seed": system.scenario.spec.seed,
        "wall_time_s": outcome.wall_time,
        "real_time_factor": (sim_time / outcome.wall_time) if outcome.wall_time > 0 else None,
        "components": {
            name: {"fmu": str(c.model.path), "model_identifier": c.model.model_identifier, "guid": c.model.guid,
                   "generation_tool": c.model.generation_tool, "step_s": c.step, "seed": c.seed,
                   "feedthrough_inputs": sorted(c.feedthrough_inputs)}
            for name, c in system.components.items()},
        "connections": master.lags(),
        "notes": system.notes,
        "versions": environment(),
    }


def run_scenario(path: str | Path, *, out: Path | None = None, force: bool = False,
                 overrides: list[str] | None = None, progress: bool | None = None,
                 fmu_cache: Path | None = None, write: bool = True, observers: list | None = None) -> RunResult:
    loaded: LoadedScenario = load_scenario(path, overrides)
    system = resolve(loaded, fmu_cache)
    out_dir = None
    if write:
        out_dir = prepare_output_dir(out if out is not None else Path("results") / loaded.path.stem, force)
    for note in system.notes + [n for n in [step_kernel_note()] if n]:
        print(f"note: {note}", file=sys.stderr)
    master, recorder, outcome = simulate(system, progress, observers)
    summary = summarize(system, master, outcome)
    if out_dir is not None:
        summary["files"] = write_series(out_dir, recorder.labels, recorder.rows) + ["summary.json"]
        write_summary(out_dir, summary)
    return RunResult(system, outcome, recorder.labels, recorder.rows, summary, out_dir)
