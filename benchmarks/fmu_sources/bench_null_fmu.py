"""Benchmark FMU for the floor of a pythonfmu call: a plain pythonfmu slave (not an FmuShell) with 12 inputs
and 12 outputs whose get_real, set_real and do_step do no work at all, so a step through it costs what the
FMI binary and the interpreter charge for the three calls and nothing else."""
from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real

N = 12


class QcsBenchNull(Fmi2Slave):
    description = "Benchmark null FMU: 12 inputs, 12 outputs, no work"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.values = [0.0] * N
        for i in range(N):
            self.register_variable(Real(f"u[{i + 1}]", causality=Fmi2Causality.input,
                                        variability=Fmi2Variability.continuous,
                                        getter=lambda: 0.0, setter=lambda value: None))
        for i in range(N):
            self.register_variable(Real(f"y[{i + 1}]", causality=Fmi2Causality.output,
                                        variability=Fmi2Variability.continuous, initial=Fmi2Initial.calculated,
                                        getter=lambda: 0.0))

    def get_real(self, vrs):
        return self.values if len(vrs) == N else [0.0] * len(vrs)

    def set_real(self, vrs, values):
        pass

    def do_step(self, current_time, step_size):
        return True
