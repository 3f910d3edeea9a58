"""LMIs (4.19), (4.29), (4.38), (5.9): the thesis numbers, solver agreement, the numpy certificates, the exact
frequency-domain margins as upper limits, the printed gains, and the ``orchestrator lmi`` command."""
import argparse
import json
import math

import numpy as np
import pytest
import yaml

from orchestrator.analysis import frequency as fq
from orchestrator.analysis import lmi
from orchestrator.cli.lmi import register, run
from orchestrator.errors import UserError

SOLVERS = ("CLARABEL", "SCS")


@pytest.fixture(scope="module")
def known():
    return {s: lmi.known_delay_lmi(0.1, solver=s) for s in SOLVERS}


@pytest.fixture(scope="module")
def lam():
    return {s: lmi.unknown_lambda_lmi(0.1, 0.95, 1.05, solver=s) for s in SOLVERS}


@pytest.fixture(scope="module")
def delay_largest():
    return {s: lmi.unknown_delay_lmi(0.18, None, 0.1, solver=s) for s in SOLVERS}


def _assert_certified(r, tol=1e-6):
    assert r.feasible and r.status in ("optimal", "optimal_inaccurate")
    assert r.eig_margin > -1e-6                         # numpy: the LMI holds at (gains, bound)
    assert r.certified_bound >= r.bound - tol           # numpy: the gains admit the bound
    assert r.certified_bound - r.bound < 1e-4


# ---------------------------------------------------------------------------------------------- (4.19)
def test_4_19_eps_0_1_gives_0_300_with_both_solvers(known):
    for r in known.values():
        assert round(r.bound, 3) == 0.300
        assert r.gains["Ke"].shape == (6, 6)
        _assert_certified(r)
    assert abs(known["CLARABEL"].bound - known["SCS"].bound) < 1e-4


def test_4_19_bound_below_exact_margin_of_its_error_system(known):
    """e' = (lambda A1 + chi A0) e + K_e e(t - D): the exact margin (any constant |chi| <= eps) is above D_max,
    for each solver's K_e (the optimum is not unique)."""
    for r in known.values():
        check = r.cross_check()
        assert check["ok"] and len(check["systems"]) == 3
        A0, A1 = fq.npsi_blocks()
        exact = fq.state_space_margin(A1, r.gains["Ke"]).margin
        assert r.bound <= exact


def test_4_19_printed_gain_is_feasible_and_near_optimal(known):
    assert np.linalg.eigvalsh(lmi.lmi_419_matrix(lmi.KE_4_5_1, 0.3, 0.1))[-1] < 0
    bound = lmi.known_delay_gain_bound(lmi.KE_4_5_1, 0.1)
    assert 0.3 < bound <= known["CLARABEL"].bound + 1e-9
    assert bound <= fq.state_space_margin(lmi.motion_model("pv").A1, lmi.KE_4_5_1).margin


def test_4_19_smaller_eps_larger_bound():
    assert lmi.known_delay_lmi(0.0).bound > lmi.known_delay_lmi(0.1).bound > lmi.known_delay_lmi(0.5).bound


# ---------------------------------------------------------------------------------------------- (5.9)
@pytest.mark.parametrize("eps,printed", [(0.1, 0.2609), (0.0, 0.2727)])
def test_5_9_solver_closed_form_bisection(eps, printed):
    closed = lmi.chapter5_closed_form(eps)
    assert closed == pytest.approx(3 / (11 + 5 * eps), abs=0)
    assert round(closed, 4) == printed
    assert lmi.chapter5_bisection(eps) == pytest.approx(closed, abs=1e-10)
    rs = {s: lmi.chapter5_lmi(eps, s) for s in SOLVERS}
    for r in rs.values():
        assert r.bound == pytest.approx(closed, abs=1e-6)
        assert round(r.bound, 4) == printed
        assert r.certified_bound == pytest.approx(closed, abs=1e-12)
    assert abs(rs["CLARABEL"].bound - rs["SCS"].bound) < 1e-4
    assert rs["CLARABEL"].cross_check()["ok"]


@pytest.mark.parametrize("eps", [0.05, 0.3, 1.0, 3.0])
def test_5_9_closed_form_holds_for_other_eps(eps):
    assert lmi.chapter5_bisection(eps) == pytest.approx(3 / (11 + 5 * eps), abs=1e-10)


