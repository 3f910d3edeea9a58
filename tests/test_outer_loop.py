"""Outer-loop controllers (Chapters 3-5): saturation properties, thrust/attitude mappings, bounds, closed loops
with an ideal inner loop, design conditions of Remark 3.2, and the FMU."""
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from fmus.models.outer_loop import (
    A0_BAR, B_BOUND, N3, BodyFrameNestedSaturation, NPsiLinearController, NPsiNestedSaturation, OuterLoopInputs,
    check_nested_conditions, design_nested_saturation, make_controller, rotation_zoh, rotation_zyx, skew,
    thrust_attitude_body, thrust_attitude_npsi, virtual_control_body, virtual_control_npsi, yaw_rotation)
from fmus.models.saturation import Saturation, hard_saturation, smooth_saturation
from tests.helpers import fmu_in_initialization, real_port

G, MASS = 9.8, 1.6
P_D = np.array([0.0, 0.0, -1.2])  # Section 3.4
PSI_D = math.radians(17.0)
ROOT = Path(__file__).resolve().parent.parent


def table_3_3(saturation="smooth", tracking=False, b=0.1613):
    m2 = 3.8163
    m1 = b * 0.99 * m2
    return BodyFrameNestedSaturation([0.9, 0.8], [m1, m2], [0.99 * m1, 0.99 * m2], saturation, MASS, G, tracking)


def table_3_4_levels(b=0.1613):
    m3 = 4.5
    m2 = b * 0.95 * m3
    m1 = b * 0.95 * m2
    return [m1, m2, m3], [0.95 * m1, 0.95 * m2, 0.95 * m3]


def table_3_4():
    M, L = table_3_4_levels()
    return BodyFrameNestedSaturation([1.0, 0.8, 3.6], M, L, "smooth", MASS, G)


def constant(p_d):
    return lambda t: (np.asarray(p_d, float), np.zeros(3), np.zeros(3))


def simulate(ctrl, p0, v0, t_end, ref=constant(P_D), psi_d=PSI_D, h=0.01, force=(0.0, 0.0, 0.0)):
    """Sampled controller, ideal inner loop: the attitude becomes the commanded one and is held over the step.

    The controller measures the attitude of the previous step (which the body held until now) and gets the body
    rate that carries it to the new command, so its integrator sees the rotation of the body frame."""
    p, v, eta = np.array(p0, float), np.array(v0, float), np.zeros(3)
    f = np.asarray(force, float) / MASS
    n = int(round(t_end / h))
    err, cmd_log = np.empty((n + 1, 3)), np.empty((n, 3))
    err[0] = p - ref(0.0)[0]
    for k in range(n):
        p_d, v_d, a_d = ref(k * h)
        x = OuterLoopInputs(p=p, v=v, eta=eta, p_d=p_d, v_d=v_d, a_d=a_d, psi_d=psi_d)
        out = ctrl.output(x)
        cmd = np.array([out.phi_d, out.theta_d, out.psi_d])
        r = rotation_zyx(cmd)
        x.omega = Rotation.from_matrix(rotation_zyx(eta).T @ r).as_rotvec() / h
        x.psi_dot = (cmd[2] - eta[2]) / h
        ctrl.step(h, x)
        a = G * N3 - out.T / MASS * r[:, 2] + f
        p, v, eta = p + v * h + 0.5 * a * h * h, v + a * h, cmd
        err[k + 1] = p - ref((k + 1) * h)[0]
        cmd_log[k] = [out.phi_d, out.theta_d, out.T]
    return err, cmd_log


# ------------------------------------------------------------------------------------------------ saturation
LEVELS = [(np.array([0.5, 1.0, 3.0]), np.array([0.6, 2.0, 3.2])),
          (np.array([0.1, 0.1, 0.1]), np.array([1.0, 1.0, 1.0]))]


