"""The master runs FMI 3.0 co-simulation FMUs (issue 22, "Import"), alone and mixed with FMI 2.0 ones.

Subjects: Oscillator3, written by hand in C against the standard's headers (tests/fmi3_test_fmu/), and the FMI 3
GainSumC (fmus/native/gain_sum/fmi3_gain_sum.c), both compiled and zipped here as tests/test_native_fmi3.py does.
The hand-written FMU in the master equals fmpy's own co-simulation loop bit for bit; a validation scenario with
its GainSum swapped for the FMI 3 GainSumC equals the FMI 2 run bit for bit; an array connects whole or by
element alike, and the coupled run equals the equations stepped here in numpy; terminateSimulation ends a run
as fmi2Terminated does; FMUs with clocks but no Event Mode (tests/test_fmi3_clocks.py: the clocks that
run), or without co-simulation, are refused with one paragraph, exit 2."""
from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np
import pytest

import orchestrator
from orchestrator.errors import UserError
from orchestrator.fmi import build
from orchestrator.fmi.fmu import load_model
from tests.fmi3_test_libraries import OSCILLATOR, compiled

ROOT = Path(__file__).resolve().parents[1]
SOURCES = Path(__file__).parent / "fmi3_test_fmu"
H = 0.01


def _zip_fmu(target: Path, xml: bytes, library: Path | None, identifier: str) -> Path:
    import fmpy

    with zipfile.ZipFile(target, "w") as z:
        z.writestr("modelDescription.xml", xml)
        if library is not None:
            z.write(library, f"binaries/{fmpy.platform_tuple}/{identifier}.so")
    return target


@pytest.fixture(scope="module")
def fmus(tmp_path_factory) -> dict[str, Path]:
    tmp = tmp_path_factory.mktemp("fmi3_import")
    osc_lib = compiled(OSCILLATOR)
    xml = (SOURCES / "modelDescription.xml").read_bytes()
    clocked = xml.replace(b"  </ModelVariables>", b'    <Clock name="tick" valueReference="10" causality="input" '
                          b'variability="discrete" intervalVariability="constant" intervalDecimal="0.01"/>\n'
                          b"  </ModelVariables>")
    exchange_only = xml.replace(b'<CoSimulation\n    modelIdentifier="Oscillator3"',
                                b'<ModelExchange\n    modelIdentifier="Oscillator3"')
    assert clocked != xml and exchange_only != xml
    return {"osc": _zip_fmu(tmp / "Oscillator3.fmu", xml, osc_lib, "Oscillator3"),
            "gain": build.build_fmi3_fmu("GainSumC").path,  # the FMI 3.0 GainSumC that `orchestrator build --fmi 3` makes
            "clocked": _zip_fmu(tmp / "Clocked3.fmu", clocked, osc_lib, "Oscillator3"),
            "exchange_only": _zip_fmu(tmp / "ExchangeOnly3.fmu", exchange_only, osc_lib, "Oscillator3"),
            "tmp": tmp}


def _scenario(tmp: Path, name: str, text: str, step: float = H) -> Path:
    path = tmp / f"{name}.yaml"
    path.write_text(f"name: {name}\ndescription: FMI 3 import test\nbase_step: {step!r}\n{text}")
    return path


@pytest.fixture(params=["compiled", "python"])
def kernel(request, monkeypatch):
    """Both step kernels: the compiled one calls the fmi3 functions itself where a component's Real ports are
    whole Float64 variables (the others run the Python one); QCS_STEP_KERNEL=python runs every step in Python."""
    if request.param == "python":
        monkeypatch.setenv("QCS_STEP_KERNEL", "python")
    else:
        monkeypatch.delenv("QCS_STEP_KERNEL", raising=False)
    return request.param


def _run(path: Path, *settings: str):
    result = orchestrator.run(path, set=list(settings))
    return result, np.asarray(result.rows, dtype=float)


PARAMETERS = {"omega": 3.0, "zeta": 0.2, "x0": [0.5, 0.2]}


def test_the_hand_written_fmu_validates_clean(fmus):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(fmus["osc"])) == []
    model = load_model(fmus["osc"])
    assert model.fmi_version == "3.0" and model.notes == []
    assert [name for name, v in model.variables.items() if v.causality == "output"] == ["x[1]", "x[2]", "steps",
                                                                                        "rising"]
    assert (model.variables["steps"].type, model.variables["rising"].type, model.variables["f"].type) == \
        ("Integer", "Boolean", "Real")


