import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PROBE_SOURCE = ROOT / "tests" / "fmu_sources" / "probe_fmu.py"


@pytest.fixture(scope="session", autouse=True)
def fmu_cache(tmp_path_factory):
    """Build FMUs into a fresh cache once per test run (QCS_FMU_CACHE overrides, to reuse one). The pytest-xdist
    workers of a run share it: their temporary folders are in the run's one. Two workers building one FMU at once
    is safe (each writes a file of its own and renames it into place; the GUID comes from the sources), it only
    costs the second build."""
    if "QCS_FMU_CACHE" not in os.environ:
        run_folder = tmp_path_factory.getbasetemp()
        if os.environ.get("PYTEST_XDIST_WORKER"):
            run_folder = run_folder.parent
        cache = run_folder / "fmu_cache"
        cache.mkdir(exist_ok=True)
        os.environ["QCS_FMU_CACHE"] = str(cache)
    return Path(os.environ["QCS_FMU_CACHE"])


@pytest.fixture(scope="session")
def probe_fmu(fmu_cache):
    from orchestrator.fmi.build import build_fmu

    return build_fmu(PROBE_SOURCE).path


@pytest.fixture
def write_scenario(tmp_path):
    """Write a scenario YAML text to a file and return its path."""
    counter = {"n": 0}

    def write(text: str, name: str | None = None) -> Path:
        counter["n"] += 1
        path = tmp_path / (name or f"scenario_{counter['n']}.yaml")
        path.write_text(text)
        return path

    return write
