"""The MavlinkBridge against PX4's conventions (issue 20), message by message over loopback: the policy for missed
and stale answers in both modes, bad controls, the ODOMETRY estimator type EKF2 fuses, HIL_GPS time and course,
the ground truth PX4 asks for, the bandwidth of a serial link, the port bound at initialization, the peer
autopilot retrying and naming the side that is missing."""
import math
import socket
import subprocess
import sys
import time

import pytest

from tests.conftest import ROOT
from tests.helpers import fmu_in_initialization, real_port, wait_until
from tests.test_mavlink_bridge import INPUTS, Peer, bridge_fmu, free_port, run_steps, started_bridge  # noqa: F401

from fmus.models.mavlink_link import MavlinkLink

SCENARIO = ROOT / "scenarios" / "hil" / "mavlink_hover.yaml"
REST = [0.0, 0.0, -1.0] + [0.0] * 9
UTC_2026_US = 1767225600 * 10**6


def errors_of(failed) -> list:
    return [line for line in str(failed.value).splitlines() if line.startswith("[error]")]


# ---------------------------------------------------------------------------------------------- bad controls
@pytest.mark.parametrize("controls, field", [([0.5, math.nan, 0.5, 0.5], "controls[1] = nan is not finite"),
                                             ([0.5, 0.5, math.inf, 0.5], "controls[2] = inf is not finite"),
                                             ([1.5, 0.5, 0.5, 0.5], "controls[0] = 1.5 is outside [0, 1]")])
def test_a_bad_control_fails_the_step_naming_the_message_and_the_field(bridge_fmu, controls, field):
    from orchestrator.fmi.fmu import FmuCallError

    with pytest.raises(FmuCallError) as failed:
        run_steps(bridge_fmu, {}, [REST] * 3, reply=lambda m: [(controls, 128, m.time_usec)])
    (error,) = errors_of(failed)
    assert "HIL_ACTUATOR_CONTROLS (time_usec = 1000) answering the HIL_SENSOR of t = 0.001 s: " + field in error
    assert "(do_step at t=0)" in error


def test_clamped_controls_are_counted_and_warned_about_once(bridge_fmu):
    peer, outputs = run_steps(bridge_fmu, {"bad_commands": "clamp"}, [REST] * 4,
                              reply=lambda m: [([math.nan, -0.5, 2.0, 0.25], 128, m.time_usec)])
    assert [outputs[-1][f"rotor_speed_cmd[{i}]"] for i in (1, 2, 3, 4)] == pytest.approx([0.0, 0.0, 1000.0, 500.0])
    assert [o["commands_clamped"] for o in outputs] == [1.0, 2.0, 3.0]


def test_a_bad_control_ends_a_run_failed_with_its_rows_kept(tmp_path):
    import orchestrator

    port = free_port()
    peer = Peer(f"udpin:127.0.0.1:{port}",
                reply=lambda m: [([0.46] * 4 if m.time_usec < 50_000 else [0.46, math.nan, 0.46, 0.46], 128,
                                  m.time_usec)])
    peer.start()
    result = orchestrator.run(str(SCENARIO), set={"bridge.connection": f"udpout:127.0.0.1:{port}"},
                              out=tmp_path / "run")
    assert result.outcome.status == "failed" and result.outcome.component == "bridge"
    assert result.outcome.time == pytest.approx(0.049)
    assert "answering the HIL_SENSOR of t = 0.05 s: controls[1] = nan is not finite" in result.outcome.reason
    assert len((tmp_path / "run" / "timeseries.csv").read_text().splitlines()) == 1 + 5  # t = 0 .. 0.04 s


