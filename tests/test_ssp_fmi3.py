"""SSP with FMI 3.0 components (issue 22, "Exchange"): SSP 2.0 export of a system with FMI 3.0 components and
``orchestrator run X.ssp`` of it, and of a hand-written SSP 2.0 archive of FMI 3 FMUs.

The export of the mixed hover (plant and outer loop FMI 3.0, the rest FMI 2.0) names the FMI 3 variables with
their FMI 3 types and dimensions, connects array elements by indices, and runs here bit for bit as the scenario
does; the hand-written archive (tests/ssp_sources/fmi3_oscillators) runs as the same system written as a
scenario. Bad SSP 2.0 input is one paragraph, exit 2."""
from __future__ import annotations

import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest
import yaml
from lxml import etree

import orchestrator
from orchestrator.cli import main as cli
from orchestrator.exchange.ssp_export import schema_problems
from orchestrator.fmi import build
from tests.conftest import ROOT
from tests.fmi3_test_libraries import OSCILLATOR, compiled
from tests.test_fmi3_import import SOURCES as OSCILLATOR_SOURCES, _zip_fmu

SSP_SOURCES = ROOT / "tests" / "ssp_sources"
HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
SSC = "{http://ssp-standard.org/SSP1/SystemStructureCommon}"
SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"
SSV = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"


@pytest.fixture(scope="module")
def mixed(tmp_path_factory):
    """The Section 3.4 hover (0.5 s) with the plant and the outer loop as FMI 3.0 twins, its run, its export."""
    tmp = tmp_path_factory.mktemp("ssp_fmi3")
    raw = yaml.safe_load(yaml.safe_dump(orchestrator.load(HOVER).raw))
    raw.update(implementation="native", stop_time=0.5)
    for name, twin in (("plant", "QuadrotorPlantC"), ("outer", "OuterLoopC")):
        raw["components"][name]["fmu"] = str(build.build_fmi3_fmu(twin).path)
    scenario = tmp / "mixed_hover.yaml"
    scenario.write_text(yaml.safe_dump(raw))
    out = tmp / "mixed_hover.ssp"
    assert cli(["export", str(scenario), str(out), "--format", "ssp"]) == 0
    return {"scenario": scenario, "ssp": out, "run": orchestrator.run(scenario), "tmp": tmp}


def _member(ssp: Path, name: str):
    with zipfile.ZipFile(ssp) as z:
        return etree.fromstring(z.read(name))


def test_the_mixed_hover_exports_as_ssp_2_with_fmi3_types_arrays_and_indices(mixed):
    ssd = _member(mixed["ssp"], "SystemStructure.ssd")
    assert ssd.get("version") == "2.0" and schema_problems(etree.tostring(ssd)) == []
    plant = ssd.find(f".//{SSD}Component[@name='plant']")
    p = plant.find(f"{SSD}Connectors/{SSD}Connector[@name='p']")
    assert p.get("kind") == "output" and p.find(f"{SSC}Float64") is not None
    assert [d.get("size") for d in p.findall(f"{SSC}Dimension")] == ["3"]
    assert plant.find(f"{SSD}Connectors/{SSD}Connector[@name='p[1]']") is None  # no FMI 3 variable is named so
    # an FMI 2.0 component keeps its ScalarVariables, the FMI 3 outer loop reads p by element
    inner = ssd.find(f".//{SSD}Component[@name='inner']")
    assert inner.find(f"{SSD}Connectors/{SSD}Connector[@name='eta[1]']/{SSC}Real") is not None
    to_outer = [c.attrib for c in ssd.iter(f"{SSD}Connection")
                if c.get("startElement") == "plant" and c.get("startConnector") == "p"]
    assert sorted((c["startIndices"], c["endElement"], c["endConnector"], c["endIndices"]) for c in to_outer) == \
        [("1", "outer", "p", "1"), ("2", "outer", "p", "2"), ("3", "outer", "p", "3")]
    ssv = _member(mixed["ssp"], "resources/plant.ssv")
    assert ssv.get("version") == "2.0"
    j = ssv.find(f".//{SSV}Parameter[@name='J']")
    assert j.find(f"{SSV}Float64").get("value") == "0.03 0.03 0.05"
    assert [d.get("size") for d in j.findall(f"{SSC}Dimension")] == ["3"]
    assert _member(mixed["ssp"], "resources/ref.ssv").get("version") == "1.0"  # an FMI 2.0 component's


