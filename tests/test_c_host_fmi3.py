"""Every FMI 3.0 FMU we build in a bare FMI 3.0 C host (issue 22): tests/c_host/fmi3_host.c, compiled here with gcc
against fmpy's FMI 3.0 headers, dlopens the FMU's binary from its extracted folder, sets its parameters and
start values, steps it with scripted inputs and prints its outputs, twice in one process, with an EMPTY
environment. The values must equal, bit for bit, those of the same run of the FMI 2.0 build of the same model
in fmpy (another binary, another host), and those of fmpy's own FMI 3 loop on the same FMU; one twin also
against the FMI 2 build in the bare FMI 2.0 host (tests/c_host/fmi2_host.c). The quick pass runs DelayLine,
GainSumC (parameters off their defaults), QuadrotorPlantC and LinearStateSpaceC; the slow pass every other
native FMI 3 FMU.

`Script` and `run_fmi3_host` take any FMI 3 co-simulation FMU's model description (value references, types,
array sizes), so that FMUs of other origins (pythonfmu3's) run the same way."""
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
QUICK = ("DelayLine", "GainSumC", "QuadrotorPlantC")
#: the FMI 3 types the host and fmpy's FMU3Slave both move (fmpy's getter/setter name)
FMPY3 = {"Float64": "Float64", "Float32": "Float32", "Int8": "Int8", "UInt8": "UInt8", "Int16": "Int16",
         "UInt16": "UInt16", "Int32": "Int32", "UInt32": "UInt32", "Int64": "Int64", "UInt64": "UInt64",
         "Boolean": "Boolean", "String": "String"}


def _compile(source: str, out: Path, *flags: str) -> Path:
    gcc = shutil.which("gcc")
    if gcc is None:
        pytest.skip("gcc is not installed: the C hosts cannot be compiled")
    subprocess.run([gcc, "-O1", "-Wall", "-Wextra", "-Werror", str(HERE / "c_host" / source), "-o", str(out),
                    "-I", str(FMI_HEADERS), *flags, "-ldl"], check=True, capture_output=True, text=True)
    return out


@pytest.fixture(scope="module")
def fmi3_host(tmp_path_factory):
    return _compile("fmi3_host.c", tmp_path_factory.mktemp("c_host") / "fmi3_host")


# ------------------------------------------------------------------------------------------ the script
def _size(var) -> int:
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
                start = [float(s) for s in str(var.start).split()] if var.start is not None else [0.0] * _size(var)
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
        lines += [f"get {v.type} {v.valueReference} {_size(v)}" for v in self.gets]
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
            values += [float(x) for x in getattr(slave, f"get{FMPY3[var.type]}")([var.valueReference], _size(var))]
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
class _Built(dict):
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


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    return _Built(tmp_path_factory.mktemp("fmus"))


#: parameters off their defaults where the default run would show little
PARAMETERS = {
    "DelayLine": {"n": 3, "delay": 0.03, "hold_first_sample": False, "initial": np.linspace(-1.0, -16.0, 16)},
    "GainSumC": {"nu": 3, "ny": 2, "c": [1 / 3, -2.5e-7] + [0.0] * 6,
                 "K": np.pad([[1.5, -2.0, 0.25], [3.0, 4.0, -1e-3]], ((0, 6), (0, 5))).ravel()},
}


def _check(fmi3_host, fmus, name):
    from fmpy import read_model_description

    fmi2, fmi3, dir2, dir3 = fmus[name]
    script = Script.scripted(read_model_description(str(fmi3)), PARAMETERS.get(name))
    rows = host_rows(run_fmi3_host(fmi3_host, dir3, script))
    assert len(rows) == STEPS + 1 and len(rows[0]) > 1
    twin = fmpy_fmi2_twin_rows(fmi2, dir2, script)
    assert np.array(rows).tobytes() == np.array(twin).tobytes()  # %.17g round-trips: bit equality
    assert rows == fmpy_fmi3_rows(dir3, script)
    return script, rows


@pytest.mark.parametrize("name", QUICK)
def test_the_fmi3_fmu_in_the_bare_c_host_equals_its_fmi2_build(fmi3_host, fmus, name):
    script, rows = _check(fmi3_host, fmus, name)
    if name == "DelayLine":  # and the delay itself: 3 steps, initial[] until then, only n = 3 signals
        ys = np.array(rows)[:, 1:17]
        u = [np.array(values) for values in [script.inits[0][1], *(script.at[k][0][1] for k in range(1, STEPS))]]
        assert np.array_equal(ys[:3, :3], np.tile([-1.0, -2.0, -3.0], (3, 1)))
        assert all(np.array_equal(ys[k, :3], u[k - 3][:3]) for k in range(3, STEPS + 1)) and not ys[:, 3:].any()


