"""The Python components as FMI 3.0 FMUs (issue 22): the pythonfmu FMU repacked with the generated FMI 3.0 model
description and our FMI 3 binary (fmus/native/pythonfmu_export/qcs_fmi3_python.c), which drives the same
pythonfmu slave object as the FMI 2.0 binary. So every value must equal the FMI 2.0 FMU's bit for bit: element by
element on scripted inputs (fmpy's FMI 2 and FMI 3 APIs, the arrays of FMI 3 against the indexed scalars of
FMI 2), through the FMU state, in fmpy's own simulate_fmu, in the bare FMI 3 C host tests/c_host/fmi3_host.c
with an empty environment, and in the shipped scenarios with fmi_version: 3. Quick: two representative FMUs (one
in the C host) and the 1 s hover; every FMU in the slow pass; every shipped scenario in the exhaustive sweep."""
from __future__ import annotations

import math
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

import orchestrator
from orchestrator.errors import UserError
from orchestrator.fmi import build
from tests.fmi3_c_host import assert_host_equals_fmi2_and_fmpy
from tests.fmi3_c_host import extracted_fmus, fmi3_host  # noqa: F401 (fixtures)

ROOT = Path(__file__).resolve().parents[1]
PYTHON = [name for name, source in build.builtin_components().items() if build.implementation_of(source) == "python"]
QUICK = ("GainSum", "QuadrotorPlant")
STEPS, H = 12, 0.01


def each_python_component():
    return [pytest.param(n, marks=() if n in QUICK else pytest.mark.slow) for n in PYTHON]


_built: dict[str, tuple[Path, Path]] = {}


def fmus(name: str) -> tuple[Path, Path]:
    """(FMI 2.0, FMI 3.0) FMU of a Python component, built once per session."""
    if name not in _built:
        _built[name] = (build.build_fmu(build.builtin_components()[name]).path, build.build_fmi3_fmu(name).path)
    return _built[name]


class Pair:
    """The FMI 2.0 and the FMI 3.0 FMU of one component, instantiated side by side with fmpy."""

    def __init__(self, name: str, tmp: Path):
        fmu2, fmu3 = fmus(name)
        self.md2, self.md3 = read_model_description(str(fmu2)), read_model_description(str(fmu3))
        self.log: list[str] = []
        self.s2 = FMU2Slave(guid=self.md2.guid, unzipDirectory=fmpy.extract(str(fmu2), str(tmp / "fmi2")),
                            modelIdentifier=self.md2.coSimulation.modelIdentifier, instanceName="a")
        self.s3 = FMU3Slave(guid=self.md3.guid, unzipDirectory=fmpy.extract(str(fmu3), str(tmp / "fmi3")),
                            modelIdentifier=self.md3.coSimulation.modelIdentifier, instanceName="b")
        self.s2.instantiate()
        self.s3.instantiate(logMessage=lambda env, status, category, message: self.log.append(message.decode()))
        self.s2.setupExperiment(startTime=0.0)
        self.s2.enterInitializationMode()
        self.s3.enterInitializationMode(startTime=0.0)
        self.s2.exitInitializationMode()
        self.s3.exitInitializationMode()

    def fmi3_variables(self, fmi3_type: str, causality: str | None = None):
        return [v for v in self.md3.modelVariables if v.type == fmi3_type and v.causality != "independent"
                and (causality is None or v.causality == causality)]

    @staticmethod
    def elements(var) -> int:
        return math.prod(int(d.start) for d in var.dimensions) if var.dimensions else 1

    def fmi2_refs(self, var) -> list[int]:
        """The FMI 2 value references of an FMI 3 variable's elements (consecutive from its own)."""
        return list(range(var.valueReference, var.valueReference + self.elements(var)))

    def all_values(self):
        """Every variable of each type, as the FMI 3 FMU returns them and as the FMI 2 FMU does element-wise."""
        out = []
        for fmi3_type, get3, get2 in (("Float64", self.s3.getFloat64, self.s2.getReal),
                                      ("Int32", self.s3.getInt32, self.s2.getInteger),
                                      ("Boolean", self.s3.getBoolean, self.s2.getBoolean),
                                      ("String", self.s3.getString, self.s2.getString)):
            variables = self.fmi3_variables(fmi3_type)
            if not variables:
                continue
            refs2 = [r for v in variables for r in self.fmi2_refs(v)]
            values3 = get3([v.valueReference for v in variables], len(refs2))
            out.append((fmi3_type, list(values3), list(get2(refs2))))
        return out

    def close(self):
        for slave in (self.s2, self.s3):
            slave.terminate()
            slave.freeInstance()


