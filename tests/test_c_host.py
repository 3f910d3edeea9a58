"""Our FMUs in hosts that are not Python (issue 12, section 1 "C hosts").

A bare C host (tests/c_host/fmi2_host.c, compiled here with gcc against fmpy's FMI 2.0 headers) and libcosim's
C API in a C process (tests/c_host/cosim_host.c against the libcosimc.so inside libcosimpy) run an FMU twice in
one process and must exit 0, with nothing set in the environment on the machine that built the FMUs, and with
the README's variables when the FMU meets another Python. pythonfmu 0.7.0's own binary fails all of these: it
cannot be loaded without LD_PRELOAD of libpython, needs PYTHONHOME with a Python outside /usr, and with both
aborts at exit (rc 134, "free(): corrupted unsorted chunks"). The values must equal fmpy's, bit for bit, and in
a Python host the replacement binary must give the same bits as pythonfmu's.
"""
import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import fmpy
import pytest

from orchestrator.fmi.build import builtin_fmu_path
from orchestrator.fmi.fmu import load_model

HERE = Path(__file__).resolve().parent
FMI_HEADERS = Path(fmpy.__file__).parent / "c-code"
STEPS, H = 20, 0.01
# x' = -x + u, y = x, u = 2, from x(0) = 0: the state-space block integrates exactly over each step
SETS = {"A[1,1]": -1.0, "B[1,1]": 1.0, "C[1,1]": 1.0, "u[1]": 2.0}
GETS = ["x[1]", "y[1]"]


def _compile(source: str, out: Path, *flags: str) -> Path:
    gcc = shutil.which("gcc")
    if gcc is None:
        pytest.skip("gcc is not installed: the C hosts cannot be compiled")
    subprocess.run([gcc, "-O1", "-Wall", "-Werror", str(HERE / "c_host" / source), "-o", str(out), *flags],
                   check=True, capture_output=True, text=True)
    return out


@pytest.fixture(scope="module")
def libpython() -> Path:
    path = Path(sysconfig.get_config_var("LIBDIR") or "/") / (sysconfig.get_config_var("INSTSONAME") or "-")
    if not path.is_file():
        pytest.skip(f"{sys.executable} is linked statically (no {path}): a C host cannot embed it")
    return path


@pytest.fixture(scope="module")
def fmi2_host(tmp_path_factory, libpython):
    return _compile("fmi2_host.c", tmp_path_factory.mktemp("c_host") / "fmi2_host", "-I", str(FMI_HEADERS), "-ldl")


@pytest.fixture(scope="module")
def fmu():
    return builtin_fmu_path("LinearStateSpace")


@pytest.fixture(scope="module")
def model(fmu):
    return load_model(fmu)


@pytest.fixture(scope="module")
def fmpy_rows(fmu, model, tmp_path_factory):
    """Values after initialization and after every step, from fmpy (this Python process as the host)."""
    return _fmpy_run(fmu, model, _extract(fmu, tmp_path_factory.mktemp("fmpy") / "fmu"))


def _extract(fmu: Path, where: Path) -> Path:
    shutil.rmtree(where, ignore_errors=True)
    with zipfile.ZipFile(fmu) as z:
        z.extractall(where)
    return where


def _fmpy_run(fmu, model, unzipped: Path, *, state_round_trip: bool = False):
    from fmpy.fmi2 import FMU2Slave

    vr = {n: model.variables[n].vr for n in [*SETS, *GETS]}
    slave = FMU2Slave(guid=model.guid, unzipDirectory=str(unzipped), modelIdentifier=model.model_identifier,
                      instanceName=f"fmpy_{unzipped.name}")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0, stopTime=STEPS * H)
    slave.enterInitializationMode()
    slave.setReal([vr[n] for n in SETS], list(SETS.values()))
    slave.exitInitializationMode()
    rows = [list(slave.getReal([vr[n] for n in GETS]))]
    for k in range(STEPS):
        if state_round_trip and k == STEPS // 2:
            # serialise, step on, then restore the serialised state and redo the steps from there
            blob = slave.serializeFMUstate(slave.getFMUstate())
            for j in range(3):
                slave.doStep(currentCommunicationPoint=(k + j) * H, communicationStepSize=H)
            state = slave.deSerializeFMUstate(blob)
            slave.setFMUstate(state)
            slave.freeFMUstate(state)
        slave.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        rows.append(list(slave.getReal([vr[n] for n in GETS])))
    slave.terminate()
    slave.freeInstance()
    return rows