def test_the_exported_mixed_hover_runs_bit_for_bit_as_the_scenario(mixed):
    again = orchestrator.run(mixed["ssp"])
    original = mixed["run"]
    assert original.outcome.status == again.outcome.status == "completed", again.outcome.reason
    assert again.labels == original.labels
    a, b = np.asarray(original.rows, dtype=float), np.asarray(again.rows, dtype=float)
    assert a.shape == b.shape and a.shape[0] > 40 and a.tobytes() == b.tobytes()
    versions = {name: orchestrator.fmi.fmu.load_model(Path(c["fmu"])).fmi_version
                for name, c in again.summary["components"].items()}
    assert versions == {"ref": "2.0", "inner": "2.0", "outer": "3.0", "plant": "3.0"}


def test_an_osp_export_of_fmi3_components_is_refused(mixed, capsys):
    assert cli(["export", str(mixed["scenario"]), str(mixed["tmp"] / "osp"), "--format", "osp"]) == 2
    err = capsys.readouterr().err
    assert "outer, plant: " in err and "FMI 3.0 components cannot be exported as an OSP" in err
    assert "Traceback" not in err and not (mixed["tmp"] / "osp").exists()


# ---------------------------------------------------------------------- an SSP 2.0 archive written by hand
@pytest.fixture(scope="module")
def fmi3_fmus(tmp_path_factory) -> dict[str, Path]:
    tmp = tmp_path_factory.mktemp("ssp_fmi3_fmus")
    library = compiled(OSCILLATOR)  # oscillator.c with the FMI 3 functions it leaves out
    return {"Oscillator3": _zip_fmu(tmp / "Oscillator3.fmu", (OSCILLATOR_SOURCES / "modelDescription.xml")
                                    .read_bytes(), library, "Oscillator3"),
            "GainSumC": build.build_fmi3_fmu("GainSumC").path}


def _pack(tmp_path: Path, fmus: dict[str, Path], old: str = "", new: str = "") -> Path:
    source = tmp_path / "fmi3_oscillators"
    shutil.copytree(SSP_SOURCES / "fmi3_oscillators", source)
    if old:
        ssd = source / "SystemStructure.ssd"
        assert old in ssd.read_text()
        ssd.write_text(ssd.read_text().replace(old, new))
    out = tmp_path / "fmi3_oscillators.ssp"
    with zipfile.ZipFile(out, "w") as z:
        for f in sorted(source.rglob("*")):
            z.write(f, f.relative_to(source).as_posix())
        for name, fmu in fmus.items():
            z.write(fmu, f"resources/{name}.fmu")
    return out


def _oscillators(fmus: dict[str, Path]) -> dict:
    """The hand-written archive's system as a scenario."""
    K = np.zeros((8, 8))
    K[0, 0], K[0, 1], K[1, 1] = -1.5, 0.25, 0.5
    osc = str(fmus["Oscillator3"])
    return {
        "stop_time": 1.0, "base_step": 0.01,
        "components": {
            "osc1": {"fmu": osc, "parameters": {"omega": 3.0, "zeta": 0.2, "x0": [0.5, 0.2], "stop_after": 0}},
            "gain": {"fmu": str(fmus["GainSumC"]),
                     "parameters": {"nu": 2, "ny": 2, "K": K.tolist(), "c": [0.1, -0.2, 0, 0, 0, 0, 0, 0]}},
            "osc2": {"fmu": osc, "step": 0.02, "parameters": {"omega": 5.0}, "start": {"f": 0.125}}},
        "connections": [{"from": "osc1.x[1]", "to": "gain.u[1]"}, {"from": "osc1.x[2]", "to": "gain.u[2]"},
                        {"from": "gain.y[1]", "to": "osc2.u[1]"}, {"from": "gain.y[2]", "to": "osc2.u[2]"},
                        {"from": "osc2.x", "to": "osc1.u"}]}


def test_a_hand_written_ssp_2_of_fmi3_fmus_runs_like_the_same_scenario(tmp_path, fmi3_fmus):
    result = orchestrator.run(_pack(tmp_path, fmi3_fmus))
    expected = orchestrator.run(_oscillators(fmi3_fmus))
    assert result.ok and expected.ok and result.labels == expected.labels
    assert np.asarray(result.rows).tobytes() == np.asarray(expected.rows).tobytes()
    # the parameters arrived where the file put them: the 8x8 K row-major, x0 an array of the .ssv
    assert result["osc1.x[1]"][0] == 0.5 and result["osc1.x[2]"][0] == 0.2
    k = 50
    assert result["gain.y[1]"][k] == pytest.approx(-1.5 * result["osc1.x[1]"][k] + 0.25 * result["osc1.x[2]"][k]
                                                   + 0.1, abs=1e-12)
    assert result["gain.y[2]"][k] == pytest.approx(0.5 * result["osc1.x[2]"][k] - 0.2, abs=1e-12)
    assert np.ptp(result["osc2.x[1]"]) > 0.01  # osc2 is driven


