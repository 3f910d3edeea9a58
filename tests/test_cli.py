"""The build and fmus commands."""
import json

from orchestrator.build import builtin_components
from orchestrator.cli import main


def test_fmus_lists_variables(capsys):
    assert main(["fmus", "GainSum"]) == 0
    out = capsys.readouterr().out
    assert "GainSum" in out and "K[1,1..8,8]" in out and "u[1..8]" in out and "outputs:" in out


def test_fmus_json(capsys):
    assert main(["fmus", "--json"]) == 0
    listing = json.loads(capsys.readouterr().out)
    assert set(listing) == set(builtin_components()) >= {"LinearStateSpace", "GainSum", "SignalSource"}
    names = {v["name"]: v for v in listing["SignalSource"]["variables"]}
    assert names["y"]["causality"] == "output" and names["shape"]["start"] == "step"


def test_fmus_unknown_name(capsys):
    assert main(["fmus", "GainSun"]) == 2
    assert "did you mean 'GainSum'" in capsys.readouterr().err


def test_build_reports_cached_and_copies(tmp_path, capsys):
    assert main(["build"]) == 0
    capsys.readouterr()
    assert main(["build", "--out", str(tmp_path / "fmus")]) == 0
    out = capsys.readouterr().out
    assert out.count("cached") == len(builtin_components())  # nothing changed since: nothing is rebuilt
    assert sorted(p.name for p in (tmp_path / "fmus").iterdir()) == sorted(f"{n}.fmu" for n in builtin_components())
