"""The MavlinkBridge FMU over real loopback sockets: the fields, units, frames and rates of what it sends for known
plant states (decoded by a MAVLink peer and checked against independent formulas), lockstep, the closed loop
with the peer autopilot (orchestrator.hil.peer) hovering on the shipped scenario, and a dead peer ending the run
cleanly."""
import math
import socket
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.conftest import ROOT
from tests.helpers import fmu_in_initialization, real_port

from fmus.models.mavlink_link import LinkError, MavlinkLink

SCENARIO = ROOT / "scenarios" / "hil" / "mavlink_hover.yaml"
INPUTS = [f"{name}[{i}]" for name in ("p", "v", "eta", "omega") for i in (1, 2, 3)]
EARTH_FIELD = np.array([0.124, 0.031, 0.555])
G = 9.8
H = 0.001


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Peer(threading.Thread):
    """A MAVLink peer that records everything the bridge sends and answers each HIL_SENSOR (until ``answers``
    have been sent) with the controls of ``reply(msg)``: (controls, mode, time_usec) or a list of them."""

    def __init__(self, connection, reply=None, answers=None):
        super().__init__(daemon=True)
        self.link = MavlinkLink(connection, 1, 1)
        self.link.bind()  # listening or bound now, before the bridge's first packet or connection attempt
        self.reply = reply or (lambda msg: [([0.5] * 4, 128, msg.time_usec)])
        self.answers, self.received, self.error = answers, [], None
        self.last_answer_at = None  # time.monotonic() of the last answer sent

    def run(self):
        try:
            self.link.open(10.0)
            sent = 0
            while True:
                messages = self.link.receive(time.monotonic() + 10.0)
                if not messages:
                    return
                for msg in messages:
                    self.received.append(msg)
                    if msg.get_type() == "HIL_SENSOR" and (self.answers is None or sent < self.answers):
                        for controls, mode, stamp in self.reply(msg):
                            self.link.mav.hil_actuator_controls_send(stamp, list(controls) + [0.0] * 12, mode, 1)
                        sent += 1
                        self.last_answer_at = time.monotonic()
        except Exception as exc:  # the bridge closing the link ends the peer
            self.error = exc
        finally:
            self.link.close()

    def of_type(self, kind):
        return [m for m in self.received if m.get_type() == kind]


@pytest.fixture(scope="module")
def bridge_fmu(fmu_cache):
    from orchestrator.fmi.build import builtin_fmu_path

    return builtin_fmu_path("MavlinkBridge")


def started_bridge(path, values, inputs):
    model, inst = fmu_in_initialization(path, "bridge", values)
    port = real_port(model, INPUTS)
    port.values[:] = inputs
    inst.write(port)
    inst.exit_initialization_mode()
    return model, inst, port


def run_steps(path, values, states, reply=None, transport=("tcpin", "tcp")):
    """Step a bridge through ``states`` (rows of p, v, eta, omega; the first is the initial one) against a
    recording peer (``transport``: the bridge's and the peer's connection kinds, TCP by default);
    (peer, outputs after each step by name)."""
    number = free_port()
    peer = Peer(f"{transport[1]}:127.0.0.1:{number}", reply)
    peer.start()
    model, inst, port = started_bridge(path, {"connection": f"{transport[0]}:127.0.0.1:{number}", **values},
                                       states[0])
    try:
        names = [v.name for v in model.by_causality("output")]
        out_port = real_port(model, names)
        outputs = []
        for k, state in enumerate(states[1:]):
            port.values[:] = state
            inst.write(port)
            inst.do_step(k * H, H)
            outputs.append(dict(zip(names, inst.read(out_port).tolist())))
    finally:
        inst.close()  # fmi2Terminate closes the link: a TCP peer's receive ends (a UDP one idles; all is received)
        peer.join(10.0 if transport[1].startswith("tcp") else 0.1)
    return peer, outputs


def isa(altitude):
    """ISA troposphere in its textbook form (1976 US Standard Atmosphere constants): hPa, degC."""
    return 1013.25 * (1.0 - 2.25577e-5 * altitude) ** 5.25588, 15.0 - 0.0065 * altitude


