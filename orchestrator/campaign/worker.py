"""One campaign run, executed in a worker process (local pool or Dask): build the variation's scenario at the
given delay, simulate it with the stability monitor, classify it. Never raises: a failure is the run's result.

A job is a plain dict (picklable, self-contained: it carries the scenario text, so Dask workers need the
package but not the campaign's files, except FMU files a scenario names by path).
"""
from __future__ import annotations

import copy
import hashlib
import os
import socket
import threading
import time
import traceback
from pathlib import Path
from typing import Any

_parsed: dict[tuple[str, str], tuple[dict, dict]] = {}
#: pythonfmu FMUs share one interpreter and its GIL: one simulation per process at a time (a Dask worker with
#: several threads still runs them one after the other; use more worker processes instead).
_lock = threading.Lock()


def build_scenario(base: dict[str, Any], delay_s: float, lines: dict | None = None):
    """The variation's LoadedScenario with the varied links at ``delay_s`` (x their scale), the campaign's extra
    connections and the recording the criterion needs."""
    from ..scenario import _load_yaml, scenario_from_mapping

    text, path = base["scenario_text"], base["scenario_path"]
    key = (hashlib.sha256(text.encode()).hexdigest(), path)
    if key not in _parsed:
        _parsed[key] = _load_yaml(text, path)
    raw0, lines0 = _parsed[key]
    raw = copy.deepcopy(raw0)
    conns = raw["connections"]
    for index, scale in base["links"]:
        conns[index]["delay"] = float(f"{scale * delay_s:.12g}")
    conns.extend(copy.deepcopy(base["add_connections"]))
    record = raw.get("record") if isinstance(raw.get("record"), dict) else {}
    interval = base["record"]["interval"] or record.get("interval")
    raw["record"] = {"variables": list(base["record"]["variables"])}
    if interval is not None:
        raw["record"]["interval"] = interval
    return scenario_from_mapping(raw, path, lines if lines is not None else lines0, base["overrides"])


def execute(job: dict[str, Any]) -> dict[str, Any]:
    with _lock:
        return _execute(job)


def _execute(job: dict[str, Any]) -> dict[str, Any]:
    from ..simulation import simulate
    from ..system import resolve
    from .stability import Criterion, StabilityMonitor, classify

    wall0 = time.perf_counter()
    result: dict[str, Any] = {"variation": job["variation"], "units": job["units"], "delay_s": job["delay_s"],
                              "verdict": "error", "status": "error", "reason": "", "error": None, "metrics": {},
                              "time_reached_s": None, "stop_time_s": None, "steps": 0,
                              "worker": f"{socket.gethostname()}:{os.getpid()}"}
    try:
        criterion = Criterion.from_dict(job["criterion"])
        loaded = build_scenario(job["base"], job["delay_s"])
        cache = os.environ.get("QCS_FMU_CACHE")
        system = resolve(loaded, Path(cache) if cache else None)
        changed = {n: c.model.guid for n, c in system.components.items()
                   if n in job.get("fmus", {}) and c.model.guid != job["fmus"][n]}
        if changed:  # an FMU was rebuilt from changed sources since the campaign started: not this campaign
            result.update(verdict="stale", reason=f"FMU GUIDs changed since the campaign started: {changed}")
            result["wall_time_s"] = time.perf_counter() - wall0
            return result
        labels = [f"{c}.{v.name}" for c, v in system.record]
        cols, dev_cols = criterion.columns(labels)
        monitor = StabilityMonitor(criterion, cols, system.base_step, system.start_time)
        master, recorder, outcome = simulate(system, False, [monitor])
        stop = system.start_time + system.n_steps * system.base_step
        verdict, reason, metrics = classify(criterion, outcome.status, outcome.reason or "", recorder.rows, cols,
                                            dev_cols, system.start_time, stop)
        result.update(verdict=verdict, status=outcome.status, reason=reason, metrics=metrics,
                      time_reached_s=outcome.time, stop_time_s=stop, steps=outcome.steps)
        if outcome.status == "failed":
            result["error"] = outcome.reason + ("\n" + "\n".join(outcome.fmu_log[-30:]) if outcome.fmu_log else "")
    except Exception as exc:  # the run's own failure: recorded, never the campaign's
        result.update(verdict="error", status="error", reason=f"{type(exc).__name__}: {exc}".splitlines()[0],
                      error=traceback.format_exc())
    result["wall_time_s"] = time.perf_counter() - wall0
    return result
