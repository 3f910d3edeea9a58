"""Output manipulation in the step order: the ``override`` / ``bias`` / ``reset`` actions of scenario events on a
component's outputs (orchestrator/scenario/events.py, OutputChange), done where the master publishes them."""
from __future__ import annotations

import numpy as np


class OutputManipulator:
    """Stepped by the master right after its component, with a component's call signature: rewrites the
    component's manipulated outputs in the row it just published (override / bias), so that every reader and
    the recording see the manipulated value. Rows the component did not publish (a slow component's held
    value) are rewritten from the raw value it last published, so a bias is never applied twice."""

    __slots__ = ("name", "ratio", "publish_later", "inst", "call", "state", "ring", "mask", "cols", "position",
                 "mode", "values", "raw", "every", "phase", "touched")

    def __init__(self, component: str, variables: list[str], cols: np.ndarray, ring: np.ndarray, mask: int,
                 every: int, phase: int):
        self.name = f"{component} (manipulated outputs)"
        self.ratio, self.publish_later, self.inst = 1, False, None
        self.call, self.state = _manipulate, self
        self.ring, self.mask, self.cols = ring, mask, cols
        self.position = {v: i for i, v in enumerate(variables)}
        self.mode = np.zeros(len(variables), dtype=np.int8)  # 0 none, 1 override, 2 bias
        self.values = np.zeros(len(variables))
        self.raw = ring[0, cols].copy()
        self.every, self.phase = every, phase
        self.touched = False

    def change(self, variables: list[str], mode: str, values: np.ndarray | None) -> None:
        idx = [self.position[v] for v in variables]
        self.mode[idx] = {"reset": 0, "override": 1, "bias": 2}[mode]
        if values is not None:
            self.values[idx] = values
        self.touched = True


def _manipulate(s: OutputManipulator, k: int, t: float) -> int:
    row = (k + 1) & s.mask
    if (k + 1 - s.phase) % s.every == 0:  # the component published this row
        s.raw = s.ring[row, s.cols].copy()
    if s.touched:
        out = s.raw.copy()
        out[s.mode == 1] = s.values[s.mode == 1]
        out[s.mode == 2] += s.values[s.mode == 2]
        s.ring[row, s.cols] = out
    return 0
