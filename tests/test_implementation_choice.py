"""Choosing the implementation of the built-in FMUs (issue 21): `implementation: python|native` at the top of a
scenario (every component) and per component (wins), from the file, from --set and from a campaign's set:.
native runs FMU X's C twin XC (fmus.COMPONENTS); at the top level an FMU without a twin stays Python, and the run
says so (one console line, summary.json per component); per component it is an error (exit 2), as it is for an
FMU file or a remote component. The end-to-end cases use AttitudeController and its twin AttitudeControllerC,
whose Section 3.4 torques are bit-identical (tests/test_native_attitude_controller.py), so a native run must
equal the Python run bit for bit."""
import json

import numpy as np
import pytest
import yaml

import orchestrator
from orchestrator.fmi.build import builtin_components, builtin_fmu_path, native_twins
from orchestrator.errors import UserError
from orchestrator.fmi.fmu import load_model
from orchestrator.scenario.system import resolve
from tests.conftest import ROOT
from tests.helpers import run_cli

HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
SHORT = {"stop_time": 0.3}


def _implementations(loaded):
    system = resolve(loaded)
    return {name: (c.model.model_identifier, c.implementation) for name, c in system.components.items()}, system


def test_the_twins_are_read_from_the_components():
    twins = native_twins()
    assert twins["AttitudeController"] == "AttitudeControllerC"
    components = builtin_components()
    for python, native in twins.items():
        assert components[python].suffix == ".py" and components[native].is_dir()
    assert "DelayLine" not in twins and "DelayLine" not in twins.values()  # native only, no Python FMU


def test_python_stays_the_default_and_nothing_is_said():
    found, system = _implementations(orchestrator.load(HOVER, set=SHORT))
    assert found == {"ref": ("Reference", "python"), "outer": ("OuterLoop", "python"),
                     "inner": ("AttitudeController", "python"), "plant": ("QuadrotorPlant", "python")}
    assert not any(n.startswith("implementations:") for n in system.notes)


def test_top_level_native_takes_every_twin_and_keeps_the_others_python():
    loaded = orchestrator.load(HOVER, set={**SHORT, "implementation": "native"})
    found, system = _implementations(loaded)
    assert found["inner"] == ("AttitudeControllerC", "native")
    twins = native_twins()
    [note] = [n for n in system.notes if n.startswith("implementations:")]
    assert "inner native (AttitudeControllerC)" in note
    for name, component in loaded.spec.components.items():  # those without a twin stay Python, and it is said
        named = component.fmu
        if named in twins:
            assert found[name] == (twins[named], "native") and f"{name} native ({twins[named]})" in note
        else:
            assert found[name] == (named, "python") and f"{name} python ({named}: no native twin)" in note


def test_a_component_s_implementation_wins_over_the_top_level():
    loaded = orchestrator.load(HOVER, set={**SHORT, "implementation": "native",
                                           "components.inner.implementation": "python"})
    assert _implementations(loaded)[0]["inner"] == ("AttitudeController", "python")
    loaded = orchestrator.load(HOVER, set=[f"stop_time={SHORT['stop_time']}", "components.inner.implementation=native"])
    found, system = _implementations(loaded)
    assert found["inner"] == ("AttitudeControllerC", "native") and found["outer"] == ("OuterLoop", "python")
    assert any(n.startswith("implementations:") for n in system.notes)


def test_python_on_a_twin_named_in_the_file_runs_its_python_original(write_scenario):
    raw = yaml.safe_load(HOVER.read_text())
    raw["components"]["inner"]["fmu"] = "AttitudeControllerC"
    raw.update(SHORT, implementation="python")
    found, _ = _implementations(orchestrator.load(raw, base_dir=HOVER.parent))
    assert found["inner"] == ("AttitudeController", "python")


def test_the_hover_with_the_native_inner_loop_equals_the_python_hover_bit_for_bit():
    python = orchestrator.run(HOVER, set={"stop_time": 2.0})
    native = orchestrator.run(HOVER, set={"stop_time": 2.0, "components.inner.implementation": "native"})
    assert native.summary["components"]["inner"]["implementation"] == "native"
    assert native.summary["components"]["inner"]["model_identifier"] == "AttitudeControllerC"
    assert python.summary["components"]["inner"]["implementation"] == "python"
    assert python.labels == native.labels and len(python.time) == len(native.time) == 201
    assert np.ptp(python["plant.eta[1]"]) > 1e-3  # the attitude loop is at work: its torques move the vehicle
    for label in python.labels:
        assert np.array_equal(python[label], native[label]), label  # bit-identical, not merely close


