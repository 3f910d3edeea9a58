"""How the campaign report writes a cell (report.py and report_fractions.py alike): numbers to 10 significant
digits, parameter values as the campaign file gives them, and the columns naming the value a run tried."""
from __future__ import annotations

import math
from typing import Any


def _num(x: Any, digits: int = 10) -> str:
    if x is None:
        return ""
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        if math.isnan(x):
            return "nan"
        if math.isinf(x):
            return "inf" if x > 0 else "-inf"
        return f"{x:.{digits}g}"
    return str(x)


def _shown(value: Any) -> str:
    from orchestrator.campaign.spec import display

    return display(value)


def value_columns(meta) -> list[str]:
    """The names of the two columns that say which value a run tried: its index on the search grid (value =
    grid_index x resolution) and the value itself, named after what it is (delay_s, or the searched parameter)."""
    return ["grid_index", meta["search"]["parameter"] if meta.get("search") else "delay_s"]
