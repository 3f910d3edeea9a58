"""Systems out and in (issue 12 §3): `orchestrator export` to SSP 1.0 and OSP, run by libcosim; SSP archives run by
`orchestrator run X.ssp`, our own exports round-tripped, hand-written ones from tests/ssp_sources/.

libcosim steps Jacobi and initializes by iterating the connections in Initialization Mode until the initial
values have propagated (N passes for N simulators). This master initializes in data-flow order (also under
Jacobi), which reaches the same initial values in one pass: `orchestrator run --set algorithm=jacobi` is the
reference.
"""
from __future__ import annotations

import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from lxml import etree

import orchestrator
from orchestrator.fmi.build import builtin_fmu_path
from orchestrator.cli import main as cli
from tests.conftest import ROOT

SCHEMA = Path(fmpy.__file__).parent / "ssp" / "schema"
SSP_SOURCES = ROOT / "tests" / "ssp_sources"
HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
PREDICTOR = ROOT / "scenarios" / "chapter4" / "section_4_5_1_known_delay_predictor.yaml"
SCALAR = ROOT / "scenarios" / "validation" / "scalar_delay_stable.yaml"
POSITIONS = [f"plant.p[{i}]" for i in (1, 2, 3)]
#: 2 s of the 20 s runs: the 0.2 s delay of the predictor scenario is crossed ten times over, and the file stays fast
SHORT = ["stop_time=2"]

CASES = {
    "hover": (HOVER, SHORT),
    "hover_no_rotor_torques": (HOVER, SHORT + ["plant.rotor_inertia_torques=false"]),
    "predictor_0.2s": (PREDICTOR, SHORT),
}


def _export(tmp_path: Path, scenario: Path, overrides: list[str], fmt: str) -> Path:
    out = tmp_path / (f"{scenario.stem}.ssp" if fmt == "ssp" else f"{scenario.stem}_osp")
    args = ["export", str(scenario), str(out), "--format", fmt] + [a for o in overrides for a in ("--set", o)]
    assert cli(args) == 0
    return out


def _master_jacobi(scenario: Path, overrides: list[str]) -> tuple[list[str], np.ndarray]:
    """What `orchestrator run --set algorithm=jacobi` records (in memory)."""
    from orchestrator.engine.simulation import run_scenario

    # the hover falls under Jacobi (its divergence criterion ends it at 0.86 s): compare the whole fall
    result = run_scenario(scenario, overrides=overrides + ["algorithm=jacobi", "divergence=null"], write=False)
    assert result.outcome.status == "completed", result.outcome.reason
    return result.labels, result.rows