def test_the_hand_written_fmu_in_the_master_equals_fmpys_own_loop(fmus, kernel):
    """fmpy steps from time to the next output point, next - time: with a binary fraction for the step both
    loops pass the FMU the very same h (with 0.01 fmpy's steps differ from it in the last bit)."""
    import fmpy

    step = 2.0 ** -7
    path = _scenario(fmus["tmp"], "alone", f"""stop_time: 0.5
components:
  osc:
    fmu: {fmus['osc']}
    parameters: {{omega: 3.0, zeta: 0.2, x0: [0.5, 0.2]}}
record:
  interval: {step!r}
  variables: [osc.x, osc.steps, osc.rising]
""", step)
    result, rows = _run(path)
    assert result.outcome.status == "completed", result.outcome.reason
    assert result.summary["step_kernel"] == ("c" if kernel == "compiled" else "python")
    assert result.labels == ["osc.x[1]", "osc.x[2]", "osc.steps", "osc.rising"]
    reference = fmpy.simulate_fmu(str(fmus["osc"]), stop_time=0.5, step_size=step, output_interval=step,
                                  start_values={"omega": 3.0, "zeta": 0.2, "x0": np.array([0.5, 0.2])})
    assert rows.shape == (65, 5) == (len(reference), 5)
    assert np.array_equal(rows[:, 0], reference["time"])
    assert rows[:, 1:3].tobytes() == reference["x"].tobytes()
    assert np.array_equal(rows[:, 3], reference["steps"]) and np.array_equal(rows[:, 4], reference["rising"])
    # the Int32 and Boolean outputs mean what they say: steps done, x2 > 0 (it turns within the run)
    assert np.array_equal(rows[:, 3], np.arange(65)) and np.array_equal(rows[:, 4], rows[:, 2] > 0)
    assert rows[0, 4] == 1 and rows[-1, 4] == 0


def test_a_validation_scenario_with_the_fmi3_gain_sum_c_equals_the_fmi2_run(fmus):
    shipped = ROOT / "scenarios" / "validation" / "scalar_delay_stable.yaml"
    text = shipped.read_text()
    assert text.count("fmu: GainSum\n") == 1
    swapped = fmus["tmp"] / "scalar_delay_stable_fmi3.yaml"
    swapped.write_text(text.replace("fmu: GainSum\n", f"fmu: {fmus['gain']}\n"))
    fmi2, rows2 = _run(shipped, "stop_time=3.0")
    fmi3, rows3 = _run(swapped, "stop_time=3.0")
    assert fmi2.outcome.status == fmi3.outcome.status == "completed", fmi3.outcome.reason
    assert fmi3.summary["components"]["feedback"]["model_identifier"] == "GainSumC"
    assert fmi2.labels == fmi3.labels and rows2.shape == rows3.shape == (301, 3)
    assert rows2.tobytes() == rows3.tobytes()
    assert rows3[-1, 2] == -2.0 * rows3[-1, 1] and rows3[-1, 1] != rows3[0, 1]  # u = -2 x, and x moved


def _coupled(fmus, name: str, links: str):
    path = _scenario(fmus["tmp"], name, f"""stop_time: 0.3
algorithm: jacobi
components:
  a:
    fmu: {fmus['osc']}
    parameters: {{omega: 3.0, zeta: 0.2, x0: [0.5, 0.2]}}
  b:
    fmu: {fmus['osc']}
    parameters: {{omega: 1.5, zeta: 0.5, x0: [-0.25, 0.0]}}
connections:
{links}  - from: a.x[1]
    to: b.f
record:
  interval: {H}
  variables: [a.x, b.x]
""")
    result, rows = _run(path)
    assert result.outcome.status == "completed", result.outcome.reason
    return rows


def _oscillator_step(x, u, f, omega, zeta):
    """oscillator.c's fmi3DoStep, independently in numpy: symplectic Euler in 10 substeps."""
    x = np.array(x, dtype=float)
    dt, w2, d = H / 10, omega * omega, 2.0 * zeta * omega
    for _ in range(10):
        x[1] += dt * (-w2 * x[0] - d * x[1] + u[1] + float(np.float32(f)))
        x[0] += dt * (x[1] + u[0])
    return x


def test_an_array_connects_whole_or_by_element_alike(fmus, kernel):
    whole = _coupled(fmus, "whole", "  - from: a.x\n    to: b.u\n")
    by_element = _coupled(fmus, "by_element", "  - from: a.x[1]\n    to: b.u[1]\n  - from: a.x[2]\n    to: b.u[2]\n")
    assert whole.shape == (31, 5) and whole.tobytes() == by_element.tobytes()
    # the coupled run is the equations with b's input a's output at the start of each step (Jacobi)
    a, b = np.array([0.5, 0.2]), np.array([-0.25, 0.0])
    expected = [np.concatenate([a, b])]
    for _ in range(30):
        a, b = _oscillator_step(a, [0.0, 0.0], 0.0, 3.0, 0.2), _oscillator_step(b, a, a[0], 1.5, 0.5)
        expected.append(np.concatenate([a, b]))
    assert np.array_equal(whole[:, 1:], np.array(expected))


