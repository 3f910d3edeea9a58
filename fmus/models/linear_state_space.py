"""Linear time-invariant state-space block x' = A x + B u, y = C x + D u."""
from __future__ import annotations

import numpy as np

from .matrix_exponential import zoh_discretize
from .portable_linalg import matmul


class LinearStateSpace:
    """LTI system advanced exactly over each communication step with the input held (zero-order hold).

    Because the discretisation is exact, the sampled states do not depend on the step size except through
    the hold of the input, which is what a co-simulation of a continuous plant should deliver.
    """

    def __init__(self, a, b, c, d, x0):
        self.a = np.atleast_2d(np.asarray(a, dtype=float))
        self.b = np.atleast_2d(np.asarray(b, dtype=float))
        self.c = np.atleast_2d(np.asarray(c, dtype=float))
        self.d = np.atleast_2d(np.asarray(d, dtype=float))
        n, m, p = self.a.shape[0], self.b.shape[1], self.c.shape[0]
        if self.a.shape != (n, n) or self.b.shape != (n, m) or self.c.shape != (p, n) or self.d.shape != (p, m):
            raise ValueError(f"inconsistent sizes: A {self.a.shape}, B {self.b.shape}, C {self.c.shape}, "
                             f"D {self.d.shape}")
        self.x = np.array(x0, dtype=float).reshape(n)
        self._h = None
        self._phi = self._gamma = None

    @property
    def has_feedthrough(self) -> bool:
        return bool(np.any(self.d != 0.0))

    def output(self, u: np.ndarray) -> np.ndarray:
        return matmul(self.c, self.x) + matmul(self.d, u)

    def advance(self, u: np.ndarray, h: float) -> None:
        if h != self._h:
            self._phi, self._gamma = zoh_discretize(self.a, self.b, h)
            self._h = h
        self.x = matmul(self._phi, self.x) + matmul(self._gamma, u)