def _libcosim_positions(export: Path, fmt: str, steps: int, every: int) -> np.ndarray:
    """plant.p of a libcosim run of an export, at every ``every``-th base step from t = 0 (time-series observer)."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    if fmt == "ssp":
        ex = CosimExecution.from_ssp_file(str(export))
    else:
        ex = CosimExecution.from_osp_config_file(str(export / "OspSystemStructure.xml"))
    observer = CosimObserver.create_time_series(buffer_size=steps + 16)
    ex.add_observer(observer)
    plant = ex.slave_index_from_instance_name("plant")
    refs = {(v.name.decode() if isinstance(v.name, bytes) else v.name): v.reference for v in ex.slave_variables(plant)}
    for label in POSITIONS:
        assert observer.start_time_series(plant, refs[label.split(".", 1)[1]], CosimVariableType.REAL)
    assert ex.step(steps + 1)  # the observer holds a step's samples once the next step has begun
    columns = []
    for label in POSITIONS:
        _, step_numbers, values = observer.time_series_real_samples(plant, refs[label.split(".", 1)[1]], 0,
                                                                    steps + 16)
        assert list(step_numbers[:steps + 1]) == list(range(steps + 1))
        columns.append(np.asarray(values[:steps + 1])[::every])
    return np.column_stack(columns)


# ---------------------------------------------------------------------- libcosim runs our exports
@pytest.mark.slow
@pytest.mark.parametrize("fmt", ["ssp", "osp"])
@pytest.mark.parametrize("case", list(CASES))
def test_libcosim_runs_the_export_like_orchestrator_run_with_algorithm_jacobi(tmp_path, case, fmt):
    """libcosim (Jacobi, with its iterated initialization) against this master's Jacobi run, which initializes in
    data-flow order so that each component starts from its sources' initial outputs, as libcosim's do."""
    scenario, overrides = CASES[case]
    labels, rows = _master_jacobi(scenario, overrides)
    every = 10  # the scenarios record every 10 ms at a 1 ms base step
    positions = _libcosim_positions(_export(tmp_path, scenario, overrides, fmt), fmt, steps=2000, every=every)
    ours = rows[:, [1 + labels.index(p) for p in POSITIONS]]
    assert positions.shape == ours.shape == (201, 3)
    assert np.abs(positions - ours).max() <= 1e-9, np.abs(positions - ours).max(axis=1)
    # and the run moved: the comparison is not of two constant trajectories
    assert np.abs(ours[-1] - ours[0]).max() > 0.05


# ---------------------------------------------------------------------- what the export holds
def test_ssd_and_parameter_sets_validate_and_hold_the_resolved_system(tmp_path):
    out = _export(tmp_path, PREDICTOR, SHORT, "ssp")
    with zipfile.ZipFile(out) as z:
        names = z.namelist()
        ssd = etree.fromstring(z.read("SystemStructure.ssd"))
        ssvs = {n: etree.fromstring(z.read(n)) for n in names if n.endswith(".ssv")}
    for document, schema in [(ssd, "SystemStructureDescription.xsd")] + [
            (s, "SystemStructureParameterValues.xsd") for s in ssvs.values()]:
        xsd = etree.XMLSchema(file=str(SCHEMA / schema))
        assert xsd.validate(document), [e.message for e in xsd.error_log]
    from fmpy.ssp.ssd import read_ssd

    read_ssd(str(out), validate=True)  # fmpy's own reader accepts it too

    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
          "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
          "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
          "qcs": "https://github.com/quadrotor-cosim/ssp-annotations"}
    components = {c.get("name"): c for c in ssd.findall("ssd:System/ssd:Elements/ssd:Component", ns)}
    lines = [n for n in components if n.startswith("delay_")]
    assert len(lines) == 2  # plant.p and plant.v -> pred, 0.2 s each
    for name in lines:
        assert components[name].get("source") in names
        params = {p.get("name"): p[0].get("value") for p in ssvs[f"resources/{name}.ssv"].iter(f"{{{ns['ssv']}}}Parameter")}
        assert params == {"n": "3", "delay": "0.2", "hold_first_sample": "true"}
        note = components[name].find("ssd:Annotations/ssc:Annotation/qcs:ConnectionDelay", ns)
        assert note.get("delay") == "0.2" and note.get("delaySteps") == "200"
    hints = {n: c.find("ssd:Annotations/ssc:Annotation/osp:StepSizeHint", ns).get("value") for n, c in components.items()}
    assert set(hints.values()) == {"0.001"}
    base = ssd.find("ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation/osp:Algorithm/osp:FixedStepAlgorithm", ns)
    assert base.get("baseStepSize") == "0.001"
    assert ssd.find("ssd:DefaultExperiment", ns).get("stopTime") == "2.0"
    scenario = ssd.find("ssd:Annotations/ssc:Annotation/qcs:Scenario", ns)
    assert scenario.get("algorithm") == "gauss-seidel" and scenario.get("hostAlgorithm") == "jacobi"
    # the undelayed connections go straight, the delayed ones through their line: 3 + 3 elements each
    connections = [(c.get("startElement"), c.get("endElement"))
                   for c in ssd.findall("ssd:System/ssd:Connections/ssd:Connection", ns)]
    assert ("plant", "pred") in connections  # psi, psi_dot: undelayed
    assert sum(1 for s, t in connections if s == "plant" and t.startswith("delay_")) == 6
    assert sum(1 for s, t in connections if s.startswith("delay_") and t == "pred") == 6


def test_explicit_initial_values_and_seeds_reach_the_parameter_sets(tmp_path):
    out = _export(tmp_path, SCALAR, ["stop_time=3"], "ssp")
    with zipfile.ZipFile(out) as z:
        line = [n for n in z.namelist() if n.startswith("resources/delay_") and n.endswith(".ssv")]
        text = z.read(line[0]).decode()
    assert '"hold_first_sample"' in text and 'value="false"' in text and '"initial[1]"' in text
    wind = _export(tmp_path, ROOT / "scenarios" / "chapter3" / "section_3_4_hover_disturbed.yaml", SHORT, "osp")
    xml = (wind / "OspSystemStructure.xml").read_text()
    assert 'variable="seed"' in xml  # derived from the scenario's seed: the same noise in another host


def test_osp_export_says_what_the_delay_was(tmp_path):
    out = _export(tmp_path, PREDICTOR, SHORT, "osp")
    xml = (out / "OspSystemStructure.xml").read_text()
    assert "plant.p[1]..p[3] -> pred.p_D[1]..p_D[3] with delay 0.2 s (200 base steps" in xml
    assert "Jacobi" in xml and 'stepSize="0.001"' in xml
    assert sorted(p.suffix for p in out.iterdir()) == [".fmu"] * 5 + [".xml"]


def test_export_prints_the_algorithm_note(tmp_path, capsys):
    _export(tmp_path, PREDICTOR, SHORT, "ssp")
    out = capsys.readouterr().out
    assert "2 DelayLine FMU(s)" in out and "--set algorithm=jacobi" in out and "gauss-seidel" in out


@pytest.mark.parametrize("args, expected", [
    (["--format", "fmu"], "--format 'fmu': expected one of ssp, osp"),
    (["--set", "stop_time=-1"], "stop_time"),
    (["--set", "nosuch.k=1"], "no component 'nosuch'"),
])
def test_export_bad_input_is_exit_2_with_one_paragraph(tmp_path, capsys, args, expected):
    argv = ["export", str(PREDICTOR), str(tmp_path / "x.ssp")] + (args if args[0] == "--format" else
                                                                  ["--format", "ssp"] + args)
    assert cli(argv) == 2
    err = capsys.readouterr().err
    assert expected in err and "Traceback" not in err and err.startswith("orchestrator export: error:")
    assert not (tmp_path / "x.ssp").exists()


def test_export_does_not_replace_without_force(tmp_path, capsys):
    out = _export(tmp_path, SCALAR, [], "ssp")
    before = out.read_bytes()
    assert cli(["export", str(SCALAR), str(out), "--format", "ssp", "--set", "stop_time=2"]) == 2
    assert "already exists; use --force" in capsys.readouterr().err and out.read_bytes() == before
    assert cli(["export", str(SCALAR), str(out), "--format", "ssp", "--set", "stop_time=2", "--force"]) == 0
    other = tmp_path / "other.ssp"
    other.write_text("someone's file")
    assert cli(["export", str(SCALAR), str(other), "--format", "ssp", "--force"]) == 2
    assert "not an SSP archive written by this tool" in capsys.readouterr().err
    assert other.read_text() == "someone's file"
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep me")
    assert cli(["export", str(SCALAR), str(mine), "--format", "osp", "--force"]) == 2
    assert (mine / "notes.txt").read_text() == "keep me"


# ---------------------------------------------------------------------- our exports run here again
@pytest.mark.slow
@pytest.mark.parametrize("scenario, overrides", [
    (PREDICTOR, ["stop_time=1"]),  # DelayLines in place of the 0.2 s Vicon link
    (SCALAR, ["stop_time=3"]),  # explicit initial value, a direct_feedthrough override
])
@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_own_export_round_trips_bitwise(tmp_path, scenario, overrides, algorithm):
    out = _export(tmp_path, scenario, overrides, "ssp")
    original = orchestrator.run(scenario, set=overrides + [f"algorithm={algorithm}"])
    again = orchestrator.run(out, set=[f"algorithm={algorithm}"])
    assert again.ok and again.labels == original.labels  # the recording choices came back with the export
    assert np.array_equal(again.rows, original.rows)
    assert any(name.startswith("delay_") for name in again.summary["execution_order"])


@pytest.mark.slow
@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_round_trip_with_delay_lines_after_their_sources(tmp_path, algorithm):
    """The Section 5.4 disturbed hover: four delayed links out of the sensors. A DelayLine has no feedthrough, but
    its outputs in Initialization Mode depend on its inputs (InitialUnknowns), so it is initialized after its
    source and starts from the source's initial output, as the delayed connection it replaces does."""
    scenario = ROOT / "scenarios" / "chapter5" / "section_5_4_hover_delay_025_disturbed.yaml"
    out = _export(tmp_path, scenario, ["stop_time=0.5"], "ssp")
    original = orchestrator.run(scenario, set=["stop_time=0.5", f"algorithm={algorithm}"])
    again = orchestrator.run(out, set=[f"algorithm={algorithm}"])
    assert np.array_equal(again.rows, original.rows)
    order = again.summary["execution_order"]
    for name in order:
        if name.startswith("delay_"):
            source = next(c["from"].split(".")[0] for c in again.summary["connections"] if c["to"].startswith(name))
            assert order.index(source) < order.index(name)


