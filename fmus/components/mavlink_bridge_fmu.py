"""FMU shell of the MAVLink HIL bridge (fmus.models.mavlink_hil, hil_sensors, mavlink_link)."""
import numpy as np
from pythonfmu.enums import Fmi2Status

from fmus.models.hil_sensors import CONTROL_RANGES, Imu
from fmus.models.mavlink_hil import (BAD_COMMANDS, ESTIMATORS, LINK_BUSY, LINK_FULL, MODES, UTC_2026, HilBridge,
                                     bandwidth, message_schedule, sensor_reading, unsendable)
from fmus.models.mavlink_link import WAIT_MAX_S, LinkError, load_dialect, parse_connection
from fmus.shell import FmuShell, ParameterError, UsageError

_US = 1_000_000
#: outputs saying how the answers went (summary.json's "hil" entry reads them at the end of the run)
STATISTICS = (("commands_applied", "HIL_ACTUATOR_CONTROLS applied", None),
              ("command_rate", "applied answers per second of simulated time since the first", "Hz"),
              ("command_age", "simulated time since the held command arrived [s]", "s"),
              ("command_age_mean", "mean command_age over the exchanges since the first answer [s]", "s"),
              ("command_age_max", "largest command_age [s]", "s"),
              ("answers_missed", "exchanges without a new answer (the last command held)", None),
              ("longest_hold", "most consecutive exchanges without a new answer", None),
              ("answers_stale", "answers older than the sensor message (lockstep) or the last applied (free_running)",
               None),
              ("answers_dropped", "answers superseded by a newer one in the same exchange (free_running)", None),
              ("commands_clamped", "answers with bad controls clamped (bad_commands: clamp)", None))