# ---------------------------------------------------------------------------------------------- missed, stale
def test_lockstep_holds_the_last_command_over_missed_answers_up_to_max_missed(bridge_fmu):
    from orchestrator.fmi.fmu import FmuCallError

    def reply(msg):  # answers the first two, then only every third sensor message, then never again
        k = msg.time_usec // 1000
        return [([0.25 * (k % 4)] * 4, 128, msg.time_usec)] if k <= 2 or k in (5, 8) else []

    values = {"timeout": 0.05, "max_missed": 3}
    with pytest.raises(FmuCallError) as failed:
        run_steps(bridge_fmu, values, [REST] * 13, reply=reply)
    (error,) = errors_of(failed)
    # exchanges 3, 4 (held), 5 (answered), 6, 7, 8, 9, 10, 11: the third miss in a row after 8 is 11
    assert "(do_step at t=0.01)" in error
    assert "no HIL_ACTUATOR_CONTROLS from the autopilot" in error and "t = 0.011 s" in error
    assert "3 consecutive HIL_SENSOR messages without a new answer (max_missed = 3; the last command was held)" in \
        error and "stale" not in error
    peer, outputs = run_steps(bridge_fmu, values, [REST] * 10, reply=reply)
    speeds = [o["rotor_speed_cmd[1]"] for o in outputs]
    expected_u = [0.25, 0.5, 0.5, 0.5, 0.25, 0.25, 0.25, 0.0, 0.0]  # held between answers (k % 4 / 4)
    assert speeds == pytest.approx([1000.0 * math.sqrt(u) for u in expected_u])
    assert [o["answers_missed"] for o in outputs] == [0, 0, 1, 2, 2, 3, 4, 4, 5]
    assert outputs[-1]["command_age"] == pytest.approx(0.001) and outputs[-1]["command_age_max"] == \
        pytest.approx(0.002)
    assert outputs[-1]["commands_applied"] == 4 and outputs[-1]["longest_hold"] == 2


def test_stale_answers_are_named_as_such_in_the_failure(bridge_fmu):
    from orchestrator.fmi.fmu import FmuCallError

    def reply(msg):  # from the third on, every answer is stamped a step older than the sensor it answers
        return [([0.5] * 4, 128, msg.time_usec - (1000 if msg.time_usec > 2000 else 0))]

    with pytest.raises(FmuCallError) as failed:
        run_steps(bridge_fmu, {"timeout": 0.05, "max_missed": 2}, [REST] * 6, reply=reply)
    (error,) = errors_of(failed)
    assert "2 consecutive HIL_SENSOR messages without a new answer" in error
    assert "answers did come but were stale (the newest stamped time_usec = 3000, older than the HIL_SENSOR of " \
           "time_usec = 4000)" in error


def test_an_autopilot_clock_ahead_of_the_run_is_named_a_leftover_of_an_earlier_run(bridge_fmu):
    from orchestrator.fmi.fmu import FmuCallError

    with pytest.raises(FmuCallError) as failed:
        run_steps(bridge_fmu, {}, [REST] * 3, reply=lambda m: [([0.5] * 4, 128, m.time_usec + 30_000_000)])
    (error,) = errors_of(failed)
    assert "answered with time_usec = 30001000, ahead of the simulation's HIL_SENSOR of time_usec = 1000" in error
    assert "A PX4 SITL left running from an earlier run? Its lockstep clock cannot go back: restart it for each " \
           "run. A board on its own clock (HITL)? Use mode: free_running with --realtime" in error


def test_free_running_applies_the_newest_answer_drops_older_and_counts_stale_ones(bridge_fmu):
    """A board on its own clock: three answers per sensor message, stamped with its uptime. The bridge does not
    wait; the test sends the answers to sensor message k once it has arrived, so exchange k + 1 finds them."""
    port = free_port()
    peer = Peer(f"tcp:127.0.0.1:{port}", answers=0)  # records; the answers come from here
    peer.start()
    model, inst, _ = started_bridge(bridge_fmu, {"connection": f"tcpin:127.0.0.1:{port}",
                                                 "mode": "free_running", "max_missed": 2}, REST)
    names = ["rotor_speed_cmd[1]", "answers_dropped", "answers_stale", "answers_missed", "commands_applied"]
    out = real_port(model, names)
    rows, uptime = [], 5_000_000
    try:
        for k in range(1, 6):
            inst.do_step((k - 1) * 0.001, 0.001)
            rows.append(dict(zip(names, inst.read(out).tolist())))
            assert wait_until(lambda: len(peer.of_type("HIL_SENSOR")) == k, 30.0)
            if k == 3:  # one answer stamped before the last applied one: stale
                answers = [(0.04, 4_000_000)]
            else:
                uptime += 3000
                answers = [(0.01 * k, uptime - 2000), (0.04 * k, uptime), (0.02 * k, uptime - 1000)]
            for u, stamp in answers:
                peer.link.mav.hil_actuator_controls_send(stamp, [u] * 4 + [0.0] * 12, 128 | 32, 0)
    finally:
        inst.close()
        peer.join(10.0)
    # exchange 1: nothing yet; 2: the newest of the three answers to sensor 1; 3: to sensor 2; 4: only a stale
    # one (the last command held); 5: the newest answer to sensor 4
    assert [r["rotor_speed_cmd[1]"] for r in rows] == pytest.approx(
        [0.0, 1000.0 * math.sqrt(0.04), 1000.0 * math.sqrt(0.08), 1000.0 * math.sqrt(0.08),
         1000.0 * math.sqrt(0.16)])
    assert [r["answers_dropped"] for r in rows] == [0, 2, 4, 4, 6]
    assert [r["answers_stale"] for r in rows] == [0, 0, 0, 1, 1]
    assert [r["answers_missed"] for r in rows] == [0, 0, 0, 1, 1]
    assert rows[-1]["commands_applied"] == 3


