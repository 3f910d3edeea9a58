"""Measurement models of the ANCL platform: Vicon position and velocity, AHRS attitude and body rates.

Section 3.4, "Measurements error": the translational state comes from the Vicon position estimate, the velocity
"by low-pass numerical differentiation of these position estimates", the rotational state from an on-board AHRS
(IMU and magnetometer feeding a Kalman filter); both add noise. Section 2.2: Vicon pose estimates arrive at up to
200 Hz. The sample delays of Section 3.4, "Time delay" (one sample on position and angular velocity, two on
the linear velocity) are *not* modelled here: they are connection delays in the scenario.

Timing. A sensor samples at the instants t0 + k / rate and takes each sample at the first step boundary at or
after the instant (exactly at the instant when the step divides the period; otherwise the sampling jitters by
up to one step and :class:`SampleClock` reports it once). Between samples the outputs are held. The value sampled
at a step boundary t is the input at t: under the master's Gauss-Seidel order that is the plant's output at t.

Velocity (Vicon). v = s / (tau s + 1) p, discretised exactly for the sample interval T under a first-order hold
of the sampled position (p linear between samples, so p' is the backward difference d_k = (p_k - p_{k-1}) / T
on (t_{k-1}, t_k]):

    v_k = a v_{k-1} + (1 - a) d_k,   a = exp(-T / tau)     (a = 0, a pure backward difference, for tau = 0)
    V(z) / P(z) = (1 - a)(1 - z^-1) / (T (1 - a z^-1)).

Its ramp responses, at the sample instants:
  * position ramp of slope c starting at a sample instant t_s: v(t_k) = c (1 - exp(-(t_k - t_s) / tau)) exactly,
    the continuous filter's first-order lag with time constant tau; |v - c| = |c - v_0| a^k after k samples,
    so v = c (to rounding) after the settling time;
  * constant acceleration (velocity ramp of slope A): v_k -> A (t_k - L) with the lag
    L = T / 2 + T / (exp(T / tau) - 1) = tau + T^2 / (12 tau) + O(T^4 / tau^3).
The filter differentiates the *noisy* samples: a position noise sigma gives a velocity noise of about
sigma (1 - a) sqrt(2 / (1 + a)) / T (1.0e-3 m at 100 Hz with tau = 0.02 s: 0.044 m/s).

AHRS. eta_m = eta + b_eta + n_eta, omega_m = omega + b_omega + n_omega with white noise n (std per axis, one draw
per AHRS sample) and a bias b = constant + random walk (b += sigma_rw sqrt(dt) N(0, 1) at each sample, dt the
time since the previous one: std sigma_rw sqrt(t) after t seconds). Roll and yaw are wrapped to (-pi, pi].
The yaw rate the N^psi controllers need is psi_dot of eta_dot = W(eta) omega^b, (2.8), from eta_m and omega_m.

Random numbers: one numpy Generator per sensor, spawned from numpy.random.default_rng(seed); each Vicon sample
draws 3 normals and each AHRS sample 12 (walk and noise, whichever stds are zero), so the realisation of one
source does not change when another source's std does. With ``noise=False`` nothing is drawn, biases are off,
and the sensors pass the sampled values through bit for bit.
"""
from __future__ import annotations

import math

import numpy as np

VICON_MAX_RATE = 200.0  # Hz, Section 2.2 ("a frequency of up to 200 Hz")
GRID_TOLERANCE = 1e-6  # fraction of a sample period within which a step boundary counts as the sample instant


def wrap_angle(angle: float) -> float:
    """``angle`` in (-pi, pi]; returned unchanged (bit for bit) when already in that range."""
    if -math.pi < angle <= math.pi:
        return angle
    wrapped = math.remainder(angle, 2.0 * math.pi)  # in [-pi, pi]
    return math.pi if wrapped <= -math.pi else wrapped


def yaw_rate(eta, omega) -> float:
    """psi_dot, the third row of eta_dot = W(eta) omega^b (2.8): (sin phi q + cos phi r) / cos theta."""
    phi, theta = float(eta[0]), float(eta[1])
    ctheta = math.cos(theta)
    return math.sin(phi) / ctheta * float(omega[1]) + math.cos(phi) / ctheta * float(omega[2])


