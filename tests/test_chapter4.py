"""Chapter 4 scenarios: the predictor in the co-simulated loop (issue 5)."""
import numpy as np
import pytest
import yaml

from orchestrator.engine.simulation import run_scenario
from tests.conftest import ROOT

CH4 = ROOT / "scenarios" / "chapter4"


def _vec(r, name, n=3):
    return np.column_stack([r.column(f"{name}[{i}]") for i in range(1, n + 1)])


def _tracking_error(r):
    return np.linalg.norm(_vec(r, "plant.p") - _vec(r, "ref.p_d"), axis=1)


@pytest.mark.slow
def test_known_delay_predictor_converges_and_predicts():
    """Section 4.5.1 at D = 0.2 s with the LMI (4.19) gain: converges, and z(t - D) - x(t - D) stays ~ 0."""
    r = run_scenario(CH4 / "section_4_5_1_known_delay_predictor.yaml", write=False)
    assert _tracking_error(r)[-1] < 1e-3
    assert np.abs(_vec(r, "pred.prediction_error", 6)).max() < 1e-9
    assert {c["to"]: c["delay_s"] for c in r.summary["connections"]}["pred.p_D[1]"] == 0.2


@pytest.mark.slow
def test_known_delay_without_predictor_what_the_cosimulation_shows():
    """Figure 4.4 says u = Kx is unstable at D = 0.2 s. The co-simulation, like the exact linear margin of that
    loop (0.44 s), says it converges: the claim is not supported for the outer loop (thesis-errata.md)."""
    from orchestrator.analysis.frequency import npsi_linear_loop_margin

    r = run_scenario(CH4 / "section_4_5_1_known_delay_no_predictor.yaml", write=False)
    assert _tracking_error(r)[-1] < 1e-3
    margin = npsi_linear_loop_margin((2.0, 3.0)).margin  # u = -2p - 3v
    assert margin == pytest.approx(0.442, abs=1e-3)


@pytest.mark.slow
# the middle, D = D0, in the exhaustive pass only: the quick test_predictor.py::
# test_unknown_delay_tracks_the_circle_with_bounded_error[0.18] flies it in the model loop (to 1e-3, not 0.02)
@pytest.mark.parametrize("true_delay", [0.16, pytest.param(0.18, marks=pytest.mark.exhaustive), 0.20])
def test_unknown_delay_predictor_tracks_for_every_delay_in_the_interval(tmp_path, true_delay):
    """Section 4.5.1, D0 = 0.18 s, Delta D = 0.02 s: bounded tracking of the circle with the sinusoidal height
    and yaw for true delays at both ends and the middle of [D0 - Delta D, D0 + Delta D]."""
    raw = yaml.safe_load((CH4 / "section_4_5_1_unknown_delay.yaml").read_text())
    raw["stop_time"] = 25.0
    for c in raw["connections"]:
        if c["to"] in ("pred.p_D", "pred.v_D"):
            c["delay"] = true_delay
    path = tmp_path / "unknown.yaml"
    path.write_text(yaml.safe_dump(raw))
    r = run_scenario(path, write=False)
    err = _tracking_error(r)
    assert r.outcome.status == "completed"
    assert err[r.time >= 15.0].max() < 0.02
    assert err[r.time >= 15.0].max() < err[0]


@pytest.mark.slow
def test_section_4_6_hover_full_plant_with_predictor():
    r = run_scenario(CH4 / "section_4_6_hover_full_plant.yaml", write=False, overrides=["stop_time=20"])
    assert _tracking_error(r)[-1] < 1e-3
