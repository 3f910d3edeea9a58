"""Flights with the PX4 stand-in (tests/px4_conformance_peer.py, written from PX4's simulator code): SITL in
lockstep, booting on sensor time, at rate loops of 800, 400 and 250 Hz and below the sensor rate; a board in HITL
free-running over a pty pair (a serial link), stamped with its own uptime; arm, take off to 1 m, hover, land,
disarm. Each flight ends on the ground, still; the free-running one within 3 cm of the lockstep one."""
import os
import socket

import numpy as np
import pytest
import yaml

from tests.conftest import ROOT
from tests.px4_conformance_peer import FlightPlan, Px4Peer

SITL = ROOT / "scenarios" / "hil" / "px4_sitl_takeoff.yaml"
HITL = ROOT / "scenarios" / "hil" / "px4_hitl_takeoff.yaml"
PLAN = FlightPlan()

pytestmark = pytest.mark.slow


def scenario(path, *, sensor_rate=None, **bridge):
    spec = yaml.safe_load(path.read_text())
    if sensor_rate is not None:
        spec["base_step"] = 0.00025  # a grid for 800 and 400 Hz exchanges; the plant keeps its 1 ms step
        spec["components"]["plant"]["step"] = 0.001
        spec["components"]["bridge"]["step"] = 1.0 / sensor_rate
    spec["components"]["bridge"]["parameters"].update(bridge)
    spec["stop_time"] = 13.0
    return spec


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def fly_sitl(rate, sensor_rate=None, out=None, **bridge):
    import orchestrator

    port = free_port()
    peer = Px4Peer(tcp_port=port, rate=rate)
    peer.start()
    spec = scenario(SITL, sensor_rate=sensor_rate, connection=f"tcpin:127.0.0.1:{port}", **bridge)
    result = orchestrator.run(spec, out=out)
    peer.join(30.0)
    assert not peer.is_alive() and peer.error is None, peer.error
    return result, peer


def heights(result):
    return -np.asarray(result["plant.p[3]"])


def disarmed_at(result) -> float:
    """Simulated time from which the rotors hold the disarmed value to the end."""
    throttle = np.asarray(result["bridge.throttle[1]"])
    flying = np.nonzero(throttle != 0.0)[0]  # (the scenarios' idle_throttle: rotors stopped when disarmed)
    return result.time[flying[-1] + 1]


def assert_flew_and_landed(result, peer):
    assert result.outcome.status == "completed", result.outcome.reason
    assert list(peer.events) == ["booted", "armed", "land", "disarmed"]
    h = heights(result)
    assert h.max() == pytest.approx(PLAN.altitude, abs=0.03)  # took off to 1 m
    landed = disarmed_at(result)
    k = int(np.searchsorted(result.time, landed))
    assert abs(h[k]) < 0.02  # on the ground (the arming height) when disarmed
    # then down on the ground, never through it, and at rest half a second later (the plant's ground contact: the
    # motors are cut at the land detector's height, a centimetre or two up)
    v = np.asarray(result["plant.v[3]"])
    resting = np.asarray(result.time) >= landed + 0.5
    assert h[k:].min() >= 0.0 and np.all(h[resting] == 0.0) and np.all(v[resting] == 0.0)
    return landed


@pytest.mark.parametrize("rate", [800.0, 400.0, 250.0])
def test_sitl_boots_on_sensor_time_and_flies_in_lockstep_at_its_rate_loop(rate):
    result, peer = fly_sitl(rate, sensor_rate=None if rate == 250.0 else rate)
    assert_flew_and_landed(result, peer)
    # it answered nothing before 50 sensor messages and 0.1 s of sensor time: the bridge sent them meanwhile
    assert peer.events["booted"] == pytest.approx(max(0.1, 50 / rate), abs=1.5 / rate)
    hil = result.summary["hil"]["bridge"]
    assert hil["mode"] == "lockstep"
    assert hil["command_rate_hz"] == pytest.approx(rate, rel=1e-9)  # one answer per exchange, every one
    assert (hil["answers_missed"], hil["command_age_max_s"]) == (0, 0.0)
    # every answer applied, but for any that came later than boot_wait while PX4 booted (stale, dropped)
    assert hil["commands_applied"] + hil["answers_stale"] == peer.answers and hil["answers_stale"] < 10
    # the ground truth PX4 asked for (MAV_CMD_SET_MESSAGE_INTERVAL, 5000 us) came at 200 Hz
    assert peer.ground_truth / result.time[-1] == pytest.approx(200.0, rel=0.02)
    assert peer.gps and all(m.time_usec > 1767225600 * 10**6 for m in peer.gps)  # UTC, not 1970


