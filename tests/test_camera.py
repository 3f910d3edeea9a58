"""Camera model and FMU (fmus.models.camera, fmus.components.camera_fmu): Section 2.1.3, (2.10)-(2.19)."""
import math
from functools import partial
from pathlib import Path

import numpy as np

from fmus.models.camera import (
    DESIRED_IMAGE_4_5_2, POINTS_4_5_2, CameraModel, desired_from_image, desired_from_pose, feature_rate,
    interaction_matrix, moment, orientation, points_in_camera, project, rot_z, skew, to_pixels, virtual_plane,
    wrap_half_pi)
from fmus.models.quadrotor_plant import QuadrotorPlantModel
from fmus.models.rigid_body import RigidBody
from fmus.models.rotors import Rotors
from tests.helpers import fmu_in_initialization, real_port

WIDE = dict(focal_length=200.0, principal_point=(1000.0, 1000.0), image_size=(2000.0, 2000.0))


def camera(desired=None, **kw):
    return CameraModel(POINTS_4_5_2, desired or desired_from_image(DESIRED_IMAGE_4_5_2), **kw)


def test_projection_hand_computed():
    # vehicle 2 m above the ground, level, yaw 0: p_o^c = (0.4, -0.2, 2); f = 200 -> y = (40, -20)
    pc = points_in_camera([[0.4, -0.2, 0.0]], [0.0, 0.0, -2.0], [0.0, 0.0, 0.0])
    assert np.allclose(pc, [[0.4, -0.2, 2.0]])
    y, front = project(pc, 200.0)
    assert front[0] and np.allclose(y, [[40.0, -20.0]])
    u, v = to_pixels(y, 160.0, 100.0, 1.5)  # u = c_u + alpha y1, v = c_v + y2 (2.10)
    assert np.allclose([u[0], v[0]], [220.0, 80.0])
    # yaw 90 deg: R^T (p_o - p) = (-0.2, -0.4, 2)
    pc = points_in_camera([[0.4, -0.2, 0.0]], [0.0, 0.0, -2.0], [0.0, 0.0, math.pi / 2])
    assert np.allclose(pc, [[-0.2, -0.4, 2.0]])
    # behind the camera: not in front, y = 0
    y, front = project(points_in_camera([[0.0, 0.0, -3.0]], [0.0, 0.0, -2.0], [0.0, 0.0, 0.0]), 200.0)
    assert not front[0] and np.all(y == 0.0)


def test_fov_flags_and_invalid_features_hold_last_value():
    cam = camera()  # Pixy defaults: 320 x 200, f = 208
    m = cam.measure([0.0, 0.0, -1.0], [0.0, 0.0, 0.0])
    assert m.valid and m.n_visible == 4 and np.all(m.visible)
    assert np.allclose(m.q, [-0.1, 0.0, 1.0]) and np.allclose(m.yv, DESIRED_IMAGE_4_5_2)
    q_valid = m.q.copy()
    # move 0.3 m along -n2: the point at y = -0.4 leaves the 200 px side (v < 0)
    m = cam.measure([0.0, 0.3, -1.0], [0.0, 0.0, 0.0])
    assert m.n_visible == 3 and list(m.visible) == [True, True, True, False]
    assert not m.valid and np.array_equal(m.q, q_valid)  # flagged, held, finite
    # vehicle below the target plane: nothing in front
    m = cam.measure([0.0, 0.0, 1.0], [0.0, 0.0, 0.0])
    assert m.n_visible == 0 and not m.valid and np.all(m.u == 0.0)
    # back in view: valid again, new value
    m = cam.measure([0.05, 0.0, -1.2], [0.0, 0.0, 0.0])
    assert m.valid and not np.allclose(m.q, q_valid)


