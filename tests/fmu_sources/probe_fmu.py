"""Test FMU: echoes its inputs, counts how often each input is set, and fails on request.

Used by the tests of the master (changed-only input setting, failure handling); built by the same pipeline as
the component FMUs.
"""
import math

from pythonfmu import Fmi2Causality, Fmi2Variability, Real

from fmus.shell import FmuShell

N = 3


class QcsTestProbe(FmuShell):
    description = "Test probe: y = u, set counts, scheduled failures"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_parameter("fail_at", -1.0, "raise in do_step when t >= fail_at (negative: never)")
        self.add_parameter("nan_at", -1.0, "output NaN from this time on (negative: never)")
        self.add_parameter("fail_in_init", False, "raise when leaving initialization mode")
        self.add_parameter("seed", 0, "random seed (the master derives it from the scenario's seed)")
        self.counts = [0] * N
        self.u = [0.0] * N
        for i in range(N):
            self._inputs.append(f"u[{i + 1}]")
            self.register_variable(Real(f"u[{i + 1}]", causality=Fmi2Causality.input,
                                        variability=Fmi2Variability.continuous, description="input",
                                        getter=(lambda i=i: self.u[i]), setter=(lambda v, i=i: self._set(i, v))))
        self.y = self.add_vector_output("y", N, "echo of u (direct feedthrough)", depends_on=["u"])
        self.sets = self.add_vector_output("sets", N, "number of times each input was set", depends_on=[])
        self.add_output("time", "time at the end of the last step", depends_on=[])
        self.add_output("seed_seen", "the seed parameter as received", depends_on=[])

    def _set(self, i, v):
        self.u[i] = v
        self.counts[i] += 1

    def initialize(self):
        if self.fail_in_init:
            raise RuntimeError("probe asked to fail in initialization")
        self.seed_seen = float(self.seed)
        self._outputs_at(0.0)

    def step(self, current_time, step_size):
        t = current_time + step_size
        if self.fail_at >= 0 and t >= self.fail_at - 1e-12:
            raise RuntimeError(f"probe failure requested at t={self.fail_at}")
        self._outputs_at(t)

    def _outputs_at(self, t):
        nan = self.nan_at >= 0 and t >= self.nan_at - 1e-12
        for i in range(N):
            self.y[i] = math.nan if nan else self.u[i]
            self.sets[i] = self.counts[i]
        self.time = t
