"""What a flight controller's sensors read on the simulated vehicle, in the units and frames of the MAVLink
common dialect's HIL messages, and the mapping of its motor outputs back to rotor speeds.

Frames. The thesis' navigation frame N is north-east-down (n3 down) and its body frame B is forward-right-down
(b1 midway between the arms of rotors 1 and 3, b3 down; Section 2.1.1), which are MAVLink's NED and body FRD:
no axis is flipped, only units change. R = Rz(psi) Ry(theta) Rx(phi) maps B to N.

* accelerometer: specific force f^b = R^T (a^n - g n3) [m/s^2] (what an accelerometer at the centre of mass
  measures: at rest and level (0, 0, -g)); a^n is the velocity's change over the last step (see IMU).
* gyroscope: omega^b [rad/s], the plant's body rates as they are.
* magnetometer: a fixed earth field m^n [gauss] (north, east, down) rotated into the body, R^T m^n.
* barometer: the International Standard Atmosphere's troposphere at the altitude above mean sea level
  h = home_altitude - p3 (p3 is down): p = 1013.25 (1 - L h / T0)^(g0 M / (R L)) hPa, T = T0 - L h.
* GPS: latitude/longitude of the NED position on a sphere of radius 6378137 m about the home position
  (flat-earth offsets, exact enough for the metres a hover moves: 1e-7 degree is 1.1 cm), altitude above mean
  sea level, NED velocity.

Actuators. Rotor i of the thesis (2.7) sits at front-right (1), rear-left (2), front-left (3), rear-right (4):
PX4's quad-x numbering, so controls[i-1] drives rotor i. A control c_i is a normalized thrust u_i in [0, 1]
(control_range ``unit``; ``symmetric`` reads PX4's older -1..1 motor outputs as u = (c + 1) / 2), clamped to
[0, 1], and f_i = u_i c_f Omega_max^2, so Omega_i = Omega_max sqrt(u_i): thrust linear in the command, PX4's
default THR_MDL_FAC = 0.
"""
from __future__ import annotations

import math

# International Standard Atmosphere, troposphere (ISO 2533)
SEA_LEVEL_PRESSURE_HPA = 1013.25
SEA_LEVEL_TEMPERATURE_K = 288.15
LAPSE_RATE_K_PER_M = 0.0065
_ISA_EXPONENT = 9.80665 * 0.0289644 / (8.3144598 * LAPSE_RATE_K_PER_M)  # g0 M / (R L) = 5.2559
EARTH_RADIUS_M = 6378137.0  # WGS-84 equatorial radius, for the flat-earth offsets of the GPS position
CONTROL_RANGES = ("unit", "symmetric")


def rotation_zyx_floats(phi: float, theta: float, psi: float) -> tuple:
    """R = Rz(psi) Ry(theta) Rx(phi), body to N (Section 2.1.2), as three row tuples."""
    cf, sf, ct, st, cp, sp = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta), math.cos(psi), \
        math.sin(psi)
    return ((ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp),
            (ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp),
            (-st, sf * ct, cf * ct))


def to_body(r: tuple, x) -> tuple:
    """R^T x: a vector of N in body coordinates."""
    return tuple(r[0][i] * x[0] + r[1][i] * x[1] + r[2][i] * x[2] for i in range(3))


def specific_force(eta, acceleration, g: float) -> tuple:
    """f^b = R^T (a^n - g n3) [m/s^2]: the accelerometer reading, n3 down (so level at rest: (0, 0, -g))."""
    r = rotation_zyx_floats(*eta)
    return to_body(r, (acceleration[0], acceleration[1], acceleration[2] - g))


def magnetic_field(eta, earth_field) -> tuple:
    """R^T m^n [gauss]: the earth field (north, east, down) in the body frame."""
    return to_body(rotation_zyx_floats(*eta), earth_field)