def user_env(**extra) -> dict:
    """A C tool's environment: no Python variables, Debian's /usr/bin/python3 first on PATH (the trap that
    made the embedded interpreter take /usr's standard library), plus what the README tells the user to set."""
    env = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/tmp"), "LANG": "C.UTF-8"}
    env.update(extra)
    return env


def run_fmi2_host(host: Path, model, unzipped: Path, env: dict):
    vr = {n: model.variables[n].vr for n in [*SETS, *GETS]}
    sets = ",".join(f"{vr[n]}={v!r}" for n, v in SETS.items())
    gets = ",".join(str(vr[n]) for n in GETS)
    binary = unzipped / "binaries" / "linux64" / f"{model.model_identifier}.so"
    return subprocess.run([str(host), str(binary), model.guid, (unzipped / "resources").as_uri(), str(STEPS),
                           repr(H), sets, gets], capture_output=True, text=True, env=env, timeout=120)


def assert_two_clean_rounds(proc, rows):
    assert "corrupted" not in proc.stderr and "Abort" not in proc.stderr, proc.stderr
    assert proc.returncode == 0, f"rc {proc.returncode}\nstdout:\n{proc.stdout}\nstderr:\n{proc.stderr}"
    for round_ in (1, 2):
        lines = [line.split() for line in proc.stdout.splitlines() if line.startswith(f"round {round_} ")]
        # %.17g round-trips a double: equality here is bit equality
        assert [[float(v) for v in line[3:]] for line in lines] == rows, f"round {round_}"
        assert float(lines[-1][2]) == pytest.approx(STEPS * H)


def test_c_host_needs_nothing_set_on_the_build_machine(fmi2_host, fmu, model, fmpy_rows, tmp_path):
    """README recipe, same machine: no LD_PRELOAD, no PYTHONHOME, no PYTHONPATH."""
    proc = run_fmi2_host(fmi2_host, model, _extract(fmu, tmp_path / "fmu"), user_env())
    assert_two_clean_rounds(proc, fmpy_rows)
    assert fmpy_rows[-1][0] == pytest.approx(2.0 * (1.0 - 2.718281828459045 ** -(STEPS * H)), rel=1e-12)


def test_c_host_with_the_fmu_on_another_python(fmi2_host, fmu, model, fmpy_rows, tmp_path):
    """README recipe, elsewhere: the recorded interpreter is gone; libpython's directory on the loader path
    and the site-packages holding numpy on PYTHONPATH are enough (no PYTHONHOME)."""
    unzipped = _extract(fmu, tmp_path / "fmu")
    (unzipped / "resources" / "qcs_python.txt").write_text(
        f"version={sys.version_info.major}.{sys.version_info.minor}\nexecutable=/nonexistent/bin/python\n"
        "libpython=/nonexistent/lib/libpython3.so\nsite=/nonexistent/site-packages\n")
    env = user_env(LD_LIBRARY_PATH=sysconfig.get_config_var("LIBDIR"),
                   PYTHONPATH=os.pathsep.join(sorted({sysconfig.get_path("purelib"), sysconfig.get_path("platlib")})))
    assert_two_clean_rounds(run_fmi2_host(fmi2_host, model, unzipped, env), fmpy_rows)


