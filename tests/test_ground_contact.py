"""Ground contact of the quadrotor plant (issue 20, item 2): off, the plant is the thesis' (same bits on a flight
that passes where the ground would be); on, a vehicle rests, arms, takes off, lands, falls to the ground when its
thrust is cut and stays there, never below the ground, and friction stops it sliding."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from fmus.models.quadrotor_plant import QuadrotorPlantModel
from fmus.models.rigid_body import Ground, RigidBody
from fmus.models.rotors import Rotors
from tests.helpers import fmu_in_initialization, real_port

ROOT = Path(__file__).resolve().parent.parent
M, G = 1.6, 9.8  # Table 3.1, the plant's defaults
Z3 = [0.0, 0.0, 0.0]
HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
#: the flight through the ground recorded with the plant as it was before ground contact existed
THROUGH_THE_GROUND = ROOT / "tests" / "data" / "ground_contact" / "section_3_4_hover_through_the_ground.npz"


def through_the_ground(**plant_parameters) -> dict:
    """The Section 3.4 hover (full plant: rotor-inertia torques, motor lag) sent to p_d = [0, 0, 0.5] m, half a
    metre below z = 0, from p(0) = [-0.5, -0.5, -0.3] m: it crosses z = 0 at 1.54 s and ends 0.38 m below."""
    raw = yaml.safe_load(HOVER.read_text())
    raw.update(stop_time=4.0, divergence={"distance": 3, "tilt": 30})
    raw["components"]["ref"]["parameters"]["point"] = [0.0, 0.0, 0.5]
    raw["components"]["plant"]["parameters"].update(p0=[-0.5, -0.5, -0.3], **plant_parameters)
    return raw


def record_through_the_ground() -> None:
    import orchestrator
    from tests.test_regression import libm_fingerprint

    result = orchestrator.run(through_the_ground())
    THROUGH_THE_GROUND.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(THROUGH_THE_GROUND, rows=result.rows, labels=np.array(result.labels),
                        status=np.array(result.outcome.status), libm=np.array(libm_fingerprint()))
    print(f"{THROUGH_THE_GROUND.relative_to(ROOT)}: {result.outcome.status}, {result.rows.shape}")




# ------------------------------------------------------------------ off: the thesis' plant, bit for bit
@pytest.mark.parametrize("plant_parameters", [
    {},  # as the thesis scenarios have it: no ground parameter given
    {"ground_contact": False},
    {"ground_contact": False, "ground_z": -0.2, "ground_friction": 2.0},  # the ground's parameters, unused
    {"ground_contact": True, "ground_z": 1.0},  # a ground the flight never reaches (it ends 0.38 m below z = 0)
], ids=["default", "off", "off-with-ground-parameters", "on-never-touched"])
def test_a_ground_that_is_off_or_never_touched_changes_no_bit(plant_parameters):
    """The flight recorded before ground contact existed passes 0.38 m below z = 0; with the ground off it is the
    same flight, bit for bit (where this libm is the recording machine's, else to test_regression's tolerance)."""
    import orchestrator
    from tests.test_regression import deviations, libm_fingerprint, rows_digest

    stored = np.load(THROUGH_THE_GROUND)
    labels = list(stored["labels"])
    assert stored["rows"][:, 1 + labels.index("plant.p[3]")].max() > 0.38  # the pin does go where the ground is
    result = orchestrator.run(through_the_ground(**plant_parameters))
    assert result.outcome.status == str(stored["status"]) and result.labels == labels
    if libm_fingerprint() == str(stored["libm"]):
        assert rows_digest(result.rows) == rows_digest(stored["rows"])
    else:
        assert np.nanmax(deviations(stored["labels"], stored["rows"], result.rows)) <= 1.0


# ------------------------------------------------------------------ on: the model
def plant_on_the_ground(p0=(0.0, 0.0, 0.0), v0=Z3, ground_z=0.0, friction=0.5, max_substep=1e-3, **options):
    body = RigidBody(M, (0.03, 0.03, 0.05), G, max_substep, p0, v0, ground=Ground(ground_z, friction))
    return QuadrotorPlantModel(body, Rotors(), **options)


def fly(model, seconds, thrust, h=0.001, force=Z3, torque=Z3):
    """Step with the inputs held; the (t, p, v, landed) after every step."""
    rows = []
    for _ in range(int(round(seconds / h))):
        model.step(h, thrust, torque, None, Z3, force, None, Z3)
        rows.append((model.body.p, model.body.v, model.body.landed))
    return rows


def test_a_vehicle_set_down_rests_and_arms_at_idle_thrust_without_moving():
    model = plant_on_the_ground(p0=(0.3, -0.2, 0.0))
    assert model.body.landed
    for thrust in (0.0, 0.4 * M * G, M * G):  # at rest; armed at idle; thrust equal to the weight: still no lift
        for p, v, landed in fly(model, 1.0, thrust):
            assert list(p) == [0.3, -0.2, 0.0] and list(v) == [0.0, 0.0, 0.0] and landed


def test_it_takes_off_when_the_thrust_exceeds_the_weight():
    model = plant_on_the_ground()
    rows = fly(model, 1.0, 1.25 * M * G)
    # (2.2b) off the ground from the first step: z(t) = -(T/m - g) t^2 / 2 (RK4 is exact on it)
    a = 1.25 * G - G
    for k, (p, v, landed) in enumerate(rows, start=1):
        t = k * 0.001
        assert not landed and p[2] == pytest.approx(-0.5 * a * t * t, rel=1e-9) and v[2] == pytest.approx(-a * t)


def test_thrust_cut_in_flight_falls_to_the_ground_and_stays_there():
    model = plant_on_the_ground(p0=(0.0, 0.0, -2.0))
    assert not model.body.contact
    assert all(not landed and list(p) == [0.0, 0.0, -2.0] for p, _, landed in fly(model, 0.5, M * G))  # hovers
    rows = fly(model, 2.0, 0.0)  # cut
    z = np.array([p[2] for p, _, _ in rows])
    t = 0.001 * np.arange(1, len(rows) + 1)
    falling = -2.0 + 0.5 * G * t * t < 0.0  # free fall from rest until it reaches z = 0 at t = sqrt(4 / g)
    np.testing.assert_allclose(z[falling], -2.0 + 0.5 * G * t[falling] ** 2, rtol=1e-9)
    touch = int(np.argmin(falling))
    assert t[touch] == pytest.approx(math.sqrt(4.0 / G), abs=0.001)
    for p, v, landed in rows[touch:]:  # on the ground from the step it reached it, still: no bounce
        assert list(p) == [0.0, 0.0, 0.0] and list(v) == [0.0, 0.0, 0.0] and landed


@pytest.mark.parametrize("h, max_substep", [(0.001, 0.001), (0.001, 0.0004), (0.01, 0.01), (0.02, 0.001)])
@pytest.mark.parametrize("ground_z", [0.0, -0.75])  # the floor, and a table 0.75 m high
def test_never_below_the_ground_whatever_the_step(h, max_substep, ground_z):
    """A tilted, spinning vehicle thrown at the ground at 12 m/s (a cut from 5 m up with speed): at the end of
    every step it is at or above the ground, and from the touch-down on, on it, level at its heading."""
    body = RigidBody(M, (0.03, 0.03, 0.05), G, max_substep, (0.0, 0.0, ground_z - 5.0), (3.0, -1.0, 4.0),
                     (0.3, -0.2, 1.0), (2.0, 1.0, -0.5), Ground(ground_z, 0.5))
    model = QuadrotorPlantModel(body, Rotors())
    touched = False
    for _ in range(int(round(2.0 / h))):
        model.step(h, 0.0, Z3, None, Z3, Z3, None, Z3)
        p, v, (phi, theta, psi) = body.p, body.v, body.euler()
        assert p[2] <= ground_z
        touched = touched or p[2] == ground_z
        if touched:
            assert p[2] == ground_z and v[2] == 0.0 and phi == 0.0 and abs(theta) == 0.0
            assert list(body.omega) == [0.0, 0.0, 0.0] and abs(psi) > 0.5  # its heading kept (spun from 1 rad)
    assert touched and body.landed  # and friction has stopped it


@pytest.mark.parametrize("thrust", [0.0, 0.5 * M * G])
def test_friction_stops_a_sliding_vehicle(thrust):
    """Coulomb friction: a slide at 2.5 m/s decelerates at mu N / m (N = m g - T) along its direction and stops at
    v^2 / (2 mu N / m) after v / (mu N / m), to within one step; it does not slide back."""
    mu, speed = 0.4, 2.5
    v0 = (speed * 0.6, -speed * 0.8, 0.0)
    model = plant_on_the_ground(v0=v0, friction=mu)
    assert model.body.contact and not model.body.landed  # touching, but moving
    decel = mu * (M * G - thrust) / M
    rows = fly(model, 2.0 * speed / decel, thrust)
    stop = int(np.argmax([landed for _, _, landed in rows]))
    assert (stop + 1) * 0.001 == pytest.approx(speed / decel, abs=0.0011)
    p_end = rows[-1][0]
    assert math.hypot(p_end[0], p_end[1]) == pytest.approx(speed ** 2 / (2 * decel), abs=speed * 0.001)
    assert p_end[0] / p_end[1] == pytest.approx(0.6 / -0.8)  # straight along the initial direction
    for k, (p, v, landed) in enumerate(rows[:stop], start=1):
        assert math.hypot(v[0], v[1]) == pytest.approx(speed - decel * k * 0.001, abs=1e-9) and p[2] == 0.0
    assert all(landed and list(p) == list(p_end) for p, _, landed in rows[stop:])


def test_static_friction_holds_below_mu_n_and_a_larger_push_slides():
    mu = 0.5
    held = plant_on_the_ground(friction=mu)
    assert all(landed and list(p) == [0.0, 0.0, 0.0]
               for p, _, landed in fly(held, 0.5, 0.0, force=(0.99 * mu * M * G, 0.0, 0.0)))
    pushed = plant_on_the_ground(friction=mu)
    rows = fly(pushed, 0.5, 0.0, force=(1.5 * mu * M * G, 0.0, 0.0))
    # accelerates at (F - mu N) / m = 0.5 mu g
    assert rows[-1][1][0] == pytest.approx(0.5 * mu * G * 0.5, rel=1e-9) and not rows[-1][2]


def test_on_the_ground_the_gyro_reads_still_and_the_ideal_attitude_mode_refuses_a_ground():
    model = plant_on_the_ground()
    model.step(0.001, 0.0, Z3, None, Z3, Z3, None, [0.3, -0.1, 0.2])  # the Section 3.4 rate disturbance
    _, _, eta, omega, eta_dot = model.outputs()
    assert list(omega) == [0.0, 0.0, 0.0] and list(eta_dot) == [0.0, 0.0, 0.0] and list(eta[:2]) == [0.0, 0.0]
    with pytest.raises(ValueError, match="ground_contact needs ideal_attitude = false"):
        plant_on_the_ground(ideal_attitude=True)


def test_starting_below_or_tilted_on_the_ground_is_refused():
    with pytest.raises(ValueError, match=r"p0\[3\] = 0.1 is below the ground \(ground_z = 0.0"):
        RigidBody(p0=(0.0, 0.0, 0.1), ground=Ground())
    with pytest.raises(ValueError, match="starts level and still"):
        RigidBody(eta0=(0.1, 0.0, 0.0), ground=Ground())
    with pytest.raises(ValueError, match="ground_friction"):
        Ground(friction=-0.1)
    # on the ground at a heading, and above it at any attitude, are fine
    assert RigidBody(eta0=(0.0, 0.0, 1.0), ground=Ground()).landed
    assert not RigidBody(p0=(0.0, 0.0, -0.1), eta0=(0.4, 0.2, 0.0), ground=Ground()).contact


def test_a_vehicle_set_down_starts_with_its_rotors_stopped():
    on = plant_on_the_ground(input_mode="rotor_speeds", motor_model=True)
    assert list(on.rotors.speeds) == [0.0] * 4
    airborne = plant_on_the_ground(p0=(0.0, 0.0, -1.0), input_mode="rotor_speeds", motor_model=True)
    assert list(airborne.rotors.speeds) == pytest.approx([math.sqrt(M * G / (4 * 8.5e-6))] * 4)


# ------------------------------------------------------------------ on: through the FMU
FLIGHT = """
name: arm-take-off-cut
stop_time: 5.0
base_step: 0.001
components:
  plant:
    fmu: QuadrotorPlant
    parameters: {input_mode: rotor_speeds, rotor_inertia_torques: true, motor_time_constant: 0.03,
                 ground_contact: true, p0: [0.5, 0.5, 0.0]}
