"""Every native twin with an FMI 3 wrapper (fmus/native/<name>/fmi3_<name>.c, issue 22), built by
build_fmi3_fmu with the model description generated from its FMI 2 one: it validates clean, runs under
fmpy.simulate_fmu, and equals its FMI 2 twin bit for bit, array element for FMI 2 scalar, on the same scripted
inputs; its FMU state round trip (get/set and serialize/deserialize) replays a step exactly. One build and one
instance per FMU and version for the module."""
import re
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from orchestrator.fmi import build
from orchestrator.fmi.fmi3_description import fmi3_model_description

TWINS = [n for n in build.fmi3_components() if build.implementation_of(build.builtin_components()[n]) == "native"]
STEPS = 12


#: the twins compared in the quick pass: the first one ported, the largest (arrays everywhere) and one that wraps
#: the header's step (its stop-time warning); every other twin in the slow pass, as a cold build costs about 1 s each
QUICK = ("GainSumC", "QuadrotorPlantC", "WindC")


def _twins(names):
    return [name if name in QUICK else pytest.param(name, marks=pytest.mark.slow) for name in names]


class _Built(dict):
    """name -> (its FMI 2 FMU, its FMI 3 FMU), built when a test first asks for it."""

    def __missing__(self, name):
        self[name] = (build.builtin_fmu_path(name), build.build_fmi3_fmu(name).path)
        return self[name]


@pytest.fixture(scope="module")
def fmus():
    return _Built()


def _elements(fmi3_var):
    """The FMI 2 names of an FMI 3 variable's elements, row-major: p -> p[1], p[2], p[3]; K -> K[1,1], K[1,2]..."""
    shape = [int(d.start) for d in fmi3_var.dimensions]
    if not shape:
        return [fmi3_var.name]
    return [f"{fmi3_var.name}[{','.join(str(i + 1) for i in index)}]" for index in np.ndindex(*shape)]


class _Pair:
    """The FMI 2 and the FMI 3 twin instantiated side by side; the FMI 2 side addressed by its own names."""

    def __init__(self, fmi2_path, fmi3_path, tmp):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave
        from fmpy.fmi3 import FMU3Slave

        self.md2, self.md3 = read_model_description(str(fmi2_path)), read_model_description(str(fmi3_path))
        self.vr2 = {v.name: v.valueReference for v in self.md2.modelVariables}
        self.fmu2 = FMU2Slave(guid=self.md2.guid, unzipDirectory=extract(str(fmi2_path), str(tmp / "2")),
                              modelIdentifier=self.md2.coSimulation.modelIdentifier, instanceName="fmi2")
        self.fmu3 = FMU3Slave(guid=self.md3.guid, unzipDirectory=extract(str(fmi3_path), str(tmp / "3")),
                              modelIdentifier=self.md3.coSimulation.modelIdentifier, instanceName="fmi3")
        self.fmu2.instantiate()
        self.fmu3.instantiate()
        self.step = float(self.md2.defaultExperiment.stepSize)
        self.variables = [v for v in self.md3.modelVariables if v.causality != "independent"]
        self.initialized = False

    def get(self, var):
        """(FMI 3 values, FMI 2 values) of one FMI 3 variable, element by element."""
        n, vrs = len(_elements(var)), [self.vr2[e] for e in _elements(var)]
        get3, get2 = {"Float64": (self.fmu3.getFloat64, self.fmu2.getReal),
                      "Int32": (self.fmu3.getInt32, self.fmu2.getInteger),
                      "Boolean": (self.fmu3.getBoolean, self.fmu2.getBoolean),
                      "String": (self.fmu3.getString, self.fmu2.getString)}[var.type]
        return list(get3([var.valueReference], n)), list(get2(vrs))

    def set_inputs(self, k):
        """Scripted inputs: each Float64 input element its start plus a small sine of the step and the element,
        the same on both sides."""
        for var in self.variables:
            if var.causality != "input" or var.type != "Float64":
                continue
            names = _elements(var)
            start = [float(s) for s in (var.start or "0").split()] if var.start else [0.0] * len(names)
            values = [s + 0.05 * np.sin(0.7 * k + 1.3 * e) for e, s in enumerate(start)]
            self.fmu3.setFloat64([var.valueReference], values)
            self.fmu2.setReal([self.vr2[n] for n in names], values)

    def initialize(self):
        self.fmu2.setupExperiment(startTime=0.0)
        self.fmu2.enterInitializationMode()
        self.fmu3.enterInitializationMode(startTime=0.0)
        self.set_inputs(0)
        self.fmu2.exitInitializationMode()
        self.fmu3.exitInitializationMode()
        self.initialized = True

    def outputs(self):
        return {var.name: self.get(var) for var in self.variables if var.causality == "output"}

    def close(self):
        for fmu in (self.fmu2, self.fmu3):
            if self.initialized:
                fmu.terminate()
            fmu.freeInstance()


