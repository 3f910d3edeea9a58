"""fmi2Get*/fmi2Set*: each list of value references a host passes compiled once into an access plan that
moves a whole vector per call, and parameters set in Step Mode (see fmus/shell/__init__.py)."""
from __future__ import annotations

import copy
import keyword
import operator
from typing import TYPE_CHECKING

import numpy as np
from pythonfmu import Boolean, Integer, Real, String
from pythonfmu.enums import Fmi2Status

from .declarations import VariableAccessError, _assign_in_place

if TYPE_CHECKING:  # (the shell's class uses this module, not the other way round)
    from .slave import FmuShell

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


class ValueAccess:
    """FmuShell's fmi2Get*/fmi2Set* and the record of where each variable's value lives."""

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