events:
  - {at: 0.5, description: armed at idle, set: {plant.rotor_speed_cmd: [400.0, 400.0, 400.0, 400.0]}}
  - {at: 1.5, description: take-off, set: {plant.rotor_speed_cmd: [720.0, 720.0, 720.0, 720.0]}}
  - {at: 3.0, description: motors cut, set: {plant.rotor_speed_cmd: [0.0, 0.0, 0.0, 0.0]}}
record:
  interval: 0.001
  variables: [plant.p, plant.v, plant.landed, plant.rotor_speed]
"""


def test_the_fmu_rests_arms_takes_off_falls_when_cut_and_reports_landed(write_scenario):
    """The full plant (rotor speeds through the 30 ms motor lag): set down, armed at 400 rad/s (0.35 of the
    weight), 720 rad/s (1.12 of it) from 1.5 s, cut at 3 s: the FMU's ``landed`` output says where it is."""
    import orchestrator

    result = orchestrator.run(write_scenario(FLIGHT))
    assert result.outcome.status == "completed"
    t, z, landed = result.time, result["plant.p[3]"], result["plant.landed"]
    v = np.column_stack([result[f"plant.v[{i}]"] for i in (1, 2, 3)])
    assert (z <= 0.0).all() and set(np.unique(landed)) == {0.0, 1.0}
    resting = t <= 1.5
    assert (landed[resting] == 1.0).all() and (z[resting] == 0.0).all() and not v[resting].any()
    assert result["plant.rotor_speed[1]"][t == 1.5][0] == pytest.approx(400.0)  # armed: spinning, still down
    flying = (t > 1.5) & (z < 0.0)
    off, down = t[flying][0], t[flying][-1] + 0.001
    # it lifts off when the lagging rotors pass the hover speed, 0.03 ln(320 / (720 - 679.1)) s after 1.5 s
    hover = math.sqrt(M * G / (4 * 8.5e-6))
    assert off == pytest.approx(1.5 + 0.03 * math.log(320.0 / (720.0 - hover)), abs=0.002)
    assert (landed[flying] == 0.0).all()
    # ballistic after the cut: up at 1.71 m/s + the lagging rotors' impulse (about 0.17 m/s) from 1.21 m, down
    # from about 1.39 m: on the ground about 0.72 s after the cut
    assert 3.65 < down < 3.80 and z[t < 3.0].min() < -1.2
    after = t >= down
    assert (landed[after] == 1.0).all() and (z[after] == 0.0).all() and not v[after].any()
    assert (result["plant.p[1]"] == 0.5).all()  # it went straight up and down


