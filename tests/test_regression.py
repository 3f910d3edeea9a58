"""Every shipped scenario of Chapters 3-5 and the validation set, rerun and compared with stored results.

Same bits where the arithmetic is fully determined. Since issue 19 every result of the models is made of IEEE-754
additions, multiplications, divisions and square roots in an order fixed by our code (fmus/models/portable_linalg.py
replaces BLAS, LAPACK and numpy's CPU-dispatched loops; the wind's covariance factor is a Cholesky factor, not an
eigendecomposition), numpy's PCG64 streams, and the C library's transcendental functions (math.sin, cos, atan2,
exp...). The first two give the same bits on every CPU and library build (tests/test_portable_bits.py runs the
scenarios under other BLAS kernels, numpy SIMD paths and thread counts); the third does not: glibc on x86_64
selects FMA-compiled variants of sin, cos, exp, ... on CPUs that have FMA, which differ from the others in the last
bit for about 1 in 1500 arguments, and other C libraries (musl, macOS, Windows) may differ again. So:

* where this machine's libm gives the same bits as the recording machine's (LIBM_FINGERPRINT: the bits of those
  functions over fixed arguments), every recorded value must be bit-identical to the stored one;
* elsewhere every value must agree to RTOL relative, with an absolute floor of RTOL times the largest magnitude of
  the variable (all elements of a vector variable: inner.tau[1..3]) and at least SCALE_MIN. The floor is per
  variable because an element that stays near zero while the others do not is rounding noise of the others (the
  yaw torque of a hover without yaw motion, 1e-4 N m made of terms a thousand times larger; the roll command while
  the triangle's first edge runs along n1, 1e-17 rad). RTOL = 1e-12 leaves a margin of 10^4 over what a libm
  variant does: with glibc's non-FMA variants (GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA, checked by
  tests/test_portable_bits.py) and the SSE3 BLAS kernels, 29 of the 37 scenarios stay bit-identical and the largest
  deviation of the others is 8.6e-17 relative (the yaw angle of the Section 4.5.1 runs); a change of the model
  moves results by far more (the reordered sums of issue 19 alone moved the predictor's z(t - D) - x_D by 1.7e-11).

Long scenarios are shortened to STOP_TIME_FAST (1 ms steps) or STOP_TIME_SLOW (10 ms steps) so that the file
stays fast; the delays, disturbances and saturations of the scenarios act within that time.

Record again (only when a change of results is intended and explained in the commit):
    python tests/test_regression.py --record
"""
from __future__ import annotations

import hashlib
import math
import struct
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data" / "regression"
SCENARIO_DIRS = ("chapter3", "chapter4", "chapter5", "validation")
RTOL = 1e-12
SCALE_MIN = 1e-3
LIBM_FUNCTIONS = ("sin", "cos", "tan", "exp", "log", "log1p", "atan", "atan2", "asin", "acos", "hypot", "pow")
# simulated seconds per scenario: 1 kHz scenarios are shortened to this much; 10 ms ones run longer
STOP_TIME_FAST = 2.5
STOP_TIME_SLOW = 15.0


def scenarios() -> list[Path]:
    return sorted(p for d in SCENARIO_DIRS for p in (ROOT / "scenarios" / d).glob("*.yaml"))


def stop_time_for(path: Path) -> float:
    from orchestrator.scenario.schema import load_document

    raw, _, _ = load_document(path)  # (a variant's base_step may be in its base)
    limit = STOP_TIME_FAST if float(raw["base_step"]) < 0.005 else STOP_TIME_SLOW
    return min(float(raw["stop_time"]), limit)


def libm_fingerprint() -> str:
    """SHA-256 of the C library's results for the functions the models call, over fixed arguments.

    The arguments are many (4096 per function) so that the variants that differ in 1 of 1500 results are told
    apart; they come from a fixed PCG64 stream and are rounded to float64 by IEEE operations only.
    """
    import numpy as np

    args = np.random.Generator(np.random.PCG64(19)).uniform(-1.0, 1.0, 4096).tolist()
    h = hashlib.sha256()
    for name in LIBM_FUNCTIONS:
        f = getattr(math, name)
        if name in ("atan2", "hypot"):
            values = [f(a, 0.75) for a in args]
        elif name == "pow":
            values = [f(abs(a) * 4.0, 1.37) for a in args]
        elif name in ("log", "log1p"):
            values = [f(abs(a) * 8.0 + 1e-3) for a in args]
        elif name in ("asin", "acos"):
            values = [f(a) for a in args]
        else:
            values = [f(a * 12.0) for a in args]
        h.update(name.encode() + struct.pack(f"<{len(values)}d", *values))
    return h.hexdigest()


