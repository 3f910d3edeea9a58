"""Base class of every component FMU: the thin pythonfmu layer over the model math.

The component scripts in ``fmus/components`` subclass :class:`FmuShell`; the build step bundles this module
(and the model modules a component imports) into the FMU under a package name unique to that FMU, because
pythonfmu FMUs share one interpreter and its module table.

What the shell adds over ``pythonfmu.Fmi2Slave``:

* every variable gets an explicit variability and initial attribute, and ``to_xml`` writes the
  ``ModelStructure`` that pythonfmu leaves out (output dependencies and ``InitialUnknowns``), so the FMU
  validates clean and an importer can tell direct feedthrough from state outputs;
* vector and matrix variables use FMI structured names ``u[1]``, ``A[2,3]`` (1-based), backed by numpy arrays;
* units and bounds (see "Units, bounds and allowed strings" below), checked again inside the FMU, and a
  ``DefaultExperiment`` (start 0, ``default_stop_time``, ``default_step``: the step of the shipped scenarios);
* outputs are valid in Initialization Mode: a read between ``fmi2EnterInitializationMode`` and
  ``fmi2ExitInitializationMode`` runs ``initialize()`` on the current parameters and inputs (again after any
  set), so a host that reads outputs there (libcosim does) gets the values it would read right after exit,
  bit for bit; ``initialize()`` therefore builds everything afresh from the parameters. Log messages of those
  trial runs are held back and only those of the run that stands are emitted, once;
* errors: a bad parameter (``ParameterError``, or a ``ValueError`` raised while building the model) is logged
  as one line ``QuadrotorPlant: parameter arm_length = 0: must be > 0``, a ``UsageError`` in ``do_step`` (a
  step the FMU cannot take) likewise; any other exception is logged with its traceback. ``do_step`` returns
  ``False`` after logging (the importer gets ``fmi2Error``/``fmi2Discard``, the instance stays alive). A failed
  initialization and refused state bytes (below) raise: pythonfmu's binary turns every exception into
  ``fmi2Fatal``, its only way to fail ``fmi2ExitInitializationMode`` and ``fmi2DeSerializeFMUstate``. Those
  exceptions carry ``fmi2_status = 3`` (fmi2Error) and ``logged`` (True when the FMU has already logged the
  one-line message), for an FMI binary that returns that status instead and keeps the instance alive;
* ``fmi2Get*``/``fmi2Set*`` move a whole vector per call: each list of value references a host passes is
  compiled once into an access plan (a slice or index array of the numpy array behind ``u[1]``..``u[n]``,
  one ``attrgetter`` for scalar attributes, the variable's own getter/setter for anything else) and the plan
  is cached by the tuple of references (from a list's second call on, up to 256 lists per call type; other
  calls go element by element), so a call costs one numpy slice instead of a Python getter, setter and
  ``isinstance`` per value (pythonfmu's ``get_real``/``set_real``). Values and the order of effects are
  those of pythonfmu's loop (bit for bit; a repeated reference is set in order, the last value stays). A
  reference that names no variable, or one that cannot be set (a vector output element, a constant), is
  logged as one line and raised with ``fmi2_status`` = fmi2Error before anything is set (the instance stays
  usable); a variable of another type is pythonfmu's TypeError (fmi2Fatal). The
  components whose model math runs on floats (``list_ports = True``) keep their vector inputs and outputs as
  Python lists of floats instead, and a plan moves a list slice: no numpy<->float conversion on either side;
  for them our binary gets each Real reference list as one function written out for it (``_qcs_written_out``);
* parameters in Step Mode (after ``fmi2ExitInitializationMode``): a host may set a parameter declared
  ``tunable=True`` (variability ``tunable``) between two steps; the value is checked against its declared
  bounds and given to the component's :meth:`FmuShell.retune`, which makes the model use it from the next
  ``fmi2DoStep`` on (the outputs already computed for the current communication point stay as they are). A
  fixed parameter, a value out of bounds or one ``retune`` refuses is logged as one line naming the parameter
  and answered fmi2Error, nothing changed (the instance stays usable; pythonfmu's own binary, used only
  without gcc, makes every exception fmi2Fatal). Before and in Initialization Mode every parameter is set
  freely: ``initialize()`` builds the model from them;
* ``getFMUstate``/``setFMUstate`` also capture the hidden state named in ``hidden_state`` (integrators,
  delay buffers, random generators) by deep copy; ``fmi2SerializeFMUstate`` writes it in the format below,
  never with pickle, so deserializing bytes from elsewhere cannot run code.

Units, bounds and allowed strings
---------------------------------
``add_parameter``/``add_array_parameter`` (and the input/output helpers) take ``unit=`` (written as the ``unit``
attribute, with a ``UnitDefinitions`` entry and its SI base-unit exponents), ``min=``/``max=`` (the FMI 2.0
attributes of the ``Real``/``Integer`` element, inclusive; for an array, bounds of every element) and
``exclusive_min=True`` when the lower bound itself is not allowed (``arm_length > 0``: the XML says
``min="0"``, the FMU refuses 0). FMI 2.0 has no attribute for the allowed values of a String parameter; they
are declared in the vendor annotation of this tool (FMI allows one element inside a ``Tool``)::

    <VendorAnnotations>
      <Tool name="quadrotor-cosim">
        <ParameterChecks>
          <String variable="form" allowed="known_delay known_delay_control unknown_lambda unknown_delay"/>
          <ExclusiveMin variable="arm_length"/>
          <ExclusiveMin variable="J"/>
        </ParameterChecks>
      </Tool>
    </VendorAnnotations>

``String/@allowed`` is the space-separated list of every accepted value (the values contain no spaces);
``ExclusiveMin`` says that the variable's ``min`` itself is refused (``value > min``). ``variable`` is the
name of a scalar variable or the base name of an array parameter (``J`` for ``J[1]``..``J[3]``). Before
initializing, the FMU checks every declared bound and allowed string and fails with a ``ParameterError``
naming the variable (an importer can check the same before instantiating: ``min``/``max`` from the
ScalarVariable's type element, the rest from this annotation).

Serialized FMU state (format version 1)
---------------------------------------
``b"QCSSTATE"``, then little-endian uint16 format version, uint16 length + UTF-8 identity (model identifier and
GUID: the GUID derives from the source hash, so a state only loads into the same build of the same FMU),
uint64 length + UTF-8 JSON document, then a blob of raw array bytes. The JSON encodes the state dictionary:
JSON scalars as themselves, every other value as an object tagged ``"$"``: ``float`` (non-finite), ``list``,
``tuple``, ``dict`` (keys and values as lists), ``deque``, ``ndarray`` (dtype, shape, order, offset and size
in the blob, little-endian), ``npscalar``, ``generator`` (a numpy Generator: bit-generator name and state),
``object`` (a class of this FMU's own bundled package, by ``module:qualname``, and its attributes), ``enum``,
``function`` (a function of the bundled package, by name) and ``ref`` (a value met before, so shared
references stay shared, as with deepcopy). Decoding creates no class outside that package and calls no
constructor; anything else (wrong magic, version, identity, truncated or malformed document) is refused with
a ``StateFormatError`` naming the problem.
"""
from __future__ import annotations