class MavlinkBridge(FmuShell):
    """The simulated vehicle's side of a MAVLink HIL link (PX4's simulator interface), in lockstep (SITL) or
    free-running (HITL, a board on its own clock).

    Inputs are the QuadrotorPlant's outputs p, v, eta, omega; outputs are its rotor_speed_cmd (plant input_mode
    rotor_speeds), what the sensor messages carried and how the answers went. Each step from t to t + h sends the
    messages of the plant state it was given (under Gauss-Seidel the state at t + h, the plant being stepped
    first) stamped time_usec = (t + h) 1e6, takes the autopilot's HIL_ACTUATOR_CONTROLS as ``mode`` says
    (fmus.models.mavlink_hil) and outputs its rotor speeds, which the plant then holds over its next step. The
    port is bound (tcpin, udpin) when the FMU is initialized, so an autopilot may connect before the first step;
    the connection is accepted at the first step. ``connection`` empty: no autopilot, the sensor outputs only,
    rotors at idle_throttle. Restoring an FMU state does not rewind the autopilot.
    """

    description = "MAVLink HIL bridge: HIL_SENSOR/HIL_GPS/ODOMETRY out, HIL_ACTUATOR_CONTROLS in, lockstep or " \
                  "free-running (PX4 SITL/HITL)"
    default_step = 0.001

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_parameter("connection", "", "tcpin:HOST:PORT | tcp:HOST:PORT | udpout:HOST:PORT | udpin:HOST:PORT "
                           "| serial:DEVICE:BAUD (PX4 SITL: tcpin:0.0.0.0:4560); empty: no autopilot")
        self.add_parameter("mode", "lockstep", "lockstep: wait for each answer (SITL); free_running: take the "
                           "newest answer without waiting (HITL, with --realtime)", allowed=MODES)
        self.add_parameter("boot_wait", 0.05, "lockstep: wall-clock wait for an answer to each exchange before the "
                           "first one (the autopilot boots on the sensor time it is sent meanwhile) [s]", unit="s",
                           min=0.0, max=WAIT_MAX_S)
        self.add_parameter("max_missed", 10, "consecutive exchanges without a new answer (the last command held) "
                           "that end the run", min=1)
        self.add_parameter("bad_commands", "fail", "fail: a NaN, infinite or out-of-range control ends the run; "
                           "clamp: clamp it and count it", allowed=BAD_COMMANDS)
        self.add_parameter("odometry_estimator", "vision", "ODOMETRY estimator_type: vision (EKF2 fuses it as "
                           "external vision) or mocap (PX4 publishes it where EKF2 does not read)",
                           allowed=tuple(ESTIMATORS))
        self.add_parameter("ground_truth_rate", 0.0, "HIL_STATE_QUATERNION rate [Hz]; 0 = only if the autopilot "
                           "asks (MAV_CMD_SET_MESSAGE_INTERVAL)", unit="Hz", min=0.0)
        self.add_parameter("utc_start", UTC_2026, "UTC of t = 0 [s since 1970] for HIL_GPS.time_usec", unit="s",
                           min=0.0)
        self.add_parameter("baud", 0, "baud rate of a serial link behind the connection (e.g. mavlink-router to a "
                           "board) to check the rates against; 0: none (serial: connections name theirs)", min=0)
        # at most WAIT_MAX_S: select() takes no wait beyond a C long's milliseconds (1e300 s was an OverflowError)
        self.add_parameter("timeout", 1.0, "wall-clock wait for each answer [s]", unit="s", min=0.0,
                           exclusive_min=True, max=WAIT_MAX_S)
        self.add_parameter("connect_timeout", 30.0, "wall-clock wait for the connection and the first answer [s]",
                           unit="s", min=0.0, exclusive_min=True, max=WAIT_MAX_S)
        self.add_parameter("g", 9.8, "gravity in the specific force [m/s^2]", unit="m/s2", min=0.0)
        self.add_array_parameter("earth_field", np.array([0.124, 0.031, 0.555]),
                                 "earth magnetic field (north, east, down) [gauss]; default about Edmonton (ANCL)")
        self.add_parameter("home_latitude", 53.5232, "latitude of p = 0 [deg]", min=-89.0, max=89.0)
        self.add_parameter("home_longitude", -113.5263, "longitude of p = 0 [deg]", min=-180.0, max=180.0)
        self.add_parameter("home_altitude", 668.0, "altitude of p = 0 above mean sea level [m]", unit="m")
        self.add_parameter("gps_rate", 10.0, "HIL_GPS rate [Hz]; 0 = none", unit="Hz", min=0.0)
        self.add_parameter("odometry_rate", 0.0, "ODOMETRY (Vicon-like pose and velocity) rate [Hz]; 0 = none",
                           unit="Hz", min=0.0)
        self.add_parameter("rotor_speed_max", 1000.0, "rotor speed at full command: Omega = Omega_max sqrt(u) [rad/s]",
                           unit="rad/s", min=0.0, exclusive_min=True)
        self.add_parameter("control_range", "unit", "unit: motor controls 0..1; symmetric: -1..1 (u = (c + 1) / 2)",
                           allowed=CONTROL_RANGES)
        self.add_parameter("idle_throttle", 0.0, "normalized thrust per rotor before the first answer and while "
                           "the autopilot is disarmed", min=0.0, max=1.0)
        self.add_vector_input("p", 3, "position in N (NED) [m]", unit="m")
        self.add_vector_input("v", 3, "velocity in N [m/s]", unit="m/s")
        self.add_vector_input("eta", 3, "roll, pitch, yaw [rad]", unit="rad")
        self.add_vector_input("omega", 3, "body rates (FRD) [rad/s]", unit="rad/s")
        self.add_vector_output("rotor_speed_cmd", 4, "rotor speeds of the last answer [rad/s]", depends_on=None,
                               unit="rad/s")
        self.add_vector_output("throttle", 4, "normalized thrust per rotor of the last answer", depends_on=None)
        self.add_vector_output("accelerometer", 3, "HIL_SENSOR specific force, body FRD [m/s^2]", depends_on=None,
                               unit="m/s2")
        self.add_vector_output("gyro", 3, "HIL_SENSOR body rates, FRD [rad/s]", depends_on=None, unit="rad/s")
        self.add_vector_output("magnetometer", 3, "HIL_SENSOR magnetic field, body FRD [gauss]", depends_on=None)
        self.add_output("abs_pressure", "HIL_SENSOR static pressure [hPa]", depends_on=None)
        self.add_output("pressure_alt", "HIL_SENSOR pressure altitude [m]", depends_on=None, unit="m")
        for name, what, unit in STATISTICS:
            self.add_output(name, what, depends_on=None, unit=unit)
        self.hidden_state = ("imu", "schedule")
        self.bridge = self.imu = self.schedule = None
        self.failure = ""

    def initialize(self):
        self.close_link()
        self.failure = ""
        if self.connection:
            try:
                parse_connection(self.connection)
                load_dialect()
            except (ValueError, LinkError) as exc:
                raise ParameterError("connection", self.connection, str(exc)) from None
        home = (self.home_latitude, self.home_longitude, self.home_altitude)
        self.bridge = HilBridge(self.connection, g=self.g, earth_field=self.earth_field, home=home,
                                timeout=self.timeout, first_timeout=self.connect_timeout,
                                rotor_speed_max=self.rotor_speed_max, control_range=self.control_range,
                                idle_throttle=self.idle_throttle, mode=self.mode, max_missed=self.max_missed,
                                bad_commands=self.bad_commands, odometry_estimator=self.odometry_estimator,
                                utc_start=self.utc_start, boot_wait=self.boot_wait)
        self.schedule = message_schedule(self.gps_rate, self.odometry_rate, self.ground_truth_rate)
        if self.connection:
            try:
                self.bridge.bind()
            except LinkError as exc:
                raise ParameterError("connection", self.connection, str(exc)) from None
        self.imu = Imu(self.g, self.v)
        if not self.connection:
            self.log("MavlinkBridge: no connection set: sensor outputs only, the rotors hold idle_throttle",
                     Fmi2Status.warning)
        self._set_rotors(self.bridge.idle())
        self._set_sensors(self.imu.acceleration(self.v, None))

    def step(self, current_time, step_size):
        acceleration = self.imu.acceleration(self.v, step_size)
        reading = self._set_sensors(acceleration)
        if not self.connection:
            return
        if self.failure:
            raise UsageError(self.failure)
        reason = unsendable(self._named_inputs_and_acceleration(reading))
        if reason:
            raise UsageError(f"{reason}: no MAVLink message can carry this plant state (has the run diverged?)")
        time_usec = round((current_time + step_size) * _US)
        try:
            if not self.bridge.connected():
                self._check_bandwidth(step_size)  # the step is the sensor rate: known from the first step on
                self.bridge.connect()
            self._set_rotors(self.bridge.exchange(self.schedule, time_usec, reading, self.p, self.v, self.eta,
                                                  acceleration))
            self._set_statistics(time_usec)
            while self.bridge.warnings:
                self.log("MavlinkBridge: " + self.bridge.warnings.pop(0), Fmi2Status.warning)
        except LinkError as exc:
            self._set_statistics(time_usec)
            self.close_link()  # the peer sees the end of the run
            self.failure = str(exc)  # and a later step fails at once instead of connecting again
            raise UsageError(self.failure) from None

    def terminate(self):
        self.close_link()
        return super().terminate()

    def close_link(self):
        if self.bridge is not None:
            self.bridge.close()

    def _check_bandwidth(self, step_size):
        """Refuse rates a serial link cannot carry, warn when they fill most of it (at the first step, before
        anything is sent)."""
        used, text = bandwidth(self.connection, int(self.baud), 1.0 / step_size, self.gps_rate, self.odometry_rate,
                               self.ground_truth_rate)
        if used > LINK_FULL:
            name = "connection" if self.connection.startswith("serial:") else "baud"
            raise UsageError(f"parameter {name} = {getattr(self, name)!r}: {text}: the link cannot carry them "
                             "(lower odometry_rate or gps_rate, give the bridge a longer step, or use a faster link)")
        if used > LINK_BUSY:
            self.log(f"MavlinkBridge: {text}: little room is left for the answers and the ground station",
                     Fmi2Status.warning)

    def _set_statistics(self, time_usec):
        stats = self.bridge.stats
        age = 0.0 if stats.received_usec is None else (time_usec - stats.received_usec) / _US
        values = (stats.applied, stats.rate(), age, stats.age_mean(), stats.age_max, stats.missed,
                  stats.longest_run, stats.stale, stats.dropped, stats.clamped)
        for (name, _, _), value in zip(STATISTICS, values):
            setattr(self, name, float(value))

    def _named_inputs_and_acceleration(self, reading):
        """(name, value) of what the messages carry as floats: the inputs (FMI names, 1-based) and the
        accelerometer, derived from v's change over the step."""
        for name in ("p", "v", "eta", "omega"):
            yield from ((f"input {name}[{i + 1}]", x) for i, x in enumerate(getattr(self, name)))
        yield from ((f"accelerometer[{i + 1}] (from v's change over the step)", x)
                    for i, x in enumerate(reading.accelerometer))

    def _set_rotors(self, throttles):
        speeds = self.bridge.rotor_speeds(throttles)
        for i in range(4):
            self.throttle[i], self.rotor_speed_cmd[i] = throttles[i], speeds[i]

    def _set_sensors(self, acceleration):
        reading = sensor_reading(self.eta, self.omega, acceleration, g=self.g, earth_field=self.earth_field,
                                 altitude=self.home_altitude - float(self.p[2]))
        self.accelerometer[:] = reading.accelerometer
        self.gyro[:] = reading.gyro
        self.magnetometer[:] = reading.magnetometer
        self.abs_pressure, self.pressure_alt = reading.abs_pressure, reading.pressure_alt
        return reading
