"""Test FMU with Integer and Boolean inputs and outputs, for the master's discrete connections.

n_out = n_in + offset and b_out = not b_in (direct feedthrough); steps counts the steps taken (a state, no
feedthrough); parity = steps is odd.
"""
from pythonfmu import Boolean, Fmi2Causality, Fmi2Initial, Fmi2Variability, Integer

from fmus.shell import FmuShell


class QcsTestDiscreteProbe(FmuShell):
    description = "Test probe: Integer/Boolean echo and a step counter"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_parameter("offset", 1, "added to n_in")
        self.n_in, self.b_in = 0, False
        self.n_out, self.b_out, self.steps, self.parity = 0, True, 0, False
        for name, cls in (("n_in", Integer), ("b_in", Boolean)):
            self._inputs.append(name)
            self.register_variable(cls(name, causality=Fmi2Causality.input, variability=Fmi2Variability.discrete,
                                       description="input"))
        for name, cls, deps in (("n_out", Integer, ("n_in",)), ("b_out", Boolean, ("b_in",)),
                                ("steps", Integer, ()), ("parity", Boolean, ())):
            self._outputs[name] = deps
            self.register_variable(cls(name, causality=Fmi2Causality.output, variability=Fmi2Variability.discrete,
                                       initial=Fmi2Initial.calculated, description="output"))

    def initialize(self):
        self._outputs_now()

    def step(self, current_time, step_size):
        self.steps += 1
        self._outputs_now()

    def _outputs_now(self):
        self.n_out = int(self.n_in) + int(self.offset)
        self.b_out = not self.b_in
        self.parity = bool(self.steps % 2)
