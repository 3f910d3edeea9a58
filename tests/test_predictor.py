"""Synchronization-based predictor of Section 4.3 (issue 5): the forms (4.14a), (4.21), (4.23)-(4.25),
(4.30)-(4.31), the coordinates (4.43), (4.44) and of Section 4.4.2, closed loops on the ideal translational
dynamics (4.42) with a delayed measurement, and the FMU (pass-through, state restore, co-simulation)."""
import copy
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from fmus.models.outer_loop import A0_BAR, N3, NPsiLinearController, OuterLoopInputs, rotation_zyx, yaw_rotation
from fmus.models.predictor import (
    FORMS, KE_4_5_1, KE_TILDE_4_5_1, KE_TILDE_4_5_2, KE_TILDE_4_6, K_4_5_1_PV, K_4_5_1_SUM, K_4_5_2_IMAGE,
    HistoryBuffer, MotionControlPredictor, MotionSample, SynchronizationPredictor, delay_steps, from_coordinates,
    system_matrices, to_coordinates, visual_servoing_matrices)
from tests.helpers import fmu_in_initialization, real_port

G, MASS, H = 9.8, 1.6, 0.01
ROOT = Path(__file__).resolve().parent.parent
RNG = np.random.default_rng(5)


# ------------------------------------------------------------------------------------------------ references
def yaw(t):
    """Section 4.5.1: psi_d = 0.2 + 0.2 sin(0.3 t); the ideal inner loop makes psi = psi_d."""
    return 0.2 + 0.2 * math.sin(0.3 * t), 0.06 * math.cos(0.3 * t)


def hover(t):
    """Section 4.5.1, known delay: desired height 1 m (p3 = -1 in NED), with the Section 4.5.1 yaw."""
    return (np.array([0.0, 0.0, -1.0]), np.zeros(3), np.zeros(3), *yaw(t))


def circle(t):
    """Section 4.5.1, unknown delay: unit circle at 0.2828 m/s, p3 = -1.2 + 0.2 sin(0.4 t)."""
    w = 0.2828
    c, s = math.cos(w * t), math.sin(w * t)
    p = np.array([c, s, -1.2 + 0.2 * math.sin(0.4 * t)])
    v = np.array([-w * s, w * c, 0.08 * math.cos(0.4 * t)])
    a = np.array([-w * w * c, -w * w * s, -0.032 * math.sin(0.4 * t)])
    return (p, v, a, *yaw(t))


def closed_loop(ref, delay, t_end, predictor=None, p0=(0.0, 0.0, -0.8), z0=None, K=K_4_5_1_PV):
    """Ideal-attitude outer loop (4.42): NPsiLinearController u = K x + R_psi^T a_d + u_offset, mapped by (4.45);
    the attitude becomes the command and the force is held in N over the step (as the plant's ideal_attitude).
    Position and velocity reach the controller (or the predictor) over a link with delay ``delay``; before the
    first sample arrives the link holds the initial state. Stepped like the Gauss-Seidel master: at t_k the
    predictor samples, the controller computes u(t_k), the plant and the predictor advance with it.

    Returns (t, tracking error |p - p_d|, |prediction error|, p)."""
    ctrl = NPsiLinearController(K, MASS, G)
    p, v = np.array(p0, dtype=float), np.zeros(3)
    d, n = delay_steps(delay, H), int(round(t_end / H))
    hist = [(p.copy(), v.copy())]

    def link(k):
        return hist[max(k - d, 0)]

    p_d, v_d, a_d, psi, psi_dot = ref(0.0)
    out = predictor.start(MotionSample(*link(0), psi, p_d, v_d), z0) if predictor else None
    err, perr, traj = np.empty(n + 1), np.zeros(n + 1), np.empty((n + 1, 3))
    for k in range(n + 1):
        p_d, v_d, a_d, psi, psi_dot = ref(k * H)
        err[k], traj[k] = np.linalg.norm(p - p_d), p
        if predictor:
            perr[k] = np.linalg.norm(out.prediction_error)
        if k == n:
            break
        meas = (out.p_pred, out.v_pred, out.u_correction) if predictor else (*link(k), np.zeros(3))
        o = ctrl.output(OuterLoopInputs(p=meas[0], v=meas[1], eta=np.array([0.0, 0.0, psi]), p_d=p_d, v_d=v_d,
                                        a_d=a_d, u_offset=meas[2]))
        a = G * N3 - o.T / MASS * rotation_zyx((o.phi_d, o.theta_d, psi))[:, 2]
        p, v = p + v * H + 0.5 * a * H * H, v + a * H
        hist.append((p.copy(), v.copy()))
        if predictor:
            predictor.advance(psi_dot, o.u, a_d)
            p_d1, v_d1, _, psi1, _ = ref((k + 1) * H)
            out = predictor.sample(MotionSample(*link(k + 1), psi1, p_d1, v_d1))
    return np.arange(n + 1) * H, err, perr, traj


