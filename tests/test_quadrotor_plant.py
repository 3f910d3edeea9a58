"""Plant options of Section 2.1 / 3.4 (mixer, rotor torques, motor lag, drag, wind, ideal attitude) and the FMU."""
import math

import numpy as np
import pytest

from fmus.models.quadrotor_plant import QuadrotorPlantModel
from fmus.models.rigid_body import RigidBody, rotation_from_quaternion
from fmus.models.rotors import DELTA, Rotors, mixer_matrix
from tests.helpers import fmu_in_initialization, real_port

M, G = 1.6, 9.8
Z3 = np.zeros(3)


def plant(**options):
    body_args = {k: options.pop(k) for k in ("p0", "v0", "eta0", "omega0") if k in options}
    rotor_args = {k: options.pop(k) for k in ("time_constant", "speed_min", "speed_max") if k in options}
    return QuadrotorPlantModel(RigidBody(**body_args), Rotors(**rotor_args), **options)


def run(model, seconds, h=0.001, thrust=M * G, torque=Z3, rotor_cmd=np.zeros(4), eta_cmd=Z3, force=Z3, wind=Z3,
        wind_rate=Z3):
    for _ in range(int(round(seconds / h))):
        model.step(h, thrust, torque, rotor_cmd, eta_cmd, force, wind, wind_rate)
    return model


def test_mixer_is_2_7_and_inverts():
    mix = mixer_matrix(0.25, 0.016)
    f = np.array([3.0, 4.0, 5.0, 6.0])
    a = 0.25 / math.sqrt(2)
    assert np.allclose(mix @ f, [18.0, (4 + 5 - 3 - 6) * a, (3 + 5 - 4 - 6) * a, 0.016 * (5 + 6 - 3 - 4)])
    r = Rotors()
    speeds = r.speeds_for(17.0, (0.02, -0.01, 0.003))
    r.speeds = speeds
    thrust, torque = r.thrust_and_torque()
    assert thrust == pytest.approx(17.0, rel=1e-12)
    assert np.allclose(torque, [0.02, -0.01, 0.003], atol=1e-12)


def test_rotor_speed_input_equals_thrust_torque_input():
    inputs = dict(thrust=17.5, torque=np.array([0.002, -0.001, 0.0005]))
    direct = run(plant(), 1.0, **inputs)
    speeds = Rotors().speeds_for(inputs["thrust"], inputs["torque"])
    by_speed = run(plant(input_mode="rotor_speeds"), 1.0, rotor_cmd=speeds)
    assert np.allclose(by_speed.body.state, direct.body.state, atol=1e-10)


def test_rotor_inertia_torques_vanish_at_hover_and_couple_yaw_into_roll_pitch():
    hover = run(plant(rotor_torques=True, p0=(0, 0, -1.0)), 2.0)
    assert np.abs(hover.body.p - [0, 0, -1.0]).max() < 1e-12  # sum of delta_i Omega_i = 0: no tau_g, no tau_r
    # a yaw torque makes the CCW and CW rotor speeds differ: with a pitch rate, tau_g acts on roll
    spinning = plant(rotor_torques=True, omega0=(0.0, 0.5, 0.0))
    without = plant(rotor_torques=False, omega0=(0.0, 0.5, 0.0))
    yaw = np.array([0.0, 0.0, 0.02])
    run(spinning, 0.05, torque=yaw)
    run(without, 0.05, torque=yaw)
    momentum = spinning.rotors.gyroscopic_momentum()
    assert momentum == pytest.approx(2e-4 * float(DELTA @ spinning.rotors.speeds))
    assert momentum != 0.0
    assert abs(spinning.body.omega[0] - without.body.omega[0]) > 1e-4