# ---------------------------------------------------------------------------------------------- what PX4 reads
@pytest.mark.parametrize("estimator, expected", [(None, 2), ("vision", 2), ("mocap", 6)])
def test_odometry_goes_out_as_external_vision_unless_asked_otherwise(bridge_fmu, estimator, expected):
    # PX4 publishes MAV_ESTIMATOR_TYPE_VISION (2) as vehicle_visual_odometry, which EKF2 fuses, and MOCAP (6) as
    # vehicle_mocap_odometry, which it does not (SimulatorMavlink / MavlinkReceiver::handle_message_odometry)
    values = {"odometry_rate": 1000.0} | ({"odometry_estimator": estimator} if estimator else {})
    peer, _ = run_steps(bridge_fmu, values, [REST] * 3)
    odometry = peer.of_type("ODOMETRY")
    assert [m.estimator_type for m in odometry] == [expected] * 2
    assert {(m.frame_id, m.child_frame_id) for m in odometry} == {(1, 1)}  # MAV_FRAME_LOCAL_NED pose and velocity


def test_hil_gps_carries_utc_and_an_unknown_course_at_rest(bridge_fmu):
    moving = [0.0, 0.0, -1.0, 0.0, 0.3, 0.0] + [0.0] * 6
    slow = [0.0, 0.0, -1.0, 0.004, 0.0, 0.0] + [0.0] * 6  # 0.4 cm/s: rounds to a ground speed of 0
    peer, _ = run_steps(bridge_fmu, {"gps_rate": 1000.0, "utc_start": 1.8e9}, [REST, REST, moving, slow])
    gps = peer.of_type("HIL_GPS")
    assert [m.time_usec for m in gps] == [1.8e15 + 1000, 1.8e15 + 2000, 1.8e15 + 3000]  # UTC [us]
    assert [m.vel for m in gps] == [0, 30, 0]
    assert [m.cog for m in gps] == [65535, 9000, 65535]  # PX4 reads 65535 as NaN (unknown)
    peer, _ = run_steps(bridge_fmu, {}, [REST] * 2)
    assert peer.of_type("HIL_GPS")[0].time_usec == UTC_2026_US + 1000  # default: 2026-01-01T00:00:00Z + t


def test_ground_truth_at_its_rate_in_the_units_of_hil_state_quaternion(bridge_fmu):
    eta, v = [0.1, -0.2, 0.3], [1.0, -2.0, 0.5]
    state = [2.0, 3.0, -4.0] + v + eta + [0.01, 0.02, 0.03]
    peer, _ = run_steps(bridge_fmu, {"ground_truth_rate": 500.0}, [state] * 5)
    truth = peer.of_type("HIL_STATE_QUATERNION")
    assert [m.time_usec for m in truth] == [1000, 2000, 4000]  # at multiples of 2 ms from the first exchange
    m = truth[0]
    from scipy.spatial.transform import Rotation

    x, y, z, w = Rotation.from_euler("ZYX", eta[::-1]).as_quat()
    assert list(m.attitude_quaternion) == pytest.approx([w, x, y, z], abs=1e-7)
    assert (m.rollspeed, m.pitchspeed, m.yawspeed) == pytest.approx((0.01, 0.02, 0.03))
    assert (m.vx, m.vy, m.vz) == (100, -200, 50)  # cm/s
    assert m.alt == 672000  # mm above MSL
    assert (m.xacc, m.yacc, m.zacc) == (0, 0, 0)  # mG: v does not change