@pytest.mark.parametrize("old, new, expected", [
    ('startConnector="x" startIndices="2"', 'startConnector="x" startIndices="3"',
     "startIndices='3' on osc1.x (an array of shape 2): expected one index per dimension"),
    ('endConnector="u" endIndices="1"/>\n      <ssd:Connection startElement="osc1" startConnector="x" startIndices="2"',
     'endConnector="u" endIndices="1 1"/>\n      <ssd:Connection startElement="osc1" startConnector="x" '
     'startIndices="2"', "endIndices='1 1' on gain.u (an array of shape 8)"),
    ('<ssv:Float64 value="0.1 -0.2 0 0 0 0 0 0"/>', '<ssv:Float64 value="0.1 -0.2"/>',
     "gain.c is an array of shape 8 (8 values, row-major); the parameter gives 2"),
    ('<ssv:Int32 value="2"/>', '<ssv:Int32 value="two"/>', "value='two' is not a list of Int32 values"),
    ('<ssc:Float64/><ssc:Dimension size="2"/></ssd:Connector>', '<ssc:Clock/></ssd:Connector>',
     "does not follow the SSP 1.0 schema in its SSP 1.0 form"),
])
def test_bad_ssp_2_is_exit_2_naming_the_place(tmp_path, capsys, fmi3_fmus, old, new, expected):
    ssp = _pack(tmp_path, fmi3_fmus, old, new)
    assert cli(["run", str(ssp), "--out", str(tmp_path / "results")]) == 2
    err = capsys.readouterr().err
    assert expected in err and "Traceback" not in err and str(ssp) in err
    assert len([line for line in err.strip().splitlines() if not line.startswith("note: ")]) == 1