def spectral_radius(a, L, delay, h=H):
    """Spectral radius of the sampled error dynamics e_{k+1} = Phi e_k + Gamma L e_{k-d} of (4.15)/(4.22)."""
    n, d = a.shape[0], delay_steps(delay, h)
    e = scipy.linalg.expm(np.block([[a * h, np.eye(n) * h], [np.zeros((n, 2 * n))]]))
    big = np.zeros((n * (d + 1), n * (d + 1)))
    big[:n, :n] = e[:n, :n]
    big[:n, n * d:] += e[:n, n:] @ L
    big[n:, :-n] = np.eye(n * d)
    return max(abs(np.linalg.eigvals(big)))


# ------------------------------------------------------------------------------------------------ coordinates
@pytest.mark.parametrize("coordinates", ["pv", "sum", "image"])
def test_coordinates_put_4_42_and_4_46_in_the_form_4_11(coordinates):
    a0, a1, b = system_matrices(coordinates)
    assert np.array_equal(a0.T, -a0)
    lam = 1.0 if coordinates != "image" else visual_servoing_matrices(1.25)[3]
    for _ in range(5):
        first, v, u, chi = RNG.normal(size=3), RNG.normal(size=3), RNG.normal(size=3), RNG.normal()
        if coordinates == "image":  # (4.46)-(4.47): q' = -psi_dot A0bar q - v/z*, v' = -psi_dot A0bar v + u
            d_first = -chi * A0_BAR @ first - lam * v
        else:  # (4.42): p' = -psi_dot A0bar p + v
            d_first = -chi * A0_BAR @ first + v
        dv = -chi * A0_BAR @ v + u
        x = to_coordinates(first, v, coordinates)
        dx = to_coordinates(d_first, dv, coordinates)  # the coordinate maps are linear
        assert np.allclose(chi * a0 @ x + lam * a1 @ x + b @ u, dx, rtol=0, atol=1e-14)
        back = from_coordinates(x, coordinates)
        assert np.allclose(np.concatenate(back), np.concatenate([first, v]), rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match="pv, sum, image"):
        system_matrices("body")


def test_thesis_gains_are_stabilising_for_the_sampled_error_dynamics():
    """K_e (4.5.1) at D = 0.2 s in (4.43); K~_e (4.5.1) in (4.44) over D in [0.16, 0.20]; K~_e (4.6) in (4.44)
    at D = 0.125 s; K~_e (4.5.2) for lambda in [0.95, 1.05] at D = 0.2 s (chi = 0; (4.15), (4.22), (4.26))."""
    a0, a1, b = system_matrices("pv")
    assert spectral_radius(a1, KE_4_5_1, 0.2) < 0.99
    _, _, b_sum = system_matrices("sum")
    for d in (0.16, 0.18, 0.20):
        assert spectral_radius(a1, b_sum @ KE_TILDE_4_5_1, d) < 0.995
    assert spectral_radius(a1, b_sum @ KE_TILDE_4_6, 0.12) < 0.995
    a0i, a1i, bi, _ = visual_servoing_matrices()
    for lam in (0.95, 1.0, 1.05):
        assert spectral_radius(lam * a1i, bi @ KE_TILDE_4_5_2, 0.2) < 0.995
        assert max(np.linalg.eigvals(lam * a1i + bi @ K_4_5_2_IMAGE).real) < 0  # (4.12) with K = [2I, -I]
    assert np.allclose(K_4_5_1_SUM @ to_coordinates(np.ones(3), 2 * np.ones(3), "sum"),
                       K_4_5_1_PV @ np.concatenate([np.ones(3), 2 * np.ones(3)]))  # the same law u = -2p - 3v