# ---------------------------------------------------------------------- SSP files made by hand
def _pack(tmp_path: Path, name: str) -> Path:
    """tests/ssp_sources/<name> zipped as an .ssp, with the built-in FMUs it names added under resources/."""
    out = tmp_path / f"{name}.ssp"
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        for f in sorted((SSP_SOURCES / name).rglob("*")):
            if f.is_file():
                z.write(f, f.relative_to(SSP_SOURCES / name).as_posix())
        for model in ("SignalSource", "GainSum", "LinearStateSpace"):
            z.write(builtin_fmu_path(model), f"resources/{model}.fmu")
    return out


def test_hand_written_ssp_runs_like_the_same_scenario(tmp_path):
    result = orchestrator.run(_pack(tmp_path, "source_gain_plant"))
    expected = orchestrator.run({
        "stop_time": 2.0, "base_step": 0.01,
        "components": {
            "src": {"fmu": "SignalSource", "parameters": {"shape": "sine", "amplitude": 2.0, "frequency": 0.5,
                                                          "phase": 0.25}},
            # K from the mapping (1.5 scaled by -2), c[1] from the system's binding, which wins over the 100.0
            "gain": {"fmu": "GainSum", "parameters": {"nu": 1, "ny": 1, "K": [[-3.0]], "c": [0.5]}},
            "plant": {"fmu": "LinearStateSpace", "step": 0.02,
                      "parameters": {"nx": 1, "nu": 1, "ny": 1, "A": [[-1.0]], "B": [[1.0]], "C": [[1.0]],
                                     "x0": [0.2]}}},
        "connections": [{"from": "src.y", "to": "gain.u[1]"}, {"from": "gain.y[1]", "to": "plant.u[1]"}]})
    assert result.ok and result.labels == expected.labels
    assert np.array_equal(result.rows, expected.rows)
    assert result["time"][-1] == 2.0 and result["plant.x[1]"][0] == 0.2
    assert result["gain.y[1]"][50] == pytest.approx(-3.0 * result["src.y"][50] + 0.5, abs=1e-12)


