"""The build and fmus commands."""
import json
import math

import pytest

from orchestrator.fmi.build import builtin_components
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


def test_fmus_shows_units_bounds_and_allowed_values(capsys):
    assert main(["fmus", "QuadrotorPlant"]) == 0
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.strip().startswith("arm_length"))
    assert line.endswith("[m, > 0]")  # exclusive minimum 0, from the vendor annotation
    assert "[thrust_torque | rotor_speeds]" in out
    assert main(["fmus", "GainSum", "--json"]) == 0
    ny = next(v for v in json.loads(capsys.readouterr().out)["GainSum"]["variables"] if v["name"] == "ny")
    assert (ny["min"], ny["max"], ny["type"]) == (1.0, 8.0, "Integer")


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


def test_design_command_reports_conditions(capsys):
    """Remark 3.2 from the Section 3.4 bounds: b = 0.1613 satisfies (3.7)-(3.9), the printed 0.1614 does not."""
    bounds = ["design", "--theta-max", "22.918", "--phi-max", "25.011", "--thrust-max", "21.786"]
    assert main(bounds + ["--gains", "0.9", "0.8"]) == 0
    assert "all conditions hold" in capsys.readouterr().out
    assert main(bounds + ["--b", "0.1614", "--json"]) == 1
    report = json.loads(capsys.readouterr().out)
    failed = {c["name"] for c in report["conditions"] if not c["holds"]}
    assert "b bound" in failed and report["ok"] is False
    assert report["levels"]["level 2"]["M"][0] == pytest.approx(9.8 * math.sin(math.radians(22.918)), rel=1e-4)


def test_design_command_bad_input(capsys):
    assert main(["design", "--theta-max", "20", "--phi-max", "20", "--thrust-max", "20", "--levels", "3",
                 "--gains", "1", "2"]) == 2
    assert "3 levels need 3 gains" in capsys.readouterr().err