def test_parameters_are_checked():
    a0, a1, b = system_matrices("pv")
    with pytest.raises(ValueError, match="not a multiple of the predictor step"):
        SynchronizationPredictor(a0, a1, b, Ke=KE_4_5_1, delay=0.205, step=0.01)
    with pytest.raises(ValueError, match="delay_estimate = 0.185"):
        SynchronizationPredictor(a0, a1, b, form="unknown_delay", Ke_tilde=KE_TILDE_4_5_1, delay=0.205,
                                 delay_estimate=0.185, step=0.01)  # D is not used by unknown_delay, D0 is
    assert delay_steps(0.18, 0.01) == 18 and delay_steps(0.0, 0.01) == 0
    with pytest.raises(ValueError, match=", ".join(FORMS)):
        SynchronizationPredictor(a0, a1, b, form="smith")
    with pytest.raises(ValueError, match="Ke_tilde must be a finite 3 x 6"):
        SynchronizationPredictor(a0, a1, b, form="known_delay_control", Ke_tilde=KE_4_5_1)
    with pytest.raises(ValueError, match="skew-symmetric"):
        SynchronizationPredictor(a1, a1, b, Ke=KE_4_5_1)
    with pytest.raises(ValueError, match="pv, sum"):
        MotionControlPredictor(coordinates="image")
    ring = HistoryBuffer(3, 1)
    ring.fill([0.0])
    for k in range(1, 6):
        ring.push([float(k)])
    assert [ring.back(d)[0] for d in range(3)] == [5.0, 4.0, 3.0]


# ------------------------------------------------------------------------------------------------ general (4.11)
@pytest.mark.parametrize("form", FORMS)
def test_sampled_error_obeys_4_15_whatever_the_control(form):
    """With the applied control, e = z - x obeys e_{k+1} = Phi e_k + Gamma L e_{k-d} (L = K_e for (4.14a), B K~_e
    for (4.21), (4.23), (4.30)) for any control sequence: the synchronization property, exact to rounding."""
    a0, a1, b = system_matrices("pv")
    chi, lam, delay = 0.3, 1.0, 0.05
    pred = SynchronizationPredictor(a0, a1, b, form=form, lam=lam, Ke=KE_4_5_1, Ke_tilde=KE_TILDE_4_5_1,
                                    delay=delay, delay_estimate=delay, step=H)
    d = delay_steps(delay, H)
    phi, gam = (lambda e: (e[:6, :6], e[:6, 6:]))(scipy.linalg.expm(
        np.block([[(chi * a0 + lam * a1) * H, b * H], [np.zeros((3, 9))]])))
    phi_e, gam_e = (lambda e: (e[:6, :6], e[:6, 6:]))(scipy.linalg.expm(
        np.block([[(chi * a0 + lam * a1) * H, np.eye(6) * H], [np.zeros((6, 12))]])))
    x = RNG.normal(size=6)
    xs = [x]
    pred.start(x, z0=x + RNG.normal(size=6))
    e_ref = [pred.z - x]
    L = KE_4_5_1 if form == "known_delay" else b @ KE_TILDE_4_5_1
    for k in range(1000):
        u = RNG.normal(size=3) + (pred.correction() if form != "known_delay" else 0.0)
        x = phi @ x + gam @ u  # the plant (4.11) with u held
        xs.append(x)
        pred.advance(chi, u)
        pred.sample(xs[max(k + 1 - d, 0)])
        e_ref.append(phi_e @ e_ref[-1] + gam_e @ L @ e_ref[max(k - d, 0)])
        assert np.allclose(pred.z - x, e_ref[-1], rtol=0, atol=1e-11)
    assert np.linalg.norm(e_ref[-1]) < 0.1 * np.linalg.norm(e_ref[0])


