"""The MAVLink HIL bridge of the simulated vehicle: the messages it sends for a plant state, on which steps, and
how it takes the autopilot's answers in its two modes (the conventions are PX4's; the file and function each
follows are named where it is used, and docs/how-to/px4-in-the-loop.md tabulates them).

Per exchange at simulated time t (time_usec = t in microseconds, integer, so rates are exact on the grid):

* HEARTBEAT (MAV_TYPE_QUADROTOR, MAV_AUTOPILOT_INVALID: a simulator, not an autopilot) with the first message and
  once per simulated second;
* HIL_SENSOR every exchange: accelerometer, gyroscope, magnetometer, barometer (fmus.models.hil_sensors), with
  fields_updated = SENSOR_FIELDS (accel, gyro, mag, abs_pressure, pressure_alt, temperature; no airspeed);
* HIL_GPS at ``gps_rate`` (when t reaches the next multiple of its period): 3D fix, lat/lon [degE7], alt [mm
  above MSL], eph/epv 0.3 (x100), ground speed, vn/ve/vd [cm/s], course over ground [cdeg] (65535, "unknown",
  while the ground speed rounds to 0 cm/s), 10 satellites, time_usec = UTC [us] (``utc_start`` + t: PX4 copies
  it into sensor_gps.time_utc_usec, SimulatorMavlink::handle_message_hil_gps). Its integer fields are clamped
  to what they can carry (the message's types): vn/ve/vd to int16 (+-327.67 m/s), the ground speed to uint16
  below 65535 (which means "unknown": at most 655.34 m/s), latitude to +-90 deg, longitude to +-180 deg, alt to
  int32 (+-2147 km). A diverging run (say 400 m/s, still below the orchestrator's divergence limit) thus sends
  saturated values instead of failing to pack the message;
* ODOMETRY at ``odometry_rate`` (the Vicon-like pose of the thesis platform, as PX4 takes external vision):
  frame_id MAV_FRAME_LOCAL_NED, position [m], attitude quaternion (w, x, y, z, body FRD to NED), velocity in NED
  (child_frame_id MAV_FRAME_LOCAL_NED) [m/s], body rates [rad/s], covariances unknown (NaN), estimator_type
  VISION by default: PX4 publishes VISION/VIO/NAIVE/UNKNOWN odometry as vehicle_visual_odometry, which EKF2
  fuses, and MOCAP as vehicle_mocap_odometry, which EKF2 does not read (SimulatorMavlink::handle_message_odometry,
  MavlinkReceiver::handle_message_odometry);
* HIL_STATE_QUATERNION (ground truth) at ``ground_truth_rate``, or at the interval the autopilot asks for with
  MAV_CMD_SET_MESSAGE_INTERVAL (PX4 SITL asks for 200 Hz: SimulatorMavlink::request_hil_state_quaternion).

Answers, HIL_ACTUATOR_CONTROLS, are taken in one of two modes (MODES):

* ``lockstep`` (SITL, as Gazebo's mavlink_interface does it, MavlinkInterface::pollForMAVLinkMessages): until the
  first answer the bridge waits at most ``boot_wait`` per exchange (Gazebo not at all: the autopilot boots on the
  sensor time it is sent); from then on each
  exchange waits up to ``timeout`` seconds of wall time for an answer stamped no older than its HIL_SENSOR (PX4
  stamps it with its lockstep clock, the last HIL_SENSOR's time: SimulatorMavlink::actuator_controls_from_outputs);
  older ones are stale and dropped;
* ``free_running`` (HITL, a board on its own clock, stamped with its uptime): each exchange takes what has
  arrived without waiting, applies the newest answer and drops (counts) the older ones; answers not newer than
  the last applied one are stale.

In both, an exchange without a new answer holds the last command (a miss); ``max_missed`` consecutive misses end
the run with a message that says how many answers were stale. Bad controls (NaN, infinite, outside the
control range) end the run naming the message and field, or are clamped and counted (``bad_commands: clamp``).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

from .hil_sensors import (geodetic, magnetic_field, pressure_altitude, rotor_speed, specific_force,
                          standard_atmosphere, throttle)
from .mavlink_link import LinkError, MavlinkLink, parse_connection

#: fields_updated of HIL_SENSOR: bits 0-2 accel, 3-5 gyro, 6-8 mag, 9 abs_pressure, 11 pressure_alt, 12 temperature
SENSOR_FIELDS = 0b1101111111111
ARMED = 128  # MAV_MODE_FLAG_SAFETY_ARMED
SYSTEM_ID, COMPONENT_ID = 1, 51  # the simulator's MAVLink address (PX4 ignores it on the simulator link)
_US = 1_000_000
FLOAT32_MAX = 3.4028234663852886e38  # the largest value of MAVLink's float fields
INT16, INT32 = (-(1 << 15), (1 << 15) - 1), (-(1 << 31), (1 << 31) - 1)
UINT16_KNOWN = (0, (1 << 16) - 2)  # UINT16_MAX is "unknown" in HIL_GPS
COURSE_UNKNOWN = (1 << 16) - 1  # HIL_GPS.cog: PX4 reads 65535 as NaN (SimulatorMavlink::handle_message_hil_gps)
MODES = ("lockstep", "free_running")
BAD_COMMANDS = ("fail", "clamp")
#: MAV_ESTIMATOR_TYPE of ODOMETRY: VISION reaches EKF2 (vehicle_visual_odometry), MOCAP does not
ESTIMATORS = {"vision": 2, "mocap": 6}
CONTROL_LIMITS = {"unit": (0.0, 1.0), "symmetric": (-1.0, 1.0)}
MAV_CMD_SET_MESSAGE_INTERVAL = 511
HIL_STATE_QUATERNION_ID = 115
UTC_2026 = 1767225600.0  # 2026-01-01T00:00:00Z, the default UTC of t = 0 (fixed: same inputs, same bits)
#: MAVLink 2 framing around a payload: 10 header bytes and a 2-byte checksum (unsigned)
MAVLINK2_FRAMING = 12
BITS_PER_BYTE_8N1 = 10  # start bit, 8 data bits, stop bit
#: payload bytes of each message the bridge sends, at their full (untruncated) length
PAYLOAD_BYTES = {"HIL_SENSOR": 65, "HIL_GPS": 39, "ODOMETRY": 233, "HEARTBEAT": 9, "HIL_STATE_QUATERNION": 64}
#: utilisation of a serial link above which the run is refused, and above which it is warned about
LINK_FULL, LINK_BUSY = 1.0, 0.8


def clamped(value: float, limits: tuple) -> int:
    """``value`` rounded to an integer field and clamped to its ``limits`` (lowest, highest); finite values only."""
    return min(max(round(value), limits[0]), limits[1])


def unsendable(named_values) -> str:
    """'' when every (name, value) fits a MAVLink float field, else what is wrong with the first that does not
    (NaN, an infinity or beyond float32): no message can carry such a plant state, the step has to fail."""
    for name, value in named_values:
        x = float(value)
        if not abs(x) <= FLOAT32_MAX:  # NaN compares false
            what = "not finite" if not math.isfinite(x) else "beyond the float32 range of MAVLink's fields"
            return f"{name} = {x!r} is {what}"
    return ""


@dataclass(frozen=True)
class SensorReading:
    """What the HIL_SENSOR of one exchange carries (SI units of the message: m/s^2, rad/s, gauss, hPa, m, degC)."""

    accelerometer: tuple
    gyro: tuple
    magnetometer: tuple
    abs_pressure: float
    pressure_alt: float
    temperature: float


def sensor_reading(eta, omega, acceleration, *, g: float, earth_field, altitude: float) -> SensorReading:
    """The IMU, magnetometer and barometer of a plant state (``altitude`` above MSL [m])."""
    pressure, temperature = standard_atmosphere(altitude)
    return SensorReading(specific_force(eta, acceleration, g), tuple(float(w) for w in omega),
                         magnetic_field(eta, earth_field), pressure, pressure_altitude(pressure), temperature)


def bad_control(controls, control_range: str) -> str:
    """'' when controls[0..3] are finite and within the control range, else what is wrong with the first that
    is not (field named as the message names it, 0-based)."""
    low, high = CONTROL_LIMITS[control_range]
    for i, c in enumerate(controls[:4]):
        x = float(c)
        if not math.isfinite(x):
            return f"controls[{i}] = {x!r} is not finite"
        if not low <= x <= high:
            return f"controls[{i}] = {x!r} is outside [{low:g}, {high:g}] (control_range {control_range})"
    return ""


def clamped_controls(controls, control_range: str) -> list:
    """controls[0..3] forced into the control range: NaN to its low end (motor off), the others to the nearest end."""
    low, high = CONTROL_LIMITS[control_range]
    return [low if c != c else min(max(float(c), low), high) for c in controls[:4]]


def link_load(sensor_rate: float, gps_rate: float, odometry_rate: float, ground_truth_rate: float) -> float:
    """Bytes per second the bridge sends at these rates [Hz] (heartbeat 1 Hz), each message at its full length."""
    rates = {"HIL_SENSOR": sensor_rate, "HIL_GPS": gps_rate, "ODOMETRY": odometry_rate, "HEARTBEAT": 1.0,
             "HIL_STATE_QUATERNION": ground_truth_rate}
    return sum(rate * (PAYLOAD_BYTES[name] + MAVLINK2_FRAMING) for name, rate in rates.items())


def bandwidth(connection: str, baud: int, sensor_rate: float, gps_rate: float, odometry_rate: float,
              ground_truth_rate: float) -> tuple[float, str]:
    """(utilisation, sentence) of the serial link the messages go over: the baud rate of a ``serial:`` connection,
    else ``baud`` (a serial link behind a router); (0, '') when there is no serial link to check."""
    if connection and parse_connection(connection)[0] == "serial":
        baud = parse_connection(connection)[2]
    if baud <= 0:
        return 0.0, ""
    load = link_load(sensor_rate, gps_rate, odometry_rate, ground_truth_rate) * BITS_PER_BYTE_8N1
    parts = [f"HIL_SENSOR {sensor_rate:g} Hz"] + [f"{name} {rate:g} Hz" for name, rate in
                                                   (("HIL_GPS", gps_rate), ("ODOMETRY", odometry_rate),
                                                    ("HIL_STATE_QUATERNION", ground_truth_rate)) if rate > 0]
    return load / baud, (f"the messages ({', '.join(parts)}) need {load / 1000:.0f} kbit/s, "
                         f"{100 * load / baud:.0f} % of the {baud}-baud link (8N1)")


def quaternion_wxyz(eta) -> tuple:
    """Unit quaternion (w, x, y, z) of R = Rz(psi) Ry(theta) Rx(phi) (body FRD to NED), as MAVLink orders it."""
    phi, theta, psi = (0.5 * float(a) for a in eta)
    cr, sr, cp, sp, cy, sy = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta), math.cos(psi), \
        math.sin(psi)
    return (cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy)


class Schedule:
    """Which optional messages are due at time_usec: each at multiples of its period from t = 0 (0 Hz: never)."""

    __slots__ = ("periods", "due")

    def __init__(self, **rates: float):
        self.periods = {name: (round(_US / rate) if rate > 0 else 0) for name, rate in rates.items()}
        self.due = {name: 0 for name in rates}

    def take(self, name: str, time_usec: int) -> bool:
        period = self.periods[name]
        if period == 0 or time_usec < self.due[name]:
            return False
        self.due[name] = (time_usec // period + 1) * period
        return True

    def set_interval(self, name: str, interval_usec: float, time_usec: int) -> None:
        """MAV_CMD_SET_MESSAGE_INTERVAL's param2: > 0 the interval [us], -1 off (0, "default", keeps it)."""
        if interval_usec > 0:
            self.periods[name] = max(round(interval_usec), 1)
            self.due[name] = min(self.due[name], time_usec)
        elif interval_usec < 0:
            self.periods[name] = 0


