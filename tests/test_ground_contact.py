"""Ground contact of the quadrotor plant (issue 20, item 2): off, the plant is the thesis' (same bits on a flight
that passes where the ground would be); on, a vehicle rests, arms, takes off, lands, falls to the ground when its
thrust is cut and stays there, never below the ground, and friction stops it sliding."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
#: the flight through the ground recorded with the plant as it was before ground contact existed
THROUGH_THE_GROUND = ROOT / "tests" / "data" / "ground_contact" / "section_3_4_hover_through_the_ground.npz"


def through_the_ground(**plant_parameters) -> dict:
    """The Section 3.4 hover (full plant: rotor-inertia torques, motor lag) sent to p_d = [0, 0, 0.5] m, half a
    metre below z = 0, from p(0) = [-0.5, -0.5, -0.3] m: it crosses z = 0 at 1.54 s and ends 0.38 m below."""
    raw = yaml.safe_load(HOVER.read_text())
    raw.update(stop_time=4.0, divergence={"distance": 3, "tilt": 30})
    raw["components"]["ref"]["parameters"]["point"] = [0.0, 0.0, 0.5]
    raw["components"]["plant"]["parameters"].update(p0=[-0.5, -0.5, -0.3], **plant_parameters)
    return raw


def record_through_the_ground() -> None:
    import orchestrator
    from tests.test_regression import libm_fingerprint

    result = orchestrator.run(through_the_ground())
    THROUGH_THE_GROUND.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(THROUGH_THE_GROUND, rows=result.rows, labels=np.array(result.labels),
                        status=np.array(result.outcome.status), libm=np.array(libm_fingerprint()))
    print(f"{THROUGH_THE_GROUND.relative_to(ROOT)}: {result.outcome.status}, {result.rows.shape}")


def test_the_plant_flies_the_recorded_flight_through_the_ground():
    """The pin goes 0.38 m below z = 0 and is this plant's flight, bit for bit (where this libm is the recording
    machine's, else to test_regression's tolerance)."""
    import orchestrator
    from tests.test_regression import deviations, libm_fingerprint, rows_digest

    stored = np.load(THROUGH_THE_GROUND)
    labels = list(stored["labels"])
    assert stored["rows"][:, 1 + labels.index("plant.p[3]")].max() > 0.38
    result = orchestrator.run(through_the_ground())
    assert result.outcome.status == str(stored["status"]) and result.labels == labels
    if libm_fingerprint() == str(stored["libm"]):
        assert rows_digest(result.rows) == rows_digest(stored["rows"])
    else:
        assert np.nanmax(deviations(stored["labels"], stored["rows"], result.rows)) <= 1.0


if __name__ == "__main__":
    if sys.argv[1:] == ["--record"]:
        sys.path.insert(0, str(ROOT))
        record_through_the_ground()
    else:
        sys.exit("usage: python tests/test_ground_contact.py --record")
