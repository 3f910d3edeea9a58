"""Inner-loop PID (3.15), yaw PID (4.41a), Section 3.4 PD, torque from the virtual control (Section 3.3.2)."""
import math

import numpy as np
import pytest

from fmus.models.attitude_pid import AttitudePid
from fmus.models.rigid_body import RigidBody, euler_rate_matrix

J = (0.03, 0.03, 0.05)


def closed_loop(pid, eta_d, seconds=3.0, h=0.001, eta0=(0.0, 0.0, 0.0), disturbance=(0.0, 0.0, 0.0)):
    body = RigidBody(inertia=J, eta0=eta0)
    zero = np.zeros(3)
    worst = 0.0
    for _ in range(int(seconds / h)):
        pid.advance(h, body.eta, body.omega, eta_d, zero)
        tau = pid.torque(body.eta, body.omega, eta_d, zero, zero)
        body.advance(h, thrust=0.0, torque=tau + np.asarray(disturbance))
        worst = max(worst, float(np.abs(body.eta - eta_d).max()))
    return body


@pytest.mark.parametrize("mode,kp,kd", [("pd_feedforward", 4.0, 1.2), ("simplified", 133.0, 40.0),
                                        ("virtual_control", 133.0, 40.0)])
def test_attitude_step_converges(mode, kp, kd):
    eta_d = np.array([0.1, -0.15, 0.3])
    body = closed_loop(AttitudePid([kp] * 3, [0.0] * 3, [kd] * 3, J, mode), eta_d)
    assert np.abs(body.eta - eta_d).max() < 1e-3
    assert np.abs(body.omega).max() < 1e-2


def test_virtual_control_torque_produces_the_commanded_euler_acceleration():
    pid = AttitudePid([5.0, 6.0, 7.0], [0.0] * 3, [1.0, 2.0, 3.0], J, "virtual_control")
    eta, omega = np.array([0.3, -0.4, 1.0]), np.array([0.7, -0.5, 0.9])
    eta_d, eta_d_dot, eta_d_ddot = np.array([0.1, 0.2, 0.5]), np.array([0.0, 0.0, 0.2]), np.array([0.0, 0.0, 0.4])
    tau = pid.torque(eta, omega, eta_d, eta_d_dot, eta_d_ddot)
    e_eta = eta - eta_d
    e_omega = euler_rate_matrix(eta[0], eta[1]) @ omega - eta_d_dot
    wanted = -pid.kp * e_eta - pid.kd * e_omega + eta_d_ddot  # (3.15) plus E3 eta_ddot_d
    # independent check: eta_ddot = d/dt (W w) by finite differences along the rigid-body motion under tau
    body = RigidBody(inertia=J, eta0=tuple(eta), omega0=tuple(omega))
    h = 1e-6
    rates = []
    for _ in range(2):
        rates.append(body.eta_dot.copy())
        body.advance(h, thrust=0.0, torque=tau)
    assert np.allclose((rates[1] - rates[0]) / h, wanted, rtol=1e-4, atol=1e-4)


def test_yaw_error_is_wrapped():
    pid = AttitudePid([1.0] * 3, [0.0] * 3, [0.0] * 3, J, "pd_feedforward")
    tau = pid.torque([0.0, 0.0, 3.1], np.zeros(3), [0.0, 0.0, -3.1], np.zeros(3), np.zeros(3))
    # e = 6.2 rad wraps to 6.2 - 2 pi = -0.083 rad: the short way round, so the torque is small and positive
    assert tau[2] == pytest.approx(2 * math.pi - 6.2, abs=1e-12)


def test_integral_removes_a_constant_torque_disturbance():
    without = closed_loop(AttitudePid([4.0] * 3, [0.0] * 3, [1.2] * 3, J), np.zeros(3), seconds=10,
                          disturbance=(0.05, 0.0, 0.0))
    with_i = closed_loop(AttitudePid([4.0] * 3, [2.0] * 3, [1.2] * 3, J), np.zeros(3), seconds=10,
                         disturbance=(0.05, 0.0, 0.0))
    assert without.eta[0] == pytest.approx(0.05 / 4.0, rel=1e-3)  # P-only offset = disturbance / kp
    assert abs(with_i.eta[0]) < 1e-4


def test_torque_limit_and_anti_windup():
    pid = AttitudePid([4.0] * 3, [2.0] * 3, [1.2] * 3, J, torque_limit=(0.05, 0.05, 0.05),
                      integral_limit=(0.1, 0.1, 0.1))
    for _ in range(2000):  # a large error held for 2 s against the limit
        pid.advance(0.001, [0.5, 0.0, 0.0], np.zeros(3), np.zeros(3), np.zeros(3))
        tau = pid.torque([0.5, 0.0, 0.0], np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3))
    assert tau[0] == pytest.approx(-0.05)
    # only the first step integrates (the limit is seen at the first torque evaluation); then it stops
    assert pid.integral[0] == pytest.approx(0.5 * 0.001)


def test_bad_mode():
    with pytest.raises(ValueError, match="torque_mode"):
        AttitudePid([1] * 3, [0] * 3, [0] * 3, J, "magic")
