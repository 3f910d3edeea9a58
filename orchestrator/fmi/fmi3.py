"""FmuInstance3: an instance of an FMI 3.0 co-simulation FMU with FmuInstance's interface (fmu.py), on fmpy's
FMU3Slave: instantiated for co-simulation without Event Mode and without early return, so fmi3DoStep always
completes the step it is given.

The master addresses every element of an FMI 3 array as a variable of its own (fmu.Fmi3Layout), but
fmi3Set*/fmi3Get* take whole arrays: setting elements sets all elements of their variables, the others at the
values last given (the start values until then), and getting elements gets their whole variables.

The step kernel: where a component's Real inputs and outputs are whole Float64 variables, the compiled kernel
calls fmi3SetFloat64/fmi3DoStep/fmi3GetFloat64 itself (``compiled_calls``); otherwise (part of an array
connected, a Float32) its Python implementation calls ``_set_real``/``_get_real``/``_do_step`` below, as it
does a remote instance's. NATIVE_CALLS stays False: the block stepper's recorded-only reads are FMI 2 calls.
"""
from __future__ import annotations

import ctypes
from typing import Any

import numpy as np

from orchestrator.fmi.fmu import (FMI2_STATUS, FMI3_INTEGER_RANGES, NEVER_SET_BITS, FmuCallError, FmuModel,
                                  RealPort, StepKernel, TypedPort, terminate_and_free)

#: FMI 3 type -> (numpy dtype, ctypes type) of its values in fmi3Set*/fmi3Get* (an Enumeration is an Int64)
_C_TYPES = {"Float64": (np.float64, ctypes.c_double), "Float32": (np.float32, ctypes.c_float),
            "Int8": (np.int8, ctypes.c_int8), "UInt8": (np.uint8, ctypes.c_uint8),
            "Int16": (np.int16, ctypes.c_int16), "UInt16": (np.uint16, ctypes.c_uint16),
            "Int32": (np.int32, ctypes.c_int32), "UInt32": (np.uint32, ctypes.c_uint32),
            "Int64": (np.int64, ctypes.c_int64), "UInt64": (np.uint64, ctypes.c_uint64),
            "Enumeration": (np.int64, ctypes.c_int64), "Boolean": (np.bool_, ctypes.c_bool)}
_INT_MIN, _INT_MAX = -2 ** 31, 2 ** 31 - 1  # the master's Integer ports are C ints
#: the functions behind a compiled kernel's failure codes (StepKernel.CALLS for FMI 2.0)
COMPILED_CALLS = {1: "fmi3SetFloat64", 2: "fmi3DoStep", 3: "fmi3GetFloat64"}


def _function(ftype: str) -> str:
    return "Int64" if ftype == "Enumeration" else ftype