def rows_digest(rows) -> str:
    import numpy as np

    return hashlib.sha256(np.ascontiguousarray(rows, dtype="<f8").tobytes()).hexdigest()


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
                            status=np.array(result.outcome.status), libm=np.array(libm_fingerprint()))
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


def deviations(labels, want, got) -> np.ndarray:
    """|got - want| in units of each value's tolerance: RTOL relative, floored per variable (module docstring)."""
    floor = RTOL * np.maximum(variable_max(["time"] + list(labels), want), SCALE_MIN)
    scale = np.maximum(RTOL * np.abs(want), floor)
    both_nan = np.isnan(got) & np.isnan(want)
    return np.where(both_nan, 0.0, np.abs(got - want) / scale)


#: compared in the slow pass only: within the compared time each is made of what a quick case compares. The
#: switch of predictor_switched_on (10 s) and the freeze of hover_vicon_freeze come after STOP_TIME_FAST: their
#: recorded rows are those of the quick known_delay_no_predictor and hover, bit for bit (SAME_ROWS_AS, checked by
#: test_the_slow_only_scenarios_record_what_a_quick_case_does); the other two are the full plant (quick:
#: known_delay_predictor_full_plant, section_4_6_*_full_plant) under a loop the quick pass compares on the simple
#: plant (known_delay_no_predictor, unknown_delay)
SAME_ROWS_AS = {"chapter4/section_4_5_1_predictor_switched_on": "chapter4/section_4_5_1_known_delay_no_predictor",
                "chapter3/section_3_4_hover_vicon_freeze": "chapter3/section_3_4_hover"}
SLOW_PASS_ONLY = (*SAME_ROWS_AS, "chapter4/section_4_5_1_known_delay_no_predictor_full_plant",
                  "chapter4/section_4_5_1_unknown_delay_full_plant")


@pytest.mark.parametrize("path", [pytest.param(p, marks=pytest.mark.slow) if _id(p) in SLOW_PASS_ONLY else p
                                  for p in scenarios()], ids=_id)
def test_results_equal_the_recorded_ones(path):
    stored = np.load(data_file(path))
    result = simulate(path)
    assert result.outcome.status == str(stored["status"])
    assert list(result.labels) == list(stored["labels"])
    want, got = stored["rows"], result.rows
    assert got.shape == want.shape
    dev = deviations(stored["labels"], want, got)
    worst = np.nanmax(np.where(np.isnan(dev), np.inf, dev)) if dev.size else 0.0
    row, col = np.unravel_index(int(np.argmax(np.where(np.isnan(dev), np.inf, dev))), dev.shape)
    label = "time" if col == 0 else result.labels[col - 1]
    where = (f"largest deviation {worst:.3g} of the tolerance in {label} at t = {want[row, 0]}: "
             f"{got[row, col]!r} instead of {want[row, col]!r}")
    if libm_fingerprint() == str(stored["libm"]):
        # this libm computes what the recording machine's did: nothing else may change a bit
        assert rows_digest(got) == rows_digest(want), f"not bit-identical with the same libm; {where}"
    else:
        assert worst <= 1.0, f"{int((dev > 1.0).sum())} values differ beyond the tolerance; {where}"


@pytest.mark.parametrize("slow, quick", SAME_ROWS_AS.items())
def test_the_slow_only_scenarios_record_what_a_quick_case_does(slow, quick):
    """Why these can be left to the slow pass: over the compared time each is a quick case, its event still
    ahead."""
    left, compared = (np.load(DATA / f"{name.replace('/', '__')}.npz") for name in (slow, quick))
    assert list(left["labels"]) == list(compared["labels"])
    assert rows_digest(left["rows"]) == rows_digest(compared["rows"])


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