@pytest.mark.slow
@pytest.mark.parametrize("name", [n for n in build.fmi3_components() if n not in QUICK])
def test_every_other_fmi3_fmu_in_the_bare_c_host_equals_its_fmi2_build(fmi3_host, fmus, name):
    _check(fmi3_host, fmus, name)


def test_the_fmi3_host_equals_the_fmi2_host_on_the_fmi2_build(fmi3_host, fmus, tmp_path):
    """LinearStateSpaceC, x' = -x + u (A[1,1] = -1, B = C = 1, u = 2) set in Initialization Mode: the FMI 3 FMU in
    the FMI 3 host and the FMI 2 FMU in tests/c_host/fmi2_host.c print the same bits."""
    from fmpy import read_model_description

    fmi2, fmi3, dir2, dir3 = fmus["LinearStateSpaceC"]
    md3, md2 = read_model_description(str(fmi3)), read_model_description(str(fmi2))
    var3 = {v.name: v for v in md3.modelVariables}
    vr2 = {v.name: v.valueReference for v in md2.modelVariables}
    changed = {"A": -1.0, "B": 1.0, "C": 1.0, "u": 2.0}  # the first element of each
    script = Script(md3, 0.01, 20)
    for name, first in changed.items():
        values = [float(s) for s in var3[name].start.split()]
        script.inits.append((var3[name], [first] + values[1:]))
    script.gets = [var3["x"], var3["y"]]
    rows = host_rows(run_fmi3_host(fmi3_host, dir3, script))
    fmi2_host = _compile("fmi2_host.c", tmp_path / "fmi2_host")
    sets = ",".join(f"{vr2[n + ('[1,1]' if n in 'ABC' else '[1]')]}={v!r}" for n, v in changed.items())
    gets = [vr2[f"{n}[{i + 1}]"] for n in ("x", "y") for i in range(_size(var3[n]))]
    proc = subprocess.run([str(fmi2_host), str(dir2 / "binaries" / "linux64" / "LinearStateSpaceC.so"), md2.guid,
                           (dir2 / "resources").as_uri(), "20", "0.01", sets, ",".join(map(str, gets))],
                          capture_output=True, text=True, env={}, timeout=120)
    assert proc.returncode == 0, proc.stderr
    rows2 = [[float(x) for x in line.split()[2:]] for line in proc.stdout.splitlines() if line.startswith("round 1 ")]
    assert rows == rows2
    assert rows[-1][1] == pytest.approx(2.0 * (1.0 - math.exp(-0.2)), rel=1e-12)  # x(0.2), independently


def test_a_refused_set_in_step_mode_is_printed_and_the_run_goes_on(fmi3_host, fmus):
    """A fixed parameter set between steps (an `at` line): fmi3Error with the FMU's message on stderr, nothing
    changed, the same values as without it."""
    from fmpy import read_model_description

    _, fmi3, _, dir3 = fmus["DelayLine"]
    script = Script.scripted(read_model_description(str(fmi3)), PARAMETERS["DelayLine"])
    clean = host_rows(run_fmi3_host(fmi3_host, dir3, script))
    delay = next(var for var, _ in script.sets if var.name == "delay")
    script.at.setdefault(5, []).append((delay, [0.05]))
    proc = run_fmi3_host(fmi3_host, dir3, script)
    assert host_rows(proc) == clean
    assert "round 1 at 5 status 3" in proc.stdout and "round 2 at 5 status 3" in proc.stdout
    assert proc.stderr.count("DelayLine: the parameters delay and initial are fixed after initialization") == 2


def test_a_bad_script_is_exit_2_naming_the_line(fmi3_host, tmp_path):
    script = tmp_path / "bad.script"
    script.write_text("model X\ntoken {t}\nsteps 1\nstep 0.1\nset Float65 1 2.0\n")
    proc = subprocess.run([str(fmi3_host), str(tmp_path), str(script)], capture_output=True, text=True, env={})
    assert proc.returncode == 2
    assert proc.stderr == (f"fmi3_host: {script}, line 5: expected a type (Float64, Float32, Int8 ... UInt64, "
                           "Boolean, String): Float65\n")
