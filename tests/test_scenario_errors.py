"""Bad input gives one clear paragraph naming the file, key and expectation; exit code 2; no traceback."""
import pytest

from orchestrator.cli import main
from tests.helpers import run_cli

GOOD = """
stop_time: 1.0
base_step: 0.01
components:
  plant:
    fmu: LinearStateSpace
    direct_feedthrough: false
    parameters: {A: [[-1.0]], B: [[1.0]], C: [[1.0]], x0: [1.0]}
  ctrl:
    fmu: GainSum
    parameters: {K: [[-2.0]]}
connections:
  - from: plant.y[1]
    to: ctrl.u[1]
  - from: ctrl.y[1]
    to: plant.u[1]
    delay: 0.1
"""


def _error(write_scenario, capsys, text, *extra):
    path = write_scenario(text)
    code = main(["run", str(path), "--out", str(path.parent / "out"), *extra])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err
    assert str(path) in err or "--set" in err
    return err


def test_good_scenario_runs(write_scenario, capsys):
    path = write_scenario(GOOD)
    assert main(["run", str(path), "--out", str(path.parent / "out")]) == 0


@pytest.mark.parametrize("old,new,expected", [
    ("to: ctrl.u[1]", "to: ctrll.u[1]", "no component 'ctrll' (did you mean 'ctrl'?)"),
    ("from: plant.y[1]", "from: plant.yy[1]", "has no output variable 'yy[1]'"),
    ("to: ctrl.u[1]", "to: ctrl.y[1]", "ctrl.y[1] is a output variable; expected input"),
    ("{K: [[-2.0]]}", "{KK: [[-2.0]]}", "has no variable 'KK[1,1]' (did you mean 'K'"),
    ("{K: [[-2.0]]}", "{K: [[abc]]}", "expected a number for Real variable 'K[1,1]', got 'abc'"),
    ("base_step: 0.01", "base_step: fast", "base_step: Input should be a valid number"),
    ("stop_time: 1.0\n", "", "stop_time: required key is missing"),
    ("fmu: GainSum", "fmu: GainSun", "'GainSun' is neither a built-in FMU (did you mean 'GainSum' or 'GainSumC'?)"),
    ("fmu: GainSum", "fmu: missing/controller.fmu", "nor an existing file"),
    ("    delay: 0.1", "    delay: 0.105", "delay 0.105 s is not a multiple of the receiving component 'ctrl"),
    ("    delay: 0.1", "    delay: -0.1", "delay: Input should be greater than or equal to 0"),
    ("    delay: 0.1", "    dealy: 0.1", "unknown key (did you mean 'delay'?)"),
    ("base_step: 0.01", "base_step: 0.01\nalgorithm: seidel", "algorithm: Input should be 'gauss-seidel' or 'jacobi'"),
    ("direct_feedthrough: false", "step: 0.015", "step 0.015 s is not a positive multiple of base_step"),
    ("stop_time: 1.0", "stop_time: 1.005", "is not a multiple of base_step"),
    ("components:", "componets:", "componets: unknown key (did you mean 'components'"),
])
def test_bad_scenario_messages(write_scenario, capsys, old, new, expected):
    text = GOOD.replace(old, new, 1)
    assert text != GOOD
    if old.startswith("    delay: 0.1") and "0.105" in new:
        text = text.replace("  - from: ctrl.y[1]\n    to: plant.u[1]", "  - from: plant.y[1]\n    to: ctrl.u[1]", 1)
        text = text.replace("  - from: plant.y[1]\n    to: ctrl.u[1]\n  - from: plant.y[1]",
                            "  - from: ctrl.y[1]\n    to: plant.u[1]\n  - from: plant.y[1]", 1)
    err = _error(write_scenario, capsys, text)
    assert expected in err


