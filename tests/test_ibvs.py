"""IBVS outer loop of Section 4.4.2 (fmus.models.ibvs, fmus.components.ibvs_controller_fmu), Section 4.5.2."""
from functools import partial
from pathlib import Path

import numpy as np
import pytest

from fmus.models.camera import DESIRED_IMAGE_4_5_2, POINTS_4_5_2, CameraModel, desired_from_image, rot_z
from fmus.models.ibvs import MODE_LOST, MODE_SERVOING, IbvsControllerModel, IbvsInputs
from fmus.models.outer_loop import virtual_control_npsi
from tests.helpers import fmu_in_initialization, real_port

M, G, H = 1.6, 9.8, 0.01
WIDE = dict(focal_length=200.0, principal_point=(1000.0, 1000.0), image_size=(2000.0, 2000.0))
P0, PSI0 = np.array([0.3, -0.2, -1.5]), 0.2  # the thesis gives no initial pose for Section 4.5.2: chosen


def simulate(lam, delay, *, predictor=True, seconds=15.0, camera_kw=WIDE, p0=P0, psi0=PSI0, k_psi=2.0,
             lose=None):
    """Ideal outer-loop dynamics (the model (4.46)-(4.47) is derived on): attitude follows phi_d, theta_d exactly,
    v' = R_psi u^psi realised by (T, phi_d, theta_d), psi' = k_psi (psi_d - psi). The target is the Section 4.5.2
    one scaled by 1/lambda, so with the printed desired image z* = 1/lambda (lambda unknown to the controller).
    q and alpha reach the controller delayed by ``delay``; ``lose`` = (t0, t1) hides the features then."""
    cam = CameraModel(POINTS_4_5_2 / lam, desired_from_image(DESIRED_IMAGE_4_5_2), **camera_kw)
    desired = cam.desired
    ctrl = IbvsControllerModel(desired.q_star, desired.alpha_star, delay=delay, lambda_estimate=1.05,
                               predictor_enabled=predictor, step=H)
    d = int(round(delay / H))
    p, v, eta = p0.astype(float).copy(), np.zeros(3), np.array([0.0, 0.0, psi0])
    link = []  # camera frames, oldest first (the delayed connection)
    rows = []
    out = None
    for k in range(int(round(seconds / H)) + 1):
        t = k * H
        meas = cam.measure(p, eta)
        link.append((meas.q.copy(), meas.valid, meas.alpha))
        q_D, valid, alpha_D = link[max(0, len(link) - 1 - d)]
        if lose and lose[0] <= t < lose[1]:
            valid = False
        psi_dot = k_psi * ((out.psi_d if out else psi0) - eta[2])
        s = IbvsInputs(q_D, valid, alpha_D, v.copy(), eta[2], psi_dot)
        out = ctrl.start(s) if k == 0 else ctrl.step(s)
        rows.append((t, p.copy(), meas.q.copy(), meas.yv.copy(), meas.valid, out))
        # ideal attitude: roll/pitch = commanded, yaw rate held over the step; integrate with 10 sub-steps
        eta[:2] = out.phi_d, out.theta_d
        u = virtual_control_npsi(out.T, out.phi_d, out.theta_d, G, M)
        psi_dot = k_psi * (out.psi_d - eta[2])
        for _ in range(10):
            hs = H / 10
            a = rot_z(eta[2] + 0.5 * psi_dot * hs) @ u
            p += v * hs + 0.5 * a * hs * hs
            v += a * hs
            eta[2] += psi_dot * hs
        if not np.all(np.isfinite(p)) or np.abs(p).max() > 100:
            break
    return rows, desired


@pytest.mark.parametrize("lam", [0.95, 1.0, 1.05])
def test_closed_loop_converges_with_predictor_at_0_2_s(lam):
    rows, desired = simulate(lam, 0.2)
    t, p, q, yv, valid, out = rows[-1]
    assert all(r[4] for r in rows)  # the target stays in view
    assert np.abs(q - desired.q_star).max() < 1e-3
    assert np.abs(yv - DESIRED_IMAGE_4_5_2).max() < 2e-3  # points at their desired image positions
    # the vehicle ends above the scaled target (centroid -0.1/lambda = q*_1 z*) at depth z* = 1/lambda
    assert np.allclose(p, [0.0, 0.0, -1.0 / lam], atol=5e-3)
    assert out.mode == MODE_SERVOING and abs(out.psi_d) < 2e-3  # desired yaw 0 recovered from alpha


