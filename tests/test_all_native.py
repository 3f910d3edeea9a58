"""Every shipped scenario run with all components native (`implementation: native`) equals its Python run (issue 21,
"Equal results"): every recorded signal, bit for bit, the random draws of the wind, the sensors and the camera
included. Each twin's own tests compare it alone, swapped into the scenarios that use it; this file flies them all
together, as a user who sets `--set implementation=native` does.

The quick pass flies the disturbed Chapter 5 line (plant, inner and outer loop, reference, wind and noisy sensors
native) and the Section 4.5.2 visual servoing (camera, IBVS and its predictor) for a second each; the exhaustive
sweep flies every shipped scenario over its whole length."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import orchestrator

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = sorted(str(p.relative_to(ROOT / "scenarios")) for p in (ROOT / "scenarios").glob("*/*.yaml")
                   if p.parent.name not in ("campaigns", "comparisons", "hil"))
#: (campaigns and comparisons are files of other kinds over these scenarios; the HIL ones need a PX4 peer, and
#: the MAVLink bridge has no twin: it is the Python end of a MAVLink link)


def both_runs(scenario: str, stop_time: float | None):
    """The scenario run as shipped (Python) and all native (to stop_time, or its whole length), both completed."""
    runs = []
    for implementation in ("python", "native"):
        length = [f"stop_time={stop_time}"] if stop_time is not None else []
        result = orchestrator.run(ROOT / "scenarios" / scenario, set=length + [f"implementation={implementation}"])
        assert result.outcome.status == "completed", (implementation, result.outcome.reason)
        runs.append(result)
    return runs


def assert_all_native_equals_python(scenario: str, stop_time: float | None) -> None:
    python, native = both_runs(scenario, stop_time)
    ran, python_ran = native.summary["components"], python.summary["components"]
    # every component ran its twin: the model of the Python one with a C, and says so
    for name, component in ran.items():
        assert component["implementation"] == "native", (name, component)
        assert component["model_identifier"] == python_ran[name]["model_identifier"] + "C", (name, component)
        assert python_ran[name]["implementation"] == "python", (name, python_ran[name])
    assert python.labels == native.labels
    a, b = np.asarray(python.rows, dtype=float), np.asarray(native.rows, dtype=float)
    assert a.shape == b.shape and a.shape[0] > 40, a.shape  # rows at 50 Hz or faster
    assert a.tobytes() == b.tobytes(), (scenario, np.abs(a - b).max())


@pytest.mark.parametrize("scenario", ["chapter5/section_5_4_line_delay_125_disturbed.yaml",
                                      "chapter4/section_4_5_2_visual_servoing.yaml"])
def test_all_native_equals_python_bit_for_bit(scenario):
    assert_all_native_equals_python(scenario, 1.0)


def test_the_sweep_is_every_shipped_thesis_and_validation_scenario():
    assert len(SCENARIOS) >= 39 and "chapter3/section_3_4_hover.yaml" in SCENARIOS
    assert all(not s.startswith(("campaigns/", "comparisons/", "hil/")) for s in SCENARIOS)


@pytest.mark.slow
@pytest.mark.exhaustive
@pytest.mark.parametrize("scenario", SCENARIOS, ids=[Path(s).stem for s in SCENARIOS])
def test_every_shipped_scenario_all_native_equals_python(scenario):
    assert_all_native_equals_python(scenario, None)  # over its whole length