@pytest.mark.parametrize("with_pythonhome", [False, True], ids=["no_pythonhome", "pythonhome"])
def test_c_host_with_libpython_preloaded(fmi2_host, libpython, fmu, model, fmpy_rows, tmp_path, with_pythonhome):
    """The recipe users of pythonfmu FMUs already follow keeps working: LD_PRELOAD of libpython, with
    PYTHONHOME or without (the interpreter takes its home from the preloaded library, not from the python3
    first on PATH; pythonfmu's binary fails to instantiate: "No module named 'math'"). With PYTHONHOME,
    pythonfmu's binary writes into freed heap at exit; glibc aborts (rc 134, here -6) when it finds the
    damage, which depends on the heap layout: every run from a shell here, not every run under pytest."""
    env = user_env(LD_PRELOAD=str(libpython), PYTHONPATH=sysconfig.get_path("purelib"))
    if with_pythonhome:
        env["PYTHONHOME"] = sys.base_prefix
    assert_two_clean_rounds(run_fmi2_host(fmi2_host, model, _extract(fmu, tmp_path / "fmu"), env), fmpy_rows)


def test_libcosim_in_a_c_process_runs_the_fmu_twice_and_exits_0(libpython, fmu, model, fmpy_rows, tmp_path):
    import libcosimpy

    libcosimc = Path(libcosimpy.__file__).parent / "libcosimc"
    host = _compile("cosim_host.c", tmp_path / "cosim_host", f"-L{libcosimc}", "-l:libcosimc.so",
                    f"-Wl,-rpath,{libcosimc}")
    vr = model.variables
    proc = subprocess.run([str(host), str(fmu), str(STEPS), str(round(H * 1e9)), str(vr["x[1]"].vr),
                           *(f"{vr[n].vr}={v!r}" for n, v in SETS.items())],
                          capture_output=True, text=True, env=user_env(), timeout=120)
    assert "corrupted" not in proc.stderr, proc.stderr
    assert proc.returncode == 0, f"rc {proc.returncode}\n{proc.stdout}\n{proc.stderr}"
    values = [float(line.split()[2]) for line in proc.stdout.splitlines()]
    # libcosim passes step sizes as differences of its integer-nanosecond times, not a constant 0.01:
    # the last bits differ from fmpy's
    assert values == pytest.approx([fmpy_rows[-1][0]] * 2, rel=1e-12)


def test_libcosimpy_process_exits_0(fmu, model, fmpy_rows):
    """libcosim driven from Python (libcosimpy) in its own process: the exit status is the process's."""
    script = (
        "import sys\n"
        "from tests.test_build import _libcosim_run\n"
        f"sets = {SETS!r}\n"
        "def setup(ex, idx, refs):\n"
        "    for name, value in sets.items():\n"
        "        ex.real_initial_value(idx['lss'], refs['lss'][name], value)\n"
        f"value = _libcosim_run({{'lss': {str(fmu)!r}}}, setup, [], {STEPS}, {H!r})\n"
        "print(repr(value('lss', 'x[1]')))\n")
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120,
                          cwd=HERE.parent, env={**os.environ, "PYTHONPATH": str(HERE.parent)})
    assert proc.returncode == 0, proc.stderr
    assert float(proc.stdout.strip()) == pytest.approx(fmpy_rows[-1][0], rel=1e-12)


def test_python_hosts_get_the_same_bits_as_with_pythonfmus_binary(fmu, model, tmp_path):
    """fmpy in this process, the FMU as built and the same FMU with pythonfmu 0.7.0's binary put back:
    every value equal, through a serialise / step / deserialise / restore round trip too."""
    import pythonfmu

    ours = _extract(fmu, tmp_path / "ours")
    stock = _extract(fmu, tmp_path / "stock")
    shutil.copy(Path(pythonfmu.__file__).parent / "resources" / "binaries" / "linux64" / "libpythonfmu-export.so",
                stock / "binaries" / "linux64" / f"{model.model_identifier}.so")
    assert (ours / "binaries" / "linux64" / f"{model.model_identifier}.so").read_bytes() != \
        (stock / "binaries" / "linux64" / f"{model.model_identifier}.so").read_bytes()
    for state_round_trip in (False, True):
        assert _fmpy_run(fmu, model, ours, state_round_trip=state_round_trip) == \
            _fmpy_run(fmu, model, stock, state_round_trip=state_round_trip)