@pytest.mark.parametrize("L, M", LEVELS)
def test_smooth_saturation_properties(L, M):
    x = np.linspace(-40.0, 40.0, 40001)[:, None] * np.ones(3)
    s = smooth_saturation(x, L, M)
    assert s.shape == x.shape
    lin = np.abs(x) <= L
    assert np.array_equal(s[lin], x[lin])  # linear on |x| <= L
    assert np.all(np.abs(s) <= M)  # bounded by M; strictly wherever e^{-2(|x|-L)} is representable
    assert np.all((np.abs(s) < M) | (np.abs(x) >= L + 15.0))
    assert np.all(np.diff(s, axis=0) >= 0.0)  # nondecreasing
    assert np.all(x[x != 0] * s[x != 0] > 0.0)
    assert np.array_equal(smooth_saturation(-x, L, M), -s)  # odd
    assert np.allclose(smooth_saturation(np.full(3, 1e6), L, M), M, rtol=0, atol=1e-15)  # tends to M
    assert np.all(M - smooth_saturation(L + 10.0, L, M) < 1e-7)


@pytest.mark.parametrize("L, M", LEVELS)
def test_smooth_saturation_is_c1_at_L(L, M):
    eps = 1e-7
    right = smooth_saturation(L + eps, L, M)
    assert np.allclose(right, L + eps, rtol=0, atol=1e-12)  # continuous, slope 1 from the right
    slope = (smooth_saturation(L + 2 * eps, L, M) - right) / eps
    assert np.allclose(slope, 1.0, atol=1e-5)
    # not C2: the curvature jumps to 2 (beta - 1) / beta (module docstring)
    d = 1e-5
    curv = (smooth_saturation(L + 2 * d, L, M) - 2 * smooth_saturation(L + d, L, M) + L) / d ** 2
    beta = M - L
    assert np.allclose(curv, 2 * (beta - 1) / beta, rtol=1e-3, atol=1e-3)


def test_smooth_with_equal_levels_is_hard_and_levels_are_checked():
    x = np.linspace(-5, 5, 101)
    assert np.array_equal(smooth_saturation(x, 1.5, 1.5), hard_saturation(x, 1.5))
    assert np.array_equal(Saturation(0.5, 1.5, "hard")(x), np.clip(x, -1.5, 1.5))
    for L, M in ((0.0, 1.0), (2.0, 1.0), (-1.0, 1.0), ([0.5, 2.0, 0.5], 1.0)):
        with pytest.raises(ValueError, match="L"):
            Saturation(L, M)
    with pytest.raises(ValueError, match="smooth, hard"):
        Saturation(0.5, 1.0, "tanh")


# ------------------------------------------------------------------------------------------------ mappings
def test_body_mapping_3_10_round_trip_and_psi_is_irrelevant():
    rng = np.random.default_rng(1)
    for _ in range(500):
        g_eff = G - rng.uniform(-2.0, 2.0)  # (3.14) with a vertical reference acceleration
        u = np.array([rng.uniform(-0.6, 0.6) * g_eff, rng.uniform(-0.5, 0.5) * g_eff, rng.uniform(-5.0, 5.0)])
        thrust, phi, theta = thrust_attitude_body(u, g_eff, MASS)
        assert np.allclose(virtual_control_body(thrust, phi, theta, g_eff, MASS), u, rtol=0, atol=1e-12)
        psi = rng.uniform(-math.pi, math.pi)
        r = rotation_zyx((phi, theta, psi))
        assert np.allclose(g_eff * r.T @ N3 - thrust / MASS * N3, u, rtol=0, atol=1e-12)


def test_npsi_mapping_4_45_round_trip_and_printed_4_45c_fails():
    rng = np.random.default_rng(2)
    printed_err = []
    for _ in range(500):
        u = np.array([rng.uniform(-6, 6), rng.uniform(-6, 6), rng.uniform(-8, 0.9 * G)])
        thrust, phi, theta = thrust_attitude_npsi(u, G, MASS)
        assert np.allclose(virtual_control_npsi(thrust, phi, theta, G, MASS), u, rtol=0, atol=1e-12)
        psi = rng.uniform(-math.pi, math.pi)  # the model in N: u^psi = R_psi^T (g n3 - T/m R b3)
        r = rotation_zyx((phi, theta, psi))
        assert np.allclose(yaw_rotation(psi).T @ (G * N3 - thrust / MASS * r[:, 2]), u, rtol=0, atol=1e-12)
        theta_printed = math.asin(MASS / thrust * u[0] * math.cos(phi))
        printed_err.append(abs(virtual_control_npsi(thrust, phi, theta_printed, G, MASS)[0] - u[0]))
    assert max(printed_err) > 1.0  # the printed (4.45c) does not invert the model
    assert thrust_attitude_npsi(G * N3, G, MASS) == (0.0, 0.0, 0.0)  # free fall stays defined