def test_virtual_plane_invariant_under_roll_and_pitch():
    rng = np.random.default_rng(1)
    cam = camera(**WIDE)
    for _ in range(20):
        p = np.array([*rng.uniform(-0.5, 0.5, 2), rng.uniform(-2.0, -0.6)])
        psi = rng.uniform(-math.pi, math.pi)
        ref = cam.measure(p, [0.0, 0.0, psi])
        tilted = cam.measure(p, [*rng.uniform(-0.4, 0.4, 2), psi])
        assert ref.valid and tilted.valid
        assert np.abs(tilted.yv - ref.yv).max() < 1e-9
        assert np.abs(tilted.q - ref.q).max() < 1e-9 and abs(tilted.alpha - ref.alpha) < 1e-9
        # and they are the projection of p_o^v = R_psi^T (p_o - p) (2.12)
        pv = (POINTS_4_5_2 - p) @ rot_z(psi)
        assert np.abs(ref.yv - pv[:, :2] / pv[:, 2:3]).max() < 1e-12
    # (2.14) itself, with f in pixels
    y = np.array([[30.0, -12.0], [-50.0, 70.0]])
    yv, ok = virtual_plane(y, 0.0, 0.0, 200.0)
    assert ok.all() and np.allclose(yv, y)


def test_features_obey_2_19_along_a_simulated_trajectory():
    body = RigidBody(p0=np.array([0.2, -0.1, -1.4]), v0=np.array([0.1, -0.05, 0.02]),
                     eta0=np.array([0.05, -0.04, 0.3]), omega0=np.array([0.1, -0.2, 0.3]))
    plant = QuadrotorPlantModel(body, Rotors())
    desired = desired_from_pose(POINTS_4_5_2, [0.0, 0.0, -1.0], 0.4)
    cam = camera(desired, **WIDE)
    h, z3 = 1e-3, np.zeros(3)
    qs, alphas, rates, alpha_rates = [], [], [], []
    for k in range(600):
        t = k * h
        m = cam.measure(plant.body.p, plant.body.eta)
        assert m.valid
        psi, psi_dot = plant.body.eta[2], plant.eta_dot[2]
        qs.append(m.q)
        alphas.append(m.alpha)
        rates.append(feature_rate(m.q, rot_z(psi).T @ plant.body.v, psi_dot, desired.z_star))  # (2.19)
        alpha_rates.append(-psi_dot)
        tau = 0.02 * np.array([math.sin(3 * t), math.cos(2 * t), math.sin(t)])
        plant.step(h, 1.6 * 9.8 * 1.02, tau, np.zeros(4), z3, z3, z3, z3)
    qs, rates = np.array(qs), np.array(rates)
    fd = (qs[2:] - qs[:-2]) / (2 * h)
    assert np.abs(fd - rates[1:-1]).max() < 1e-5 * max(1.0, np.abs(rates).max())
    assert np.abs(rates).max() > 0.05  # the trajectory really moves the features
    a = np.unwrap(np.array(alphas) * 2) / 2
    assert np.abs((a[2:] - a[:-2]) / (2 * h) - np.array(alpha_rates)[1:-1]).max() < 1e-5


def test_q_is_centroid_over_z_star_and_moments_2_16():
    desired = desired_from_pose(POINTS_4_5_2, [0.0, 0.0, -0.8], 0.0)
    cam = camera(desired, **WIDE)
    p, psi = np.array([0.1, 0.2, -1.3]), 0.5
    m = cam.measure(p, [0.1, -0.2, psi])
    pg = ((POINTS_4_5_2 - p) @ rot_z(psi)).mean(axis=0)
    assert np.allclose(m.q, pg / desired.z_star, atol=1e-12)  # q = p_g^v / z*
    d = m.yv - m.yv.mean(axis=0)
    assert math.isclose(moment(m.yv, 2, 0), float(np.sum(d[:, 0] ** 2)))
    assert math.isclose(moment(m.yv, 1, 1), float(np.sum(d[:, 0] * d[:, 1])))


def test_alpha_orientation():
    yv = DESIRED_IMAGE_4_5_2
    m20, m02, m11 = moment(yv, 2, 0), moment(yv, 0, 2), moment(yv, 1, 1)
    assert np.allclose([m20, m02, m11], [0.26, 0.30, 0.10])
    alpha = orientation(yv)
    printed = 0.5 * math.atan(2 * m11 / (m20 - m02))  # the printed formula, equal modulo pi/2
    assert abs(wrap_half_pi(2 * (alpha - printed)) / 2) < 1e-12 or abs(abs(alpha - printed) - math.pi / 2) < 1e-12
    # yawing the vehicle by d rotates the image by -d: alpha' = -psi'
    cam = camera(**WIDE)
    a0 = cam.measure([0, 0, -1.0], [0, 0, 0.0]).alpha
    for d in (0.1, -0.3, 0.7):
        a = cam.measure([0, 0, -1.0], [0.05, -0.05, d]).alpha
        assert abs(wrap_half_pi(a - (a0 - d))) < 1e-12


