"""The fast get/set paths of our pythonfmu FMUs (issue 15): FmuShell's access plans (fmus/shell.py) and the
cached access functions of our FMI binary (fmus/native/pythonfmu_export/qcs_fmi2_python.c).

Reference: pythonfmu's own loop (``Fmi2Slave.get_real`` & co., a getter/setter call per value) on the same
object. Every built-in FMU, and the test FMUs with getters/setters of their own, give the same values bit for bit
through single references, whole vectors, out-of-order and repeated references; through FMI, our binary and
pythonfmu's (the build without a C compiler) give the same results.
"""
from __future__ import annotations

import importlib.util
import json
import math
import random
import struct
import subprocess
import sys
import warnings
import zipfile
from pathlib import Path

import numpy as np
import pytest
from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Integer, Real, String

from fmus import COMPONENTS
from fmus.shell import FmuShell, VariableAccessError

ROOT = Path(__file__).resolve().parent.parent
TEST_SOURCES = ROOT / "tests" / "fmu_sources"
SHELLS = {name: path for name, path in COMPONENTS.items() if path.is_file()} | {
    "QcsTestProbe": TEST_SOURCES / "probe_fmu.py",  # getters and setters of its own (set counts)
    "QcsTestDiscreteProbe": TEST_SOURCES / "discrete_probe_fmu.py",  # Integer and Boolean attributes
}
TYPES = {Real: "real", Integer: "integer", Boolean: "boolean", String: "string"}


def _shell_class(name: str):
    spec = importlib.util.spec_from_file_location(f"qcs_fast_paths_{name.lower()}", SHELLS[name])
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return getattr(module, name)


def _bits(values) -> list:
    """Values with their type, floats as their bytes (-0.0 and NaN payloads count)."""
    return [(type(v), struct.pack("<d", v) if isinstance(v, float) else v) for v in values]


def _vrs(shell, cls, settable=False) -> list[int]:
    return [vr for vr, var in shell.vars.items() if type(var) is cls and (not settable or var.setter is not None)]


