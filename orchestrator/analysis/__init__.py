"""Delay analysis of the thesis (issue 5): LMIs (4.19), (4.29), (4.38), (5.9) (:mod:`.lmi`), the emulation
conditions (5.5)-(5.8) with Remark 5.6 (:mod:`.emulation`), exact frequency-domain delay margins (Section 4.2.2,
:mod:`.frequency`) and the plots of a run (:mod:`.plots`); the ``orchestrator lmi`` command is orchestrator/cli/lmi.py.

The submodules are imported on first use (cvxpy takes most of a second to import)."""
from __future__ import annotations

import importlib

__all__ = ["lmi", "emulation", "frequency",
           "known_delay_lmi", "unknown_lambda_lmi", "unknown_delay_lmi", "chapter5_lmi", "check_thesis_gains",
           "emulation_bound", "state_space_margin", "quasi_polynomial_margin", "transfer_function_margin",
           "scalar_delay_margin", "npsi_linear_loop_margin"]

_WHERE = {"known_delay_lmi": "lmi", "unknown_lambda_lmi": "lmi", "unknown_delay_lmi": "lmi",
          "chapter5_lmi": "lmi", "check_thesis_gains": "lmi", "emulation_bound": "emulation",
          "state_space_margin": "frequency", "quasi_polynomial_margin": "frequency",
          "transfer_function_margin": "frequency", "scalar_delay_margin": "frequency",
          "npsi_linear_loop_margin": "frequency"}


def __getattr__(name: str):
    if name in ("lmi", "emulation", "frequency"):
        return importlib.import_module(f"orchestrator.analysis.{name}")
    if name in _WHERE:
        return getattr(importlib.import_module(f"orchestrator.analysis.{_WHERE[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