def _bits(values):
    """Floats by their bits, strings as text (fmpy's FMI 2 getString gives bytes, its FMI 3 one str)."""
    return [np.float64(v).tobytes() if isinstance(v, float) else v.decode() if isinstance(v, bytes) else v
            for v in values]


@pytest.mark.parametrize("name", _twins(TWINS))
def test_it_validates_and_runs_under_fmpy(fmus, name):
    import fmpy
    from fmpy.validation import validate_fmu

    fmi3 = fmus[name][1]
    assert validate_fmu(str(fmi3)) == []
    md = fmpy.read_model_description(str(fmi3))
    assert md.fmiVersion == "3.0" and md.coSimulation.modelIdentifier == name
    assert fmi3.name.startswith(f"{name}-fmi3-") and fmi3 != fmus[name][0]  # beside, not over, the FMI 2 one
    step = float(md.defaultExperiment.stepSize)
    result = fmpy.simulate_fmu(str(fmi3), stop_time=3 * step, step_size=step, output_interval=step)
    assert len(result) == 4 and np.array_equal(result["time"], np.arange(4) * step)


@pytest.mark.parametrize("name", _twins(TWINS))
def test_it_equals_its_fmi2_twin_bit_for_bit(fmus, name, tmp_path):
    pair = _Pair(*fmus[name], tmp_path)
    try:
        declared = {v.name for v in pair.md2.modelVariables}
        assert sorted(e for var in pair.variables for e in _elements(var)) == sorted(declared)  # the same variables
        for var in pair.variables:  # start values and parameters as instantiated
            three, two = pair.get(var)
            assert _bits(three) == _bits(two), var.name
        pair.initialize()
        compared = 0
        for k in range(1, STEPS + 1):
            for var_name, (three, two) in pair.outputs().items():
                assert _bits(three) == _bits(two), (var_name, k)
                compared += len(three)
            pair.set_inputs(k)
            pair.fmu2.doStep((k - 1) * pair.step, pair.step)
            pair.fmu3.doStep((k - 1) * pair.step, pair.step)
        assert compared > 0
    finally:
        pair.close()


@pytest.mark.parametrize("name", _twins(TWINS))
def test_its_fmu_state_round_trip_replays_a_step(fmus, name, tmp_path):
    pair = _Pair(*fmus[name], tmp_path)
    try:
        assert pair.md3.coSimulation.canGetAndSetFMUstate and pair.md3.coSimulation.canSerializeFMUstate
        pair.initialize()
        fmu = pair.fmu3
        for k in range(1, 4):
            pair.set_inputs(k)
            fmu.doStep((k - 1) * pair.step, pair.step)
        state = fmu.getFMUState()
        serialized = fmu.serializeFMUState(state)
        pair.set_inputs(4)
        fmu.doStep(3 * pair.step, pair.step)
        after = {n: _bits(v[0]) for n, v in pair.outputs().items()}
        for restore in (lambda: fmu.setFMUState(state), lambda: fmu.setFMUState(fmu.deserializeFMUState(serialized))):
            pair.set_inputs(7)
            fmu.doStep(3 * pair.step, pair.step)  # a different step, then back to the saved state
            restore()
            pair.set_inputs(4)
            fmu.doStep(3 * pair.step, pair.step)
            assert {n: _bits(v[0]) for n, v in pair.outputs().items()} == after
        fmu.freeFMUState(state)
    finally:
        pair.close()


