"""Section 3.4 in full: wind, sensor noise, sample delays and rotor-inertia torques (issue 4)."""
import math

import numpy as np

from orchestrator.engine.simulation import run_scenario
from tests.conftest import ROOT

FULL = ROOT / "scenarios" / "chapter3" / "section_3_4_hover_disturbed.yaml"


def _p(r):
    return np.column_stack([r.column(f"plant.p[{i}]") for i in (1, 2, 3)])


def test_full_section_3_4_stays_in_a_small_ball():
    """The thesis reports a region of about 20 cm after about 7 s; the bounds on roll and pitch hold."""
    r = run_scenario(FULL, write=False)
    assert r.outcome.status == "completed"
    err = np.linalg.norm(_p(r) - [0.0, 0.0, -1.2], axis=1)
    radius = err[r.time >= 7.0].max()
    assert radius < 0.2
    assert radius > 1e-3  # the disturbances are really acting
    theta_m = math.asin(3.8163 / 9.8)
    phi_m = math.asin(math.tan(theta_m))
    assert np.abs(r.column("plant.eta[1]")).max() < phi_m
    assert np.abs(r.column("plant.eta[2]")).max() < theta_m
    # the measured position lags and is noisy: the disturbance chain is wired
    assert np.abs(r.column("sensors.p_meas[1]") - r.column("plant.p[1]")).max() > 0


def test_same_seed_same_bits_other_seed_other_realisation():
    """Same seed, same bits: two runs in one process here (no state carried over from one run to the next);
    test_regression compares this scenario's bits with the recorded ones. The seeds differ from the first draw."""
    short = ["stop_time=0.5"]
    a = run_scenario(FULL, write=False, overrides=short)
    b = run_scenario(FULL, write=False, overrides=short)
    c = run_scenario(FULL, write=False, overrides=short + ["seed=35"])
    assert a.rows.tobytes() == b.rows.tobytes()
    assert not np.array_equal(a.column("wind.gust_velocity[1]"), c.column("wind.gust_velocity[1]"))
    assert a.summary["components"]["wind"]["seed"] != c.summary["components"]["wind"]["seed"]
