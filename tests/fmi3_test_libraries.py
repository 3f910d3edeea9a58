"""The hand-written FMI 3.0 test FMUs (tests/fmi3_test_fmu/, tests/fmi3_test_fmu_clocked/) compiled once: the
libraries are kept in the FMU cache (orchestrator.fmi.build.cache_dir) under the SHA-256 of their sources, the
FMI headers and the compiler flags, so a test module zips them in milliseconds instead of compiling for most of
a second (content-addressed: workers and runs share them safely; the compile writes atomically)."""
from __future__ import annotations

import hashlib
import zipfile
from pathlib import Path

from orchestrator.fmi import build

TESTS = Path(__file__).parent
#: what the test FMUs share (fmi3_test_fmu.h): compiled with each, its header hashed with each
SHARED = (TESTS / "fmi3_test_fmu" / "fmi3_test_fmu.c",)
SHARED_HEADERS = (TESTS / "fmi3_test_fmu" / "fmi3_test_fmu.h",)
OSCILLATOR = (TESTS / "fmi3_test_fmu" / "oscillator.c", *SHARED)
SAMPLER = (TESTS / "fmi3_test_fmu_clocked" / "sampler.c", *SHARED)


def compiled(sources: tuple[Path, ...]) -> Path:
    import fmpy

    digest = hashlib.sha256(repr((build.C_FLAGS, build.NATIVE_LIBRARIES)).encode())
    for path in (*sources, *SHARED_HEADERS, *sorted((Path(fmpy.__file__).parent / "c-code").glob("fmi3*.h"))):
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    library = build.cache_dir() / "fmi3_test_libraries" / f"{sources[0].stem}_{digest.hexdigest()[:16]}.so"
    if not library.is_file():
        problem = build._compile_shared_library(list(sources), library, build.NATIVE_LIBRARIES)
        assert problem is None, problem
    return library


def zip_fmu(target: Path, xml: bytes, library: Path, identifier: str) -> Path:
    import fmpy

    with zipfile.ZipFile(target, "w") as z:
        z.writestr("modelDescription.xml", xml)
        z.write(library, f"binaries/{fmpy.platform_tuple}/{identifier}.so")
    return target
