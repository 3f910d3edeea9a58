"""Every FMI 3.0 FMU we build in a bare FMI 3.0 C host (issue 22): tests/c_host/fmi3_host.c, compiled here with gcc
against fmpy's FMI 3.0 headers, dlopens the FMU's binary from its extracted folder, sets its parameters and
start values, steps it with scripted inputs and prints its outputs, twice in one process, with an EMPTY
environment. The values must equal, bit for bit, those of the same run of the FMI 2.0 build of the same model
in fmpy (another binary, another host), and those of fmpy's own FMI 3 loop on the same FMU; one twin also
against the FMI 2 build in the bare FMI 2.0 host (tests/c_host/fmi2_host.c). The quick pass runs DelayLine,
GainSumC (parameters off their defaults), QuadrotorPlantC and LinearStateSpaceC; the slow pass every other
native FMI 3 FMU.

The host's script, its runs and fmpy's runs of the same script: tests/fmi3_c_host.py (the Python FMI 3 FMUs run
the same way in tests/test_python_fmi3.py)."""
import math
import subprocess

import numpy as np
import pytest

from orchestrator.fmi import build
from tests.fmi3_c_host import (STEPS, Script, assert_host_equals_fmi2_and_fmpy, compile_host, host_rows,
                               run_fmi3_host, size)
from tests.fmi3_c_host import extracted_fmus, fmi3_host  # noqa: F401 (fixtures)

QUICK = ("DelayLine", "GainSumC", "QuadrotorPlantC")


#: parameters off their defaults where the default run would show little
PARAMETERS = {
    "DelayLine": {"n": 3, "delay": 0.03, "hold_first_sample": False, "initial": np.linspace(-1.0, -16.0, 16)},
    "GainSumC": {"nu": 3, "ny": 2, "c": [1 / 3, -2.5e-7] + [0.0] * 6,
                 "K": np.pad([[1.5, -2.0, 0.25], [3.0, 4.0, -1e-3]], ((0, 6), (0, 5))).ravel()},
}


@pytest.mark.parametrize("name", QUICK)
def test_the_fmi3_fmu_in_the_bare_c_host_equals_its_fmi2_build(fmi3_host, extracted_fmus, name):
    script, rows = assert_host_equals_fmi2_and_fmpy(fmi3_host, extracted_fmus, name, PARAMETERS.get(name))
    if name == "DelayLine":  # and the delay itself: 3 steps, initial[] until then, only n = 3 signals
        ys = np.array(rows)[:, 1:17]
        u = [np.array(values) for values in [script.inits[0][1], *(script.at[k][0][1] for k in range(1, STEPS))]]
        assert np.array_equal(ys[:3, :3], np.tile([-1.0, -2.0, -3.0], (3, 1)))
        assert all(np.array_equal(ys[k, :3], u[k - 3][:3]) for k in range(3, STEPS + 1)) and not ys[:, 3:].any()


@pytest.mark.slow
@pytest.mark.parametrize("name", [n for n in build.fmi3_components() if n not in QUICK])
def test_every_other_fmi3_fmu_in_the_bare_c_host_equals_its_fmi2_build(fmi3_host, extracted_fmus, name):
    assert_host_equals_fmi2_and_fmpy(fmi3_host, extracted_fmus, name, PARAMETERS.get(name))


def test_the_fmi3_host_equals_the_fmi2_host_on_the_fmi2_build(fmi3_host, extracted_fmus, tmp_path):
    """LinearStateSpaceC, x' = -x + u (A[1,1] = -1, B = C = 1, u = 2) set in Initialization Mode: the FMI 3 FMU in
    the FMI 3 host and the FMI 2 FMU in tests/c_host/fmi2_host.c print the same bits."""
    from fmpy import read_model_description

    fmi2, fmi3, dir2, dir3 = extracted_fmus["LinearStateSpaceC"]
    md3, md2 = read_model_description(str(fmi3)), read_model_description(str(fmi2))
    var3 = {v.name: v for v in md3.modelVariables}
    vr2 = {v.name: v.valueReference for v in md2.modelVariables}
    changed = {"A": -1.0, "B": 1.0, "C": 1.0, "u": 2.0}  # the first element of each
    script = Script(md3, 0.01, 20)
    for name, first in changed.items():
        values = [float(s) for s in var3[name].start.split()]
        script.inits.append((var3[name], [first] + values[1:]))
    script.gets = [var3["x"], var3["y"]]
    rows = host_rows(run_fmi3_host(fmi3_host, dir3, script))
    fmi2_host = compile_host("fmi2_host.c", tmp_path / "fmi2_host")
    sets = ",".join(f"{vr2[n + ('[1,1]' if n in 'ABC' else '[1]')]}={v!r}" for n, v in changed.items())
    gets = [vr2[f"{n}[{i + 1}]"] for n in ("x", "y") for i in range(size(var3[n]))]
    proc = subprocess.run([str(fmi2_host), str(dir2 / "binaries" / "linux64" / "LinearStateSpaceC.so"), md2.guid,
                           (dir2 / "resources").as_uri(), "20", "0.01", sets, ",".join(map(str, gets))],
                          capture_output=True, text=True, env={}, timeout=120)
    assert proc.returncode == 0, proc.stderr
    rows2 = [[float(x) for x in line.split()[2:]] for line in proc.stdout.splitlines() if line.startswith("round 1 ")]
    assert rows == rows2
    assert rows[-1][1] == pytest.approx(2.0 * (1.0 - math.exp(-0.2)), rel=1e-12)  # x(0.2), independently


def test_a_refused_set_in_step_mode_is_printed_and_the_run_goes_on(fmi3_host, extracted_fmus):
    """A fixed parameter set between steps (an `at` line): fmi3Error with the FMU's message on stderr, nothing
    changed, the same values as without it."""
    from fmpy import read_model_description

    _, fmi3, _, dir3 = extracted_fmus["DelayLine"]
    script = Script.scripted(read_model_description(str(fmi3)), PARAMETERS["DelayLine"])
    clean = host_rows(run_fmi3_host(fmi3_host, dir3, script))
    delay = next(var for var, _ in script.sets if var.name == "delay")
    script.at.setdefault(5, []).append((delay, [0.05]))
    proc = run_fmi3_host(fmi3_host, dir3, script)
    assert host_rows(proc) == clean
    assert "round 1 at 5 status 3" in proc.stdout and "round 2 at 5 status 3" in proc.stdout
    assert proc.stderr.count("DelayLine: the parameters delay and initial are fixed after initialization") == 2


def test_a_bad_script_is_exit_2_naming_the_line(fmi3_host, tmp_path):
    script = tmp_path / "bad.script"
    script.write_text("model X\ntoken {t}\nsteps 1\nstep 0.1\nset Float65 1 2.0\n")
    proc = subprocess.run([str(fmi3_host), str(tmp_path), str(script)], capture_output=True, text=True, env={})
    assert proc.returncode == 2
    assert proc.stderr == (f"fmi3_host: {script}, line 5: expected a type (Float64, Float32, Int8 ... UInt64, "
                           "Boolean, String): Float65\n")
