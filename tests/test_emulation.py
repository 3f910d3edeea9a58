"""Emulation conditions (5.5)-(5.9) and the binary search of Remark 5.6 (Table 5.1: M2 = 5.0, M1 = 0.72)."""
import math

import pytest
import scipy.optimize

from orchestrator.analysis.emulation import conditions, emulation_bound, m1_interval
from orchestrator.errors import UserError

S3 = math.sqrt(3.0)


def test_table_5_1_eps_0_gives_0_144_limited_by_5_8():
    """Section 5.4: "the most tolerant delay is 0.14 s" with M2 = 5, M1 = 0.72: 0.14422 s at eps = 0, where (5.8)
    is sqrt3 M2 D^2 + sqrt3 M1 D <= M1/2, a quadratic."""
    r = emulation_bound(0.0, 5.0, 0.72)
    a, b, c = S3 * 5.0, S3 * 0.72, -0.36
    exact = (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)
    assert r.d_max == pytest.approx(exact, abs=1e-10)
    assert round(r.d_max, 2) == 0.14 and r.binding == ["(5.8)"]
    assert all(c.holds for c in r.conditions)


def test_table_5_1_eps_0_1_gives_0_1395_limited_by_5_6():
    r = emulation_bound(0.1, 5.0, 0.72)

    def g56(D):
        c = conditions(D, 0.1, 5.0, 0.72)[1]
        return c.lhs - c.rhs
    assert r.d_max == pytest.approx(scipy.optimize.brentq(g56, 0.0, 0.2, xtol=1e-14), abs=1e-10)
    assert round(r.d_max, 2) == 0.14 and r.binding == ["(5.6)"]


def test_choosing_m1_eps_0_is_one_over_4_sqrt3_and_table_m1_is_the_optimum():
    """Remark 5.6 without M1: a(D)^2 = sqrt3 c(D) at eps = 0 gives D = 1/(4 sqrt3) with M1/M2 = 1/(4 sqrt3)."""
    r = emulation_bound(0.0, 5.0)
    assert r.m1_chosen
    assert r.d_max == pytest.approx(1 / (4 * S3), abs=1e-9)
    assert r.M1 == pytest.approx(5.0 / (4 * S3), abs=1e-6)   # 0.7217: Table 5.1 rounds it to 0.72
    lo, hi = r.m1_range
    assert lo <= hi and hi - lo < 1e-6


def test_choosing_m1_does_not_depend_on_m2():
    d = [emulation_bound(0.1, m2).d_max for m2 in (1.0, 5.0, 20.0)]
    assert max(d) - min(d) < 1e-9
    assert d[0] == pytest.approx(0.14024, abs=1e-5)


def test_bisection_is_the_boundary_of_the_conditions():
    for eps, m1 in ((0.0, 0.72), (0.1, 0.72), (0.3, 0.5)):
        r = emulation_bound(eps, 5.0, m1)
        assert all(c.holds for c in conditions(r.d_max * (1 - 1e-6), eps, 5.0, m1))
        assert not all(c.holds for c in conditions(r.d_max * (1 + 1e-6), eps, 5.0, m1))
    assert m1_interval(0.15, 0.0, 5.0) is None and m1_interval(0.1, 0.0, 5.0) is not None


def test_lmi_5_9_caps_the_search():
    r = emulation_bound(0.0, 5.0, 0.72, lmi_bound=0.1)
    assert r.d_max == 0.1 and r.binding == ["(5.9)"]
    assert emulation_bound(0.0, 5.0, 0.72).lmi_bound == pytest.approx(3 / 11)


def test_bad_input():
    with pytest.raises(UserError, match="no delay"):
        emulation_bound(0.0, 5.0, 2.0)          # sqrt3 M1 > L2 / 2: (5.7) fails for every D
    with pytest.raises(UserError):
        emulation_bound(0.0, -1.0, 0.72)
    with pytest.raises(UserError):
        emulation_bound(0.0, 5.0, 0.72, L2=6.0)


def test_cli_emulation_json(capsys):
    import argparse
    import json

    from orchestrator.cli.lmi import register, run

    parser = argparse.ArgumentParser(prog="orchestrator")
    register(parser.add_subparsers(dest="command", required=True))
    assert run(parser.parse_args(["lmi", "emulation", "--m2", "5.0", "--m1", "0.72"])) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["epsilon"] == 0.0 and round(out["d_max"], 4) == 0.1442 and out["binding"] == ["(5.8)"]
