"""Exact delay margins by the crossing-frequency method (Section 4.2.2, Theorem 4.4)."""
import math

import numpy as np
import pytest

from orchestrator.analysis import frequency as fq
from orchestrator.errors import UserError

MARGIN_4_3 = 2 * math.pi / (3 * math.sqrt(3))


def test_scalar_4_3_margin_is_2pi_over_3sqrt3():
    """x' = -x - 2x(t - D): omega = sqrt 3, D = 2 pi / (3 sqrt 3), W'(omega) = 2 sqrt 3 > 0 (destabilizing)."""
    r = fq.scalar_delay_margin(-1.0, -2.0)
    assert r.stable_at_zero
    assert r.margin == pytest.approx(MARGIN_4_3, abs=1e-12)
    assert abs(r.margin - MARGIN_4_3) < 1e-6
    assert r.omega == pytest.approx(math.sqrt(3), abs=1e-12)
    assert [c.direction for c in r.crossings] == ["destabilizing"]


@pytest.mark.parametrize("method", ["pencil", "sweep"])
def test_state_space_methods_reproduce_the_scalar_margin(method):
    r = fq.state_space_margin([[-1.0]], [[-2.0]], method=method)
    assert r.margin == pytest.approx(MARGIN_4_3, abs=1e-10)
    assert r.crossings[0].direction == "destabilizing"


def test_example_4_2_delay_independent_and_unstable_cases():
    """(4.2) x' = -x + b x(t - D): stable for every D iff |b| < 1; b > 1 is unstable already at D = 0."""
    assert fq.scalar_delay_margin(-1.0, 0.5).margin == math.inf
    assert fq.scalar_delay_margin(-1.0, -0.99).margin == math.inf
    r = fq.scalar_delay_margin(-1.0, 1.5)
    assert not r.stable_at_zero and r.margin == 0.0
    assert fq.state_space_margin([[-1.0]], [[0.5]]).margin == math.inf


def test_transfer_function_loop_double_integrator():
    """L(s) = (3s + 2)/s^2 (u = -2p - 3v on p'' = u): omega^4 = 9 omega^2 + 4, D = atan(3 omega / 2) / omega."""
    w = math.sqrt((9 + math.sqrt(97)) / 2)
    exact = math.atan(3 * w / 2) / w
    r = fq.transfer_function_margin([3.0, 2.0], [1.0, 0.0, 0.0])
    assert r.margin == pytest.approx(exact, abs=1e-12) and r.omega == pytest.approx(w, abs=1e-12)
    # the same loop in state space, and the 6-state N^psi outer loop with K = -[2I, 3I] (Figure 4.4)
    assert fq.state_space_margin([[0, 1], [0, 0]], [[0, 0], [-2, -3]]).margin == pytest.approx(exact, abs=1e-10)
    for method in ("pencil", "sweep"):
        assert fq.npsi_linear_loop_margin((2, 3), method=method).margin == pytest.approx(exact, abs=1e-10)


def test_figure_4_4_outer_loop_alone_is_stable_at_0_2_s():
    """The errata: the linear outer loop with u = -2p - 3v tolerates 0.442 s, also with a yaw rate of 0.1 rad/s."""
    for psi_dot in (0.0, 0.1, -0.1):
        assert fq.npsi_linear_loop_margin((2, 3), psi_dot=psi_dot).margin > 0.4


@pytest.mark.parametrize("psi_dot", [0.0, 0.1])
def test_npsi_methods_agree_and_spectral_check_brackets_the_margin(psi_dot):
    A, Ad = fq.npsi_linear_loop((2, 3), psi_dot)
    r1 = fq.state_space_margin(A, Ad, method="pencil")
    r2 = fq.state_space_margin(A, Ad, method="sweep")
    assert r1.margin == pytest.approx(r2.margin, rel=1e-10)
    assert fq.rightmost_root(A, Ad, r1.margin * (1 - 1e-3)).real < 0 < fq.rightmost_root(A, Ad,
                                                                                         r1.margin * (1 + 1e-3)).real


def test_random_systems_pencil_sweep_and_spectral_agree():
    rng = np.random.default_rng(1)
    checked = 0
    for _ in range(25):
        n = int(rng.integers(1, 4))
        A, Ad = rng.normal(size=(n, n)), rng.normal(size=(n, n))
        r1 = fq.state_space_margin(A, Ad)
        if not r1.stable_at_zero:
            continue
        r2 = fq.state_space_margin(A, Ad, method="sweep")
        if math.isinf(r1.margin):
            assert math.isinf(r2.margin)
            assert fq.rightmost_root(A, Ad, 3.0, N=40).real < 0
            continue
        assert r1.margin == pytest.approx(r2.margin, rel=1e-9)
        below = fq.rightmost_root(A, Ad, r1.margin * (1 - 1e-3), N=40).real
        above = fq.rightmost_root(A, Ad, r1.margin * (1 + 1e-3), N=40).real
        assert below < 0 < above
        checked += 1
    assert checked >= 5


def test_constant_chi_margins_cover_zero_and_bounds():
    A0, A1 = fq.npsi_blocks()
    A, Ad = fq.npsi_linear_loop((2, 3))
    out = fq.constant_chi_margins(A0, A1, 1.0, Ad, 0.1)
    assert {-0.1, 0.0, 0.1} <= set(out)
    assert out[0.0].margin == pytest.approx(fq.npsi_linear_loop_margin((2, 3)).margin)


def test_bad_input():
    with pytest.raises(UserError, match="neutral"):
        fq.quasi_polynomial_margin([1.0, 1.0], [2.0, 0.0])
    with pytest.raises(UserError, match="same size"):
        fq.state_space_margin(np.eye(2), np.eye(3))
    with pytest.raises(UserError, match="method"):
        fq.state_space_margin([[-1.0]], [[-2.0]], method="nyquist")
    with pytest.raises(UserError):
        fq.npsi_linear_loop(np.zeros((2, 2)))


def test_margin_result_json():
    import json

    d = json.loads(fq.scalar_delay_margin(-1, 0.5).to_json())
    assert d["margin"] == "inf" and d["stable_at_zero"] is True
