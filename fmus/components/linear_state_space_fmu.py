"""FMU shell of the linear state-space block (fmus.models.linear_state_space)."""
import numpy as np

from fmus.models.linear_state_space import LinearStateSpace as LinearStateSpaceModel
from fmus.shell import FmuShell

# FMI fixes the variable list at build time, so sizes are bounded here and chosen by the parameters nx, nu, ny.
NX_MAX, NU_MAX, NY_MAX = 8, 8, 8


class LinearStateSpace(FmuShell):
    """x' = A x + B u, y = C x + D u, exact zero-order-hold integration over each step.

    Sizes nx <= 8, nu <= 8, ny <= 8 are parameters; matrix entries outside them must stay zero. The outputs
    are declared to depend directly on u because D may be non-zero; a scenario that uses D = 0 can say
    ``direct_feedthrough: false`` for the component.
    """

    description = "Linear state-space block x' = Ax + Bu, y = Cx + Du (exact ZOH discretisation)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_parameter("nx", 1, "number of states (1..8)", min=1, max=NX_MAX)
        self.add_parameter("nu", 1, "number of inputs (1..8)", min=1, max=NU_MAX)
        self.add_parameter("ny", 1, "number of outputs (1..8)", min=1, max=NY_MAX)
        self.add_array_parameter("A", np.zeros((NX_MAX, NX_MAX)), "state matrix")
        self.add_array_parameter("B", np.zeros((NX_MAX, NU_MAX)), "input matrix")
        self.add_array_parameter("C", np.zeros((NY_MAX, NX_MAX)), "output matrix")
        self.add_array_parameter("D", np.zeros((NY_MAX, NU_MAX)), "feedthrough matrix")
        self.add_array_parameter("x0", np.zeros(NX_MAX), "initial state")
        self.add_vector_input("u", NU_MAX, "input vector")
        self.add_vector_output("y", NY_MAX, "output vector", depends_on=["u"])
        self.add_vector_output("x", NX_MAX, "state vector", depends_on=[])
        self.hidden_state = ("model",)
        self.model = None

    def initialize(self):
        nx, nu, ny = int(self.nx), int(self.nu), int(self.ny)
        for name, value, limit in (("nx", nx, NX_MAX), ("nu", nu, NU_MAX), ("ny", ny, NY_MAX)):
            if not 1 <= value <= limit:
                raise ValueError(f"{name} = {value} is outside 1..{limit}")
        for name, rows, cols in (("A", nx, nx), ("B", nx, nu), ("C", ny, nx), ("D", ny, nu)):
            m = getattr(self, name)
            outside = m.copy()
            outside[:rows, :cols] = 0.0
            if np.any(outside != 0.0):
                i, j = np.argwhere(outside != 0.0)[0]
                raise ValueError(f"{name}[{i + 1},{j + 1}] is set but {name} is {rows}x{cols} "
                                 f"for nx={nx}, nu={nu}, ny={ny}")
        self.model = LinearStateSpaceModel(self.A[:nx, :nx], self.B[:nx, :nu], self.C[:ny, :nx],
                                           self.D[:ny, :nu], self.x0[:nx])
        self._update_outputs()

    def step(self, current_time, step_size):
        self.model.advance(self.u[: self.model.b.shape[1]], step_size)
        self._update_outputs()

    def _update_outputs(self):
        m = self.model
        self.y[: m.c.shape[0]] = m.output(self.u[: m.b.shape[1]])
        self.x[: m.a.shape[0]] = m.x