def scripted_inputs(pair: Pair, k: int):
    """Step k's Float64 inputs, the same for both FMUs: each element near its start value, within its bounds."""
    for var in pair.fmi3_variables("Float64", "input"):
        starts = [float(s) for s in var.start.split()] if isinstance(var.start, str) and var.start else \
            [float(var.start or 0.0)] * pair.elements(var)
        values = [s + 0.05 * math.sin(0.7 * k + 1.3 * i) for i, s in enumerate(starts)]
        lo = float(var.min) if var.min is not None else -math.inf
        hi = float(var.max) if var.max is not None else math.inf
        yield var, [min(max(x, lo), hi) for x in values]


def assert_equal_bits(pair: Pair, when: str):
    for fmi3_type, values3, values2 in pair.all_values():
        if fmi3_type == "Float64":
            assert np.array(values3).tobytes() == np.array(values2, dtype=float).tobytes(), (when, fmi3_type)
        else:
            def plain(v):  # fmpy gives FMI 2 strings as bytes, FMI 3 ones as str
                return v.decode() if isinstance(v, bytes) else bool(v) if fmi3_type == "Boolean" else v
            assert [plain(v) for v in values3] == [plain(v) for v in values2], (when, fmi3_type)


def step_both(pair: Pair, first: int, last: int):
    for k in range(first, last):
        for var, values in scripted_inputs(pair, k):
            pair.s3.setFloat64([var.valueReference], values)
            pair.s2.setReal(pair.fmi2_refs(var), values)
        pair.s2.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        event, terminate, early, last_time = pair.s3.doStep(currentCommunicationPoint=k * H,
                                                            communicationStepSize=H)
        assert (event, terminate, early, last_time) == (False, False, False, k * H + H)
        assert_equal_bits(pair, f"after step {k}")


@pytest.mark.parametrize("name", each_python_component())
def test_the_fmi3_fmu_validates_and_equals_the_fmi2_fmu_element_by_element(name, tmp_path):
    assert build.validate(fmus(name)[1]) == []
    pair = Pair(name, tmp_path)
    try:
        assert_equal_bits(pair, "after initialization")
        step_both(pair, 0, STEPS)
        time_vr = next(v.valueReference for v in pair.md3.modelVariables if v.causality == "independent")
        assert list(pair.s3.getFloat64([time_vr])) == [(STEPS - 1) * H + H]
    finally:
        pair.close()


@pytest.mark.parametrize("name", each_python_component())
def test_fmpy_simulate_fmu_runs_it_as_the_fmi2_fmu(name):
    fmu2, fmu3 = fmus(name)
    a = fmpy.simulate_fmu(str(fmu3), stop_time=0.05, output_interval=0.01)
    b = fmpy.simulate_fmu(str(fmu2), stop_time=0.05, output_interval=0.01)
    assert len(a) == len(b) == 6
    flat = np.column_stack([np.asarray(a[n], dtype=float).reshape(len(a), -1) for n in a.dtype.names])
    assert flat.tobytes() == np.column_stack([np.asarray(b[n], dtype=float) for n in b.dtype.names]).tobytes()


def test_the_fmu_state_round_trips_and_serializes_as_the_fmi2_state(tmp_path):
    pair = Pair("QuadrotorPlant", tmp_path)
    try:
        step_both(pair, 0, 4)
        state3, state2 = pair.s3.getFMUState(), pair.s2.getFMUstate()
        serialized = pair.s3.serializeFMUState(state3)
        assert serialized == pair.s2.serializeFMUstate(state2)  # one slave object: one state
        step_both(pair, 4, 8)
        after = pair.all_values()
        pair.s3.setFMUState(pair.s3.deserializeFMUState(serialized))
        pair.s2.setFMUstate(state2)
        assert_equal_bits(pair, "restored")
        step_both(pair, 4, 8)
        assert pair.all_values() == after
        pair.s3.freeFMUState(state3)
    finally:
        pair.close()


