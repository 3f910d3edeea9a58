"""A lean core with extras: what a feature that needs a missing extra says, what a checkout without its
dependencies says, and the one line while the FMU cache fills.

A missing package is simulated with ``sys.modules[name] = None``, which makes ``import name`` raise
ModuleNotFoundError exactly as for a package that is not installed; in a subprocess where the message must be
the last word (no traceback), in process where the exit code and the message are enough.
"""
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

import orchestrator
from orchestrator import extras
from orchestrator.cli import main

ROOT = Path(__file__).resolve().parent.parent
SCALAR = ROOT / "scenarios" / "validation" / "scalar_delay_stable.yaml"
HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
PROBE_SOURCE = ROOT / "tests" / "fmu_sources" / "probe_fmu.py"


def _project() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def _names(requirements: list[str]) -> set[str]:
    import re

    return {re.match(r"[A-Za-z0-9_.-]+(\[[^]]*\])?", r).group(0) for r in requirements}


def test_extras_table_matches_pyproject():
    project = _project()
    optional = project["optional-dependencies"]
    for module, (extra, dist) in extras.EXTRAS.items():
        assert dist in _names(optional[extra]), (module, extra)
    assert _names(project["dependencies"]) == set(extras.CORE.values())
    every = {"campaign", "remote", "hil", "frame"}
    assert {e for _, (e, _) in extras.EXTRAS.items()} == every
    assert optional["all"] == [f"quadrotor-cosim[{','.join(sorted(every, key=list(optional).index))}]"]
    assert "quadrotor-cosim[all]" in optional["test"]
    # the core is lean: none of the extras' packages
    assert not _names(project["dependencies"]) & {dist for _, dist in extras.EXTRAS.values()}


def _block(monkeypatch, *modules):
    for name in modules:
        monkeypatch.setitem(sys.modules, name, None)


def test_result_frame_without_pandas_names_the_frame_extra(monkeypatch):
    result = orchestrator.run(SCALAR, set={"stop_time": 0.5})
    _block(monkeypatch, "pandas")
    with pytest.raises(orchestrator.UserError) as exc:
        result.frame()
    assert isinstance(exc.value, ImportError)
    assert str(exc.value).startswith("Result.frame() needs pandas, ")
    assert "'frame' extra" in str(exc.value) and "pip install 'quadrotor-cosim[frame]'" in str(exc.value)
    assert str(exc.value).endswith("; without it, result.columns() gives the same columns as numpy arrays")


def test_result_frame_with_pandas():
    pytest.importorskip("pandas", reason="the test extra installs pandas")
    result = orchestrator.run(SCALAR, set={"stop_time": 0.5})
    frame = result.frame()
    assert frame.index.name == "time" and list(frame.columns) == result.labels


def test_serve_without_pyzmq_names_the_remote_extra(monkeypatch, tmp_path, capsys):
    _block(monkeypatch, "zmq", "zmq.auth")
    assert main(["serve", "--generate-keys", str(tmp_path / "keys")]) == 2
    err = capsys.readouterr().err
    assert "orchestrator serve: error: orchestrator serve --generate-keys needs pyzmq" in err
    assert "pip install 'quadrotor-cosim[remote]'" in err
    assert not (tmp_path / "keys").exists()
    assert main(["serve", "GainSum"]) == 2
    assert "pip install 'quadrotor-cosim[remote]'" in capsys.readouterr().err


