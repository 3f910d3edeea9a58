"""A PX4 stand-in for the tests: on the simulator link it behaves as PX4 does according to PX4's source, not
according to this repository's bridge (PX4-Autopilot, src/modules/simulation/simulator_mavlink/SimulatorMavlink.cpp
and src/modules/mavlink/mavlink_receiver.cpp; Gazebo's side in PX4-SITL_gazebo-classic src/mavlink_interface.cpp).

SITL (``hitl=False``), as SimulatorMavlink does it:

* it connects to the simulator over TCP and retries until accepted (SimulatorMavlink::run retries connect());
* its sender sends one HEARTBEAT before anything else ("to initiate the SITL simulator to start sending sensor
  data", SimulatorMavlink::send) and asks for HIL_STATE_QUATERNION every 5000 us with
  MAV_CMD_SET_MESSAGE_INTERVAL (SimulatorMavlink::request_hil_state_quaternion);
* its clock is the lockstep clock: each HIL_SENSOR (id 0) sets it to the message's time_usec
  (SimulatorMavlink::handle_message_hil_sensor, px4_clock_settime);
* it boots on that clock: nothing is sent back until ``boot_messages`` HIL_SENSOR messages have arrived and the
  clock has passed ``boot_time`` (send_controls sends only once actuator_outputs has been published);
* its rate loop runs at ``rate`` Hz on the clock (IMU_GYRO_RATEMAX, 400 Hz by default), so at a faster sensor rate
  some HIL_SENSOR messages get no answer; each run of the loop sends one HIL_ACTUATOR_CONTROLS stamped with the
  clock, controls the motor outputs while armed and 0 otherwise, mode MAV_MODE_FLAG_CUSTOM_MODE_ENABLED (| armed),
  flags 1 (lockstep) (SimulatorMavlink::actuator_controls_from_outputs);
* ODOMETRY reaches its estimator only with estimator_type UNKNOWN, NAIVE, VISION or VIO (published as
  vehicle_visual_odometry, which EKF2 fuses); MOCAP goes to vehicle_mocap_odometry, which EKF2 does not read
  (SimulatorMavlink::handle_message_odometry): with only MOCAP it has no position and refuses to arm.

HITL (``hitl=True``), a board (MavlinkReceiver::handle_message_hil_sensor stamps sensor data with
hrt_absolute_time(), the board's uptime, ignoring time_usec): its clock is its own uptime, the rate loop runs on
it (wall time), answers are stamped with the uptime and mode has MAV_MODE_FLAG_HIL_ENABLED; it sends a HEARTBEAT
every second and starts once sensors arrive.

The flight, as a user would fly it in PX4 (commander arm, takeoff, land; the land detector disarms): arm
``arm_after`` s after boot once the estimate is valid, climb at ``climb_speed`` to ``altitude`` above the arming
point, hover, descend at ``descend_speed`` to the arming height, disarm after ``landed_for`` s still there. The
controller is the project's Chapter 3 autopilot (orchestrator.hil.peer) on a vision + gyro estimate; the motor
output is thrust / (c_f Omega_max^2) (PX4's THR_MDL_FAC = 0: thrust linear in the output), quad-x order.
"""
from __future__ import annotations

import math
import os
import select
import socket
import threading
import time
from dataclasses import dataclass

import numpy as np
from pymavlink.dialects.v20 import common as mavlink

from fmus.models.references import PolylinePath
from orchestrator.hil.peer import Chapter3Autopilot

ARMED, CUSTOM_MODE, HIL_ENABLED = 128, 1, 32
VISION_ESTIMATORS = (0, 1, 2, 3)  # UNKNOWN, NAIVE, VISION, VIO: vehicle_visual_odometry
MOCAP = 6
_US = 1_000_000


@dataclass
class FlightPlan:
    arm_after: float = 0.5
    altitude: float = 1.0
    climb_speed: float = 0.5
    hover: float = 3.0
    descend_speed: float = 0.5
    landed_for: float = 0.5
    gains: tuple = (2.0, 1.6)  # k1, k2 of the outer loop: quicker than Table 3.3, as PX4's position loop is


def quaternion_step(q, omega, dt: float) -> np.ndarray:
    """q (w, x, y, z, body to NED) advanced by the body rates omega over dt."""
    rate = float(np.linalg.norm(omega))
    if rate * dt == 0.0:
        return q
    axis = np.asarray(omega) / rate
    half = 0.5 * rate * dt
    w1, x1, y1, z1 = q
    w2, (x2, y2, z2) = math.cos(half), math.sin(half) * axis
    out = np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                    w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])
    return out / np.linalg.norm(out)