def test_reset_starts_the_slave_over(tmp_path):
    pair = Pair("QuadrotorPlant", tmp_path)
    try:
        fresh = pair.all_values()
        step_both(pair, 0, 3)
        assert pair.all_values() != fresh
        pair.s3.reset()
        pair.s3.enterInitializationMode(startTime=0.0)
        pair.s3.exitInitializationMode()
        pair.s2.reset()
        pair.s2.setupExperiment(startTime=0.0)
        pair.s2.enterInitializationMode()
        pair.s2.exitInitializationMode()
        assert pair.all_values() == fresh
        step_both(pair, 0, 3)
    finally:
        pair.close()


def test_array_access_refuses_a_wrong_type_or_count_with_a_message(tmp_path):
    pair = Pair("GainSum", tmp_path)
    try:
        nu = next(v for v in pair.md3.modelVariables if v.name == "nu")  # an Int32
        u = next(v for v in pair.md3.modelVariables if v.name == "u")  # a Float64 array
        pair.s3.setDebugLogging(True, [])
        with pytest.raises(Exception, match="fmi3GetFloat64"):
            pair.s3.getFloat64([nu.valueReference])
        with pytest.raises(Exception, match="fmi3GetFloat64"):
            pair.s3.getFloat64([u.valueReference], pair.elements(u) - 1)
        assert pair.log[-2:] == [f"fmi3GetFloat64: value reference {nu.valueReference} is Int32, not a Float64 "
                                 f"variable", f"fmi3GetFloat64: {pair.elements(u) - 1} values for variables of "
                                 f"{pair.elements(u)} elements"]
    finally:
        pair.close()


def test_event_mode_and_early_return_are_refused_at_instantiation(tmp_path):
    fmu3 = fmus("GainSum")[1]
    md = read_model_description(str(fmu3))
    log: list[str] = []
    slave = FMU3Slave(guid=md.guid, unzipDirectory=fmpy.extract(str(fmu3), str(tmp_path)),
                      modelIdentifier="GainSum", instanceName="e")
    for flags in ({"eventModeUsed": True}, {"earlyReturnAllowed": True}):
        with pytest.raises(Exception, match="Failed to instantiate"):
            slave.instantiate(logMessage=lambda env, status, category, message: log.append(message.decode()),
                              **flags)
    assert log[0].startswith("eventModeUsed = true: this FMU has no Event Mode")
    assert log[1].startswith("earlyReturnAllowed = true: this FMU never returns early")


@pytest.mark.parametrize("name", [pytest.param(n, marks=() if n == "QuadrotorPlant" else pytest.mark.slow)
                                  for n in PYTHON])
def test_the_bare_c_host_runs_it_with_an_empty_environment_as_the_fmi2_fmu_in_fmpy(fmi3_host, extracted_fmus, name):
    """tests/c_host/fmi3_host.c with env = {} (no PATH, no PYTHONHOME, no HOME): the FMU finds its Python through
    resources/qcs_python.txt, so nothing need be set; its parameters and start values set, its Float64 inputs
    scripted, two rounds in one process (dlclose between them; the interpreter stays, never finalised, and the
    second round starts its slave afresh); every output equal bit for bit to the FMI 2 FMU's in fmpy and to
    fmpy's FMI 3 loop. MavlinkBridge runs too: its connection is empty, so it has no peer (sensor outputs
    only)."""
    assert_host_equals_fmi2_and_fmpy(fmi3_host, extracted_fmus, name)


