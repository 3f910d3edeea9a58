"""Scenarios that build on each other (issue 24): `base: other.yaml` merged by the project's rules, the errors of a
base chain, the self-contained copy a results folder keeps, and the shipped variants rewritten with `base:`
resolving to what they were before: tests/data/resolved_scenarios/ holds, per shipped scenario, the document, its
sha256 and validated model as loaded before the rewrite, and the resolved system (every FMU, parameter value,
connection, order; ``system_as_run``) computed from the files as they were before the rewrite (commit 200cda7)."""
from __future__ import annotations

import copy
import json
import os
import pickle
from pathlib import Path

import pytest
import yaml

import orchestrator
from orchestrator.errors import ScenarioError, UserError
from orchestrator.scenario.schema import MAX_BASE_DEPTH, MAX_FILE_BYTES, load_document, load_scenario
from tests.conftest import ROOT
from tests.helpers import run_cli

SCALAR = ROOT / "scenarios" / "validation" / "scalar_delay_stable.yaml"
FROZEN = ROOT / "tests" / "data" / "resolved_scenarios"

#: a small system of its own, so that every rule is seen against a base written here
BASE = {
    "name": "base", "stop_time": 1.0, "base_step": 0.01, "seed": 3,
    "components": {
        "plant": {"fmu": "LinearStateSpace", "parameters": {"nx": 1, "nu": 1, "ny": 1, "A": [[-1.0]], "B": [[1.0]],
                                                            "C": [[1.0]], "x0": [1.0]}},
        "feedback": {"fmu": "GainSum", "parameters": {"nu": 1, "ny": 1, "K": [[-2.0]]}},
        "probe": {"fmu": "GainSum", "parameters": {"nu": 1, "ny": 1, "K": [[1.0]]}},
    },
    "connections": [{"from": "plant.y[1]", "to": "feedback.u[1]"},
                    {"from": "feedback.y[1]", "to": "plant.u[1]", "delay": 0.5, "initial": 0.0},
                    {"from": "plant.y[1]", "to": "probe.u[1]", "channel": "wire"}],
    "channels": {"wire": {"delay": 0.1, "loss": {"rate": 0.1}}},
    "events": [{"at": 0.3, "link": {"channel": "wire", "every": 2}}],
    "record": {"interval": 0.01, "variables": ["plant.x[1]", "feedback.y[1]"]},
}


def write(folder: Path, name: str, document) -> Path:
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(document if isinstance(document, str) else yaml.safe_dump(document, sort_keys=False))
    return path


def child(tmp_path: Path, document: dict, base: dict = BASE) -> Path:
    write(tmp_path, "base.yaml", base)
    return write(tmp_path, "child.yaml", {"base": "base.yaml", **document})


# ---------------------------------------------------------------------------------------------- merge rules
def test_a_mapping_merges_key_by_key_so_one_parameter_alone_changes(tmp_path):
    loaded = load_scenario(child(tmp_path, {"components": {"feedback": {"parameters": {"K": [[-3.0]]}}},
                                            "stop_time": 2.0}))
    feedback = loaded.raw["components"]["feedback"]
    assert feedback == {"fmu": "GainSum", "parameters": {"nu": 1, "ny": 1, "K": [[-3.0]]}}
    assert loaded.spec.stop_time == 2.0 and loaded.spec.seed == 3 and loaded.spec.name == "base"
    assert loaded.raw["components"]["plant"] == BASE["components"]["plant"]
    assert "base" not in loaded.raw
    assert loaded.bases == [(tmp_path / "base.yaml").resolve()]


def test_a_component_given_as_null_is_removed(tmp_path):
    conns = [{"to": "probe.u[1]", "remove": True}]
    loaded = load_scenario(child(tmp_path, {"components": {"probe": None}, "connections": conns}))
    assert list(loaded.raw["components"]) == ["plant", "feedback"]
    assert [c["to"] for c in loaded.raw["connections"]] == ["feedback.u[1]", "plant.u[1]"]