def test_the_generated_arrays_keep_the_fmi2_attributes():
    """QuadrotorPlantC: p is one Float64 p[3] with a Dimension at p[1]'s value reference, with its unit; a
    String parameter's start is a Start element; the time is declared after the last value reference."""
    folder = build.FMUS_ROOT / "native" / "quadrotor_plant"
    fmi2 = ET.parse(folder / "modelDescription.xml").getroot()
    fmi3 = ET.fromstring(fmi3_model_description(folder / "modelDescription.xml"))
    scalars = {v.get("name"): v for v in fmi2.iter("ScalarVariable")}
    p = fmi3.find("ModelVariables/Float64[@name='p']")
    assert [d.get("start") for d in p.findall("Dimension")] == ["3"]
    assert p.get("valueReference") == scalars["p[1]"].get("valueReference")
    assert p.get("unit") == scalars["p[1]"][0].get("unit") == "m"
    assert p.get("causality") == "output" and "p[2]" not in {v.get("name") for v in fmi3.find("ModelVariables")}
    time = fmi3.find("ModelVariables/Float64[@name='time']")
    assert int(time.get("valueReference")) == 1 + max(int(v.get("valueReference")) for v in scalars.values())
    strings = fmi3.findall("ModelVariables/String")
    assert strings and all(s.find("Start") is not None and s.get("start") is None for s in strings)


def test_a_description_it_cannot_map_is_a_user_error(tmp_path):
    from orchestrator.errors import UserError

    source = (build.FMUS_ROOT / "native" / "signal_source" / "modelDescription.xml").read_text()
    broken = tmp_path / "modelDescription.xml"
    broken.write_text(re.sub(r'name="y"', 'name="y[2]"', source))  # an array element without its first
    with pytest.raises(UserError, match=r"modelDescription.xml: cannot generate the FMI 3.0 model description: y"):
        fmi3_model_description(broken)


def test_the_fmi3_fmu_carries_its_sources_and_build_description(fmus):
    with zipfile.ZipFile(fmus["QuadrotorPlantC"][1]) as z:
        names = set(z.namelist())
        described = z.read("sources/buildDescription.xml").decode()
    assert {"sources/fmi3_quadrotor_plant.c", "sources/quadrotor_plant_twin.h", "sources/qcs_fmi3_twin.h",
            "binaries/x86_64-linux/QuadrotorPlantC.so"} <= names
    assert "sources/fmi2_quadrotor_plant.c" not in names and "fmi3_quadrotor_plant.c" in described