def message_schedule(gps_rate: float, odometry_rate: float, ground_truth_rate: float = 0.0) -> Schedule:
    """HEARTBEAT at 1 Hz, HIL_GPS, ODOMETRY and HIL_STATE_QUATERNION at their rates [Hz] (0: never), on simulated
    time."""
    return Schedule(heartbeat=1.0, gps=gps_rate, odometry=odometry_rate, ground_truth=ground_truth_rate)


class CommandStats:
    """What the answers were like: how many applied, missed, stale, dropped, clamped, and the age of the command
    the plant held at each exchange (simulated time since the exchange at which it arrived)."""

    __slots__ = ("applied", "missed", "run", "longest_run", "stale", "dropped", "clamped", "exchanges",
                 "age_sum", "age_max", "first_usec", "last_usec", "received_usec", "newest_stale")

    def __init__(self):
        self.applied = self.missed = self.run = self.longest_run = self.stale = self.dropped = self.clamped = 0
        self.exchanges = 0  # exchanges since the first answer
        self.age_sum = self.age_max = 0.0
        self.first_usec = self.last_usec = self.received_usec = None  # first and last applied, its exchange
        self.newest_stale = None  # time_usec of the newest stale answer of the current run of misses

    def hold(self, time_usec: int) -> None:
        self.missed += 1
        self.run += 1
        self.longest_run = max(self.longest_run, self.run)
        self._age(time_usec)

    def take(self, time_usec: int) -> None:
        self.applied += 1
        self.run = 0
        self.newest_stale = None
        if self.first_usec is None:
            self.first_usec = time_usec
        self.last_usec = self.received_usec = time_usec
        self._age(time_usec)

    def _age(self, time_usec: int) -> None:
        if self.received_usec is None:
            return
        age = (time_usec - self.received_usec) / _US
        self.exchanges += 1
        self.age_sum += age
        self.age_max = max(self.age_max, age)

    def rate(self) -> float:
        """Applied commands per second of simulated time since the first one."""
        if self.first_usec is None or self.last_usec == self.first_usec:
            return 0.0
        return (self.applied - 1) * _US / (self.last_usec - self.first_usec)

    def age_mean(self) -> float:
        return self.age_sum / self.exchanges if self.exchanges else 0.0