def test_rotation_zoh_is_exact():
    rng = np.random.default_rng(3)
    for scale in (1e-6, 1e-2, 3.0):
        w, h = rng.normal(size=3) * scale, 0.02
        aug = np.zeros((6, 6))
        aug[:3, :3], aug[:3, 3:] = -skew(w), np.eye(3)
        ref = scipy.linalg.expm(aug * h)
        e, gm = rotation_zoh(w, h)
        assert np.allclose(e, ref[:3, :3], rtol=0, atol=1e-14)
        assert np.allclose(gm, ref[:3, 3:], rtol=0, atol=1e-15)
    assert np.allclose(skew(N3), A0_BAR)


# ------------------------------------------------------------------------------------------------ control laws
def test_body_frame_law_in_its_linear_region():
    k1, k2, k3 = np.array([0.9, 1.1, 0.7]), np.array([0.8, 0.6, 1.2]), np.array([3.6, 3.0, 2.0])
    big = np.full(3, 50.0)
    two = BodyFrameNestedSaturation([k1, k2], [big, big], [0.9 * big, 0.9 * big])
    three = BodyFrameNestedSaturation([k1, k2, k3], [big] * 3, [0.9 * big] * 3)
    three.xi[:] = [0.1, -0.2, 0.05]
    x = OuterLoopInputs(p=np.array([0.3, -0.2, -1.0]), v=np.array([0.1, 0.2, -0.1]), eta=np.array([0.1, -0.2, 0.7]),
                        p_d=P_D)
    rt = rotation_zyx(x.eta).T
    d1, vb = rt @ (x.p - x.p_d), rt @ x.v
    y1, y2 = k2 * d1 + vb, vb
    assert np.allclose(two.output(x).u, -k2 * y2 - k1 * y1, rtol=1e-14)  # (3.6) with linear Sigma_i
    y1 = k2 * k3 * three.xi + (k2 + k3) * d1 + vb
    y2, y3 = k3 * d1 + vb, vb
    assert np.allclose(three.output(x).u, -k3 * y3 - k2 * y2 - k1 * y1, rtol=1e-14)  # (3.11)
    out = two.output(x)
    assert np.allclose(virtual_control_body(out.T, out.phi_d, out.theta_d, G, MASS), out.u, atol=1e-12)


def test_integrator_follows_remark_3_3():
    ctrl = table_3_4()
    x = OuterLoopInputs(p=np.array([0.2, 0.1, -1.0]), v=np.zeros(3), eta=np.array([0.05, -0.1, 0.3]),
                        omega=np.array([0.3, -0.2, 0.5]), p_d=P_D)
    ctrl.step(0.05, x)
    d1 = rotation_zyx(x.eta).T @ (x.p - x.p_d)
    e, gm = rotation_zoh(x.omega, 0.05)
    assert np.allclose(ctrl.xi, gm @ d1, rtol=1e-14)
    before = ctrl.output(x)
    ctrl.output(x)
    assert np.array_equal(ctrl.output(x).u, before.u)  # output() does not move the state
    ctrl.reset()
    assert not ctrl.xi.any()


