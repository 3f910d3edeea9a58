"""FMU loading limits, fmpy's validation on load, signals to campaigns, an orphaned simulation process and the
Python FMUs' binary on a foreign machine (issue 19).

Archives are built in tmp_path: the size limits are module constants (orchestrator.fmi.fmu) lowered here, or the zip
directory is made to lie, so nothing large is ever written to disk.
"""
import io
import os
import signal
import struct
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import pytest

from tests.conftest import ROOT
from tests.helpers import stored_runs

SCALAR = ROOT / "scenarios" / "validation" / "scalar_delay_stable.yaml"


# ------------------------------------------------------------------------------------------ archive limits
def fmu_with(source: Path, target: Path, extra: dict[str, bytes] = (), infos=()) -> Path:
    """A copy of the FMU ``source`` with ``extra`` members (name -> bytes, deflated) and raw ZipInfo members."""
    with zipfile.ZipFile(source) as src, zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            dst.writestr(item, src.read(item))
        for name, data in dict(extra).items():
            dst.writestr(name, data)
        for info, data in infos:
            dst.writestr(info, data)
    return target


def lie_about_size(fmu: Path, member: str, declared: int) -> None:
    """Make the local header and the zip directory of ``member`` declare ``declared`` uncompressed bytes."""
    data = bytearray(fmu.read_bytes())
    name = member.encode()
    for signature, size_at, name_at in ((b"PK\x03\x04", 22, 30), (b"PK\x01\x02", 24, 46)):
        at = data.find(signature)
        while at >= 0 and data[at + name_at: at + name_at + len(name)] != name:
            at = data.find(signature, at + 1)
        assert at >= 0, (member, signature)
        struct.pack_into("<I", data, at + size_at, declared)
    fmu.write_bytes(bytes(data))


def load_error(path: Path) -> str:
    from orchestrator.errors import UserError
    from orchestrator.fmi.fmu import load_model

    with pytest.raises(UserError) as info:
        load_model(path).extract()
    text = str(info.value)
    assert str(path) in text and "\n" not in text, text
    return text


@pytest.fixture
def no_extractions_left(monkeypatch, tmp_path):
    """A fresh extraction folder of this process, under tmp_path: what a refused FMU left there can be seen."""
    import tempfile

    from orchestrator.fmi import fmu

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    monkeypatch.setattr(fmu, "_extract_root", None)
    monkeypatch.setattr(fmu, "_extracted", {})
    return tmp_path / "tmp"


def extracted_bytes(folder: Path) -> int:
    return sum(p.stat().st_size for p in folder.rglob("*") if p.is_file())


def test_a_zip_bomb_member_is_refused_by_the_zip_directory(probe_fmu, tmp_path, monkeypatch, no_extractions_left):
    """A member of 2 MiB + 1 of zeros (a few kB in the FMU) under a per-member limit of 2 MiB: refused on load,
    nothing extracted; at the limit itself it loads."""
    from orchestrator.fmi import fmu

    monkeypatch.setattr(fmu, "MAX_MEMBER_BYTES", 2 << 20)
    bomb = fmu_with(probe_fmu, tmp_path / "bomb.fmu", {"resources/zeros.bin": bytes((2 << 20) + 1)})
    assert bomb.stat().st_size < probe_fmu.stat().st_size + (64 << 10)
    text = load_error(bomb)
    assert "'resources/zeros.bin' is 2097153 bytes uncompressed" in text and "limit of 2 MiB per file" in text
    assert extracted_bytes(no_extractions_left) == 0
    fine = fmu_with(probe_fmu, tmp_path / "fine.fmu", {"resources/zeros.bin": bytes(2 << 20)})
    assert (fmu.load_model(fine).extract() / "resources" / "zeros.bin").stat().st_size == 2 << 20


