"""Input values of a component from a CSV table, as the FMI cross-check gives them (``<model>_in.csv``).

The layout is the cross-check's: a first column ``time`` and one column per input, named as the variable
(``"u[1]"`` quoted or not). The value at a communication point t is:

* for a continuous Real input, linear interpolation between the rows around t;
* for an Integer, Boolean or discrete Real input, the last row at or before t (hold);
* where a time stamp repeats (an event), the last row with that time from that time on, for both kinds;
* before the first row the first row's values, after the last row the last row's (hold).

The master applies them at the start of each step of the component, as the cross-check's reference tools do
(set the inputs at t, then doStep from t): they carry no algorithmic lag under either algorithm.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from orchestrator.errors import did_you_mean
from orchestrator.files import read_csv_table
from orchestrator.fmi.fmu import Variable, coerce_value
from orchestrator.scenario.values import check_finite


@dataclass
class InputTable:
    path: Path
    variables: list[Variable]
    times: np.ndarray
    values: np.ndarray  # rows x variables
    continuous: np.ndarray  # bool per variable: interpolated (else held)

    def at(self, t: float) -> np.ndarray:
        times, values = self.times, self.values
        i = int(np.searchsorted(times, t, side="right")) - 1  # the last row at or before t
        if i < 0:
            return values[0].copy()
        if i + 1 >= len(times) or times[i] == t:
            return values[i].copy()
        w = (t - times[i]) / (times[i + 1] - times[i])
        out = values[i].copy()
        c = self.continuous
        out[c] = values[i, c] + w * (values[i + 1, c] - values[i, c])
        return out


def read_input_table(path: Path, inputs: dict[str, Variable]) -> InputTable:
    """Parse and check a table for a component with these inputs; raise ValueError saying what is wrong."""
    names, rows = read_csv_table(path, "inputs_from table")
    if names[0] != "time":
        raise ValueError(f"{path}: the first column must be 'time', got {names[0]!r}")
    if not len(rows):
        raise ValueError(f"{path}: the table has no rows")
    times = rows[:, 0]
    if not np.all(np.isfinite(times)) or np.any(np.diff(times) < 0):
        raise ValueError(f"{path}: the time column must be finite and non-decreasing")
    variables, columns = [], []
    for j, name in enumerate(names[1:], start=1):
        if name not in inputs:
            raise ValueError(f"{path}: column {name!r} is not an input of the component"
                             f"{did_you_mean(name, inputs)}; its inputs: {', '.join(inputs)}")
        if name in names[:j]:
            raise ValueError(f"{path}: column {name!r} is given twice")
        var = inputs[name]
        column = rows[:, j]
        for i in [hits[0] for hits in map(np.flatnonzero, (np.isnan(column), column == np.inf, column == -np.inf))
                  if len(hits)]:
            try:
                check_finite(var, float(column[i]))
            except ValueError as exc:
                raise ValueError(f"{path}: column {name!r}, data row {i + 1}: {exc}") from None
        if var.type != "Real":
            for x in column:  # Integer/Boolean columns must hold such values (and within the declared bounds)
                try:
                    coerce_value(var, bool(x) if var.type == "Boolean" and x in (0.0, 1.0) else x)
                except ValueError as exc:
                    raise ValueError(f"{path}: column {name!r}: {exc}") from None
        variables.append(var)
        columns.append(column)
    if not variables:
        raise ValueError(f"{path}: the table has a time column but no input columns")
    continuous = np.array([v.type == "Real" and v.variability == "continuous" for v in variables], dtype=bool)
    return InputTable(path, variables, times, np.column_stack(columns), continuous)
