"""The reference pages of the docs site are what docs/gen_reference.py writes from the code now: a changed
option, schema field, FMU variable, wire constant or docstring without regenerating the pages fails here."""
import importlib.util

import pytest

from tests.conftest import ROOT

GENERATOR = ROOT / "docs" / "gen_reference.py"


def _generator():
    spec = importlib.util.spec_from_file_location("gen_reference", GENERATOR)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def generated():
    return _generator().generate()


@pytest.mark.parametrize("page", sorted(_generator().PAGES))
def test_committed_page_is_what_the_code_gives(generated, page):
    committed = ROOT / "docs" / "reference" / page
    assert committed.is_file(), f"docs/reference/{page} is missing: run python docs/gen_reference.py"
    assert committed.read_text(encoding="utf-8") == generated[page], (
        f"docs/reference/{page} is out of date: run python docs/gen_reference.py")


def test_pages_name_what_the_code_has(generated):
    # independent of the generator's formatting: every sub-command, schema key and FMU the code defines appears
    from orchestrator.fmi.build import builtin_components
    from orchestrator.cli import _parser
    from orchestrator.scenario.schema import Scenario

    commands = next(a for a in _parser()._actions if hasattr(a, "choices") and a.choices and "run" in a.choices)
    for name in commands.choices:
        assert f"## `orchestrator {name}`" in generated["cli.md"], name
    for key in Scenario.model_fields:
        assert f"| `{key}` |" in generated["scenario-schema.md"], key
    for fmu in builtin_components():
        assert f"## {fmu}\n" in generated["fmus.md"], fmu
    assert "| 14 | DO_STEP |" in generated["wire-formats.md"]


def test_check_mode_reports_a_stale_page(generated, tmp_path, monkeypatch):
    generator = _generator()
    pages = dict(generated)
    # the pages as the module's fixture generated them (what generate() gives is asserted above): this test is
    # about --check's comparison and exit code, and generating them again costs seconds
    monkeypatch.setattr(generator, "generate", lambda: dict(pages))
    stale = tmp_path / "reference"
    stale.mkdir()
    for name, text in pages.items():
        (stale / name).write_text(text, encoding="utf-8")
    monkeypatch.setattr(generator, "REFERENCE", stale)
    assert generator.main(["--check"]) == 0
    (stale / "cli.md").write_text(pages["cli.md"].replace("--timeout", "--time-out"), encoding="utf-8")
    assert generator.main(["--check"]) == 1