def test_lost_features_hold_level_hover_and_keep_yaw():
    ctrl = IbvsControllerModel([-0.1, 0.0, 1.0], 0.3, delay=0.2, step=H)
    s = IbvsInputs(np.array([0.0, 0.05, 1.2]), True, 0.5, np.array([0.1, 0.0, 0.0]), 0.1, 0.0)
    out = ctrl.start(s)
    assert out.mode == MODE_SERVOING and out.T != pytest.approx(M * G)
    psi_d = out.psi_d
    assert psi_d == pytest.approx(0.1 + 0.2)
    for _ in range(5):
        out = ctrl.step(IbvsInputs(s.q, False, 2.0, s.v, 0.4, 0.3))
        assert out.mode == MODE_LOST and out.phi_d == 0.0 and out.theta_d == 0.0
        assert out.T == pytest.approx(M * G) and out.psi_d == psi_d and np.all(out.u == 0.0)
    out = ctrl.step(s)  # features back: the predictor restarts from the measurement
    assert out.mode == MODE_SERVOING and np.allclose(ctrl.core.z, ctrl.core.x_D)


def test_closed_loop_recovers_after_a_loss():
    rows, desired = simulate(1.0, 0.2, lose=(2.0, 2.5), seconds=15.0)
    modes = [r[5].mode for r in rows]
    assert MODE_LOST in modes and modes[-1] == MODE_SERVOING
    lost = [r for r in rows if r[5].mode == MODE_LOST]
    assert all(r[5].phi_d == 0.0 and r[5].theta_d == 0.0 for r in lost)
    assert np.abs(rows[-1][2] - desired.q_star).max() < 1e-3


def test_ibvs_fmu_builds_validates_and_matches_the_model():
    from orchestrator.fmi.build import build_fmu, validate

    path = build_fmu(Path("fmus/components/ibvs_controller_fmu.py")).path
    assert validate(path) == []
    model, inst = fmu_in_initialization(path, "ibvs", stop_time=1.0)
    port = partial(real_port, model)
    ins = port(["q[1]", "q[2]", "q[3]", "features_valid", "alpha", "v[1]", "v[2]", "v[3]", "eta[1]", "eta[2]",
                "eta[3]", "psi_dot"])
    outs = port(["T", "phi_d", "theta_d", "psi_d_out", "u[1]", "u[2]", "u[3]", "mode"])
    ref = IbvsControllerModel([-0.1, 0.0, 1.0], 0.884095943322389, delay=0.2, step=H)
    rng = np.random.default_rng(0)

    def sample(k):
        q = np.array([-0.1, 0.0, 1.0]) + 0.05 * rng.standard_normal(3)
        valid = not 10 <= k < 14
        v, eta = 0.1 * rng.standard_normal(3), 0.1 * rng.standard_normal(3)
        ins.values[:] = [*q, float(valid), 0.8, *v, *eta, 0.05]
        return IbvsInputs(q, valid, 0.8, v, eta[2], 0.05)

    s = sample(0)
    inst.write(ins)
    inst.exit_initialization_mode()
    want = ref.start(s)
    for k in range(1, 40):
        got = inst.read(outs)
        assert np.allclose(got, [want.T, want.phi_d, want.theta_d, want.psi_d, *want.u, want.mode], atol=1e-12)
        s = sample(k)
        inst.write(ins)
        inst.do_step((k - 1) * H, H)
        want = ref.step(s)
    inst.close()


@pytest.mark.slow
def test_margin_exceeds_the_lmi_bound_and_the_predictor_matters():
    # the corrected LMI (4.29) gives D_max = 0.2709 s (sufficient): the ideal loop converges there for both
    # lambda bounds; at 0.5 s it converges only with the predictor (without: u = K (x_D - x*) is unstable)
    for lam in (0.95, 1.05):
        rows, desired = simulate(lam, 0.27, seconds=20.0)
        assert np.abs(rows[-1][2] - desired.q_star).max() < 1e-3
    rows, desired = simulate(1.05, 0.5, seconds=30.0)
    assert np.abs(rows[-1][2] - desired.q_star).max() < 1e-3
    rows, desired = simulate(1.05, 0.5, predictor=False, seconds=30.0)
    assert not np.abs(rows[-1][2] - desired.q_star).max() < 1e-2
