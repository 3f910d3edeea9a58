"""Hostile and absurd input: exit 2 with one paragraph naming the file and key, in bounded time and memory, and
nothing of the user's is ever deleted (issue 11, items 6, 7, 9, 10, 11)."""
import errno
import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from orchestrator.cli import main
from tests.helpers import CliProcess
from tests.test_scenario_errors import GOOD

BOUNDED_CLI = CliProcess(headroom=500 << 20)

BOMB = "\n".join([
    'a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]',
    *[f"{x}: &{x} [{','.join(['*' + p] * 9)}]" for p, x in zip("abcdefgh", "bcdefghi")],
]) + "\n"


def _bounded(args, tmp_path, cwd=None):
    """Run the CLI with RLIMIT_AS 500 MB and return (code, stderr). The memory limit is what shows that nothing
    was allocated: the refused sizes need gigabytes, so allocating them ends in a MemoryError, not in exit 2. A
    run that started the simulation instead never ends: the timeout is only a guard against that hang. One
    process runs the invocations of a test worker one after another (tests/helpers.py CliProcess)."""
    result = BOUNDED_CLI.run(args, cwd)
    return result.returncode, result.stderr


def _one_paragraph(err: str) -> None:
    assert "Traceback" not in err
    assert "\n\n" not in err.strip()


def test_yaml_alias_bomb_is_refused_in_bounded_memory(tmp_path):
    assert len(BOMB.encode()) < 400
    path = tmp_path / "bomb.yaml"
    path.write_text(BOMB)
    code, err = _bounded(["run", str(path), "--out", str(tmp_path / "out")], tmp_path)
    assert code == 2, err
    _one_paragraph(err)
    assert f"{path}:" in err and "expands to more than 100000 values (YAML aliases" in err
    assert not (tmp_path / "out").exists()


def test_yaml_alias_bomb_in_a_campaign_file(tmp_path):
    path = tmp_path / "bomb_campaign.yaml"
    path.write_text(BOMB)
    code, err = _bounded(["campaign", "run", str(path), "--out", str(tmp_path / "out")], tmp_path)
    assert code == 2, err
    _one_paragraph(err)
    assert "expands to more than 100000 values" in err
    assert not (tmp_path / "out").exists()


def test_yaml_alias_bomb_in_a_set_value(write_scenario, capsys):
    path = write_scenario(GOOD)
    bomb_value = "[" + ",".join(["&a" + " [1,2,3,4,5,6,7,8,9]"] + ["*a"] * 3) + "]"
    assert main(["run", str(path), "--out", str(path.parent / "o"), "--set", f"ctrl.K={bomb_value}"]) == 2
    _one_paragraph(capsys.readouterr().err)


@pytest.mark.parametrize("text, expected", [
    ("a: &a [*a]\n", "a YAML alias refers to a node that contains it"),
    ("x: " + "[" * 3000 + "]" * 3000 + "\n", "nested too deeply"),
    ("x: " + "[" * 150 + "]" * 150 + "\n", "nested more than 100 levels deep"),
    ("? [1, 2]\n: 3\n", "a mapping key must be a plain value"),
])
def test_pathological_yaml(write_scenario, capsys, text, expected):
    path = write_scenario(text)
    assert main(["run", str(path), "--out", str(path.parent / "o")]) == 2
    err = capsys.readouterr().err
    _one_paragraph(err)
    assert expected in err and str(path) in err