def test_connections_merge_by_their_input_replace_in_place_append_and_remove(tmp_path):
    conns = [{"from": "feedback.y[1]", "to": "plant.u[1]", "delay": 0.25},   # replaces the base's, in its place
             {"to": "feedback.u[1]", "remove": True},
             {"from": "probe.y[1]", "to": "feedback.u[1]"}]                 # new (the removed one's input)
    loaded = load_scenario(child(tmp_path, {"connections": conns}))
    assert loaded.raw["connections"] == [
        {"from": "feedback.y[1]", "to": "plant.u[1]", "delay": 0.25},       # whole: no initial from the base
        {"from": "plant.y[1]", "to": "probe.u[1]", "channel": "wire"},
        {"from": "probe.y[1]", "to": "feedback.u[1]"}]


def test_channels_merge_by_name_and_events_and_recorded_variables_are_appended(tmp_path):
    loaded = load_scenario(child(tmp_path, {
        "channels": {"wire": {"loss": {"rate": 0.2}}, "extra": {"every": 2}},
        "events": [{"at": 0.6, "stop": "enough"}],
        "record": {"variables": ["feedback.y[1]", "probe.y[1]"]}}))
    assert loaded.raw["channels"] == {"wire": {"delay": 0.1, "loss": {"rate": 0.2}}, "extra": {"every": 2}}
    assert [e.get("at") for e in loaded.raw["events"]] == [0.3, 0.6]
    assert loaded.raw["record"] == {"interval": 0.01, "variables": ["plant.x[1]", "feedback.y[1]", "probe.y[1]"]}


def test_any_other_list_is_replaced_whole(tmp_path):
    loaded = load_scenario(child(tmp_path, {"components": {"plant": {"parameters": {"x0": [2.0]}}},
                                            "record": {"variables": "all"}}))
    assert loaded.raw["components"]["plant"]["parameters"]["x0"] == [2.0]
    assert loaded.raw["record"]["variables"] == "all"


def test_bases_chain_and_set_applies_after_the_merge(tmp_path):
    write(tmp_path, "base.yaml", BASE)
    write(tmp_path, "middle.yaml", {"base": "base.yaml", "stop_time": 3.0,
                                    "components": {"feedback": {"parameters": {"K": [[-1.0]]}}}})
    top = write(tmp_path, "top/top.yaml", {"base": "../middle.yaml", "seed": 9})
    loaded = load_scenario(top, ["feedback.K=[[-0.5]]", "stop_time=4"])
    assert loaded.bases == [(tmp_path / "middle.yaml").resolve(), (tmp_path / "base.yaml").resolve()]
    assert (loaded.spec.seed, loaded.spec.stop_time) == (9, 4.0)
    assert loaded.raw["components"]["feedback"]["parameters"]["K"] == [[-0.5]]
    # the same from Python: a mapping with a base (relative to base_dir), overrides given as values
    api = orchestrator.load({"base": "middle.yaml"}, set={"feedback.nu": 1, "stop_time": 5.0}, base_dir=tmp_path)
    assert api.spec.stop_time == 5.0 and api.bases[0] == (tmp_path / "middle.yaml").resolve()
    assert api.raw["components"]["feedback"]["parameters"]["K"] == [[-1.0]]


def test_a_base_elsewhere_keeps_its_relative_file_paths_pointing_at_the_same_files(tmp_path):
    base = copy.deepcopy(BASE)
    base["components"]["plant"]["inputs_from"] = "tables/u.csv"
    base["channels"]["wire"]["jitter"] = {"distribution": "histogram", "file": "delays.csv"}
    write(tmp_path, "family/base.yaml", base)
    top = write(tmp_path, "variant.yaml", {"base": "family/base.yaml"})
    raw = load_scenario(top).raw
    assert raw["components"]["plant"]["inputs_from"] == os.path.join("family", "tables", "u.csv")
    assert raw["channels"]["wire"]["jitter"]["file"] == os.path.join("family", "delays.csv")
    assert raw["components"]["plant"]["fmu"] == "LinearStateSpace"  # a built-in name is not a path


# ---------------------------------------------------------------------------------------------- errors
def error_of(path: Path, *overrides: str) -> str:
    with pytest.raises(UserError) as info:
        load_scenario(path, list(overrides))
    return str(info.value)