import collections
import copy
import enum
import json
import keyword
import math
import operator
import os
import struct
import sys
import traceback
import types
import uuid
from typing import Any, Iterable
from xml.etree.ElementTree import Element, SubElement

import numpy as np
from pythonfmu import Boolean, Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Integer, Real, String
from pythonfmu.default_experiment import DefaultExperiment
from pythonfmu.enums import Fmi2Status

BUILD_INFO_FILE = "qcs_build.json"
TOOL_NAME = "quadrotor-cosim"
_GUID_NAMESPACE = uuid.UUID("6f0c1f0e-4d35-4c53-9a3e-3c6b1f1d2a11")
# The package this module was bundled in ("fmus" in the source tree, qcs_<id>_<hash> inside an FMU): the only
# place classes and functions of a serialized state may come from.
_PACKAGE = __name__.rpartition(".")[0] or __name__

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

    fmi2_status = int(Fmi2Status.error)  # see "Errors and the FMI binary" in the module docstring
    logged = True


class StateFormatError(ValueError):
    """Bytes given to fmi2DeSerializeFMUstate that are not a state of this FMU."""

    fmi2_status = int(Fmi2Status.error)  # see "Errors and the FMI binary" in the module docstring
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


class FmuShell(Fmi2Slave):
    """pythonfmu slave with the conventions of this project (see module docstring)."""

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

    # ------------------------------------------------------------------ variable access (FMI get/set)
    def register_variable(self, var, nested: bool = True):
        # Where the value lives, for the access plans: an element of a numpy array attribute (the closures
        # of _element_getter/_element_setter say which), a plain attribute of self (pythonfmu's default
        # getter/setter), or a getter/setter of the subclass's own, called as pythonfmu would.
        on_self = not (nested and "." in var.name)
        default_getter, default_setter = var.getter is None and on_self, var.setter is None and on_self
        super().register_variable(var, nested)
        element = getattr(var.getter, "qcs_element", None)
        if element is not None:
            read = (_ELEMENT,) + element
        elif default_getter:
            read = (_ATTRIBUTE, var.local_name)
        else:
            read = (_CALL, var.getter)
        element = getattr(var.setter, "qcs_element", None)
        if var.setter is None:
            write = None
        elif element is not None:
            write = (_ELEMENT,) + element
        elif default_setter:
            write = (_ATTRIBUTE, var.local_name)
        else:
            write = (_CALL, var.setter)
        self._qcs_access[var.value_reference] = (_type_code(var), read, write)
        for plans in self._qcs_plans + self._qcs_seen:
            plans.clear()

    def get_real(self, vrs):
        if self._initialization_mode and self._outputs_stale:
            self._initialize_outputs()
        plan = self._qcs_plans[_REAL].get(key := tuple(vrs))
        if plan is None:
            plan = self._qcs_plan(_GET + _REAL, key)
            if plan is None:
                return self._qcs_direct_get(key, _REAL, float)
        if plan.__class__ is list:  # one slice of one float64 array: the vector-port case, without a loop
            array = getattr(self, plan[0])
            if array.__class__ is list:  # list_ports: it holds floats
                return array[plan[1]]
            if array.__class__ is np.ndarray and array.dtype is _FLOAT64:
                return array[plan[1]].tolist()
            return _run_get(self, (plan[2],), float)
        return _run_get(self, plan, float)

    def get_integer(self, vrs):
        return self._qcs_get(vrs, _INTEGER, int)

    def get_boolean(self, vrs):
        return self._qcs_get(vrs, _BOOLEAN, bool)

    def get_string(self, vrs):
        return self._qcs_get(vrs, _STRING, str)

    def _qcs_get(self, vrs, code: int, convert):
        if self._initialization_mode and self._outputs_stale:
            self._initialize_outputs()
        plan = self._qcs_plans[code].get(key := tuple(vrs))
        if plan is None:
            plan = self._qcs_plan(_GET + code, key)
            if plan is None:
                return self._qcs_direct_get(key, code, convert)
        if plan.__class__ is list:
            plan = (plan[2],)
        return _run_get(self, plan, convert)

    def set_real(self, vrs, values):
        self._outputs_stale = True
        plan = self._qcs_plans[_SET + _REAL].get(key := tuple(vrs))
        if plan is None or len(values) != len(key):
            plan = self._qcs_plan(_SET + _REAL, key, len(values))
            if plan is None:
                return self._qcs_direct_set(key, values, _REAL)
        if plan.__class__ is list:  # all values into one slice of one array (as many values as the slice holds)
            array = getattr(self, plan[0])
            if array.__class__ is np.ndarray or array.__class__ is list:
                array[plan[1]] = values
                return
            plan = (plan[2],)
        _run_set(self, plan, values)

    def set_integer(self, vrs, values):
        self._qcs_set(vrs, values, _INTEGER)

    def set_boolean(self, vrs, values):
        self._qcs_set(vrs, values, _BOOLEAN)

    def set_string(self, vrs, values):
        self._qcs_set(vrs, values, _STRING)

    def _qcs_set(self, vrs, values, code: int) -> None:
        self._outputs_stale = True
        plan = self._qcs_plans[_SET + code].get(key := tuple(vrs))
        if plan is None or len(values) != len(key):
            plan = self._qcs_plan(_SET + code, key, len(values))
            if plan is None:
                return self._qcs_direct_set(key, values, code)
        if plan.__class__ is list:
            plan = (plan[2],)
        _run_set(self, plan, values)

    def _qcs_access_function(self, slot: int, vrs):
        """For our FMI binary (fmus/native/pythonfmu_export): a function that does what ``get_<type>(vrs)``
        (slot 0-3: Real, Integer, Boolean, String) or ``set_<type>(vrs, values)`` (slot 4-7) does, with the
        references bound. The binary asks once per list of references it is given and keeps the function, so a
        call skips the method lookup, the tuple and the plan cache; the plan and its effects are the same.
        None when the shell keeps no plan for them (yet): the binary then makes this one call through
        get_<type>/set_<type>, and asks again next time."""
        key, code = tuple(vrs), slot & 3
        plan = self._qcs_plans[slot].get(key)
        if plan is None:
            plan = self._qcs_plan(slot, key, len(key), note=False)  # get_<type>/set_<type> will note them
            if plan is None:
                return None
        if self.list_ports and code == _REAL and plan.__class__ is tuple:
            written = self._qcs_written_out(slot, key)
            if written is not None:
                return written
        if slot & _SET:
            if plan.__class__ is list:
                name, selection, step = plan

                def set_slice(values):
                    self._outputs_stale = True
                    array = getattr(self, name)
                    if array.__class__ is np.ndarray or array.__class__ is list:
                        array[selection] = values
                    else:
                        _run_set(self, (step,), values)
                return set_slice

            def set_values(values):
                self._outputs_stale = True
                _run_set(self, plan, values)
            return set_values
        convert = (float, int, bool, str)[code]
        if plan.__class__ is list:
            name, selection, step = plan
            steps = (step,)

            def get_slice():
                if self._initialization_mode and self._outputs_stale:
                    self._initialize_outputs()
                array = getattr(self, name)
                if array.__class__ is list:
                    return array[selection]
                if array.__class__ is np.ndarray and array.dtype is _FLOAT64:
                    return array[selection].tolist()
                return _run_get(self, steps, convert)
            return get_slice

        def get_values():
            if self._initialization_mode and self._outputs_stale:
                self._initialize_outputs()
            return _run_get(self, plan, convert)
        return get_values

    def _qcs_written_out(self, slot: int, vrs: tuple):
        """For list_ports components: the Real get or set of ``vrs`` as one function written out for them, one
        list slice per run of consecutive elements of a port and one attribute per scalar (what the plan does,
        without walking its steps: about half the cost); None when the references are not all list elements
        and plain attributes (parameters, getters of their own), which then keep the plan."""
        setting = bool(slot & _SET)
        if any(vr in self._parameter_of for vr in vrs):
            return None
        runs: list[list] = []  # [name, first index, end index, first position] or [name, None, None, position]
        for position, storage in enumerate(self._qcs_checked(vrs, _REAL, setting)):
            kind, name = storage[0], storage[1]
            if kind == _CALL or not (name.isidentifier() and not keyword.iskeyword(name)):
                return None
            if kind == _ELEMENT:
                if getattr(self, name).__class__ is not list or len(storage[2]) != 1:
                    return None
                i, last = storage[2][0], runs[-1] if runs else None
                if last and last[0] == name and last[1] is not None and last[2] == i \
                        and last[3] + (last[2] - last[1]) == position:
                    last[2] = i + 1
                else:
                    runs.append([name, i, i + 1, position])
            else:
                runs.append([name, None, None, position])
        if setting:
            lines = ["o._outputs_stale = True"]
            for name, first, end, position in runs:
                lines.append(f"o.{name} = v[{position}]" if first is None else
                             f"o.{name}[{first}:{end}] = v[{position}:{position + end - first}]")
            source = "def access(v):\n    " + "\n    ".join(lines) + "\n"
        else:
            parts = [f"float(o.{name})" if first is None else f"*o.{name}[{first}:{end}]"
                     for name, first, end, _ in runs]
            source = ("def access():\n    if o._initialization_mode and o._outputs_stale:\n"
                      "        o._initialize_outputs()\n    return [" + ", ".join(parts) + "]\n")
        namespace = {"o": self}
        exec(compile(source, f"<{type(self).__name__} access plan>", "exec"), namespace)  # noqa: S102
        return namespace["access"]

    def _qcs_refuse(self, function: str, vr, problem: str) -> VariableAccessError:
        known = isinstance(vr, (int, np.integer)) and vr in self._qcs_access
        name = f"{self.vars[vr].name} (value reference {vr})" if known else f"value reference {vr!r}"
        message = f"{type(self).__name__}: {function}: {name} {problem}"
        self.log(message, Fmi2Status.error)
        return VariableAccessError(message)

    def _qcs_checked(self, vrs: tuple, code: int, setting: bool) -> list[tuple]:
        """The storage of each value reference, or VariableAccessError (logged) for the first bad one."""
        function = f"fmi2{'Set' if setting else 'Get'}{_TYPE_NAMES[code]}"
        out = []
        for vr in vrs:
            access = self._qcs_access.get(vr) if isinstance(vr, (int, np.integer)) else None
            if access is None:
                raise self._qcs_refuse(function, vr, f"is not a variable of this FMU (value references are "
                                                 f"0..{len(self._qcs_access) - 1})")
            if access[0] != code:
                # pythonfmu's TypeError, without an fmi2_status: fmi2Fatal, as it always was (the C host tests
                # take it as their example of an exception the binary cannot recover from)
                raise TypeError(f"Variable with valueReference={vr} is not of type {_TYPE_NAMES[code]}!")
            storage = access[2] if setting else access[1]
            if storage is None:
                raise self._qcs_refuse(function, vr, "cannot be set (an output or a constant)")
            out.append(storage)
        return out

    # Compiling a plan costs several us (more than pythonfmu's loop over a few values), so a list of references
    # gets one from its second call on: lists a host passes once (start values set one by one) go element by
    # element and take no room; and past _MAX_PLANS lists (a host whose changed subset of many inputs varies
    # from step to step) new ones go element by element too, at about the cost of pythonfmu's loop, while the
    # plans kept stay.
    def _qcs_plan(self, slot: int, vrs: tuple, n_values: int | None = None, note: bool = True):
        """The plan of ``vrs`` for ``slot`` (compiled and cached now), or None: go element by element."""
        plans, seen = self._qcs_plans[slot], self._qcs_seen[slot]
        if len(plans) >= _MAX_PLANS or (n_values is not None and n_values != len(vrs)):
            return None  # full, or an odd call (values and references of different lengths)
        if vrs not in seen:
            if note:
                if len(seen) >= _MAX_SEEN:
                    seen.clear()
                seen.add(vrs)
            return None
        seen.discard(vrs)
        plan = self._qcs_compile_set(vrs, slot & 3) if slot & _SET else self._qcs_compile_get(vrs, slot & 3)
        plans[vrs] = plan
        return plan

    def _qcs_compile_get(self, vrs: tuple, code: int):
        """The read plan of ``vrs``: steps over runs of adjacent references with the same storage kind."""
        storages = self._qcs_checked(vrs, code, setting=False)
        steps: list[list] = []
        for storage in storages:
            kind = storage[0]
            last = steps[-1] if steps else None
            if kind == _ELEMENT:
                if last and last[0] == _ELEMENT and last[1] == storage[1] and len(last[2][0]) == len(storage[2]):
                    last[2].append(storage[2])
                else:
                    steps.append([_ELEMENT, storage[1], [storage[2]]])
            elif kind == _ATTRIBUTE:
                if last and last[0] == _ATTRIBUTE:
                    last[1].append(storage[1])
                else:
                    steps.append([_ATTRIBUTE, [storage[1]]])
            elif last and last[0] == _CALL:
                last[1].append(storage[1])
            else:
                steps.append([_CALL, [storage[1]]])
        plan = tuple(_finish_get_step(step) for step in steps)
        if len(plan) == 1 and plan[0][0] == _ELEMENT and plan[0][2].__class__ is slice:
            plan = [plan[0][1], plan[0][2], plan[0]]  # the one-slice form (a list): name, slice, the step
        return plan

    def _qcs_compile_set(self, vrs: tuple, code: int):
        """The write plan of ``vrs`` (in order, as pythonfmu's loop: a repeated element of one array run keeps
        its last value)."""
        storages = self._qcs_checked(vrs, code, setting=True)
        steps: list[list] = []
        for position, storage in enumerate(storages):
            kind = storage[0]
            last = steps[-1] if steps else None
            if kind == _ELEMENT:
                if last and last[0] == _ELEMENT and last[1] == storage[1] and len(last[2][0][0]) == len(storage[2]):
                    last[2].append((storage[2], position))
                else:
                    steps.append([_ELEMENT, storage[1], [(storage[2], position)]])
            elif kind == _ATTRIBUTE:
                steps.append([_ATTRIBUTE, storage[1], position])
            else:
                steps.append([_CALL, storage[1], position])
        plan = tuple(_finish_set_step(step) for step in steps)
        parameters = tuple(vr for vr in vrs if vr in self._parameter_of)
        if parameters:  # checked at each call: refused in Step Mode unless tunable, then retuned
            return ((_PARAMETERS, parameters, f"fmi2Set{_TYPE_NAMES[code]}"),) + plan
        if len(plan) == 1 and plan[0][0] == _ELEMENT and plan[0][2].__class__ is slice \
                and plan[0][3] == slice(0, len(vrs)):
            plan = [plan[0][1], plan[0][2], plan[0]]
        return plan

    def _qcs_direct_get(self, vrs: tuple, code: int, convert) -> list:
        out = []
        for storage in self._qcs_checked(vrs, code, setting=False):
            if storage[0] == _ELEMENT:
                array = getattr(self, storage[1])
                out.append(convert(array[storage[2][0] if array.__class__ is list else storage[2]]))
            elif storage[0] == _ATTRIBUTE:
                out.append(convert(getattr(self, storage[1])))
            else:
                out.append(convert(storage[1]()))
        return out

    def _qcs_direct_set(self, vrs: tuple, values, code: int) -> None:
        vrs = vrs[:len(values)]
        if any(vr in self._parameter_of for vr in vrs if isinstance(vr, (int, np.integer))):
            _run_set(self, self._qcs_compile_set(vrs, code), values)  # rare: start values, tunables
            return
        for storage, value in zip(self._qcs_checked(vrs, code, setting=True), values):
            if storage[0] == _ELEMENT:
                array = getattr(self, storage[1])
                array[storage[2][0] if array.__class__ is list else storage[2]] = value
            elif storage[0] == _ATTRIBUTE:
                setattr(self, storage[1], value)
            else:
                storage[1](value)

    def _set_parameters(self, vrs: tuple, function: str, plan: tuple, values) -> None:
        """Run a set plan that includes the parameters ``vrs``. Before and in Initialization Mode they are set
        as any variable (initialize() builds the model from them). In Step Mode a fixed parameter is refused
        (logged, fmi2Error) before anything is set; tunable ones are set, checked against their declared bounds
        and given to :meth:`retune`; if either refuses, the old values are put back (logged, fmi2Error)."""
        if not self._step_mode:
            _run_set(self, plan, values)
            return
        for vr in vrs:
            if self._parameter_of[vr] not in self._tunable:
                tunable = ", ".join(sorted(self._tunable)) or "none"
                raise self._qcs_refuse(function, vr, f"is a fixed parameter: it can only be set before "
                                                     f"fmi2ExitInitializationMode (tunable parameters of this FMU: "
                                                     f"{tunable})")
        changed = {self._parameter_of[vr] for vr in vrs}
        old = {name: copy.copy(getattr(self, name)) for name in changed}
        _run_set(self, plan, values)
        try:
            for name in sorted(changed):
                self._check_parameter(name)
            self.retune(changed)
        except ValueError as exc:
            for name, value in old.items():
                if name in self._arrays:
                    _assign_in_place(getattr(self, name), value)  # models and closures hold these arrays
                else:
                    setattr(self, name, value)
            message = f"{self._short_message(exc)} ({function} in Step Mode; the previous value is kept)"
            self.log(message, Fmi2Status.error)
            raise VariableAccessError(message) from None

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

    # ------------------------------------------------------------------ model description
    def to_xml(self, model_options: dict[str, str] = dict()) -> Element:  # noqa: B006 (pythonfmu's signature)
        root = super().to_xml(model_options)
        if self.constant_step:
            root.find("CoSimulation").set("canHandleVariableCommunicationStepSize", "false")
        index_of = {v.name: i + 1 for i, v in enumerate(self.vars.values())}
        self._write_units_and_bounds(root)
        structure = root.find("ModelStructure")
        for child in list(structure):
            structure.remove(child)
        if self._outputs:
            outputs = SubElement(structure, "Outputs")
            for name, deps in self._outputs.items():
                attrib = {"index": str(index_of[name])}
                if deps is not None:
                    expanded = self._expand_inputs(deps)
                    attrib["dependencies"] = " ".join(str(index_of[d]) for d in expanded)
                    attrib["dependenciesKind"] = " ".join("dependent" for _ in expanded)
                SubElement(outputs, "Unknown", attrib)
            # Calculated outputs must be listed as initial unknowns (FMI 2.0 section 2.2.8); pythonfmu omits them.
            initial = SubElement(structure, "InitialUnknowns")
            for name in sorted(self._outputs, key=index_of.get):
                SubElement(initial, "Unknown", {"index": str(index_of[name])})
        return root

    def _write_units_and_bounds(self, root: Element) -> None:
        used_units: set[str] = set()
        for element in root.find("ModelVariables"):
            attribute = self._element_of.get(element.get("name"))
            declared = self._declared.get(attribute) if attribute else None
            if declared is None:
                continue
            typed = element[0]  # the Real / Integer / Boolean / String child
            if declared.unit is not None and typed.tag == "Real":
                typed.set("unit", declared.unit)
                used_units.add(declared.unit)
            if typed.tag in ("Real", "Integer"):
                if declared.min is not None:
                    typed.set("min", _xml_number(declared.min, typed.tag))
                if declared.max is not None:
                    typed.set("max", _xml_number(declared.max, typed.tag))
        children = list(root)
        # FMI 2.0 order: CoSimulation, UnitDefinitions, TypeDefinitions, LogCategories, DefaultExperiment,
        # VendorAnnotations, ModelVariables, ModelStructure.
        if used_units:
            units = Element("UnitDefinitions")
            for name in sorted(used_units):
                unit = SubElement(units, "Unit", {"name": name})
                exponents = UNITS[name]
                if exponents is not None:
                    SubElement(unit, "BaseUnit", {k: str(v) for k, v in exponents.items()})
            root.insert(children.index(root.find("CoSimulation")) + 1, units)
        strings = [(n, d) for n, d in self._declared.items() if d.allowed is not None]
        exclusive = [(n, d) for n, d in self._declared.items() if d.exclusive_min]
        if strings or exclusive:
            annotations = Element("VendorAnnotations")
            tool = SubElement(annotations, "Tool", {"name": TOOL_NAME})
            checks = SubElement(tool, "ParameterChecks")
            for name, declared in strings:
                SubElement(checks, "String", {"variable": name, "allowed": " ".join(declared.allowed)})
            for name, _ in exclusive:
                SubElement(checks, "ExclusiveMin", {"variable": name})
            root.insert(list(root).index(root.find("ModelVariables")), annotations)

    def _expand_inputs(self, deps: tuple[str, ...]) -> list[str]:
        # A dependency may name a whole vector input ("u" for u[1]..u[n]).
        out: list[str] = []
        for d in deps:
            if d in self._inputs:
                out.append(d)
            else:
                members = [n for n in self._inputs if n.startswith(d + "[")]
                if not members:
                    raise ValueError(f"output dependency {d!r} names no input of {type(self).__name__}")
                out.extend(members)
        return out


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