def test_the_total_size_and_the_number_of_members_are_capped(probe_fmu, tmp_path, monkeypatch):
    from orchestrator.fmi import fmu

    monkeypatch.setattr(fmu, "MAX_ARCHIVE_BYTES", 1 << 20)
    members = len(zipfile.ZipFile(probe_fmu).infolist())
    total = fmu_with(probe_fmu, tmp_path / "total.fmu", {f"resources/part{i}.bin": bytes(300 << 10) for i in range(4)})
    assert "more than the limit of 1 MiB (orchestrator.fmi.fmu.MAX_ARCHIVE_BYTES)" in load_error(total)
    monkeypatch.setattr(fmu, "MAX_ARCHIVE_BYTES", 4 << 30)
    monkeypatch.setattr(fmu, "MAX_ARCHIVE_MEMBERS", members + 5)
    many = fmu_with(probe_fmu, tmp_path / "many.fmu", {f"resources/{i}.txt": b"x" for i in range(6)})
    assert f"holds {members + 6} files, more than the {members + 5}" in load_error(many)


def test_a_size_that_the_zip_directory_hides_is_caught_while_extracting(probe_fmu, tmp_path, no_extractions_left):
    """The directory (and the local header) say 10 bytes; the member inflates to 1 MiB: the extraction stops
    with the FMU's name, and no partial folder is left to be reused."""
    lying = fmu_with(probe_fmu, tmp_path / "lying.fmu", {"resources/zeros.bin": bytes(1 << 20)})
    lie_about_size(lying, "resources/zeros.bin", 10)
    text = load_error(lying)
    assert "cannot be extracted" in text or "holds more than its zip directory says" in text, text
    assert extracted_bytes(no_extractions_left) == 0


