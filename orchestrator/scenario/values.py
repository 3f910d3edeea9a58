"""The names and values a scenario gives FMU variables: a list value set element by element (``k: [1, 2, 3]`` is
k[1], k[2], k[3]), a variable looked up in a model (with what to write instead when it is a vector), finite
numbers, times as multiples of a step, and signal references (``plant.p - ref.p_d``) of conditions and criteria."""
from __future__ import annotations

import math
import re
from typing import Any

from orchestrator.errors import did_you_mean
from orchestrator.fmi.fmu import FmuModel, Variable

_INDEX = re.compile(r"^(?P<base>[^\[\]]+)\[(?P<index>[\d,]+)\]$")
_REF = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*\.[^\s\-]+$")
GRID_TOL = 1e-9


def check_finite(var: Variable, value: Any) -> None:
    """Refuse NaN, an infinity or a number beyond the doubles for a Real variable (ValueError saying which): the
    FMU's own arithmetic would take it as it is and fail, or fly, far from the cause. An infinity passes only
    where the FMU declares it as the variable's bound (min="-INF" or max="INF": the variable documents it)."""
    if var.type != "Real" or isinstance(value, bool) or not isinstance(value, (int, float)):
        return  # not a number: coerce_value says what was expected
    try:
        x = float(value)
    except OverflowError:
        raise ValueError(f"{var.name}: expected a finite number, got an integer of {value.bit_length()} bits, "
                         f"beyond the largest double (1.8e308)") from None
    if math.isnan(x):
        raise ValueError(f"{var.name} = nan: expected a finite number")
    if math.isinf(x) and (var.max if x > 0 else var.min) != x:
        raise ValueError(f"{var.name} = {x}: expected a finite number (the FMU declares no infinite "
                         f"{'maximum' if x > 0 else 'minimum'} for it)")


def _expand_value(loaded, key, name: str, value: Any) -> list[tuple[str, Any]]:
    """A list value sets a vector name[i]; a list of lists a matrix name[i,j] (1-based)."""
    if isinstance(value, list) and _INDEX.match(name) is None:
        if value and all(isinstance(r, list) for r in value):
            return [(f"{name}[{i + 1},{j + 1}]", x) for i, row in enumerate(value) for j, x in enumerate(row)]
        if any(isinstance(x, (list, dict)) for x in value):
            raise loaded.error(key, "expected a number, a list of numbers (vector) or a list of lists (matrix)")
        return [(f"{name}[{i + 1}]", x) for i, x in enumerate(value)]
    if isinstance(value, dict):
        raise loaded.error(key, f"expected a value, got a mapping {value!r}")
    return [(name, value)]


def _lookup(loaded, key, model: FmuModel, var_name: str, causalities: tuple[str, ...], comp: str) -> Variable:
    var = model.variables.get(var_name)
    if var is None and not _INDEX.match(var_name):
        members = _members(model, var_name, causalities)
        if members:  # a vector or matrix given a single value
            raise loaded.error(key, f"{comp}.{var_name} is {_shape_text(members)} ({members[0].name} .. "
                                    f"{members[-1].name}); set it as {_shape_hint(var_name, members)}")
    if var is None and _INDEX.match(var_name):
        members = _members(model, _base_name(var_name), causalities)
        if members:
            raise loaded.error(key, f"{comp}.{_base_name(var_name)} is {_shape_text(members)}: {var_name} is out of "
                                    f"range ({members[0].name} .. {members[-1].name})")
    if var is None:
        candidates = sorted({_base_name(v.name) for v in model.variables.values() if v.causality in causalities}
                            | {v.name for v in model.variables.values() if v.causality in causalities})
        bases = sorted({_base_name(c) for c in candidates})
        hint = (did_you_mean(_base_name(var_name), bases) if _INDEX.match(var_name) else "") or did_you_mean(
            var_name, candidates)
        raise loaded.error(key, f"{comp} ({model.model_identifier}) has no variable {var_name!r}{hint}")
    if var.causality not in causalities:
        raise loaded.error(key, f"{comp}.{var_name} is a {var.causality} variable; expected "
                                f"{' or '.join(causalities)}")
    if causalities == ("input", "local", "output") and var.causality != "input" and var.initial not in ("exact", "approx"):
        raise loaded.error(key, f"{comp}.{var_name} has no settable start value (initial={var.initial})")
    return var


def _members(model: FmuModel, base: str, causalities: tuple[str, ...]) -> list[Variable]:
    """The elements base[i] or base[i,j] of a structured name, in index order."""
    found = []
    for v in model.variables.values():
        m = _INDEX.match(v.name)
        if m and m.group("base") == base and v.causality in causalities:
            found.append((tuple(int(i) for i in m.group("index").split(",")), v))
    return [v for _, v in sorted(found, key=lambda p: p[0])]


def _dims(members: list[Variable]) -> tuple[int, ...]:
    index = [tuple(int(i) for i in _INDEX.match(v.name).group("index").split(",")) for v in members]
    return tuple(max(ix[d] for ix in index) for d in range(len(index[0])))


def _shape_text(members: list[Variable]) -> str:
    dims = _dims(members)
    if len(dims) == 1:
        return f"a vector {members[0].causality} of {dims[0]} elements"
    return f"a matrix {members[0].causality}, {' x '.join(map(str, dims))}"


def _shape_hint(base: str, members: list[Variable]) -> str:
    dims = _dims(members)
    if len(dims) == 1:
        return f"a list of {dims[0]} numbers ({base}: [...]) or element by element ({members[0].name}: ...)"
    return (f"a list of {dims[0]} rows of {dims[1]} numbers ({base}: [[...], ...]) or element by element "
            f"({members[0].name}: ...)")


def _base_name(name: str) -> str:
    m = _INDEX.match(name)
    return m.group("base") if m else name


def _multiple(value: float, unit: float) -> int | None:
    ratio = value / unit
    n = round(ratio)
    return n if abs(ratio - n) <= GRID_TOL * max(1.0, abs(ratio)) else None


def parse_signal(text: str) -> tuple[str, str | None]:
    """'plant.x[1]' -> ('plant.x[1]', None); 'plant.p - ref.p_d' -> ('plant.p', 'ref.p_d')."""
    parts = [p.strip() for p in str(text).split(" - ")] if " - " in str(text) else [str(text).strip()]
    if len(parts) > 2 or not all(_REF.match(p) for p in parts):
        raise ValueError(f"signal {text!r}: expected COMPONENT.VARIABLE or 'COMPONENT.A - COMPONENT.B' (with "
                         f"spaces around the minus)")
    return parts[0], (parts[1] if len(parts) == 2 else None)
