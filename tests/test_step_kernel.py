"""The step kernel (set changed inputs, doStep, get outputs): the compiled one and its Python implementation
set exactly the same inputs, report failures the same way, and give the master bit-identical results."""
import math
from pathlib import Path

import numpy as np
import pytest

from orchestrator.fmu import FmuCallError, RealPort, StepKernel, _fmi_step
from orchestrator.run import run_scenario
from tests.helpers import fmu_in_initialization

ROOT = Path(__file__).resolve().parent.parent
IMPLEMENTATIONS = ["c", "python"]


def test_the_compiled_kernel_is_installed():
    # pip install builds it wherever there is a C compiler (the project's machines have one); without it the
    # package still works, 10 % slower per FMU step, and this test says why
    assert _fmi_step is not None, "orchestrator._fmi_step was not built: no C compiler when pip installed it?"


def _probe_kernel(probe_fmu, implementation, values=None):
    model, inst = fmu_in_initialization(probe_fmu, f"probe_{implementation}", values)
    in_port = RealPort([model.variables[f"u[{i}]"].vr for i in (1, 2, 3)])
    out_port = RealPort([model.variables[f"{name}[{i}]"].vr for name in ("y", "sets") for i in (1, 2, 3)])
    in_port.values[:] = [1.0, 2.0, 0.0]
    inst.write_subset(in_port, np.array([0, 1]))  # u[3] not given during initialization
    inst.exit_initialization_mode()
    rows = [np.zeros(3), np.zeros(3)]
    outs = [np.zeros(6), np.zeros(6)]
    kernel = StepKernel(inst, in_port, rows, out_port, outs, 0.1, in_port.values.copy(),
                        np.array([True, True, False]), implementation=implementation)
    return inst, kernel, rows, outs


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
def test_sets_exactly_the_inputs_whose_bits_changed(probe_fmu, implementation):
    inst, kernel, rows, outs = _probe_kernel(probe_fmu, implementation)
    sequence = [
        ([1.0, 2.0, 0.0], [1, 1, 1]),  # u[3] was never given: set although 0.0 is its start value
        ([1.0, 5.0, 0.0], [1, 2, 1]),
        ([-0.0, 5.0, 0.0], [2, 2, 1]),  # -0.0 after 1.0
        ([0.0, 5.0, -0.0], [3, 2, 2]),  # 0.0 after -0.0 and -0.0 after 0.0: different bits, set
        ([0.0, math.nan, -0.0], [3, 3, 2]),
        ([0.0, math.nan, -0.0], [3, 3, 2]),  # the same NaN again: not set
        ([7.0, 8.0, 9.0], [4, 4, 3]),  # all changed: one call with every input
    ]
    for k, (values, expected_sets) in enumerate(sequence):
        rows[k % 2][:] = values
        assert kernel.call(kernel.state, k % 2, k % 2, 0.1 * k) == 0
        y, sets = outs[k % 2][:3], outs[k % 2][3:]
        assert sets.tolist() == expected_sets, k
        assert y.tobytes() == np.array(values).tobytes(), k  # the FMU has the bits it was given
        assert kernel.last_given().tobytes() == np.array(values).tobytes()
    inst.close()


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
def test_failure_code_names_the_call(probe_fmu, implementation):
    inst, kernel, rows, outs = _probe_kernel(probe_fmu, implementation, {"fail_at": 0.25})
    codes = [kernel.call(kernel.state, 0, 0, 0.1 * k) for k in range(3)]
    assert codes[:2] == [0, 0]
    assert codes[2] == (2 << 4) | 2  # fmi2DoStep returned discard (what pythonfmu returns when do_step raises)
    with pytest.raises(FmuCallError, match="fmi2DoStep returned discard in probe_") as err:
        inst.fail(codes[2])
    assert "probe failure requested at t=0.25" in str(err.value)
    inst.close()


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
def test_a_buffer_index_out_of_range_is_an_error_not_a_crash(probe_fmu, implementation):
    inst, kernel, rows, outs = _probe_kernel(probe_fmu, implementation)
    for in_row, out_row in ((2, 0), (0, 2), (-1, 0)):
        if implementation == "python" and in_row == -1:
            continue  # a Python list takes -1 as its last item
        with pytest.raises(IndexError):
            kernel.call(kernel.state, in_row, out_row, 0.0)
    inst.close()


def test_buffers_must_fit_the_ports(probe_fmu):
    inst, kernel, rows, outs = _probe_kernel(probe_fmu, "python")
    with pytest.raises(ValueError, match="contiguous float64 of length 3"):
        StepKernel(inst, RealPort([0, 1, 2]), [np.zeros(4)], RealPort([]), [np.zeros(0)], 0.1, np.zeros(3),
                   np.zeros(3, bool))
    inst.close()


SCENARIOS = [
    ("chapter3/section_3_4_hover.yaml", "stop_time=2"),  # gathered inputs from several rows
    ("chapter4/section_4_5_1_known_delay_predictor_full_plant.yaml", "stop_time=2"),  # delays, five FMUs
    ("chapter4/section_4_5_2_visual_servoing.yaml", "stop_time=2"),  # a camera at half the rate
]


@pytest.mark.parametrize("scenario,override", SCENARIOS)
def test_both_kernels_give_the_master_the_same_bits(scenario, override, monkeypatch):
    rows = {}
    for implementation in IMPLEMENTATIONS:
        monkeypatch.setenv("QCS_STEP_KERNEL", implementation)
        r = run_scenario(ROOT / "scenarios" / scenario, overrides=[override], write=False, progress=False)
        assert r.outcome.status == "completed", r.outcome.reason
        assert r.summary["step_kernel"] == implementation
        rows[implementation] = r.rows
    assert rows["c"].shape == rows["python"].shape
    assert rows["c"].tobytes() == rows["python"].tobytes()


def test_both_kernels_hold_a_slow_state_output_alike(write_scenario, monkeypatch):
    # a slow component without feedthrough publishes through the master's port buffer, one step late
    path = write_scenario("""
stop_time: 1.0
base_step: 0.01
components:
  src: {fmu: SignalSource, parameters: {shape: sine, amplitude: 1.0, frequency: 1.3}}
  integ:
    fmu: LinearStateSpace
    step: 0.03
    direct_feedthrough: false
    parameters: {A: [[-1.0]], B: [[1.0]], C: [[1.0]]}
connections:
  - {from: src.y, to: "integ.u[1]", delay: 0.03}
record:
  variables: [src.y, "integ.y[1]"]
""")
    rows = {}
    for implementation in IMPLEMENTATIONS:
        monkeypatch.setenv("QCS_STEP_KERNEL", implementation)
        rows[implementation] = run_scenario(path, write=False).rows
    assert len(np.unique(rows["c"][:, 2])) > 30  # the integrator did move
    assert rows["c"].tobytes() == rows["python"].tobytes()


def test_without_the_compiled_kernel_the_run_says_so_and_matches(monkeypatch, capsys):
    import orchestrator.fmu

    path = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
    compiled = run_scenario(path, overrides=["stop_time=0.5"], write=False, progress=False)
    assert "step kernel" not in capsys.readouterr().err
    monkeypatch.setattr(orchestrator.fmu, "_fmi_step", None)  # as installed without a C compiler
    fallback = run_scenario(path, overrides=["stop_time=0.5"], write=False, progress=False)
    err = capsys.readouterr().err
    assert "the compiled step kernel (orchestrator._fmi_step) is not installed" in err
    assert fallback.summary["step_kernel"] == "python" and compiled.summary["step_kernel"] == "c"
    assert fallback.rows.tobytes() == compiled.rows.tobytes()