def test_indices_on_an_fmi2_component_are_refused(tmp_path, capsys):
    from orchestrator.fmi.build import builtin_fmu_path

    text = (SSP_SOURCES / "source_gain_plant" / "SystemStructure.ssd").read_text().replace(
        'startElement="gain" startConnector="y[1]"', 'startElement="gain" startConnector="y" startIndices="1"')
    ssp = tmp_path / "indices.ssp"
    with zipfile.ZipFile(ssp, "w") as z:
        for f in sorted((SSP_SOURCES / "source_gain_plant").rglob("*")):
            if f.is_file() and f.name != "SystemStructure.ssd":
                z.write(f, f.relative_to(SSP_SOURCES / "source_gain_plant").as_posix())
        z.writestr("SystemStructure.ssd", text.replace('version="1.0" name="source-gain-plant"',
                                                       'version="2.0" name="source-gain-plant"'))
        for model in ("SignalSource", "GainSum", "LinearStateSpace"):
            z.write(builtin_fmu_path(model), f"resources/{model}.fmu")
    assert cli(["run", str(ssp), "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert "startIndices='1' on gain.y: indices select an element of an FMI 3.0 array, and gain is an FMI 2.0 " \
           "FMU" in err and "Traceback" not in err


def test_delay_lines_after_an_fmi3_source_round_trip_bit_for_bit(tmp_path):
    """The Section 4.5.1 predictor with the FMI 3.0 plant: its delayed p and v links become DelayLines (FMI 2.0)
    fed element by element from the plant's arrays (startIndices), and the export runs as the scenario does."""
    shipped = ROOT / "scenarios" / "chapter4" / "section_4_5_1_known_delay_predictor.yaml"
    raw = yaml.safe_load(yaml.safe_dump(orchestrator.load(shipped).raw))
    raw.update(implementation="native", stop_time=0.5)
    raw["components"]["plant"]["fmu"] = str(build.build_fmi3_fmu("QuadrotorPlantC").path)
    scenario = tmp_path / "predictor.yaml"
    scenario.write_text(yaml.safe_dump(raw))
    out = tmp_path / "predictor.ssp"
    assert cli(["export", str(scenario), str(out), "--format", "ssp"]) == 0
    ssd = _member(out, "SystemStructure.ssd")
    into_delays = {(c.get("startConnector"), c.get("startIndices")) for c in ssd.iter(f"{SSD}Connection")
                   if c.get("startElement") == "plant" and c.get("endElement").startswith("delay_")}
    assert into_delays == {(v, str(i)) for v in ("p", "v") for i in (1, 2, 3)}
    original, again = orchestrator.run(scenario), orchestrator.run(out)
    assert original.outcome.status == again.outcome.status == "completed", again.outcome.reason
    assert again.labels == original.labels
    assert np.asarray(again.rows).tobytes() == np.asarray(original.rows).tobytes()


def test_the_same_system_exported_has_float32_int32_and_matrix_parameters_and_runs_back(tmp_path, fmi3_fmus):
    scenario = tmp_path / "oscillators.yaml"
    scenario.write_text(yaml.safe_dump({"name": "oscillators", **_oscillators(fmi3_fmus)}))
    out = tmp_path / "oscillators.ssp"
    assert cli(["export", str(scenario), str(out), "--format", "ssp"]) == 0
    gain = _member(out, "resources/gain.ssv")
    k = gain.find(f".//{SSV}Parameter[@name='K']")
    assert [d.get("size") for d in k.findall(f"{SSC}Dimension")] == ["8", "8"]
    values = [float(x) for x in k.find(f"{SSV}Float64").get("value").split()]
    assert len(values) == 64 and (values[0], values[1], values[9]) == (-1.5, 0.25, 0.5) and sum(values) == -0.75
    assert gain.find(f".//{SSV}Parameter[@name='nu']/{SSV}Int32").get("value") == "2"
    assert _member(out, "resources/osc2.ssv").find(f".//{SSV}Parameter[@name='f']/{SSV}Float32").get("value") == \
        "0.125"
    ssd = _member(out, "SystemStructure.ssd")
    assert ssd.find(f".//{SSD}Component[@name='osc2']/{SSD}Connectors/{SSD}Connector[@name='u']/{SSC}Float64") \
        is not None
    original, again = orchestrator.run(scenario), orchestrator.run(out)
    assert original.ok and again.ok and again.labels == original.labels
    assert np.asarray(again.rows).tobytes() == np.asarray(original.rows).tobytes()


# ---------------------------------------------------------------------- Enumeration connectors
def _with_enumeration_output(tmp: Path) -> Path:
    """Oscillator3 declaring one more output, an Enumeration of a declared type: the model description is all an
    export reads (the variable is never set or got)."""
    xml = (OSCILLATOR_SOURCES / "modelDescription.xml").read_text()
    xml = xml.replace("  <LogCategories>", '  <TypeDefinitions>\n    <EnumerationType name="Mode"><Item name="off" '
                      'value="1"/><Item name="on" value="2"/></EnumerationType>\n  </TypeDefinitions>\n'
                      "  <LogCategories>")
    xml = xml.replace('    <Int32 name="stop_after"', '    <Enumeration name="mode" declaredType="Mode" '
                      'valueReference="10" causality="output" variability="discrete" initial="exact" start="1"/>\n'
                      '    <Int32 name="stop_after"')
    xml = xml.replace('<Output valueReference="7" dependencies="" />',
                      '<Output valueReference="7" dependencies="" />\n    <Output valueReference="10" dependencies=""/>')
    assert 'name="mode"' in xml and 'valueReference="10" dependencies' in xml
    return _zip_fmu(tmp / "Modes3.fmu", xml.encode(), compiled(OSCILLATOR), "Oscillator3")


def test_an_enumeration_connector_is_refused_as_one_paragraph_and_an_unused_one_exports(tmp_path, capsys):
    """SSP's Enumeration connector must name an enumeration declared in the .ssd, which the export does not write:
    before, the export wrote one without its name and stopped on the failed schema check with a traceback."""
    fmu = _with_enumeration_output(tmp_path)
    scenario = tmp_path / "modes.yaml"
    scenario.write_text(f"stop_time: 0.1\nbase_step: 0.01\ncomponents:\n  osc: {{fmu: {fmu}}}\n")
    assert cli(["export", str(scenario), str(tmp_path / "all.ssp"), "--format", "ssp"]) == 2
    err = capsys.readouterr().err
    assert "osc.mode: Enumeration variables cannot be connectors of an SSP export" in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1 and not (tmp_path / "all.ssp").exists()
    scenario.write_text(scenario.read_text() + "record:\n  variables: [osc.x]\n")  # mode neither recorded nor connected
    assert cli(["export", str(scenario), str(tmp_path / "some.ssp"), "--format", "ssp"]) == 0
    with zipfile.ZipFile(tmp_path / "some.ssp") as z:
        ssd = z.read("SystemStructure.ssd")
    assert schema_problems(ssd) == [] and b'name="mode"' not in ssd