def test_angle_and_thrust_bounds_hold_for_large_errors():
    ctrl = table_3_3()
    assert math.degrees(ctrl.theta_m) == pytest.approx(22.918, abs=1e-3)  # arcsin(M2/g), "22.9 deg"
    assert math.degrees(ctrl.phi_m) == pytest.approx(25.011, abs=1e-3)  # arcsin(tan theta_m), "25.0 deg"
    assert ctrl.T_max == pytest.approx(21.7861, abs=1e-4)
    rng = np.random.default_rng(4)
    worst = np.zeros(3)
    for i in range(3000):
        v = np.array([-9.0, 9.0, 0.0]) if i % 3 == 0 else rng.uniform(-12, 12, 3)
        x = OuterLoopInputs(p=P_D + rng.uniform(-8, 8, 3), v=v,
                            eta=np.array([*rng.uniform(-0.45, 0.45, 2), rng.uniform(-math.pi, math.pi)]), p_d=P_D)
        out = ctrl.output(x)
        worst = np.maximum(worst, [abs(out.theta_d), abs(out.phi_d), out.T])
    assert worst[0] <= ctrl.theta_m and worst[1] <= ctrl.phi_m and worst[2] <= ctrl.T_max
    assert worst[0] > 0.99 * ctrl.theta_m and worst[1] > 0.97 * ctrl.phi_m  # the bounds are approached
    assert math.degrees(worst[0]) < 22.92 and math.degrees(worst[1]) < 25.02 and worst[2] < 21.79


def test_npsi_bounds_hold():
    ctrl = NPsiNestedSaturation([1.0, 1.0], [0.72, 5.0], [0.99 * 0.72, 4.95], "hard", MASS, G)  # Table 5.1
    rng = np.random.default_rng(5)
    worst = np.zeros(3)
    for _ in range(2000):
        x = OuterLoopInputs(p=rng.uniform(-10, 10, 3), v=rng.uniform(-10, 10, 3),
                            eta=np.array([0.0, 0.0, rng.uniform(-math.pi, math.pi)]))
        out = ctrl.output(x)
        assert np.all(np.abs(out.u) <= 5.0)
        worst = np.maximum(worst, [abs(out.theta_d), abs(out.phi_d), out.T])
    assert np.all(worst <= np.array([ctrl.theta_m, ctrl.phi_m, ctrl.T_max]) * (1 + 1e-12))
    assert ctrl.theta_m == pytest.approx(math.atan(5.0 / (G - 5.0)))
    assert worst[0] > 0.999 * ctrl.theta_m  # hard saturation attains the bound


# ------------------------------------------------------------------------------------------------ closed loops
def test_section_3_4_hover_converges():
    err, cmd = simulate(table_3_3(), [-1.0, -1.0, -0.8], [0.0, 0.0, 0.0], 20.0)
    assert np.linalg.norm(err[-1]) < 0.01
    assert np.linalg.norm(err[int(7 / 0.01)]) < 0.05  # "reaches a small region ... after about 7 seconds"
    assert np.degrees(np.abs(cmd[:, :2])).max() < 5.0  # "the angles are always smaller than 5 deg"


def test_large_initial_velocity_converges_within_bounds():
    ctrl = table_3_3()
    err, cmd = simulate(ctrl, [-1.0, -1.0, -0.8], [-9.0, 9.0, 0.0], 40.0)  # Figure 3.6
    assert np.linalg.norm(err[-1]) < 0.01
    assert np.abs(cmd[:, 1]).max() <= ctrl.theta_m and np.abs(cmd[:, 0]).max() <= ctrl.phi_m
    assert np.abs(cmd[:, 1]).max() > 0.99 * ctrl.theta_m  # the angles reach their limits, as in Figure 3.6
    assert cmd[:, 2].max() <= ctrl.T_max


def test_integral_removes_constant_disturbance():
    force = (0.1, 0.06, 0.0)  # N, below m M1 = 0.169 N (see the next test)
    err_int, _ = simulate(table_3_4(), P_D, np.zeros(3), 30.0, force=force)
    err_plain, _ = simulate(table_3_3(), P_D, np.zeros(3), 30.0, force=force)
    assert np.abs(err_int[-1]).max() < 1e-6
    # without the integrator the offset is d / (m k1 k2) in the linear region
    assert np.allclose(err_plain[-1][:2], np.array(force[:2]) / (MASS * 0.9 * 0.8), rtol=1e-3)


