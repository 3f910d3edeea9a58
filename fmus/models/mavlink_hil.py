"""The MAVLink HIL bridge of the simulated vehicle: the messages it sends for a plant state, on which steps, and
the lockstep exchange with the autopilot (PX4's simulator interface: the simulation waits for the
HIL_ACTUATOR_CONTROLS that answers each HIL_SENSOR).

Per exchange at simulated time t (time_usec = t in microseconds, integer, so rates are exact on the grid):

* HEARTBEAT (MAV_TYPE_QUADROTOR, MAV_AUTOPILOT_INVALID: a simulator, not an autopilot) with the first message and
  once per simulated second;
* HIL_SENSOR every exchange: accelerometer, gyroscope, magnetometer, barometer (fmus.models.hil_sensors), with
  fields_updated = SENSOR_FIELDS (accel, gyro, mag, abs_pressure, pressure_alt, temperature; no airspeed);
* HIL_GPS at ``gps_rate`` (when t reaches the next multiple of its period): 3D fix, lat/lon [degE7], alt [mm
  above MSL], eph/epv 0.3 (x100), ground speed, vn/ve/vd [cm/s], course over ground [cdeg], 10 satellites.
  Its integer fields are clamped to what they can carry (the message's types): vn/ve/vd to int16 (+-327.67 m/s),
  the ground speed to uint16 below 65535 (which means "unknown": at most 655.34 m/s), latitude to +-90 deg,
  longitude to +-180 deg, alt to int32 (+-2147 km). A diverging run (say 400 m/s, still below the
  orchestrator's divergence limit) thus sends saturated values instead of failing to pack the message;
* ODOMETRY at ``odometry_rate`` (the Vicon-like pose of the thesis platform, as PX4 takes external vision):
  frame_id MAV_FRAME_LOCAL_NED, position [m], attitude quaternion (w, x, y, z, body FRD to NED), velocity in NED
  (child_frame_id MAV_FRAME_LOCAL_NED) [m/s], body rates [rad/s], covariances unknown (NaN), estimator MOCAP.

Then it waits, at most ``timeout`` seconds of wall time (``first_timeout`` for the first answer, to let an
autopilot boot), for an HIL_ACTUATOR_CONTROLS whose time_usec is not older than the HIL_SENSOR's: older ones
answered earlier sensors and are skipped. Its controls[0..3] become the rotor commands (hil_sensors: rotor i =
controls[i-1], thrust linear in the normalized command); while its mode lacks MAV_MODE_FLAG_SAFETY_ARMED the rotors
get ``idle_throttle``, as they do before the first answer.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

from .hil_sensors import (geodetic, magnetic_field, pressure_altitude, rotor_speed, specific_force,
                          standard_atmosphere, throttle)
from .mavlink_link import LinkError, MavlinkLink

#: fields_updated of HIL_SENSOR: bits 0-2 accel, 3-5 gyro, 6-8 mag, 9 abs_pressure, 11 pressure_alt, 12 temperature
SENSOR_FIELDS = 0b1101111111111
ARMED = 128  # MAV_MODE_FLAG_SAFETY_ARMED
SYSTEM_ID, COMPONENT_ID = 1, 51  # the simulator's MAVLink address (PX4 ignores it on the simulator link)
_US = 1_000_000
FLOAT32_MAX = 3.4028234663852886e38  # the largest value of MAVLink's float fields
INT16, INT32 = (-(1 << 15), (1 << 15) - 1), (-(1 << 31), (1 << 31) - 1)
UINT16_KNOWN = (0, (1 << 16) - 2)  # UINT16_MAX is "unknown" in HIL_GPS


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


def message_schedule(gps_rate: float, odometry_rate: float) -> Schedule:
    """HEARTBEAT at 1 Hz, HIL_GPS and ODOMETRY at their rates [Hz] (0: never), on simulated time."""
    return Schedule(heartbeat=1.0, gps=gps_rate, odometry=odometry_rate)


class HilBridge:
    """Messages and lockstep of the bridge; ``link`` None until :meth:`connect` (the FMU connects on its first
    step, so nothing waits in Initialization Mode)."""

    def __init__(self, connection: str, *, g: float = 9.8, earth_field=(0.124, 0.031, 0.555),
                 home=(53.5232, -113.5263, 668.0), timeout: float = 1.0, first_timeout: float = 30.0,
                 rotor_speed_max: float = 1000.0, control_range: str = "unit", idle_throttle: float = 0.0):
        self.connection = connection
        self.g, self.earth_field, self.home = float(g), tuple(float(a) for a in earth_field), tuple(home)
        self.timeout, self.first_timeout = float(timeout), float(first_timeout)
        self.rotor_speed_max, self.control_range = float(rotor_speed_max), control_range
        self.idle_throttle = float(idle_throttle)
        self.link: MavlinkLink | None = None
        self.answered = 0  # HIL_ACTUATOR_CONTROLS taken so far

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

    # ------------------------------------------------------------------ exchange
    def connect(self) -> None:
        self.link = MavlinkLink(self.connection, SYSTEM_ID, COMPONENT_ID)
        self.link.open(self.first_timeout)

    def close(self) -> None:
        if self.link is not None:
            self.link.close()
            self.link = None

    def send(self, schedule: "Schedule", time_usec: int, reading: SensorReading, p, v, eta) -> None:
        """The messages of one exchange (see the module docstring), in the order HEARTBEAT, GPS, ODOMETRY, SENSOR:
        the sensor message last, since it is the one an autopilot in lockstep answers. ``schedule`` (see
        :func:`message_schedule`) says which optional ones are due; it is the FMU's state, not the link's."""
        mav = self.link.mav
        d = self.link.dialect
        if schedule.take("heartbeat", time_usec):
            mav.heartbeat_send(d.MAV_TYPE_QUADROTOR, d.MAV_AUTOPILOT_INVALID, 0, 0, d.MAV_STATE_ACTIVE)
        if schedule.take("gps", time_usec):
            lat, lon, alt = geodetic(p, *self.home)
            vn, ve, vd = (clamped(100.0 * float(a), INT16) for a in v)
            speed = clamped(100.0 * math.hypot(float(v[0]), float(v[1])), UINT16_KNOWN)
            cog = round(math.degrees(math.atan2(float(v[1]), float(v[0]))) * 100.0) % 36000
            mav.hil_gps_send(time_usec, d.GPS_FIX_TYPE_3D_FIX, clamped(lat * 1e7, (-900_000_000, 900_000_000)),
                             clamped(lon * 1e7, (-1_800_000_000, 1_800_000_000)), clamped(alt * 1e3, INT32),
                             30, 30, speed, vn, ve, vd, cog, 10)
        if schedule.take("odometry", time_usec):
            nan = float("nan")
            mav.odometry_send(time_usec, d.MAV_FRAME_LOCAL_NED, d.MAV_FRAME_LOCAL_NED, *map(float, p),
                              quaternion_wxyz(eta), *map(float, v), *reading.gyro, [nan] + [0.0] * 20,
                              [nan] + [0.0] * 20, 0, d.MAV_ESTIMATOR_TYPE_MOCAP, 100)
        a, w, m = reading.accelerometer, reading.gyro, reading.magnetometer
        mav.hil_sensor_send(time_usec, *a, *w, *m, reading.abs_pressure, 0.0, reading.pressure_alt,
                            reading.temperature, SENSOR_FIELDS, 0)

    def answer(self, time_usec: int) -> list:
        """Wait for the HIL_ACTUATOR_CONTROLS answering the sensor message of time_usec; its rotor throttles."""
        timeout = self.timeout if self.answered else self.first_timeout
        deadline = time.monotonic() + timeout
        while True:
            messages = self.link.receive(deadline)
            if not messages:
                what = "answer" if self.answered else "first answer"
                raise LinkError(f"no HIL_ACTUATOR_CONTROLS from the autopilot at {self.connection} within "
                                f"{timeout:g} s of wall time ({what} to the HIL_SENSOR of t = {time_usec / _US:.6g} s)")
            for msg in messages:
                if msg.get_type() == "HIL_ACTUATOR_CONTROLS" and msg.time_usec >= time_usec:
                    self.answered += 1
                    return self.throttles(msg.controls, msg.mode)