def test_an_error_names_the_file_of_the_chain_that_holds_the_bad_key(tmp_path):
    bad_base = copy.deepcopy(BASE)
    bad_base["channels"]["wire"]["dellay"] = 0.3
    top = child(tmp_path, {"stop_time": 2.0}, bad_base)
    message = error_of(top)
    line = (tmp_path / "base.yaml").read_text().splitlines().index("    dellay: 0.3") + 1
    assert f"{tmp_path / 'base.yaml'}:{line}: channels.wire.dellay: unknown key (did you mean 'delay'" in message
    top = child(tmp_path, {"record": {"intervall": 0.1}})
    assert f"{top}:3: record.intervall: unknown key" in error_of(top)
    # what a later stage finds at a key (resolve: an FMU, a parameter) is placed the same way
    loaded = load_scenario(child(tmp_path, {"stop_time": 2.0}))
    assert str(loaded.error(("components", "probe", "fmu"), "no such FMU")).startswith(
        f"{tmp_path / 'base.yaml'}:")
    assert str(loaded.error(("stop_time",), "too long")).startswith(f"{tmp_path / 'child.yaml'}:")
    assert pickle.loads(pickle.dumps(loaded.lines)) == loaded.lines
    assert pickle.loads(pickle.dumps(loaded.lines))[("stop_time",)].file == str(tmp_path / "child.yaml")


def test_a_missing_base_a_directory_a_fifo_and_a_file_too_large_are_refused_at_the_base_key(tmp_path):
    for name, make in (("missing.yaml", None), ("folder.yaml", lambda p: p.mkdir()),
                       ("pipe.yaml", os.mkfifo),
                       ("big.yaml", lambda p: p.write_bytes(b"#" * (MAX_FILE_BYTES + 1)))):
        if make is not None:
            make(tmp_path / name)
        top = write(tmp_path, "child.yaml", {"base": name})
        message = error_of(top)
        assert message.startswith(f"{top}:1: base: "), message
        assert str(tmp_path / name) in message
        assert {"missing.yaml": "does not exist", "folder.yaml": "a directory, not a regular file",
                "pipe.yaml": "a FIFO", "big.yaml": "too large"}[name] in message


def test_a_cycle_and_a_chain_too_long_are_refused(tmp_path):
    write(tmp_path, "a.yaml", {"base": "b.yaml"})
    write(tmp_path, "b.yaml", {"base": "a.yaml", "stop_time": 1.0})
    message = error_of(tmp_path / "a.yaml")
    assert message.startswith(f"{tmp_path / 'b.yaml'}:1: base: a.yaml leads back to a file of the chain")
    assert f"{tmp_path / 'a.yaml'} -> {tmp_path / 'b.yaml'} -> {tmp_path / 'a.yaml'}" in message
    write(tmp_path, "self.yaml", {"base": "self.yaml"})
    assert "leads back" in error_of(tmp_path / "self.yaml")
    write(tmp_path, "f0.yaml", BASE)
    for i in range(1, MAX_BASE_DEPTH + 2):
        write(tmp_path, f"f{i}.yaml", {"base": f"f{i - 1}.yaml"})
    assert load_scenario(tmp_path / f"f{MAX_BASE_DEPTH}.yaml").bases[-1] == (tmp_path / "f0.yaml").resolve()
    assert f"longer than {MAX_BASE_DEPTH} files" in error_of(tmp_path / f"f{MAX_BASE_DEPTH + 1}.yaml")


def test_bad_merge_requests_say_what_was_expected(tmp_path):
    cases = [({"base": 3}, "base: expected the path of the scenario this one builds on"),
             ({"components": {"camera": None}}, "components.camera: null removes a component of the base, and the "
                                                "base has no component 'camera'"),
             ({"connections": [{"to": "plant.u[2]", "remove": True}]},
              "connections[0].to: the base has no connection to 'plant.u[2]' to remove (did you mean 'plant.u[1]'?)"),
             ({"connections": [{"to": "plant.u[1]", "remove": True, "delay": 1}]},
              "connections[0]: a removal is {to: COMPONENT.INPUT, remove: true} and nothing else (it also has delay)")]
    for document, expected in cases:
        top = child(tmp_path, document) if "base" not in document else write(tmp_path, "child.yaml", document)
        assert expected in error_of(top)
    top = write(tmp_path, "child.yaml", {"bsae": "base.yaml", **BASE})
    assert "bsae: unknown key (did you mean 'base'?)" in error_of(top)
    write(tmp_path, "list.yaml", "- 1\n- 2\n")
    assert "must be a mapping of scenario keys" in error_of(write(tmp_path, "child.yaml", {"base": "list.yaml"}))


