"""Validation scenario of Section 4.2.2: x' = -x + u, u = -2 x(t - D), from the CLI.

The exact delay margin is 2 pi / (3 sqrt 3) = 1.2092 s. Beyond checking stable/unstable, the growth or decay
rate of the co-simulated |x| is compared with the rightmost root of the characteristic equation
s + 1 + 2 exp(-D s) = 0, computed independently here.
"""
import json

import numpy as np
import pytest
import scipy.optimize

from orchestrator.engine.results import read_series
from tests.conftest import ROOT
from tests.helpers import run_cli

SCENARIOS = ROOT / "scenarios" / "validation"


def rightmost_root(delay: float) -> complex:
    """Rightmost root of s + 1 + 2 e^{-D s}, by Newton from the crossing point at D = 2 pi/(3 sqrt 3)."""
    def f(z):
        s = complex(z[0], z[1])
        v = s + 1 + 2 * np.exp(-delay * s)
        return [v.real, v.imag]
    sol = scipy.optimize.fsolve(f, [0.0, np.sqrt(3.0)], xtol=1e-13)
    return complex(sol[0], sol[1])


def envelope_rate(t, x, t0, t1):
    """Exponential rate of the peaks of |x| between t0 and t1 (least squares on log of local maxima)."""
    a = np.abs(x)
    peaks = [i for i in range(1, len(a) - 1) if a[i] >= a[i - 1] and a[i] > a[i + 1] and t0 <= t[i] <= t1]
    return np.polyfit(t[peaks], np.log(a[peaks]), 1)[0]


@pytest.mark.parametrize("name,delay,stable", [("scalar_delay_stable", 1.0, True),
                                               ("scalar_delay_unstable", 1.4, False)])
def test_scalar_delay_system_from_cli(tmp_path, name, delay, stable):
    out = tmp_path / name
    res = run_cli("run", str(SCENARIOS / f"{name}.yaml"), "--out", str(out))
    assert res.returncode == 0, res.stderr
    labels, rows = read_series(out)
    t, x = rows[:, 0], rows[:, labels.index("plant.x[1]")]
    early = np.abs(x[(t >= 5) & (t < 15)]).max()
    late = np.abs(x[(t >= 30) & (t <= 40)]).max()
    if stable:
        assert late < 0.2 * early
    else:
        assert late > 2.0 * early
    # the envelope follows the rightmost characteristic root (h = 0.01 s adds a hold latency of ~h/2)
    sigma = rightmost_root(delay).real
    assert (sigma < 0) == stable
    assert envelope_rate(t, x, 10.0, 40.0) == pytest.approx(sigma, abs=0.01)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"]["status"] == "completed"
    (conn,) = [c for c in summary["connections"] if c["to"] == "plant.u[1]"]
    assert conn["delay_s"] == delay and conn["algorithmic_lag_steps"] == 0


def test_margin_value_is_the_crossing_delay():
    # D_c = 2 pi / (3 sqrt 3): the root is on the imaginary axis at omega = sqrt 3
    root = rightmost_root(2 * np.pi / (3 * np.sqrt(3)))
    assert abs(root.real) < 1e-9 and root.imag == pytest.approx(np.sqrt(3))
