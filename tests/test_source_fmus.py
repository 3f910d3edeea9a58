"""The native FMUs as source FMUs (issue 21): an importer that has nothing but the .fmu compiles it for its own
platform. For every native FMU in fmus.COMPONENTS (the C twins included, as they are registered), the FMU's
sources/ are compiled with fmpy's builder (fmpy.build.build_platform_binary: CMake over the SourceFiles of the
model description, no flags of ours) in a temporary folder, and the binary it makes must

* load and run in a bare C host (tests/c_host/fmi2_host.c) started with an empty environment (env -i): before
  qcs_libm.h, the binaries of DelayLine and AttitudeControllerC failed there, "undefined symbol: nearbyint",
  because nothing told the importer to link libm;
* give the prebuilt binary's values bit for bit, in that host (inputs changed mid-run) and in libcosim.

sources/buildDescription.xml (the FMI 3.0 build description, which fmpy validates against its schema) names the
same C files as the model description's SourceFiles, and declares libm; an importer that follows it (strict C11,
its options, definitions and library) gets the same values as well.
"""
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

from orchestrator.fmi.build import builtin_components, builtin_fmu_path, implementation_of
from orchestrator.fmi.fmu import load_model
from tests.test_c_host import FMI_HEADERS, _compile

NATIVE = sorted(name for name, source in builtin_components().items() if implementation_of(source) == "native")
STEPS = 40
#: FMUs whose outputs change in the host's run with their default parameters (others may well be constant there)
MOVING = ("DelayLine", "AttitudeControllerC")


@pytest.fixture(scope="module")
def fmi2_host(tmp_path_factory):
    return _compile("fmi2_host.c", tmp_path_factory.mktemp("c_host") / "fmi2_host", "-I", str(FMI_HEADERS), "-ldl")


def _extract(fmu: Path, where: Path, *, binaries: bool) -> Path:
    with zipfile.ZipFile(fmu) as z:
        for name in z.namelist():
            if binaries or not name.startswith("binaries/"):
                z.extract(name, where)
    return where


#: built from their sources in the quick pass: the FMU without a Python twin, the largest model and the one with
#: the random stream and the matrix exponential; every other native FMU in the slow pass (a CMake build each)
QUICK = ("DelayLine", "QuadrotorPlantC", "WindC")


@pytest.fixture(scope="module", params=[name if name in QUICK else pytest.param(name, marks=pytest.mark.slow)
                                        for name in NATIVE])
def built(request, tmp_path_factory):
    """(name, the FMU as built here, its folder with the binary fmpy's builder made from its sources alone)."""
    from fmpy.build import build_platform_binary

    name = request.param
    fmu = builtin_fmu_path(name)
    foreign = _extract(fmu, tmp_path_factory.mktemp(f"{name}_foreign") / "fmu", binaries=False)
    assert not (foreign / "binaries").exists()
    build_platform_binary(foreign, build_dir=tmp_path_factory.mktemp(f"{name}_cmake"))
    return name, fmu, foreign


def _binary(folder: Path, model) -> Path:
    path = folder / "binaries" / "linux64" / f"{model.model_identifier}.so"
    assert path.is_file(), f"no {path}"
    return path


def _host_arguments(model) -> tuple[str, str, str, float]:
    """SETS (every Real input, distinct values), GETS (every Real output), STEP_SETS (new inputs half-way) and the
    step size (the model description's default experiment)."""
    inputs = [v for v in model.by_causality("input") if v.type == "Real"]
    outputs = [v for v in model.by_causality("output") if v.type == "Real"]
    assert outputs, model.model_identifier
    sets = ",".join(f"{v.vr}={0.1 * (i + 1)!r}" for i, v in enumerate(inputs))
    later = ",".join(f"{v.vr}={-0.05 * (i + 1)!r}" for i, v in enumerate(inputs))
    from fmpy import read_model_description

    experiment = read_model_description(str(model.path)).defaultExperiment
    step = float(experiment.stepSize) if experiment is not None and experiment.stepSize else 0.01
    return sets, ",".join(str(v.vr) for v in outputs), f"{STEPS // 2}:{later}" if inputs else "", step


def _run_host(host: Path, binary: Path, model, folder: Path) -> subprocess.CompletedProcess:
    sets, gets, step_sets, h = _host_arguments(model)
    return subprocess.run([str(host), str(binary), model.guid, (folder / "resources").as_uri(), str(STEPS), repr(h),
                           sets, gets, "2", step_sets], capture_output=True, text=True, env={}, timeout=120)


def test_the_build_description_names_the_sources_and_libm(built):
    from fmpy.model_description import read_build_description, read_model_description

    name, _, foreign = built
    [configuration] = read_build_description(str(foreign), validate=True)  # fmi3BuildDescription.xsd
    assert configuration.modelIdentifier == name
    [files] = configuration.sourceFileSets
    described = read_model_description(str(foreign)).buildConfigurations[0].sourceFileSets[0].sourceFiles
    assert sorted(files.sourceFiles) == sorted(described) and described
    assert files.language == "C11"
    import xml.etree.ElementTree as ET

    root = ET.parse(foreign / "sources" / "buildDescription.xml").getroot()
    assert [lib.get("name") for lib in root.iter("Library")] == ["m"]
    assert root.find("BuildConfiguration/SourceFileSet").get("compilerOptions") == "-ffp-contract=off"