def test_interaction_matrix_2_11_against_finite_differences():
    f, h = 200.0, 1e-6
    p_b = np.array([[0.3, -0.2, 1.5], [-0.4, 0.1, 1.1]])
    vw = np.array([0.2, -0.1, 0.3, 0.4, -0.2, 0.5])
    rate = -(skew(vw[3:]) @ p_b.T).T - vw[:3]  # (2.9)
    y0, _ = project(p_b, f)
    fd = (project(p_b + h * rate, f)[0] - project(p_b - h * rate, f)[0]) / (2 * h)
    L = interaction_matrix(y0, p_b[:, 2], f)
    assert np.abs(L @ vw - fd.ravel()).max() < 1e-6
    # f = 1 gives the printed matrix
    L1 = interaction_matrix([[0.2, -0.1]], 2.0)
    assert np.allclose(L1[0], [-0.5, 0, 0.1, -0.02, -1.04, -0.1]) and np.allclose(L1[1], [0, -0.5, -0.05, 1.01,
                                                                                            0.02, -0.2])


def test_pixel_noise_is_seeded():
    def run(seed):
        cam, rng = camera(pixel_noise=0.5), np.random.default_rng(seed)
        return np.array([cam.measure([0.0, 0.0, -1.0], [0.0, 0.0, 0.0], rng).u for _ in range(5)])

    a, b, c = run(3), run(3), run(4)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    clean = camera().measure([0.0, 0.0, -1.0], [0.0, 0.0, 0.0]).u
    assert 0.05 < np.std(a - clean) < 2.0


def test_camera_fmu_builds_validates_and_matches_the_model():
    from orchestrator.fmi.build import build_fmu, validate

    path = build_fmu(Path("fmus/components/camera_fmu.py")).path
    assert validate(path) == []
    model, inst = fmu_in_initialization(path, "camera", {"pixel_noise": 0.3, "seed": 7}, stop_time=1.0)
    vr = partial(real_port, model)
    p_in, eta_in = vr([f"p[{i}]" for i in (1, 2, 3)]), vr([f"eta[{i}]" for i in (1, 2, 3)])
    outs = vr([f"q[{i}]" for i in (1, 2, 3)] + ["alpha", "features_valid", "n_visible"]
              + [f"u[{i}]" for i in range(1, 5)] + [f"v[{i}]" for i in range(1, 5)]
              + [f"yv1[{i}]" for i in range(1, 5)] + [f"visible[{i}]" for i in range(1, 9)])
    p_in.values[:] = [0.1, -0.05, -1.1]
    inst.write(p_in)
    inst.exit_initialization_mode()
    cam, rng = camera(pixel_noise=0.3), np.random.default_rng(7)

    def expected(p, eta):
        m = cam.measure(p, eta, rng)
        return np.concatenate([m.q, [m.alpha, float(m.valid), m.n_visible], m.u, m.v, m.yv[:, 0],
                               m.visible.astype(float), np.zeros(4)])

    assert np.allclose(inst.read(outs), expected([0.1, -0.05, -1.1], [0, 0, 0]), rtol=0, atol=1e-12)
    poses = [([0.1, -0.05, -1.1], [0.1, 0.05, 0.2]), ([0.0, 0.3, -1.0], [0.0, 0.0, 0.0]),
             ([0.05, 0.0, -1.2], [0.0, 0.1, -0.1])]
    for k, (p, eta) in enumerate(poses):
        p_in.values[:], eta_in.values[:] = p, eta
        inst.write(p_in)
        inst.write(eta_in)
        inst.do_step(0.02 * k, 0.02)
        got, want = inst.read(outs), expected(p, eta)
        assert np.allclose(got, want, rtol=0, atol=1e-12), (k, got - want)
    assert inst.get_real_by_name(["features_valid"]) == [1.0]
    inst.close()
