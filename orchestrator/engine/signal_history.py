"""The delay lines of all connections: one ring buffer of every connected output on the base grid.

Row ``k & mask`` holds the channel values the rest of the system sees at t_k. A connection with a delay of d
base steps reads d rows back, so every delay costs one index computation, not a buffer of its own. Rows for
times before the start are filled with each channel's initial value (the connection's ``initial`` or the
source's output after initialization), which is what a delayed input receives until its first sample arrives.
"""
from __future__ import annotations

import numpy as np


#: The ring holds at least this many rows, so the master can step this many base steps before it copies the
#: recorded rows out in one block (a per-step copy would cost as much as a twelfth of a pythonfmu step).
MIN_ROWS = 64
#: The ring of the block stepper (Master._advance_block): it returns to Python only between blocks, so a block
#: may run this many steps when no observer asks to see one earlier.
BLOCK_ROWS = 1024


class SignalHistory:
    def __init__(self, n_channels: int, max_lookback: int, min_rows: int = MIN_ROWS):
        size = min_rows
        while size < max_lookback + 2:
            size *= 2
        self.size = size
        self.mask = size - 1
        self.data = np.zeros((size, max(n_channels, 1)))

    def fill_before_start(self, initial_row: np.ndarray, explicit: dict[int, float]) -> None:
        """Row 0 holds the outputs after initialization; every earlier row gets the initial values."""
        self.data[:] = initial_row
        for channel, value in explicit.items():
            self.data[1:, channel] = value

    def row(self, k: int) -> np.ndarray:
        return self.data[k & self.mask]