def test_nominal_control_is_the_closed_form_4_21_and_4_32():
    """control_source nominal: z' = chi A0 z + lambda A1 z + B K z, independent of the measurement ((4.21),
    (4.32)). With the applied control u~ = K z + correction held over the step, the correction cancels too: z is
    the sampled closed loop z_{k+1} = (Phi + Gamma K) z_k whatever the measurement."""
    a0, a1, b = system_matrices("sum")
    kw = dict(form="unknown_delay", Ke_tilde=KE_TILDE_4_5_1, K=K_4_5_1_SUM, delay_estimate=0.05, step=H)
    nominal = SynchronizationPredictor(a0, a1, b, control_source="nominal", **kw)
    applied = SynchronizationPredictor(a0, a1, b, **kw)
    z0 = RNG.normal(size=6)
    nominal.start(np.zeros(6), z0)
    applied.start(np.zeros(6), z0)
    chi = 0.2
    closed = scipy.linalg.expm((chi * a0 + a1 + b @ K_4_5_1_SUM) * H)
    e = scipy.linalg.expm(np.block([[(chi * a0 + a1) * H, b * H], [np.zeros((3, 9))]]))
    sampled = e[:6, :6] + e[:6, 6:] @ K_4_5_1_SUM
    z_ref, z_sampled = z0.copy(), z0.copy()
    for _ in range(200):
        x_D = RNG.normal(size=6)  # any measurement: the nominal predictor does not depend on it
        u = K_4_5_1_SUM @ applied.z + applied.correction()
        nominal.advance(chi)
        applied.advance(chi, u)
        nominal.sample(x_D)
        applied.sample(x_D)
        z_ref, z_sampled = closed @ z_ref, sampled @ z_sampled
    assert np.allclose(nominal.z, z_ref, rtol=0, atol=1e-12)
    assert np.allclose(applied.z, z_sampled, rtol=0, atol=1e-12)
    assert np.abs(z_ref - z_sampled).max() < 1e-2 * np.abs(z0).max()  # the two differ by the hold only


def test_visual_servoing_unknown_lambda_4_23_converges():
    """Section 4.5.2: (4.46)-(4.47) with lambda in [0.95, 1.05] unknown, lambda^ = 1.05, K = [2I, -I], the printed
    K~_e, D = 0.2 s, predictor (4.23) and controller (4.25): x -> 0 for every lambda in the interval (yaw rate
    held at its bound 0.06 rad/s of the Section 4.5.1 yaw)."""
    a0, a1, b, _ = visual_servoing_matrices()
    x0 = to_coordinates(np.array([0.1, -0.2, 0.3]), np.zeros(3), "image")
    chi = 0.06
    for lam in (0.95, 1.0, 1.05):
        pred = SynchronizationPredictor(a0, a1, b, form="unknown_lambda", lam=1.05, Ke_tilde=KE_TILDE_4_5_2,
                                        delay=0.2, step=H)
        x, xs = x0.copy(), [x0.copy()]
        pred.start(x0, z0=np.zeros(6))  # the predictor starts ignorant of the features
        phi, gam = (lambda e: (e[:6, :6], e[:6, 6:]))(scipy.linalg.expm(
            np.block([[(chi * a0 + lam * a1) * H, b * H], [np.zeros((3, 9))]])))
        for k in range(3000):
            u = K_4_5_2_IMAGE @ pred.z + pred.correction()  # (4.25)
            x = phi @ x + gam @ u
            xs.append(x)
            pred.advance(chi, u)
            pred.sample(xs[max(k + 1 - 20, 0)])
        assert np.linalg.norm(x) < 1e-3 * np.linalg.norm(x0), lam
        assert np.linalg.norm(pred.e_D) < 1e-3