# ---------------------------------------------------------------------------------------------- access plans
# Storage kinds: an element (name, index) of a numpy array attribute, a plain attribute, a getter/setter call.
_ELEMENT, _ATTRIBUTE, _CALL = 0, 1, 2
_PARAMETERS = 3  # first step of a set plan that includes parameters: (kind, value references, function name)
_REAL, _INTEGER, _BOOLEAN, _STRING = 0, 1, 2, 3
_GET, _SET = 0, 4
_TYPE_NAMES = ("Real", "Integer", "Boolean", "String")
_FLOAT64 = np.dtype(np.float64)
_MAX_PLANS = 256  # lists of references with a plan, per call type
_MAX_SEEN = 4096  # lists remembered as met once, per call type


def _type_code(var) -> int:
    for code, cls in enumerate((Real, Integer, Boolean, String)):
        if isinstance(var, cls):
            return code
    raise TypeError(f"unsupported variable type {type(var).__name__} ({var.name})")


def _array_selection(indices: list[tuple[int, ...]]):
    """A slice when the indices are consecutive elements of a vector, else a tuple of index arrays (numpy
    returns and assigns the elements in the order listed)."""
    if len(indices[0]) == 1:
        first = indices[0][0]
        if all(index[0] == first + i for i, index in enumerate(indices)):
            return slice(first, first + len(indices))
    return tuple(np.array(axis, dtype=np.intp) for axis in zip(*indices))