def test_the_ground_truth_starts_when_the_autopilot_asks_for_it(bridge_fmu):
    """PX4 SITL sends MAV_CMD_SET_MESSAGE_INTERVAL(HIL_STATE_QUATERNION, 5000 us) when it connects."""
    def reply(msg):
        if msg.time_usec == 1000:
            peer.link.mav.command_long_send(1, 51, 511, 0, 115, 2000, 0, 0, 0, 0, 0)
        return [([0.5] * 4, 128, msg.time_usec)]

    port = free_port()
    peer = Peer(f"tcp:127.0.0.1:{port}", reply)
    peer.start()
    model, inst, _ = started_bridge(bridge_fmu, {"connection": f"tcpin:127.0.0.1:{port}"}, REST)
    try:
        for k in range(7):
            inst.do_step(k * 0.001, 0.001)
    finally:
        inst.close()
        peer.join(10.0)
    # the request comes before the first answer; the exchange that reads it (the first) sends from the next on
    assert [m.time_usec for m in peer.of_type("HIL_STATE_QUATERNION")] == [2000, 4000, 6000]


# ---------------------------------------------------------------------------------------------- the link
def packed_length(build) -> int:
    """Bytes of one MAVLink 2 message as pymavlink frames it (no field zero at the end: nothing truncated)."""
    from pymavlink.dialects.v20 import common

    mav = common.MAVLink(None, srcSystem=1, srcComponent=51)
    return len(build(mav).pack(mav))


def test_the_bandwidth_of_a_serial_link_is_checked_before_anything_is_sent(bridge_fmu):
    from orchestrator.fmi.fmu import FmuCallError

    sensor = packed_length(lambda m: m.hil_sensor_encode(1, *[1.0] * 13, 1, 1))
    odometry = packed_length(lambda m: m.odometry_encode(1, 1, 1, *[1.0] * 3, [1.0] * 4, *[1.0] * 6, [1.0] * 21,
                                                         [1.0] * 21, 1, 1, 1))
    gps = packed_length(lambda m: m.hil_gps_encode(1, 3, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1))
    heartbeat = packed_length(lambda m: m.heartbeat_encode(2, 8, 1, 1, 4, 3))
    # 1 kHz sensors, ODOMETRY at 1 kHz and HIL_GPS at 10 Hz (the shipped hover) over 921600 baud, 10 bits a byte
    need = (1000 * (sensor + odometry) + 10 * gps + heartbeat) * 10
    port = free_port()
    _, inst = fmu_in_initialization(bridge_fmu, "serial", {"connection": f"udpout:127.0.0.1:{port}",
                                                           "baud": 921600, "odometry_rate": 1000.0})
    inst.exit_initialization_mode()
    listener = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    listener.bind(("127.0.0.1", port))
    try:
        with pytest.raises(FmuCallError):
            inst.do_step(0.0, 0.001)
        (error,) = [line for line in inst.log if line.startswith("[error]")]
        assert f"need {need / 1000:.0f} kbit/s, {100 * need / 921600:.0f} % of the 921600-baud link" in error
        assert "parameter baud = 921600" in error and "the link cannot carry them" in error
        listener.setblocking(False)
        with pytest.raises(BlockingIOError):
            listener.recv(100)  # nothing was sent
    finally:
        inst.close()
        listener.close()
    assert 1000 * odometry * 10 / 921600 == pytest.approx(2.66, abs=0.005)  # the "2.6 times the link"


def test_a_nearly_full_serial_link_is_warned_about(bridge_fmu):
    peer_port = free_port()
    peer = Peer(f"tcp:127.0.0.1:{peer_port}")
    peer.start()
    model, inst, _ = started_bridge(bridge_fmu, {"connection": f"tcpin:127.0.0.1:{peer_port}", "baud": 921600,
                                                 "gps_rate": 0.0}, REST)
    try:
        inst.do_step(0.0, 0.001)
        warnings = [line for line in inst.log if line.startswith("[warning]")]
    finally:
        inst.close()
        peer.join(10.0)
    sensor = packed_length(lambda m: m.hil_sensor_encode(1, *[1.0] * 13, 1, 1))
    share = (1000 * sensor + packed_length(lambda m: m.heartbeat_encode(2, 8, 1, 1, 4, 3))) * 10 / 921600
    assert warnings == [f"[warning] MavlinkBridge: the messages (HIL_SENSOR 1000 Hz) need "
                        f"{share * 921.6:.0f} kbit/s, {100 * share:.0f} % of the 921600-baud link (8N1): little "
                        "room is left for the answers and the ground station"]