def standard_atmosphere(altitude: float) -> tuple[float, float]:
    """(pressure [hPa], temperature [degC]) at ``altitude`` [m] above mean sea level, ISA troposphere."""
    # the formula reaches 0 K at 44.3 km; above, a negative base to a fractional power would be a complex number:
    # the barometer of a vehicle that climbed there (a diverging run) reads 0 hPa instead
    temperature = max(SEA_LEVEL_TEMPERATURE_K - LAPSE_RATE_K_PER_M * altitude, 0.0)
    pressure = SEA_LEVEL_PRESSURE_HPA * (temperature / SEA_LEVEL_TEMPERATURE_K) ** _ISA_EXPONENT
    return pressure, temperature - 273.15


def pressure_altitude(pressure_hpa: float) -> float:
    """The inverse of :func:`standard_atmosphere`: altitude [m] of a pressure [hPa]."""
    ratio = (pressure_hpa / SEA_LEVEL_PRESSURE_HPA) ** (1.0 / _ISA_EXPONENT)
    return SEA_LEVEL_TEMPERATURE_K * (1.0 - ratio) / LAPSE_RATE_K_PER_M


def geodetic(p, home_latitude: float, home_longitude: float, home_altitude: float) -> tuple[float, float, float]:
    """(latitude [deg], longitude [deg], altitude above MSL [m]) of the NED position p [m] from the home."""
    lat0 = math.radians(home_latitude)
    latitude = home_latitude + math.degrees(p[0] / EARTH_RADIUS_M)
    longitude = home_longitude + math.degrees(p[1] / (EARTH_RADIUS_M * math.cos(lat0)))
    return latitude, longitude, home_altitude - p[2]


def local_position(latitude: float, longitude: float, altitude: float, home_latitude: float,
                   home_longitude: float, home_altitude: float) -> tuple[float, float, float]:
    """The inverse of :func:`geodetic`: NED position [m] of a geodetic one."""
    lat0 = math.radians(home_latitude)
    return (math.radians(latitude - home_latitude) * EARTH_RADIUS_M,
            math.radians(longitude - home_longitude) * EARTH_RADIUS_M * math.cos(lat0),
            home_altitude - altitude)


def throttle(control: float, control_range: str) -> float:
    """Normalized thrust u in [0, 1] of one motor control (see the module docstring); NaN gives 0."""
    u = (control + 1.0) * 0.5 if control_range == "symmetric" else control
    return min(max(u, 0.0), 1.0) if u == u else 0.0


def rotor_speed(u: float, speed_max: float) -> float:
    """Omega = Omega_max sqrt(u): f = c_f Omega^2 = u c_f Omega_max^2, thrust linear in u."""
    return speed_max * math.sqrt(u)


def throttle_for_thrust(thrust: float, thrust_coefficient: float, speed_max: float) -> float:
    """u of a rotor thrust f [N]: f / (c_f Omega_max^2) (the inverse of :func:`rotor_speed` with f = c_f Omega^2)."""
    return thrust / (thrust_coefficient * speed_max * speed_max)


class Imu:
    """Accelerometer and gyroscope from the plant's outputs at the communication points.

    The plant outputs v, not its derivative, so the acceleration is the velocity's change over the last step,
    (v_k - v_(k-1)) / h: exact for the mean acceleration over the step (the plant's inputs are held over it), and
    half a step behind the instantaneous one. Before the first step the acceleration is taken as zero.
    """

    __slots__ = ("g", "velocity")

    def __init__(self, g: float, velocity):
        self.g = float(g)
        self.velocity = tuple(float(a) for a in velocity)

    def acceleration(self, velocity, step: float | None) -> tuple:
        """a^n over the step that ended at ``velocity`` (``step`` None: no step yet, zero); remembers velocity."""
        v = tuple(float(a) for a in velocity)
        if step is None:
            a = (0.0, 0.0, 0.0)
        else:
            a = tuple((v[i] - self.velocity[i]) / step for i in range(3))
        self.velocity = v
        return a
