"""The FMI 3.0 GainSumC (issue 22): fmus/native/gain_sum/fmi3_gain_sum.c on fmus/native/common/qcs_fmi3_twin.h,
with the model description generated from its FMI 2 one (build_fmi3_fmu; tests/test_native_fmi3_all.py checks every
twin so). It validates clean, exports the whole FMI 3 API, and runs under fmpy equal to the FMI 2 GainSumC
bit for bit, arrays for arrays; its refusals are the twin's."""
import re
import zipfile
from pathlib import Path

import numpy as np
import pytest

from orchestrator.fmi import build
from orchestrator.fmi.build import builtin_fmu_path

K = np.zeros((8, 8))
K[0, :3] = [1.5, -2.0, 0.25]
K[1, :3] = [3.0, 4.0, -1e-3]
START = {"nu": 3, "ny": 2, "K": K, "c": np.array([1 / 3, -2.5e-7] + [0.0] * 6),
         "u": np.array([0.1, -0.7, 2.5] + [0.0] * 5)}


@pytest.fixture(scope="module")
def fmi3_fmu():
    return build.build_fmi3_fmu("GainSumC").path


def test_it_validates_and_exports_the_fmi3_api(fmi3_fmu, tmp_path):
    import subprocess

    import fmpy
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(fmi3_fmu)) == []
    with zipfile.ZipFile(fmi3_fmu) as z:
        z.extractall(tmp_path)
    symbols = subprocess.run(["nm", "-D", "--defined-only", str(next(tmp_path.glob("binaries/*/GainSumC.so")))],
                             capture_output=True, text=True, check=True).stdout
    declared = (Path(fmpy.__file__).parent / "c-code" / "fmi3FunctionTypes.h").read_text()
    names = set(re.findall(r"\bfmi3(\w+)TYPE\b", declared))  # every function type of the standard's header
    exported = {s.split()[-1][4:] for s in symbols.splitlines() if s.split()[-1].startswith("fmi3")}
    assert names and names <= exported, sorted(names - exported)


def test_it_runs_under_fmpy_as_the_fmi2_gain_sum_c(fmi3_fmu):
    import fmpy

    fmi3 = fmpy.simulate_fmu(str(fmi3_fmu), stop_time=0.05, output_interval=0.01,
                             start_values={**START, "K": K.ravel()})
    flat = {"nu": 3, "ny": 2}
    flat.update({f"K[{i + 1},{j + 1}]": K[i, j] for i in range(8) for j in range(8)})
    flat.update({f"{name}[{i + 1}]": START[name][i] for name in ("c", "u") for i in range(8)})
    fmi2 = fmpy.simulate_fmu(str(builtin_fmu_path("GainSumC")), stop_time=0.05, output_interval=0.01,
                             start_values=flat)
    y2 = np.column_stack([fmi2[f"y[{i + 1}]"] for i in range(8)])
    assert fmi3["y"].shape == y2.shape == (6, 8)
    assert fmi3["y"].tobytes() == y2.tobytes()
    assert np.array_equal(fmi3["time"], fmi2["time"])
    expected = K[:2, :3] @ START["u"][:3] + START["c"][:2]  # y = K u + c, independently
    assert np.allclose(fmi3["y"][:, :2], expected, rtol=1e-15, atol=0) and not fmi3["y"][:, 2:].any()


def test_its_refusals_are_the_twins(fmi3_fmu, tmp_path):
    from fmpy import extract, read_model_description
    from fmpy.fmi3 import FMU3Slave

    log = []
    md = read_model_description(str(fmi3_fmu))
    slave = FMU3Slave(guid=md.guid, unzipDirectory=extract(str(fmi3_fmu), str(tmp_path / "x")),
                      modelIdentifier="GainSumC", instanceName="refusals")
    slave.instantiate(loggingOn=True, logMessage=lambda env, status, category, message: log.append(message.decode()))
    slave.setInt32([0], [9])  # nu = 9: refused at initialization with the Python FMU's message
    slave.enterInitializationMode()
    with pytest.raises(Exception):
        slave.exitInitializationMode()
    assert log[-1] == "GainSumC: parameter nu = 9: must be <= 8"
    slave.setInt32([0], [1])
    slave.exitInitializationMode()
    with pytest.raises(Exception):
        slave.setFloat64([2], [1.0] * 64)
    assert log[-1] == ("GainSumC: fmi3SetFloat64: K (value reference 2) is a fixed parameter: it can only be set "
                       "before fmi3ExitInitializationMode")
    with pytest.raises(Exception):
        slave.getFloat64([82], 7)  # y holds 8 values
    assert log[-1] == "GainSumC: fmi3GetFloat64: nValues = 7, but the value references hold 8 values"
    assert slave.getFloat64([90, 82], 9)[0] == 0.0  # the independent variable, then y
    slave.terminate()
    slave.freeInstance()