def _floats(v) -> list:
    """The floats of an input; a list (the FMU's list ports) as it is: only read."""
    if v.__class__ is list:
        return v
    return v.tolist() if isinstance(v, np.ndarray) else [float(a) for a in v]


# The AHRS draws 12 normals per sample; they are drawn in blocks of this many samples (numpy's Generator gives the
# same stream in one call as in many: the realisation is that of one draw per sample, at a fraction of the cost).
_AHRS_BLOCK = 32


def _vector(name: str, value, nonnegative: bool = False) -> np.ndarray:
    array = np.array(value, dtype=float).reshape(-1)
    if array.shape != (3,):
        raise ValueError(f"{name} must have 3 elements, got {array.size}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite, got {array.tolist()}")
    if nonnegative and np.any(array < 0):
        raise ValueError(f"{name} must be >= 0 (a standard deviation), got {array.tolist()}")
    return array


def _time_constant(tau: float) -> float:
    tau = float(tau)
    if not math.isfinite(tau) or tau < 0:
        raise ValueError(f"velocity_filter_time_constant must be >= 0 [s], got {tau}")
    return tau


def _rate(name: str, rate: float, allow_zero: bool) -> float:
    rate = float(rate)
    if not math.isfinite(rate) or rate < 0 or (rate == 0 and not allow_zero):
        raise ValueError(f"{name} must be {'>= 0' if allow_zero else 'positive'} [Hz], got {rate}")
    return rate


class SampleClock:
    """Sample instants t0 + k / rate, each taken at the first step boundary at or after it (rate 0: every step)."""

    def __init__(self, name: str, rate: float, t0: float):
        self.name = name
        self.rate = float(rate)
        self.t0 = float(t0)
        self.index = 0  # the last sample instant taken (k = 0 at t0)
        self.last_time = self.t0  # time stamp of the last sample
        self.warned = False
        self.checked_step = None  # the step check_step found dividing the period (checked once, not every step)

    def due(self, t: float) -> float | None:
        """Time since the previous sample when one is taken at step boundary ``t``, else None (hold)."""
        if self.rate == 0.0:
            stamp = t
        else:
            k = math.floor((t - self.t0) * self.rate + GRID_TOLERANCE)
            if k <= self.index:
                return None
            self.index = k
            instant = self.t0 + k / self.rate
            # On the instant (to rounding of t): stamp it with the exact instant, so the interval is exactly 1/rate.
            stamp = instant if abs(t - instant) * self.rate <= GRID_TOLERANCE else t
        dt = stamp - self.last_time
        if dt <= 0.0:
            return None
        self.last_time = stamp
        return dt

    def check_step(self, step: float) -> str | None:
        """A message, once, when ``step`` does not divide the sample period (the sampling then jitters)."""
        if self.warned or self.rate == 0.0 or step == self.checked_step:
            return None
        ratio = 1.0 / (self.rate * step)
        n = round(ratio)
        if n >= 1 and abs(ratio - n) <= GRID_TOLERANCE * ratio:
            self.checked_step = step
            return None
        self.warned = True
        return (f"{self.name} rate {self.rate:g} Hz: the step {step:g} s does not divide the sample period "
                f"{1.0 / self.rate:g} s; each sample is taken at the first step boundary at or after its instant, "
                f"so the sampling jitters by up to one step"
                + (" and the effective rate is the step rate" if step > 1.0 / self.rate else ""))


class FilteredDifferentiator:
    """v = s / (tau s + 1) p from samples of p, exact under a first-order hold (module docstring)."""

    def __init__(self, tau: float, p0, v0):
        self.tau = _time_constant(tau)
        self.p_prev = np.array(p0, dtype=float)
        self.v = np.array(v0, dtype=float)

    def update(self, p: np.ndarray, dt: float) -> np.ndarray:
        a = math.exp(-dt / self.tau) if self.tau > 0 else 0.0
        derivative = (p - self.p_prev) / dt  # d_k: the mean of p' over (t_{k-1}, t_k]
        self.v = a * self.v + (1.0 - a) * derivative
        self.p_prev = p.copy()
        return self.v


