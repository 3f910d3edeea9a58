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


def _step_both(twins, inputs, outputs, samples, step, changes=None):
    """The outputs after initialization at samples[0], then after a step to each later sample (the inputs set
    before it; changes[k], if any, too): one array per FMU."""
    for t in twins:
        t.set(dict(zip(inputs, samples[0])))
    recorded = [[t.reals(outputs)] for t in twins]
    for t in twins:
        t.slave.exitInitializationMode()
    for k, sample in enumerate(samples[1:]):
        for t, out in zip(twins, recorded):
            t.set({**(changes or {}).get(k, {}), **dict(zip(inputs, sample))})
            t.slave.doStep(step * k, step)
            out.append(t.reals(outputs))
    return [np.array(out) for out in recorded]


def _frames(twins, poses):
    return _step_both(twins, POSE, CAMERA_OUTPUTS, poses, 0.02)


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


# ---------------------------------------------------------------------------------------------- IbvsControllerC
IBVS_SOURCE = ROOT / "fmus" / "native" / "ibvs_controller"
IBVS_PAIR = ("IbvsController", "IbvsControllerC")
IBVS_INPUTS = ([f"q[{i}]" for i in (1, 2, 3)] + ["features_valid", "alpha"] + [f"v[{i}]" for i in (1, 2, 3)]
               + [f"eta[{i}]" for i in (1, 2, 3)] + ["psi_dot"])
IBVS_OUTPUTS = (["T", "phi_d", "theta_d", "psi_d_out"] + [f"u[{i}]" for i in (1, 2, 3)] + ["mode"]
                + [f"z[{i}]" for i in range(1, 7)])
IBVS_STEP = 0.01


@pytest.fixture(scope="module")
def ibvs_paths(fmu_cache):
    return {name: builtin_fmu_path(name) for name in IBVS_PAIR}


def _with_variable_steps(path, folder):
    """A copy of the FMU whose model description says canHandleVariableCommunicationStepSize="true" (after
    checking it says "false"), for compare_descriptions, which wants that of every twin."""
    import zipfile

    folder.mkdir(parents=True, exist_ok=True)
    copy = folder / path.name
    with zipfile.ZipFile(path) as source, zipfile.ZipFile(copy, "w") as target:
        for item in source.infolist():
            data = source.read(item)
            if item.filename == "modelDescription.xml":
                flag = b'canHandleVariableCommunicationStepSize="false"'
                assert data.count(flag) == 1, path
                data = data.replace(flag, b'canHandleVariableCommunicationStepSize="true"')
            target.writestr(item, data)
    return copy


def test_ibvs_twin_is_a_builtin_with_the_variables_of_the_python_controller(ibvs_paths, tmp_path):
    """The same variables and structure; both keep their history on the grid of the first step (neither takes
    variable communication steps)."""
    assert builtin_components()["IbvsControllerC"] == IBVS_SOURCE
    assert build_fmu(IBVS_SOURCE).path == ibvs_paths["IbvsControllerC"]
    python, native = (_with_variable_steps(ibvs_paths[name], tmp_path / name) for name in IBVS_PAIR)
    assert compare_descriptions(python, native) == 72
    compile_sources_alone(ibvs_paths["IbvsControllerC"], tmp_path / "sources")


def _ibvs_inputs(rng, steps):
    """Features near and far from q* (u past g: the mapping's clipping), lost for stretches, yaw rates that
    repeat (the step's exponential cached) and change, a yaw that winds past pi."""
    out, psi = [], 0.2
    for k in range(steps):
        scale = 1.5 if k % 97 < 8 else 0.1
        valid = 0.0 if 150 <= k % 200 < 170 else 1.0
        psi_dot = 0.0 if k % 40 < 15 else float(rng.choice([0.3, -0.7, rng.normal(0.0, 1.0)]))
        psi += psi_dot * IBVS_STEP + 0.05
        out.append([-0.1 + rng.normal(0.0, scale), rng.normal(0.0, scale), 1.0 + rng.normal(0.0, scale), valid,
                    rng.uniform(-3.0, 3.0), *rng.normal(0.0, 0.3, 3), *rng.normal(0.0, 0.1, 2), psi, psi_dot])
    return out


def _controls(twins, inputs, changes=None):
    return _step_both(twins, IBVS_INPUTS, IBVS_OUTPUTS, inputs, IBVS_STEP, changes)


CONTROLLERS = {
    "defaults": {},
    "predictor_off": {"predictor_enabled": False},
    "velocity_delayed": {"velocity_delayed": True, "delay": 0.05},
    "no_delay": {"delay": 0.0},
    "other_gains": {"K": np.hstack([3.0 * np.eye(3), -1.5 * np.eye(3)]), "lambda_estimate": 0.95, "delay": 0.13,
                    "q_star": [0.05, -0.02, 1.1], "alpha_star": -0.3, "mass": 1.2, "g": 9.81},
}


@pytest.mark.parametrize("name", sorted(CONTROLLERS))
def test_every_controller_variant_controls_bit_for_bit_as_the_python_model(ibvs_paths, tmp_path, name):
    twins = pair(ibvs_paths, tmp_path, name, CONTROLLERS[name])
    python, native = _controls(twins, _ibvs_inputs(np.random.default_rng(sorted(CONTROLLERS).index(name)), 300))
    assert python.tobytes() == native.tobytes()
    mode = python[:, IBVS_OUTPUTS.index("mode")]
    assert 0.0 < mode.mean() < 0.5  # servoing, features lost and found again
    for t in twins:
        assert t.messages(3) == []
        t.close()