# ------------------------------------------------------------------------------------------------ UAV closed loops
def test_known_delay_loop_converges_and_synchronizes():
    """Section 4.5.1: D = 0.2 s, printed K_e, (4.14a), from p(0) = [0, 0, -0.8] to p_d = [0, 0, -1] with the
    sinusoidal yaw. Started on the first measurement, the prediction is exact from the start (e = 0 solves
    (4.15)) and the vehicle follows the undelayed closed loop; started off, the prediction error decays."""
    t, err, perr, traj = closed_loop(hover, 0.2, 20.0, MotionControlPredictor(form="known_delay", delay=0.2))
    assert perr.max() < 1e-12
    assert err[t >= 15.0].max() < 1e-5 and err[-1] < 1e-8
    _, err0, _, traj0 = closed_loop(hover, 0.0, 20.0)  # no delay, no predictor
    assert np.abs(traj - traj0).max() < 1e-9
    offset = np.array([0.3, -0.2, 0.1, 0.0, 0.1, 0.0])
    t, err, perr, _ = closed_loop(hover, 0.2, 20.0, MotionControlPredictor(form="known_delay", delay=0.2),
                                  z0=to_coordinates([0.0, 0.0, 0.2], np.zeros(3), "pv") + offset)
    assert perr[0] == pytest.approx(np.linalg.norm(offset))
    assert perr[t >= 5.0].max() < 1e-2 * perr[0] and perr[t >= 15.0].max() < 1e-7
    assert err[t >= 15.0].max() < 1e-4


def test_known_delay_control_form_4_21_converges_like_4_14a():
    offset = np.array([0.2, 0.2, 0.0, 0.1, 0.0, -0.1])
    z0 = to_coordinates([0.0, 0.0, 0.2], np.zeros(3), "pv") + offset
    t, err, perr, _ = closed_loop(hover, 0.2, 20.0, MotionControlPredictor(form="known_delay_control", delay=0.2,
                                                                            Ke_tilde=KE_TILDE_4_5_1), z0=z0)
    assert perr[t >= 15.0].max() < 1e-2 * perr[0] and err[t >= 15.0].max() < 1e-3
    assert perr[-1] < 1e-3 * perr[0]


@pytest.mark.parametrize("true_delay", [pytest.param(0.16, marks=pytest.mark.slow), 0.18,
                                        pytest.param(0.20, marks=pytest.mark.slow)])
def test_unknown_delay_tracks_the_circle_with_bounded_error(true_delay):
    """Section 4.5.1: D0 = 0.18 s, Delta D = 0.02 s, (4.30)-(4.31) in (4.44) with the printed K~_e; the circle of
    radius 1 at 0.2828 m/s with the height and yaw sinusoids, from [0, 0, -0.8]. Bounded tracking error for the
    true delay at both ends and the middle of [D0 - Delta D, D0 + Delta D]; without the predictor at D = 0.2 s
    the same controller tracks about ten times worse."""
    pred = MotionControlPredictor(form="unknown_delay", coordinates="sum", delay_estimate=0.18,
                                  Ke_tilde=KE_TILDE_4_5_1)
    t, err, perr, _ = closed_loop(circle, true_delay, 40.0, pred)
    assert err[0] == pytest.approx(math.hypot(1.0, 0.4))
    assert err[t >= 20.0].max() < 0.01
    assert perr[t >= 20.0].max() < 2e-3
    if true_delay == 0.18:
        assert err[t >= 20.0].max() < 1e-3  # D = D0: only the sampling error is left
    if true_delay == 0.20:
        _, err_off, _, _ = closed_loop(circle, true_delay, 40.0)
        assert err_off[t >= 20.0].max() > 5 * err[t >= 20.0].max()


def test_predictor_off_passes_the_measurement_through():
    pred = MotionControlPredictor(form="known_delay_control", delay=0.05, enabled=False)
    s = MotionSample(np.array([0.1, 0.2, -0.9]), np.array([0.01, 0.0, 0.3]), 0.3, np.array([0, 0, -1.0]), np.zeros(3))
    out = pred.start(s, z0=np.ones(6))
    for k in range(30):
        assert np.array_equal(out.p_pred, s.p_D) and np.array_equal(out.v_pred, s.v_D)
        assert np.array_equal(out.u_correction, np.zeros(3))
        pred.advance(0.1, RNG.normal(size=3), np.zeros(3))
        s.p_D = s.p_D + 0.01
        out = pred.sample(s)
    assert np.abs(out.prediction_error).max() > 0  # the predictor keeps running for the plots
    on = MotionControlPredictor(form="known_delay_control", delay=0.05)
    assert not np.array_equal(on.start(s, z0=np.ones(6)).p_pred, s.p_D)