def test_integral_authority_is_the_innermost_level():
    """In steady state xi acts only through Sigma_1, so it can cancel at most M_1 = b^2 L ... = 0.106 m/s^2."""
    M1 = table_3_4_levels()[0][0]
    force = np.array([0.5, 0.3, 0.0])  # N: 0.31 and 0.19 m/s^2, both above M1
    assert np.all(force[:2] / MASS > M1)
    err, _ = simulate(table_3_4(), P_D, np.zeros(3), 30.0, force=force)
    assert np.all(np.abs(err[-1][:2]) > 0.01)


def test_corollary_3_5_tracking():
    def ref(t):  # constant horizontal velocity (Corollary 3.5), vertical sinusoid |p_d3''| < g
        return (np.array([0.08 * t, -0.05 * t, -1.2 + 0.2 * math.sin(0.4 * t)]),
                np.array([0.08, -0.05, 0.08 * math.cos(0.4 * t)]), np.array([0.0, 0.0, -0.032 * math.sin(0.4 * t)]))

    err_track, _ = simulate(table_3_3(tracking=True), ref(0)[0], ref(0)[1], 30.0, ref)
    err_reg, _ = simulate(table_3_3(), ref(0)[0], ref(0)[1], 30.0, ref)
    assert np.abs(err_track[1000:]).max() < 2e-3  # only the sampling remains
    assert np.abs(err_reg[1000:]).max() > 0.05  # without v_d the constant-velocity reference lags


def test_remark_3_6_horizontal_reference_acceleration_gives_bounded_error():
    w = 0.2828

    def ref(t):  # unit circle of Section 4.5.1: |p_d''| = w^2 = 0.08 m/s^2 < min(M_21, M_22)
        c, s = math.cos(w * t), math.sin(w * t)
        return np.array([c, s, -1.2]), np.array([-w * s, w * c, 0.0]), np.array([-w * w * c, -w * w * s, 0.0])

    err, _ = simulate(table_3_3(tracking=True), ref(0)[0], ref(0)[1], 30.0, ref)
    assert 0.01 < np.abs(err[1500:]).max() < 0.2  # bounded, not zero: a_d acts as a disturbance


def _ideal_npsi_loop(ctrl, chi, x0, t_eval):
    """Continuous closed loop with ideal attitude, measured yaw psi = 0.3 + chi t; returns e = p - p_d, e'."""
    def rhs(t, s):
        psi = 0.3 + chi * t
        out = ctrl.output(OuterLoopInputs(p=s[:3], v=s[3:], eta=np.array([0.0, 0.0, psi]), psi_dot=chi))
        r = rotation_zyx((out.phi_d, out.theta_d, psi))
        return np.concatenate([s[3:], G * N3 - out.T / MASS * r[:, 2]])

    return solve_ivp(rhs, (t_eval[0], t_eval[-1]), x0, t_eval=t_eval, rtol=1e-11, atol=1e-13).y.T


@pytest.mark.parametrize("chi", [0.0, 0.5])
def test_npsi_nested_linear_region_is_the_linear_system_5_2(chi):
    ctrl = NPsiNestedSaturation([1.0, 1.0], [0.72, 5.0], [0.99 * 0.72, 0.99 * 5.0], "smooth", MASS, G)
    t = np.linspace(0.0, 8.0, 81)
    s = _ideal_npsi_loop(ctrl, chi, np.array([0.2, -0.3, 0.1, 0.1, 0.1, -0.1]), t)
    ys = np.empty((len(t), 6))
    for i, (ti, si) in enumerate(zip(t, s)):
        rt = yaw_rotation(0.3 + chi * ti).T
        ys[i] = np.concatenate([rt @ (si[:3] + si[3:]), rt @ si[3:]])  # y1 = p^psi + v^psi, y2 = v^psi
    assert np.abs(ys[:, :3]).max() < 0.99 * 0.72 and np.abs(ys[:, :3] + ys[:, 3:]).max() < 4.95  # linear region
    a0 = -chi * A0_BAR

    def linear(_, y):  # (5.2) with u = -(y2 + y1)
        u = -(y[3:] + y[:3])
        return np.concatenate([a0 @ y[:3] + y[3:] + u, a0 @ y[3:] + u])

    ref = solve_ivp(linear, (0.0, 8.0), ys[0], t_eval=t, rtol=1e-11, atol=1e-13).y.T
    assert np.allclose(ys, ref, rtol=0, atol=1e-8)
    if chi == 0.0:
        a = np.block([[-np.eye(3), np.zeros((3, 3))], [-np.eye(3), -np.eye(3)]])
        assert np.allclose(ys[-1], scipy.linalg.expm(a * 8.0) @ ys[0], rtol=0, atol=1e-8)


