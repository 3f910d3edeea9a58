"""Section 4.5.2 co-simulated: camera FMU, delayed camera link, IBVS controller with the unknown-lambda
predictor, ideal-attitude plant (issue 7)."""
import numpy as np
import pytest
import yaml

from orchestrator.analysis.plots import plot_results
from orchestrator.engine.simulation import run_scenario
from tests.conftest import ROOT

SCENARIO = ROOT / "scenarios" / "chapter4" / "section_4_5_2_visual_servoing.yaml"
POINTS = np.array([[0.1, -0.1, 0.0], [0.2, 0.2, 0.0], [-0.3, 0.3, 0.0], [-0.4, -0.4, 0.0]])


def _variant(tmp_path, lam=1.0, delay=0.2, p0=None, stop=25.0):
    raw = yaml.safe_load(SCENARIO.read_text())
    raw["stop_time"] = stop
    # lambda = 1/z*: the same image from a target that is 1/lambda as large and as close
    raw["components"]["cam"]["parameters"]["points"] = (POINTS / lam).tolist()
    raw["components"]["ibvs"]["parameters"]["delay"] = delay
    for c in raw["connections"]:
        if c["from"].startswith("cam."):
            c["delay"] = delay
    if p0 is not None:
        raw["components"]["plant"]["parameters"]["p0"] = p0
    path = tmp_path / f"vs_{lam}_{delay}.yaml"
    path.write_text(yaml.safe_dump(raw))
    return path


def _q_error(r):
    q = np.column_stack([r.column(f"cam.q[{i}]") for i in (1, 2, 3)])
    q_star = np.column_stack([r.column(f"cam.q_star[{i}]") for i in (1, 2, 3)])
    return np.abs(q - q_star).max(axis=1)


SLOW = pytest.mark.slow  # the thesis' case runs in the quick suite, the others with the slow tests
EXHAUSTIVE = [pytest.mark.slow, pytest.mark.exhaustive]


# lambda's bounds at 0.2 s in the exhaustive pass only: the slow pass flies them at the larger delay 0.27 s
@pytest.mark.parametrize("lam,delay", [pytest.param(0.95, 0.2, marks=EXHAUSTIVE), (1.0, 0.2),
                                       pytest.param(1.05, 0.2, marks=EXHAUSTIVE), pytest.param(0.95, 0.27, marks=SLOW),
                                       pytest.param(1.05, 0.27, marks=SLOW)])
def test_features_and_points_converge(tmp_path, lam, delay):
    """For lambda across [0.95, 1.05] and delays up to the corrected LMI (4.29) bound, 0.2709 s (the thesis
    prints 0.204 s, which does not follow from its LMI: thesis-errata.md)."""
    r = run_scenario(_variant(tmp_path, lam, delay), write=False)
    assert r.outcome.status == "completed"
    assert _q_error(r)[-1] < 1e-3
    end = np.array([[r.column(f"cam.yv1[{i}]")[-1], r.column(f"cam.yv2[{i}]")[-1]] for i in range(1, 5)])
    assert np.abs(end - POINTS[:, :2]).max() < 2e-3  # the desired image: the target seen from z* above
    assert r.column("plant.p[3]")[-1] == pytest.approx(-1.0 / lam, abs=2e-3)


def test_points_out_of_view_are_reported_and_the_vehicle_holds(tmp_path):
    """Started with the target outside the image: features invalid, the controller levels and hovers."""
    r = run_scenario(_variant(tmp_path, p0=[2.5, 0.0, -1.0], stop=3.0), write=False)
    assert np.all(r.column("cam.features_valid") == 0.0)
    assert np.all(r.column("cam.n_visible") < 4)
    assert np.all(r.column("ibvs.mode")[r.time >= 0.3] == 1.0)  # once the delayed flag has arrived
    assert np.abs(r.column("ibvs.phi_d")[r.time >= 0.3]).max() == 0.0
    assert abs(r.column("plant.p[3]")[-1] + 1.0) < 1e-6  # hover thrust holds the height


def test_image_plane_figure(tmp_path):
    out = tmp_path / "out"
    run_scenario(_variant(tmp_path, stop=5.0), out=out)
    files = {p.name for p in plot_results(out)}
    assert "image_points.png" in files and "trajectory_3d.png" in files