def _finish_get_step(step: list) -> tuple:
    """(kind, what, how, count): an array's name, its selection and the element indices; an attrgetter of the
    attribute names; the getters to call."""
    if step[0] == _ELEMENT:
        return (_ELEMENT, step[1], _array_selection(step[2]), tuple(step[2]))
    what = tuple(step[1]) if step[0] == _CALL else operator.attrgetter(*step[1])
    return (step[0], what, None, len(step[1]))


def _finish_set_step(step: list) -> tuple:
    """(kind, name, selection, which values, ((index, position), ...)) for an array run; (kind, name or
    setter, position) otherwise."""
    if step[0] != _ELEMENT:
        return tuple(step)
    last: dict[tuple, int] = {}
    for index, position in step[2]:
        last.pop(index, None)  # a repeated element: its last value is the one that stays, as in a loop
        last[index] = position
    positions = list(last.values())
    first = positions[0]
    if positions == list(range(first, first + len(positions))):
        picked = slice(first, first + len(positions))
    else:
        picked = operator.itemgetter(*positions) if len(positions) > 1 else slice(first, first + 1)
    return (_ELEMENT, step[1], _array_selection(list(last)), picked, tuple(last.items()))


def _run_get(owner: FmuShell, plan: tuple, convert) -> list:
    out: list = []
    for kind, what, how, extra in plan:
        if kind == _ELEMENT:
            array = getattr(owner, what)
            if array.__class__ is np.ndarray:
                values = array[how].tolist()  # Python scalars; for float64, bit-identical to float(array[i])
                out += values if convert is float and array.dtype is _FLOAT64 else map(convert, values)
            elif array.__class__ is list and how.__class__ is slice:  # list_ports: floats already
                out += array[how]
            else:  # not a plain ndarray (a subclass, or replaced by the component): index it as pythonfmu would
                out += [convert(array[index[0] if array.__class__ is list else index]) for index in extra]
        elif kind == _ATTRIBUTE:
            values = what(owner)
            if extra == 1:
                out.append(convert(values))
            else:
                out += map(convert, values)
        else:
            out += [convert(getter()) for getter in what]
    return out