class FmuInstance3:
    """One instance of an FMI 3.0 FmuModel, with its log; see the module docstring."""

    NATIVE_CALLS = False  # the step kernel runs its Python implementation on the methods below

    def __init__(self, model: FmuModel, instance_name: str):
        from fmpy.fmi3 import FMU3Slave

        if model.fmi3 is None:
            raise ValueError(f"{model.model_identifier} is not an FMI 3.0 FMU")
        self.model, self.name = model, instance_name
        self.layout = layout = model.fmi3
        self.log: list[str] = []
        n = len(layout.vr)
        # the values last given per element (what fmi3Set* of a whole variable sends for its other elements)
        self._reals = np.zeros(n)
        self._ints = np.zeros(n, dtype=np.int64)
        self._strings: list[str] = [""] * n
        for i, (ftype, start) in enumerate(zip(layout.type, layout.start)):
            if start is None or ftype == "Binary":
                continue
            if ftype == "String":
                self._strings[i] = start
            elif ftype.startswith("Float"):
                self._reals[i] = float(start)
            elif ftype == "Boolean":
                self._ints[i] = start.lower() in ("true", "1")
            else:
                self._ints[i] = np.array(int(start)).astype(_C_TYPES[ftype][0]).astype(np.int64)
        self._plans: dict[bytes, list] = {}
        self._kernels: list[tuple[StepKernel, np.ndarray]] = []  # compiled kernels and the elements they set
        self._start_stop = (0.0, None)
        self._terminated = False
        self._failed: tuple[str, int] | None = None  # the FMI function and status of the last failing call
        self._slave = FMU3Slave(guid=model.guid, unzipDirectory=str(model.extract()),
                                modelIdentifier=model.model_identifier, instanceName=instance_name)

        def logger(env, status, category, message):
            self.log.append(f"[{FMI2_STATUS.get(status, status)}] "
                            f"{message.decode('utf-8', 'replace') if message else ''}")

        self._alive = False
        try:
            self._slave.instantiate(loggingOn=True, eventModeUsed=False, earlyReturnAllowed=False, logMessage=logger)
        except Exception as exc:
            raise FmuCallError(instance_name, "fmi3InstantiateCoSimulation", 3, self.log + [str(exc)]) from None
        self._alive = True
        self._component = self._slave.component
        self._f = self._slave._functions
        self._flags = [ctypes.c_bool() for _ in range(3)]  # eventHandlingNeeded, terminateSimulation, earlyReturn
        self._last_time = ctypes.c_double()
        self._step_args = [ctypes.byref(b) for b in self._flags] + [ctypes.byref(self._last_time)]
        self._typed = {("get", "Integer"): self._get_ints, ("set", "Integer"): self._set_ints,
                       ("get", "Boolean"): self._get_ints, ("set", "Boolean"): self._set_ints}

    # -------------------------------------------------------------- whole variables behind elements
    def _plan(self, elements: np.ndarray) -> list:
        """Per FMI 3 type of the variables the elements belong to: (type, value references, their number,
        the elements of those variables in the order fmi3Set*/fmi3Get* take their values)."""
        key = elements.tobytes()
        plan = self._plans.get(key)
        if plan is None:
            lay = self.layout
            firsts = np.unique(lay.first[elements])
            plan = []
            for ftype in sorted({lay.type[f] for f in firsts}):
                members = [int(f) for f in firsts if lay.type[f] == ftype]
                flat = np.concatenate([np.arange(f, f + lay.size[f]) for f in members])
                vrs = (ctypes.c_uint32 * len(members))(*[int(lay.vr[f]) for f in members])
                plan.append((ftype, vrs, len(members), flat))
            self._plans[key] = plan
        return plan

    def _fault(self, function: str, status: int) -> int:
        self._failed = (function, status)
        if status == 4:
            self._alive = False
        return status

    def _set_elements(self, elements: np.ndarray) -> int:
        """fmi3Set* of the whole variables of these elements from the values last given; returns the status."""
        worst = 0
        if self._kernels:
            self._refresh_from_kernels()
        for ftype, vrs, nvr, flat in self._plan(elements):
            function = f"fmi3Set{_function(ftype)}"
            if ftype == "String":
                values = (ctypes.c_char_p * len(flat))(*[self._strings[i].encode() for i in flat])
                status = self._f[function](self._component, vrs, nvr, values, len(flat))
            elif ftype == "Binary":
                self.log.append(f"[error] {function}: this master does not set Binary variables")
                return self._fault(function, 3)
            else:
                dtype, ctype = _C_TYPES[ftype]
                source = self._reals if ftype.startswith("Float") else self._ints
                if ftype in FMI3_INTEGER_RANGES and ftype not in ("Int64", "UInt64"):  # int64 holds those
                    lo, hi = FMI3_INTEGER_RANGES[ftype]
                    given = source[flat]
                    if len(given) and (given.min() < lo or given.max() >= hi):
                        self.log.append(f"[error] {function}: a value of {given.min()}..{given.max()} does not "
                                        f"fit an {ftype} ({lo}..{hi - 1})")
                        return self._fault(function, 3)
                values = np.ascontiguousarray(source[flat].astype(dtype))
                status = self._f[function](self._component, vrs, nvr, values.ctypes.data_as(ctypes.POINTER(ctype)),
                                           len(flat))
            if status > 1:
                return self._fault(function, status)
            worst = max(worst, status)
        return worst

    def _get_elements(self, elements: np.ndarray, out: np.ndarray) -> int:
        """fmi3Get* of the whole variables of these elements, their values written to ``out``; the status."""
        gathered = np.zeros(len(self.layout.vr), dtype=out.dtype)
        for ftype, vrs, nvr, flat in self._plan(elements):
            function = f"fmi3Get{_function(ftype)}"
            if ftype in ("String", "Binary"):
                self.log.append(f"[error] {function}: {ftype} values do not travel through the master's ports")
                return self._fault(function, 3)
            dtype, ctype = _C_TYPES[ftype]
            values = np.zeros(len(flat), dtype=dtype)
            status = self._f[function](self._component, vrs, nvr, values.ctypes.data_as(ctypes.POINTER(ctype)),
                                       len(flat))
            if status > 1:
                return self._fault(function, status)
            if out.dtype != np.float64 and np.issubdtype(dtype, np.integer) and len(values) and \
                    (values.min() < _INT_MIN or values.max() > _INT_MAX):
                self.log.append(f"[error] {function}: a value of {values.min()}..{values.max()} does not fit the "
                                f"master's 32-bit integer ports")
                return self._fault(function, 3)
            gathered[flat] = values
        out[:] = gathered[elements]
        return 0

    @staticmethod
    def _elements(vr_array, n: int) -> np.ndarray:
        return np.ctypeslib.as_array(ctypes.cast(vr_array, ctypes.POINTER(ctypes.c_uint)), shape=(n,)).astype(np.intp)

    # -------------------------------------------------------------- the compiled step kernel
    def _whole_float64(self, port: RealPort):
        """(value references, their number) when the port's elements are whole Float64 variables, each with
        its elements in order (what fmi3SetFloat64/fmi3GetFloat64 take as they are); else None."""
        lay, elements = self.layout, port.vrs.astype(np.intp)
        vrs, i = [], 0
        while i < len(elements):
            first = int(lay.first[elements[i]])
            size = int(lay.size[first])
            if lay.type[first] != "Float64" or elements[i] != first or \
                    not np.array_equal(elements[i:i + size], np.arange(first, first + size)):
                return None
            vrs.append(int(lay.vr[first]))
            i += size
        return (ctypes.c_uint * max(len(vrs), 1))(*vrs), len(vrs)

    def compiled_calls(self, in_port: RealPort, out_port: RealPort):
        """What the compiled step kernel calls for these ports (StepKernel), or None when it cannot: an input
        or output that is part of an array, or of another type than Float64, runs the Python kernel."""
        ins, outs = self._whole_float64(in_port), self._whole_float64(out_port)
        if ins is None or outs is None:
            return None
        f = self._f
        return (3, f["fmi3SetFloat64"], f["fmi3GetFloat64"], f["fmi3DoStep"], ins[0], ins[1], outs[0], outs[1])

    def kernel_started(self, kernel: StepKernel, in_port: RealPort) -> None:
        """A compiled kernel sets these inputs from now on; the values it gave are the ones to send when other
        elements of their variables are set from Python (_set_elements)."""
        self._kernels.append((kernel, in_port.vrs.astype(np.intp)))

    def _refresh_from_kernels(self) -> None:
        for kernel, elements in self._kernels:
            bits = kernel._last.view(np.uint64)
            given = bits != NEVER_SET_BITS
            self._reals[elements[given]] = kernel._last[given]

    # -------------------------------------------------------------- what the Python step kernel calls
    def _set_real(self, component, vr_array, n: int, values) -> int:
        if not n:
            return 0
        elements = self._elements(vr_array, n)
        self._reals[elements] = np.ctypeslib.as_array(ctypes.cast(values, ctypes.POINTER(ctypes.c_double)),
                                                      shape=(n,))
        return self._set_elements(elements)

    def _get_real(self, component, vr_array, n: int, out) -> int:
        if not n:
            return 0
        return self._get_elements(self._elements(vr_array, n),
                                  np.ctypeslib.as_array(ctypes.cast(out, ctypes.POINTER(ctypes.c_double)), shape=(n,)))

    def _set_ints(self, component, vr_array, n: int, values) -> int:
        if not n:
            return 0
        elements = self._elements(vr_array, n)
        self._ints[elements] = np.ctypeslib.as_array(ctypes.cast(values, ctypes.POINTER(ctypes.c_int)), shape=(n,))
        return self._set_elements(elements)

    def _get_ints(self, component, vr_array, n: int, out) -> int:
        if not n:
            return 0
        return self._get_elements(self._elements(vr_array, n),
                                  np.ctypeslib.as_array(ctypes.cast(out, ctypes.POINTER(ctypes.c_int)), shape=(n,)))

    def _do_step(self, component, t: float, h: float, no_prior: int) -> int:
        status = self._f["fmi3DoStep"](self._component, t, h, bool(no_prior), *self._step_args)
        if status > 1:
            return self._fault("fmi3DoStep", status)
        if self._flags[1].value:  # terminateSimulation: a normal end, reported as the master reports fmi2Terminated
            self._terminated = True
            return self._fault("fmi3DoStep", 2)
        if self._flags[2].value:
            self.log.append(f"[error] fmi3DoStep returned early at t = {self._last_time.value!r} although early "
                            "return was not allowed at instantiation")
            return self._fault("fmi3DoStep", 3)
        return status

    def fail(self, code: int) -> None:
        """Raise FmuCallError for a nonzero StepKernel code, naming the FMI 3 function that failed."""
        function, status = self._failed or (COMPILED_CALLS[code >> 4], code & 15)
        self._failed = None
        raise FmuCallError(self.name, function, status, self.log)

    def _check(self, status: int) -> None:
        if status > 1:
            self.fail(status)

    # -------------------------------------------------------------- FmuInstance's interface
    def setup_experiment(self, start_time: float, stop_time: float) -> None:
        self._start_stop = (start_time, stop_time)  # FMI 3.0 passes them to fmi3EnterInitializationMode

    def enter_initialization_mode(self) -> None:
        start, stop = self._start_stop
        self._lifecycle(self._slave.enterInitializationMode, "fmi3EnterInitializationMode",
                        startTime=start, stopTime=stop)

    def exit_initialization_mode(self) -> None:
        self._lifecycle(self._slave.exitInitializationMode, "fmi3ExitInitializationMode")

    def _lifecycle(self, fn, name: str, **kwargs) -> None:
        from fmpy.fmi1 import FMICallException

        try:
            fn(**kwargs)
        except FMICallException as exc:
            self._fault(name, int(getattr(exc, "status", 3)))
            self.fail(0)

    def set_values(self, values: dict[str, Any]) -> None:
        """Set typed values by variable (element) name outside the hot path."""
        if not values:
            return
        elements = []
        for name, value in values.items():
            var = self.model.variables[name]
            if var.type == "Real":
                self._reals[var.vr] = value
            elif var.type == "String":
                self._strings[var.vr] = value
            elif var.type == "Binary":
                raise FmuCallError(self.name, "fmi3SetBinary", 3, self.log + [f"{name}: this master does not set "
                                                                              "Binary variables"])
            else:
                self._ints[var.vr] = np.array(int(value)).astype(_C_TYPES[var.fmi3_type][0]).astype(np.int64)
            elements.append(var.vr)
        self._check(self._set_elements(np.asarray(elements, dtype=np.intp)))

    def get_real_by_name(self, names: list[str]) -> list[float]:
        out = np.zeros(len(names))
        self._check(self._get_elements(np.asarray([self.model.variables[n].vr for n in names], dtype=np.intp), out))
        return out.tolist()

    def read(self, port: RealPort) -> np.ndarray:
        self._check(self._get_real(None, port.vr_array, port.n, port.buffer))
        return port.values

    def write(self, port: RealPort) -> None:
        self._check(self._set_real(None, port.vr_array, port.n, port.buffer))

    def write_subset(self, port: RealPort, index: np.ndarray) -> None:
        self._check(self.set_real_status(port.vrs[index], port.values[index]))

    def set_real_status(self, vrs: np.ndarray, values: np.ndarray) -> int:
        if not len(vrs):
            return 0
        elements = np.asarray(vrs, dtype=np.intp)
        self._reals[elements] = values
        return self._set_elements(elements)

    def do_step(self, t: float, h: float) -> None:
        self._check(self._do_step(None, t, h, 1))

    def read_typed(self, port: TypedPort) -> np.ndarray:
        self._check(self._get_ints(None, port.vr_array, port.n, port.buffer))
        return port.values

    def write_typed_status(self, port: TypedPort, index: np.ndarray | None = None) -> int:
        if index is None:
            return self._set_ints(None, port.vr_array, port.n, port.buffer)
        elements = np.asarray(port.vrs[index], dtype=np.intp)
        if not len(elements):
            return 0
        self._ints[elements] = port.values[index]
        return self._set_elements(elements)

    def terminated(self) -> bool:
        """Whether fmi3DoStep returned terminateSimulation (the FMU asks to end the simulation)."""
        return self._terminated or any(kernel._struct.terminated for kernel, _ in self._kernels)

    def get_state(self):
        return self._slave.getFMUState(), self._reals.copy(), self._ints.copy(), list(self._strings)

    def set_state(self, state) -> None:
        fmu_state, reals, ints, strings = state
        self._slave.setFMUState(fmu_state)
        self._reals[:], self._ints[:], self._strings[:] = reals, ints, strings

    def close(self) -> None:
        """Terminate and free; safe to call twice and after a failure."""
        if not self._alive:
            return
        self._alive = False
        terminate_and_free(self._slave)


def open_instance(model: FmuModel, instance_name: str):
    """An FmuInstance of an FMI 2.0 model, an FmuInstance3 of an FMI 3.0 one."""
    from orchestrator.fmi.fmu import FmuInstance

    return FmuInstance(model, instance_name) if model.fmi3 is None else FmuInstance3(model, instance_name)
