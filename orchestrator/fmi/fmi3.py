"""FmuInstance3: an instance of an FMI 3.0 co-simulation FMU with FmuInstance's interface (fmu.py), on fmpy's
FMU3Slave: instantiated for co-simulation without Event Mode and without early return, so fmi3DoStep always
completes the step it is given.

The master addresses every element of an FMI 3 array as a variable of its own (fmu.Fmi3Layout), but
fmi3Set*/fmi3Get* take whole arrays: setting elements sets all elements of their variables, the others at the
values last given (the start values until then), and getting elements gets their whole variables.

The step kernel: the compiled kernel calls fmi3SetFloat64/fmi3DoStep/fmi3GetFloat64 itself
(``compiled_calls``): as they are where a component's Real ports are whole Float64 variables, else through an
Fmi3Mapping of its ports onto the whole Float64 and Float32 variables they touch (part of an array connected, a
Float32). A component with clocks steps through the Python implementation, which calls
``_set_real``/``_get_real``/``_do_step`` below, as it does a remote instance's. NATIVE_CALLS stays False: the
block stepper's recorded-only reads are FMI 2 calls.

Clocks (FMI 3.0 2.2.9, 4.2): an FMU with time-based periodic clocks (input clocks of constant or fixed
interval, output clocks of constant interval) is instantiated with Event Mode used. An input clock's tick at
t_i = t0 + shift + i interval is handled at the communication point t_i, with the inputs the master applies
from t_i, before the fmi3DoStep from t_i: fmi3EnterEventMode, fmi3SetClock, the clocked inputs set, the clocked
outputs got, fmi3UpdateDiscreteStates until no update is needed, fmi3EnterStepMode; the master reads those
outputs at its next communication point, as it reads every output at the end of a step. An output clock's
tick makes the fmi3DoStep that reaches it return eventHandlingNeeded: an Event Mode follows at once, in which
fmi3GetClock names the ticking output clocks and their clocked outputs are got. Clocked inputs are set only in
those Event Modes (their values wait until the tick); clocked outputs are got only there (and after
initialization). The component's step must divide interval and shift (clock_grid_problem): checked when the
scenario is loaded for a constant clock, after initialization for a fixed one. Such a component steps through
the Python kernel.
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
_INTERVAL_CHANGED, _INTERVAL_NOT_YET_KNOWN = 2, 0  # fmi3IntervalQualifier
_MAX_DISCRETE_UPDATES = 1000  # fmi3UpdateDiscreteStates calls per tick before the FMU is taken to loop forever


def _is_multiple(value: float, step: float) -> bool:
    n = round(value / step)
    return abs(n * step - value) <= 1e-9 * max(abs(value), step)


class ClockGridError(FmuCallError):
    """A fixed clock's interval, known after initialization only, that the component's step cannot hit: the
    run fails at initialization (a constant clock's is refused when the scenario is loaded, exit 2)."""

    def __init__(self, instance: str, message: str, log: list[str]):
        self.instance, self.function, self.status, self.log = instance, "fmi3GetIntervalDecimal", 3, log
        Exception.__init__(self, message)


def clock_grid_problem(component: str, clock, interval: float, shift: float, step: float, base_step: float):
    """Why the component's communication points t0 + k step miss some tick of ``clock`` (None: they hit all)."""
    if _is_multiple(interval, step) and _is_multiple(shift, step):
        return None
    return (f"component {component!r}: its FMI 3.0 {clock.causality} clock {clock.name!r} "
            f"({clock.interval_variability} interval {interval:g} s, shift {shift:g} s) ticks where the component "
            f"has no communication point: "
            f"its step {step:g} s (base_step {base_step:g} s) must divide both the interval and the shift, since "
            f"the master handles a tick only at a communication point; give the component a step that does (or "
            f"a base_step that does, the default step)")


def _function(ftype: str) -> str:
    return "Int64" if ftype == "Enumeration" else ftype


class Fmi3Mapping:
    """What the compiled kernel needs for ports that hold part of an array, or Float32 variables: per port the
    whole Float64 and Float32 variables touched (value references, buffers of all their elements) and where
    each port element sits in them (>= 0 in the Float64 buffer, -1 - j at j of the Float32 one)."""

    def __init__(self, inst: "FmuInstance3", in_port: RealPort, out_port: RealPort):
        f = inst._f
        self.set32, self.get32 = f["fmi3SetFloat32"], f["fmi3GetFloat32"]
        self.ins = self._side(inst, in_port.vrs.astype(np.intp))
        self.outs = self._side(inst, out_port.vrs.astype(np.intp))
        self.given(inst._reals)  # what the FMU has been given so far

    @staticmethod
    def _side(inst: "FmuInstance3", elements: np.ndarray):
        lay = inst.layout
        firsts = list(dict.fromkeys(int(f) for f in lay.first[elements]))
        groups = []
        for ftype, dtype in (("Float64", np.float64), ("Float32", np.float32)):
            members = [f for f in firsts if lay.type[f] == ftype]
            whole = np.concatenate([np.arange(f, f + lay.size[f]) for f in members]).astype(np.intp) \
                if members else np.zeros(0, dtype=np.intp)
            vrs = (ctypes.c_uint * max(len(members), 1))(*[int(lay.vr[f]) for f in members])
            groups.append((whole, np.zeros(max(len(whole), 1), dtype=dtype), len(whole), vrs, len(members)))
        (whole64, *_), (whole32, *_) = groups
        position64 = {int(e): i for i, e in enumerate(whole64)}
        position32 = {int(e): i for i, e in enumerate(whole32)}
        mapping = np.array([position64[int(e)] if int(e) in position64 else -1 - position32[int(e)]
                            for e in elements], dtype=np.int64)
        return (np.ascontiguousarray(mapping), *groups)

    def fill(self, struct) -> None:
        vp = ctypes.c_void_p
        struct.set_float32, struct.get_float32 = ctypes.cast(self.set32, vp), ctypes.cast(self.get32, vp)
        for side, prefix in ((self.ins, "in"), (self.outs, "out")):
            mapping, (_, buf64, n64, vrs64, nvr64), (_, buf32, n32, vrs32, nvr32) = side
            setattr(struct, f"{prefix}_map", mapping.ctypes.data)
            setattr(struct, f"{prefix}_whole", buf64.ctypes.data)
            setattr(struct, f"n_{prefix}_whole", n64)
            setattr(struct, f"{prefix}_vrs", ctypes.cast(vrs64, vp))
            setattr(struct, f"n_{prefix}_vrs", nvr64)
            setattr(struct, f"{prefix}_vrs32", ctypes.cast(vrs32, vp))
            setattr(struct, f"n_{prefix}_vrs32", nvr32)
            setattr(struct, f"{prefix}_whole32", buf32.ctypes.data)
            setattr(struct, f"n_{prefix}_whole32", n32)

    def given(self, reals: np.ndarray) -> None:
        """Python set elements of these variables: the kernel's next fmi3Set* sends their values too."""
        for elements, buffer, n, _, _ in self.ins[1:3]:
            if n:
                buffer[:n] = reals[elements]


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
        self._binaries: list[bytes] = [b""] * n
        for i, (ftype, start) in enumerate(zip(layout.type, layout.start)):
            if start is None:
                continue
            if ftype == "Binary":
                self._binaries[i] = bytes.fromhex(start)
            elif ftype == "String":
                self._strings[i] = start
            elif ftype.startswith("Float"):
                self._reals[i] = float(start)
            elif ftype == "Boolean":
                self._ints[i] = start.lower() in ("true", "1")
            else:
                self._ints[i] = np.array(int(start)).astype(_C_TYPES[ftype][0]).astype(np.int64)
        self._plans: dict[bytes, list] = {}
        self._kernels: list[tuple[StepKernel, np.ndarray]] = []  # compiled kernels and the elements they set
        self._mappings: list[Fmi3Mapping] = []  # those kernels' whole-variable buffers
        self._start_stop = (0.0, None)
        self._t0 = 0.0
        self._stepping = False  # after initialization: clocked inputs wait for ticks, clocked outputs are cached
        self._terminated = False
        self._failed: tuple[str, int] | None = None  # the FMI function and status of the last failing call
        self._slave = FMU3Slave(guid=model.guid, unzipDirectory=str(model.extract()),
                                modelIdentifier=model.model_identifier, instanceName=instance_name)

        def logger(env, status, category, message):
            self.log.append(f"[{FMI2_STATUS.get(status, status)}] "
                            f"{message.decode('utf-8', 'replace') if message else ''}")

        self._clocks = layout.clocks
        clocked = layout.clock_of if layout.clock_of is not None else np.full(n, -1)
        self._clocked = clocked >= 0  # element -> whether it changes on a clock tick only
        self._clocked_inputs = np.flatnonzero(self._clocked & np.array(
            [v.causality == "input" for v in sorted(model.variables.values(), key=lambda v: v.vr)], dtype=bool))
        self._clocked_outputs = np.flatnonzero(self._clocked & np.array(
            [v.causality == "output" and v.type in ("Real", "Integer", "Enumeration", "Boolean")
             for v in sorted(model.variables.values(), key=lambda v: v.vr)], dtype=bool))
        self._clocked_values = np.zeros(n)  # the clocked outputs as read at the last tick
        self._in_event = False  # in Event Mode at a tick: clocked inputs may be set
        self._input_clocks = [i for i, clock in enumerate(self._clocks) if clock.causality == "input"]
        self._output_clocks = [i for i, clock in enumerate(self._clocks) if clock.causality == "output"]
        self._ticks = np.zeros(len(self._clocks), dtype=np.int64)  # per input clock: the index of its next tick
        self._periods: list[tuple[float, float]] = [(c.interval, c.shift) for c in self._clocks]
        self._step: tuple[float, float] | None = None  # (the component's step, the base step) when known
        self._alive = False
        try:
            self._slave.instantiate(loggingOn=True, eventModeUsed=bool(self._clocks), earlyReturnAllowed=False,
                                    logMessage=logger)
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
        """fmi3Set* of the whole variables of these elements from the values last given; returns the status.
        In Step Mode a clocked input is not set: its value waits for the next tick of its clock."""
        worst = 0
        if self._kernels:
            self._refresh_from_kernels()
        if self._clocks and self._stepping and not self._in_event:
            elements = elements[~self._clocked[elements]]
            if not len(elements):
                return 0
        for ftype, vrs, nvr, flat in self._plan(elements):
            function = f"fmi3Set{_function(ftype)}"
            if ftype == "String":
                values = (ctypes.c_char_p * len(flat))(*[self._strings[i].encode() for i in flat])
                status = self._f[function](self._component, vrs, nvr, values, len(flat))
            elif ftype == "Binary":
                data = [self._binaries[i] for i in flat]
                buffers = [(ctypes.c_uint8 * max(len(b), 1)).from_buffer_copy(b.ljust(1, b"\0")) for b in data]
                values = (ctypes.POINTER(ctypes.c_uint8) * len(flat))(
                    *[ctypes.cast(b, ctypes.POINTER(ctypes.c_uint8)) for b in buffers])
                sizes = (ctypes.c_size_t * len(flat))(*[len(b) for b in data])
                status = self._f[function](self._component, vrs, nvr, sizes, values, len(flat))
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
        for mapping in self._mappings:
            mapping.given(self._reals)
        return worst

    def _get_elements(self, elements: np.ndarray, out: np.ndarray) -> int:
        """fmi3Get* of the whole variables of these elements, their values written to ``out``; the status.
        A clocked output gives its value as read at the last tick of its clock."""
        if self._clocks and self._stepping:
            clocked = self._clocked[elements]
            if clocked.any():
                values = self._clocked_values[elements[clocked]]
                if out.dtype != np.float64 and len(values) and (values.min() < _INT_MIN or values.max() > _INT_MAX):
                    self.log.append(f"[error] a clocked output's value {values.min()}..{values.max()} does not "
                                    f"fit the master's 32-bit integer ports")
                    return self._fault("fmi3GetInt64", 3)
                rest = np.zeros(int((~clocked).sum()), dtype=out.dtype)
                status = self._fetch(elements[~clocked], rest) if len(rest) else 0
                out[clocked], out[~clocked] = values, rest
                return status
        return self._fetch(elements, out)

    def _fetch(self, elements: np.ndarray, out: np.ndarray) -> int:
        """fmi3Get* of the whole variables of these elements from the FMU itself."""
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
        """What the compiled step kernel calls for these ports (StepKernel), or None when it cannot (a component
        with clocks, whose ticks are handled around fmi3DoStep in Python). Ports of whole Float64 variables are
        set and got as they are; ports with part of an array or a Float32 through an Fmi3Mapping."""
        if self._clocks:
            return None
        f = self._f
        ins, outs = self._whole_float64(in_port), self._whole_float64(out_port)
        if ins is None or outs is None:
            mapping = Fmi3Mapping(self, in_port, out_port)
            return (3, f["fmi3SetFloat64"], f["fmi3GetFloat64"], f["fmi3DoStep"], None, 0, None, 0, mapping)
        return (3, f["fmi3SetFloat64"], f["fmi3GetFloat64"], f["fmi3DoStep"], ins[0], ins[1], outs[0], outs[1])

    def kernel_started(self, kernel: StepKernel, in_port: RealPort) -> None:
        """A compiled kernel sets these inputs from now on; the values it gave are the ones to send when other
        elements of their variables are set from Python (_set_elements), and those Python gives are the ones
        it sends for the elements outside its port (Fmi3Mapping.given)."""
        self._kernels.append((kernel, in_port.vrs.astype(np.intp)))
        mapping = kernel._keep[-1][8:]
        if mapping:
            self._mappings.append(mapping[0])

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
        if self._clocks:
            due = [i for i in self._input_clocks
                   if t + 0.5 * h > self._t0 + self._periods[i][1] + self._ticks[i] * self._periods[i][0]]
            if due:
                status = self._tick(due)
                if status > 1:
                    return status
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
        if self._flags[0].value and self._clocks:  # eventHandlingNeeded: an output clock ticks at t + h
            event = self._output_event()
            if event > 1:
                return event
        return status

    def _tick(self, due: list[int]) -> int:
        """Event Mode at a communication point where the input clocks ``due`` tick; the status."""
        f, c = self._f, self._component
        status = f["fmi3EnterEventMode"](c)
        if status > 1:
            return self._fault("fmi3EnterEventMode", status)
        vrs = [self._clocks[i].vr for i in due]
        status = f["fmi3SetClock"](c, (ctypes.c_uint32 * len(vrs))(*vrs), len(vrs),
                                   (ctypes.c_bool * len(vrs))(*[True] * len(vrs)))
        if status > 1:
            return self._fault("fmi3SetClock", status)
        self._ticks[due] += 1
        return self._event(vrs)

    def _output_event(self) -> int:
        """Event Mode after a step that asked for it: the output clocks fmi3GetClock says are active; the status."""
        f, c = self._f, self._component
        status = f["fmi3EnterEventMode"](c)
        if status > 1:
            return self._fault("fmi3EnterEventMode", status)
        vrs = [self._clocks[i].vr for i in self._output_clocks]
        active = (ctypes.c_bool * max(len(vrs), 1))()
        if vrs:
            status = f["fmi3GetClock"](c, (ctypes.c_uint32 * len(vrs))(*vrs), len(vrs), active)
            if status > 1:
                return self._fault("fmi3GetClock", status)
        return self._event([vr for vr, on in zip(vrs, active) if on])

    def _event(self, clocks: list[int] | None) -> int:
        """In Event Mode with the clocks of these value references active (None: after initialization, none):
        set their clocked inputs, get their clocked outputs (which evaluates them, FMI 3.0 2.2.9), update the
        discrete states until no update is needed, enter Step Mode; the status."""
        f, c, lay = self._f, self._component, self.layout
        if clocks:
            self._in_event = True
            try:
                inputs = self._clocked_inputs[np.isin(lay.clock_of[self._clocked_inputs], clocks)]
                status = self._set_elements(inputs) if len(inputs) else 0
            finally:
                self._in_event = False
            if status > 1:
                return status
        outputs = self._clocked_outputs if clocks is None else \
            self._clocked_outputs[np.isin(lay.clock_of[self._clocked_outputs], clocks)]
        if len(outputs):
            values = np.zeros(len(outputs))
            status = self._fetch(outputs, values)
            if status > 1:
                return status
            self._clocked_values[outputs] = values
        flags = [ctypes.c_bool() for _ in range(5)]
        next_time = ctypes.c_double()
        for _ in range(_MAX_DISCRETE_UPDATES):
            status = f["fmi3UpdateDiscreteStates"](c, *[ctypes.byref(b) for b in flags], ctypes.byref(next_time))
            if status > 1:
                return self._fault("fmi3UpdateDiscreteStates", status)
            if flags[1].value:  # terminateSimulation
                self._terminated = True
                return self._fault("fmi3DoStep", 2)
            if not flags[0].value:  # discreteStatesNeedUpdate
                break
        else:
            self.log.append(f"[error] fmi3UpdateDiscreteStates still needs an update after "
                            f"{_MAX_DISCRETE_UPDATES} calls")
            return self._fault("fmi3UpdateDiscreteStates", 3)
        status = f["fmi3EnterStepMode"](c)
        if status > 1:
            return self._fault("fmi3EnterStepMode", status)
        return 0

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
        self._t0 = start_time
        self._start_stop = (start_time, stop_time)  # FMI 3.0 passes them to fmi3EnterInitializationMode

    def enter_initialization_mode(self) -> None:
        start, stop = self._start_stop
        self._lifecycle(self._slave.enterInitializationMode, "fmi3EnterInitializationMode",
                        startTime=start, stopTime=stop)

    def exit_initialization_mode(self) -> None:
        self._lifecycle(self._slave.exitInitializationMode, "fmi3ExitInitializationMode")
        if self._clocks:  # now in Event Mode (FMI 3.0 4.2.2): the fixed clocks' intervals, the initial outputs
            self._fixed_intervals()
            self._check(self._event(None))
            self._stepping = True

    def clock_step(self, step: float, base_step: float) -> None:
        """The component's communication step, which must divide every clock's interval and shift."""
        self._step = (step, base_step)

    def _fixed_intervals(self) -> None:
        f, c = self._f, self._component
        for i, clock in enumerate(self._clocks):
            if clock.interval_variability != "fixed":
                continue
            vr = (ctypes.c_uint32 * 1)(clock.vr)
            interval, qualifier, shift = (ctypes.c_double * 1)(), (ctypes.c_int * 1)(), (ctypes.c_double * 1)()
            status = f["fmi3GetIntervalDecimal"](c, vr, 1, interval, qualifier)
            if status > 1:
                self._fault("fmi3GetIntervalDecimal", status)
                self.fail(0)
            status = f["fmi3GetShiftDecimal"](c, vr, 1, shift)
            if status > 1:
                self._fault("fmi3GetShiftDecimal", status)
                self.fail(0)
            if qualifier[0] == _INTERVAL_NOT_YET_KNOWN or not interval[0] > 0 or not shift[0] >= 0:
                raise ClockGridError(self.name, f"component {self.name!r}: its FMI 3.0 fixed clock {clock.name!r} "
                                                f"has no positive interval after initialization "
                                                f"(fmi3GetIntervalDecimal gives {interval[0]!r}, qualifier "
                                                f"{qualifier[0]}; shift {shift[0]!r}); a fixed clock's interval "
                                                f"must be known when Initialization Mode ends", self.log)
            self._periods[i] = (interval[0], shift[0])
            if self._step is not None:
                problem = clock_grid_problem(self.name, clock, interval[0], shift[0], *self._step)
                if problem is not None:
                    raise ClockGridError(self.name, f"{problem} (the interval of a fixed clock, read with "
                                                    f"fmi3GetIntervalDecimal after initialization)", self.log)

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
            elif var.type == "Binary":  # a hex string (fmu.coerce_value)
                self._binaries[var.vr] = bytes.fromhex(value)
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
        return (self._slave.getFMUState(), self._reals.copy(), self._ints.copy(), list(self._strings),
                self._ticks.copy(), self._clocked_values.copy())

    def set_state(self, state) -> None:
        fmu_state, reals, ints, strings, ticks, clocked_values = state
        self._slave.setFMUState(fmu_state)
        self._reals[:], self._ints[:], self._strings[:] = reals, ints, strings
        self._ticks[:], self._clocked_values[:] = ticks, clocked_values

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