def _run_set(owner: FmuShell, plan: tuple, values) -> None:
    for step in plan:
        kind = step[0]
        if kind == _PARAMETERS:  # the plan sets parameters: checked and applied as one (FmuShell._set_parameters)
            owner._set_parameters(step[1], step[2], plan[1:], values)
            return
        if kind == _ELEMENT:
            picked, array = step[3], getattr(owner, step[1])
            if array.__class__ is np.ndarray or (array.__class__ is list and step[2].__class__ is slice):
                array[step[2]] = values[picked] if picked.__class__ is slice else picked(values)
            else:  # not a plain ndarray (a subclass, or replaced by the component): as pythonfmu's setter
                for index, position in step[4]:
                    array[index[0] if array.__class__ is list else index] = values[position]
        elif kind == _ATTRIBUTE:
            setattr(owner, step[1], values[step[2]])
        else:
            step[1](values[step[2]])


# ---------------------------------------------------------------------------------------------- state codec
STATE_MAGIC = b"QCSSTATE"
STATE_FORMAT_VERSION = 1
_BIT_GENERATORS = ("PCG64", "PCG64DXSM", "MT19937", "Philox", "SFC64")
_MAX_DEPTH = 200


def encode_state(state: Any, identity: str) -> bytes:
    """Bytes of ``state`` in the serialized-state format (module docstring)."""
    encoder = _StateEncoder()
    document = json.dumps(encoder.encode(state, 0), allow_nan=False, separators=(",", ":")).encode("utf-8")
    ident = identity.encode("utf-8")
    return (STATE_MAGIC + struct.pack("<HH", STATE_FORMAT_VERSION, len(ident)) + ident
            + struct.pack("<Q", len(document)) + document + bytes(encoder.blob))