def test_history_is_restored_with_the_model():
    """A deep copy (what getFMUstate stores) continues bit for bit; the copy holds z(t - D) and the reference
    history, so a predictor restarted from the current z alone would continue differently."""
    pred = MotionControlPredictor(form="unknown_delay", coordinates="sum", delay_estimate=0.1)
    s = MotionSample(np.array([0.3, 0.0, -0.8]), np.zeros(3), 0.1, np.array([0, 0, -1.0]), np.zeros(3))
    pred.start(s)
    inputs = [(RNG.normal(), RNG.normal(size=3), RNG.normal(size=3), RNG.normal(size=3)) for _ in range(60)]

    def run(p, seq):
        outs = []
        for psi_dot, u, a_d, dp in seq:
            p.advance(psi_dot, u, a_d)
            outs.append(p.sample(MotionSample(s.p_D + dp, s.v_D, s.psi + 0.01 * psi_dot, s.p_d + 0.1 * dp, s.v_d)))
        return np.array([np.concatenate([o.p_pred, o.v_pred, o.u_correction, o.z, o.prediction_error])
                         for o in outs])

    run(pred, inputs[:30])
    saved = copy.deepcopy(pred)
    first = run(pred, inputs[30:])
    assert np.array_equal(run(saved, inputs[30:]), first)
    fresh = MotionControlPredictor(form="unknown_delay", coordinates="sum", delay_estimate=0.1)
    fresh.start(saved.last, z0=saved.z)
    assert not np.array_equal(run(fresh, inputs[30:]), first)


def test_applied_control_goes_through_the_4_45_mapping():
    """u_3 >= g cannot be realised by (4.45): the predictor integrates the upright thrust m ||u - g n3|| instead."""
    s = MotionSample(np.zeros(3), np.zeros(3), 0.0, np.zeros(3), np.zeros(3))
    a, b = MotionControlPredictor(delay=0.0), MotionControlPredictor(delay=0.0)
    a.start(s), b.start(s)
    a.advance(0.0, [0.0, 0.0, G + 1.0], np.zeros(3))
    b.advance(0.0, [0.0, 0.0, G - 1.0], np.zeros(3))
    assert np.allclose(a.z, b.z, rtol=0, atol=1e-15) and a.z[5] == pytest.approx((G - 1.0) * H)
    c = MotionControlPredictor(delay=0.0)
    c.start(MotionSample(np.zeros(3), np.zeros(3), 0.4, np.zeros(3), np.zeros(3)))
    c.advance(0.0, [0.3, -0.2, 1.0], np.array([0.1, 0.2, 0.3]))  # realisable: u - R_psi^T a_d is integrated
    du = np.array([0.3, -0.2, 1.0]) - yaw_rotation(0.4).T @ [0.1, 0.2, 0.3]
    assert np.allclose(c.z[3:], du * H, rtol=0, atol=1e-14)


# ------------------------------------------------------------------------------------------------ FMU
@pytest.fixture(scope="module")
def predictor_fmu():
    from orchestrator.fmi.build import build_fmu, validate

    r = build_fmu(ROOT / "fmus" / "components" / "predictor_fmu.py")
    assert validate(r.path) == []
    return r.path


def _instance(path, values, name="pred"):
    return fmu_in_initialization(path, name, values)


IN_NAMES = ([f"p_D[{i}]" for i in (1, 2, 3)] + [f"v_D[{i}]" for i in (1, 2, 3)] + ["psi", "psi_dot"]
            + [f"{n}[{i}]" for n in ("p_d", "v_d", "a_d", "u") for i in (1, 2, 3)])
OUT_NAMES = ([f"{n}[{i}]" for n in ("p_pred", "v_pred", "u_correction") for i in (1, 2, 3)]
             + [f"{n}[{i}]" for n in ("z", "prediction_error") for i in range(1, 7)])


def _drive(model, inst, seq, k0=0):
    port_in = real_port(model, IN_NAMES)
    port_out = real_port(model, OUT_NAMES)
    rows = []
    for k, values in enumerate(seq, start=k0):
        port_in.values[:] = values
        inst.write(port_in)
        inst.do_step(k * H, H)
        rows.append(inst.read(port_out).copy())
    return np.array(rows)