def test_a_closed_loop_flight_into_the_ground_lands_and_stays():
    """The Section 3.4 controller sent to 0.5 m below the ground: it touches down at 1.55 s, slides out its 0.18
    m/s under friction and rests landed, thrust below its weight; never below the ground."""
    import orchestrator

    raw = through_the_ground(ground_contact=True)
    raw["record"]["variables"].append("plant.landed")
    result = orchestrator.run(raw)
    assert result.outcome.status == "completed"
    t, z, landed = result.time, result["plant.p[3]"], result["plant.landed"]
    assert (z <= 0.0).all()
    down = t[z == 0.0][0]
    assert 1.5 < down < 1.6 and (z[t >= down] == 0.0).all()
    assert landed[-1] == 1.0 and result["outer.T"][-1] < M * G
    rest = t[landed == 1.0][0]
    assert (landed[t >= rest] == 1.0).all() and rest < 3.5
    for i in (1, 2, 3):
        assert (result[f"plant.v[{i}]"][t >= rest] == 0.0).all()


def test_the_fmu_keeps_its_contact_in_a_saved_state():
    from orchestrator.fmi.build import build_fmu, builtin_components

    model, inst = fmu_in_initialization(build_fmu(builtin_components()["QuadrotorPlant"]).path, "plant",
                                        {"ground_contact": True, "ground_z": -0.3})
    with pytest.raises(Exception):  # p0 = 0 is 0.3 m below that ground
        inst.exit_initialization_mode()
    assert any("p0[3] = 0.0 is below the ground (ground_z = -0.3" in line for line in inst.log)
    inst.close()
    model, inst = fmu_in_initialization(build_fmu(builtin_components()["QuadrotorPlant"]).path, "plant",
                                        {"ground_contact": True, "ground_z": -0.3, "p0[3]": -0.3})
    inst.exit_initialization_mode()
    from orchestrator.fmi.fmu import TypedPort

    port = TypedPort([model.variables["landed"].vr], "Boolean")
    thrust, p = real_port(model, ["T"]), real_port(model, ["p[3]"])

    def landed() -> bool:
        return bool(inst.read_typed(port)[0])

    assert landed()
    state = inst.get_state()
    thrust.values[0] = 2.0 * M * G
    inst.write(thrust)
    inst.do_step(0.0, 0.1)
    assert not landed() and inst.read(p)[0] < -0.3
    inst.set_state(state)  # back on the ground, in contact: full thrust ...
    assert landed() and inst.read(p)[0] == -0.3
    thrust.values[0] = 0.5 * M * G  # ... or a thrust below the weight keeps it there
    inst.write(thrust)
    inst.do_step(0.0, 0.1)
    assert landed() and inst.read(p)[0] == -0.3
    inst.close()


if __name__ == "__main__":
    if sys.argv[1:] == ["--record"]:
        sys.path.insert(0, str(ROOT))
        record_through_the_ground()
    else:
        sys.exit("usage: python tests/test_ground_contact.py --record")
