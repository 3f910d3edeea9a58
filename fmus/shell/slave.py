"""FmuShell, the base class of every component FMU: declaring variables, the FMI modes, parameters checked
and retuned, errors logged as one line, the FMU state (see fmus/shell/__init__.py)."""
from __future__ import annotations

import copy
import json
import math
import os
import traceback
import uuid
from typing import Any, Iterable

import numpy as np
from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real, String
from pythonfmu.default_experiment import DefaultExperiment
from pythonfmu.enums import Fmi2Status

from .access import ValueAccess
from .declarations import (BUILD_INFO_FILE, ParameterError, StateFormatError, UsageError, _Declared, _GUID_NAMESPACE,
                           _assign_in_place, _check_bounds, _element_getter, _element_setter, _structured_name,
                           _variable_class)
from .description import ModelDescription
from .state import decode_state, encode_state


class FmuShell(ValueAccess, ModelDescription, Fmi2Slave):
    """pythonfmu slave with the conventions of this project (see fmus/shell/__init__.py)."""

    #: Attribute names holding state that FMI variables do not expose; captured by getFMUstate.
    hidden_state: tuple[str, ...] = ()
    #: DefaultExperiment of the model description: the step the FMU is usually run with (the shipped scenarios').
    default_step: float = 0.01
    default_stop_time: float = 10.0
    #: True: every do_step must have the step size of the first (a history kept on that grid); declared as
    #: canHandleVariableCommunicationStepSize="false". Enforce it with :meth:`check_constant_step` (or :meth:`follow_host_grid`).
    constant_step: bool = False
    #: True: vector inputs and outputs (``u[1]``..``u[n]``) are Python lists of floats instead of numpy arrays, for
    #: components whose model math runs on floats: fmi2Set/GetReal then move a list slice (about half the cost of a
    #: numpy slice from or to a list) and the model reads and writes them without numpy<->float conversions. The
    #: component stores floats into them (``self.y[:] = floats``), never replaces them. Parameters stay numpy.
    list_ports: bool = False
    #: Identity written into and required from serialized states; set when the first instance is created.
    _state_identity: str | None = None

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._inputs: list[str] = []
        self._arrays: list[str] = []  # attributes backing vector/matrix variables; part of the FMU state
        self._outputs: dict[str, tuple[str, ...] | None] = {}
        self._declared: dict[str, _Declared] = {}  # by attribute name (the base name of arrays)
        self._element_of: dict[str, str] = {}  # structured variable name -> attribute name
        self._parameters: list[str] = []
        self._tunable: set[str] = set()  # parameters a host may set in Step Mode (variability tunable)
        self._parameter_of: dict[int, str] = {}  # value reference of a parameter -> its attribute name
        self._initialization_mode = False
        self._step_mode = False  # after fmi2ExitInitializationMode: fixed parameters are refused
        self._outputs_stale = True
        self._held_log: list[tuple] | None = None
        # value reference -> (type code, storage to read, storage to write or None); see register_variable
        self._qcs_access: dict[int, tuple[int, tuple, tuple | None]] = {}
        self._qcs_plans: tuple[dict, ...] = tuple({} for _ in range(8))  # (get, set) x type code: vrs -> plan
        self._qcs_seen: tuple[set, ...] = tuple(set() for _ in range(8))  # lists met once, without a plan
        self._read_build_info()
        self.default_experiment = DefaultExperiment(start_time=0.0, stop_time=self.default_stop_time,
                                                    step_size=self.default_step)
        type(self)._state_identity = f"{type(self).__name__} {self.guid}"

    # ------------------------------------------------------------------ build identity
    def _read_build_info(self) -> None:
        # A GUID derived from the source hash makes a rebuild of the same sources bit-identical in identity,
        # so results (summary.json) name the exact model code they came from.
        if self.resources is None:
            return
        path = os.path.join(self.resources, BUILD_INFO_FILE)
        if os.path.exists(path):
            with open(path, encoding="utf-8") as f:
                info = json.load(f)
            self.guid = uuid.uuid5(_GUID_NAMESPACE, info["source_hash"])
            self.version = info.get("version")

    # ------------------------------------------------------------------ registration helpers
    def add_parameter(self, name: str, value: Any, description: str, *, tunable: bool = False,
                      unit: str | None = None, min: float | None = None, max: float | None = None,  # noqa: A002
                      exclusive_min: bool = False, allowed: Iterable[str] | None = None) -> None:
        """Scalar parameter stored as attribute ``name`` (float, int, bool or str, by the type of ``value``);
        ``unit``, inclusive ``min``/``max`` (``exclusive_min``: min itself refused), ``allowed`` strings."""
        setattr(self, name, value)
        variability = Fmi2Variability.tunable if tunable else Fmi2Variability.fixed
        cls = _variable_class(value)
        if allowed is not None and cls is not String:
            raise TypeError(f"{name}: allowed= is for String parameters")
        if allowed is not None and value not in allowed:
            raise ValueError(f"{name}: default {value!r} is not among the allowed values")
        self._declare(name, name, _Declared(unit, min, max, exclusive_min, allowed))
        self._parameters.append(name)
        if tunable:
            self._tunable.add(name)
        var = cls(name, causality=Fmi2Causality.parameter, variability=variability, initial=Fmi2Initial.exact,
                  description=description)
        self.register_variable(var)
        self._parameter_of[var.value_reference] = name

    def add_array_parameter(self, name: str, array: np.ndarray, description: str, *, tunable: bool = False,
                            unit: str | None = None, min: float | None = None, max: float | None = None,  # noqa: A002
                            exclusive_min: bool = False) -> np.ndarray:
        """Real vector or matrix parameter ``name[i]`` / ``name[i,j]`` backed by ``array`` (kept on self);
        ``unit``, ``min``, ``max``, ``exclusive_min`` apply to every element."""
        array = np.asarray(array, dtype=float).copy()
        setattr(self, name, array)
        self._arrays.append(name)
        self._parameters.append(name)
        if tunable:
            self._tunable.add(name)
        declared = _Declared(unit, min, max, exclusive_min)
        for index in np.ndindex(*array.shape):
            full = _structured_name(name, index)
            self._declare(full, name, declared)
            var = Real(full, causality=Fmi2Causality.parameter,
                       variability=Fmi2Variability.tunable if tunable else Fmi2Variability.fixed,
                       initial=Fmi2Initial.exact, description=description,
                       getter=_element_getter(self, name, index), setter=_element_setter(self, name, index))
            self.register_variable(var)
            self._parameter_of[var.value_reference] = name
        return array

    def add_input(self, name: str, value: float, description: str, *, unit: str | None = None) -> None:
        setattr(self, name, float(value))
        self._inputs.append(name)
        self._declare(name, name, _Declared(unit))
        self.register_variable(Real(name, causality=Fmi2Causality.input, variability=Fmi2Variability.continuous,
                                    description=description))

    def add_vector_input(self, name: str, size: int, description: str, *, unit: str | None = None) -> np.ndarray:
        setattr(self, name, [0.0] * size if self.list_ports else np.zeros(size))
        self._arrays.append(name)
        declared = _Declared(unit)
        for i in range(size):
            full = _structured_name(name, (i,))
            self._inputs.append(full)
            self._declare(full, name, declared)
            self.register_variable(Real(
                full, causality=Fmi2Causality.input, variability=Fmi2Variability.continuous,
                description=description, getter=_element_getter(self, name, (i,)),
                setter=_element_setter(self, name, (i,))))
        return getattr(self, name)

    def add_output(self, name: str, description: str, depends_on: Iterable[str] | None = (), *,
                   unit: str | None = None) -> None:
        """Real output; ``depends_on`` lists the inputs it depends on directly (``None``: all inputs)."""
        setattr(self, name, 0.0)
        self._outputs[name] = None if depends_on is None else tuple(depends_on)
        self._declare(name, name, _Declared(unit))
        self.register_variable(Real(name, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
                                    initial=Fmi2Initial.calculated, description=description))

    def add_vector_output(self, name: str, size: int, description: str,
                          depends_on: Iterable[str] | None = (), *, unit: str | None = None) -> np.ndarray:
        setattr(self, name, [0.0] * size if self.list_ports else np.zeros(size))
        self._arrays.append(name)
        deps = None if depends_on is None else tuple(depends_on)
        declared = _Declared(unit)
        for i in range(size):
            full = _structured_name(name, (i,))
            self._outputs[full] = deps
            self._declare(full, name, declared)
            self.register_variable(Real(
                full, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
                initial=Fmi2Initial.calculated, description=description,
                getter=_element_getter(self, name, (i,))))
        return getattr(self, name)

    def vector_names(self, name: str, size: int) -> list[str]:
        return [_structured_name(name, (i,)) for i in range(size)]

    def _declare(self, full: str, attribute: str, declared: _Declared) -> None:
        self._element_of[full] = attribute
        self._declared[attribute] = declared

    # ------------------------------------------------------------------ hooks for subclasses
    def initialize(self) -> None:
        """Build the model from the parameters and compute the outputs from the current inputs. Called in
        Initialization Mode whenever outputs are read after a change, and at its exit: build afresh each time."""

    def step(self, current_time: float, step_size: float) -> None:
        """Advance the model from ``current_time`` by ``step_size`` and update the outputs."""
        raise NotImplementedError

    def retune(self, changed: set[str]) -> None:
        """A host set the tunable parameters ``changed`` (attribute names, values already on self and within
        their declared bounds) in Step Mode, between two steps: make the model use them from the next
        ``do_step`` on (derived quantities recomputed, state kept unless the physics says otherwise). The
        outputs of the current communication point stay those already computed. Raise ValueError (e.g.
        ParameterError) to refuse: the shell puts the old values back and the host gets fmi2Error, so check
        everything before changing the model. A component that declares tunable parameters implements this."""
        raise UsageError(f"{type(self).__name__} declares tunable parameters but does not implement retune")

    # ------------------------------------------------------------------ parameter checks
    def check_parameters(self) -> None:
        """Raise ParameterError for the first parameter outside its declared bounds or allowed strings."""
        for name in self._parameters:
            self._check_parameter(name)

    def _check_parameter(self, name: str) -> None:
        declared = self._declared[name]
        value = getattr(self, name)
        if declared.allowed is not None:
            if value not in declared.allowed:
                raise ParameterError(name, value, "allowed values are " + ", ".join(declared.allowed))
            return
        if declared.min is None and declared.max is None:
            return
        if isinstance(value, np.ndarray):
            for index in np.ndindex(*value.shape):
                _check_bounds(_structured_name(name, index), float(value[index]), declared)
        else:
            _check_bounds(name, value, declared)

    # ------------------------------------------------------------------ FMI callbacks
    def enter_initialization_mode(self):
        self._initialization_mode = True
        self._outputs_stale = True

    def exit_initialization_mode(self):
        if self._outputs_stale:
            self._initialize_outputs()
        self._release_held_log()
        self._initialization_mode = False
        self._step_mode = True

    def _initialize_outputs(self) -> None:
        # Messages of a trial run are held until the run stands (exit, or an error): one set in the log.
        self._held_log = []
        try:
            self.check_parameters()
            self.initialize()
        except ValueError as exc:
            self._release_held_log()  # the messages before the failure belong to it
            self.log(self._short_message(exc), Fmi2Status.error)
            # For an FMI binary that honours them: report fmi2Error, the message is already in the log.
            exc.fmi2_status, exc.logged = int(Fmi2Status.error), True
            raise
        except Exception:
            self._release_held_log()
            self.log(f"{type(self).__name__}: initialization failed:\n{traceback.format_exc()}", Fmi2Status.error)
            raise
        self._outputs_stale = False

    def _release_held_log(self) -> None:
        held, self._held_log = self._held_log, None
        for args in held or ():
            self.log(*args)

    def log(self, msg: str, status: Fmi2Status = Fmi2Status.ok, category: str | None = None, debug=None):
        if self._held_log is not None:
            self._held_log.append((msg, status, category))
            return
        super().log(msg, status, category)

    def _short_message(self, exc: ValueError) -> str:
        prefix = f"{type(self).__name__}: "
        text = " ".join(str(exc).split())  # one line
        return text if text.startswith(prefix) else prefix + text

    def do_step(self, current_time: float, step_size: float) -> bool:
        # A failed step is fmi2Error: the exception, already logged, goes on marked so that our FMI binary returns
        # that status and keeps the instance. (Returning False would mean fmi2Discard, which FMI 2.0 and our
        # binary take, with fmi2Terminated, as the FMU asking to end the simulation: a normal end.)
        try:
            self.step(current_time, step_size)
        except UsageError as exc:
            self.log(f"{self._short_message(exc)} (do_step at t={current_time:.9g})", Fmi2Status.error)
            exc.fmi2_status, exc.logged = int(Fmi2Status.error), True
            raise
        except Exception as exc:
            self.log(f"{type(self).__name__}: do_step at t={current_time:.9g} failed:\n{traceback.format_exc()}",
                     Fmi2Status.error)
            exc.fmi2_status, exc.logged = int(Fmi2Status.error), True
            raise
        return True

    def check_constant_step(self, grid_step: float | None, step_size: float) -> bool:
        """For ``constant_step`` FMUs: True when ``grid_step`` is None (the first step sets the grid); UsageError
        when a later step differs from it."""
        if grid_step is None:
            if not (step_size > 0.0 and math.isfinite(step_size)):
                raise UsageError(f"do_step with step size {step_size!r} s: the step must be positive")
            return True
        if abs(step_size - grid_step) > 1e-9 * grid_step:
            raise UsageError(f"do_step with step size {step_size!r} s, but the first step was {grid_step!r} s: "
                             "this FMU keeps its history on the grid of its first step, so every step must have "
                             "that size")
        return False

    def follow_host_grid(self, step_size: float) -> None:
        """For FMUs that keep a history on their step grid (Predictor, IbvsController): at the first step, build
        the model again on the host's step (``self._build(step)``) from the same first sample
        (``self.first_sample``) it started from on a provisional grid; later steps must have that size."""
        if self.check_constant_step(self.grid_step, step_size):
            try:
                model = self._build(step_size)
            except ValueError as exc:  # a delay off the host's grid
                raise UsageError(f"{exc}; the step is the host's (first do_step)") from None
            model.start(self.first_sample)
            self.model, self.grid_step = model, step_size

    # ------------------------------------------------------------------ FMU state
    def _get_fmu_state(self) -> dict[str, Any]:
        state = super()._get_fmu_state()
        names = list(self.hidden_state) + self._arrays
        return {"variables": state, "hidden": {name: copy.deepcopy(getattr(self, name)) for name in names}}

    def _set_fmu_state(self, state: dict[str, Any]) -> None:
        super()._set_fmu_state(state["variables"])
        for name, value in state["hidden"].items():
            if name in self._arrays:
                _assign_in_place(getattr(self, name), value)  # models and closures hold these arrays
            else:
                setattr(self, name, copy.deepcopy(value))
        self._outputs_stale = False  # the state holds its outputs, also when taken in Initialization Mode

    @classmethod
    def _fmu_state_to_bytes(cls, state: dict[str, Any]) -> bytes:
        return encode_state(state, cls._state_identity or cls.__name__)

    @classmethod
    def _fmu_state_from_bytes(cls, data: bytes) -> dict[str, Any]:
        state = decode_state(data, cls._state_identity or cls.__name__)
        if not (isinstance(state, dict) and set(state) == {"variables", "hidden"}
                and isinstance(state["variables"], dict) and isinstance(state["hidden"], dict)):
            raise StateFormatError(f"{cls.__name__}: serialized FMU state has not the structure of a state "
                                   "(variables, hidden)")
        return state
