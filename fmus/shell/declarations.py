"""What a variable of a component FMU is declared with (units, bounds, allowed strings), the errors a
component raises, and the helpers that name, format and store variable values (see fmus/shell/__init__.py)."""
from __future__ import annotations

import math
import uuid
from typing import Any

import numpy as np
from pythonfmu import Boolean, Integer, Real, String
from pythonfmu.enums import Fmi2Status

BUILD_INFO_FILE = "qcs_build.json"
TOOL_NAME = "quadrotor-cosim"
_GUID_NAMESPACE = uuid.UUID("6f0c1f0e-4d35-4c53-9a3e-3c6b1f1d2a11")

# SI base-unit exponents (kg, m, s, A, K, mol, cd, rad) of the units the components use; None: no SI form
# (pixels, and square roots of seconds, which FMI's integer exponents cannot express).
UNITS: dict[str, dict[str, int] | None] = {
    "1": {},
    "m": {"m": 1},
    "m/s": {"m": 1, "s": -1},
    "m/s2": {"m": 1, "s": -2},
    "rad": {"rad": 1},
    "rad/s": {"rad": 1, "s": -1},
    "rad/s2": {"rad": 1, "s": -2},
    "1/m": {"m": -1},
    "1/s": {"s": -1},
    "s": {"s": 1},
    "Hz": {"s": -1},
    "kg": {"kg": 1},
    "kg.m2": {"kg": 1, "m": 2},
    "N": {"kg": 1, "m": 1, "s": -2},
    "N.m": {"kg": 1, "m": 2, "s": -2},
    "N.s2": {"kg": 1, "m": 1},
    "N.s/m": {"kg": 1, "s": -1},
    "px": None,
    "rad/s0.5": None,
    "rad/s1.5": None,
}


class UsageError(ValueError):
    """A misuse of the FMU that its message fully explains (a bad parameter, a step the FMU cannot take):
    logged as one line, without a traceback."""


class ParameterError(UsageError):
    """A parameter value the model cannot use."""

    def __init__(self, name: str, value: Any, requirement: str):
        self.name, self.value, self.requirement = name, value, requirement
        super().__init__(f"parameter {name} = {_format_value(value)}: {requirement}")


class VariableAccessError(UsageError):
    """A get or set of a value reference that names no variable of the requested type, or one that cannot be
    set: fmi2Error (the message is logged), the instance stays usable."""

    fmi2_status = int(Fmi2Status.error)  # see "errors:" in fmus/shell/__init__.py
    logged = True


class StateFormatError(ValueError):
    """Bytes given to fmi2DeSerializeFMUstate that are not a state of this FMU."""

    fmi2_status = int(Fmi2Status.error)  # see "errors:" in fmus/shell/__init__.py
    logged = False


class _Declared:
    """What ``to_xml`` and the parameter check know about one variable (or one array's elements)."""

    __slots__ = ("unit", "min", "max", "exclusive_min", "allowed")

    def __init__(self, unit=None, min=None, max=None, exclusive_min=False, allowed=None):  # noqa: A002
        if unit is not None and unit not in UNITS:
            raise ValueError(f"unit {unit!r} is not in fmus.shell.UNITS")
        if exclusive_min and min is None:
            raise ValueError("exclusive_min needs min")
        self.unit, self.min, self.max, self.exclusive_min = unit, min, max, exclusive_min
        self.allowed = None if allowed is None else tuple(allowed)


def _check_bounds(name: str, value: float, declared: _Declared) -> None:
    if isinstance(value, float) and math.isnan(value):
        raise ParameterError(name, value, "must be a number")
    if declared.min is not None:
        if declared.exclusive_min and not value > declared.min:
            raise ParameterError(name, value, f"must be > {_format_value(declared.min)}")
        if not value >= declared.min:
            raise ParameterError(name, value, f"must be >= {_format_value(declared.min)}")
    if declared.max is not None and not value <= declared.max:
        raise ParameterError(name, value, f"must be <= {_format_value(declared.max)}")


def _format_value(value: Any) -> str:
    if isinstance(value, (float, np.floating)) and math.isfinite(value) and float(value).is_integer() \
            and abs(value) < 1e15:
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    if isinstance(value, str):
        return repr(value)
    return str(value)


def _xml_number(value: float, tag: str) -> str:
    return str(int(value)) if tag == "Integer" else repr(float(value))


def _variable_class(value: Any):
    if isinstance(value, bool):
        return Boolean
    if isinstance(value, int):
        return Integer
    if isinstance(value, float):
        return Real
    if isinstance(value, str):
        return String
    raise TypeError(f"unsupported parameter type {type(value).__name__}")


def _structured_name(name: str, index: tuple[int, ...]) -> str:
    return f"{name}[{','.join(str(i + 1) for i in index)}]"


def _element_getter(owner: object, name: str, index: tuple[int, ...]):
    key = index[0] if len(index) == 1 else index  # a vector is indexed by an int: numpy array or list_ports list

    def getter() -> float:
        return float(getattr(owner, name)[key])
    getter.qcs_element = (name, index)  # what the access plans read directly (register_variable)
    return getter


def _element_setter(owner: object, name: str, index: tuple[int, ...]):
    key = index[0] if len(index) == 1 else index

    def setter(value: float) -> None:
        getattr(owner, name)[key] = value
    setter.qcs_element = (name, index)
    return setter


def _assign_in_place(target, value) -> None:
    if target.__class__ is list:
        target[:] = value
    else:
        target[...] = value