def test_the_command_line_gives_one_paragraph_and_exit_2(tmp_path):
    top = write(tmp_path, "child.yaml", {"base": "nowhere.yaml"})
    result = run_cli("run", str(top), "--out", str(tmp_path / "out"))
    assert result.returncode == 2
    assert "Traceback" not in result.stderr and "nowhere.yaml does not exist" in result.stderr
    assert not (tmp_path / "out").exists()


# ---------------------------------------------------------------------------------------------- the copy a run keeps
def test_a_results_folder_keeps_the_merged_scenario_and_reruns_from_it_bit_for_bit(tmp_path):
    from orchestrator.engine.simulation import run_scenario

    top = child(tmp_path, {"components": {"feedback": {"parameters": {"K": [[-1.0]]}}}})
    first = run_scenario(top, out=tmp_path / "first", overrides=["stop_time=2"])
    assert first.outcome.status == "completed", first.outcome.reason
    summary = json.loads((tmp_path / "first" / "summary.json").read_text())
    assert summary["scenario"]["bases"] == [str((tmp_path / "base.yaml").resolve())]
    assert "scenario.yaml" in summary["files"]
    copy_path = tmp_path / "elsewhere" / "scenario.yaml"  # the folder moved: the copy needs nothing beside it
    copy_path.parent.mkdir()
    copy_path.write_bytes((tmp_path / "first" / "scenario.yaml").read_bytes())
    (tmp_path / "base.yaml").unlink()
    text = copy_path.read_text()
    assert "base:" not in text and "--set stop_time=2" in text
    again = load_scenario(copy_path)
    assert again.raw == first.system.scenario.raw and again.bases == []
    second = run_scenario(again, out=tmp_path / "second")
    assert (tmp_path / "second" / "timeseries.csv").read_bytes() == (tmp_path / "first" / "timeseries.csv").read_bytes()


def test_a_result_saved_from_python_keeps_the_scenario_as_run_too(tmp_path):
    top = child(tmp_path, {"stop_time": 0.5})
    result = orchestrator.run(top, set={"feedback.K": [[-1.0]]})
    folder = result.save(tmp_path / "saved")
    again = load_scenario(folder / "scenario.yaml")
    assert again.raw == result._run.system.scenario.raw
    assert again.raw["components"]["feedback"]["parameters"]["K"] == [[-1.0]] and again.spec.stop_time == 0.5
    assert result.save(tmp_path / "saved", force=True) == folder  # (--force knows the copy as its own)


def test_the_copy_makes_relative_file_paths_absolute(tmp_path):
    base = copy.deepcopy(BASE)
    base["channels"]["wire"]["jitter"] = {"distribution": "histogram", "file": "delays.csv"}
    loaded = load_scenario(child(tmp_path, {}, base))
    copied = yaml.safe_load(loaded.resolved_text())
    assert copied["channels"]["wire"]["jitter"]["file"] == str((tmp_path / "delays.csv").resolve())
    copied["channels"]["wire"]["jitter"]["file"] = "delays.csv"
    assert copied == loaded.raw


def test_a_campaign_runs_a_based_scenario_merged_and_its_hash_follows_the_base(tmp_path):
    from orchestrator.campaign.spec import load_campaign, prepare

    write(tmp_path, "scalar.yaml", SCALAR.read_text())
    write(tmp_path, "variant.yaml", {"base": "scalar.yaml", "components": {"feedback": {"parameters": {
        "K": [[-1.5]]}}}})
    campaign = write(tmp_path, "campaign.yaml", {
        "name": "c", "scenario": "variant.yaml", "set": {"stop_time": 10.0},
        "delay": {"links": [1], "range": [0.0, 2.0], "tolerance": 0.05},
        "stability": {"signals": ["plant.x[1]"], "diverge_above": 10.0, "window": 2.0, "bound": 1.0, "growth": 1.0}})
    prepared = prepare(load_campaign(campaign))
    assert "base" not in yaml.safe_load(prepared.scenario_text)
    assert yaml.safe_load(prepared.scenario_text)["components"]["feedback"]["parameters"]["K"] == [[-1.5]]
    write(tmp_path, "scalar.yaml", SCALAR.read_text().replace("x0: [1.0]", "x0: [0.5]"))
    assert prepare(load_campaign(campaign)).hash != prepared.hash


