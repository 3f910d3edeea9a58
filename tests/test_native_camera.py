"""CameraC (fmus/native/camera) and IbvsControllerC (fmus/native/ibvs_controller), the native C twins of the
pythonfmu Camera and IbvsController: the same model descriptions, the same frames and controls bit for bit
(their arithmetic is the Python models', operation for operation, the pixel noise numpy's stream), the same
refusals with the same messages, FMU states that restore, and the Section 4.5.2 visual-servoing scenario
unchanged, bit for bit, with either or both in place of the Python FMUs."""
import math

import numpy as np
import pytest

from orchestrator.fmi.build import build_fmu, builtin_components, builtin_fmu_path
from tests.conftest import ROOT
from tests.native_twins import (assert_refused_as_python, assert_state_restores, compare_descriptions,
                                compile_sources_alone, pair, run_swapped)

CAMERA_SOURCE = ROOT / "fmus" / "native" / "camera"
CAMERA_PAIR = ("Camera", "CameraC")
POSE = [f"{n}[{i}]" for n in ("p", "eta") for i in (1, 2, 3)]
CAMERA_OUTPUTS = ([f"q[{i}]" for i in (1, 2, 3)] + ["alpha", "features_valid", "n_visible"]
                  + [f"{n}[{i}]" for n in ("u", "v", "yv1", "yv2", "visible") for i in range(1, 9)]
                  + [f"q_star[{i}]" for i in (1, 2, 3)] + ["alpha_star", "z_star"]
                  + [f"L[{i}]" for i in range(1, 97)])
SCENARIO = ROOT / "scenarios" / "chapter4" / "section_4_5_2_visual_servoing.yaml"


@pytest.fixture(scope="module")
def camera_paths(fmu_cache):
    return {name: builtin_fmu_path(name) for name in CAMERA_PAIR}


# ---------------------------------------------------------------------------------------------- CameraC itself
def test_camera_twin_is_a_builtin_with_the_variables_of_the_python_camera(camera_paths, tmp_path):
    assert builtin_components()["CameraC"] == CAMERA_SOURCE
    assert build_fmu(CAMERA_SOURCE).path == camera_paths["CameraC"]
    assert compare_descriptions(camera_paths["Camera"], camera_paths["CameraC"]) == 220
    compile_sources_alone(camera_paths["CameraC"], tmp_path)


EIGHT_POINTS = [[0.1, -0.1, 0.0], [0.2, 0.2, 0.0], [-0.3, 0.3, 0.0], [-0.4, -0.4, 0.0], [0.35, -0.05, 0.0],
                [0.0, 0.45, 0.0], [-0.15, -0.3, 0.0], [0.25, -0.35, 0.0]]
