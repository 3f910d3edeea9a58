"""Benchmark FMU: 12 inputs, 12 outputs y = u + 1 (so every value changes every step)."""
from fmus.shell import FmuShell

N = 12


class QcsBenchEcho(FmuShell):
    description = "Benchmark echo: y[i] = u[i] + 1"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.u = self.add_vector_input("u", N, "input")
        self.y = self.add_vector_output("y", N, "u + 1", depends_on=["u"])

    def initialize(self):
        self.y[:] = self.u + 1.0

    def step(self, current_time, step_size):
        self.y[:] = self.u + 1.0