class HilBridge:
    """Messages and answers of the bridge; ``link`` bound by :meth:`bind` (the FMU does it when initialized, so
    an autopilot can connect before the first step) and opened by :meth:`connect` on the first step."""

    def __init__(self, connection: str, *, g: float = 9.8, earth_field=(0.124, 0.031, 0.555),
                 home=(53.5232, -113.5263, 668.0), timeout: float = 1.0, first_timeout: float = 30.0,
                 rotor_speed_max: float = 1000.0, control_range: str = "unit", idle_throttle: float = 0.0,
                 mode: str = "lockstep", max_missed: int = 10, bad_commands: str = "fail",
                 odometry_estimator: str = "vision", utc_start: float = UTC_2026, boot_wait: float = 0.05):
        self.connection = connection
        self.g, self.earth_field, self.home = float(g), tuple(float(a) for a in earth_field), tuple(home)
        self.timeout, self.first_timeout = float(timeout), float(first_timeout)
        self.rotor_speed_max, self.control_range = float(rotor_speed_max), control_range
        self.idle_throttle = float(idle_throttle)
        self.mode, self.max_missed, self.bad_commands = mode, int(max_missed), bad_commands
        self.boot_wait = float(boot_wait)
        self.estimator = ESTIMATORS[odometry_estimator]
        self.utc_start_usec = round(float(utc_start) * _US)
        self.link: MavlinkLink | None = None
        self.stats = CommandStats()
        self.throttle_now = self.idle()
        self.answered = 0  # HIL_ACTUATOR_CONTROLS applied so far
        self.last_stamp = None  # time_usec of the last applied answer
        self.opened_at = None  # time.monotonic() of the connection
        self.sent_before_answer = 0
        self.inbox: list = []  # messages received and not looked at yet
        self.warnings: list[str] = []  # what the FMU logs as warnings (clamped commands)

    # ------------------------------------------------------------------ actuators
    def idle(self) -> list:
        return [self.idle_throttle] * 4

    def throttles(self, controls, mode: int) -> list:
        """Normalized thrust of rotors 1..4 from an answer (idle while disarmed)."""
        if not mode & ARMED:
            return self.idle()
        return [throttle(float(c), self.control_range) for c in controls[:4]]

    def rotor_speeds(self, throttles) -> list:
        return [rotor_speed(u, self.rotor_speed_max) for u in throttles]

    # ------------------------------------------------------------------ link
    def bind(self) -> None:
        """Listen (tcpin) or bind (udpin) now, so an autopilot started before the run's first step finds us."""
        if self.link is None:
            self.link = MavlinkLink(self.connection, SYSTEM_ID, COMPONENT_ID)
        self.link.bind()

    def connect(self) -> None:
        if self.link is None:
            self.link = MavlinkLink(self.connection, SYSTEM_ID, COMPONENT_ID)
        self.link.open(self.first_timeout)
        self.opened_at = time.monotonic()

    def connected(self) -> bool:
        return self.opened_at is not None

    def close(self) -> None:
        if self.link is not None:
            self.link.close()
            self.link = None
        self.opened_at = None

    # ------------------------------------------------------------------ exchange
    def exchange(self, schedule: "Schedule", time_usec: int, reading: SensorReading, p, v, eta,
                 acceleration) -> list:
        """Send the messages of one exchange, take the answer as the mode says; the rotor throttles to hold."""
        self.send(schedule, time_usec, reading, p, v, eta, acceleration)
        if self.mode == "free_running":
            self._free_running(time_usec)
        elif self.answered == 0:
            self._booting(time_usec)
        else:
            self._lockstep(time_usec)
        return self.throttle_now

    def send(self, schedule: "Schedule", time_usec: int, reading: SensorReading, p, v, eta,
             acceleration=(0.0, 0.0, 0.0)) -> None:
        """The messages of one exchange (see the module docstring), in the order HEARTBEAT, GPS, ODOMETRY,
        HIL_STATE_QUATERNION, SENSOR: the sensor message last, since it is the one an autopilot in lockstep answers
        (PX4 sets its clock from it: SimulatorMavlink::handle_message_hil_sensor). ``schedule`` (see
        :func:`message_schedule`) says which optional ones are due; it is the FMU's state, not the link's."""
        mav = self.link.mav
        d = self.link.dialect
        if schedule.take("heartbeat", time_usec):
            mav.heartbeat_send(d.MAV_TYPE_QUADROTOR, d.MAV_AUTOPILOT_INVALID, 0, 0, d.MAV_STATE_ACTIVE)
        if schedule.take("gps", time_usec):
            lat, lon, alt = geodetic(p, *self.home)
            vn, ve, vd = (clamped(100.0 * float(a), INT16) for a in v)
            speed = clamped(100.0 * math.hypot(float(v[0]), float(v[1])), UINT16_KNOWN)
            cog = round(math.degrees(math.atan2(float(v[1]), float(v[0]))) * 100.0) % 36000 if speed else \
                COURSE_UNKNOWN
            mav.hil_gps_send(self.utc_start_usec + time_usec, d.GPS_FIX_TYPE_3D_FIX,
                             clamped(lat * 1e7, (-900_000_000, 900_000_000)),
                             clamped(lon * 1e7, (-1_800_000_000, 1_800_000_000)), clamped(alt * 1e3, INT32),
                             30, 30, speed, vn, ve, vd, cog, 10)
        if schedule.take("odometry", time_usec):
            nan = float("nan")
            mav.odometry_send(time_usec, d.MAV_FRAME_LOCAL_NED, d.MAV_FRAME_LOCAL_NED, *map(float, p),
                              quaternion_wxyz(eta), *map(float, v), *reading.gyro, [nan] + [0.0] * 20,
                              [nan] + [0.0] * 20, 0, self.estimator, 100)
        if schedule.take("ground_truth", time_usec):
            lat, lon, alt = geodetic(p, *self.home)
            mav.hil_state_quaternion_send(
                time_usec, quaternion_wxyz(eta), *reading.gyro, clamped(lat * 1e7, (-900_000_000, 900_000_000)),
                clamped(lon * 1e7, (-1_800_000_000, 1_800_000_000)), clamped(alt * 1e3, INT32),
                *(clamped(100.0 * float(a), INT16) for a in v), 0, 0,
                *(clamped(1000.0 * float(a) / 9.80665, INT16) for a in acceleration))  # mG, NED
        a, w, m = reading.accelerometer, reading.gyro, reading.magnetometer
        mav.hil_sensor_send(time_usec, *a, *w, *m, reading.abs_pressure, 0.0, reading.pressure_alt,
                            reading.temperature, SENSOR_FIELDS, 0)
        self._schedule = schedule

    # ------------------------------------------------------------------ answers
    def _messages(self, deadline: float) -> list:
        if self.inbox:
            messages, self.inbox = self.inbox, []
            return messages
        return self.link.receive(deadline)

    def _answers(self, messages, time_usec: int) -> list:
        """The HIL_ACTUATOR_CONTROLS among ``messages``; a MAV_CMD_SET_MESSAGE_INTERVAL for the ground truth is
        obeyed on the way (PX4 SITL sends one when it connects)."""
        answers = []
        for msg in messages:
            kind = msg.get_type()
            if kind == "HIL_ACTUATOR_CONTROLS":
                answers.append(msg)
            elif kind == "COMMAND_LONG" and msg.command == MAV_CMD_SET_MESSAGE_INTERVAL \
                    and round(msg.param1) == HIL_STATE_QUATERNION_ID and math.isfinite(msg.param2):
                self._schedule.set_interval("ground_truth", msg.param2, time_usec)
        return answers

    def _booting(self, time_usec: int) -> None:
        """Lockstep before the first answer: wait at most ``boot_wait`` for it (stale ones dropped as after it),
        then go on holding idle (Gazebo
        does not wait at all until received_first_actuator_: an autopilot needs sensor time to boot); fail after
        ``first_timeout`` seconds of wall time since connecting. An autopilot that answers at once is in lockstep
        from the first exchange on."""
        self.sent_before_answer += 1
        deadline = time.monotonic() + self.boot_wait
        while True:
            messages = self._messages(deadline)
            if not messages:
                break
            if self._take_answer(messages, time_usec):
                return
        if time.monotonic() - self.opened_at > self.first_timeout:
            raise LinkError(f"no HIL_ACTUATOR_CONTROLS from the autopilot at {self.connection} within "
                            f"{self.first_timeout:g} s of wall time (connect_timeout) after connecting: "
                            f"{self.sent_before_answer} HIL_SENSOR messages sent, up to t = {time_usec / _US:.6g} s, "
                            "none answered (first answer; has the autopilot booted?)")

    def _lockstep(self, time_usec: int) -> None:
        deadline = time.monotonic() + self.timeout
        while True:
            messages = self._messages(deadline)
            if not messages:
                self._miss(time_usec, f"within {self.timeout:g} s of wall time (answer to the HIL_SENSOR of "
                                      f"t = {time_usec / _US:.6g} s)")
                return
            if self._take_answer(messages, time_usec):
                return

    def _take_answer(self, messages, time_usec: int) -> bool:
        """Apply the first answer among ``messages`` stamped no older than the HIL_SENSOR of time_usec (older
        ones are stale: answers to earlier exchanges); the messages after it wait for the next exchange."""
        for i, msg in enumerate(messages):
            if not self._answers([msg], time_usec):
                continue
            if msg.time_usec < time_usec:
                self._stale(msg)
                continue
            self.inbox = messages[i + 1:]
            self._apply(msg, time_usec)
            return True
        return False

    def _free_running(self, time_usec: int) -> None:
        answers = self._answers(self.inbox + self.link.drain(), time_usec)
        self.inbox = []
        fresh = []
        for msg in answers:
            if self.last_stamp is not None and msg.time_usec <= self.last_stamp:
                self._stale(msg)
            else:
                fresh.append(msg)
        if fresh:
            newest = max(fresh, key=lambda m: m.time_usec)
            self.stats.dropped += len(fresh) - 1
            self._apply(newest, time_usec)
        elif self.answered:
            self._miss(time_usec, f"in the exchange at t = {time_usec / _US:.6g} s (free_running: the newest "
                                  "answer is taken without waiting; is the run paced with --realtime?)")
        elif time.monotonic() - self.opened_at > self.first_timeout:
            raise LinkError(f"no HIL_ACTUATOR_CONTROLS from the autopilot at {self.connection} within "
                            f"{self.first_timeout:g} s of wall time (connect_timeout) after connecting (first "
                            "answer; is the board in HITL mode, SYS_HITL = 1?)")

    def _stale(self, msg) -> None:
        self.stats.stale += 1
        stale = self.stats.newest_stale
        self.stats.newest_stale = msg.time_usec if stale is None else max(stale, msg.time_usec)

    def _miss(self, time_usec: int, how: str) -> None:
        self.stats.hold(time_usec)
        if self.stats.run < self.max_missed:
            return
        stale = self.stats.newest_stale
        stale_text = "" if stale is None else \
            f"; answers did come but were stale (the newest stamped time_usec = {stale}, " + (
                f"older than the HIL_SENSOR of time_usec = {time_usec})" if self.mode == "lockstep" else
                f"not newer than the last applied one, {self.last_stamp})")
        raise LinkError(f"no HIL_ACTUATOR_CONTROLS from the autopilot at {self.connection} {how}: "
                        f"{self.stats.run} consecutive HIL_SENSOR messages without a new answer "
                        f"(max_missed = {self.max_missed}; the last command was held){stale_text}")

    def _apply(self, msg, time_usec: int) -> None:
        if self.mode == "lockstep" and self.answered == 0 and msg.time_usec > time_usec:
            raise LinkError(f"the autopilot at {self.connection} answered with time_usec = {msg.time_usec}, ahead "
                            f"of the simulation's HIL_SENSOR of time_usec = {time_usec}: its clock is not this "
                            "run's. A PX4 SITL left running from an earlier run? Its lockstep clock cannot go back: "
                            "restart it for each run. A board on its own clock (HITL)? Use mode: free_running "
                            "with --realtime")
        controls = list(msg.controls[:4])
        if msg.mode & ARMED:
            reason = bad_control(controls, self.control_range)
            if reason:
                if self.bad_commands == "fail":
                    raise LinkError(f"HIL_ACTUATOR_CONTROLS (time_usec = {msg.time_usec}) answering the HIL_SENSOR "
                                    f"of t = {time_usec / _US:.6g} s: {reason} (set bad_commands: clamp to clamp "
                                    "such controls instead)")
                self.stats.clamped += 1
                if self.stats.clamped == 1:
                    self.warnings.append(f"HIL_ACTUATOR_CONTROLS at t = {time_usec / _US:.6g} s: {reason}: "
                                         "clamped (bad_commands: clamp; summary.json counts them)")
                controls = clamped_controls(controls, self.control_range)
        self.answered += 1
        self.last_stamp = msg.time_usec
        self.stats.take(time_usec)
        self.throttle_now = self.throttles(controls, msg.mode)