def test_an_ssp_export_of_a_based_scenario_is_the_merged_system(tmp_path):
    from orchestrator.cli.export import export

    # (SSP has no channel models: the variant takes the lossy wire and its event out)
    top = child(tmp_path, {"components": {"feedback": {"parameters": {"K": [[-1.25]]}}},
                           "connections": [{"from": "plant.y[1]", "to": "probe.u[1]", "delay": 0.1}]},
                {**BASE, "channels": {}, "events": []})
    export(top, "ssp", tmp_path / "out.ssp")
    imported = load_scenario(tmp_path / "out.ssp")
    # (each delayed connection exports as a DelayLine FMU of its own)
    assert set(imported.raw["components"]) == {"plant", "feedback", "probe", "delay_feedback_plant_1",
                                               "delay_plant_probe_2"}
    assert imported.raw["components"]["feedback"]["parameters"]["K[1,1]"] == -1.25


# ---------------------------------------------------------------------------------------------- the shipped variants
def start_value(var):
    """A variable's start value from its model description, as a scenario value."""
    if var.start is None:
        return None
    return {"Real": float, "Integer": int, "Enumeration": int, "Boolean": lambda s: s == "true",
            "String": str}[var.type](var.start)


def system_as_run(loaded) -> dict:
    """What a run of the scenario is made of once resolved, independent of how the file says it: every FMU's model
    and every parameter's value (given or the FMU's default), steps, seeds, feedthrough, the connections (by their
    input) with delays, channels and seeds, the execution order, what is recorded, the events' document."""
    from orchestrator.scenario.system import describe_connection, resolve

    system = resolve(loaded)
    components = {}
    for name, c in system.components.items():
        defaults = {v.name: start_value(v) for v in c.model.variables.values() if v.causality == "parameter"}
        values = dict(defaults)
        values.update(c.values)
        components[name] = {"model": c.model.model_identifier, "step": c.step, "values": values, "seed": c.seed,
                            "defaults": defaults,
                            "feedthrough": sorted(c.feedthrough_inputs), "inputs_from": c.inputs_from is not None}
    return json.loads(json.dumps({
        "base_step": system.base_step, "n_steps": system.n_steps, "start_time": system.start_time,
        "algorithm": system.algorithm, "record_every": system.record_every, "order": system.order,
        "record": [f"{c}.{v.name}" for c, v in system.record], "components": components,
        "connections": sorted((describe_connection(system, c) for c in system.connections), key=lambda d: d["to"]),
        "events": loaded.raw.get("events", []), "divergence": loaded.raw.get("divergence"),
        "divergence_limit": loaded.raw.get("divergence_limit"), "vehicle": system.vehicle}, default=str))


def without_new_defaults(system: dict, frozen: dict) -> dict:
    """``system`` without the parameters an FMU gained after ``frozen`` was recorded, where they are at the FMU's
    default (a new feature left off changes nothing the scenario runs)."""
    for name, component in system["components"].items():
        before = frozen["components"].get(name, {}).get("values", {})
        defaults = component.pop("defaults")
        component["values"] = {k: v for k, v in component["values"].items()
                               if k in before or v != defaults.get(k)}
    return system


def without_new_keys(validated, frozen):
    """The validated scenario without the schema keys added after ``frozen`` was recorded, where they hold their
    default None (a new option left unset changes nothing the scenario runs)."""
    if isinstance(validated, dict) and isinstance(frozen, dict):
        return {k: without_new_keys(v, frozen.get(k)) for k, v in validated.items() if k in frozen or v is not None}
    return validated


def frozen_cases() -> list[Path]:
    return sorted(FROZEN.glob("*/*.json"))


def test_every_frozen_scenario_is_still_shipped():
    # (the HIL scenario is left out: it is not a variant, and the bridge's own tests pin what it changes)
    assert len(frozen_cases()) == 39
    for case in frozen_cases():
        assert (ROOT / json.loads(case.read_text())["file"]).is_file(), case