def test_switching_the_predictor_in_flight_is_the_python_switch(ibvs_paths, tmp_path):
    twins = pair(ibvs_paths, tmp_path, "switch", {})
    changes = {60: {"predictor_enabled": False}, 130: {"predictor_enabled": True}}
    python, native = _controls(twins, _ibvs_inputs(np.random.default_rng(21), 200), changes)
    assert python.tobytes() == native.tobytes()
    for t in twins:
        assert t.messages(3) == []
        t.close()


@pytest.mark.parametrize("values, begins", [
    ({"Ke_tilde[2,3]": float("inf")}, "Ke_tilde must be finite: Ke_tilde[2,3] = inf"),
    ({"delay": float("inf")}, "the predictor step must be positive, got inf"),
    ({"delay": -0.1}, "parameter delay = -0.1: must be >= 0"),
    ({"lambda_estimate": 0.0}, "parameter lambda_estimate = 0: must be > 0"),
    ({"mass": float("nan")}, "parameter mass = nan: must be a number"),
])
def test_bad_controller_parameters_are_refused_with_the_python_message(ibvs_paths, values, begins):
    assert_refused_as_python(ibvs_paths, *IBVS_PAIR, values, begins)


@pytest.mark.parametrize("delay, steps", [(0.015, [0.01]), (0.2, [0.01, 0.01, 0.02]), (0.2, [-0.01])])
def test_steps_off_the_grid_are_refused_with_the_python_message(ibvs_paths, tmp_path, delay, steps):
    """A delay that is no multiple of the host's first step, and a later step of another size."""
    from fmpy.fmi1 import FMICallException

    twins = pair(ibvs_paths, tmp_path, f"grid_{delay}_{len(steps)}_{steps[0]}", {"delay": delay})
    for t in twins:
        t.slave.exitInitializationMode()
        for k, h in enumerate(steps):
            if k < len(steps) - 1:
                t.slave.doStep(0.01 * k, h)
            else:
                with pytest.raises(FMICallException):
                    t.slave.doStep(0.01 * k, h)
    python, native = (t.messages(3) for t in twins)
    assert len(python) == 1 and native == python, (python, native)
    for t in twins:
        t.close()


def test_a_fixed_parameter_in_step_mode_is_refused_as_in_python(ibvs_paths, tmp_path):
    from fmpy.fmi1 import FMICallException

    twins = pair(ibvs_paths, tmp_path, "fixed", {})
    for t in twins:
        t.slave.exitInitializationMode()
        t.slave.doStep(0.0, IBVS_STEP)
        with pytest.raises(FMICallException):
            t.set({"delay": 0.1})
    python, native = (t.messages(3) for t in twins)
    assert len(python) == 1 and native == python, (python, native)
    for t in twins:
        t.close()


def test_a_delay_beyond_the_twins_history_is_refused_at_the_first_step(ibvs_paths, tmp_path):
    """The one limit of the twin (its FMU state is plain values): 1000 steps of delay; the Python FMU has none."""
    from fmpy.fmi1 import FMICallException

    python, native = pair(ibvs_paths, tmp_path, "long_delay", {"delay": 10.01})
    for t in (python, native):
        t.slave.exitInitializationMode()
    python.slave.doStep(0.0, IBVS_STEP)
    with pytest.raises(FMICallException):
        native.slave.doStep(0.0, IBVS_STEP)
    assert python.messages(3) == []
    assert native.messages(3) == ["delay = 10.01 s is 1001 steps of 0.01 s: this native twin keeps at most 1000 steps "
                                  "of history; the step is the host's (first do_step) (do_step at t=0)"]
    for t in (python, native):
        t.close()


def test_controller_state_restores_the_predictor_and_its_histories(ibvs_paths, tmp_path):
    inputs = _ibvs_inputs(np.random.default_rng(8), 120)

    def step(twin, k):
        twin.set(dict(zip(IBVS_INPUTS, inputs[k])))
        twin.slave.doStep(IBVS_STEP * k, IBVS_STEP)
        return twin.reals(IBVS_OUTPUTS)

    reference, unrestored = assert_state_restores(ibvs_paths["IbvsControllerC"], tmp_path, {"delay": 0.05}, step,
                                                  40, 120)
    assert reference.tobytes() != unrestored.tobytes()


# ---------------------------------------------------------------------------------------------- the scenario
def test_visual_servoing_with_both_twins_equals_the_python_run_bit_for_bit():
    """Section 4.5.2 over its first 2 s (the approach, features valid throughout), Camera and IbvsController both
    native: every recorded signal (the whole run and each twin alone: the slow test below)."""
    python, native = run_swapped(SCENARIO, {"Camera": "CameraC", "IbvsController": "IbvsControllerC"}, 2.0)
    assert python.shape == native.shape and python.shape[0] > 100
    assert python.tobytes() == native.tobytes()


@pytest.mark.slow
@pytest.mark.parametrize("swap", [pytest.param({"Camera": "CameraC"}, marks=pytest.mark.exhaustive),
                                  pytest.param({"IbvsController": "IbvsControllerC"}, marks=pytest.mark.exhaustive),
                                  {"Camera": "CameraC", "IbvsController": "IbvsControllerC"}],
                         ids=["camera", "ibvs", "both"])  # (each alone only locates a difference "both" shows)
def test_the_whole_visual_servoing_run_with_the_twins_equals_the_python_run_bit_for_bit(swap):
    """All 30 s (the features stay valid throughout: the lost-feature mode is the scripted tests' above)."""
    python, native = run_swapped(SCENARIO, swap, 30.0)
    assert python.shape == native.shape == (1501, python.shape[1])
    assert python.tobytes() == native.tobytes()
