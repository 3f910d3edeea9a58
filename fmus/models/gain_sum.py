"""Static gain and summing junction y = K u + c."""
from __future__ import annotations

import numpy as np

from .portable_linalg import matmul


class GainSum:
    """y = K u + c: a gain matrix, a sum (K a row of +-1) or a bias, with direct feedthrough."""

    def __init__(self, k, c):
        self.k = np.atleast_2d(np.asarray(k, dtype=float))
        self.c = np.asarray(c, dtype=float).reshape(self.k.shape[0])

    def output(self, u: np.ndarray) -> np.ndarray:
        return matmul(self.k, u) + self.c
