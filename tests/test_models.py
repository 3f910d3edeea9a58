"""Model math of the generic blocks against independent implementations (scipy)."""
import numpy as np
import pytest
import scipy.linalg
import scipy.signal

from fmus.models.gain_sum import GainSum
from fmus.models.linear_state_space import LinearStateSpace
from fmus.models.matrix_exponential import expm, zoh_discretize
from fmus.models.signal_source import SignalSource


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("scale", [1e-3, 1.0, 30.0])
def test_expm_matches_scipy(seed, scale):
    a = np.random.default_rng(seed).normal(size=(6, 6)) * scale
    ref = scipy.linalg.expm(a)
    assert np.allclose(expm(a), ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())


def test_zoh_matches_scipy_cont2discrete_for_singular_a():
    a = np.array([[0.0, 1.0], [0.0, 0.0]])  # double integrator: A is singular, Van Loan still exact
    b = np.array([[0.0], [1.0]])
    phi, gamma = zoh_discretize(a, b, 0.1)
    ref = scipy.signal.cont2discrete((a, b, np.eye(2), np.zeros((2, 1))), 0.1, method="zoh")
    assert np.allclose(phi, ref[0], atol=1e-15)
    assert np.allclose(gamma, ref[1], atol=1e-15)


def test_state_space_is_step_size_independent_for_held_input():
    sys1 = LinearStateSpace([[-1.0, 2.0], [-3.0, -0.5]], [[1.0], [0.5]], [[1.0, 0.0]], [[0.0]], [1.0, -1.0])
    sys2 = LinearStateSpace(sys1.a, sys1.b, sys1.c, sys1.d, [1.0, -1.0])
    u = np.array([0.7])
    for _ in range(100):
        sys1.advance(u, 0.001)
    for _ in range(10):
        sys2.advance(u, 0.01)
    assert np.allclose(sys1.x, sys2.x, rtol=1e-12, atol=1e-14)
    # and both equal the closed-form response x(t) = e^{At}(x0 - x_inf) + x_inf
    x_inf = -np.linalg.solve(sys1.a, sys1.b @ u)
    exact = scipy.linalg.expm(sys1.a * 0.1) @ (np.array([1.0, -1.0]) - x_inf) + x_inf
    assert np.allclose(sys1.x, exact, rtol=1e-12)


def test_state_space_rejects_inconsistent_sizes():
    with pytest.raises(ValueError, match="inconsistent sizes"):
        LinearStateSpace([[1.0]], [[1.0, 2.0]], [[1.0, 1.0]], [[0.0]], [0.0])


def test_gain_sum():
    g = GainSum([[1.0, -1.0], [2.0, 0.0]], [0.5, 0.0])
    assert np.allclose(g.output(np.array([3.0, 1.0])), [2.5, 6.0])


def test_signal_source_shapes():
    assert SignalSource("step", 2.0, 1.0, 0.5).value(0.49) == 1.0
    assert SignalSource("step", 2.0, 1.0, 0.5).value(0.5) == 3.0
    assert SignalSource("ramp", 2.0, 0.0, 1.0).value(1.25) == pytest.approx(0.5)
    assert SignalSource("sine", 1.0, 0.0, 0.0, frequency=0.25).value(1.0) == pytest.approx(1.0)
    assert SignalSource("square", 1.0, 0.0, 0.0, frequency=1.0).value(0.75) == -1.0
    with pytest.raises(ValueError, match="shape"):
        SignalSource("triangle", 1.0, 0.0, 0.0)