def test_the_cli_run_says_it_in_one_line_and_summary_json_lists_each_component(tmp_path):
    out = tmp_path / "out"
    proc = run_cli("run", str(HOVER), "--set", "stop_time=0.2", "--set", "implementation=native", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    lines = [line for line in proc.stderr.splitlines() if "implementations:" in line]
    assert len(lines) == 1 and "inner native (AttitudeControllerC)" in lines[0]
    summary = json.loads((out / "summary.json").read_text())
    used = {name: c["implementation"] for name, c in summary["components"].items()}
    assert used["inner"] == "native" and set(used) == {"ref", "outer", "inner", "plant"}
    assert set(used.values()) <= {"python", "native"}
    assert "implementation: native" in (out / "scenario.yaml").read_text()  # the scenario as run keeps it


def _cli_error(path, *sets):
    proc = run_cli("run", str(path), *[a for s in sets for a in ("--set", s)], "--out", str(path.parent / "out"))
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "Traceback" not in proc.stderr
    assert not (path.parent / "out").exists()  # refused before anything was written
    return proc.stderr


def test_native_for_an_fmu_without_a_twin_is_an_error_naming_file_key_and_the_twins(write_scenario):
    twins = native_twins()
    alone = [n for n, source in builtin_components().items() if source.suffix == ".py" and n not in twins]
    if not alone:
        pytest.skip("every pythonfmu FMU has its native twin: no FMU is left for this error")
    path = write_scenario(f"""
stop_time: 0.1
base_step: 0.01
components:
  gain:
    fmu: {alone[0]}
    implementation: native
""")
    message = _cli_error(path)
    assert str(path) in message and "components.gain.implementation" in message
    assert f"{alone[0]} has no native twin" in message
    assert "AttitudeController (native: AttitudeControllerC)" in message
    assert len(message.strip().splitlines()) == 1


def test_python_for_a_native_only_fmu_is_an_error(write_scenario):
    path = write_scenario("""
stop_time: 0.1
base_step: 0.01
components:
  dl:
    fmu: DelayLine
""")
    message = _cli_error(path, "components.dl.implementation=python")
    assert "components.dl.implementation" in message and "DelayLine is native only" in message
    # at the top level it stays native, and the run says so
    loaded = orchestrator.load(path, set={"implementation": "python"})
    found, system = _implementations(loaded)
    assert found["dl"] == ("DelayLine", "native")
    assert any("dl native (DelayLine: native only, no Python FMU)" in n for n in system.notes)


def test_an_fmu_file_with_an_implementation_is_an_error(write_scenario, tmp_path):
    fmu = tmp_path / "inner.fmu"
    fmu.write_bytes(builtin_fmu_path("AttitudeController").read_bytes())
    path = write_scenario(f"""
stop_time: 0.1
base_step: 0.01
components:
  inner:
    fmu: {fmu}
    implementation: native
""")
    message = _cli_error(path)
    assert "components.inner.implementation" in message and "is an FMU file" in message
    # the scenario's default does not apply to an FMU file: it runs as it is
    loaded = orchestrator.load(path, set={"components.inner.implementation": None, "implementation": "native"})
    assert _implementations(loaded)[0]["inner"] == ("AttitudeController", "file")


def test_a_remote_component_with_an_implementation_is_an_error(write_scenario):
    path = write_scenario("""
stop_time: 0.1
base_step: 0.01
components:
  inner:
    remote: tcp://127.0.0.1:5555
    implementation: native
""")
    with pytest.raises(UserError, match="implementation applies to a built-in fmu:"):
        orchestrator.load(path)


@pytest.mark.parametrize("item, expected", [
    ("components.nope.implementation=native", "has no component 'nope'"),
    ("components.inner.implementaton=native", "did you mean 'implementation'"),
    ("implementation=rust", "implementation"),
])
def test_bad_implementation_overrides_exit_2(item, expected, tmp_path):
    copy = tmp_path / "hover.yaml"
    copy.write_text(HOVER.read_text())
    message = _cli_error(copy, item)
    assert expected in message


# ---------------------------------------------------------------------------------------------- campaigns
def _campaign(tmp_path, set_line: str):
    path = tmp_path / f"campaign_{abs(hash(set_line))}.yaml"
    path.write_text(f"""
name: native-campaign
scenario: {ROOT / "scenarios" / "chapter5" / "section_5_4_hover_delay_025.yaml"}
set:
  stop_time: 1.0
{set_line}
delay:
  links: [0, 1]
  range: [0.0, 0.5]
  tolerance: 0.1
stability:
  signals: ["plant.p - ref.p_d"]
  diverge_above: 2.0
  window: 0.5
  bound: 1.0
""")
    from orchestrator.campaign.spec import load_campaign, prepare

    return prepare(load_campaign(path))


@pytest.mark.parametrize("set_line", ["  implementation: native", "  components.inner.implementation: native"])
def test_a_campaign_runs_native_and_gets_the_python_results(tmp_path, set_line):
    from orchestrator.campaign.worker import execute

    python, native = _campaign(tmp_path, ""), _campaign(tmp_path, set_line)
    assert native.fmus["inner"] == load_model(builtin_fmu_path("AttitudeControllerC")).guid
    assert python.fmus["inner"] == load_model(builtin_fmu_path("AttitudeController")).guid
    assert native.hash != python.hash  # a native campaign's runs are not a Python campaign's stored runs
    results = []
    for prepared in (python, native):
        v = prepared.variations[0]
        job = {"campaign": prepared.hash, "variation": 0, "units": 100, "delay_s": 0.1, "base": v.base,
               "criterion": prepared.criterion.as_dict(), "fmus": prepared.fmus}
        results.append(execute(job))
    assert results[1]["verdict"] not in ("stale", "error"), results[1]
    assert (results[1]["verdict"], results[1]["steps"]) == (results[0]["verdict"], results[0]["steps"])
    if set_line.strip().startswith("components.inner"):  # AttitudeControllerC alone: bit-identical
        assert results[1]["metrics"] == results[0]["metrics"]
    else:  # every twin there is: equal to 1e-12, as the twins are (bit-identical where they compute alike)
        assert results[1]["metrics"].keys() == results[0]["metrics"].keys()
        for key, value in results[0]["metrics"].items():
            assert results[1]["metrics"][key] == pytest.approx(value, rel=1e-12, abs=1e-12), key


# ---------------------------------------------------------------------------------------------- the FMU table
def test_orchestrator_fmus_says_each_fmu_s_implementations_and_what_a_foreign_host_needs(capsys):
    import sys
    import zipfile

    from orchestrator.cli import main

    assert main(["fmus", "--json"]) == 0
    listing = json.loads(capsys.readouterr().out)
    assert set(listing) == set(builtin_components())
    python_needs = f"Python {sys.version_info.major}.{sys.version_info.minor} + numpy"
    for name, info in listing.items():
        with zipfile.ZipFile(info["path"]) as z:  # what the FMU carries, against what the table says
            names = z.namelist()
        carries_sources = "sources/buildDescription.xml" in names and any(
            n.startswith("sources/") and n.endswith(".c") for n in names)
        assert info["source_fmu"] is carries_sources, name
        if info["implementation"] == "python":
            assert info["python"] == name and info["host_needs"].startswith(python_needs), name
        else:
            assert info["native"] == name and "C compiler" in info["host_needs"], name
    assert (listing["AttitudeController"]["native"], listing["AttitudeControllerC"]["python"]) == \
        ("AttitudeControllerC", "AttitudeController")
    assert listing["DelayLine"]["python"] is None and listing["GainSum"]["native"] in (None, "GainSumC")
    assert listing["MavlinkBridge"]["host_needs"] == f"{python_needs} + pymavlink"
    assert main(["fmus", "AttitudeControllerC"]) == 0
    second = capsys.readouterr().out.splitlines()[1]
    assert second.startswith("  native; Python: AttitudeController; native: AttitudeControllerC; source FMU: yes")