def decode_state(data: bytes, identity: str) -> Any:
    """The state encoded in ``data``; StateFormatError unless it is a well-formed state of ``identity``."""
    data = bytes(data)
    fixed = len(STATE_MAGIC) + 4
    if data[:len(STATE_MAGIC)] == STATE_MAGIC and len(data) < fixed:
        raise StateFormatError(f"serialized FMU state is truncated ({len(data)} bytes, shorter than its header)")
    if data[:len(STATE_MAGIC)] != STATE_MAGIC:
        raise StateFormatError(f"not a serialized FMU state of this tool (no {STATE_MAGIC.decode()} header; "
                               "states of other FMUs and pickles are refused)")
    version, ident_len = struct.unpack_from("<HH", data, len(STATE_MAGIC))
    if version != STATE_FORMAT_VERSION:
        raise StateFormatError(f"serialized FMU state has format version {version}; this FMU reads version "
                               f"{STATE_FORMAT_VERSION}")
    if len(data) < fixed + ident_len + 8:
        raise StateFormatError("serialized FMU state is truncated (header)")
    found = data[fixed:fixed + ident_len].decode("utf-8", "replace")
    if found != identity:
        raise StateFormatError(f"serialized FMU state belongs to {found!r}, not to this FMU ({identity!r}); a "
                               "state only loads into the build it came from")
    (doc_len,) = struct.unpack_from("<Q", data, fixed + ident_len)
    start = fixed + ident_len + 8
    if len(data) < start + doc_len:
        raise StateFormatError(f"serialized FMU state is truncated ({len(data)} bytes, the document alone "
                               f"ends at byte {start + doc_len})")
    try:
        document = json.loads(data[start:start + doc_len].decode("utf-8"),
                              parse_constant=_refuse_constant)
    except (UnicodeDecodeError, ValueError, RecursionError) as exc:
        raise StateFormatError(f"serialized FMU state: malformed document ({type(exc).__name__}: {exc})") from None
    decoder = _StateDecoder(memoryview(data)[start + doc_len:])
    try:
        return decoder.decode(document, 0)
    except StateFormatError:
        raise
    except (KeyError, TypeError, ValueError, IndexError, AttributeError, RecursionError) as exc:
        raise StateFormatError(f"serialized FMU state: malformed value ({type(exc).__name__}: {exc})") from None