@pytest.mark.parametrize("chi", [0.0, 0.5])
def test_npsi_linear_controller_matches_its_linear_closed_loop(chi):
    ctrl = NPsiLinearController(np.hstack([-2 * np.eye(3), -3 * np.eye(3)]), MASS, G)  # Section 4.5.1
    t = np.linspace(0.0, 6.0, 61)
    x0 = np.array([1.0, -0.5, 0.4, 0.0, 0.3, 0.0])
    s = _ideal_npsi_loop(ctrl, chi, x0, t)
    a = np.block([[np.zeros((3, 3)), np.eye(3)], [-2 * np.eye(3), -3 * np.eye(3)]])  # e'' = -2e - 3e' for any yaw
    ref = np.array([scipy.linalg.expm(a * ti) @ x0 for ti in t])
    assert np.allclose(s, ref, rtol=0, atol=1e-8)


def test_npsi_feedforward_tracks_a_circle_exactly():
    ctrl = NPsiNestedSaturation([1.0, 1.0], [0.72, 5.0], [0.71, 4.95], "smooth", MASS, G)
    w = 0.2828
    c, s = math.cos(w), math.sin(w)
    x = OuterLoopInputs(p=np.array([c, s, -1.2]), v=w * np.array([-s, c, 0.0]), eta=np.array([0.0, 0.0, 0.4]),
                        p_d=np.array([c, s, -1.2]), v_d=w * np.array([-s, c, 0.0]),
                        a_d=-w * w * np.array([c, s, 0.0]))
    out = ctrl.output(x)  # on the reference, the commanded acceleration is the reference acceleration
    r = rotation_zyx((out.phi_d, out.theta_d, 0.4))
    assert np.allclose(G * N3 - out.T / MASS * r[:, 2], x.a_d, rtol=0, atol=1e-12)


def test_npsi_integral_removes_constant_disturbance():
    M, L = table_3_4_levels()
    err, _ = simulate(NPsiNestedSaturation([1.0, 0.8, 3.6], M, L, "smooth", MASS, G), P_D, np.zeros(3), 30.0,
                      force=(0.1, 0.06, 0.05))
    assert np.abs(err[-1]).max() < 1e-6


def test_u_offset_is_added_to_the_npsi_virtual_control_before_4_45():
    """u_offset (the predictor's -K~_e (z_D - x_D) of (4.21), (4.25), (4.31)) adds to u^psi before (4.45) in both
    N^psi controllers; the body-frame controllers ignore it."""
    offset = np.array([0.3, -0.2, 0.5])
    x = OuterLoopInputs(p=np.array([0.2, -0.1, -1.0]), v=np.array([0.1, 0.0, -0.05]), eta=np.array([0.0, 0.0, 0.4]),
                        p_d=P_D, a_d=np.array([0.05, 0.0, 0.1]))
    shifted = OuterLoopInputs(**{**x.__dict__, "u_offset": offset})
    for ctrl in (NPsiLinearController(np.hstack([-2 * np.eye(3), -3 * np.eye(3)]), MASS, G),
                 NPsiNestedSaturation([1.0, 1.0], [0.72, 5.0], [0.71, 4.95], "smooth", MASS, G)):
        base, out = ctrl.output(x), ctrl.output(shifted)
        assert np.allclose(out.u, base.u + offset, rtol=0, atol=1e-15)
        assert np.allclose(virtual_control_npsi(out.T, out.phi_d, out.theta_d, G, MASS), out.u, rtol=0, atol=1e-12)
    body = table_3_3()
    assert np.array_equal(body.output(shifted).u, body.output(x).u)