def test_built_from_its_sources_alone_it_runs_in_a_bare_c_host_with_an_empty_environment(built, fmi2_host, tmp_path):
    name, fmu, foreign = built
    model = load_model(fmu)
    proc = _run_host(fmi2_host, _binary(foreign, model), model, foreign)
    assert proc.returncode == 0, f"{name}: rc {proc.returncode}\n{proc.stderr}"
    prebuilt = _extract(fmu, tmp_path / "prebuilt", binaries=True)
    expected = _run_host(fmi2_host, _binary(prebuilt, model), model, prebuilt)
    assert expected.returncode == 0, expected.stderr
    assert proc.stdout == expected.stdout  # %.17g of every output after every step: bit equality
    _, _, step_sets, _ = _host_arguments(model)
    if step_sets:
        assert f"round 1 set {STEPS // 2} status 0" in expected.stdout  # the inputs changed half-way
    rows = [line.split()[3:] for line in expected.stdout.splitlines()
            if line.startswith("round 1 ") and " set " not in line]
    assert len(rows) == STEPS + 1
    if name in MOVING:  # the outputs moved: what is compared are values, not a constant
        assert len(set(map(tuple, rows))) > 1


def test_the_math_functions_it_carries_stay_inside_it(built):
    """Exported, they would take the place of libm's in a host that loads the FMU with RTLD_GLOBAL."""
    import ctypes

    name, fmu, foreign = built
    library = ctypes.CDLL(str(_binary(foreign, load_model(fmu))))  # its only dependency is libc: no libm here
    assert hasattr(library, "fmi2Instantiate")
    for function in ("nearbyint", "sin", "cos", "sincos", "exp", "atan2"):
        assert not hasattr(library, function), function


def _described_build_command(folder: Path, target: Path) -> list[str]:
    """What an importer that reads sources/buildDescription.xml runs: the SourceFiles in the declared language
    (strict ISO C, no GNU extensions), with its compiler options and definitions, linked with its libraries."""
    import xml.etree.ElementTree as ET

    root = ET.parse(folder / "sources" / "buildDescription.xml").getroot()
    files = root.find("BuildConfiguration/SourceFileSet")
    standard = {"C99": "c99", "C11": "c11", "C17": "c17"}[files.get("language")]
    return ["gcc", f"-std={standard}", "-O2", "-shared", "-fPIC", "-Wall", "-Wextra", "-Werror",
            *files.get("compilerOptions", "").split(),
            *(f"-D{d.get('name')}" + (f"={d.get('value')}" if d.get("value") else "")
              for d in files.iter("PreprocessorDefinition")),
            "-I", str(FMI_HEADERS), "-I", str(folder / "sources"),
            *(str(folder / "sources" / f.get("name")) for f in files.iter("SourceFile")),
            "-o", str(target), *(f"-l{lib.get('name')}" for lib in root.iter("Library"))]


def test_an_importer_that_follows_the_build_description_gets_the_same_values(built, fmi2_host, tmp_path):
    name, fmu, _ = built
    folder = _extract(fmu, tmp_path / "fmu", binaries=False)
    model = load_model(fmu)
    binary = folder / "binaries" / "linux64" / f"{name}.so"
    binary.parent.mkdir(parents=True)
    compiled = subprocess.run(_described_build_command(folder, binary), capture_output=True, text=True, timeout=120)
    assert compiled.returncode == 0, compiled.stderr
    prebuilt = _extract(fmu, tmp_path / "prebuilt", binaries=True)
    proc, expected = (_run_host(fmi2_host, _binary(f, model), model, f) for f in (folder, prebuilt))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == expected.stdout


def _libcosim_outputs(fmu: Path, model) -> list[float]:
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)
    _, _, _, h = _host_arguments(model)
    ex = CosimExecution.from_step_size(int(round(h * 1e9)))
    idx = ex.add_local_slave(CosimLocalSlave(fmu_path=str(fmu), instance_name="twin"))
    for i, v in enumerate(v for v in model.by_causality("input") if v.type == "Real"):
        ex.real_initial_value(idx, v.vr, 0.1 * (i + 1))
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    assert ex.step(STEPS)
    return list(observer.last_real_values(idx, [v.vr for v in model.by_causality("output") if v.type == "Real"]))


def test_built_from_its_sources_alone_it_runs_in_libcosim_with_the_prebuilt_values(built, tmp_path):
    name, fmu, foreign = built
    repacked = tmp_path / f"{name}.fmu"
    with zipfile.ZipFile(repacked, "w", zipfile.ZIP_DEFLATED) as z:
        for path in sorted(foreign.rglob("*")):
            if path.is_file():
                z.write(path, path.relative_to(foreign).as_posix())
    with zipfile.ZipFile(repacked) as z:
        assert f"binaries/linux64/{name}.so" in z.namelist()
    model = load_model(fmu)
    assert _libcosim_outputs(repacked, model) == _libcosim_outputs(fmu, model)


def test_every_native_component_is_covered():
    assert {"DelayLine", "AttitudeControllerC"} <= set(NATIVE)
    assert shutil.which("cmake"), "fmpy's builder needs cmake (the cmake package fmpy depends on)"
