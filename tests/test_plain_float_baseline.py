"""The plain-float Section 3.4 loop of benchmarks/plain_float_baseline.py computes what the co-simulation does."""
import numpy as np

import orchestrator
from benchmarks.plain_float_baseline import section_3_4_hover_plain
from tests.conftest import ROOT

HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"


def test_plain_float_loop_equals_the_cosimulation_without_rotor_torques():
    """Every recorded position (10 ms) of 20 s agrees to 1e-9 m: same equations, rates and integrator."""
    r = orchestrator.run(HOVER, set={"plant.rotor_inertia_torques": False, "plant.motor_time_constant": 0.0})
    assert r.outcome.status == "completed"
    times, positions, _ = section_3_4_hover_plain(stop_time=20.0, record_every=10)
    cosim = np.column_stack([r[f"plant.p[{i}]"] for i in (1, 2, 3)])
    assert np.allclose(np.array(times), r.time, rtol=0, atol=1e-12)
    assert np.abs(np.array(positions) - cosim).max() < 1e-9
    # it did fly: from 0.47 m away to the set-point
    assert np.linalg.norm(cosim[-1] - [0.0, 0.0, -1.2]) < 0.01 < np.linalg.norm(cosim[0] - [0.0, 0.0, -1.2])