def assert_fmi3_run_equals_fmi2(scenario: Path, *settings: str):
    fmi2 = orchestrator.run(scenario, set=list(settings))
    fmi3 = orchestrator.run(scenario, set=[*settings, "fmi_version=3"])
    assert fmi2.outcome.status == fmi3.outcome.status, fmi3.outcome.reason
    versions = {orchestrator.load(scenario).raw["components"][n].get("fmu", "?"): Path(c["fmu"]).name
                for n, c in fmi3.summary["components"].items()}
    assert all("-fmi3-" in fmu for fmu in versions.values()), versions
    assert {c["fmi_version"] for c in fmi3.summary["components"].values()} == {"3.0"}  # summary.json says so
    assert {c["fmi_version"] for c in fmi2.summary["components"].values()} == {"2.0"}
    assert fmi2.labels == fmi3.labels
    a, b = np.asarray(fmi2.rows, dtype=float), np.asarray(fmi3.rows, dtype=float)
    assert a.shape == b.shape and a.shape[0] > 50 and a.tobytes() == b.tobytes()


def test_the_hover_with_fmi_version_3_equals_the_fmi2_hover():
    assert_fmi3_run_equals_fmi2(ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml", "stop_time=1.0")


@pytest.mark.slow
@pytest.mark.parametrize("scenario, settings", [
    ("chapter3/section_3_4_hover.yaml", ("stop_time=2.0", "implementation=native")),
    ("chapter4/section_4_5_1_known_delay_predictor.yaml", ("stop_time=3.0",)),
    ("chapter4/section_4_5_2_visual_servoing.yaml", ("stop_time=2.0",)),
    ("chapter3/section_3_5_2_triangle_disturbed.yaml", ("stop_time=3.0",)),
])
def test_more_shipped_scenarios_with_fmi_version_3_equal_their_fmi2_runs(scenario, settings):
    assert_fmi3_run_equals_fmi2(ROOT / "scenarios" / scenario, *settings)


SHIPPED = sorted(p.relative_to(ROOT / "scenarios").as_posix() for p in (ROOT / "scenarios").glob("chapter*/*.yaml"))


@pytest.mark.slow
@pytest.mark.exhaustive
@pytest.mark.parametrize("scenario", SHIPPED)
def test_every_shipped_thesis_scenario_with_fmi_version_3_equals_its_fmi2_run(scenario):
    assert_fmi3_run_equals_fmi2(ROOT / "scenarios" / scenario)


def test_fmi_version_on_an_fmu_file_is_one_paragraph_naming_the_key(tmp_path):
    fmu2 = fmus("GainSum")[0]
    path = tmp_path / "s.yaml"
    path.write_text(f"stop_time: 0.1\nbase_step: 0.01\ncomponents:\n  g:\n    fmu: {fmu2}\n    fmi_version: 3\n")
    with pytest.raises(UserError) as err:
        orchestrator.run(path)
    text = str(err.value)
    assert "components.g.fmi_version" in text and "is an FMU file" in text and "\n" not in text.strip()
    path.write_text("stop_time: 0.1\nbase_step: 0.01\ncomponents:\n  g:\n    fmu: GainSum\n    fmi_version: 4\n")
    with pytest.raises(UserError, match=r"components\.g\.fmi_version"):
        orchestrator.run(path)


def test_fmi_version_on_a_remote_component_is_refused(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("stop_time: 0.1\nbase_step: 0.01\ncomponents:\n  g:\n    remote: tcp://127.0.0.1:5999\n"
                    "    fmi_version: 3\n")
    with pytest.raises(UserError, match=r"fmi_version applies to a built-in fmu:, and this component is remote"):
        orchestrator.load(path)


def test_orchestrator_build_fmi_3_builds_a_python_component(capsys, tmp_path):
    from orchestrator.cli import main

    fmus("GainSum")
    assert main(["build", "--fmi", "3", "GainSum", "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out.split()
    assert printed[:4] == ["GainSum", "FMI", "3.0", "cached"] and printed[4] == str(fmus("GainSum")[1])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["GainSum.fmi3.fmu"]
    assert set(PYTHON) <= set(build.fmi3_components())
    with zipfile.ZipFile(tmp_path / "GainSum.fmi3.fmu") as z:
        names = set(z.namelist())
    assert {"binaries/x86_64-linux/GainSum.so", "resources/qcs_python.txt", "resources/slavemodule.txt",
            f"resources/{build.FMI3_VARIABLES_FILE}"} <= names
    assert not any(n.startswith("binaries/linux64/") or n.startswith("binaries/win64/") for n in names)