# ------------------------------------------------------------------------------------------------ design
def test_remark_3_2_design_and_b_rounding():
    theta_m = math.asin(3.8163 / G)
    args = (theta_m, math.asin(math.tan(theta_m)), MASS * (G + 3.8163))
    printed = design_nested_saturation(*args, b=0.1614, gains=[0.9, 0.8])
    assert B_BOUND == pytest.approx(0.161390, abs=1e-6)
    assert {c.name for c in printed.failed()} == {"b bound", "(3.8)"}
    assert printed.a_range[0] >= printed.a_range[1]  # no a satisfies (3.7)-(3.9)
    fixed = design_nested_saturation(*args, b=0.1613, gains=[0.9, 0.8])
    assert fixed.ok, [str(c) for c in fixed.failed()]
    assert np.allclose(fixed.M[1], 3.8163, rtol=1e-4) and np.allclose(fixed.L[1], 0.99 * fixed.M[1])
    assert np.allclose(fixed.M[0], 0.1613 * fixed.L[1]) and np.allclose(fixed.L[0], 0.99 * fixed.M[0])
    assert np.allclose(fixed.u_m, [3.8163, 3.8163, 3.8163], rtol=1e-4)
    # per-axis levels from slightly different u_m break (3.8): the margin at b = 0.1613 is 0.1 %
    per_axis = design_nested_saturation(math.radians(22.9), math.radians(25.0), 21.7861, b=0.1613, equal_levels=False)
    assert "(3.8)" in {c.name for c in per_axis.failed()}


def test_remark_3_3_design_table_3_4():
    theta_m = math.asin(4.5 / G)
    d = design_nested_saturation(theta_m, math.asin(math.tan(theta_m)), MASS * (G + 4.5), b=0.1613, ratio=0.95,
                                 levels=3, gains=[1.0, 0.8, 3.6])
    assert d.ok, [str(c) for c in d.failed()]
    assert math.degrees(math.asin(math.tan(theta_m))) == pytest.approx(31.1, abs=0.05)  # Section 3.5.1
    M, L = table_3_4_levels()
    assert np.allclose([m[0] for m in d.M], M) and np.allclose([li[0] for li in d.L], L)
    bad = check_nested_conditions(M, L, gains=[1.0, 0.3, 0.05])  # k3 < k2^2 / (4 k2 - k1) = 0.45
    assert {c.name for c in bad.failed()} == {"(3.12)"}
    bad = check_nested_conditions(M[:2], L[:2], gains=[4.0, 0.5])
    assert {c.name for c in bad.failed()} == {"k2 > k1/4"}


def test_make_controller_rejects_unknown_names():
    levels = dict(gains=[0.9, 0.8, 3.6], M=[0.6, 3.8, 4.5], L=[0.59, 3.7, 4.4])
    with pytest.raises(ValueError, match="body_nested, body_nested_integral, body_tracking, npsi_nested, npsi_linear"):
        make_controller("pid", **levels)
    with pytest.raises(ValueError, match="smooth, hard"):
        make_controller("body_nested", saturation="soft", **levels)
    with pytest.raises(ValueError, match="npsi_linear"):
        make_controller("npsi_linear", K=np.zeros((3, 6)), integral=True, **levels)
    assert make_controller("body_nested_integral", **levels).integral
    assert make_controller("npsi_nested", integral=True, **levels).integral
    assert not make_controller("body_tracking", **levels).integral


# ------------------------------------------------------------------------------------------------ FMU
@pytest.fixture(scope="module")
def outer_loop_fmu():
    from orchestrator.fmi.build import build_fmu, validate

    r = build_fmu(ROOT / "fmus" / "components" / "outer_loop_fmu.py")
    assert validate(r.path) == []
    return r.path


def _instance(path, name, values):
    return fmu_in_initialization(path, name, values)