def test_5_9_bound_below_exact_margin():
    """y' = (A1 + chi A0) y + A2 y(t - D): u = -(p + 2v)(t - D) per axis, margin 0.6475 s >> 0.2727 s."""
    A0 = lmi.motion_model("sum").A0
    for chi in (0.0, 0.1, -0.1):
        m = fq.state_space_margin(lmi.CHAPTER5_A1 + chi * A0, lmi.CHAPTER5_A2).margin
        assert lmi.chapter5_closed_form(0.1) <= m
    w = math.sqrt(2 + math.sqrt(5))
    assert fq.state_space_margin(lmi.CHAPTER5_A1, lmi.CHAPTER5_A2).margin == pytest.approx(math.atan(2 * w) / w)


# ---------------------------------------------------------------------------------------------- (4.29)
def test_4_29_solvers_agree_and_bound_below_exact_margins(lam):
    for r in lam.values():
        _assert_certified(r)
        assert r.gains["Ke_tilde"].shape == (3, 6)
        check = r.cross_check()
        assert check["ok"] and len(check["systems"]) == 9   # lambda in {0.95, 1, 1.05} x chi in {-eps, 0, eps}
    assert abs(lam["CLARABEL"].bound - lam["SCS"].bound) < 1e-4
    assert lam["CLARABEL"].bound == pytest.approx(0.2709, abs=1e-4)


def test_4_29_printed_gain_feasible_at_0_204_but_admits_more(lam):
    """Section 4.5.2 prints D_max = 0.204 s; the corrected LMI admits the printed gain up to 0.2697 s and the
    optimum is 0.2709 s: 0.204 s does not follow from the LMI (errata)."""
    mats = lmi.lmi_429_matrices(lmi.KE_TILDE_4_5_2, 0.204, 0.1, 0.95, 1.05, np.hstack([2 * np.eye(3), -np.eye(3)]))
    assert all(np.linalg.eigvalsh(M)[-1] < 0 for M in mats)
    bound = lmi.unknown_lambda_gain_bound(lmi.KE_TILDE_4_5_2)
    assert bound == pytest.approx(0.2697, abs=1e-4)
    assert 0.204 < bound <= lam["CLARABEL"].bound + 1e-9


def test_4_29_cross_term_uses_symmetric_part_and_vertices_are_less_conservative(lam):
    vs = lmi.visual_servo_model()
    assert np.linalg.eigvals(vs.A1).real.max() == 0        # the literal lambda_max(A1) term vanishes
    assert lmi._sym_max(vs.A1) == pytest.approx(0.5)
    vert = lmi.unknown_lambda_lmi(0.1, 0.95, 1.05, cross_term="vertices")
    assert vert.bound >= lam["CLARABEL"].bound - 1e-7
    assert vert.cross_check()["ok"]


def test_4_29_exact_lambda_gives_4_19_like_bound():
    """lambda known (lambda_min = lambda_max): no cross terms, the bound of (4.19) with K_e = B K~_e."""
    r = lmi.unknown_lambda_lmi(0.1, 1.0, 1.0)
    ke = lmi.visual_servo_model().B @ r.gains["Ke_tilde"]
    assert lmi.known_delay_gain_bound(ke, 0.1, lmi.visual_servo_model()) == pytest.approx(r.bound, abs=1e-6)


# ---------------------------------------------------------------------------------------------- (4.38)
def test_4_38_printed_gains_are_feasible_in_the_corrected_lmis():
    for Kt, d0, dd, kv in ((lmi.KE_TILDE_4_5_1, 0.18, 0.02, 3.0), (lmi.KE_TILDE_4_6, 0.12, 0.05, 4.0)):
        a, b = lmi.lmi_438_matrices(Kt, d0, dd, 0.1, lmi.pv_gain_to_sum(2.0, kv))
        assert np.linalg.eigvalsh(a)[-1] < 0 and np.linalg.eigvalsh(b)[-1] < 0
        assert lmi.unknown_delay_gain_bound(Kt, d0, 0.1, lmi.pv_gain_to_sum(2.0, kv)) > dd


def test_4_38_printed_positive_diagonal_is_infeasible_for_every_gain():
    """(4.38b) as printed has +Delta D' D_bar' I etc. on the diagonal: a positive definite principal block."""
    assert np.linalg.eigvalsh(np.eye(6) * (1 / 0.02) * (1 / 0.2))[0] > 0  # so the printed matrix is never < 0