def test_standard_only_ssp_needs_a_base_step(tmp_path, capsys):
    ssp = _pack(tmp_path, "standard_only")
    assert cli(["run", str(ssp), "--out", str(tmp_path / "r1")]) == 2
    err = capsys.readouterr().err
    assert "base_step: required key is missing" in err and "Traceback" not in err
    result = orchestrator.run(ssp, set=["base_step=0.01"])
    assert result.ok and result["src.y"][-1] == 1.0 and result["src.y"][10] == 0.0
    assert result["gain.y[1]"][-1] == 2.0 and result["gain.y[1]"][10] == 0.0


def _edited(tmp_path: Path, old: str, new: str) -> Path:
    source = tmp_path / "edited"
    import shutil

    shutil.copytree(SSP_SOURCES / "source_gain_plant", source)
    ssd = source / "SystemStructure.ssd"
    text = ssd.read_text()
    assert old in text
    ssd.write_text(text.replace(old, new))
    out = tmp_path / "edited.ssp"
    with zipfile.ZipFile(out, "w") as z:
        for f in sorted(source.rglob("*")):
            if f.is_file():
                z.write(f, f.relative_to(source).as_posix())
        for model in ("SignalSource", "GainSum", "LinearStateSpace"):
            z.write(builtin_fmu_path(model), f"resources/{model}.fmu")
    return out


@pytest.mark.parametrize("old, new, expected", [
    ('endConnector="u[1]"/>\n      <ssd:Connection startElement="gain"',
     'endConnector="u[1]"><ssc:LinearTransformation factor="2"/></ssd:Connection>\n      '
     '<ssd:Connection startElement="gain"', "has a LinearTransformation; this master connects values unchanged"),
    ('startConnector="y[1]" endElement="plant"', 'startConnector="y[9]" endElement="plant"', "y[9]"),
    ('<osp:StepSizeHint value="0.02"/>', '<osp:StepSizeHint value="0.015"/>', "not a positive multiple"),
    ('source="resources/plant.ssv"', 'source="resources/missing.ssv"', "resources/missing.ssv is not in the archive"),
    ('name="plant" source', 'name="plant 1" source', "component name 'plant 1'"),
    ('name="u[1]" kind="input"', 'name="u[1]" kind="sideways"', "does not follow the SSP 1.0 schema"),
])
def test_bad_ssp_is_exit_2_naming_the_place(tmp_path, capsys, old, new, expected):
    ssp = _edited(tmp_path, old, new)
    assert cli(["run", str(ssp), "--out", str(tmp_path / "results")]) == 2
    err = capsys.readouterr().err
    assert expected in err and "Traceback" not in err and str(ssp) in err
    # one paragraph, after the notes on the names the parameter sets give that match no variable
    assert len([line for line in err.strip().splitlines() if not line.startswith("note: ")]) == 1