def test_build_fmi3_on_the_command_line(fmus, capsys, tmp_path):
    from orchestrator.cli import main

    assert main(["build", "--fmi", "both", "SignalSourceC", "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out.splitlines()
    assert [line.split()[:3] for line in printed] == [["SignalSourceC", "FMI", "2.0"], ["SignalSourceC", "FMI", "3.0"]]
    assert printed[1].endswith(str(fmus["SignalSourceC"][1]))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["SignalSourceC.fmi3.fmu", "SignalSourceC.fmu"]


def _logged(capsys):
    """fmpy's default loggers print each message as a line "[STATUS] message"."""
    return [line for line in capsys.readouterr().out.splitlines() if line.startswith("[")]


@pytest.mark.parametrize("name", ["PredictorC", "IbvsControllerC"])
def test_a_step_off_the_grid_is_refused_as_in_fmi2(fmus, name, tmp_path, capsys):
    """The wrapped fmi3DoStep of a twin on its first step's grid: a later step of another size is fmi3Error with
    the FMI 2 twin's message, and the time stays at the step's start."""
    from fmpy.fmi1 import FMICallException

    pair = _Pair(*fmus[name], tmp_path)
    try:
        pair.initialize()
        capsys.readouterr()
        for fmu in (pair.fmu2, pair.fmu3):
            fmu.doStep(0.0, pair.step)
            with pytest.raises(FMICallException):
                fmu.doStep(pair.step, 2 * pair.step)
        two, three = _logged(capsys)
        assert two.replace("fmi2", "fmi3") == three and "do_step" in three
        assert pair.fmu3.getFloat64([int(pair.md3.modelVariables[0].valueReference)])[0] == pair.step  # the time
        pair.fmu3.doStep(pair.step, pair.step)  # the grid's step still goes
    finally:
        pair.close()


def test_wind_warns_of_a_run_too_short_from_the_fmi3_stop_time(fmus, tmp_path, capsys):
    """WindC's FMI 2 wrapper takes the stop time from fmi2SetupExperiment, its FMI 3 one from
    fmi3EnterInitializationMode: the same warning of a run too short for the turbulence statistics."""
    pair = _Pair(*fmus["WindC"], tmp_path)
    try:
        pair.fmu2.setString([pair.vr2["model"]], ["dryden"])
        pair.fmu3.setString([pair.vr2["model"]], ["dryden"])
        pair.fmu2.setupExperiment(startTime=0.0, stopTime=0.5)
        pair.fmu2.enterInitializationMode()
        pair.fmu3.enterInitializationMode(startTime=0.0, stopTime=0.5)
        capsys.readouterr()
        pair.fmu2.exitInitializationMode()
        two = _logged(capsys)
        pair.fmu3.exitInitializationMode()
        three = _logged(capsys)
        pair.initialized = True
        assert two == three and any("WARNING" in line for line in three), (two, three)
    finally:
        pair.close()


def _tunables(name):
    """(FMI 3 variable name, FMI 3 type, a changed value, allowed strings or None) of each tunable parameter,
    from the FMI 2 model description (its ParameterChecks name a String's allowed values)."""
    fmi2 = ET.parse(build.FMUS_ROOT.joinpath(*build.builtin_components()[name].relative_to(build.FMUS_ROOT).parts,
                                             "modelDescription.xml")).getroot()
    allowed = {s.get("variable"): s.get("allowed").split() for s in fmi2.iter("String") if s.get("allowed")}
    found = {}
    for sv in fmi2.iter("ScalarVariable"):
        if sv.get("variability") == "tunable":
            found.setdefault(sv.get("name").split("[")[0], (sv[0].tag, sv[0].get("start")))
    return [(var, tag, allowed.get(var)) for var, (tag, _) in found.items()]


TUNABLE_TWINS = [name for name in TWINS if _tunables(name)]


def _same_outcome(capsys, set2, set3):
    """Both sets accepted, or both refused with the same message (fmi2 -> fmi3 in the function's name)."""
    from fmpy.fmi1 import FMICallException

    capsys.readouterr()
    outcomes = []
    for set_values in (set2, set3):
        try:
            set_values()
            outcomes.append(None)
        except FMICallException:
            outcomes.append(_logged(capsys)[-1])
    assert outcomes[0] is None or outcomes[0].replace("fmi2", "fmi3") == outcomes[1], outcomes
    assert (outcomes[0] is None) == (outcomes[1] is None), outcomes
    return outcomes[1]


@pytest.mark.parametrize("name", _twins(TUNABLE_TWINS))
def test_a_tunable_parameter_retunes_in_step_mode_as_in_fmi2(fmus, name, tmp_path, capsys):
    """Each tunable parameter changed in Step Mode on both twins (a String first to a value not allowed, then to
    each other allowed one; a Boolean toggled; a Float64 moved): both accept or both refuse with the same
    message, keeping the previous value; the outputs of the next steps stay equal bit for bit."""
    pair = _Pair(*fmus[name], tmp_path)
    try:
        pair.initialize()
        by_name = {v.name: v for v in pair.variables}
        for k in range(1, 3):
            pair.set_inputs(k)
            pair.fmu2.doStep((k - 1) * pair.step, pair.step)
            pair.fmu3.doStep((k - 1) * pair.step, pair.step)
        accepted = 0
        for var_name, tag, allowed in _tunables(name):
            var = by_name[var_name]
            vrs2 = [pair.vr2[e] for e in _elements(var)]
            three = pair.get(var)[0]
            if tag == "Boolean":
                tries = [[not v for v in three]]
                set2, set3 = pair.fmu2.setBoolean, pair.fmu3.setBoolean
            elif tag == "String":
                tries = [["no such value"]] + [[a] for a in allowed if a != _bits(three)[0]]
                set2, set3 = pair.fmu2.setString, pair.fmu3.setString
            else:
                tries = [[v + 0.5 for v in three]]
                set2, set3 = pair.fmu2.setReal, pair.fmu3.setFloat64
            for new in tries:
                before = _bits(pair.get(var)[0])
                refusal = _same_outcome(capsys, lambda: set2(vrs2, new), lambda: set3([var.valueReference], new))
                three, two = pair.get(var)
                assert _bits(three) == _bits(two) == (before if refusal else _bits(new))
                if refusal:
                    assert "in Step Mode; the previous value is kept" in refusal
                accepted += refusal is None
        assert accepted > 0  # a retune went through (else the steps below compare nothing retuned)
        for k in range(3, 8):
            pair.set_inputs(k)
            pair.fmu2.doStep((k - 1) * pair.step, pair.step)
            pair.fmu3.doStep((k - 1) * pair.step, pair.step)
            for var_name, (three, two) in pair.outputs().items():
                assert _bits(three) == _bits(two), (var_name, k)
    finally:
        pair.close()


@pytest.mark.parametrize("name", ["QuadrotorPlantC", "WindC"])
def test_the_fmi3_sources_compile_on_their_own(fmus, name, tmp_path):
    """What sources/buildDescription.xml lists compiles against the standard's FMI 3 headers and the sources/
    folder only, warning-free, as another platform's build would (WindC: a twin with wrapped functions)."""
    import subprocess
    from pathlib import Path

    import fmpy

    with zipfile.ZipFile(fmus[name][1]) as z:
        z.extractall(tmp_path)
    sources = tmp_path / "sources"
    listed = [f.get("name") for f in ET.parse(sources / "buildDescription.xml").iter("SourceFile")]
    assert sorted(listed) == sorted(p.name for p in sources.glob("*.c")) and any(n.startswith("fmi3_") for n in listed)
    proc = subprocess.run(["gcc", "-shared", "-fPIC", "-std=gnu11", "-Wall", "-Wextra", "-Werror", "-I",
                           str(Path(fmpy.__file__).parent / "c-code"), "-I", str(sources),
                           *[str(sources / n) for n in listed], "-o", str(tmp_path / "again.so"), "-lm"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


def test_the_fmi3_build_follows_the_fmi2_description(tmp_path):
    """The FMI 3 FMU's cache key covers the FMI 2 model description it is generated from (and the generator):
    an edit there rebuilds it, so the two versions cannot drift; an edit of the FMI 2 wrapper does not."""
    import shutil

    folder = tmp_path / "signal_source"
    shutil.copytree(build.FMUS_ROOT / "native" / "signal_source", folder)
    before = build.native_source_hash(folder, 3)
    assert before != build.native_source_hash(folder, 2)
    wrapper = folder / "fmi2_signal_source.c"
    wrapper.write_text(wrapper.read_text() + "\n/* edited */\n")
    assert build.native_source_hash(folder, 3) == before
    description = folder / "modelDescription.xml"
    description.write_text(description.read_text().replace('description="', 'description="edited: ', 1))
    assert build.native_source_hash(folder, 3) != before
