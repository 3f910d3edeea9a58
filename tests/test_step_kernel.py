"""The step kernel (set changed inputs, doStep, get outputs): the compiled one and its Python implementation
set exactly the same inputs, report failures the same way, and give the master bit-identical results."""
import math
from pathlib import Path

import numpy as np
import pytest

from orchestrator.fmi.fmu import FmuCallError, RealPort, StepKernel, _fmi_step
from orchestrator.engine.simulation import run_scenario
from tests.helpers import fmu_in_initialization, real_port

ROOT = Path(__file__).resolve().parent.parent
IMPLEMENTATIONS = ["c", "python"]


def test_the_compiled_kernel_is_installed():
    # pip install builds it wherever there is a C compiler (the project's machines have one); without it the
    # package still works, at about 1.5 times the time per FMU step, and this test says why
    assert _fmi_step is not None, "orchestrator.fmi._fmi_step was not built: no C compiler when pip installed it?"


def _probe_kernel(probe_fmu, implementation, values=None, in_cols=(0, 1, 2), out_cols=(3, 4, 5, 6, 7, 8)):
    """A probe whose inputs come from columns 0-2 of a 4-row ring (row k at step k) and whose outputs y and
    sets go to columns 3-8 of the next row."""
    model, inst = fmu_in_initialization(probe_fmu, f"probe_{implementation}", values)
    in_port = real_port(model, [f"u[{i}]" for i in (1, 2, 3)])
    out_port = real_port(model, [f"{name}[{i}]" for name in ("y", "sets") for i in (1, 2, 3)])
    in_port.values[:] = [1.0, 2.0, 0.0]
    inst.write_subset(in_port, np.array([0, 1]))  # u[3] not given during initialization
    inst.exit_initialization_mode()
    ring = np.zeros((4, 9))
    kernel = StepKernel(inst, in_port, out_port, 0.1, ring, [0, 0, 0], list(in_cols),
                        None if out_cols is None else list(out_cols), in_port.values.copy(),
                        np.array([True, True, False]), implementation=implementation)
    return inst, kernel, ring, out_port


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
def test_sets_exactly_the_inputs_whose_bits_changed(probe_fmu, implementation):
    inst, kernel, ring, _ = _probe_kernel(probe_fmu, implementation)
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
        ring[k % 4, :3] = values
        assert kernel.call(kernel.state, k, 0.1 * k) == 0
        y, sets = ring[(k + 1) % 4, 3:6], ring[(k + 1) % 4, 6:9]
        assert sets.tolist() == expected_sets, k
        assert y.tobytes() == np.array(values).tobytes(), k  # the FMU has the bits it was given
        assert kernel.last_given().tobytes() == np.array(values).tobytes()
    inst.close()