class Vicon:
    """Sample-and-hold position with white noise, and its low-pass numerical derivative (Sections 2.2, 3.4)."""

    def __init__(self, rate: float, position_noise, tau: float, v0, rng: np.random.Generator, noise: bool):
        self.rate = _rate("vicon_rate", rate, allow_zero=False)
        self.std = _vector("position_noise", position_noise, nonnegative=True)
        self.tau = _time_constant(tau)
        self.v0 = _vector("v0", v0)
        self.rng = rng
        self.noise = bool(noise)
        self.clock: SampleClock | None = None
        self.filter: FilteredDifferentiator | None = None
        self.p_meas = np.zeros(3)
        self.v_meas = np.zeros(3)

    def start(self, t0: float, p) -> None:
        """First sample at t0; the filter starts from the velocity estimate v0 (one sample has no derivative)."""
        self.clock = SampleClock("vicon", self.rate, t0)
        self.p_meas = self._measure(p)
        self.filter = FilteredDifferentiator(self.tau, self.p_meas, self.v0)
        self.v_meas = self.filter.v.copy()

    def update(self, t: float, p) -> bool:
        """Step boundary t with true position p: sample if an instant is due; True when sampled."""
        dt = self.clock.due(t)
        if dt is None:
            return False
        self.p_meas = self._measure(p)
        self.v_meas = self.filter.update(self.p_meas, dt).copy()
        return True

    def _measure(self, p) -> np.ndarray:
        p = np.array(p, dtype=float)
        if not self.noise:
            return p
        return p + self.std * self.rng.standard_normal(3)


class Ahrs:
    """Euler angles and body rates with white noise and constant + random-walk bias (Section 3.4)."""

    def __init__(self, rate: float, eta_noise, omega_noise, eta_bias, omega_bias, eta_walk, omega_walk,
                 rng: np.random.Generator, noise: bool):
        self.rate = _rate("ahrs_rate", rate, allow_zero=True)
        self.noise_std = np.concatenate([_vector("eta_noise", eta_noise, True),
                                         _vector("omega_noise", omega_noise, True)])
        self.bias0 = np.concatenate([_vector("eta_bias", eta_bias), _vector("omega_bias", omega_bias)])
        self.walk_std = np.concatenate([_vector("eta_bias_random_walk", eta_walk, True),
                                        _vector("omega_bias_random_walk", omega_walk, True)])
        self._noise_std, self._walk_std = self.noise_std.tolist(), self.walk_std.tolist()
        self.rng = rng
        self.noise = bool(noise)
        self.clock: SampleClock | None = None
        self.bias = [0.0] * 6  # floats, as the measurements: the AHRS samples every step by default
        self.eta_meas = [0.0] * 3
        self.omega_meas = [0.0] * 3
        self._draws: list = []  # normals drawn ahead, 12 per sample (_AHRS_BLOCK)
        self._drawn = 0

    def start(self, t0: float, eta, omega) -> None:
        self.clock = SampleClock("ahrs", self.rate, t0)
        self.bias = self.bias0.tolist() if self.noise else [0.0] * 6
        self._measure(eta, omega, 0.0)

    def update(self, t: float, eta, omega) -> bool:
        dt = self.clock.due(t)
        if dt is None:
            return False
        self._measure(eta, omega, dt)
        return True

    def _measure(self, eta, omega, dt: float) -> None:
        # on floats: the AHRS samples every step by default, and numpy on 3- and 6-vectors costs more than the sums
        x0, x1, x2 = _floats(eta)
        x3, x4, x5 = _floats(omega)
        if self.noise:
            i = self._drawn
            if i == len(self._draws):
                self._draws, i = self.rng.standard_normal(12 * _AHRS_BLOCK).tolist(), 0
            d0, d1, d2, d3, d4, d5, n0, n1, n2, n3, n4, n5 = self._draws[i:i + 12]
            self._drawn = i + 12
            root = math.sqrt(dt)
            b0, b1, b2, b3, b4, b5 = self.bias
            w0, w1, w2, w3, w4, w5 = self._walk_std
            # Brownian bias over dt (written out over the six channels: this runs every step)
            b0, b1, b2 = b0 + w0 * root * d0, b1 + w1 * root * d1, b2 + w2 * root * d2
            b3, b4, b5 = b3 + w3 * root * d3, b4 + w4 * root * d4, b5 + w5 * root * d5
            self.bias = [b0, b1, b2, b3, b4, b5]
            s0, s1, s2, s3, s4, s5 = self._noise_std
            x0, x1, x2 = x0 + b0 + s0 * n0, x1 + b1 + s1 * n1, x2 + b2 + s2 * n2
            x3, x4, x5 = x3 + b3 + s3 * n3, x4 + b4 + s4 * n4, x5 + b5 + s5 * n5
        self.eta_meas = [wrap_angle(x0), x1, wrap_angle(x2)]
        self.omega_meas = [x3, x4, x5]