def test_ssp_error_messages_give_the_line_in_the_ssd(tmp_path, capsys):
    ssp = _edited(tmp_path, '<osp:StepSizeHint value="0.02"/>', '<osp:StepSizeHint value="0.015"/>')
    assert cli(["run", str(ssp), "--out", str(tmp_path / "results")]) == 2
    line = next(i for i, text in enumerate((SSP_SOURCES / "source_gain_plant" / "SystemStructure.ssd")
                                           .read_text().splitlines(), 1) if "StepSizeHint" in text)
    assert f"{ssp}:{line}: components.plant.step" in capsys.readouterr().err


def test_archive_members_outside_their_folder_are_refused(tmp_path, capsys):
    ssp = tmp_path / "evil.ssp"
    with zipfile.ZipFile(ssp, "w") as z:
        z.writestr("SystemStructure.ssd", (SSP_SOURCES / "standard_only" / "SystemStructure.ssd").read_text())
        z.writestr("../escaped.txt", "x")
    assert cli(["run", str(ssp), "--set", "base_step=0.01", "--out", str(tmp_path / "r")]) == 2
    assert "would be written outside its folder" in capsys.readouterr().err
    assert not (tmp_path.parent / "escaped.txt").exists()


# ---------------------------------------------------------------------- fmpy's SSP simulator
def test_fmpy_ssp_simulator_runs_the_export_of_a_system_at_rest(tmp_path, write_scenario):
    """fmpy.ssp.simulate_ssp steps Jacobi at one step size for all, starts every connector at 0.0 (no exchange in
    Initialization Mode) and ignores the .ssd's parameter bindings (it takes one parameter set of hierarchical
    names, Real/Integer/Boolean only: String parameters raise). For a system whose outputs are all 0 after
    initialization and whose parameters are numbers, it runs our export, DelayLine included, to the same bits as
    this master's Jacobi run."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssv

    scenario = write_scenario("""
stop_time: 2.0
base_step: 0.01
algorithm: jacobi
components:
  src: {fmu: SignalSource, parameters: {start_time: 0.5}}    # the default shape: a unit step at 0.5 s
  sum: {fmu: GainSum, parameters: {nu: 2, ny: 1, K: [[1.0, -2.0]]}}
  plant: {fmu: LinearStateSpace, parameters: {nx: 1, nu: 1, ny: 1, A: [[-1.0]], B: [[1.0]], C: [[1.0]]}}
connections:
  - {from: src.y, to: "sum.u[1]"}
  - {from: "plant.y[1]", to: "sum.u[2]", delay: 0.2}
  - {from: "sum.y[1]", to: "plant.u[1]"}
record: {variables: ["plant.y[1]"]}
""")
    out = _export(tmp_path, scenario, [], "ssp")
    parameters = ParameterSet(name="from the bindings")
    with zipfile.ZipFile(out) as z:
        sets = [n for n in z.namelist() if n.endswith(".ssv")]
    for name in sets:
        component = name[len("resources/"):-len(".ssv")]
        for p in read_ssv(str(out), resource=name).parameters:
            parameters.parameters.append(Parameter(name=f"{component}.{p.name}", type=p.type, value=p.value))
    assert any(p.name.endswith(".hold_first_sample") for p in parameters.parameters)
    fmpy_rows = simulate_ssp(str(out), stop_time=2.0, step_size=0.01, parameter_set=parameters)
    ours = orchestrator.run(scenario)["plant.y[1]"]
    # fmpy labels each row with the time its step started, after the exchange: its row k is our t_(k+1)
    assert len(fmpy_rows) == len(ours) - 1 == 200
    assert np.array_equal(fmpy_rows["plant.y[1]"], ours[1:])
    assert ours[60] > 0.05 and ours[49] == 0.0  # the step arrived, and nothing moved before it


def test_inputs_from_a_table_are_refused(tmp_path, capsys, write_scenario):
    (tmp_path / "src_in.csv").write_text("time,u[1]\n0.0,1.0\n1.0,2.0\n")
    scenario = write_scenario("""
stop_time: 1.0
base_step: 0.01
components:
  gain: {fmu: GainSum, inputs_from: src_in.csv}
""")
    assert cli(["export", str(scenario), str(tmp_path / "x.ssp"), "--format", "ssp"]) == 2
    err = capsys.readouterr().err
    assert "components.gain.inputs_from: inputs read from a CSV table cannot be exported" in err
    assert not (tmp_path / "x.ssp").exists()