def _echo_ports(probe_fmu, implementation, outputs):
    """An initialized probe (y = u), a port of its three inputs and one of the outputs y[i] for i in outputs."""
    model, inst = fmu_in_initialization(probe_fmu, f"probe_{implementation}")
    inst.exit_initialization_mode()
    return inst, real_port(model, [f"u[{i}]" for i in (1, 2, 3)]), real_port(model, [f"y[{i}]" for i in outputs])


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
def test_gathers_by_row_offset_and_column_and_scatters_by_column(probe_fmu, implementation):
    inst, in_port, out_port = _echo_ports(probe_fmu, implementation, (3, 1))
    ring = np.arange(8 * 5, dtype=float).reshape(8, 5)  # value 5 r + c at row r, column c
    kernel = StepKernel(inst, in_port, out_port, 0.1, ring, [0, -2, -9], [4, 0, 2], [1, 3], np.zeros(3),
                        np.zeros(3, bool), implementation=implementation)
    assert kernel.call(kernel.state, 10, 1.0) == 0
    # u = ring[10 & 7, 4], ring[8 & 7, 0], ring[1 & 7, 2] = 14, 0, 7; y[3] -> column 1, y[1] -> column 3 of row 3
    assert ring[3].tolist() == [15.0, 7.0, 17.0, 14.0, 19.0]
    inst.close()


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
def test_failure_code_names_the_call(probe_fmu, implementation):
    inst, kernel, ring, _ = _probe_kernel(probe_fmu, implementation, {"fail_at": 0.25})
    codes = [kernel.call(kernel.state, k, 0.1 * k) for k in range(3)]
    assert codes[:2] == [0, 0]
    assert codes[2] == (2 << 4) | 3  # fmi2DoStep returned error (a step that raised; discard would mean "stop")
    with pytest.raises(FmuCallError, match="fmi2DoStep returned error in probe_") as err:
        inst.fail(codes[2])
    assert "probe failure requested at t=0.25" in str(err.value)
    inst.close()


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
def test_inputs_count_as_given_only_once_set_real_succeeded(probe_fmu, implementation):
    model, inst = fmu_in_initialization(probe_fmu, f"probe_{implementation}")
    inst.exit_initialization_mode()
    bogus = RealPort([model.variables["u[1]"].vr, 999_999])  # no such value reference: fmi2SetReal fails
    ring = np.ones((2, 2))
    kernel = StepKernel(inst, bogus, RealPort([]), 0.1, ring, [0, 0], [0, 1], [], np.zeros(2), np.zeros(2, bool),
                        implementation=implementation)
    code = kernel.call(kernel.state, 0, 0.0)
    assert code >> 4 == 1 and code & 15 > 1  # fmi2SetReal, above warning
    assert np.isnan(kernel.last_given()).all()  # so a caller that goes on would set them again
    with pytest.raises(FmuCallError, match="fmi2SetReal returned"):
        inst.fail(code)
    inst.close()


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
def test_strided_index_arrays_are_read_as_their_values(probe_fmu, implementation):
    inst, in_port, out_port = _echo_ports(probe_fmu, implementation, (1, 2))
    ring = np.arange(4 * 5, dtype=float).reshape(4, 5)
    cols = np.array([0, 10**6, 1, 10**6, 2, 10**6])[::2]  # a strided view of 0, 1, 2
    outs = np.array([3, 0, 4, 0])[::2]  # 3, 4
    kernel = StepKernel(inst, in_port, out_port, 0.1, ring, np.zeros(6, dtype=np.int64)[::2], cols, outs,
                        np.zeros(3), np.zeros(3, bool), implementation=implementation)
    assert kernel.call(kernel.state, 0, 0.0) == 0
    assert ring[1].tolist() == [5.0, 6.0, 7.0, 0.0, 1.0]  # y = u = ring[0, 0:3]; y[1], y[2] -> columns 3, 4
    inst.close()


def test_layouts_that_do_not_fit_are_refused(probe_fmu):
    inst, kernel, ring, out_port = _probe_kernel(probe_fmu, "python")
    in_port = RealPort([0, 1, 2])
    cases = [
        (np.zeros((3, 9)), [0, 0, 0], [0, 1, 2], "2\\*\\*n rows"),
        (np.zeros((4, 9), dtype=np.float32), [0, 0, 0], [0, 1, 2], "float64"),
        (ring, [0, 0], [0, 1, 2], "needs 3 input offsets"),
        (ring, [0, 0, 0], [0, 1, 9], "column out of range 0..8"),
        (np.broadcast_to(np.zeros(9), (4, 9)), [0, 0, 0], [0, 1, 2], "writeable|C-contiguous"),
    ]
    for array, offsets, cols, message in cases:
        with pytest.raises(ValueError, match=message):
            StepKernel(inst, in_port, out_port, 0.1, array, offsets, cols, None, np.zeros(3), np.zeros(3, bool))
    with pytest.raises(ValueError, match="needs 6 output columns"):
        StepKernel(inst, in_port, out_port, 0.1, ring, [0, 0, 0], [0, 1, 2], [3, 4], np.zeros(3), np.zeros(3, bool))
    inst.close()


SCENARIOS = [
    ("chapter3/section_3_4_hover.yaml", "stop_time=2"),  # gathered inputs from several rows
    # delays, five FMUs: 1 s holds five periods of its 0.2 s delay
    ("chapter4/section_4_5_1_known_delay_predictor_full_plant.yaml", "stop_time=1"),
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
    import orchestrator.fmi.fmu

    monkeypatch.delenv("QCS_STEP_KERNEL", raising=False)  # the default choice, whatever the caller's shell says
    path = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
    compiled = run_scenario(path, overrides=["stop_time=0.5"], write=False, progress=False)
    assert "step kernel" not in capsys.readouterr().err
    monkeypatch.setattr(orchestrator.fmi.fmu, "_fmi_step", None)  # as installed without a C compiler
    fallback = run_scenario(path, overrides=["stop_time=0.5"], write=False, progress=False)
    err = capsys.readouterr().err
    assert "the compiled step kernel (orchestrator.fmi._fmi_step) is not installed" in err
    assert fallback.summary["step_kernel"] == "python" and compiled.summary["step_kernel"] == "c"
    assert fallback.rows.tobytes() == compiled.rows.tobytes()
