"""The compiled step kernel calls an FMI 3.0 FMU itself also where a component's ports hold part of an array or a
Float32 variable (issue 22, "Import": the compiled step kernel): it sets and gets the whole variables touched,
the elements outside the port at the values last given. Subject: Oscillator3, written by hand in C
(tests/fmi3_test_fmu/). Two oscillators coupled by single elements of their arrays, in reversed order, and
through the Float32 input f run in the compiled kernel, bit for bit as in its Python implementation and in the
per-step loop, and equal to the equations stepped in numpy."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from orchestrator.fmi import fmu as fmu_module
from tests.fmi3_test_libraries import OSCILLATOR, compiled, zip_fmu
from tests.test_fmi3_import import _oscillator_step

pytestmark = pytest.mark.skipif(fmu_module._fmi_step is None, reason="needs the compiled step kernel")

SOURCES = Path(__file__).parent / "fmi3_test_fmu"
H = 0.01


@pytest.fixture(scope="module")
def scenario(tmp_path_factory) -> Path:
    tmp = tmp_path_factory.mktemp("fmi3_kernel")
    osc = zip_fmu(tmp / "Oscillator3.fmu", (SOURCES / "modelDescription.xml").read_bytes(), compiled(OSCILLATOR),
                  "Oscillator3")
    path = tmp / "partial.yaml"
    # b.u[1] is not connected: its start 0.1 (not the FMU's 0) must reach the FMU with every b.u[2] set
    path.write_text(f"""name: partial
description: FMI 3 ports with part of an array and a Float32
base_step: {H!r}
stop_time: 0.3
algorithm: jacobi
components:
  a:
    fmu: {osc}
    parameters: {{omega: 3.0, zeta: 0.2, x0: [0.5, 0.2]}}
  b:
    fmu: {osc}
    parameters: {{omega: 1.5, zeta: 0.5, x0: [-0.25, 0.0]}}
    start: {{u: [0.1, 0.0]}}
connections:
  - from: a.x[2]
    to: b.u[2]
  - from: a.x[1]
    to: b.f
  - from: b.x[1]
    to: a.u[1]
record:
  interval: {H}
  variables: [a.x, b.x]
""")
    return path


def _run(scenario: Path, monkeypatch, stepping: str | None):
    from orchestrator.engine.simulation import simulate
    from orchestrator.scenario.schema import load_scenario
    from orchestrator.scenario.system import resolve

    if stepping is None:
        monkeypatch.delenv("QCS_STEP_KERNEL", raising=False)
    else:
        monkeypatch.setenv("QCS_STEP_KERNEL", stepping)
    master, result, outcome = simulate(resolve(load_scenario(scenario, [])))
    assert outcome.status == "completed", outcome.reason
    return {r.name: r.kernel.implementation for r in master.runners}, np.asarray(result.rows, dtype=float)


def test_partial_arrays_and_float32_run_in_the_compiled_kernel_with_the_python_kernels_bits(scenario, monkeypatch):
    kernels, block = _run(scenario, monkeypatch, None)
    assert kernels == {"a": "c", "b": "c"}
    assert _run(scenario, monkeypatch, "c-step")[1].tobytes() == block.tobytes()
    kernels, python = _run(scenario, monkeypatch, "python")
    assert kernels == {"a": "python", "b": "python"}
    assert python.tobytes() == block.tobytes()
    # the equations: every input at t_k is its source at t_k (Jacobi; no output feeds through)
    a, b = np.array([0.5, 0.2]), np.array([-0.25, 0.0])
    expected = [np.concatenate([a, b])]
    for _ in range(30):
        a, b = _oscillator_step(a, [b[0], 0.0], 0.0, 3.0, 0.2), _oscillator_step(b, [0.1, a[1]], a[0], 1.5, 0.5)
        expected.append(np.concatenate([a, b]))
    assert block.shape == (31, 5) and np.array_equal(block[:, 1:], np.array(expected))