def test_terminate_simulation_ends_the_run_as_fmi2_terminated_does(fmus, kernel):
    path = _scenario(fmus["tmp"], "stops", f"""stop_time: 0.5
components:
  osc:
    fmu: {fmus['osc']}
    parameters: {{stop_after: 7}}
record:
  interval: {H}
  variables: [osc.steps, osc.x]
""")
    result, rows = _run(path)
    out = result.outcome
    assert out.status == "terminated" and out.component == "osc", (out.status, out.reason)
    assert "terminateSimulation" in out.reason and "t = 0.06 s" in out.reason
    # the seventh step asked to end: the rows of the six before it are kept, as with fmi2Terminated
    assert rows.shape == (7, 4) and np.array_equal(rows[:, 1], np.arange(7))
    assert result.summary["outcome"]["terminated_by"] == "osc"


def _refusal(fmus, key: str, capsys) -> str:
    from orchestrator.cli import main

    path = _scenario(fmus["tmp"], key, f"stop_time: 0.1\ncomponents:\n  osc:\n    fmu: {fmus[key]}\n")
    assert main(["run", str(path), "--out", str(fmus["tmp"] / f"{key}_out")]) == 2
    err = capsys.readouterr().err.strip()
    assert "Traceback" not in err and "\n\n" not in err and str(fmus[key]) in err
    return err


def test_an_fmu_with_clocks_is_refused_naming_what_is_not_supported(fmus, capsys):
    err = _refusal(fmus, "clocked", capsys)
    assert "clocks" in err and "tick" in err and "not supported" in err
    with pytest.raises(UserError, match='does not say hasEventMode="true": clocks tick in Event Mode only'):
        load_model(fmus["clocked"])


def test_an_fmi3_fmu_without_co_simulation_is_refused(fmus, capsys):
    err = _refusal(fmus, "exchange_only", capsys)
    assert "no co-simulation interface" in err


def test_integer_parameters_take_their_fmi3_types_range():
    from orchestrator.fmi.fmu import Variable, coerce_value

    def var(fmi3_type):
        return Variable("n", 0, "Integer", "parameter", "fixed", None, None, "", fmi3_type=fmi3_type)

    assert coerce_value(var("UInt8"), 255) == 255 and coerce_value(var("Int64"), -2 ** 40) == -2 ** 40
    assert coerce_value(var("UInt64"), 2 ** 64 - 1) == 2 ** 64 - 1
    for fmi3_type, value in (("UInt8", 256), ("UInt8", -1), ("Int16", 2 ** 15), ("UInt64", 2 ** 64)):
        with pytest.raises(ValueError, match=f"FMI 3.0 {fmi3_type} holds"):
            coerce_value(var(fmi3_type), value)


def test_a_failing_fmi3_call_is_named_with_the_fmus_log(fmus):
    path = _scenario(fmus["tmp"], "refused", f"""stop_time: 0.05
components:
  osc:
    fmu: {fmus['osc']}
    parameters: {{omega: 0.0}}
""")
    out = orchestrator.run(path).outcome
    assert out.status == "failed" and out.component == "osc"
    assert out.reason.startswith("fmi3ExitInitializationMode returned error in osc")
    assert out.fmu_log == ["[error] Oscillator3: parameter omega = 0: must be > 0"]


def test_a_mixed_fmi2_and_fmi3_hover_equals_the_all_fmi2_hover():
    """Issue 22's check: the Section 3.4 hover with the plant and the outer loop as the FMI 3.0 twins (arrays
    p[3], v[3], eta[3], ... connected by element to FMI 2.0 scalars) and the reference and inner loop as FMI 2.0
    twins flies the all-FMI-2.0 hover bit for bit (which equals the Python hover: tests/test_all_native.py)."""
    import yaml

    shipped = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
    fmi2 = orchestrator.run(shipped, set=["implementation=native", "stop_time=2.0"])
    raw = yaml.safe_load(yaml.safe_dump(orchestrator.load(shipped).raw))
    raw.update(implementation="native", stop_time=2.0)
    for name, twin in (("plant", "QuadrotorPlantC"), ("outer", "OuterLoopC")):
        raw["components"][name]["fmu"] = str(build.build_fmi3_fmu(twin).path)
    mixed = orchestrator.run(raw)
    assert fmi2.outcome.status == mixed.outcome.status == "completed", mixed.outcome.reason
    versions = {name: load_model(Path(c["fmu"])).fmi_version for name, c in mixed.summary["components"].items()}
    assert versions == {"ref": "2.0", "inner": "2.0", "outer": "3.0", "plant": "3.0"}, versions
    assert fmi2.labels == mixed.labels
    a, b = np.asarray(fmi2.rows, dtype=float), np.asarray(mixed.rows, dtype=float)
    assert a.shape == b.shape and a.shape[0] > 100 and a.tobytes() == b.tobytes()
