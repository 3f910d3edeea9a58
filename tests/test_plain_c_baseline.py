"""benchmarks/plain_c_baseline.c, the shipped Section 3.4 hover as one plain C loop, computes what the
co-simulation does: compiled with the project's compiler flags, its 20 s trajectory (every recorded signal of the
scenario, every 10 ms) has the bits of the shipped run with the Python FMUs. Bit-identical, not merely close:
it performs the Python models' float operations in their order (CPython's float % and min/max written out, the
same libm), the compiler contracts nothing (no FMA without -mfma, no -ffast-math), and %.17g round-trips doubles."""
import numpy as np
import pytest

import orchestrator
from benchmarks.bench_plain_c_baseline import compile_baseline, run_baseline
from orchestrator.fmi import build
from tests.conftest import ROOT

HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"


@pytest.fixture(scope="module")
def executable(tmp_path_factory):
    target = tmp_path_factory.mktemp("plain_c") / "plain_c_baseline"
    command = compile_baseline(target)
    shared_only = {"-shared", "-fPIC", "-fvisibility=hidden"}
    assert [f for f in build.C_FLAGS if f in command] == [f for f in build.C_FLAGS if f not in shared_only]
    assert not any("fast-math" in a or "fma" in a or a.startswith("-march") for a in command)
    return target


def test_the_plain_c_loop_flies_the_shipped_hover_bit_for_bit(executable):
    r = orchestrator.run(HOVER)
    assert r.outcome.status == "completed"
    cosim = np.asarray(r.rows, dtype=float)
    c, seconds = run_baseline(executable, 20.0)
    assert c.shape == cosim.shape == (2001, 27)
    assert np.array_equal(c[:, 0], np.asarray(r.time))  # the recorded times, every 10 ms
    assert np.abs(c - cosim).max() <= 1e-9  # the bound, which bit-identity meets with room
    assert c[:, 1:].tobytes() == cosim[:, 1:].tobytes()
    assert seconds > 0.0
    # it flew the hover: from 0.47 m away to the set-point
    p = c[:, 1:4]
    assert np.linalg.norm(p[-1] - [0.0, 0.0, -1.2]) < 0.01 < np.linalg.norm(p[0] - [0.0, 0.0, -1.2])
    # and the rotors' lag and inertia torques are in it: without them the flight is another one
    plain = orchestrator.run(HOVER, set={"plant.rotor_inertia_torques": False, "plant.motor_time_constant": 0.0})
    psi = 1 + r.labels.index("plant.eta[3]")
    assert np.abs(np.asarray(plain.rows, dtype=float)[:, psi] - c[:, psi]).max() > 1e-4


def test_a_shorter_flight_is_the_start_of_the_long_one(executable):
    short, _ = run_baseline(executable, 0.5, repeats=2)  # repeats fly again from the same start
    full, _ = run_baseline(executable, 20.0)
    assert short.shape == (51, 27) and short.tobytes() == full[:51].tobytes()