def test_remote_component_without_pyzmq_is_bad_input(monkeypatch, write_scenario, tmp_path, capsys):
    path = write_scenario("""
stop_time: 1.0
base_step: 0.01
components:
  ramp: {fmu: SignalSource, parameters: {shape: ramp}}
  far: {remote: "tcp://127.0.0.1:5599"}
connections:
  - {from: ramp.y, to: "far.u[1]"}
""")
    _block(monkeypatch, "zmq")
    assert main(["run", str(path), "--out", str(tmp_path / "out"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "components.far.remote" in err and "a remote component needs pyzmq" in err
    assert "'remote' extra" in err


def test_campaign_scheduler_without_dask_names_the_campaign_extra(monkeypatch, tmp_path, capsys):
    _block(monkeypatch, "distributed")
    campaign = ROOT / "scenarios" / "campaigns" / "validation_scalar_delay.yaml"
    code = main(["campaign", "run", str(campaign), "--out", str(tmp_path / "c"), "--scheduler",
                 "tcp://127.0.0.1:8786", "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "campaign run --scheduler needs dask[distributed]" in err
    assert "pip install 'quadrotor-cosim[campaign]'" in err


def _python(code: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=cwd,
                          env=os.environ.copy(), timeout=300)


BLOCK_NUMPY = "import sys; sys.modules['numpy'] = None; "


def test_api_without_numpy_says_what_to_install(tmp_path):
    """A checkout used without installing its dependencies: one paragraph, no traceback."""
    r = _python(BLOCK_NUMPY + f"import orchestrator; orchestrator.run({str(SCALAR)!r})", tmp_path)
    assert r.returncode == 1
    assert "Traceback" not in r.stderr
    assert r.stderr.startswith("orchestrator: error: quadrotor-cosim needs numpy")
    assert "pip install ." in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_cli_without_numpy_says_what_to_install(tmp_path):
    r = _python(BLOCK_NUMPY + f"from orchestrator.cli import main; sys.exit(main(['run', {str(SCALAR)!r}]))",
                tmp_path)
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr
    assert r.stderr.startswith("orchestrator: error: quadrotor-cosim needs numpy")
    assert not (tmp_path / "results").exists()


def test_other_errors_keep_their_traceback(tmp_path):
    """The friendly hook is for our two errors only: anything else still prints its traceback."""
    r = _python(BLOCK_NUMPY + "import orchestrator\ntry:\n    orchestrator.run('x')\nexcept ImportError:\n    pass\n"
                "raise RuntimeError('boom')", tmp_path)
    assert r.returncode == 1 and "Traceback" in r.stderr and "RuntimeError: boom" in r.stderr


def test_a_run_needs_no_extra(tmp_path):
    """The core alone runs the hover and plots it (the fresh-machine command with pip install .)."""
    blocked = ["zmq", "dask", "distributed", "pymavlink", "pandas"]
    code = (f"import sys; sys.modules.update(dict.fromkeys({blocked!r})); from orchestrator.cli import main; "
            f"sys.exit(main(['run', {str(HOVER)!r}, '--set', 'stop_time=1', '--plot', '--no-progress', "
            f"'--out', 'hover']))")
    r = _python(code, tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "hover" / "thrust.png").is_file() and (tmp_path / "hover" / "plane_p1p2.png").is_file()


def test_building_fmus_says_so_once_and_not_when_the_cache_is_warm(tmp_path, monkeypatch, capsys):
    from orchestrator.fmi import build

    monkeypatch.setattr(build, "_announced", False)
    cache = tmp_path / "cache"
    first = build.build_fmu(PROBE_SOURCE, cache)
    second = build.build_fmu(PROBE_SOURCE, cache, force=True)
    assert first.rebuilt and second.rebuilt
    err = capsys.readouterr().err
    assert err.splitlines() == [f"building FMUs (first use, or their sources changed) into {cache} ..."]
    monkeypatch.setattr(build, "_announced", False)  # a new process, with the cache filled
    assert not build.build_fmu(PROBE_SOURCE, cache).rebuilt
    assert capsys.readouterr().err == ""


def test_a_local_campaign_needs_no_extra(tmp_path):
    """Only --scheduler needs the 'campaign' extra: local worker processes are the standard library's."""
    campaign = tmp_path / "margin.yaml"
    campaign.write_text(f"""
scenario: {ROOT / 'scenarios' / 'validation' / 'scalar_delay_stable.yaml'}
set: {{stop_time: 20.0}}
delay: {{links: [1], range: [0.0, 2.0], tolerance: 0.1}}
stability: {{signals: ["plant.x[1]"], diverge_above: 10.0, window: 5.0, bound: 1.0, growth: 1.0}}
""")
    code = (f"import sys; sys.modules.update(dict.fromkeys(['dask', 'distributed'])); "
            f"from orchestrator.cli import main; sys.exit(main(['campaign', 'run', {str(campaign)!r}, '--workers', "
            f"'2', '--no-progress', '--out', 'c']))")
    r = _python(code, tmp_path)
    assert r.returncode == 0, r.stderr
    import re

    margin = float(re.search(r"found, margin ([\d.]+) s", r.stdout).group(1))
    assert abs(margin - 2 * np.pi / (3 * np.sqrt(3))) <= 0.1  # (4.3)'s exact margin, within the tolerance
    assert (tmp_path / "c" / "report" / "margins.csv").is_file()


def test_the_mavlink_bridge_without_pymavlink_is_refused_before_the_run(monkeypatch, tmp_path, capsys):
    """Without the check, the bridge's initialization failed the run (exit 1) with the advice in its FMU log."""
    _block(monkeypatch, "pymavlink", "pymavlink.dialects", "pymavlink.dialects.v20")
    scenario = ROOT / "scenarios" / "hil" / "mavlink_hover.yaml"
    assert main(["run", str(scenario), "--out", str(tmp_path / "out"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "components.bridge.fmu: the MavlinkBridge FMU needs pymavlink" in err
    assert "pip install 'quadrotor-cosim[hil]'" in err
    assert not (tmp_path / "out").exists()  # refused before anything was written


def test_the_hil_peer_without_pymavlink_names_the_hil_extra(tmp_path):
    r = _python("import sys; sys.modules.update(dict.fromkeys(['pymavlink', 'pymavlink.dialects', "
                "'pymavlink.dialects.v20'])); from orchestrator.hil.peer import main; "
                "sys.exit(main(['--connect', 'tcp:127.0.0.1:4560']))", tmp_path)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "pip install 'quadrotor-cosim[hil]'" in r.stderr