class Estimator:
    """External vision (position, velocity, attitude) propagated with the gyro between vision samples."""

    def __init__(self):
        self.p = self.v = self.q = None
        self.omega = np.zeros(3)
        self.vision_at = self.imu_at = None

    def vision(self, msg, t: float) -> None:
        self.p, self.v = np.array([msg.x, msg.y, msg.z]), np.array([msg.vx, msg.vy, msg.vz])
        self.q, self.vision_at = np.array(msg.q, dtype=float), t

    def imu(self, msg, t: float) -> None:
        self.omega = np.array([msg.xgyro, msg.ygyro, msg.zgyro])
        if self.imu_at is not None and self.q is not None and t > self.imu_at:
            dt = t - self.imu_at
            self.q = quaternion_step(self.q, self.omega, dt)
            self.p = self.p + self.v * dt
        self.imu_at = t

    def valid(self, t: float) -> bool:
        return self.vision_at is not None and t - self.vision_at < 0.5


class Px4Peer(threading.Thread):
    """The PX4 stand-in, run in a thread; ``events`` records what it did, on its clock [s]."""

    def __init__(self, *, tcp_port: int | None = None, serial_fd: int | None = None, hitl: bool = False,
                 rate: float = 400.0, boot_messages: int = 50, boot_time: float = 0.1, plan: FlightPlan = None,
                 idle_timeout: float = 60.0, connect_timeout: float = 60.0):
        super().__init__(daemon=True)
        self.tcp_port, self.fd, self.hitl = tcp_port, serial_fd, hitl
        self.period = 1.0 / rate
        self.boot_messages, self.boot_time = boot_messages, boot_time
        self.plan = plan or FlightPlan()
        self.idle_timeout, self.connect_timeout = idle_timeout, connect_timeout
        self.mav = mavlink.MAVLink(self, srcSystem=1, srcComponent=1)
        self.mav.robust_parsing = True
        self.sock = None
        self.estimator = Estimator()
        self.events: dict[str, float] = {}
        self.refusals: list[str] = []
        self.sensors = self.answers = self.ground_truth = self.mocap = 0
        self.gps: list = []
        self.error: BaseException | None = None
        self.clock = 0.0
        self.booted_at = self.next_tick = self.armed_at = self.autopilot = None
        self.phase = "disarmed"
        self.still_since = None
        self.t0 = time.monotonic()
        self.last_heartbeat = -1.0

    # ------------------------------------------------------------------ transport
    def write(self, buf: bytes) -> None:  # pymavlink's MAVLink.send writes here
        if self.sock is not None:
            self.sock.sendall(buf)
        else:
            view = memoryview(buf)
            while view:
                view = view[os.write(self.fd, view):]

    def _connect(self) -> None:
        deadline = time.monotonic() + self.connect_timeout
        while True:
            try:
                self.sock = socket.create_connection(("127.0.0.1", self.tcp_port), timeout=5.0)
                self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
                return
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.01)  # SimulatorMavlink::run: system_usleep(500) between attempts

    def _read(self, timeout: float) -> bytes | None:
        """Bytes that arrived within timeout (b'' if none), None when the other side closed."""
        fileno = self.sock.fileno() if self.sock is not None else self.fd
        if not select.select([fileno], [], [], max(timeout, 0.0))[0]:
            return b""
        try:
            data = self.sock.recv(65536) if self.sock is not None else os.read(self.fd, 65536)
        except OSError:  # a reset connection, or EIO on a pty whose other end closed
            return None
        return data or None

    # ------------------------------------------------------------------ run
    def uptime(self) -> float:
        return time.monotonic() - self.t0

    def run(self) -> None:
        try:
            if self.tcp_port is not None:
                self._connect()
            self.mav.heartbeat_send(mavlink.MAV_TYPE_QUADROTOR, mavlink.MAV_AUTOPILOT_PX4, 0, 0,
                                    mavlink.MAV_STATE_STANDBY)
            if not self.hitl:
                self.mav.command_long_send(0, 0, mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                                           mavlink.MAVLINK_MSG_ID_HIL_STATE_QUATERNION, 5e3, 0, 0, 0, 0, 0)
            silent_since = time.monotonic()
            while True:
                wait = self.idle_timeout if not self.hitl or self.next_tick is None else \
                    self.next_tick - self.uptime()
                data = self._read(min(wait, self.idle_timeout))
                if data is None:
                    return  # the simulation ended
                if data:
                    silent_since = time.monotonic()
                    for msg in self.mav.parse_buffer(data) or ():
                        self._handle(msg)
                elif time.monotonic() - silent_since > self.idle_timeout:
                    raise TimeoutError(f"nothing from the simulator for {self.idle_timeout} s")
                if self.hitl:
                    self._board_tick()
        except BaseException as exc:  # the test reads it
            self.error = exc
        finally:
            if self.sock is not None:
                self.sock.close()

    def _handle(self, msg) -> None:
        kind = msg.get_type()
        if kind == "HIL_SENSOR":
            self.sensors += 1
            if not self.hitl:
                self.clock = msg.time_usec / _US  # px4_clock_settime(imu.time_usec)
            self.estimator.imu(msg, self.clock if not self.hitl else self.uptime())
            if not self.hitl:
                self._boot_check()
                if self.next_tick is not None and self.clock >= self.next_tick - 1e-9:
                    self._rate_loop(self.clock)
        elif kind == "ODOMETRY":
            if msg.estimator_type in VISION_ESTIMATORS:
                self.estimator.vision(msg, self.clock if not self.hitl else self.uptime())
            elif msg.estimator_type == MOCAP:
                self.mocap += 1  # vehicle_mocap_odometry: EKF2 does not read it
        elif kind == "HIL_STATE_QUATERNION":
            self.ground_truth += 1
        elif kind == "HIL_GPS":
            self.gps.append(msg)

    def _boot_check(self) -> None:
        if self.booted_at is None and self.sensors >= self.boot_messages and self.clock >= self.boot_time:
            self.booted_at = self.clock
            self.next_tick = self.clock
            self.events["booted"] = self.clock

    def _board_tick(self) -> None:
        self.clock = self.uptime()
        if self.clock - self.last_heartbeat >= 1.0:
            self.last_heartbeat = self.clock
            self.mav.heartbeat_send(mavlink.MAV_TYPE_QUADROTOR, mavlink.MAV_AUTOPILOT_PX4,
                                    HIL_ENABLED | (ARMED if self.phase != "disarmed" else 0), 0,
                                    mavlink.MAV_STATE_ACTIVE)
        if self.booted_at is None and self.sensors >= self.boot_messages and self.clock >= self.boot_time:
            self.booted_at = self.next_tick = self.clock
            self.events["booted"] = self.clock
        if self.next_tick is not None and self.clock >= self.next_tick:
            self._rate_loop(self.clock)

    # ------------------------------------------------------------------ flight
    def _rate_loop(self, t: float) -> None:
        self.next_tick += self.period
        if self.hitl and self.next_tick < t:  # a late board skips the ticks it missed
            self.next_tick = t + self.period
        controls = self._commander(t)
        mode = CUSTOM_MODE | (ARMED if self.phase not in ("disarmed", "landed") else 0) | \
            (HIL_ENABLED if self.hitl else 0)
        self.mav.hil_actuator_controls_send(round(t * _US), list(controls) + [0.0] * 12, mode,
                                            0 if self.hitl else 1)
        self.answers += 1

    def _commander(self, t: float) -> list:
        est, plan = self.estimator, self.plan
        if self.phase == "disarmed":
            if t - self.booted_at < plan.arm_after:
                return [0.0] * 4
            if not est.valid(t):
                if not self.refusals:
                    self.refusals.append(f"t = {t:.3f} s: arming refused, no valid position estimate")
                return [0.0] * 4
            self.phase, self.armed_at, self.events["armed"] = "takeoff", t, t
            self.home = est.p.copy()
            top = self.home - [0.0, 0.0, plan.altitude]
            self.autopilot = Chapter3Autopilot(point=self.home, yaw=0.0, k1=plan.gains[0], k2=plan.gains[1])
            self.autopilot.reference = PolylinePath([self.home, top], plan.climb_speed, start_time=t)
            self.climbed_at = t + plan.altitude / plan.climb_speed
        if self.phase == "landed":
            return [0.0] * 4
        if self.phase == "takeoff" and t >= self.climbed_at + plan.hover:
            self.phase, self.events["land"] = "landing", t
            top = self.home - [0.0, 0.0, plan.altitude]
            self.autopilot.reference = PolylinePath([top, self.home], plan.descend_speed, start_time=t)
            self.touchdown_at = t + plan.altitude / plan.descend_speed
        if self.phase == "landing" and t >= self.touchdown_at:
            still = abs(est.p[2] - self.home[2]) < 0.02 and np.linalg.norm(est.v) < 0.03
            self.still_since = (self.still_since if self.still_since is not None else t) if still else None
            if self.still_since is not None and t - self.still_since >= plan.landed_for:
                self.phase, self.events["disarmed"] = "landed", t  # land detector, COM_DISARM_LAND
                return [0.0] * 4
        return self.autopilot.controls(t, est.p, est.v, est.q, est.omega)
