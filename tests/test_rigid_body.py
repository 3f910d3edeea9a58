"""Rigid-body model math of Section 2.1 (issue 3, first part): invariants and closed-form motions."""
import math

import numpy as np
import pytest

from fmus.models.rigid_body import (RigidBody, euler_from_rotation, euler_rate_matrix, quaternion_from_euler,
                                    rotation_from_quaternion)


def _rz(a):
    return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])


def _ry(a):
    return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])


def _rx(a):
    return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])


def test_hover_equilibrium_holds_over_10_s():
    body = RigidBody(p0=(0.0, 0.0, -1.2))
    for _ in range(10000):
        body.advance(0.001, thrust=body.m * body.g)
    assert np.abs(body.p - [0.0, 0.0, -1.2]).max() < 1e-12
    assert np.abs(body.v).max() < 1e-12
    assert np.abs(body.eta).max() < 1e-12


def test_free_fall_matches_g_t2_over_2():
    body = RigidBody(p0=(0.0, 0.0, -10.0))
    for _ in range(100):
        body.advance(0.01, thrust=0.0)
    assert body.p[2] == pytest.approx(-10.0 + 9.8 * 1.0 ** 2 / 2, abs=1e-12)
    assert body.v[2] == pytest.approx(9.8, abs=1e-12)  # NED: falling is +z


def test_torque_free_rotation_conserves_energy_and_angular_momentum():
    body = RigidBody(inertia=(0.03, 0.03, 0.05), omega0=(1.0, 0.5, 2.0), eta0=(0.1, -0.2, 0.3))
    energy = lambda b: 0.5 * b.omega @ b.J @ b.omega  # noqa: E731
    momentum = lambda b: b.rotation @ b.J @ b.omega  # noqa: E731 (expressed in N, where it is constant)
    e0, h0 = energy(body), momentum(body)
    for _ in range(1000):
        body.advance(0.01, thrust=0.0)
    assert energy(body) == pytest.approx(e0, rel=1e-9)
    assert np.allclose(momentum(body), h0, rtol=0, atol=1e-9 * np.linalg.norm(h0))
    assert not np.allclose(body.omega, [1.0, 0.5, 2.0])  # it did precess: the test is not vacuous


def test_communication_step_does_not_change_the_result_for_held_inputs():
    a = RigidBody(omega0=(0.3, -0.2, 0.1))
    b = RigidBody(omega0=(0.3, -0.2, 0.1))
    inputs = dict(thrust=17.0, torque=(0.01, -0.02, 0.005))
    for _ in range(1000):
        a.advance(0.001, **inputs)
    for _ in range(200):
        b.advance(0.005, **inputs)
    # both integrate with 1 ms RK4 sub-steps: identical up to rounding
    assert np.allclose(a.state, b.state, rtol=0, atol=1e-12)


@pytest.mark.parametrize("eta", [(0.1, -0.4, 2.5), (-1.0, 1.2, -3.0), (0.0, 0.0, 0.3)])
def test_euler_conventions_are_zyx(eta):
    r = rotation_from_quaternion(quaternion_from_euler(*eta))
    assert np.allclose(r, _rz(eta[2]) @ _ry(eta[1]) @ _rx(eta[0]), atol=1e-14)
    assert np.allclose(euler_from_rotation(r), eta, atol=1e-12)


def test_euler_rates_follow_2_8():
    body = RigidBody(eta0=(0.2, -0.3, 0.4), omega0=(0.5, -0.4, 0.3))
    eta0 = body.eta.copy()
    rate = euler_rate_matrix(eta0[0], eta0[1]) @ body.omega
    body.advance(1e-6, thrust=0.0)
    assert np.allclose((body.eta - eta0) / 1e-6, rate, rtol=1e-5)


def test_bad_parameters():
    with pytest.raises(ValueError, match="mass"):
        RigidBody(mass=0.0)
    with pytest.raises(ValueError, match="inertia"):
        RigidBody(inertia=(0.03, -0.03, 0.05))