def body(eta, vector):
    """R^T x with R = Rz(psi) Ry(theta) Rx(phi) from scipy (intrinsic ZYX), independent of the model's code."""
    return Rotation.from_euler("ZYX", [eta[2], eta[1], eta[0]]).inv().apply(vector)


# ---------------------------------------------------------------------------------------------- message fields
def test_at_rest_level_the_sensors_read_gravity_zero_rates_the_field_and_home_pressure(bridge_fmu):
    rest = [0.0, 0.0, -1.2] + [0.0] * 9
    peer, outputs = run_steps(bridge_fmu, {"odometry_rate": 1000.0, "bad_commands": "clamp"}, [rest] * 4,
                              reply=lambda m: [([0.25, 0.5, 1.0, 1.5], 128, m.time_usec)])
    sensors = peer.of_type("HIL_SENSOR")
    assert [m.time_usec for m in sensors] == [1000, 2000, 3000]  # the end of each step, in microseconds
    pressure, temperature = isa(668.0 + 1.2)
    for m in sensors:
        assert (m.xacc, m.yacc) == (0.0, 0.0) and m.zacc == pytest.approx(-G, abs=1e-6)  # specific force, FRD
        assert (m.xgyro, m.ygyro, m.zgyro) == (0.0, 0.0, 0.0)
        assert [m.xmag, m.ymag, m.zmag] == pytest.approx(EARTH_FIELD, abs=1e-7)  # level, north: N = B
        assert m.abs_pressure == pytest.approx(pressure, abs=2e-3)  # hPa
        assert m.pressure_alt == pytest.approx(669.2, abs=1e-3)
        assert m.temperature == pytest.approx(temperature, abs=1e-4)
        assert m.diff_pressure == 0.0
        # accel, gyro, mag (bits 0-8), abs_pressure (9), pressure_alt (11), temperature (12); no airspeed (10)
        assert m.fields_updated == sum(1 << b for b in (*range(9), 9, 11, 12))
    odometry = peer.of_type("ODOMETRY")
    assert len(odometry) == 3 and list(odometry[0].q) == [1.0, 0.0, 0.0, 0.0]
    assert (odometry[0].x, odometry[0].y, odometry[0].z) == pytest.approx((0.0, 0.0, -1.2))
    assert len(peer.of_type("HEARTBEAT")) == 1  # once per simulated second
    # the answer's controls: thrust linear in u, Omega = 1000 sqrt(u), clamped to [0, 1]
    assert [outputs[-1][f"rotor_speed_cmd[{i}]"] for i in (1, 2, 3, 4)] == pytest.approx(
        [500.0, 1000.0 * math.sqrt(0.5), 1000.0, 1000.0])
    assert outputs[-1]["accelerometer[3]"] == pytest.approx(-G)


def test_a_tilted_rotating_accelerating_state_matches_an_independent_computation(bridge_fmu):
    eta, omega = [0.3, -0.2, 1.0], [0.1, -0.4, 0.7]
    p = [3.0, -4.0, -25.0]
    v0, v1, v2 = [1.0, 2.0, 3.0], [1.5, 1.0, 2.0], [1.25, 1.5, 2.5]
    states = [p + v0 + eta + omega, p + v1 + eta + omega, p + v2 + eta + omega]
    peer, _ = run_steps(bridge_fmu, {"odometry_rate": 1000.0}, states)
    sensors, odometry = peer.of_type("HIL_SENSOR"), peer.of_type("ODOMETRY")
    for m, previous, v in zip(sensors, (v0, v1), (v1, v2)):
        a = (np.array(v) - previous) / H  # the velocity's change over the step
        specific = body(eta, a - [0.0, 0.0, G])
        assert [m.xacc, m.yacc, m.zacc] == pytest.approx(specific, rel=1e-6)
        assert [m.xgyro, m.ygyro, m.zgyro] == pytest.approx(omega, rel=1e-7)
        assert [m.xmag, m.ymag, m.zmag] == pytest.approx(body(eta, EARTH_FIELD), rel=1e-6)
        assert m.abs_pressure == pytest.approx(isa(668.0 + 25.0)[0], abs=2e-3)
    x, y, z, w = Rotation.from_euler("ZYX", [eta[2], eta[1], eta[0]]).as_quat()
    assert list(odometry[0].q) == pytest.approx([w, x, y, z], abs=1e-7)  # (w, x, y, z), body FRD to NED
    assert [odometry[0].vx, odometry[0].vy, odometry[0].vz] == pytest.approx(v1, rel=1e-7)  # NED velocity