class MeasurementModel:
    """Vicon + AHRS of the ANCL platform; outputs p_meas, v_meas, eta_meas, omega_meas, psi_dot_meas."""

    def __init__(self, *, vicon_rate: float = 100.0, position_noise=(1e-3,) * 3,
                 velocity_filter_time_constant: float = 0.02, v0=(0.0, 0.0, 0.0), ahrs_rate: float = 0.0,
                 eta_noise=(math.radians(0.5),) * 3, omega_noise=(0.01,) * 3, eta_bias=(0.0,) * 3,
                 omega_bias=(0.0,) * 3, eta_bias_random_walk=(0.0,) * 3, omega_bias_random_walk=(0.0,) * 3,
                 noise: bool = True, seed: int = 0):
        if isinstance(seed, bool) or int(seed) != seed or seed < 0:
            raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
        vicon_rng, ahrs_rng = np.random.default_rng(int(seed)).spawn(2)
        self.vicon = Vicon(vicon_rate, position_noise, velocity_filter_time_constant, v0, vicon_rng, noise)
        self.ahrs = Ahrs(ahrs_rate, eta_noise, omega_noise, eta_bias, omega_bias, eta_bias_random_walk,
                         omega_bias_random_walk, ahrs_rng, noise)
        self.psi_dot_meas = 0.0
        self.sampled = (True, True)  # whether the last step took a Vicon, an AHRS sample

    @property
    def warnings(self) -> list[str]:
        out = []
        if self.vicon.rate > VICON_MAX_RATE:
            out.append(f"vicon_rate {self.vicon.rate:g} Hz exceeds the {VICON_MAX_RATE:g} Hz of the Vicon system "
                       f"(Section 2.2)")
        return out

    @property
    def p_meas(self) -> np.ndarray:
        return self.vicon.p_meas

    @property
    def v_meas(self) -> np.ndarray:
        return self.vicon.v_meas

    @property
    def eta_meas(self) -> list:
        return self.ahrs.eta_meas

    @property
    def omega_meas(self) -> list:
        return self.ahrs.omega_meas

    def start(self, t0: float, p, eta, omega) -> None:
        """The first samples, at t0, from the inputs at t0."""
        self.vicon.start(t0, p)
        self.ahrs.start(t0, eta, omega)
        self.psi_dot_meas = yaw_rate(self.ahrs.eta_meas, self.ahrs.omega_meas)

    def step(self, t: float, step_size: float, p, eta, omega) -> list[str]:
        """Advance to the step boundary t (inputs at t); returns timing messages to report (each once)."""
        messages = [m for m in (self.vicon.clock.check_step(step_size), self.ahrs.clock.check_step(step_size)) if m]
        vicon = self.vicon.update(t, p)
        ahrs = self.ahrs.update(t, eta, omega)
        if ahrs:
            self.psi_dot_meas = yaw_rate(self.ahrs.eta_meas, self.ahrs.omega_meas)
        self.sampled = (vicon, ahrs)
        return messages
