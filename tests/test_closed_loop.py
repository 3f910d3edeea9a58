"""The quadrotor closed loops of Chapters 3 and 5 co-simulated from the shipped scenario files (issue 3)."""
import math

import numpy as np
import pytest

from orchestrator.engine.simulation import run_scenario
from tests.conftest import ROOT

CH3 = ROOT / "scenarios" / "chapter3"
CH5 = ROOT / "scenarios" / "chapter5"


def vec(r, name, n=3):
    return np.column_stack([r.column(f"{name}[{i}]") for i in range(1, n + 1)])


@pytest.fixture(scope="module")
def hover():
    return run_scenario(CH3 / "section_3_4_hover.yaml", write=False)


def test_section_3_4_hover_converges_with_small_angles(hover):
    """Section 3.4: near p_d after about 7 s (Figure 3.3), angles within 5 deg (Figure 3.5)."""
    assert hover.outcome.status == "completed"
    t, p = hover.time, vec(hover, "plant.p")
    err = np.linalg.norm(p - [0.0, 0.0, -1.2], axis=1)
    assert err[t >= 7.0].max() < 0.2
    assert err[t >= 20.0 - 1e-9].max() < 0.01
    eta = vec(hover, "plant.eta")
    assert np.degrees(np.abs(eta[:, :2])).max() < 5.0
    assert hover.column("plant.eta[3]")[-1] == pytest.approx(math.radians(17.0), abs=1e-4)


def test_cosimulation_equals_the_plain_python_loop(hover):
    """The master adds no error: FMUs + master reproduce the same equations stepped in one Python loop."""
    from benchmarks.closed_loop_baseline import section_3_4_hover

    base = section_3_4_hover(stop_time=20.0, record_every=10)
    assert np.allclose(base.t, hover.time)
    assert np.abs(base.p - vec(hover, "plant.p")).max() < 1e-9
    assert np.abs(base.eta - vec(hover, "plant.eta")).max() < 1e-9


@pytest.mark.slow
def test_initial_velocity_keeps_every_command_within_its_bound():
    """Figure 3.6: from v(0) = [-9, 9, 0] m/s the commands saturate but stay bounded, and the vehicle converges.

    The bounds follow from the printed M2 = 3.8163: theta_m = arcsin(M2/g) = 22.918 deg,
    phi_m = arcsin(tan theta_m) = 25.011 deg, T_max = m (g + M2) = 21.786 N (the thesis rounds to 22.9 and 25.0).
    """
    r = run_scenario(CH3 / "section_3_4_initial_velocity.yaml", write=False)
    theta_m = math.asin(3.8163 / 9.8)
    phi_m = math.asin(math.tan(theta_m))
    t_max = 1.6 * (9.8 + 3.8163)
    assert np.abs(r.column("outer.theta_d")).max() <= theta_m + 1e-12
    assert np.abs(r.column("outer.phi_d")).max() <= phi_m + 1e-12
    assert r.column("outer.T").max() <= t_max + 1e-12
    assert math.degrees(np.abs(r.column("outer.theta_d")).max()) > 22.0  # it did saturate
    assert r.column("outer.theta_m")[0] == pytest.approx(theta_m)
    assert np.linalg.norm(vec(r, "plant.p")[-1] - [0.0, 0.0, -1.2]) < 0.01


@pytest.mark.slow
def test_integral_controller_removes_a_constant_force():
    """Remark 3.3 / Table 3.4: zero steady-state error under a constant force; without the integrator an offset."""
    force = ["plant.force=[0.1, 0.06, 0.0]", "stop_time=40"]
    with_i = run_scenario(CH3 / "section_3_5_1_hover_integral.yaml", write=False, overrides=force)
    without = run_scenario(CH3 / "section_3_5_1_hover_integral.yaml", write=False,
                           overrides=force + ["outer.controller=body_nested"])
    target = np.array([0.0, 0.0, -1.2])
    assert np.linalg.norm(vec(with_i, "plant.p")[-1] - target) < 1e-3
    offset = vec(without, "plant.p")[-1] - target
    assert np.linalg.norm(offset[:2]) > 0.03