def _refuse_constant(name: str):
    raise StateFormatError(f"serialized FMU state: {name} is not a JSON value")


def _allowed_module(module: str) -> bool:
    return module == _PACKAGE or module.startswith(_PACKAGE + ".")


class _StateEncoder:
    def __init__(self):
        self.blob = bytearray()
        self.ids: dict[int, int] = {}
        self.alive: list[Any] = []  # keeps encoded objects alive so that their id()s stay unique

    def _register(self, value: Any) -> int | None:
        key = id(value)
        if key in self.ids:
            return self.ids[key]
        self.ids[key] = len(self.ids)
        self.alive.append(value)
        return None

    def encode(self, value: Any, depth: int) -> Any:
        if depth > _MAX_DEPTH:
            raise ValueError("FMU state nested too deeply to serialize")
        t = type(value)
        if value is None or t is bool or t is int or t is str:
            return value
        if t is float:
            return value if math.isfinite(value) else {"$": "float", "v": repr(value)}
        if t is tuple:
            return {"$": "tuple", "v": [self.encode(v, depth + 1) for v in value]}
        if isinstance(value, np.generic):
            scalar = np.asarray(value)
            return {"$": "npscalar", "dtype": scalar.dtype.newbyteorder("<").str,
                    "hex": scalar.astype(scalar.dtype.newbyteorder("<")).tobytes().hex()}
        if isinstance(value, enum.Enum):
            return {"$": "enum", "class": self._class_name(t), "name": value.name}
        if isinstance(value, (types.FunctionType, type)):
            return {"$": "function", "name": self._class_name(value)}
        seen = self._register(value)
        if seen is not None:
            return {"$": "ref", "id": seen}
        ref = self.ids[id(value)]
        if t is list:
            return {"$": "list", "id": ref, "v": [self.encode(v, depth + 1) for v in value]}
        if t is dict:
            return {"$": "dict", "id": ref, "k": [self.encode(k, depth + 1) for k in value],
                    "v": [self.encode(v, depth + 1) for v in value.values()]}
        if t is collections.deque:
            return {"$": "deque", "id": ref, "maxlen": value.maxlen, "v": [self.encode(v, depth + 1) for v in value]}
        if t is np.ndarray:
            if value.dtype.hasobject or value.dtype.fields is not None:
                raise TypeError(f"cannot serialize an array of dtype {value.dtype}")
            order = "F" if value.flags.f_contiguous and not value.flags.c_contiguous else "C"
            little = value.dtype.newbyteorder("<")
            raw = value.astype(little, copy=False).tobytes(order=order)
            offset = len(self.blob)
            self.blob += raw
            return {"$": "ndarray", "id": ref, "dtype": little.str, "shape": list(value.shape), "order": order,
                    "offset": offset, "nbytes": len(raw)}
        if t is np.random.Generator:
            bit_generator = value.bit_generator
            return {"$": "generator", "id": ref, "bit_generator": type(bit_generator).__name__,
                    "state": self.encode(bit_generator.state, depth + 1)}
        name = self._class_name(t)
        attributes = {}
        if hasattr(value, "__dict__"):
            attributes.update(vars(value))
        for slot in _slots_of(t):
            if hasattr(value, slot):
                attributes[slot] = getattr(value, slot)
        return {"$": "object", "id": ref, "class": name,
                "attributes": {k: self.encode(v, depth + 1) for k, v in attributes.items()}}

    @staticmethod
    def _class_name(obj: Any) -> str:
        module, qualname = getattr(obj, "__module__", ""), getattr(obj, "__qualname__", "")
        if not _allowed_module(module) or "<" in qualname:
            raise TypeError(f"cannot serialize {obj!r}: only classes and functions of {_PACKAGE} are allowed")
        return f"{module}:{qualname}"