#: variants whose merged document says more than the old file did, with the same system: a parameter the old file
#: left at the FMU's default that the base sets otherwise (given as that default), connections in another order
DOCUMENT_CHANGED = {
    "scenarios/chapter4/section_4_5_1_known_delay_predictor_full_plant.yaml": "plant.ideal_attitude: false",
    "scenarios/chapter4/section_4_5_1_known_delay_no_predictor_full_plant.yaml": "plant.ideal_attitude: false",
    "scenarios/chapter4/section_4_5_1_unknown_delay_full_plant.yaml": "plant.ideal_attitude: false",
    "scenarios/chapter4/section_4_6_hover_full_plant.yaml": "plant.ideal_attitude: false",
    "scenarios/chapter4/section_4_6_circle_full_plant.yaml": "plant.ideal_attitude: false, ref.point",
    "scenarios/chapter4/section_4_6_circle.yaml": "ref.point: the FMU's default",
}


@pytest.mark.parametrize("case", frozen_cases(), ids=lambda p: p.stem)
def test_a_shipped_scenario_resolves_to_the_document_it_was_before_the_rewrite(case):
    frozen = json.loads(case.read_text())
    loaded = load_scenario(ROOT / frozen["file"])
    if frozen["file"] in DOCUMENT_CHANGED:
        assert json.loads(json.dumps(loaded.raw)) != frozen["document"]  # (else it belongs to the other kind)
        return
    assert json.loads(json.dumps(loaded.raw)) == frozen["document"]
    assert without_new_keys(loaded.spec.model_dump(mode="json", by_alias=True), frozen["validated"]) == \
        frozen["validated"]
    assert loaded.hash() == frozen["sha256"]


@pytest.mark.exhaustive
@pytest.mark.slow
@pytest.mark.parametrize("case", frozen_cases(), ids=lambda p: p.stem)
def test_every_shipped_scenario_resolves_to_the_system_it_was(case):
    frozen = json.loads(case.read_text())
    assert without_new_defaults(system_as_run(load_scenario(ROOT / frozen["file"])), frozen["system"]) == frozen["system"]


@pytest.mark.parametrize("file", sorted(DOCUMENT_CHANGED))
def test_a_variant_that_says_a_default_aloud_resolves_to_the_system_it_was(file):
    frozen = json.loads((FROZEN / Path(file).parent.name / (Path(file).stem + ".json")).read_text())
    assert without_new_defaults(system_as_run(load_scenario(ROOT / file)), frozen["system"]) == frozen["system"]



def test_the_rewritten_variants_are_short_and_name_their_base():
    based = [p for p in sorted((ROOT / "scenarios").glob("chapter*/*.yaml")) if "base" in yaml.safe_load(p.read_text())]
    assert len(based) >= 21
    for path in based:
        raw, _, bases = load_document(path)
        assert bases and "base" not in raw
        text = path.read_text()
        assert text.startswith("#"), path  # the header: what the variant changes and why
        assert len(text.splitlines()) < 60, path


def test_writing_a_gain_into_a_copy_of_a_based_scenario_gives_a_copy_that_stands_alone(tmp_path):
    variant = ROOT / "scenarios" / "chapter4" / "section_4_5_1_known_delay_no_predictor.yaml"
    out = tmp_path / "elsewhere" / "with_gain.yaml"
    result = run_cli("lmi", "known-delay", "--no-cross-check", "--write-params", str(variant), "--component", "pred",
                     "--out", str(out))
    assert result.returncode == 0, result.stderr
    copied = load_scenario(out)
    assert copied.bases == [] and "base" not in yaml.safe_load(out.read_text())
    merged = load_scenario(variant).raw
    assert copied.raw["components"]["pred"]["parameters"]["enabled"] is False   # from the variant
    assert copied.raw["components"]["plant"] == merged["components"]["plant"]   # from its base
    assert copied.raw["components"]["pred"]["parameters"]["Ke"] != merged["components"]["pred"]["parameters"]["Ke"]



def test_the_resolved_text_of_every_shipped_scenario_loads_back_to_it(tmp_path):
    from orchestrator.scenario.schema import dump_document

    for case in frozen_cases():
        loaded = load_scenario(ROOT / json.loads(case.read_text())["file"])
        assert yaml.safe_load(dump_document(loaded.raw)) == loaded.raw, case.stem
        copy_path = tmp_path / f"{case.stem}.yaml"  # (its file paths absolute: it loads from anywhere)
        copy_path.write_text(loaded.resolved_text())
        assert load_scenario(copy_path).spec == loaded.spec, case.stem