def test_hil_gps_comes_at_its_rate_in_dege7_mm_and_cm_per_s(bridge_fmu):
    p, v = [10.0, -20.0, -5.0], [1.234, -0.5, 0.25]
    steps = 100
    peer, _ = run_steps(bridge_fmu, {"gps_rate": 50.0}, [p + v + [0.0] * 6] * (steps + 1))
    gps = peer.of_type("HIL_GPS")
    assert len(peer.of_type("HIL_SENSOR")) == steps  # one per step: 1 kHz
    # the first exchange, then every 20 ms of simulated time
    utc = 1767225600 * 10**6  # HIL_GPS.time_usec is UTC: utc_start (2026-01-01) + t
    assert [m.time_usec - utc for m in gps] == [1000, 20000, 40000, 60000, 80000, 100000]
    lat0 = 53.5232
    m = gps[0]
    assert m.fix_type == 3 and m.satellites_visible >= 6
    assert m.lat == round((lat0 + 10.0 / 6378137.0 * 180.0 / math.pi) * 1e7)
    assert m.lon == round((-113.5263 - 20.0 / (6378137.0 * math.cos(math.radians(lat0))) * 180.0 / math.pi) * 1e7)
    assert m.alt == 673000  # mm above MSL: home 668 m + 5 m up
    assert (m.vn, m.ve, m.vd) == (123, -50, 25)  # cm/s
    assert m.vel == round(math.hypot(123, 50))
    assert m.cog == round((math.degrees(math.atan2(-0.5, 1.234)) + 360.0) * 100.0)
    assert peer.of_type("ODOMETRY") == []  # off by default


def test_speeds_beyond_what_hil_gps_carries_are_sent_saturated_to_its_integer_fields(bridge_fmu):
    # a diverging run below the divergence limit (1e3): 400 m/s does not fit int16 cm/s, 806 m/s not uint16
    v = [400.0, -700.0, 350.0]
    peer, outputs = run_steps(bridge_fmu, {}, [[0.0, 0.0, -1.0] + v + [0.0] * 6] * 3)
    (m,) = peer.of_type("HIL_GPS")
    assert (m.vn, m.ve, m.vd) == (32767, -32768, 32767)  # int16 limits
    assert m.vel == 65534  # uint16 below 65535, which means "unknown"
    assert m.cog == round((math.degrees(math.atan2(-700.0, 400.0)) + 360.0) * 100.0)  # from the true velocity
    assert m.alt == 669000 and len(peer.of_type("HIL_SENSOR")) == 2 and len(outputs) == 2


@pytest.mark.parametrize("name, index, value, what", [("v", 2, math.nan, "nan is not finite"),
                                                       ("p", 3, -math.inf, "-inf is not finite"),
                                                       ("omega", 1, 1e39, "1e+39 is beyond the float32 range")])
def test_a_plant_state_no_message_can_carry_fails_the_step_naming_the_input(bridge_fmu, name, index, value, what):
    from orchestrator.fmi.fmu import FmuCallError

    state = [[0.0, 0.0, -1.0] + [0.0] * 9 for _ in range(3)]
    state[2][("p", "v", "eta", "omega").index(name) * 3 + index - 1] = value
    with pytest.raises(FmuCallError) as failed:
        run_steps(bridge_fmu, {}, state)
    errors = [line for line in str(failed.value).splitlines() if line.startswith("[error]")]
    assert errors == [f"[error] MavlinkBridge: input {name}[{index}] = {what}" + (
        "" if "float32" not in what else " of MAVLink's fields") + ": no MAVLink message can carry this plant "
        "state (has the run diverged?) (do_step at t=0.001)"]