def test_the_port_is_bound_when_the_fmu_is_initialized_before_any_step(bridge_fmu):
    port = free_port()
    _, inst = fmu_in_initialization(bridge_fmu, "early", {"connection": f"tcpin:127.0.0.1:{port}"})
    inst.exit_initialization_mode()
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=10.0):
            pass  # accepted by the listening socket's backlog: an autopilot may start before the first step
    finally:
        inst.close()
    _, inst = fmu_in_initialization(bridge_fmu, "early", {"connection": f"udpin:127.0.0.1:{port}"})
    inst.exit_initialization_mode()
    try:
        with pytest.raises(OSError):
            socket.socket(socket.AF_INET, socket.SOCK_DGRAM).bind(("127.0.0.1", port))
    finally:
        inst.close()


def test_a_port_in_use_fails_initialization_naming_the_connection(bridge_fmu):
    from orchestrator.fmi.fmu import FmuCallError

    holder = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    holder.bind(("127.0.0.1", 0))
    port = holder.getsockname()[1]
    try:
        _, inst = fmu_in_initialization(bridge_fmu, "busy", {"connection": f"udpin:127.0.0.1:{port}"})
        with pytest.raises(FmuCallError):
            inst.exit_initialization_mode()
        (error,) = [line for line in inst.log if line.startswith("[error]")]
        assert f"parameter connection = 'udpin:127.0.0.1:{port}': udpin:127.0.0.1:{port}: Address already in use" \
            in error
        inst.close()
    finally:
        holder.close()


def test_the_peer_autopilot_started_first_retries_until_the_run_binds(tmp_path):
    import orchestrator

    port = free_port()
    peer = subprocess.Popen([sys.executable, "-m", "orchestrator.hil.peer", "--connect", f"udpout:127.0.0.1:{port}",
                             "--connect-timeout", "120", "--idle-timeout", "60"], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        # its first heartbeats find no port (ICMP port unreachable); it goes on sending one a second
        assert not wait_until(lambda: peer.poll() is not None, 1.5)
        result = orchestrator.run(str(SCENARIO), set={"bridge.connection": f"udpin:127.0.0.1:{port}",
                                                      "stop_time": 0.5})
    finally:
        peer.kill()
        _, err = peer.communicate(timeout=30)
    assert result.outcome.status == "completed", result.outcome.reason
    assert result.summary["hil"]["bridge"]["commands_applied"] >= 490  # answered from (nearly) the first on


def test_the_peer_autopilot_names_the_bridge_when_there_is_none(tmp_path):
    port = free_port()
    done = subprocess.run([sys.executable, "-m", "orchestrator.hil.peer", "--connect", f"tcp:127.0.0.1:{port}",
                           "--connect-timeout", "0.5"], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert done.returncode == 1
    assert f"hil_peer: tcp:127.0.0.1:{port}: the bridge did not accept the connection within the connect " \
           "timeout (0.5 s" in done.stderr
    link = MavlinkLink(f"udpin:127.0.0.1:{port}", 1, 51, peer_name="the bridge")
    with pytest.raises(Exception, match="no datagram from the bridge within the connect timeout"):
        link.open(0.2)


def test_the_bridge_warnings_are_printed_and_kept_in_the_summary(capsys):
    import orchestrator

    port = free_port()
    peer = Peer(f"udpin:127.0.0.1:{port}", reply=lambda m: [([0.46, 1.25, 0.46, 0.46], 128, m.time_usec)])
    peer.start()
    result = orchestrator.run(str(SCENARIO), set={"bridge.connection": f"udpout:127.0.0.1:{port}",
                                                  "bridge.baud": 921600, "bridge.odometry_rate": 0.0,
                                                  "bridge.bad_commands": "clamp", "stop_time": 0.05})
    assert result.outcome.status == "completed", result.outcome.reason
    hil = result.summary["hil"]["bridge"]
    assert hil["commands_clamped"] == 50 and hil["commands_applied"] == 50 and hil["mode"] == "lockstep"
    assert [w.split(":")[0] for w in hil["warnings"]] == ["MavlinkBridge", "MavlinkBridge"]
    assert "% of the 921600-baud link (8N1): little room is left" in hil["warnings"][0]
    assert "HIL_ACTUATOR_CONTROLS at t = 0.001 s: controls[1] = 1.25 is outside [0, 1] (control_range unit): " \
           "clamped" in hil["warnings"][1]
    err = capsys.readouterr().err
    assert err.count("warning: bridge: MavlinkBridge: ") == 2