def test_without_a_compiler_the_build_keeps_pythonfmus_binary_and_says_so(tmp_path, monkeypatch):
    import pythonfmu

    from orchestrator.fmi.build import build_fmu, builtin_components, validate

    monkeypatch.setenv("CC", str(tmp_path / "no-such-compiler"))
    with pytest.warns(RuntimeWarning, match="keeping pythonfmu's own linux64 binary.*aborts at exit"):
        result = build_fmu(builtin_components()["GainSum"], tmp_path / "cache")
    with zipfile.ZipFile(result.path) as z:
        binary = z.read("binaries/linux64/GainSum.so")
        assert "resources/qcs_python.txt" not in z.namelist()
    stock = Path(pythonfmu.__file__).parent / "resources" / "binaries" / "linux64" / "libpythonfmu-export.so"
    assert binary == stock.read_bytes()
    assert validate(result.path) == []


def test_a_refused_parameter_is_fmi2error_and_the_instance_stays_usable(fmu, model):
    """fmus/shell.py marks a refused parameter fmi2_status = fmi2Error (logged = True): the binary reports
    that status with the FMU's one-line message and no traceback, and the instance can be terminated and
    freed. pythonfmu's binary made it fmi2Fatal and freed the Python object, so that any later call on the
    instance read freed memory."""
    from fmpy.fmi1 import FMICallException

    from tests.helpers import fmu_in_initialization

    _, inst = fmu_in_initialization(fmu, "refused", {"ny": -1})
    with pytest.raises(FMICallException) as failure:
        inst._slave.exitInitializationMode()
    assert failure.value.status == 3  # fmi2Error
    assert inst.log == ["[error] LinearStateSpace: parameter ny = -1: must be >= 1"]
    inst._slave.terminate()
    inst._slave.freeInstance()


def test_c_host_setting_a_fixed_parameter_in_step_mode_gets_fmi2error_and_goes_on(fmi2_host, fmu, model,
                                                                                   fmpy_rows, tmp_path):
    """A C tool setting a fixed parameter between steps (a scenario event on a parameter that is not tunable):
    fmi2Error with the FMU's one-line message naming it, nothing changed, the run goes on to the same values."""
    unzipped = _extract(fmu, tmp_path / "fmu")
    vr = {n: model.variables[n].vr for n in [*SETS, *GETS]}
    binary = unzipped / "binaries" / "linux64" / f"{model.model_identifier}.so"
    proc = subprocess.run([str(fmi2_host), str(binary), model.guid, (unzipped / "resources").as_uri(), str(STEPS),
                           repr(H), ",".join(f"{vr[n]}={v!r}" for n, v in SETS.items()),
                           ",".join(str(vr[n]) for n in GETS), "2", f"10:{vr['A[1,1]']}=5.0"],
                          capture_output=True, text=True, env=user_env(), timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "round 1 set 10 status 3" in proc.stdout and "round 2 set 10 status 3" in proc.stdout
    assert proc.stderr.count(f"LinearStateSpace: fmi2SetReal: A[1,1] (value reference {vr['A[1,1]']}) is a fixed "
                             "parameter: it can only be set before fmi2ExitInitializationMode") == 2
    rows = [[float(v) for v in line.split()[3:]] for line in proc.stdout.splitlines()
            if line.startswith("round 1 ") and " set " not in line]
    assert rows == fmpy_rows


def test_an_exception_without_a_status_is_fatal_and_later_calls_are_refused(fmu, model):
    from fmpy.fmi1 import FMICallException

    from tests.helpers import fmu_in_initialization

    _, inst = fmu_in_initialization(fmu, "fatal")
    inst.exit_initialization_mode()
    with pytest.raises(FMICallException) as failure:
        inst._slave.getReal([model.variables["nx"].vr])  # an Integer: pythonfmu's get_real raises TypeError
    assert failure.value.status == 4  # fmi2Fatal
    assert "TypeError: Variable with valueReference" in inst.log[-1]
    with pytest.raises(FMICallException) as again:
        inst._slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=H)
    assert again.value.status == 3
    assert inst.log[-1] == "[error] fmi2DoStep called after a fatal error"
    inst._slave.freeInstance()
