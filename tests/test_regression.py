"""Every shipped scenario of Chapters 3-5 and the validation set, rerun and compared with stored results (issue 15).

The stored results (tests/data/regression/*.npz) were recorded with the model math as it was before it was
rewritten for speed; every recorded row must agree to 1e-12 relative, with an absolute floor for values near
zero of 1e-12 times the largest magnitude of the variable (all elements of a vector variable: inner.tau[1..3]).
The floor is per variable, not per element, because an element that stays near zero while the others do not is
rounding noise of the others: the yaw torque of a hover without yaw motion (1e-4 N m made of terms a thousand
times larger), the yaw rate of a planar run (1e-37 rad/s). For the same reason a variable that is noise
altogether (the roll command while the triangle's first edge runs along n1, 1e-17 rad) takes its floor from a
magnitude of at least SCALE_MIN (SI units: 1e-15 absolute; every signal here that is not noise is larger).
Bitwise equality is out of reach: numpy's 3x3 matrix products go through OpenBLAS (fused multiply-adds) and its
exp differs from libm's in the last bit, where the float code uses plain products and math.exp; those last-bit
differences are all that is left (the worst value is 0.18 of its tolerance when this was written).

Long scenarios are shortened to STOP_TIME_FAST (1 ms steps) or STOP_TIME_SLOW (10 ms steps) so that the file
stays fast; the delays, disturbances and saturations of the scenarios act within that time.

Record again (only when a change of results is intended and explained):
    python tests/test_regression.py --record
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data" / "regression"
SCENARIO_DIRS = ("chapter3", "chapter4", "chapter5", "validation")
RTOL = 1e-12
SCALE_MIN = 1e-3
# simulated seconds per scenario: 1 kHz scenarios are shortened to this much; 10 ms ones run longer
STOP_TIME_FAST = 2.5
STOP_TIME_SLOW = 15.0


def scenarios() -> list[Path]:
    return sorted(p for d in SCENARIO_DIRS for p in (ROOT / "scenarios" / d).glob("*.yaml"))


def stop_time_for(path: Path) -> float:
    import yaml

    raw = yaml.safe_load(path.read_text())
    limit = STOP_TIME_FAST if float(raw["base_step"]) < 0.005 else STOP_TIME_SLOW
    return min(float(raw["stop_time"]), limit)


def data_file(path: Path) -> Path:
    return DATA / f"{path.parent.name}__{path.stem}.npz"


def simulate(path: Path):
    import orchestrator

    result = orchestrator.run(path, set={"stop_time": stop_time_for(path)})
    return result


def record() -> None:
    DATA.mkdir(parents=True, exist_ok=True)
    for path in scenarios():
        result = simulate(path)
        np.savez_compressed(data_file(path), rows=result.rows, labels=np.array(result.labels),
                            status=np.array(result.outcome.status))
        print(f"{path.relative_to(ROOT)}: {result.outcome.status}, {result.rows.shape}")


def variable_max(labels: list[str], rows: np.ndarray) -> np.ndarray:
    """Per column: the largest magnitude over every element of its variable (``a.b[2]`` belongs to ``a.b``)."""
    column_max = np.nanmax(np.abs(rows), axis=0, initial=0.0)
    base = [label.split("[")[0] for label in labels]
    largest: dict[str, float] = {}
    for name, value in zip(base, column_max):
        largest[name] = max(largest.get(name, 0.0), float(value))
    return np.array([largest[name] for name in base])


def _id(path: Path) -> str:
    return f"{path.parent.name}/{path.stem}"


@pytest.mark.parametrize("path", scenarios(), ids=_id)
def test_results_equal_the_recorded_ones(path):
    stored = np.load(data_file(path))
    result = simulate(path)
    assert result.outcome.status == str(stored["status"])
    assert list(result.labels) == list(stored["labels"])
    want, got = stored["rows"], result.rows
    assert got.shape == want.shape
    floor = RTOL * np.maximum(variable_max(["time"] + list(stored["labels"]), want), SCALE_MIN)
    diff = np.abs(got - want)
    bad = ~(diff <= np.maximum(RTOL * np.abs(want), floor)) & ~(np.isnan(got) & np.isnan(want))
    if bad.any():
        row, col = np.argwhere(bad)[0]
        label = "time" if col == 0 else result.labels[col - 1]
        pytest.fail(f"{int(bad.sum())} values differ; first: {label} at t = {want[row, 0]}: "
                    f"{got[row, col]!r} instead of {want[row, col]!r}")


def test_every_shipped_scenario_has_recorded_results():
    missing = [_id(p) for p in scenarios() if not data_file(p).exists()]
    assert not missing, f"no recorded results for {missing}: python tests/test_regression.py --record"


if __name__ == "__main__":
    if sys.argv[1:] == ["--record"]:
        sys.path.insert(0, str(ROOT))
        record()
    else:
        sys.exit("usage: python tests/test_regression.py --record")


@pytest.mark.parametrize("rotor_torques", [True, False])
def test_plant_publishes_its_rotor_speeds(rotor_torques):
    """plant.rotor_speed (not in the recorded scenarios) is the speeds the plant simulates, 0 when it simulates none:
    hover speed sqrt(m g / (4 c_f)) = 679 rad/s at the start, moving with the commands afterwards."""
    import math

    import orchestrator
    import yaml

    raw = yaml.safe_load((ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml").read_text())
    raw.update(stop_time=0.05, record={"interval": 0.001, "variables": ["plant.rotor_speed"]})
    raw["components"]["plant"]["parameters"]["rotor_inertia_torques"] = rotor_torques
    if not rotor_torques:
        raw["components"]["plant"]["parameters"]["motor_time_constant"] = 0.0
    result = orchestrator.run(raw)
    speeds = np.column_stack([result[f"plant.rotor_speed[{i}]"] for i in range(1, 5)])
    if not rotor_torques:
        assert not speeds.any()
        return
    assert speeds[0] == pytest.approx([math.sqrt(1.6 * 9.8 / (4 * 8.5e-6))] * 4, rel=1e-12)
    assert np.abs(speeds[-1] - speeds[0]).max() > 1.0
