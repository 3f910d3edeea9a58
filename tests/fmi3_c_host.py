"""The bare FMI 3.0 C host tests/c_host/fmi3_host.c from Python (issue 22): compiled with gcc against fmpy's FMI 3.0
headers, driven by a `Script` written from any FMI 3 co-simulation FMU's model description (value references,
types, array sizes), its printed rows read back, and the same script run in fmpy on the same FMU (FMU3Slave) and
on the FMI 2.0 build of the same model (FMU2Slave, each array by its FMI 2 elements), so that a test compares
the three bit for bit. Used by tests/test_c_host_fmi3.py (the native FMUs) and tests/test_python_fmi3.py (the
Python ones)."""
import math
import shutil
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import fmpy
import numpy as np
import pytest

from orchestrator.fmi import build

HERE = Path(__file__).resolve().parent
FMI_HEADERS = Path(fmpy.__file__).parent / "c-code"
STEPS = 12
#: the FMI 3 types the host and fmpy's FMU3Slave both move (fmpy's getter/setter name)
FMPY3 = {"Float64": "Float64", "Float32": "Float32", "Int8": "Int8", "UInt8": "UInt8", "Int16": "Int16",
         "UInt16": "UInt16", "Int32": "Int32", "UInt32": "UInt32", "Int64": "Int64", "UInt64": "UInt64",
         "Boolean": "Boolean", "String": "String"}


def compile_host(source: str, out: Path, *flags: str) -> Path:
    gcc = shutil.which("gcc")
    if gcc is None:
        pytest.skip("gcc is not installed: the C hosts cannot be compiled")
    subprocess.run([gcc, "-O1", "-Wall", "-Wextra", "-Werror", str(HERE / "c_host" / source), "-o", str(out),
                    "-I", str(FMI_HEADERS), *flags, "-ldl"], check=True, capture_output=True, text=True)
    return out


# ------------------------------------------------------------------------------------------ the script
def size(var) -> int:
    return math.prod(int(d.start) for d in var.dimensions) if var.dimensions else 1


def _text(type_: str, value) -> str:
    if type_ == "Boolean":
        return "1" if value in (True, 1, "true", "1") else "0"
    if type_ in ("Float64", "Float32"):
        return repr(float(value))
    return str(value) if type_ == "String" else str(int(value))


@dataclass
class Script:
    """One run of an FMI 3 FMU, in its own value references: sets in Instantiated, sets in Initialization Mode,
    sets before step k (k = 1..steps - 1), and the variables read after initialization and every step."""
    md: object
    step: float
    steps: int = STEPS
    sets: list = field(default_factory=list)  # (var, values)
    inits: list = field(default_factory=list)
    at: dict = field(default_factory=dict)  # k -> [(var, values)]
    gets: list = field(default_factory=list)  # vars

    @classmethod
    def scripted(cls, md, parameters=None, steps=STEPS):
        """Every parameter set (to `parameters[name]`, else its start value), every Float64 input its start
        plus a small sine of the step and the element, set in Initialization Mode and before every step, every
        output read."""
        variables = [v for v in md.modelVariables if v.causality != "independent"]
        step = float(md.defaultExperiment.stepSize) if md.defaultExperiment and md.defaultExperiment.stepSize \
            else 0.01
        script = cls(md, step, steps)
        parameters = parameters or {}
        for var in variables:
            if var.causality == "parameter" and var.type in FMPY3 and (var.start is not None or var.name in parameters):
                value = parameters.get(var.name, var.start)
                values = [value] if var.type == "String" else np.ravel(
                    value if var.name in parameters else str(value).split()).tolist()
                script.sets.append((var, values))
        inputs = [v for v in variables if v.causality == "input" and v.type == "Float64"]
        for k in range(steps):
            for var in inputs:
                start = [float(s) for s in str(var.start).split()] if var.start is not None else [0.0] * size(var)
                values = [s + 0.05 * math.sin(0.7 * k + 1.3 * e) for e, s in enumerate(start)]
                (script.inits if k == 0 else script.at.setdefault(k, [])).append((var, values))
        script.gets = [v for v in variables if v.causality == "output" and v.type in FMPY3 and v.type != "String"]
        return script

    def text(self) -> str:
        md = self.md
        lines = [f"model {md.coSimulation.modelIdentifier}", f"token {md.guid}", f"steps {self.steps}",
                 f"step {self.step!r}"]
        for word, entries in (("set", self.sets), ("init", self.inits)):
            lines += [f"{word} {v.type} {v.valueReference} " + " ".join(_text(v.type, x) for x in values)
                      for v, values in entries]
        lines += [f"at {k} {v.type} {v.valueReference} " + " ".join(_text(v.type, x) for x in values)
                  for k, entries in sorted(self.at.items()) for v, values in entries]
        lines += [f"get {v.type} {v.valueReference} {size(v)}" for v in self.gets]
        return "\n".join(lines) + "\n"


def run_fmi3_host(host: Path, fmu_dir: Path, script: Script, env=None) -> subprocess.CompletedProcess:
    script_file = Path(fmu_dir).parent / f"{Path(fmu_dir).name}.script"
    script_file.write_text(script.text())
    return subprocess.run([str(host), str(fmu_dir), str(script_file)], capture_output=True, text=True,
                          env={} if env is None else env, timeout=120)


def host_rows(proc, rounds=2):
    """The printed values of each round, [[t, v1, v2...] per time point]; both rounds must agree."""
    assert "Segmentation" not in proc.stderr and "corrupted" not in proc.stderr, proc.stderr
    assert proc.returncode == 0, f"rc {proc.returncode}\nstdout:\n{proc.stdout}\nstderr:\n{proc.stderr}"
    by_round = [[[float(x) for x in line.split()[2:]] for line in proc.stdout.splitlines()
                 if line.startswith(f"round {r} ") and " at " not in line] for r in range(1, rounds + 1)]
    assert all(rows == by_round[0] for rows in by_round), "the rounds differ"
    return by_round[0]