def test_reaction_torque_from_rotor_acceleration():
    r = Rotors(time_constant=0.05)
    r.speeds = r.hold_speeds(M * G)
    target = r.speeds_for(M * G, (0.0, 0.0, 0.01))
    r.advance(target, 0.01)
    expected = 2e-4 * float(DELTA @ r.accelerations)
    assert r.reaction_torque()[2] == pytest.approx(expected)
    assert expected > 0  # the CCW rotors speed up


def test_motor_lag_is_exact_first_order():
    r = Rotors(time_constant=0.05)
    r.speeds = np.full(4, 600.0)
    for _ in range(37):
        r.advance(np.full(4, 700.0), 0.001)
    assert np.allclose(r.speeds, 700.0 - 100.0 * math.exp(-0.037 / 0.05), rtol=1e-12)


def test_rotor_speed_limit_caps_thrust():
    model = plant(speed_max=600.0, p0=(0, 0, -1.0), motor_model=True)
    run(model, 0.5, thrust=40.0)
    assert model.body.v[2] == pytest.approx((G - 4 * 8.5e-6 * 600.0 ** 2 / M) * 0.5, rel=1e-9)


def test_drag_pulls_toward_the_wind():
    model = plant(drag=0.3)
    run(model, 0.001, h=0.0001, wind=np.array([2.0, 0.0, 0.0]))
    assert model.body.v[0] / 0.001 == pytest.approx(0.3 * 2.0 / M, rel=1e-3)
    assert abs(model.body.v[2]) < 1e-12  # drag acts in b1, b2 only


def test_wind_rate_disturbance_turns_the_attitude():
    model = run(plant(), 1.0, wind_rate=np.array([0.0, 0.0, 0.1]))
    assert model.body.eta[2] == pytest.approx(0.1, abs=1e-12)
    assert np.allclose(model.omega, [0.0, 0.0, 0.1])  # a gyro sees the disturbed rate


def test_external_force_accelerates():
    model = run(plant(), 1.0, force=np.array([0.8, 0.0, 0.0]))
    assert model.body.p[0] == pytest.approx(0.5 * 0.8 / M, rel=1e-12)


def test_ideal_attitude_follows_command_exactly():
    theta = math.radians(10.0)
    model = plant(ideal_attitude=True)
    thrust = M * G / math.cos(theta)
    run(model, 1.0, thrust=thrust, eta_cmd=np.array([0.0, theta, 0.3]))
    assert np.allclose(model.body.eta, [0.0, theta, 0.3], atol=1e-12)
    r = rotation_from_quaternion(model.body.q)
    a = G * np.array([0, 0, 1.0]) - thrust / M * r[:, 2]
    assert np.allclose(model.body.v, a * 1.0, atol=1e-12)
    assert abs(model.body.v[2]) < 1e-12  # T = mg / cos(theta) holds the height


def test_bad_options():
    with pytest.raises(ValueError, match="input_mode"):
        plant(input_mode="volts")
    with pytest.raises(ValueError, match="motor_time_constant"):
        Rotors(time_constant=-1.0)


def test_plant_fmu_hovers_and_restores_state():
    from orchestrator.fmi.build import build_fmu, builtin_components

    model, inst = fmu_in_initialization(build_fmu(builtin_components()["QuadrotorPlant"]).path, "plant",
                                        {"p0[3]": -1.2, "rotor_inertia_torques": True})
    inst.exit_initialization_mode()
    thrust, p = real_port(model, ["T"]), real_port(model, [f"p[{i}]" for i in (1, 2, 3)])
    thrust.values[0] = M * G
    inst.write(thrust)
    for k in range(100):
        inst.do_step(k * 0.01, 0.01)
    assert np.abs(inst.read(p) - [0, 0, -1.2]).max() < 1e-12
    state = inst.get_state()
    thrust.values[0] = 0.0
    inst.write(thrust)
    inst.do_step(1.0, 0.1)
    assert inst.read(p)[2] > -1.2 + 0.04  # falling
    inst.set_state(state)
    assert np.abs(inst.read(p) - [0, 0, -1.2]).max() < 1e-12
    inst.close()
