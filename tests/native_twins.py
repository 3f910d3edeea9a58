"""What the tests of the native C twins (tests/test_native_*.py) share: the comparison of a twin's model
description with its Python FMU's, runs of a scenario with and without the twins and their comparison, fmpy
instances of a twin side by side with its Python FMU, the compilation of its sources alone and the FMU state
round trip. Not a test file."""
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest
import yaml


# ---------------------------------------------------------------------------------------------- model descriptions
def description(path):
    with zipfile.ZipFile(path) as z:
        return ET.fromstring(z.read("modelDescription.xml"))


def compare_descriptions(python_path, native_path, *, constant_step=False):
    """The two model descriptions declare the same variables, structure, units, annotations and step, and the twin
    takes variable communication steps (constant_step: neither does, both keep a history on their first step's
    grid). Returns how many variables they declare."""
    python, native = description(python_path), description(native_path)

    def variables(root):
        return [(dict(v.attrib), v[0].tag, dict(v[0].attrib)) for v in root.find("ModelVariables")]

    # names, value references, causality, variability, type, start, unit, min, max, description
    assert variables(native) == variables(python)

    def structure(root):
        return [(part.tag, [dict(u.attrib) for u in part]) for part in root.find("ModelStructure")]

    assert structure(native) == structure(python)
    for element in ("UnitDefinitions", "VendorAnnotations"):
        mine, theirs = native.find(element), python.find(element)
        assert (mine is None) == (theirs is None), element
        if mine is not None:
            assert ET.tostring(mine).split() == ET.tostring(theirs).split()
    assert native.find("DefaultExperiment").get("stepSize") == python.find("DefaultExperiment").get("stepSize")
    variable_steps = [root.find("CoSimulation").get("canHandleVariableCommunicationStepSize")
                      for root in (native, python)]
    assert variable_steps == ["false", "false"] if constant_step else variable_steps[0] == "true"
    return len(variables(native))


# ---------------------------------------------------------------------------------------------- scenario runs
def run_completed(raw, swap=None, settings=None):
    """A copy of the scenario `raw` run with the FMU of each component in `swap` (component -> FMU) replaced;
    the run must complete."""
    import orchestrator

    raw = yaml.safe_load(yaml.safe_dump(raw))
    for component, fmu in (swap or {}).items():
        raw["components"][component]["fmu"] = fmu
    result = orchestrator.run(raw, set=settings)
    assert result.outcome.status == "completed", result.outcome.reason
    return result


def assert_same_runs(python, native, *, rows=None, bitwise=True):
    """Both runs recorded the same signals over the same rows (`rows` of them, else more than 100), with the same
    bits, or (bitwise=False) each within 1e-12 * max(1, |python|). Returns both tables."""
    assert python.labels == native.labels
    a, b = np.asarray(python.rows, dtype=float), np.asarray(native.rows, dtype=float)
    assert a.shape == b.shape and (a.shape[0] == rows if rows is not None else a.shape[0] > 100), a.shape
    if bitwise:
        assert a.tobytes() == b.tobytes(), np.abs(a - b).max()  # every recorded signal, bit for bit
    else:
        assert np.all(np.abs(a - b) <= 1e-12 * np.maximum(1.0, np.abs(a))), np.abs(a - b).max()
    return a, b


def run_swapped(scenario, swaps, stop_time):
    """The scenario as shipped and with every component of each FMU in `swaps` replaced by its twin (python
    name -> native name): the recorded rows of both runs."""
    import orchestrator

    raw = orchestrator.load(scenario).raw
    components = {}
    for python, native in swaps.items():
        names = [name for name, c in raw["components"].items() if c and c.get("fmu") == python]
        assert names, f"{scenario} has no {python}"
        components.update({name: native for name in names})
    results = [run_completed(raw, swap, {"stop_time": stop_time}) for swap in ({}, components)]
    assert results[0].labels == results[1].labels
    return [np.asarray(r.rows, dtype=float) for r in results]


# ---------------------------------------------------------------------------------------------- fmpy instances
class Twin:
    """fmpy's FMU2Slave on an extracted FMU: values by name (an array parameter by its base name), its log."""

    def __init__(self, path, tmp, name):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        from orchestrator.fmi.fmu import callback_functions

        self.md = read_model_description(str(path))
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=extract(str(path), str(tmp / name)),
                               modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.log = []

        def logger(env, instance, status, category, message):
            self.log.append((status, message.decode().replace("%%", "%")))

        self._callbacks = callback_functions(logger)
        self.slave.instantiate(loggingOn=True, callbacks=self._callbacks)  # pythonfmu logs nothing without
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.prefix = self.md.coSimulation.modelIdentifier + ": "

    def names(self, name):
        if name in self.vars:
            return [name]
        return [n for n in self.vars if n.startswith(name + "[")]  # in declaration order: row by row

    def set(self, values):
        for name, value in values.items():
            names = self.names(name)
            flat = np.ravel(np.asarray(value, dtype=object)).tolist() if len(names) > 1 else [value]
            assert len(flat) == len(names), name
            for n, x in zip(names, flat):
                v = self.vars[n]
                if v.type == "Real":
                    self.slave.setReal([v.valueReference], [float(x)])
                elif v.type == "Integer":
                    self.slave.setInteger([v.valueReference], [int(x)])
                elif v.type == "Boolean":
                    self.slave.setBoolean([v.valueReference], [bool(x)])
                else:
                    self.slave.setString([v.valueReference], [x])

    def reals(self, names):
        return self.slave.getReal([self.vars[n].valueReference for n in names])

    def messages(self, status):
        """The messages of that status (3 error, 1 warning), without the FMU's name."""
        return [m[len(self.prefix):] if m.startswith(self.prefix) else m for s, m in self.log if s == status]

    def close(self):
        self.slave.freeInstance()