def test_non_utf8_scenario(write_scenario, capsys, tmp_path):
    path = tmp_path / "latin1.yaml"
    path.write_bytes(GOOD.replace("ctrl:", "ctrl:  # Régler").encode("latin-1"))
    assert main(["run", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    _one_paragraph(err)
    assert f"{path}:9: the scenario file is not UTF-8 text (byte 0xe9" in err


def test_huge_scenario_file_is_not_read(tmp_path, capsys):
    path = tmp_path / "huge.yaml"
    with open(path, "wb") as f:
        f.truncate(5 << 20)  # 5 MiB of zeros, sparse
    assert main(["run", str(path), "--out", str(tmp_path / "o")]) == 2
    assert "is too large for a scenario file (limit 4194304 bytes)" in capsys.readouterr().err


@pytest.mark.parametrize("edit, extra, expected", [
    (("stop_time: 1.0", "stop_time: 2.0e9"), (), "stop_time: stop_time - start_time = 2e+09 s at base_step "
                                                 "0.01 s is 2e+11 base steps; at most 1e+11"),
    ((), ("--set", "stop_time=1e400"), "stop_time: Input should be a finite number"),
    (("stop_time: 1.0", "stop_time: 1.0\nstart_time: -1.0e300"), (),
     "start_time: times near 1e+300 s are 1.49e+284 s apart in floating point, too coarse for base_step 0.01 s"),
    (("base_step: 0.01", "base_step: 1.0e-12"), ("--set", "stop_time=1.0e6"),
     "stop_time: times near 1e+06 s are 1.16e-10 s apart in floating point, too coarse for base_step 1e-12 s"),
    (("delay: 0.1", "delay: 1.0e9"), (), "connections[1].delay: delay 1e+09 s is 1e+11 base steps: the delay lines "
                                         "of 2 connected outputs would need"),
    (("delay: 0.1", "delay: .nan"), (), "connections[1].delay: Input should be a finite number"),
    (("stop_time: 1.0", "stop_time: 1.0e7"), (), "variables every 0.01 s over 1e+07 s is 1e+09 rows, about "),
])
def test_absurd_sizes_are_refused_before_anything_is_allocated(write_scenario, tmp_path, edit, extra, expected):
    text = GOOD.replace(*edit) if edit else GOOD
    path = write_scenario(text)
    code, err = _bounded(["run", str(path), "--out", str(tmp_path / "o"), *extra], tmp_path)
    assert code == 2, err
    _one_paragraph(err)
    assert expected in err
    assert not (tmp_path / "o").exists()  # refused before the results folder was made, let alone the run


@pytest.mark.parametrize("edit, expected", [
    (("{K: [[-2.0]]}", "{K: -2.0}"), "ctrl.K is a matrix parameter, 8 x 8 (K[1,1] .. K[8,8]); set it as a list of 8 "
                                     "rows of 8 numbers (K: [[...], ...]) or element by element (K[1,1]: ...)"),
    (("{K: [[-2.0]]}", "{c: 1.0}"), "ctrl.c is a vector parameter of 8 elements (c[1] .. c[8]); set it as a list of "
                                    "8 numbers"),
    (("{K: [[-2.0]]}", "{\"K[9,1]\": 1.0}"), "ctrl.K is a matrix parameter, 8 x 8: K[9,1] is out of range (K[1,1] "
                                             ".. K[8,8])"),
])
def test_vector_and_matrix_names_are_explained_not_suggested(write_scenario, capsys, edit, expected):
    path = write_scenario(GOOD.replace(*edit))
    assert main(["run", str(path), "--out", str(path.parent / "o")]) == 2
    err = capsys.readouterr().err
    _one_paragraph(err)
    assert expected in err
    assert "did you mean 'K'" not in err


def test_fmu_without_a_binary_for_this_platform(write_scenario, capsys, tmp_path, fmu_cache):
    from orchestrator.fmi.build import builtin_fmu_path

    src = builtin_fmu_path("GainSum")
    foreign = tmp_path / "windows_only.fmu"
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(foreign, "w") as zout:
        for item in zin.infolist():  # pythonfmu ships win64 and linux64 binaries: drop ours
            if not item.filename.startswith("binaries/linux64/"):
                zout.writestr(item.filename, zin.read(item))
    path = write_scenario(GOOD.replace("fmu: GainSum", f"fmu: {foreign}"))
    assert main(["run", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    _one_paragraph(err)
    assert "components.ctrl.fmu" in err
    assert "has no binary for this platform (binaries/linux64/GainSum.so is missing; it has binaries for win64)" in err


@pytest.mark.parametrize("out", ["/proc/qcs_results", "/sys/qcs_results", "/proc/self/status/x"])
def test_unwritable_output_folder(write_scenario, capsys, out):
    path = write_scenario(GOOD)
    assert main(["run", str(path), "--out", out]) == 2
    err = capsys.readouterr().err
    _one_paragraph(err)
    assert f"cannot use {out} as the results folder" in err


def test_force_never_follows_symlinks_nor_clears_foreign_folders(write_scenario, capsys, tmp_path):
    path = write_scenario(GOOD)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    precious = tmp_path / "precious"
    precious.mkdir()
    (precious / "thesis.tex").write_text("years of work")
    (out / "link").symlink_to(precious)
    capsys.readouterr()
    assert main(["run", str(path), "--out", str(out), "--force"]) == 2
    assert "holds entries orchestrator did not write (link)" in capsys.readouterr().err
    assert (precious / "thesis.tex").read_text() == "years of work" and (out / "link").is_symlink()
    # --out . --force in a project: no marker, nothing is touched
    project = tmp_path / "project"
    (project / ".git").mkdir(parents=True)
    (project / ".git" / "HEAD").write_text("ref: refs/heads/main\n")
    assert main(["run", str(path), "--out", str(project), "--force"]) == 2
    assert "was not written by orchestrator run" in capsys.readouterr().err
    assert (project / ".git" / "HEAD").exists()
    # a symlink as the results folder itself
    (tmp_path / "alias").symlink_to(out)
    assert main(["run", str(path), "--out", str(tmp_path / "alias"), "--force"]) == 2
    assert "is a symbolic link" in capsys.readouterr().err


def test_disk_full_during_a_run_is_a_clean_failure(write_scenario, capsys, tmp_path, monkeypatch):
    """A full disk while the CSV streams: exit 1 with "No space left on device"; the disk took half of the last
    block, which is cut back, so the CSV keeps whole rows."""
    from orchestrator.engine import results

    budget = {"left": 60_000}

    def write(fd, data):
        if budget["left"] <= 0:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        n = min(len(data), budget["left"], max(1, len(data) // 2))
        budget["left"] -= n
        return os.write(fd, bytes(data[:n]))

    monkeypatch.setattr(results.CsvSink, "_write_fd", staticmethod(write))
    monkeypatch.setattr(results.CsvSink, "write", _small_blocks(results.CsvSink.write))
    path = write_scenario(GOOD.replace("stop_time: 1.0", "stop_time: 100.0"))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert "failed: writing the results failed: No space left on device" in err
    assert "Traceback" not in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"]["status"] == "failed"
    assert (out / "timeseries.csv").read_bytes().endswith(b"\n")
    labels, rows = results.read_series(out)
    assert 0 < len(rows) < 10001 and rows[-1, 0] == pytest.approx(0.01 * (len(rows) - 1))
    assert (out / "timeseries.csv").stat().st_size < 60_000


def _small_blocks(write):
    def wrapper(self, rows):  # hand rows on in blocks of 50, as a long run would, to reach the limit mid-run
        for i in range(0, len(rows), 50):
            write(self, rows[i: i + 50])
    return wrapper


HOVER = Path(__file__).resolve().parent.parent / "scenarios" / "chapter3" / "section_3_4_hover.yaml"


@pytest.mark.parametrize("override, expected", [
    ("plant.arm_length=0", "components.plant.parameters.arm_length: arm_length = 0 m must be above 0 m"),
    ("outer.k1=[-1, 0.9, 0.9]", "components.outer.parameters.k1: k1[1] = -1 must be above 0 (innermost gain"),
    ("outer.saturation=smoth", "components.outer.parameters.saturation: saturation = 'smoth' is not one of smooth, "
                               "hard (did you mean 'smooth'?)"),
    ("plant.J=[0.0152, 0.0, 0.0281]", "components.plant.parameters.J: J[2] = 0 kg.m2 must be above 0 kg.m2"),
])
def test_parameter_values_outside_declared_bounds_are_refused_before_instantiation(capsys, tmp_path, override,
                                                                                    expected):
    assert main(["run", str(HOVER), "--out", str(tmp_path / "o"), "--set", override]) == 2
    err = capsys.readouterr().err
    _one_paragraph(err)
    assert expected in err and str(HOVER) in err
    assert not (tmp_path / "o").exists()  # refused before the results folder was made


def test_integer_parameter_bounds(write_scenario, capsys):
    path = write_scenario(GOOD.replace("fmu: GainSum\n    parameters: {K: [[-2.0]]}",
                                       "fmu: GainSum\n    parameters: {K: [[-2.0]], ny: -1}"))
    assert main(["run", str(path), "--out", str(path.parent / "o")]) == 2
    err = capsys.readouterr().err
    _one_paragraph(err)
    assert "components.ctrl.parameters.ny: ny = -1 is below its minimum 1" in err


def test_non_utf8_campaign_and_campaign_scenario(tmp_path, capsys):
    campaign = tmp_path / "camp.yaml"
    campaign.write_bytes("name: x  # é\n".encode("latin-1"))
    assert main(["campaign", "run", str(campaign), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    _one_paragraph(err)
    assert f"{campaign}:1: the campaign file is not UTF-8 text (byte 0xe9" in err
    scenario = tmp_path / "scen.yaml"
    scenario.write_bytes(GOOD.replace("ctrl:", "ctrl:  # é").encode("latin-1"))
    campaign.write_text('scenario: scen.yaml\ndelay: {links: [1], range: [0.0, 1.0], tolerance: 0.1}\nstability: {signals: '
                        '["plant.y[1]"], diverge_above: 2.0, window: 1.0, bound: 0.5}\n')
    assert main(["campaign", "run", str(campaign), "--out", str(tmp_path / "o2")]) == 2
    err = capsys.readouterr().err
    _one_paragraph(err)
    assert "scen.yaml:9: the scenario file is not UTF-8 text" in err