def test_the_barometer_above_the_troposphere_formula_reads_zero_not_a_complex_number(bridge_fmu):
    peer, outputs = run_steps(bridge_fmu, {}, [[0.0, 0.0, -50000.0] + [0.0] * 9] * 2)
    (m,) = peer.of_type("HIL_SENSOR")
    assert m.abs_pressure == 0.0 and m.pressure_alt == pytest.approx(288.15 / 0.0065)
    assert outputs[0]["abs_pressure"] == 0.0


def test_lockstep_waits_for_the_answer_and_skips_answers_to_older_sensor_messages(bridge_fmu):
    def reply(msg):
        time.sleep(0.2)  # the bridge must wait for it
        return [([1.0] * 4, 128, msg.time_usec - 1000),  # stale: answers the previous sensor message
                ([0.36] * 4, 128, msg.time_usec)]

    start = time.monotonic()
    _, outputs = run_steps(bridge_fmu, {"boot_wait": 1.0}, [[0.0] * 12] * 3, reply=reply)
    assert time.monotonic() - start >= 0.4
    assert [o["rotor_speed_cmd[1]"] for o in outputs] == pytest.approx([600.0, 600.0])


def test_disarmed_answers_and_the_time_before_the_first_one_hold_idle_throttle(bridge_fmu):
    peer, outputs = run_steps(bridge_fmu, {"idle_throttle": 0.25}, [[0.0] * 12] * 2,
                              reply=lambda m: [([0.9] * 4, 0, m.time_usec)])  # mode without the armed flag
    assert [outputs[0][f"rotor_speed_cmd[{i}]"] for i in (1, 2, 3, 4)] == pytest.approx([500.0] * 4)
    model, inst, _ = started_bridge(bridge_fmu, {"idle_throttle": 0.25}, [0.0] * 12)
    assert inst.read(real_port(model, ["rotor_speed_cmd[1]"]))[0] == pytest.approx(500.0)
    inst.close()


@pytest.mark.parametrize("transport", [("tcp", "tcpin"), ("udpout", "udpin")])
def test_the_bridge_also_connects_out_over_tcp_and_talks_udp(bridge_fmu, transport):
    peer, outputs = run_steps(bridge_fmu, {}, [[0.0] * 12] * 3, transport=transport,
                              reply=lambda m: [([0.64] * 4, 128, m.time_usec)])
    assert [m.time_usec for m in peer.of_type("HIL_SENSOR")] == [1000, 2000]
    assert [o["rotor_speed_cmd[4]"] for o in outputs] == pytest.approx([800.0, 800.0])


def test_udpin_takes_datagrams_from_its_first_peer_only_and_its_port_is_not_shared():
    port = free_port()
    link = MavlinkLink(f"udpin:127.0.0.1:{port}", 1, 1)
    link.bind()
    second = MavlinkLink(f"udpin:127.0.0.1:{port}", 1, 1)
    with pytest.raises(LinkError, match=f"udpin:127.0.0.1:{port}: Address already in use"):
        second.bind()  # no SO_REUSEADDR: a second run cannot bind it and take half of the datagrams
    first = MavlinkLink(f"udpout:127.0.0.1:{port}", 7, 1)
    intruder = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)  # unconnected: it hears no ICMP refusal
    encoder = first.dialect.MAVLink(None, srcSystem=8, srcComponent=1)
    injected = encoder.hil_actuator_controls_encode(1000, [1.0] * 16, 128, 1).pack(encoder)
    try:
        first.open(1.0)
        first.mav.heartbeat_send(2, 8, 0, 0, 4)  # the first datagram: its sender is the peer
        intruder.sendto(injected, ("127.0.0.1", port))  # queued before the socket is connected to the peer
        link.open(5.0)  # (a loopback datagram is queued when sendto returns: nothing to wait for)
        intruder.sendto(injected, ("127.0.0.1", port))
        first.mav.hil_actuator_controls_send(1000, [0.5] + [0.0] * 15, 128, 1)
        intruder.sendto(injected, ("127.0.0.1", port))
        taken = []
        deadline = time.monotonic() + 30.0
        while len(taken) < 2 and time.monotonic() < deadline:  # an intruder taken would come before the controls
            taken += link.receive(deadline)
        taken += link.receive(time.monotonic() + 0.5)  # and nothing after them
        assert [(m.get_srcSystem(), m.get_type()) for m in taken] == [(7, "HEARTBEAT"), (7, "HIL_ACTUATOR_CONTROLS")]
        assert taken[1].controls[0] == 0.5
    finally:
        for each in (link, first, intruder):
            each.close()