def test_4_38_feasibility_and_largest_delta_d(delay_largest):
    r = lmi.unknown_delay_lmi(0.18, 0.02, 0.1)
    assert r.feasible and r.eig_margin > 0 and r.bound == 0.02 and r.certified_bound > 0.02
    assert not lmi.unknown_delay_lmi(0.12, 0.5, 0.1).feasible
    for res in delay_largest.values():
        assert res.feasible and res.eig_margin > 0
        assert res.certified_bound >= res.bound and res.certified_bound - res.bound < 1e-5
        check = res.cross_check()                  # D0 + Delta D below the exact margin of e' = A1 e + B K~_e e_D
        assert check["ok"] and min(s["required"] for s in check["systems"]) == pytest.approx(0.18 + res.bound)
    assert abs(delay_largest["CLARABEL"].bound - delay_largest["SCS"].bound) < 1e-4
    assert delay_largest["CLARABEL"].bound == pytest.approx(0.0763, abs=1e-4)


def test_4_38_needs_q_positive_definite():
    """K = -[2I, 3I] in (4.43) does not give Q > 0 for V = z^T z; it does in (4.44) as -[2I, I]."""
    with pytest.raises(UserError, match="Q > 0"):
        lmi.unknown_delay_lmi(0.18, 0.02, 0.1, K=np.hstack([-2 * np.eye(3), -3 * np.eye(3)]),
                              model=lmi.motion_model("pv"))
    assert np.allclose(lmi.pv_gain_to_sum(2, 3), np.hstack([-2 * np.eye(3), -np.eye(3)]))


def test_check_thesis_gains_all_feasible():
    rows = lmi.check_thesis_gains(0.1)
    assert [r["lmi"] for r in rows] == ["(4.19)", "(4.29)", "(4.38)", "(4.38)"]
    for r in rows:
        assert r["feasible"] and r["eig_margin"] > 0
        assert r["gain_bound"] >= r["printed_bound"]
        assert r["optimal_bound"] >= r["gain_bound"] - 1e-6
    for r in rows:   # and every LMI delay is inside the exact margin of the gain's error system
        need = r["gain_bound"] + (r["at"]["D0"] if r["lmi"] == "(4.38)" else 0.0)
        assert need <= r["exact_margin"]


def test_bad_input():
    with pytest.raises(UserError, match="solver"):
        lmi.known_delay_lmi(0.1, solver="MOSEK2")
    with pytest.raises(UserError, match="epsilon"):
        lmi.known_delay_lmi(-0.1)
    with pytest.raises(UserError, match="lambda"):
        lmi.unknown_lambda_lmi(0.1, 1.1, 1.0)
    with pytest.raises(UserError):
        lmi.unknown_delay_lmi(-0.1, 0.02)


# ---------------------------------------------------------------------------------------------- CLI
@pytest.fixture
def parser():
    p = argparse.ArgumentParser(prog="orchestrator")
    register(p.add_subparsers(dest="command", required=True))
    return p


def _run(parser, capsys, argv):
    code = run(parser.parse_args(argv))
    return code, json.loads(capsys.readouterr().out)


def test_cli_known_delay_json(parser, capsys):
    code, out = _run(parser, capsys, ["lmi", "known-delay", "--epsilon", "0.1", "--solver", "scs"])
    assert code == 0 and out["solver"] == "SCS" and out["status"] == "optimal"
    assert round(out["bound"], 3) == 0.3 and np.shape(out["gains"]["Ke"]) == (6, 6)
    assert out["eig_margin"] > -1e-6 and out["cross_check"]["ok"]


def test_cli_unknown_delay_chapter5_margin_and_gains(parser, capsys):
    code, out = _run(parser, capsys, ["lmi", "unknown-delay", "--d0", "0.18", "--delta-d", "0.02",
                                      "--no-cross-check"])
    assert code == 0 and out["feasible"] and out["coordinates"] == "sum" and np.shape(out["gains"]["Ke_tilde"]) == (3, 6)
    code, out = _run(parser, capsys, ["lmi", "unknown-delay", "--d0", "0.12", "--delta-d", "0.5", "--no-cross-check"])
    assert code == 1 and not out["feasible"]
    code, out = _run(parser, capsys, ["lmi", "chapter5", "--epsilon", "0"])
    assert code == 0 and round(out["bound"], 4) == 0.2727 and out["bisection"] == pytest.approx(3 / 11, abs=1e-9)
    code, out = _run(parser, capsys, ["lmi", "margin"])
    assert out["margin"] == pytest.approx(2 * math.pi / (3 * math.sqrt(3)), abs=1e-9) and out["check"]["consistent"]
    code, out = _run(parser, capsys, ["lmi", "margin", "--npsi", "2", "3"])
    assert out["margin"] == pytest.approx(0.44202, abs=1e-5)
    code, out = _run(parser, capsys, ["lmi", "margin", "--A", "[[-1]]", "--Ad", "[[-2]]", "--method", "sweep"])
    assert out["margin"] == pytest.approx(1.2092, abs=1e-4)
    code, out = _run(parser, capsys, ["lmi", "check-thesis-gains"])
    assert code == 0 and out["all_feasible"] and len(out["gains"]) == 4
    with pytest.raises(UserError, match="not a matrix"):
        run(parser.parse_args(["lmi", "margin", "--A", "[[1, 2], [3]]", "--Ad", "[[0]]"]))