def _input_sequence(n):
    seq = np.zeros((n, len(IN_NAMES)))
    seq[:, :6] = RNG.normal(scale=0.1, size=(n, 6)) + [0.2, -0.1, -0.9, 0, 0, 0]
    seq[:, 6] = 0.2 + 0.01 * np.arange(n)
    seq[:, 7] = RNG.normal(scale=0.1, size=n)
    seq[:, 8:11] = [0.0, 0.0, -1.0]
    seq[:, 14:17] = RNG.normal(scale=0.05, size=(n, 3))
    seq[:, 17:20] = RNG.normal(scale=0.5, size=(n, 3))
    return seq


def test_fmu_declares_its_interface(predictor_fmu):
    from orchestrator.fmi.fmu import load_model

    model = load_model(predictor_fmu)
    ft = model.feedthrough_inputs()
    assert {"p_D[1]", "v_D[3]", "psi", "p_d[2]", "v_d[1]"} <= ft
    assert not {"psi_dot", "u[1]", "u[3]", "a_d[2]"} & ft  # they only drive the integration over the step
    assert set(OUT_NAMES) | set(IN_NAMES) <= set(model.variables)
    assert {"form", "enabled", "coordinates", "delay", "delay_estimate", "lambda_estimate", "Ke[6,6]",
            "Ke_tilde[3,6]", "K[3,6]", "mass", "g", "control_source"} <= set(model.variables)
    assert "communication_step" not in model.variables  # the grid is the host's first step
    assert tuple(model.output_dependencies["z[1]"]) == ()


def test_fmu_equals_the_model_and_restores_its_history(predictor_fmu):
    values = {"form": "unknown_delay", "coordinates": "sum", "delay_estimate": 0.05}
    model, inst = _instance(predictor_fmu, values)
    seq = _input_sequence(60)
    inst.exit_initialization_mode()
    rows = _drive(model, inst, seq[:20])
    state = inst.get_state()
    after = _drive(model, inst, seq[20:], k0=20)
    inst.set_state(state)
    assert np.array_equal(_drive(model, inst, seq[20:], k0=20), after)  # z and both histories came back
    inst.close()

    ref = MotionControlPredictor(form="unknown_delay", coordinates="sum", delay_estimate=0.05)
    zero = np.zeros(3)
    ref.start(MotionSample(zero, zero, 0.0, zero, zero))  # the inputs at initialization: start values
    expected = []
    for row in seq:
        ref.advance(row[7], row[17:20], row[14:17])
        o = ref.sample(MotionSample(row[0:3], row[3:6], row[6], row[8:11], row[11:14]))
        expected.append(np.concatenate([o.p_pred, o.v_pred, o.u_correction, o.z, o.prediction_error]))
    assert np.array_equal(np.vstack([rows, after]), np.array(expected))


def test_fmu_off_is_a_pass_through(predictor_fmu):
    model, inst = _instance(predictor_fmu, {"enabled": False, "form": "known_delay_control", "delay": 0.03})
    inst.exit_initialization_mode()
    seq = _input_sequence(10)
    rows = _drive(model, inst, seq)
    assert np.array_equal(rows[:, :6], seq[:, :6]) and not rows[:, 6:9].any()
    inst.close()


def test_fmu_rejects_off_grid_delay_and_wrong_step(predictor_fmu):
    from orchestrator.fmi.fmu import FmuCallError

    _, inst = _instance(predictor_fmu, {"delay": 0.125}, "off_grid")
    inst.exit_initialization_mode()  # the grid is not known before the first step
    with pytest.raises(FmuCallError):
        inst.do_step(0.0, 0.01)
    errors = [line for line in inst.log if line.startswith("[error]")]
    assert len(errors) == 1 and "delay = 0.125 s is not a multiple of the predictor step 0.01 s" in errors[0]
    assert "Traceback" not in errors[0] and "\n" not in errors[0]
    inst.close()
    _, inst = _instance(predictor_fmu, {"delay": 0.125}, "on_grid")
    inst.exit_initialization_mode()
    inst.do_step(0.0, 0.005)  # 0.125 = 25 steps of 5 ms
    inst.close()
    _, inst = _instance(predictor_fmu, {"form": "lqg"}, "bad_form")
    with pytest.raises(FmuCallError):
        inst.exit_initialization_mode()
    assert any("known_delay, known_delay_control, unknown_lambda, unknown_delay" in line for line in inst.log)
    inst.close()
    _, inst = _instance(predictor_fmu, {}, "step")
    inst.exit_initialization_mode()
    inst.do_step(0.0, 0.001)
    inst.do_step(0.001, 0.001)
    with pytest.raises(FmuCallError):
        inst.do_step(0.002, 0.002)
    assert any("step size 0.002 s, but the first step was 0.001 s" in line for line in inst.log)
    inst.close()