def test_the_peer_autopilot_refuses_a_bad_connection_with_exit_2():
    done = subprocess.run([sys.executable, "-m", "orchestrator.hil.peer", "--connect", "tcp:localhost"], cwd=ROOT,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert "connection 'tcp:localhost' is not KIND:HOST:PORT" in done.stderr and "Traceback" not in done.stderr


@pytest.mark.parametrize("name, value", [("timeout", "1.0e+300"), ("connect_timeout", "1000001")])
def test_a_wait_longer_than_select_takes_is_refused_before_the_run_with_exit_2(capsys, tmp_path, name, value):
    from orchestrator.cli import main

    assert main(["run", str(SCENARIO), "--out", str(tmp_path / "o"), "--set", f"bridge.{name}={value}"]) == 2
    err = capsys.readouterr().err
    assert f"components.bridge.parameters.{name}: {name} = {float(value):g} s is above its maximum 1e+06 s" in err
    assert "Traceback" not in err and not (tmp_path / "o").exists()


@pytest.mark.parametrize("option", ["--connect-timeout", "--idle-timeout"])
def test_the_peer_autopilot_refuses_a_wait_select_cannot_take_with_exit_2(option):
    done = subprocess.run([sys.executable, "-m", "orchestrator.hil.peer", "--connect", "tcp:127.0.0.1:4560",
                           option, "1e300"], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert f"argument {option}: expected seconds in (0, 1e+06], got '1e300'" in done.stderr
    assert "Traceback" not in done.stderr


def test_a_bad_connection_string_fails_initialization_with_one_line(bridge_fmu):
    from orchestrator.fmi.fmu import FmuCallError

    _, inst = fmu_in_initialization(bridge_fmu, "bad", {"connection": "tcpin:127.0.0.1"})
    with pytest.raises(FmuCallError):
        inst.exit_initialization_mode()
    errors = [line for line in inst.log if line.startswith("[error]")]
    assert errors == ["[error] MavlinkBridge: parameter connection = 'tcpin:127.0.0.1': connection "
                      "'tcpin:127.0.0.1' is not KIND:HOST:PORT with KIND one of tcp, tcpin, udpout, udpin, serial "
                      "(e.g. tcpin:127.0.0.1:4560)"]
    inst.close()


def test_without_pymavlink_the_fmu_says_what_to_install(bridge_fmu, monkeypatch):
    from orchestrator.fmi.fmu import FmuCallError

    for name in [n for n in sys.modules if n == "pymavlink" or n.startswith("pymavlink.")]:
        monkeypatch.setitem(sys.modules, name, None)  # as if it were not installed in the host's interpreter
    monkeypatch.setitem(sys.modules, "pymavlink", None)
    _, inst = fmu_in_initialization(bridge_fmu, "nomav", {"connection": "tcpin:127.0.0.1:4560"})
    with pytest.raises(FmuCallError):
        inst.exit_initialization_mode()
    (error,) = [line for line in inst.log if line.startswith("[error]")]
    assert "MavlinkBridge: parameter connection" in error and "needs pymavlink" in error
    assert "pip install 'quadrotor-cosim[hil]'" in error and "Traceback" not in error
    inst.close()


# ---------------------------------------------------------------------------------------------- closed loop
def start_peer_autopilot(port):
    return subprocess.Popen([sys.executable, "-m", "orchestrator.hil.peer", "--connect", f"tcp:127.0.0.1:{port}",
                             "--idle-timeout", "30"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)


@pytest.mark.slow
def test_the_peer_autopilot_hovers_the_shipped_scenario_within_5_cm_of_p_d_after_10_s():
    import orchestrator

    port = free_port()
    peer = start_peer_autopilot(port)
    try:
        result = orchestrator.run(str(SCENARIO), set={"bridge.connection": f"tcpin:127.0.0.1:{port}"})
        assert peer.wait(30) == 0, peer.stderr.read()  # the end of the run closed the link: the peer exits 0
    finally:
        peer.kill()
        peer.wait(30)
    assert result.outcome.status == "completed", result.outcome.reason
    assert result.time[-1] == pytest.approx(10.0)
    p = np.array([result[f"plant.p[{i}]"] for i in (1, 2, 3)])
    error = np.linalg.norm(p[:, -1] - [0.0, 0.0, -1.2])
    assert error < 0.05
    start = np.linalg.norm(p[:, 0] - [0.0, 0.0, -1.2])
    assert start > 0.5  # it did fly there: from p(0) = [-1, -1, -0.8]
    assert result["plant.eta[3]"][-1] == pytest.approx(math.radians(17.0), abs=0.01)  # psi_d
    assert np.ptp(result["bridge.throttle[1]"]) > 0.01  # the rotors followed the autopilot, not the idle value


def test_a_killed_peer_ends_the_run_cleanly_naming_the_bridge_and_the_time(tmp_path):
    import orchestrator

    port = free_port()
    peer = start_peer_autopilot(port)
    csv = tmp_path / "run" / "timeseries.csv"
    killed_at, stop = [], threading.Event()

    def kill_once_rows_are_recorded():  # mid-run, however long the start took on a busy machine
        while not stop.wait(0.05):
            if csv.exists() and len(csv.read_text().splitlines()) > 11:  # header and > 10 rows on disk
                peer.kill()
                killed_at.append(time.monotonic())
                return

    killer = threading.Thread(target=kill_once_rows_are_recorded, daemon=True)
    killer.start()
    try:
        result = orchestrator.run(str(SCENARIO), set={"bridge.connection": f"tcpin:127.0.0.1:{port}",
                                                      "stop_time": 600}, out=tmp_path / "run")
    finally:
        stop.set()
        killer.join(10.0)
        peer.kill()
        peer.wait(30)  # reaped: no zombie
    assert killed_at, "the run ended before the peer was killed"
    outcome = result.outcome
    assert outcome.status == "failed"
    assert outcome.component == "bridge" and 0.0 < outcome.time < 600
    # a FIN, a reset or a broken pipe, whichever the kill gave at that moment: the closed connection ends the run,
    # not the answer timeout (2 s) that a peer which stayed silent would
    assert f"[error] MavlinkBridge: tcpin:127.0.0.1:{port}: the autopilot closed the connection" in outcome.reason
    assert "no HIL_ACTUATOR_CONTROLS" not in outcome.reason
    assert f"(do_step at t={outcome.time:.9g})" in outcome.reason
    rows = (tmp_path / "run" / "timeseries.csv").read_text().splitlines()
    assert len(rows) > 10  # the rows recorded before the peer died are kept


def test_a_silent_peer_ends_the_run_after_the_timeout(tmp_path):
    import orchestrator

    port = free_port()
    peer = Peer(f"udpin:127.0.0.1:{port}", answers=200)  # answers 200 sensor messages, then stays silent
    peer.start()  # bound in Peer(): the bridge's first datagram finds it (else ICMP port unreachable: "gone")
    result = orchestrator.run(str(SCENARIO), set={"bridge.connection": f"udpout:127.0.0.1:{port}",
                                                  "bridge.timeout": 0.5, "bridge.max_missed": 1},
                              out=tmp_path / "run")
    silent_for = time.monotonic() - peer.last_answer_at
    outcome = result.outcome
    assert outcome.status == "failed" and outcome.component == "bridge"
    assert outcome.time == pytest.approx(0.2, abs=1e-9)  # the step after the last answer
    assert "MavlinkBridge: no HIL_ACTUATOR_CONTROLS from the autopilot at udpout:127.0.0.1" in outcome.reason
    assert "within 0.5 s" in outcome.reason and "t = 0.201 s" in outcome.reason
    # it waited the whole timeout, then ended the run (the bound only tells a hang from a slow machine)
    assert 0.5 <= silent_for < 60.0
    rows = (tmp_path / "run" / "timeseries.csv").read_text().splitlines()
    assert len(rows) == 1 + 21  # header, t = 0 .. 0.2 s every 10 ms
