"""Base class of every component FMU: the thin pythonfmu layer over the model math.

The component scripts in ``fmus/components`` subclass :class:`FmuShell`; the build step bundles this module
(and the model modules a component imports) into the FMU under a package name unique to that FMU, because
pythonfmu FMUs share one interpreter and its module table (see shared/notes/fmi-pitfalls.md).

What the shell adds over ``pythonfmu.Fmi2Slave``:

* every variable gets an explicit variability and initial attribute, and ``to_xml`` writes the
  ``ModelStructure`` that pythonfmu leaves out (output dependencies and ``InitialUnknowns``), so the FMU
  validates clean and an importer can tell direct feedthrough from state outputs;
* vector and matrix variables use FMI structured names ``u[1]``, ``A[2,3]`` (1-based), backed by numpy arrays;
* ``do_step`` catches exceptions, logs the traceback through the FMI logger and returns ``False``, so the
  instance stays alive and the importer gets ``fmi2Error``/``fmi2Discard`` instead of a dead instance;
* outputs are computed in ``exit_initialization_mode`` so they are valid at t = 0;
* ``getFMUstate``/``setFMUstate`` also capture the hidden state named in ``hidden_state`` (integrators,
  delay buffers), serialised with pickle because JSON cannot hold numpy arrays.
"""
from __future__ import annotations

import copy
import json
import os
import pickle
import traceback
import uuid
from typing import Any, Iterable
from xml.etree.ElementTree import Element, SubElement

import numpy as np
from pythonfmu import Boolean, Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Integer, Real, String
from pythonfmu.enums import Fmi2Status

BUILD_INFO_FILE = "qcs_build.json"
_GUID_NAMESPACE = uuid.UUID("6f0c1f0e-4d35-4c53-9a3e-3c6b1f1d2a11")


class FmuShell(Fmi2Slave):
    """pythonfmu slave with the conventions of this project (see module docstring)."""

    #: Attribute names holding state that FMI variables do not expose; captured by getFMUstate.
    hidden_state: tuple[str, ...] = ()

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._inputs: list[str] = []
        self._arrays: list[str] = []  # attributes backing vector/matrix variables; part of the FMU state
        self._outputs: dict[str, tuple[str, ...] | None] = {}
        self._read_build_info()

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
    def add_parameter(self, name: str, value: Any, description: str, *, tunable: bool = False) -> None:
        """Scalar parameter stored as attribute ``name`` (float, int, bool or str, by the type of ``value``)."""
        setattr(self, name, value)
        variability = Fmi2Variability.tunable if tunable else Fmi2Variability.fixed
        cls = _variable_class(value)
        self.register_variable(cls(name, causality=Fmi2Causality.parameter, variability=variability,
                                   initial=Fmi2Initial.exact, description=description))

    def add_array_parameter(self, name: str, array: np.ndarray, description: str) -> np.ndarray:
        """Real vector or matrix parameter ``name[i]`` / ``name[i,j]`` backed by ``array`` (kept on self)."""
        array = np.asarray(array, dtype=float).copy()
        setattr(self, name, array)
        self._arrays.append(name)
        for index in np.ndindex(*array.shape):
            self.register_variable(Real(
                _structured_name(name, index), causality=Fmi2Causality.parameter,
                variability=Fmi2Variability.fixed, initial=Fmi2Initial.exact, description=description,
                getter=_element_getter(self, name, index), setter=_element_setter(self, name, index)))
        return array

    def add_input(self, name: str, value: float, description: str) -> None:
        setattr(self, name, float(value))
        self._inputs.append(name)
        self.register_variable(Real(name, causality=Fmi2Causality.input, variability=Fmi2Variability.continuous,
                                    description=description))

    def add_vector_input(self, name: str, size: int, description: str) -> np.ndarray:
        setattr(self, name, np.zeros(size))
        self._arrays.append(name)
        for i in range(size):
            full = _structured_name(name, (i,))
            self._inputs.append(full)
            self.register_variable(Real(
                full, causality=Fmi2Causality.input, variability=Fmi2Variability.continuous,
                description=description, getter=_element_getter(self, name, (i,)),
                setter=_element_setter(self, name, (i,))))
        return getattr(self, name)

    def add_output(self, name: str, description: str, depends_on: Iterable[str] | None = ()) -> None:
        """Real output; ``depends_on`` lists the inputs it depends on directly (``None``: all inputs)."""
        setattr(self, name, 0.0)
        self._outputs[name] = None if depends_on is None else tuple(depends_on)
        self.register_variable(Real(name, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
                                    initial=Fmi2Initial.calculated, description=description))

    def add_vector_output(self, name: str, size: int, description: str,
                          depends_on: Iterable[str] | None = ()) -> np.ndarray:
        setattr(self, name, np.zeros(size))
        self._arrays.append(name)
        deps = None if depends_on is None else tuple(depends_on)
        for i in range(size):
            full = _structured_name(name, (i,))
            self._outputs[full] = deps
            self.register_variable(Real(
                full, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
                initial=Fmi2Initial.calculated, description=description,
                getter=_element_getter(self, name, (i,))))
        return getattr(self, name)

    def vector_names(self, name: str, size: int) -> list[str]:
        return [_structured_name(name, (i,)) for i in range(size)]

    # ------------------------------------------------------------------ hooks for subclasses
    def initialize(self) -> None:
        """Called when leaving initialization mode: build the model from parameters, compute outputs."""

    def step(self, current_time: float, step_size: float) -> None:
        """Advance the model from ``current_time`` by ``step_size`` and update the outputs."""
        raise NotImplementedError

    # ------------------------------------------------------------------ FMI callbacks
    def exit_initialization_mode(self):
        try:
            self.initialize()
        except Exception:
            # pythonfmu ignores the return value here; logging with status error is what the importer sees.
            self.log(f"{type(self).__name__}: initialization failed:\n{traceback.format_exc()}", Fmi2Status.error)
            raise

    def do_step(self, current_time: float, step_size: float) -> bool:
        try:
            self.step(current_time, step_size)
        except Exception:
            self.log(f"{type(self).__name__}: do_step at t={current_time:.9g} failed:\n{traceback.format_exc()}",
                     Fmi2Status.error)
            return False
        return True

    def _get_fmu_state(self) -> dict[str, Any]:
        state = super()._get_fmu_state()
        names = list(self.hidden_state) + self._arrays
        return {"variables": state, "hidden": {name: copy.deepcopy(getattr(self, name)) for name in names}}

    def _set_fmu_state(self, state: dict[str, Any]) -> None:
        super()._set_fmu_state(state["variables"])
        for name, value in state["hidden"].items():
            if name in self._arrays:
                getattr(self, name)[...] = value  # in place: models and closures hold these arrays
            else:
                setattr(self, name, copy.deepcopy(value))

    @staticmethod
    def _fmu_state_to_bytes(state: dict[str, Any]) -> bytes:
        return pickle.dumps(state)

    @staticmethod
    def _fmu_state_from_bytes(state: bytes) -> dict[str, Any]:
        return pickle.loads(state)

    # ------------------------------------------------------------------ model description
    def to_xml(self, model_options: dict[str, str] = dict()) -> Element:  # noqa: B006 (pythonfmu's signature)
        root = super().to_xml(model_options)
        index_of = {v.name: i + 1 for i, v in enumerate(self.vars.values())}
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
    return lambda: float(getattr(owner, name)[index])


def _element_setter(owner: object, name: str, index: tuple[int, ...]):
    def setter(value: float) -> None:
        getattr(owner, name)[index] = value
    return setter