LOOP = """
name: predictor-loop
stop_time: 20.0
base_step: 0.01
algorithm: gauss-seidel
components:
  ref:
    fmu: Reference
    parameters: {trajectory: hover, point: [0.0, 0.0, -1.0], yaw: 0.2, yaw_amplitude: 0.2, yaw_omega: 0.3}
  pred:
    fmu: PREDICTOR
    parameters: {form: known_delay, delay: 0.2}
  outer:
    fmu: OuterLoop
    parameters: {controller: npsi_linear}
  plant:
    fmu: QuadrotorPlant
    parameters: {ideal_attitude: true, p0: [0.0, 0.0, -0.8]}
connections:
  - {from: plant.p, to: pred.p_D, delay: 0.2}
  - {from: plant.v, to: pred.v_D, delay: 0.2}
  - {from: "plant.eta[3]", to: pred.psi}
  - {from: "plant.eta_dot[3]", to: pred.psi_dot}
  - {from: ref.p_d, to: pred.p_d}
  - {from: ref.v_d, to: pred.v_d}
  - {from: ref.a_d, to: pred.a_d}
  - {from: outer.u, to: pred.u}
  - {from: pred.p_pred, to: outer.p}
  - {from: pred.v_pred, to: outer.v}
  - {from: pred.u_correction, to: outer.u_offset}
  - {from: plant.eta, to: outer.eta}
  - {from: ref.p_d, to: outer.p_d}
  - {from: ref.v_d, to: outer.v_d}
  - {from: ref.a_d, to: outer.a_d}
  - {from: ref.psi_d, to: outer.psi_d}
  - {from: outer.phi_d, to: "plant.eta_cmd[1]"}
  - {from: outer.theta_d, to: "plant.eta_cmd[2]"}
  - {from: outer.psi_d_out, to: "plant.eta_cmd[3]"}
  - {from: outer.T, to: plant.T}
record:
  interval: 0.01
  variables: [plant.p, pred.prediction_error, pred.p_pred, pred.p_D]
"""


@pytest.mark.slow
def test_cosimulated_loop_with_the_predictor_matches_the_model_loop(predictor_fmu, write_scenario):
    """The Gauss-Seidel master with a 0.2 s link, ideal-attitude plant, OuterLoop npsi_linear and the Predictor:
    the same trajectory as the model-level loop (the wiring and timing of the FMU are those of the model), the
    prediction exact; switched off, the OuterLoop gets p_D."""
    from orchestrator.engine.simulation import run_scenario

    path = write_scenario(LOOP.replace("PREDICTOR", str(predictor_fmu)))
    _, err_model, _, traj_model = closed_loop(hover, 0.2, 20.0, MotionControlPredictor(form="known_delay",
                                                                                       delay=0.2))
    for enabled in (True, False):
        r = run_scenario(path, write=False, overrides=[f"pred.enabled={str(enabled).lower()}"])
        assert r.outcome.status == "completed"
        p = np.column_stack([r.column(f"plant.p[{i}]") for i in (1, 2, 3)])
        assert np.linalg.norm(p[-1] - [0.0, 0.0, -1.0]) < 1e-6
        pe = np.column_stack([r.column(f"pred.prediction_error[{i}]") for i in range(1, 7)])
        assert np.abs(pe).max() < 1e-12
        if enabled:
            assert np.abs(p - traj_model).max() < 1e-6
        else:
            assert np.array_equal(r.column("pred.p_pred[3]"), r.column("pred.p_D[3]"))
