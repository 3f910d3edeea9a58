"""Test and excitation signals as functions of time."""
from __future__ import annotations

import math

SHAPES = ("constant", "step", "ramp", "sine", "square")


class SignalSource:
    """y(t) = offset + amplitude * f(t - start_time), f = 0 before start_time.

    constant: f = 1; step: f = 1; ramp: f = t; sine: f = sin(2 pi frequency t + phase);
    square: f = +-1 with period 1/frequency.
    """

    def __init__(self, shape: str, amplitude: float, offset: float, start_time: float,
                 frequency: float = 1.0, phase: float = 0.0):
        if shape not in SHAPES:
            raise ValueError(f"shape {shape!r} is not one of {', '.join(SHAPES)}")
        if shape in ("sine", "square") and frequency <= 0.0:
            raise ValueError(f"frequency must be positive for shape {shape!r}, got {frequency}")
        self.shape, self.amplitude, self.offset = shape, amplitude, offset
        self.start_time, self.frequency, self.phase = start_time, frequency, phase

    def value(self, t: float) -> float:
        if self.shape == "constant":
            return self.offset + self.amplitude
        # A tiny tolerance keeps a step placed on a grid point from flipping with rounding of k*h.
        tau = t - self.start_time
        if tau < -1e-12 * max(1.0, abs(t)):
            return self.offset
        tau = max(tau, 0.0)
        if self.shape == "step":
            f = 1.0
        elif self.shape == "ramp":
            f = tau
        elif self.shape == "sine":
            f = math.sin(2.0 * math.pi * self.frequency * tau + self.phase)
        else:
            f = 1.0 if (tau * self.frequency) % 1.0 < 0.5 else -1.0
        return self.offset + self.amplitude * f
