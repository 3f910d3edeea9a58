"""FMU shell of the gain / summing-junction block (fmus.models.gain_sum)."""
import numpy as np

from fmus.models.gain_sum import GainSum as GainSumModel
from fmus.shell import FmuShell

NU_MAX, NY_MAX = 8, 8


class GainSum(FmuShell):
    """y = K u + c with up to 8 inputs and 8 outputs; unused entries of K must stay zero."""

    description = "Static gain and summing junction y = K u + c (direct feedthrough)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_parameter("nu", 1, "number of inputs (1..8)", min=1, max=NU_MAX)
        self.add_parameter("ny", 1, "number of outputs (1..8)", min=1, max=NY_MAX)
        self.add_array_parameter("K", np.zeros((NY_MAX, NU_MAX)), "gain matrix")
        self.add_array_parameter("c", np.zeros(NY_MAX), "bias vector")
        self.add_vector_input("u", NU_MAX, "input vector")
        self.add_vector_output("y", NY_MAX, "output vector", depends_on=["u"])
        self.model = None

    def initialize(self):
        nu, ny = int(self.nu), int(self.ny)
        if not (1 <= nu <= NU_MAX and 1 <= ny <= NY_MAX):
            raise ValueError(f"nu = {nu}, ny = {ny}: each must be in 1..8")
        outside = self.K.copy()
        outside[:ny, :nu] = 0.0
        if np.any(outside != 0.0) or np.any(self.c[ny:] != 0.0):
            raise ValueError(f"K or c has entries beyond ny={ny}, nu={nu}")
        self.model = GainSumModel(self.K[:ny, :nu], self.c[:ny])
        self._update_outputs()

    def step(self, current_time, step_size):
        self._update_outputs()

    def _update_outputs(self):
        ny, nu = self.model.k.shape
        self.y[:ny] = self.model.output(self.u[:nu])