FORWARD = [[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]  # R_b^c of a camera looking along b1 (c3 = b1)
CAMERAS = {
    "defaults": {},
    "two_points_noise": {"n_points": 2, "desired_image": [[0.1, -0.1], [0.2, 0.2]] + [[0.0, 0.0]] * 6,
                         "pixel_noise": 1.5, "seed": 7},
    "eight_points_pose": {"n_points": 8, "points": EIGHT_POINTS, "desired_mode": "pose",
                          "desired_p": [0.05, -0.02, -1.2], "desired_psi": 0.3, "pixel_noise": 0.5, "seed": 3,
                          "interaction_depth": 1.1},
    "offset_rotation_ratio": {"camera_offset": [0.05, -0.02, 0.03], "pixel_ratio": 1.2, "focal_length": 180.0,
                              "principal_point": [150.0, 110.0], "image_size": [300.0, 220.0],
                              "camera_rotation": [[math.cos(0.1), -math.sin(0.1), 0.0],
                                                  [math.sin(0.1), math.cos(0.1), 0.0], [0.0, 0.0, 1.0]]},
    "forward_camera": {"camera_rotation": FORWARD},
}


def _poses(rng, frames):
    """Poses above the target (all points seen), off to the side (some leave the image), tilted far (points
    behind the camera or rays that miss the virtual plane) and below the ground (everything behind)."""
    out = []
    for k in range(frames):
        kind = k % 10
        p = [rng.normal(0.0, 0.3 if kind < 6 else 1.5), rng.normal(0.0, 0.3 if kind < 6 else 1.5),
             -rng.uniform(0.5, 2.0) if kind != 9 else rng.uniform(0.1, 1.0)]
        tilt = 0.15 if kind < 8 else 1.7
        out.append(p + [rng.normal(0.0, tilt), rng.normal(0.0, tilt), rng.uniform(-math.pi, math.pi)])
    return out


def _frames(twins, poses):
    outputs = [[t.reals(CAMERA_OUTPUTS)] for t in twins]
    for t in twins:
        t.slave.exitInitializationMode()
    for k, pose in enumerate(poses):
        for t, out in zip(twins, outputs):
            t.set(dict(zip(POSE, pose)))
            t.slave.doStep(0.02 * k, 0.02)
            out.append(t.reals(CAMERA_OUTPUTS))
    return [np.array(out) for out in outputs]


@pytest.mark.parametrize("name", sorted(CAMERAS))
def test_every_camera_frames_bit_for_bit_as_the_python_model(camera_paths, tmp_path, name):
    """Projection, visibility, virtual plane, moments, held features, L and the pixel noise: identical bits."""
    twins = pair(camera_paths, tmp_path, name, CAMERAS[name])
    python, native = _frames(twins, _poses(np.random.default_rng(sorted(CAMERAS).index(name)), 300))
    assert python.tobytes() == native.tobytes()
    valid = python[:, CAMERA_OUTPUTS.index("features_valid")]
    assert 0.0 < valid.mean() < 1.0 or name == "forward_camera"  # frames with and without all points
    for t in twins:
        assert t.messages(3) == []
        t.close()


def test_the_pixel_noise_follows_the_seed(camera_paths, tmp_path):
    """Two seeds give other frames (the noise is drawn), the same seed the same (it is numpy's stream)."""
    poses = _poses(np.random.default_rng(11), 20)
    runs = []
    for seed in (1, 2):
        twins = pair(camera_paths, tmp_path, f"seed{seed}", {"pixel_noise": 2.0, "seed": seed})
        runs.append(_frames(twins, poses))
        for t in twins:
            t.close()
    assert runs[0][0].tobytes() == runs[0][1].tobytes() and runs[1][0].tobytes() == runs[1][1].tobytes()
    assert runs[0][1].tobytes() != runs[1][1].tobytes()


@pytest.mark.parametrize("values, begins", [
    ({f"desired_image[{k},{j}]": 0.1 * (-1) ** (j + 1) for k in (2, 3, 4) for j in (1, 2)},
     "degenerate moments: m_20 + m_02 = 0.0"),  # four times one point
    ({"desired_mode": "pose", "points[2,3]": 0.01}, "the desired pose must be above"),
    ({"desired_mode": "pose", "desired_p[3]": 0.5}, "the desired pose must be above"),
    ({"n_points": 9}, "parameter n_points = 9"),
    ({"focal_length": 0.0}, "parameter focal_length = 0: must be > 0"),
    ({"image_size[2]": float("nan")}, "parameter image_size[2] = nan"),
    ({"pixel_noise": -1.0}, "parameter pixel_noise = -1: must be >= 0"),
    ({"seed": -1}, "parameter seed = -1"),
    ({"desired_mode": "stereo"}, "parameter desired_mode = 'stereo'"),
])
def test_bad_camera_parameters_are_refused_with_the_python_message(camera_paths, values, begins):
    assert_refused_as_python(camera_paths, *CAMERA_PAIR, values, begins)


def test_camera_state_restores_the_held_features_and_the_noise_stream(camera_paths, tmp_path):
    poses = _poses(np.random.default_rng(5), 80)

    def step(twin, k):
        twin.set(dict(zip(POSE, poses[k])))
        twin.slave.doStep(0.02 * k, 0.02)
        return twin.reals(CAMERA_OUTPUTS)

    reference, unrestored = assert_state_restores(camera_paths["CameraC"], tmp_path,
                                                  {"pixel_noise": 1.0, "seed": 9}, step, 33, 80)
    assert reference.tobytes() != unrestored.tobytes()  # the stream went on from the state


# ---------------------------------------------------------------------------------------------- shipped scenario
def test_visual_servoing_with_the_native_camera_equals_the_python_run_bit_for_bit():
    """Section 4.5.2 over its first 3 s (the approach, features valid throughout): every recorded signal."""
    python, native = run_swapped(SCENARIO, {"Camera": "CameraC"}, 3.0)
    assert python.shape == native.shape and python.shape[0] > 100
    assert python.tobytes() == native.tobytes()