SCENARIO = """\
# A test scenario: header comment kept in the copy.
name: predictor-test
stop_time: 1.0
base_step: 0.01
components:
  pred:
    fmu: Predictor
    parameters:
      form: known_delay
      delay: 0.2
  other:
    fmu: ../fmus/some.fmu
connections: []
"""


def test_cli_write_params_copies_scenario(parser, capsys, tmp_path):
    (tmp_path / "a").mkdir()
    src = tmp_path / "a" / "scenario.yaml"
    src.write_text(SCENARIO)
    dst = tmp_path / "b" / "with_gain.yaml"
    code, out = _run(parser, capsys, ["lmi", "known-delay", "--no-cross-check", "--write-params", str(src),
                                      "--component", "pred", "--out", str(dst)])
    assert code == 0 and out["written"]["scenario"] == str(dst)
    assert src.read_text() == SCENARIO                         # the original is untouched
    text = dst.read_text()
    assert "# A test scenario: header comment kept in the copy." in text and "(4.19)" in text.splitlines()[1]
    data = yaml.safe_load(text)
    Ke = np.array(data["components"]["pred"]["parameters"]["Ke"])
    assert Ke.shape == (6, 6) and np.allclose(Ke, out["gains"]["Ke"], atol=1e-9)
    assert data["components"]["pred"]["parameters"]["delay"] == 0.2
    assert (dst.parent / data["components"]["other"]["fmu"]).resolve() == (tmp_path / "fmus" / "some.fmu").resolve()
    assert lmi.known_delay_gain_bound(Ke, 0.1) == pytest.approx(out["bound"], abs=1e-6)
    # an existing target is refused, and so is an unknown component
    with pytest.raises(UserError, match="already exists"):
        run(parser.parse_args(["lmi", "known-delay", "--no-cross-check", "--write-params", str(src),
                               "--component", "pred", "--out", str(dst)]))
    with pytest.raises(UserError, match="did you mean 'pred'"):
        run(parser.parse_args(["lmi", "known-delay", "--no-cross-check", "--write-params", str(src),
                               "--component", "prd", "--out", str(tmp_path / "c.yaml")]))
    with pytest.raises(UserError, match="together"):
        run(parser.parse_args(["lmi", "known-delay", "--no-cross-check", "--write-params", str(src)]))
    assert not (tmp_path / "c.yaml").exists()
    capsys.readouterr()


def test_cli_write_params_ke_tilde_and_coordinates(parser, capsys, tmp_path):
    src = tmp_path / "scenario.yaml"
    src.write_text(SCENARIO)
    dst = tmp_path / "unknown_delay.yaml"
    code, out = _run(parser, capsys, ["lmi", "unknown-delay", "--d0", "0.18", "--delta-d", "0.02",
                                      "--no-cross-check", "--write-params", str(src), "--component", "pred",
                                      "--out", str(dst)])
    params = yaml.safe_load(dst.read_text())["components"]["pred"]["parameters"]
    assert np.shape(params["Ke_tilde"]) == (3, 6) and params["coordinates"] == "sum"
    # a component whose coordinates contradict the gain's is refused
    bad = tmp_path / "pv.yaml"
    bad.write_text(SCENARIO.replace("form: known_delay", "coordinates: pv"))
    with pytest.raises(UserError, match="coordinates"):
        run(parser.parse_args(["lmi", "unknown-delay", "--d0", "0.18", "--delta-d", "0.02", "--no-cross-check",
                               "--write-params", str(bad), "--component", "pred", "--out",
                               str(tmp_path / "x.yaml")]))
    capsys.readouterr()