def test_ideal_attitude_npsi_controller_follows_the_linear_system(write_scenario):
    """Chapter 5 controller on the ideal-attitude plant, in the linear region of both saturations: (5.2) with
    u = -(y2 + y1) gives e'' = -e - 2e', so e(t) = (e0 + (v0 + e0) t) exp(-t) for each axis."""
    path = write_scenario("""
stop_time: 10.0
base_step: 0.001
components:
  ref: {fmu: Reference, parameters: {trajectory: hover, point: [0.0, 0.0, -1.0]}}
  outer:
    fmu: OuterLoop
    parameters: {controller: npsi_nested, saturation: hard, k1: [1.0, 1.0, 1.0], k2: [1.0, 1.0, 1.0],
                 M2: [5.0, 5.0, 5.0], L2: [5.0, 5.0, 5.0], M1: [0.72, 0.72, 0.72], L1: [0.72, 0.72, 0.72]}
  plant:
    fmu: QuadrotorPlant
    parameters: {ideal_attitude: true, p0: [0.1, -0.15, -0.9]}
connections:
  - {from: plant.p, to: outer.p}
  - {from: plant.v, to: outer.v}
  - {from: plant.eta, to: outer.eta}
  - {from: "plant.eta_dot[3]", to: outer.psi_dot}
  - {from: ref.p_d, to: outer.p_d}
  - {from: ref.psi_d, to: outer.psi_d}
  - {from: outer.phi_d, to: "plant.eta_cmd[1]"}
  - {from: outer.theta_d, to: "plant.eta_cmd[2]"}
  - {from: outer.psi_d_out, to: "plant.eta_cmd[3]"}
  - {from: outer.T, to: plant.T}
record:
  variables: [plant.p, outer.u]
""")
    r = run_scenario(path, write=False)
    t = r.time
    e0 = np.array([0.1, -0.15, 0.1])
    expected = (e0[None, :] + e0[None, :] * t[:, None]) * np.exp(-t)[:, None]
    err = vec(r, "plant.p") - [0.0, 0.0, -1.0]
    assert np.abs(np.abs(vec(r, "outer.u"))).max() < 0.72  # never left the linear region
    # the hold of the commands over each 1 ms step is the only difference from the continuous solution
    assert np.abs(err - expected).max() < 5e-4
    assert np.abs(err[-1]).max() < 1e-3


@pytest.mark.parametrize("name", ["section_5_4_hover_delay_025", "section_5_4_hover_delay_225"])
def test_section_5_4_hover_with_delay_converges(name):
    r = run_scenario(CH5 / f"{name}.yaml", write=False, overrides=["stop_time=15"])
    delay = {c["to"]: c["delay_s"] for c in r.summary["connections"]}
    assert delay["outer.p[1]"] == float(name[-3:]) / 1000
    assert np.linalg.norm(vec(r, "plant.p")[-1] - [0.0, 0.0, -1.0]) < 0.01


def test_multirate_cosimulation_equals_the_plain_python_loop(tmp_path):
    """Outer loop and reference at 10 ms, the rest at 1 ms: the master's hold and publication rules match the
    single-loop implementation of the same rates."""
    import yaml

    from benchmarks.closed_loop_baseline import section_3_4_hover

    raw = yaml.safe_load((CH3 / "section_3_4_hover.yaml").read_text())
    raw["stop_time"] = 5.0
    raw["components"]["outer"]["step"] = raw["components"]["ref"]["step"] = 0.01
    path = tmp_path / "multirate.yaml"
    path.write_text(yaml.safe_dump(raw))
    r = run_scenario(path, write=False)
    base = section_3_4_hover(stop_time=5.0, outer_ratio=10, record_every=10)
    assert np.abs(base.p - vec(r, "plant.p")).max() < 1e-9
    assert np.abs(base.eta - vec(r, "plant.eta")).max() < 1e-9