def _requests(vrs: list[int], rng: random.Random) -> list[list[int]]:
    """Single references, the whole list, reversed, and shuffled samples with repeats."""
    out = [[vr] for vr in vrs] + [list(vrs), list(reversed(vrs))]
    for _ in range(4):
        out.append([rng.choice(vrs) for _ in range(max(2, len(vrs) // 2))] + vrs[:1] * 2)
    return out


def _random_values(cls, n: int, rng: random.Random) -> list:
    if cls is Real:
        pool = [0.0, -0.0, math.nan, math.inf, 1e-310, -2.5]
        return [rng.choice(pool) if rng.random() < 0.2 else rng.uniform(-10, 10) for _ in range(n)]
    if cls is Integer:
        return [rng.randint(-5, 5) for _ in range(n)]
    if cls is Boolean:
        return [rng.random() < 0.5 for _ in range(n)]
    return [f"text{rng.randint(0, 9)}" for _ in range(n)]


def _binary_get(shell, cls, request) -> list:
    """What our FMI binary does for fmi2Get<type>: the access function, or the method when there is none."""
    function = shell._qcs_access_function(list(TYPES).index(cls), request)
    return function() if function is not None else getattr(shell, f"get_{TYPES[cls]}")(request)


def _binary_set(shell, cls, request, values) -> None:
    function = shell._qcs_access_function(4 + list(TYPES).index(cls), request)
    if function is not None:
        function(values)
    else:
        getattr(shell, f"set_{TYPES[cls]}")(request, values)


def _everything(shell) -> list:
    """Every variable through pythonfmu's own getters."""
    out = []
    for cls, kind in TYPES.items():
        vrs = _vrs(shell, cls)
        if vrs:
            out += _bits(getattr(Fmi2Slave, f"get_{kind}")(shell, vrs))
    return out


@pytest.mark.parametrize("name", sorted(SHELLS))
def test_gets_equal_pythonfmus_loop_for_every_fmu(name):
    shell = _shell_class(name)(instance_name="gets")
    shell.enter_initialization_mode()
    shell.exit_initialization_mode()
    shell.do_step(0.0, shell.default_step)  # outputs of a step, not only start values
    rng = random.Random(15)
    for cls, kind in TYPES.items():
        vrs = _vrs(shell, cls)
        if not vrs:
            continue
        fast, reference = getattr(FmuShell, f"get_{kind}"), getattr(Fmi2Slave, f"get_{kind}")
        for request in _requests(vrs, rng) * 2:  # the second time with the plans of the first
            assert _bits(fast(shell, request)) == _bits(reference(shell, request)), (kind, request)
            assert _bits(_binary_get(shell, cls, request)) == _bits(reference(shell, request)), (kind, request)


@pytest.mark.parametrize("name", sorted(SHELLS))
def test_sets_equal_pythonfmus_loop_for_every_fmu(name):
    cls_ = _shell_class(name)
    fast, reference, binary = (cls_(instance_name=n) for n in ("fast", "reference", "binary"))
    rng = random.Random(15)
    for cls, kind in TYPES.items():
        vrs = _vrs(fast, cls, settable=True)
        if not vrs:
            continue
        for request in _requests(vrs, rng) * 2:
            values = _random_values(cls, len(request), rng)
            getattr(FmuShell, f"set_{kind}")(fast, request, values)
            getattr(Fmi2Slave, f"set_{kind}")(reference, request, values)
            _binary_set(binary, cls, request, values)
            assert _everything(fast) == _everything(reference) == _everything(binary), (kind, request)
    if name == "QcsTestProbe":  # its own setters were called once per value, in order, as by pythonfmu
        assert fast.counts == reference.counts == binary.counts and sum(fast.counts) > 0


LIST_PORT_SHELLS = sorted(name for name in SHELLS if getattr(_shell_class(name), "list_ports", False))


@pytest.mark.parametrize("name", LIST_PORT_SHELLS)
def test_written_out_access_of_list_ports_equals_pythonfmus_loop(name):
    """Components with list ports: the functions written out for our binary (one slice per run of a port) give
    pythonfmu's values bit for bit, for inputs and outputs in order, reversed, shuffled and repeated."""
    cls_ = _shell_class(name)
    fast, reference = cls_(instance_name="fast"), cls_(instance_name="reference")
    for shell in (fast, reference):
        shell.enter_initialization_mode()
        shell.exit_initialization_mode()
    ports = [vr for vr in _vrs(fast, Real) if fast.vars[vr].causality.name in ("input", "output")]
    inputs = [vr for vr in ports if fast.vars[vr].causality.name == "input"]
    assert ports and fast.list_ports
    rng = random.Random(15)
    written = 0
    for k in range(3):
        for request in _requests(inputs, rng)[-6:] if inputs else []:
            values = _random_values(Real, len(request), rng)
            for _ in range(2):  # the access function from the second call on
                _binary_set(fast, Real, request, values)
            Fmi2Slave.set_real(reference, request, values)
            written += fast._qcs_access_function(4, request).__code__.co_filename.startswith("<")
        for shell in (fast, reference):
            shell.do_step(k * shell.default_step, shell.default_step)
        for request in _requests(ports, rng)[-6:]:
            _binary_get(fast, Real, request)
            assert _bits(_binary_get(fast, Real, request)) == _bits(Fmi2Slave.get_real(reference, request))
            written += fast._qcs_access_function(0, request).__code__.co_filename.startswith("<")
    assert _everything(fast) == _everything(reference)
    assert written > 0


def test_a_vector_moves_in_one_slice_and_a_component_that_rebinds_its_array_is_still_read():
    shell = _shell_class("GainSum")(instance_name="rebind")
    u = [shell.vars[vr].value_reference for vr in _vrs(shell, Real) if shell.vars[vr].name.startswith("u[")]
    shell.set_real(u, [float(i) for i in range(8)])
    shell.set_real(u, [float(i) for i in range(8)])
    plan = shell._qcs_plans[4][tuple(u)]
    assert plan[:2] == ["u", slice(0, 8)]  # one numpy slice assignment, no per-value setter
    shell.u = np.arange(10.0, 18.0)  # a component may replace the array; pythonfmu's getters follow the name
    assert shell.get_real(u) == list(np.arange(10.0, 18.0))

    class Subclass(np.ndarray):  # not a plain ndarray: indexed element by element, as pythonfmu's closures
        pass

    shell.u = np.arange(1.0, 9.0).view(Subclass)
    shell.set_real(u[:2][::-1], [-1.0, -2.0])
    shell.set_real(u, [float(i) for i in range(8)][::-1])
    assert _bits(shell.get_real(u[:3])) == _bits(Fmi2Slave.get_real(shell, u[:3])) == _bits([7.0, 6.0, 5.0])
    assert type(shell.u) is Subclass


def test_past_the_plan_cache_new_lists_go_element_by_element_with_the_same_results():
    from fmus import shell as shell_module

    fast, reference = (_shell_class("GainSum")(instance_name=n) for n in ("fast", "reference"))
    real = _vrs(fast, Real, settable=True)
    rng = random.Random(15)
    requests = [rng.sample(real, rng.randint(2, 12)) for _ in range(shell_module._MAX_PLANS + 60)]
    assert len(set(map(tuple, requests))) == len(requests)
    for request in requests + requests + requests[:20]:  # a plan from the second call on, while there is room
        values = _random_values(Real, len(request), rng)
        fast.set_real(request, values)
        Fmi2Slave.set_real(reference, request, values)
        assert _bits(fast.get_real(request[::-1])) == _bits(Fmi2Slave.get_real(reference, request[::-1]))
    assert _everything(fast) == _everything(reference)
    assert len(fast._qcs_plans[4]) == len(fast._qcs_plans[0]) == shell_module._MAX_PLANS
    assert tuple(requests[0]) in fast._qcs_plans[4] and tuple(requests[-1]) not in fast._qcs_plans[4]
    assert fast._qcs_access_function(4, requests[-1]) is None  # the binary then calls set_real itself
    assert fast._qcs_access_function(4, requests[0]) is not None


def test_a_list_passed_once_gets_no_plan_and_one_passed_again_does():
    shell = _shell_class("GainSum")(instance_name="once")
    real = _vrs(shell, Real, settable=True)
    for vr in real:  # start values one by one, as some hosts set them
        shell.set_real([vr], [1.0])
    assert shell._qcs_plans[4] == {}
    assert shell._qcs_access_function(4, real[:3]) is None  # not met yet: the binary calls set_real
    shell.set_real(real[:3], [1.0, 2.0, 3.0])
    assert shell._qcs_plans[4] == {}
    set_three = shell._qcs_access_function(4, real[:3])
    assert tuple(real[:3]) in shell._qcs_plans[4]
    set_three([4.0, 5.0, 6.0])
    assert shell.get_real(real[:3]) == [4.0, 5.0, 6.0]


def test_an_unknown_or_unsettable_reference_is_an_error_and_sets_nothing():
    shell = _shell_class("GainSum")(instance_name="errors")
    u = [vr for vr in _vrs(shell, Real) if shell.vars[vr].name.startswith("u[")]
    y = [vr for vr in _vrs(shell, Real) if shell.vars[vr].name.startswith("y[")]
    with pytest.raises(VariableAccessError, match=r"GainSum: fmi2GetReal: value reference 9999 is not a "
                                                  r"variable of this FMU \(value references are 0\.\.89\)") as e:
        shell.get_real([u[0], 9999])
    assert e.value.fmi2_status == 3 and e.value.logged
    assert shell.log_queue[-1].msg == str(e.value)
    with pytest.raises(VariableAccessError, match=r"fmi2SetReal: y\[1\] \(value reference \d+\) cannot be set"):
        shell.set_real([u[0], y[0]], [5.0, 6.0])
    assert shell.u[0] == 0.0  # the whole call was refused before anything was set
    with pytest.raises(VariableAccessError, match="value reference -1 is not a variable"):
        shell.set_real([-1], [1.0])  # element by element, the first time
    with pytest.raises(VariableAccessError, match="value reference -1 is not a variable"):
        shell._qcs_access_function(4, [-1])  # and when the binary asks for a plan
    with pytest.raises(TypeError, match="not of type Real"):  # pythonfmu's error (fmi2Fatal), as before
        shell.get_real([shell.vars[_vrs(shell, Integer)[0]].value_reference])


def test_a_set_in_initialization_mode_marks_the_outputs_out_of_date():
    shell = _shell_class("GainSum")(instance_name="init")
    names = {var.name: vr for vr, var in shell.vars.items()}
    shell.set_integer([names["nu"], names["ny"]], [2, 2])
    shell.set_real([names["K[1,1]"], names["K[2,2]"]], [2.0, 3.0])
    shell.enter_initialization_mode()
    y = [names["y[1]"], names["y[2]"]]
    u = [names["u[1]"], names["u[2]"]]
    assert shell.get_real(y) == [0.0, 0.0]
    shell.set_real(u[:1], [1.0])
    assert shell.get_real(y) == [2.0, 0.0]
    shell.set_real(u, [2.0, 2.0])
    set_u, get_y = shell._qcs_access_function(4, u), shell._qcs_access_function(0, y)  # met before: plans
    assert get_y() == [4.0, 6.0]
    set_u([4.0, 5.0])  # the binary's path marks them too
    assert get_y() == [8.0, 15.0]
    shell.exit_initialization_mode()
    assert shell.get_real(y) == [8.0, 15.0]


# ------------------------------------------------------------------------------------------- through FMI
H = 0.01


@pytest.fixture(scope="module")
def gain_sum_fmus(tmp_path_factory):
    """GainSum built as usual (our binary) and without a C compiler (pythonfmu's binary kept)."""
    from orchestrator.fmi.build import build_fmu, builtin_components

    ours = build_fmu(builtin_components()["GainSum"]).path
    stock = _build_without_compiler(builtin_components()["GainSum"], tmp_path_factory.mktemp("stock"))
    return ours, stock


@pytest.fixture(scope="module")
def discrete_probe_fmus(tmp_path_factory):
    from orchestrator.fmi.build import build_fmu

    source = TEST_SOURCES / "discrete_probe_fmu.py"
    return build_fmu(source).path, _build_without_compiler(source, tmp_path_factory.mktemp("stock_discrete"))


def _build_without_compiler(source: Path, cache: Path) -> Path:
    from orchestrator.fmi.build import build_fmu

    mp = pytest.MonkeyPatch()
    mp.setenv("CC", str(cache / "no-such-compiler"))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # "keeping pythonfmu's own linux64 binary"
            path = build_fmu(source, cache).path
    finally:
        mp.undo()
    with zipfile.ZipFile(path) as z:
        assert "resources/qcs_python.txt" not in z.namelist()  # really pythonfmu's binary
    return path


def _in_child(function: str, *args: str):
    """``function(*args)`` of this module in a fresh Python process, its result through JSON: pythonfmu's
    binary corrupts the heap when it is unloaded (see shared/notes/fmi-pitfalls.md), which must not happen in
    the test session's process."""
    code = (f"import json, sys; sys.path.insert(0, {str(ROOT)!r}); from tests import test_fmu_fast_paths as t; "
            f"print(json.dumps(t.{function}(*sys.argv[1:])))")
    proc = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, timeout=120,
                          cwd=ROOT)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return json.loads(proc.stdout.splitlines()[-1])


def _plain(bits: list) -> list:
    return [[t.__name__, v.hex() if isinstance(v, bytes) else v] for t, v in bits]


def _gain_sum_parameters(rng: random.Random) -> dict:
    values: dict = {"nu": 8, "ny": 8}
    values |= {f"K[{i},{j}]": rng.uniform(-2, 2) for i in range(1, 9) for j in range(1, 9)}
    values |= {f"c[{i}]": rng.uniform(-1, 1) for i in range(1, 9)}
    return values


def gain_sum_trace(path: str, name: str) -> list:
    """A session of get/set calls in many orders (more distinct reference lists than the binary caches)."""
    from tests.helpers import fmu_in_initialization

    rng = random.Random(15)
    model, inst = fmu_in_initialization(path, name, _gain_sum_parameters(rng))
    s = inst._slave
    u = [model.variables[f"u[{i}]"].vr for i in range(1, 9)]
    y = [model.variables[f"y[{i}]"].vr for i in range(1, 9)]
    patterns = [u, u[::-1], u[2:5], [u[0]], [u[3], u[3], u[1], u[3]], u[1::2] + u[::2], [u[7], u[0]]]
    out = [_plain(_bits(s.getReal(y)))]
    s.setReal(u, [float(i + 1) for i in range(8)])
    out.append(_plain(_bits(s.getReal(y))))
    inst.exit_initialization_mode()
    out.append(_plain(_bits(s.getReal(y))))
    for k in range(3 * len(patterns)):
        request = patterns[k % len(patterns)]
        s.setReal(request, _random_values(Real, len(request), rng))
        s.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        out.append(_plain(_bits(s.getReal(patterns[(k + 3) % len(patterns)][::-1] + y))))
        out.append(_plain(_bits(s.getReal(u + [y[k % 8]] * 3))))
    out.append(_plain(_bits(s.getInteger([model.variables["nu"].vr, model.variables["ny"].vr] * 2))))
    every = list(model.variables[n].vr for n in _gain_sum_parameters(rng) if n not in ("nu", "ny")) + u + y
    for _ in range(300):  # more lists than the shell keeps plans for: the binary falls back per call
        request = rng.sample(every, rng.randint(1, 20))
        settable = [vr for vr in request if vr in u]  # parameters are fixed in Step Mode (refused)
        s.setReal(settable, _random_values(Real, len(settable), rng))
        out.append(_plain(_bits(s.getReal(request))))
    inst.close()
    return out


def fixed_parameter_in_step_mode(path: str) -> list:
    """Status and log of fmi2SetReal on a fixed parameter after fmi2ExitInitializationMode, then whether the
    instance still steps and the parameter kept its value."""
    from fmpy.fmi1 import FMICallException

    from tests.helpers import fmu_in_initialization

    model, inst = fmu_in_initialization(path, "fixed", {"K[1,1]": 2.0})
    inst.exit_initialization_mode()
    vr = model.variables["K[1,1]"].vr
    try:
        inst._slave.setReal([vr], [5.0])
        status = 0
    except FMICallException as exc:
        status = exc.status
    errors = [line for line in inst.log if line.startswith(("[error]", "[fatal]"))]
    if status == 4:
        return [status, errors, None, None]
    inst.do_step(0.0, H)
    value = inst._slave.getReal([vr])[0]
    inst.close()
    return [status, errors, True, value]


def test_a_fixed_parameter_set_in_step_mode_is_refused_by_both_binaries(gain_sum_fmus):
    ours, stock = gain_sum_fmus
    message = ("GainSum: fmi2SetReal: K[1,1] (value reference {}) is a fixed parameter: it can only be set before "
               "fmi2ExitInitializationMode (tunable parameters of this FMU: none)")
    status, errors, steps, value = _in_child("fixed_parameter_in_step_mode", str(ours))
    assert status == 3 and steps and value == 2.0  # fmi2Error, the instance goes on, nothing was set
    assert len(errors) == 1 and errors[0].startswith("[error] GainSum: fmi2SetReal: K[1,1] (value reference ")
    assert errors[0].endswith(message.split("}")[1])
    # pythonfmu's binary (kept only without a C compiler) makes every exception fmi2Fatal, logging the message
    status, errors, _, _ = _in_child("fixed_parameter_in_step_mode", str(stock))
    assert status == 4 and any("K[1,1]" in line and "is a fixed parameter" in line for line in errors)


def outer_loop_trace(path: str) -> list:
    """An OuterLoop (list ports) through fmpy: changing subsets of its inputs set, steps, outputs and inputs read."""
    from tests.helpers import fmu_in_initialization

    rng = random.Random(16)
    model, inst = fmu_in_initialization(path, "outer", {"controller": "npsi_nested", "integral": True})
    s = inst._slave
    inputs = [v.vr for v in model.variables.values() if v.causality == "input"]
    outputs = [v.vr for v in model.variables.values() if v.causality == "output"]
    out = []
    inst.exit_initialization_mode()
    for k in range(60):
        request = inputs[:13] if k % 3 else rng.sample(inputs, rng.randint(1, len(inputs)))
        s.setReal(request, [rng.uniform(-1, 1) for _ in request])
        s.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        out.append(_plain(_bits(s.getReal(outputs))))
        out.append(_plain(_bits(s.getReal(inputs[::-1] + outputs[:2] * 2))))
    inst.close()
    return out


def test_list_ports_through_both_binaries(tmp_path_factory):
    from orchestrator.fmi.build import build_fmu, builtin_components

    source = builtin_components()["OuterLoop"]
    ours = build_fmu(source).path
    stock = _build_without_compiler(source, tmp_path_factory.mktemp("stock_outer"))
    assert _in_child("outer_loop_trace", str(ours)) == _in_child("outer_loop_trace", str(stock))


def test_our_binary_gives_the_results_of_pythonfmus_binary(gain_sum_fmus):
    ours, stock = gain_sum_fmus
    trace = _in_child("gain_sum_trace", str(ours), "ours")
    assert trace == _in_child("gain_sum_trace", str(stock), "stock")
    assert trace[0] != trace[1] == trace[2]  # the set in Initialization Mode reached the outputs read there


def discrete_probe_trace(path: str) -> list:
    from tests.helpers import fmu_in_initialization

    model, inst = fmu_in_initialization(path, "discrete", {"offset": 3})
    s = inst._slave
    vr = {name: model.variables[name].vr for name in ("n_in", "b_in", "n_out", "b_out", "steps", "parity")}
    trace = [s.getInteger([vr["n_out"]]), s.getBoolean([vr["b_out"]])]
    s.setInteger([vr["n_in"], vr["n_in"]], [4, 7])  # repeated: the last value stays
    s.setBoolean([vr["b_in"]], [True])
    trace += [s.getInteger([vr["n_out"], vr["n_in"]]), s.getBoolean([vr["b_out"], vr["b_in"]])]
    inst.exit_initialization_mode()
    for k in range(3):
        s.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        trace += [s.getInteger([vr["steps"], vr["n_out"], vr["steps"]]), s.getBoolean([vr["parity"]])]
    inst.close()
    return trace


def test_integer_and_boolean_through_both_binaries(discrete_probe_fmus):
    traces = [_in_child("discrete_probe_trace", str(path)) for path in discrete_probe_fmus]
    assert traces[0] == traces[1]
    assert traces[0][2] == [10, 7] and traces[0][3] == [False, True]


def test_an_unknown_reference_through_our_binary_is_fmi2error_and_the_instance_goes_on(gain_sum_fmus):
    from fmpy.fmi1 import FMICallException

    from tests.helpers import fmu_in_initialization

    model, inst = fmu_in_initialization(gain_sum_fmus[0], "unknown", {"K[1,1]": 2.0})
    inst.exit_initialization_mode()
    s = inst._slave
    u1, y1 = model.variables["u[1]"].vr, model.variables["y[1]"].vr
    for call in (lambda: s.getReal([y1, 9999]), lambda: s.setReal([9999], [1.0]), lambda: s.setReal([y1], [1.0])):
        with pytest.raises(FMICallException) as failure:
            call()
        assert failure.value.status == 3  # fmi2Error, not fmi2Fatal
    assert "[error] GainSum: fmi2GetReal: value reference 9999 is not a variable of this FMU" in inst.log[0]
    assert inst.log[2].startswith("[error] GainSum: fmi2SetReal: y[1] (value reference")
    assert not any("Traceback" in line for line in inst.log)
    s.setReal([u1], [1.5])
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=H)
    assert s.getReal([y1]) == [3.0]
    inst.close()


def test_after_reset_our_binary_reads_and_writes_the_new_slave(gain_sum_fmus):
    from tests.helpers import fmu_in_initialization

    model, inst = fmu_in_initialization(gain_sum_fmus[0], "reset", {"K[1,1]": 2.0})
    inst.exit_initialization_mode()
    s = inst._slave
    u1, y1 = model.variables["u[1]"].vr, model.variables["y[1]"].vr
    s.setReal([u1], [5.0])
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=H)
    assert s.getReal([u1, y1]) == [5.0, 10.0]
    s.reset()  # a new Python slave: the access functions of the old one must not be used
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    assert s.getReal([u1, y1]) == [0.0, 0.0]
    s.setReal([u1], [1.0])
    s.exitInitializationMode()
    assert s.getReal([u1, y1]) == [1.0, 0.0]  # K[1,1] is back to its default, 0
    inst.close()
