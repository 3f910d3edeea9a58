"""Processes that build the same FMU into one cache at the same moment (pytest-xdist workers sharing the test run's
cache, campaign workers): each gets a complete FMU at the one content-addressed path, with one GUID, and no
partial file is left behind."""
import subprocess
import sys
from pathlib import Path

import pytest

from orchestrator.fmi.build import build_fmu, builtin_components, source_hash, validate
from orchestrator.fmi.fmu import load_model
from tests.conftest import ROOT

BUILD_ON_GO = """
import sys
from pathlib import Path
from orchestrator.fmi.build import build_fmu
print("ready", flush=True)
sys.stdin.readline()  # every builder is started before any of them builds
result = build_fmu(Path(sys.argv[1]), Path(sys.argv[2]))
print(result.path, result.rebuilt, flush=True)
"""


@pytest.mark.slow
def test_two_processes_building_one_fmu_at_once_both_get_it_whole(tmp_path):
    source = builtin_components()["GainSum"]
    cache = tmp_path / "cache"
    builders = [subprocess.Popen([sys.executable, "-c", BUILD_ON_GO, str(source), str(cache)], cwd=ROOT,
                                 stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                for _ in range(2)]
    try:
        for b in builders:
            assert b.stdout.readline() == "ready\n", b.stderr.read()
        for b in builders:
            b.stdin.write("go\n")
            b.stdin.flush()
        done = [b.communicate(timeout=300) for b in builders]
    finally:
        for b in builders:
            if b.poll() is None:
                b.kill()
                b.wait()
    assert [b.returncode for b in builders] == [0, 0], [err for _, err in done]
    paths = {out.split()[0] for out, _ in done}
    assert paths == {str(cache / f"GainSum-{source_hash(source)[:16]}.fmu")}
    assert "True" in {out.split()[1] for out, _ in done}  # (not found already built: they did build it)
    (path,) = paths
    assert validate(path) == []
    # whoever renamed last, the FMU has the identity of any build of these sources, so a process that loaded the
    # first one renamed into place is not told its FMU changed when the second one replaces it
    assert load_model(path).guid == load_model(build_fmu(source, tmp_path / "alone").path).guid
    assert sorted(p.name for p in cache.iterdir() if p.is_file()) == [Path(path).name]  # no partial file