class Slave:
    """fmpy's FMU2Slave on an extracted FMU, with its error log and the value references by name."""

    def __init__(self, path, tmp, name):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        from orchestrator.fmi.fmu import callback_functions

        self.md = read_model_description(str(path))
        self.dir = extract(str(path), str(tmp / name))
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                               modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.log = []

        def logger(env, instance, status, category, message):
            if status == 3:  # fmi2Error
                self.log.append(message.decode().replace("%%", "%"))

        self._callbacks = callback_functions(logger)
        self.slave.instantiate(loggingOn=False, callbacks=self._callbacks)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}

    def refs(self, prefix, n):
        return [self.vr[f"{prefix}[{i}]"] for i in range(1, n + 1)]

    def close(self):
        self.slave.freeInstance()


def pair(paths, tmp, tag, parameters, start_time=0.0):
    """The Python FMU and its twin, both with `parameters`, in Initialization Mode."""
    twins = [Twin(paths[name], tmp, f"{name}_{tag}") for name in paths]
    for t in twins:
        t.slave.setupExperiment(startTime=start_time)
        t.set(parameters)
        t.slave.enterInitializationMode()
    return twins


def compile_sources_alone(fmu, tmp):
    """The FMU validates clean, and its sources/ (listed in SourceFiles, with the headers beside them) compile
    on their own with every warning an error, against the FMI headers only, into a library that exports FMI."""
    import subprocess

    import fmpy
    from fmpy import read_model_description

    from orchestrator.fmi.build import validate

    assert validate(fmu) == []
    with zipfile.ZipFile(fmu) as z:
        z.extractall(tmp)
    listed = [name for config in read_model_description(str(fmu)).buildConfigurations
              for files in config.sourceFileSets for name in files.sourceFiles]
    assert listed and all(name.endswith(".c") for name in listed)
    library = tmp / "again.so"
    proc = subprocess.run(["gcc", "-shared", "-fPIC", "-std=gnu11", "-Wall", "-Wextra", "-Werror", "-I",
                           str(Path(fmpy.__file__).parent / "c-code"), "-I", str(tmp / "sources"),
                           *[str(tmp / "sources" / n) for n in listed], "-o", str(library), "-lm"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    symbols = subprocess.run(["nm", "-D", "--defined-only", str(library)], capture_output=True, text=True).stdout
    assert "fmi2DoStep" in symbols and "fmi2DeSerializeFMUstate" in symbols


# ---------------------------------------------------------------------------------------------- FMU state
def assert_state_round_trip(instance, reopen, run, split, end, *, slave=lambda i: i.slave, errors=lambda i: i.log):
    """An FMU state taken from `instance` after run(instance, 0, split) restores the run from there (run(i, first,
    last) takes those steps and returns their outputs as an array): set again in the same instance, and
    deserialized into the new one reopen() returns; bytes cut short are refused with an error that says so.
    slave(i) is the fmpy FMU2Slave of an instance, errors(i) its error messages. Returns the run after `split` and
    the new instance (the caller closes both)."""
    run(instance, 0, split)
    state = slave(instance).getFMUstate()
    serialized = slave(instance).serializeFMUstate(state)
    reference = run(instance, split, end)
    slave(instance).setFMUstate(state)
    assert run(instance, split, end).tobytes() == reference.tobytes()
    slave(instance).freeFMUstate(state)
    fresh = reopen()
    copy = slave(fresh).deSerializeFMUstate(serialized)
    slave(fresh).setFMUstate(copy)
    slave(fresh).freeFMUstate(copy)
    assert run(fresh, split, end).tobytes() == reference.tobytes()
    with pytest.raises(Exception):
        slave(fresh).deSerializeFMUstate(serialized[:-8])
    assert errors(fresh) and "are not a state of this binary" in errors(fresh)[-1]
    return reference, fresh


def assert_state_restores(path, tmp, parameters, step, split, end):
    """assert_state_round_trip on Twin instances of `path` with `parameters` (step(twin, k) takes step k and
    returns its outputs). Returns that run and the one of an instance that was not restored, for contrast."""
    def opened(name):
        twin = Twin(path, tmp, name)
        twin.slave.setupExperiment(startTime=0.0)
        twin.set(parameters)
        twin.slave.enterInitializationMode()
        twin.slave.exitInitializationMode()
        return twin

    def run(twin, first, last):
        return np.array([step(twin, k) for k in range(first, last)])

    twin = opened("state")
    reference, restored = assert_state_round_trip(twin, lambda: opened("restored"), run, split, end,
                                                  errors=lambda t: t.messages(3))
    unrestored = opened("unrestored")
    other = run(unrestored, split, end)
    for t in (twin, restored, unrestored):
        t.close()
    return reference, other


# ---------------------------------------------------------------------------------------------- refusals
def assert_refused_as_python(paths, python, native, values, begins=""):
    """With the parameters `values`, both FMUs refuse fmi2ExitInitializationMode; the twin logs one error, which
    begins with "<native>: <begins>" and is the Python FMU's with the twin's name."""
    from orchestrator.fmi.fmu import FmuCallError
    from tests.helpers import fmu_in_initialization

    messages = {}
    for name in (python, native):
        _, inst = fmu_in_initialization(paths[name], f"bad_{name}", values)
        with pytest.raises(FmuCallError):
            inst.exit_initialization_mode()
        messages[name] = [line for line in inst.log if line.startswith("[error]")]
        inst.close()
    assert len(messages[native]) == 1 and messages[native][0].startswith(f"[error] {native}: {begins}")
    assert messages[native] == [m.replace(f"{python}: ", f"{native}: ") for m in messages[python]]