def test_fmu_outputs_bounds_and_state_restore(outer_loop_fmu):
    M, L = table_3_4_levels()
    values = {"controller": "body_nested_integral", "k1[1]": 1.0, "k1[2]": 1.0, "k1[3]": 1.0}
    for i in range(3):
        for j in range(3):
            values[f"M{i + 1}[{j + 1}]"], values[f"L{i + 1}[{j + 1}]"] = M[i], L[i]
    model, inst = _instance(outer_loop_fmu, "ol", values)
    inst.exit_initialization_mode()
    assert not any("warning" in line for line in inst.log)  # Table 3.4 with b = 0.1613 meets every condition
    outs = ["T", "phi_d", "theta_d", "psi_d_out", "u[1]", "u[2]", "u[3]"]
    port_in = real_port(model, ["p[1]", "p[2]", "p[3]", "p_d[3]", "psi_d", "omega[3]"])
    port_out = real_port(model, outs)
    port_in.values[:] = [0.3, -0.2, -1.0, -1.2, 0.3, 0.2]
    inst.write(port_in)
    assert inst.get_real_by_name(["T_max", "theta_m"]) == pytest.approx([MASS * (G + 4.5), math.asin(4.5 / G)])
    inst.do_step(0.0, 0.01)
    state = inst.get_state()
    inst.do_step(0.01, 0.01)
    after_two = inst.read(port_out).copy()
    inst.set_state(state)
    inst.do_step(0.01, 0.01)
    assert np.array_equal(inst.read(port_out), after_two)  # the integrator came back with the state

    ref = table_3_4()
    x = OuterLoopInputs(p=np.array([0.3, -0.2, -1.0]), v=np.zeros(3), eta=np.zeros(3), omega=np.array([0, 0, 0.2]),
                        p_d=P_D, psi_d=0.3)
    ref.step(0.01, x)
    ref.step(0.01, x)
    out = ref.output(x)
    assert np.allclose(after_two, [out.T, out.phi_d, out.theta_d, 0.3, *out.u], rtol=1e-12, atol=1e-15)
    inst.close()


def test_fmu_rejects_unknown_controller(outer_loop_fmu):
    from orchestrator.fmi.fmu import FmuCallError

    _, inst = _instance(outer_loop_fmu, "bad", {"controller": "lqr"})
    with pytest.raises(FmuCallError):
        inst.exit_initialization_mode()
    assert any("allowed values are body_nested, body_nested_integral" in line for line in inst.log)
    inst.close()


def test_fmu_declares_feedthrough_and_state_outputs(outer_loop_fmu):
    from orchestrator.fmi.fmu import load_model

    model = load_model(outer_loop_fmu)
    ft = model.feedthrough_inputs()
    assert {"p[1]", "v[3]", "eta[3]", "p_d[2]", "v_d[1]", "a_d[3]", "psi_d", "u_offset[1]", "u_offset[3]"} <= ft
    assert not {"omega[1]", "psi_dot"} & ft  # they only drive the integrator
    names = set(model.variables)
    assert {"T", "phi_d", "theta_d", "psi_d_out", "phi_m", "theta_m", "T_max", "u[1]", "u[2]", "u[3]"} <= names
    assert {"controller", "saturation", "mass", "g", "integral", "K[3,6]", "k3[1]", "M3[3]", "L1[2]"} <= names


def test_fmu_adds_u_offset_to_the_npsi_control(outer_loop_fmu):
    model, inst = _instance(outer_loop_fmu, "offset", {"controller": "npsi_linear"})
    inst.exit_initialization_mode()
    ins = real_port(model, ["p[1]", "p[3]", "eta[3]", "u_offset[1]", "u_offset[2]", "u_offset[3]"])
    outs = real_port(model, ["T", "phi_d", "theta_d", "u[1]", "u[2]", "u[3]"])
    ins.values[:] = [0.2, -1.1, 0.3, 0.0, 0.0, 0.0]
    inst.write(ins)
    inst.do_step(0.0, 0.01)
    base = inst.read(outs).copy()
    ins.values[3:] = [0.4, -0.3, 0.2]
    inst.write(ins)
    inst.do_step(0.01, 0.01)
    out = inst.read(outs).copy()
    assert np.allclose(out[3:], base[3:] + [0.4, -0.3, 0.2], rtol=0, atol=1e-15)
    assert np.allclose(virtual_control_npsi(*out[:3], G, MASS), out[3:], rtol=0, atol=1e-12)
    inst.close()