def test_a_lockstep_flight_is_the_same_bits_every_time():
    first, _ = fly_sitl(250.0)
    second, _ = fly_sitl(250.0)
    for name in ("plant.p[1]", "plant.p[3]", "plant.eta[3]", "bridge.throttle[2]"):
        assert np.array_equal(np.asarray(first[name]), np.asarray(second[name]))


def test_a_rate_loop_slower_than_the_sensors_is_held_over_and_counted_not_fatal():
    """1 kHz HIL_SENSOR, PX4's default 400 Hz rate loop: 3 of 5 sensor messages get no answer (Gazebo waits its
    poll timeout and carries on); the bridge holds the last command over them."""
    import orchestrator

    port = free_port()
    peer = Px4Peer(tcp_port=port, rate=400.0)
    peer.start()
    spec = scenario(SITL, sensor_rate=1000.0, connection=f"tcpin:127.0.0.1:{port}", timeout=0.01, max_missed=50)
    spec["stop_time"] = 2.0
    result = orchestrator.run(spec)
    peer.join(30.0)
    assert result.outcome.status == "completed", result.outcome.reason
    hil = result.summary["hil"]["bridge"]
    exchanges = hil["commands_applied"] + hil["answers_missed"]
    assert hil["answers_missed"] >= 0.55 * exchanges  # 0.6 when every answer comes within 10 ms
    assert 250.0 < hil["command_rate_hz"] <= 400.0 * (1 + 1e-9)  # 400 when none came later than 10 ms
    assert hil["command_age_max_s"] >= 0.002 and hil["longest_hold"] >= 2
    assert heights(result)[-1] > 0.1  # armed at 0.6 s and climbing


def test_odometry_sent_as_mocap_is_not_fused_and_px4_refuses_to_arm():
    import orchestrator

    port = free_port()
    peer = Px4Peer(tcp_port=port, rate=250.0)
    peer.start()
    spec = scenario(SITL, connection=f"tcpin:127.0.0.1:{port}", odometry_estimator="mocap")
    spec["stop_time"] = 2.0
    result = orchestrator.run(spec)
    peer.join(30.0)
    assert result.outcome.status == "completed", result.outcome.reason
    assert "armed" not in peer.events and peer.mocap > 0
    assert peer.refusals and "no valid position estimate" in peer.refusals[0]
    assert np.abs(heights(result)).max() < 0.001


def test_a_board_free_running_over_a_serial_link_flies_within_3_cm_of_lockstep(tmp_path):
    import orchestrator

    lockstep, _ = fly_sitl(250.0)
    reference_landed = disarmed_at(lockstep)
    master, slave = os.openpty()
    peer = Px4Peer(serial_fd=master, hitl=True, rate=400.0)
    peer.start()
    try:
        spec = scenario(HITL, connection=f"serial:{os.ttyname(slave)}:921600")
        result = orchestrator.run(spec, realtime=1.0, out=tmp_path / "hitl")
    finally:
        os.close(slave)
        peer.join(30.0)
        os.close(master)
    assert peer.error is None, peer.error
    landed = assert_flew_and_landed(result, peer)
    h, reference = heights(result), heights(lockstep)
    assert h.max() == pytest.approx(reference.max(), abs=0.03)
    k, j = (int(np.searchsorted(r.time, t)) for r, t in ((result, landed), (lockstep, reference_landed)))
    assert h[k] == pytest.approx(reference[j], abs=0.03)
    hil = result.summary["hil"]["bridge"]
    assert hil["mode"] == "free_running" and hil["commands_applied"] > 1000
    assert hil["command_age_mean_s"] < 0.01 and hil["command_age_max_s"] <= 25 * 0.002 + 1e-9
    assert result.summary["realtime"]["factor"] == 1.0