def fmpy_fmi3_rows(fmu_dir: Path, script: Script):
    """The same script in fmpy's FMU3Slave (Python as the host of the same binary)."""
    from fmpy.fmi3 import FMU3Slave

    md = script.md
    slave = FMU3Slave(guid=md.guid, unzipDirectory=str(fmu_dir), modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName="fmpy")
    slave.instantiate()

    def put(entries):
        for var, values in entries:
            setter = getattr(slave, f"set{FMPY3[var.type]}")
            setter([var.valueReference], [_cast(var.type, x) for x in values])

    def row(t):
        values = [t]
        for var in script.gets:
            values += [float(x) for x in getattr(slave, f"get{FMPY3[var.type]}")([var.valueReference], size(var))]
        return values

    return _drive(script, slave, put, row,
                  lambda: slave.enterInitializationMode(startTime=0.0, stopTime=script.steps * script.step))


def _drive(script: Script, slave, put, row, enter):
    """The host's sequence in fmpy: the sets, Initialization Mode and its sets, then each step's sets, the step
    and the values read (put(entries) sets, row(t) reads, enter() enters Initialization Mode)."""
    put(script.sets)
    enter()
    put(script.inits)
    slave.exitInitializationMode()
    rows = [row(0.0)]
    for k in range(script.steps):
        put(script.at.get(k, []))
        slave.doStep(k * script.step, script.step)
        rows.append(row((k + 1) * script.step))
    slave.terminate()
    slave.freeInstance()
    return rows


def _cast(type_, value):
    if type_ == "Boolean":
        return value in (True, 1, "true", "1")
    if type_ == "String":
        return str(value)
    return float(value) if type_.startswith("Float") else int(value)


def fmpy_fmi2_twin_rows(fmi2_fmu: Path, fmu_dir: Path, script: Script):
    """The same script on the FMI 2 build of the same model in fmpy's FMU2Slave: each FMI 3 array by its FMI 2
    elements (name[i], name[i,j], row-major)."""
    from fmpy import read_model_description
    from fmpy.fmi2 import FMU2Slave

    md2 = read_model_description(str(fmi2_fmu))
    vr2 = {v.name: v.valueReference for v in md2.modelVariables}
    slave = FMU2Slave(guid=md2.guid, unzipDirectory=str(fmu_dir), modelIdentifier=md2.coSimulation.modelIdentifier,
                      instanceName="fmpy2")
    slave.instantiate()
    fmi2_type = {"Float64": "Real", "Int32": "Integer", "Boolean": "Boolean", "String": "String"}

    def elements(var):
        shape = [int(d.start) for d in var.dimensions]
        if not shape:
            return [vr2[var.name]]
        return [vr2[f"{var.name}[{','.join(str(i + 1) for i in index)}]"] for index in np.ndindex(*shape)]

    def put(entries):
        for var, values in entries:
            getattr(slave, f"set{fmi2_type[var.type]}")(elements(var), [_cast(var.type, x) for x in values])

    def row(t):
        values = [t]
        for var in script.gets:
            values += [float(x) for x in getattr(slave, f"get{fmi2_type[var.type]}")(elements(var))]
        return values

    def enter():
        slave.setupExperiment(startTime=0.0, stopTime=script.steps * script.step)
        slave.enterInitializationMode()

    return _drive(script, slave, put, row, enter)


# ------------------------------------------------------------------------------------------ the FMUs
class ExtractedFmus(dict):
    """name -> (the FMI 2 FMU, the FMI 3 FMU, their extracted folders), built and extracted when first asked for."""

    def __init__(self, where):
        super().__init__()
        self.where = where

    def __missing__(self, name):
        from fmpy import extract

        fmi2, fmi3 = build.builtin_fmu_path(name), build.build_fmi3_fmu(name).path
        self[name] = (fmi2, fmi3, Path(extract(str(fmi2), str(self.where / f"{name}2"))),
                      Path(extract(str(fmi3), str(self.where / f"{name}3"))))
        return self[name]



# The two module-scoped fixtures a test module imports to use them (pytest finds them in its namespace).
@pytest.fixture(scope="module")
def fmi3_host(tmp_path_factory) -> Path:
    """tests/c_host/fmi3_host.c compiled, once per module."""
    return compile_host("fmi3_host.c", tmp_path_factory.mktemp("c_host") / "fmi3_host")


@pytest.fixture(scope="module")
def extracted_fmus(tmp_path_factory) -> ExtractedFmus:
    return ExtractedFmus(tmp_path_factory.mktemp("fmus"))


def assert_host_equals_fmi2_and_fmpy(fmi3_host, fmus, name, parameters=None):
    """The scripted run of FMU `name` (`parameters` off their start values) in the bare host, with an empty
    environment, equal bit for bit to the FMI 2 build's in fmpy and to fmpy's FMI 3 loop; (script, rows)."""
    from fmpy import read_model_description

    fmi2, fmi3, dir2, dir3 = fmus[name]
    script = Script.scripted(read_model_description(str(fmi3)), parameters)
    rows = host_rows(run_fmi3_host(fmi3_host, dir3, script))
    assert len(rows) == STEPS + 1 and len(rows[0]) > 1
    twin = fmpy_fmi2_twin_rows(fmi2, dir2, script)
    assert np.array(rows).tobytes() == np.array(twin).tobytes()  # %.17g round-trips: bit equality
    assert rows == fmpy_fmi3_rows(dir3, script)
    return script, rows