class _StateDecoder:
    def __init__(self, blob: memoryview):
        self.blob = blob
        self.objects: dict[int, Any] = {}

    def _remember(self, doc: dict, value: Any) -> Any:
        ref = doc["id"]
        if type(ref) is not int or ref in self.objects:
            raise StateFormatError(f"serialized FMU state: bad or repeated object id {ref!r}")
        self.objects[ref] = value
        return value

    def decode(self, doc: Any, depth: int) -> Any:
        if depth > _MAX_DEPTH:
            raise StateFormatError("serialized FMU state is nested too deeply")
        t = type(doc)
        if doc is None or t is bool or t is int or t is str or t is float:
            return doc
        if t is list:
            raise StateFormatError("serialized FMU state: untagged list")
        if t is not dict or "$" not in doc:
            raise StateFormatError("serialized FMU state: untagged value")
        tag = doc["$"]
        if tag == "float":
            if doc["v"] not in ("nan", "inf", "-inf"):
                raise StateFormatError(f"serialized FMU state: bad float {doc['v']!r}")
            return float(doc["v"])
        if tag == "tuple":
            return tuple(self.decode(v, depth + 1) for v in _items(doc["v"]))
        if tag == "ref":
            if doc["id"] not in self.objects:
                raise StateFormatError(f"serialized FMU state: reference to unknown object {doc['id']!r}")
            return self.objects[doc["id"]]
        if tag == "list":
            out = self._remember(doc, [])
            out.extend(self.decode(v, depth + 1) for v in _items(doc["v"]))
            return out
        if tag == "dict":
            out = self._remember(doc, {})
            keys, values = _items(doc["k"]), _items(doc["v"])
            if len(keys) != len(values):
                raise StateFormatError("serialized FMU state: dict with unequal keys and values")
            for k, v in zip(keys, values):
                out[self.decode(k, depth + 1)] = self.decode(v, depth + 1)
            return out
        if tag == "deque":
            maxlen = doc["maxlen"]
            if maxlen is not None and (type(maxlen) is not int or maxlen < 0):
                raise StateFormatError(f"serialized FMU state: bad deque maxlen {maxlen!r}")
            out = self._remember(doc, collections.deque(maxlen=maxlen))
            out.extend(self.decode(v, depth + 1) for v in _items(doc["v"]))
            return out
        if tag == "ndarray":
            return self._remember(doc, self._array(doc))
        if tag == "npscalar":
            dtype = _plain_dtype(doc["dtype"])
            raw = bytes.fromhex(doc["hex"])
            if len(raw) != dtype.itemsize:
                raise StateFormatError("serialized FMU state: numpy scalar of the wrong size")
            return np.frombuffer(raw, dtype=dtype)[0].astype(dtype.newbyteorder("="))
        if tag == "generator":
            name = doc["bit_generator"]
            if name not in _BIT_GENERATORS:
                raise StateFormatError(f"serialized FMU state: unknown bit generator {name!r}")
            bit_generator = getattr(np.random, name)()
            generator = self._remember(doc, np.random.Generator(bit_generator))
            bit_generator.state = self.decode(doc["state"], depth + 1)
            return generator
        if tag == "enum":
            cls = _resolve(doc["class"])
            if not (isinstance(cls, type) and issubclass(cls, enum.Enum)):
                raise StateFormatError(f"serialized FMU state: {doc['class']} is not an enumeration")
            return cls[doc["name"]]
        if tag == "function":
            found = _resolve(doc["name"])
            if not isinstance(found, (types.FunctionType, type)):
                raise StateFormatError(f"serialized FMU state: {doc['name']} is not a function or class")
            return found
        if tag == "object":
            cls = _resolve(doc["class"])
            if not isinstance(cls, type) or issubclass(cls, enum.Enum):
                raise StateFormatError(f"serialized FMU state: {doc['class']} is not a class")
            obj = self._remember(doc, object.__new__(cls))
            attributes = doc["attributes"]
            if type(attributes) is not dict:
                raise StateFormatError("serialized FMU state: object attributes are not a mapping")
            slots = set(_slots_of(cls))
            for key, value in attributes.items():
                decoded = self.decode(value, depth + 1)
                if key in slots:
                    object.__setattr__(obj, key, decoded)
                elif hasattr(obj, "__dict__"):
                    obj.__dict__[key] = decoded
                else:
                    raise StateFormatError(f"serialized FMU state: {doc['class']} has no attribute {key!r}")
            return obj
        raise StateFormatError(f"serialized FMU state: unknown tag {tag!r}")

    def _array(self, doc: dict) -> np.ndarray:
        dtype = _plain_dtype(doc["dtype"])
        shape = tuple(_items(doc["shape"]))
        if not all(type(n) is int and n >= 0 for n in shape) or doc["order"] not in ("C", "F"):
            raise StateFormatError(f"serialized FMU state: bad array shape {shape!r} or order")
        offset, nbytes = doc["offset"], doc["nbytes"]
        if type(offset) is not int or type(nbytes) is not int or offset < 0 or nbytes != math.prod(shape) * \
                dtype.itemsize or offset + nbytes > len(self.blob):
            raise StateFormatError(f"serialized FMU state is truncated or malformed (array of {nbytes!r} bytes at "
                                   f"{offset!r}, data section of {len(self.blob)} bytes)")
        flat = np.frombuffer(self.blob[offset:offset + nbytes], dtype=dtype)
        return flat.reshape(shape, order=doc["order"]).astype(dtype.newbyteorder("="), order="K", copy=True)


def _items(value: Any) -> list:
    if type(value) is not list:
        raise StateFormatError("serialized FMU state: expected a list")
    return value


def _plain_dtype(text: Any) -> np.dtype:
    if type(text) is not str or len(text) > 8:
        raise StateFormatError(f"serialized FMU state: bad dtype {text!r}")
    try:
        dtype = np.dtype(text)
    except TypeError:
        raise StateFormatError(f"serialized FMU state: bad dtype {text!r}") from None
    if dtype.kind not in "biufc" or dtype.hasobject:
        raise StateFormatError(f"serialized FMU state: dtype {text!r} is not a plain number type")
    return dtype


def _resolve(name: Any) -> Any:
    """A class or function of this FMU's bundled package, named ``module:qualname``; never imports."""
    if type(name) is not str or name.count(":") != 1:
        raise StateFormatError(f"serialized FMU state: bad class name {name!r}")
    module_name, qualname = name.split(":")
    if not _allowed_module(module_name) or module_name not in sys.modules:
        raise StateFormatError(f"serialized FMU state names {name!r}, which is not part of this FMU")
    found: Any = sys.modules[module_name]
    for part in qualname.split("."):
        if not part.isidentifier() or part.startswith("__"):
            raise StateFormatError(f"serialized FMU state: bad class name {name!r}")
        found = getattr(found, part, None)
        if found is None:
            raise StateFormatError(f"serialized FMU state names {name!r}, which does not exist in this FMU")
    if getattr(found, "__module__", None) != module_name:
        raise StateFormatError(f"serialized FMU state names {name!r}, which is not defined in this FMU")
    return found


def _slots_of(cls: type) -> list[str]:
    slots: list[str] = []
    for klass in cls.__mro__:
        declared = klass.__dict__.get("__slots__", ())
        slots.extend([declared] if isinstance(declared, str) else declared)
    return [s for s in slots if s not in ("__dict__", "__weakref__")]