def test_error_names_the_line(write_scenario, capsys):
    err = _error(write_scenario, capsys, GOOD.replace("to: ctrl.u[1]", "to: ctrll.u[1]"))
    line = GOOD.splitlines().index("    to: ctrl.u[1]") + 1
    assert f".yaml:{line}: connections[0].to:" in err


def test_algebraic_loop_is_named(write_scenario, capsys):
    text = GOOD.replace("    direct_feedthrough: false\n", "").replace("    delay: 0.1\n", "")
    err = _error(write_scenario, capsys, text)
    assert "algebraic loop: plant.y[1] -> ctrl.u[1] -> ctrl.y[1] -> plant.u[1]" in err
    # with a delay on one link the same loop is fine
    path = write_scenario(GOOD.replace("    direct_feedthrough: false\n", ""))
    assert main(["run", str(path), "--out", str(path.parent / "ok")]) == 0


def test_duplicate_key(write_scenario, capsys):
    err = _error(write_scenario, capsys, GOOD.replace("base_step: 0.01", "base_step: 0.01\nbase_step: 0.02"))
    assert "base_step: key given twice" in err


def test_input_driven_twice(write_scenario, capsys):
    err = _error(write_scenario, capsys, GOOD + "  - {from: \"plant.y[1]\", to: \"plant.u[1]\", delay: 0.2}\n")
    assert "input plant.u[1] is already driven by ctrl.y[1]" in err


def test_vector_length_mismatch(write_scenario, capsys):
    err = _error(write_scenario, capsys, GOOD + "  - {from: plant.x, to: \"ctrl.u[1]\"}\n")
    assert "has 8 element(s) but ctrl.u[1] has 1" in err


def test_bad_yaml(write_scenario, capsys):
    err = _error(write_scenario, capsys, "stop_time: [1.0\n")
    assert "not valid YAML" in err


def test_bad_set_override(write_scenario, capsys):
    err = _error(write_scenario, capsys, GOOD, "--set", "ctrll.K=[[1.0]]")
    assert "no component 'ctrll' (did you mean 'ctrl'?)" in err
    err = _error(write_scenario, capsys, GOOD, "--set", "nonsense")
    assert "expected COMPONENT.NAME=VALUE" in err
    err = _error(write_scenario, capsys, GOOD, "--set", "stop_tme=3")
    assert "'stop_tme' is not a top-level key" in err and "did you mean 'stop_time'" in err
    err = _error(write_scenario, capsys, GOOD, "--set", "stop_time=soon")
    assert "stop_time: Input should be a valid number" in err


def test_set_override_applies(write_scenario, tmp_path):
    from orchestrator.engine.simulation import run_scenario

    path = write_scenario(GOOD)
    base = run_scenario(path, write=False)
    changed = run_scenario(path, write=False, overrides=["ctrl.K=[[-0.5]]"])
    assert changed.column("ctrl.y[1]")[0] == pytest.approx(-0.5)
    assert base.column("ctrl.y[1]")[0] == pytest.approx(-2.0)
    assert changed.summary["scenario"]["sha256"] != base.summary["scenario"]["sha256"]
    short = run_scenario(path, write=False, overrides=["stop_time=0.5"])
    assert short.time[-1] == pytest.approx(0.5)


def test_missing_scenario_and_bad_flag_from_a_real_process(tmp_path):
    res = run_cli("run", str(tmp_path / "nope.yaml"))
    assert res.returncode == 2
    assert "scenario file" in res.stderr and "does not exist" in res.stderr
    assert "Traceback" not in res.stderr
    res = run_cli("run", "--frobnicate")
    assert res.returncode == 2 and "Traceback" not in res.stderr


def test_not_an_fmu(write_scenario, capsys, tmp_path):
    fake = tmp_path / "fake.fmu"
    fake.write_text("not a zip")
    err = _error(write_scenario, capsys, GOOD.replace("fmu: GainSum", f"fmu: {fake}"))
    assert "components.ctrl.fmu" in err and "is not a readable FMU" in err