def test_a_huge_model_description_is_refused_before_it_is_read(probe_fmu, tmp_path, monkeypatch):
    from orchestrator.fmi import fmu

    xml = zipfile.ZipFile(probe_fmu).read("modelDescription.xml")
    monkeypatch.setattr(fmu, "MAX_MODEL_DESCRIPTION_BYTES", len(xml) + 100)
    padded = xml.replace(b"</fmiModelDescription>", b"<!--" + b" " * 200 + b"-->\n</fmiModelDescription>")
    huge = tmp_path / "huge.fmu"
    with zipfile.ZipFile(probe_fmu) as src, zipfile.ZipFile(huge, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            dst.writestr(item, padded if item.filename == "modelDescription.xml" else src.read(item))
    assert f"its modelDescription.xml is larger than the limit of {len(xml) + 100} bytes" in load_error(huge)
    lie_about_size(huge, "modelDescription.xml", len(xml))  # within the limit by its headers
    assert "is not a readable FMU" in load_error(huge)
    assert fmu.load_model(probe_fmu).model_identifier  # the real one is within the limit


@pytest.mark.parametrize("name,expected", [
    ("../outside.txt", "would be written outside its folder"),
    ("/etc/qcs_absolute.txt", "would be written outside its folder"),
    ("resources/../../outside.txt", "would be written outside its folder"),
    ("C:/windows.txt", "would be written outside its folder"),
    ("resources/link", "is a symbolic link"),
])
def test_traversal_and_links_are_refused(probe_fmu, tmp_path, no_extractions_left, name, expected):
    info = zipfile.ZipInfo(name)
    if name.endswith("link"):
        info.external_attr = (0o120777 << 16)  # S_IFLNK: a symbolic link to /etc/passwd
    bad = fmu_with(probe_fmu, tmp_path / "bad.fmu", infos=[(info, b"/etc/passwd")])
    text = load_error(bad)
    assert f"member {name!r} {expected}" in text, text
    assert extracted_bytes(no_extractions_left) == 0
    assert not (tmp_path / "outside.txt").exists()


def test_the_cli_refuses_a_zip_bomb_in_one_paragraph_exit_2(probe_fmu, tmp_path, monkeypatch, capsys):
    from orchestrator.fmi import fmu
    from orchestrator.cli import main

    monkeypatch.setattr(fmu, "MAX_MEMBER_BYTES", 1 << 20)
    bomb = fmu_with(probe_fmu, tmp_path / "bomb.fmu", {"resources/zeros.bin": bytes(3 << 20)})
    scenario = tmp_path / "bomb.yaml"
    scenario.write_text(SCALAR.read_text().replace("fmu: GainSum", f"fmu: {bomb}"))
    assert main(["run", str(scenario), "--out", str(tmp_path / "out"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("orchestrator run: error: ") and err.count("\n") == 1, err
    assert str(bomb) in err and "limit of 1 MiB per file" in err and "Traceback" not in err


def test_ssp_archives_share_the_limits(tmp_path, monkeypatch):
    from orchestrator.fmi import fmu
    from orchestrator.errors import UserError
    from orchestrator.exchange.ssp_import import ssp_scenario

    monkeypatch.setattr(fmu, "MAX_MEMBER_BYTES", 1 << 20)
    ssp = tmp_path / "bomb.ssp"
    with zipfile.ZipFile(ssp, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", "<x/>")
        z.writestr("resources/zeros.bin", bytes((1 << 20) + 1))
    with pytest.raises(UserError, match=r"bomb\.ssp: the SSP archive member 'resources/zeros.bin' is 1048577 bytes"):
        ssp_scenario(ssp)


# ------------------------------------------------------------------------------------------ fmpy's validation
MODEL_DESCRIPTION = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="HandMade" guid="{{8c4e810f-3df3-4a00-8276-176fa3c9f000}}"
    variableNamingConvention="structured" generationTool="tests/test_host_hardening.py">
  <CoSimulation modelIdentifier="HandMade"/>
  {units}
  <ModelVariables>
    <ScalarVariable name="count" valueReference="0" causality="output" variability="{variability}">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="height" valueReference="1" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1"/><Unknown index="2"/></Outputs>
    <InitialUnknowns><Unknown index="1"/><Unknown index="2"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"""
UNITS = '<UnitDefinitions><Unit name="m"><BaseUnit m="1"/></Unit></UnitDefinitions>'


def hand_made_fmu(path: Path, variability: str = "discrete", units: str = UNITS) -> Path:
    """An FMU of a model description alone (and an empty binary for this platform: enough to load it)."""
    import fmpy

    with zipfile.ZipFile(path, "w") as z:
        z.writestr("modelDescription.xml", MODEL_DESCRIPTION.format(variability=variability, units=units))
        z.writestr(f"binaries/{fmpy.platform}/HandMade{fmpy.sharedLibraryExtension}", b"")
    return path


def test_an_fmu_fmpy_refuses_is_refused_with_fmpys_problems(tmp_path):
    from fmpy.validation import validate_fmu

    from orchestrator.fmi.fmu import load_model

    good = load_model(hand_made_fmu(tmp_path / "good.fmu"))
    assert good.notes == [] and good.variables["count"].variability == "discrete"
    bad = hand_made_fmu(tmp_path / "bad.fmu", variability="continuous")
    expected = validate_fmu(str(bad))
    assert len(expected) == 1 and "must have variability" in expected[0]
    text = load_error(bad)
    assert "fmpy's validation (fmpy.validation) finds 1 problem(s)" in text and expected[0].rstrip(".") in text


def test_a_harmless_problem_is_a_note_and_the_run_shows_it(tmp_path):
    from fmpy.validation import validate_fmu

    from orchestrator.fmi.fmu import load_model

    undefined_unit = hand_made_fmu(tmp_path / "unit.fmu", units="")
    problems = validate_fmu(str(undefined_unit))
    assert problems == ['The unit "m" of variable "height" (line 10) is not defined.']
    model = load_model(undefined_unit)
    assert model.notes == [f"{undefined_unit}: {problems[0]} (fmpy's validation; harmless for co-simulation)"]


def test_the_cli_refuses_an_invalid_fmu_exit_2(tmp_path):
    from tests.helpers import run_cli

    bad = hand_made_fmu(tmp_path / "bad.fmu", variability="continuous")
    scenario = tmp_path / "bad.yaml"
    scenario.write_text(SCALAR.read_text().replace("fmu: GainSum", f"fmu: {bad}"))
    res = run_cli("run", str(scenario), "--out", str(tmp_path / "out"), "--no-progress")
    assert res.returncode == 2, res.stderr
    assert res.stderr.startswith("orchestrator run: error: ") and res.stderr.count("\n") == 1, res.stderr
    assert str(bad) in res.stderr and 'The variable "count"' in res.stderr
    assert not (tmp_path / "out").exists()


# ------------------------------------------------------------------------------------------ an orphaned simulation
def wait_for(condition, what: str, deadline_s: float = 120.0, proc=None):
    """Poll ``condition`` until it is true (a generous deadline: the machine may be loaded)."""
    deadline = time.monotonic() + deadline_s
    while not condition():
        if proc is not None and proc.poll() is not None:
            raise AssertionError(f"the process ended (rc {proc.returncode}) before {what}: {proc.communicate()}")
        if time.monotonic() > deadline:
            raise AssertionError(f"no {what} within {deadline_s:g} s")
        time.sleep(0.05)


def children_of(pid: int) -> list[int]:
    """The processes ``pid`` started, from any of its threads (Linux lists them per thread)."""
    found = []
    for task in Path(f"/proc/{pid}/task").glob("*/children"):
        try:
            found += [int(c) for c in task.read_text().split()]
        except OSError:  # the thread or the process ended meanwhile
            pass
    return found


def signal_when(proc, ready, what: str, *signals):
    """Send ``signals`` to ``proc`` (our own process) once ``ready()`` returns something true; return that, and
    what the process wrote once it and every process holding its pipes ended."""
    found = []
    try:
        wait_for(lambda: found.append(ready()) or found[-1], what, proc=proc)
        for sig in signals:
            proc.send_signal(sig)
        stdout, stderr = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return found[-1], stdout, stderr


def ignoring(signals):
    """A preexec_fn: start with ``signals`` ignored, as nohup or a shell starting a background job does."""
    def ignore():
        for sig in signals:
            signal.signal(sig, signal.SIG_IGN)

    return ignore


def start_long_run(tmp_path: Path, out: Path, ignore=()):
    """`orchestrator run` of the scalar loop over 10^6 s (10^8 steps): still running whenever a test acts."""
    scenario = tmp_path / "long.yaml"
    scenario.write_text(SCALAR.read_text().replace("stop_time: 40.0", "stop_time: 1000000.0")
                        .replace("interval: 0.01", "interval: 100.0"))
    return subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "run", str(scenario), "--out", str(out),
                             "--no-progress"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=os.environ.copy(), cwd=ROOT, preexec_fn=ignoring(ignore))


@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="needs /proc to find the simulation process")
def test_after_kill_9_of_run_the_simulation_ends_quietly_and_keeps_its_results(tmp_path):
    """kill -9 of `orchestrator run` while it simulates: its simulation process stops as after SIGTERM, writes
    summary.json (interrupted) and the CSV, and ends without a traceback (it used to print BrokenPipeError when it
    handed its result to the dead watcher)."""
    import json

    out = tmp_path / "out"
    proc = start_long_run(tmp_path, out)
    # the simulation process holds the pipes it inherited: they reach EOF when it has ended
    (child,), _, stderr = signal_when(proc, lambda: (out / "timeseries.csv").is_file() and children_of(proc.pid),
                                      "simulation process", signal.SIGKILL)
    assert proc.returncode == -signal.SIGKILL
    assert "Traceback" not in stderr and "BrokenPipeError" not in stderr, stderr
    wait_for(lambda: not Path(f"/proc/{child}").exists() or "Z" in Path(f"/proc/{child}/stat").read_text().split()[2],
             "end of the simulation process")
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"]["status"] == "interrupted", summary["outcome"]
    assert "SIGTERM" in summary["outcome"]["reason"]
    rows = (out / "timeseries.csv").read_text().splitlines()
    assert rows[0].startswith("time") and len(rows) >= 2
    assert not (out / ".faulthandler.log").exists()  # the fault log nobody is left to read


# ------------------------------------------------------------------------------------------ signals to campaigns


@pytest.fixture(scope="module")
def hanging_campaign(fmu_cache, tmp_path_factory):
    """A healthy variation that stores runs one after the other, beside one whose run hangs (until run_timeout,
    600 s): the campaign is still running whenever a test signals it."""
    from orchestrator.fmi.build import build_fmu
    from tests.helpers import scalar_loop_with
    from tests.test_campaign_hardening import MISBEHAVING_SOURCE, write_campaign

    folder = tmp_path_factory.mktemp("signalled")
    scenario = folder / "loop.yaml"
    scenario.write_text(scalar_loop_with(SCALAR.read_text(), "odd", build_fmu(MISBEHAVING_SOURCE).path))
    return write_campaign(folder, scenario, {"hang": {"at": 3.0, "how": "sleep"}, "healthy": {"at": -1.0}},
                          run_timeout=600)


def descendants(pid: int) -> list[int]:
    found = []
    for child in children_of(pid):
        found += [child] + descendants(child)
    return found


def gone(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] == "Z"
    except OSError:
        return True


def start_campaign(campaign: Path, out: Path, ignore=()):
    return subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "campaign", "run", str(campaign), "--out",
                             str(out), "--workers", "2", "--no-progress"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=os.environ.copy(), cwd=ROOT,
                            preexec_fn=ignoring(ignore))


def signal_when_stored(proc, out: Path, *signals, at_least: int = 1):
    """Send ``signals`` once the store holds ``at_least`` runs; (stdout, stderr, the processes it had then)."""
    family, stdout, stderr = signal_when(proc, lambda: stored_runs(out) >= at_least and descendants(proc.pid),
                                         f"{at_least} stored run(s)", *signals)
    assert len(family) >= 3, family  # the workers, and the simulation process of the run stored
    return stdout, stderr, family


def check_store(out: Path) -> int:
    import sqlite3

    conn = sqlite3.connect(f"file:{out / 'campaign.sqlite'}?mode=ro", uri=True)
    try:
        assert conn.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
        assert conn.execute("SELECT outcome FROM sessions ORDER BY id DESC").fetchone()[0] == "interrupted"
        return conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
    finally:
        conn.close()


@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="needs /proc to see the worker processes")
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT], ids=lambda s: s.name)
def test_a_signal_stops_a_campaign_cleanly_and_it_resumes(hanging_campaign, tmp_path, sig):
    """SIGTERM and SIGHUP used to kill the campaign without a word: now, like SIGINT and like `orchestrator run`,
    one line naming the signal, the workers and their simulation processes ended, the store consistent, exit
    128 + signal; the same command resumes it. The resume is checked after SIGTERM only: what it reads, a store
    whose last session is `interrupted`, is checked after each signal, and does not say which signal it was."""
    out = tmp_path / "out"
    stdout, stderr, family = signal_when_stored(start_campaign(hanging_campaign, out), out, sig)
    assert "Traceback" not in stderr, stderr
    stored = check_store(out)
    lines = [line for line in stdout.splitlines() if line.startswith("interrupted")]
    assert lines == [f"interrupted by {sig.name}: {stored} new run(s) stored; run the same command again to "
                     f"resume"], stdout
    wait_for(lambda: all(gone(p) for p in family), "end of every worker and simulation process")
    if sig != signal.SIGTERM:
        return
    proc = start_campaign(hanging_campaign, out)
    said = []  # "resuming ...", then "hardening: 2 variation(s) on ...": the campaign loop runs
    _, stdout, stderr = signal_when(proc, lambda: said.append(proc.stdout.readline()) or len(said) >= 2,
                                    "the campaign running again", signal.SIGTERM)
    assert said[0].startswith(f"resuming hardening in {out}: {stored} runs stored"), said
    assert proc.returncode == 128 + signal.SIGTERM, stderr
    assert check_store(out) >= stored


def test_a_campaign_started_with_sigint_and_sighup_ignored_keeps_ignoring_them(hanging_campaign, tmp_path):
    """Inherited as ignored (nohup, a background job), SIGINT and SIGHUP stay ignored, as in `orchestrator run`;
    SIGTERM, sent after them, is the one that stops it."""
    out = tmp_path / "out"
    proc = start_campaign(hanging_campaign, out, ignore=(signal.SIGINT, signal.SIGHUP))
    stdout, stderr, _ = signal_when_stored(proc, out, signal.SIGINT, signal.SIGHUP, signal.SIGTERM)
    assert proc.returncode == 128 + signal.SIGTERM, stdout + stderr
    assert "interrupted by SIGTERM: " in stdout and "Traceback" not in stderr


def test_orchestrator_run_started_with_sigint_ignored_keeps_ignoring_it(tmp_path):
    out = tmp_path / "out"
    proc = start_long_run(tmp_path, out, ignore=(signal.SIGINT,))
    _, _, stderr = signal_when(proc, lambda: (out / "timeseries.csv").is_file() and children_of(proc.pid),
                               "simulation process", signal.SIGINT, signal.SIGTERM)
    assert proc.returncode == 143, stderr
    assert "orchestrator run: interrupted by SIGTERM" in stderr


# ------------------------------------------------------------------------------------------ a foreign machine
FOREIGN_HOST = r"""
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...)
{
    (void)env, (void)category;
    printf("LOGGED %s %d %s\n", instance, (int)status, message);
}

int main(int argc, char **argv) /* binary guid resource-uri with-logger: instantiate with loggingOn = false */
{
    if (argc != 5) return 2;
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) return 2;
    fmi2InstantiateTYPE *instantiate = (fmi2InstantiateTYPE *)dlsym(lib, "fmi2Instantiate");
    fmi2CallbackFunctions callbacks = {atoi(argv[4]) ? logger : NULL, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("foreign", fmi2CoSimulation, argv[2], argv[3], &callbacks, fmi2False, fmi2False);
    printf("instance %s\n", c ? "made" : "NULL");
    return c ? 0 : 3;
}
"""


def test_a_python_fmu_that_cannot_start_says_why_with_logging_off(tmp_path):
    """A C host on a machine where the build's Python is gone and the Python found lacks a working numpy (a
    numpy that fails to import comes first on PYTHONPATH): fmi2Instantiate returns NULL and, with loggingOn
    false (fmpy's default), the host's logger still gets the ImportError and what the FMU needs; without a logger
    the message goes to stderr."""
    import shutil
    import sysconfig

    import fmpy

    from orchestrator.fmi.build import builtin_fmu_path
    from orchestrator.fmi.fmu import load_model

    gcc = shutil.which("gcc")
    libdir = sysconfig.get_config_var("LIBDIR")
    soname = sysconfig.get_config_var("INSTSONAME")
    if gcc is None or not (Path(libdir or "/") / (soname or "-")).is_file():
        pytest.skip("needs gcc and a shared libpython to embed")
    (tmp_path / "host.c").write_text(FOREIGN_HOST)
    host = tmp_path / "host"
    subprocess.run([gcc, "-O1", "-Wall", "-Werror", str(tmp_path / "host.c"), "-o", str(host), "-I",
                    str(Path(fmpy.__file__).parent / "c-code"), "-ldl"], check=True, capture_output=True)
    fmu = builtin_fmu_path("LinearStateSpace")
    model = load_model(fmu)
    unzipped = tmp_path / "fmu"
    with zipfile.ZipFile(fmu) as z:
        z.extractall(unzipped)
    version = f"{sys.version_info.major}.{sys.version_info.minor}"
    (unzipped / "resources" / "qcs_python.txt").write_text(
        f"version={version}\nexecutable=/nonexistent/bin/python\nlibpython=/nonexistent/lib/libpython3.so\n"
        "site=/nonexistent/site-packages\n")
    broken = tmp_path / "broken_site" / "numpy"
    broken.mkdir(parents=True)
    (broken / "__init__.py").write_text("raise ImportError('numpy is broken on this machine')\n")
    env = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/tmp"), "LANG": "C.UTF-8",
           "LD_LIBRARY_PATH": libdir, "PYTHONPATH": str(broken.parent)}
    binary = unzipped / "binaries" / "linux64" / f"{model.model_identifier}.so"
    args = [str(host), str(binary), model.guid, (unzipped / "resources").as_uri()]
    logged = subprocess.run(args + ["1"], capture_output=True, text=True, env=env, timeout=120)
    assert logged.returncode == 3 and "instance NULL" in logged.stdout, logged
    messages = logged.stdout.split("LOGGED foreign ")[1:]
    assert messages, logged.stdout + logged.stderr
    assert all(m.startswith("4 ") for m in messages)  # fmi2Fatal
    text = "".join(messages)
    assert "ImportError: numpy is broken on this machine" in text, text
    assert f"The embedded Python is {sys.version.split()[0]} from " in text and soname.split(".so")[0] in text
    assert f"This FMU needs Python {version} with numpy (it was built with /nonexistent/bin/python)" in text
    silent = subprocess.run(args + ["0"], capture_output=True, text=True, env=env, timeout=120)
    assert silent.returncode == 3, silent
    assert "foreign: fmi2Instantiate failed: " in silent.stderr and "numpy is broken" in silent.stderr, silent


# ------------------------------------------------------------------------------------------ run_timeout and start-up
SLOW_START_SOURCE = '''"""Test FMU: y = u, after an initialization that takes init_s seconds (a slow FMU load on a busy machine)."""
import time

from fmus.shell import FmuShell


class QcsTestSlowStart(FmuShell):
    description = "Test FMU: echo y = u after a slow initialization"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_parameter("init_s", 0.0, "seconds that initialization takes")
        self.u = self.add_vector_input("u", 1, "input")
        self.y = self.add_vector_output("y", 1, "echo of u (direct feedthrough)", depends_on=["u"])

    def initialize(self):
        time.sleep(self.init_s)
        self.y[0] = self.u[0]

    def step(self, current_time, step_size):
        self.y[0] = self.u[0]
'''


def test_run_timeout_counts_from_the_first_step_not_the_fmus_start_up(tmp_path):
    """Under load a fresh simulation process loads, extracts and initializes its FMUs slowly; that time is not the
    run's: an initialization of 6 s under run_timeout 5 s is a stable run (it was a timeout, which is how healthy
    runs timed out on a busy machine right after a hanging run's process was replaced)."""
    from orchestrator.fmi.build import build_fmu
    from orchestrator.campaign.spec import load_campaign, prepare
    from orchestrator.campaign.worker import execute
    from tests.helpers import scalar_loop_with
    from tests.test_campaign_hardening import write_campaign

    source = tmp_path / "slow_start_fmu.py"
    source.write_text(SLOW_START_SOURCE)
    scenario = tmp_path / "loop.yaml"
    scenario.write_text(scalar_loop_with(SCALAR.read_text(), "odd", build_fmu(source).path))
    prepared = prepare(load_campaign(write_campaign(tmp_path, scenario, {"slow": {"init_s": 6.0}}, run_timeout=5.0)))
    v = prepared.variations[0]
    result = execute({"campaign": prepared.hash, "variation": v.index, "units": 100, "delay_s": 1.0, "base": v.base,
                      "criterion": prepared.criterion.as_dict(), "fmus": prepared.fmus, "timeout_s": v.run_timeout})
    assert result["verdict"] == "stable", result["reason"]
