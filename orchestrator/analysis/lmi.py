r"""Delay bounds of Chapters 4 and 5 as semidefinite programs (cvxpy; Clarabel by default, SCS as a second solver).

Every LMI below is derived again from the Lyapunov-Krasovskii functional (LKF) the thesis writes down, because
several printed matrices are wrong (README, Thesis notes). Notation: the class of systems (4.11)

    x' = chi(t) A0 x + lambda A1 x + B u,   A0^T = -A0,   |chi(t)| <= eps,

n states, m inputs; "K_e" is the n x n predictor gain of (4.14a), "K~_e" the m x n gain of (4.21)/(4.23)/(4.30),
and L := B K~_e (n x n) where an error system is driven by B K~_e. All Young bounds use the identity weights of
the thesis (Gamma_i = Lambda_1 = Upsilon_i = I). D' = 1/D. "A < 0" is negative definite.

Every Schur complement below has the form F + D W < 0 with W >= 0, so each LMI is jointly linear in the gain and
D' (the block form has the gain in the first row and -(D'/c_i) I on the diagonal), and "maximise D" is ONE SDP:
minimise D'. For fixed gains the largest D is 1 / lambda_max(W, -F) (generalized eigenvalue, numpy), which is
how every solution is certified independently of the solver (:attr:`LMIResult.certified_bound`).

(4.19) -- known delay, predictor (4.14a) [:func:`known_delay_lmi`]
    Error e = z - x: e' = chi A0 e + lambda A1 e + K_e e(t - D) (4.15). With e(t - D) = e - int_{t-D}^t e',
    LKF (4.18)  V_e = e^T e + int_{-D}^0 int_{t+r}^t e^T S1 e + int_{-2D}^{-D} int_{t+r}^t e^T S2 e,
    S1 = (eps + lambda) I, S2 = K_e^T K_e, and the three Young bounds of the text:
        dV_e/dt <= e^T [F11 + D (eps K_e A0 A0^T K_e^T + lambda K_e A1 A1^T K_e^T + K_e K_e^T
                                  + (eps + lambda) I + K_e^T K_e)] e,   F11 = (lambda A1 + K_e)^T + (lambda A1 + K_e).
    The printed (4.19) is exactly the Schur form of this bracket (columns eps^1/2 K_e A0 | K_e A1 | K_e | I | K_e^T
    with diagonals -D' I | -D'/lambda I | -D' I | -D'/(eps + lambda) I | -D' I): correct as printed. The optimal
    K_e is not unique (Clarabel and SCS return different optima with the same D).

(4.29) -- unknown lambda in [lambda_lo, lambda_hi], predictor (4.23), control (4.25) [:func:`unknown_lambda_lmi`]
    e1 = z1 - x:  e1' = chi A0 e1 + lambda A1 e1 + L e1(t - D) + lam~ A1 z1,  lam~ = lambda^ - lambda,
    |lam~| <= dl := max(lambda^ - lambda_lo, lambda_hi - lambda^) (= Delta lambda for lambda^ = lambda*), and the
    predictor is autonomous: z1' = (chi A0 + lambda^ A1 + B K) z1, V_u = z1^T z1, dV_u/dt = -z1^T Q z1 with
    Q = -[(lambda^ A1 + B K) + (lambda^ A1 + B K)^T] (must be > 0: Assumption 4.15 in the coordinates used; the
    thesis' Q1 = Q1* - Delta lambda (A1 + A1^T) is this Q at lambda^ = lambda_hi, the estimate of Section 4.5.2).
    LKF  V1 = V_e1 + int_{-D}^0 int_{t+r}^t dl z1^T A1^T A1 z1 + V_u(z1), V_e1 = (4.18) with K_e -> L. Bounds:
        2 lam~ e1^T A1 z1 <= dl (e1^T e1 + z1^T A1^T A1 z1),
        -2 e1^T L int lam~ A1 z1 <= dl D e1^T L L^T e1 + dl int z1^T A1^T A1 z1   (cancelled by the new term),
        lambda (A1 + A1^T) <= lambda_lo (A1 + A1^T) + 2 (lambda_hi - lambda_lo) max{lambda_max(sym A1), 0} I,
    sym A1 = (A1 + A1^T)/2 (for lambda^ = lambda*: the thesis' "4 max{lambda_max(A1), 0} Delta lambda", which is 0
    if read literally, A1 being nilpotent -- unsound; the symmetric part is what the step needs), and
    lambda <= lambda_hi elsewhere. Then dV1/dt <= e1^T G_s e1 + z1^T H_s z1 with
        G_s = G11 + D [eps L A0 A0^T L^T + (1 + dl) L L^T + L^T L + lambda_hi L A1 A1^T L^T + (eps + lambda_hi) I]
        G11 = (lambda_lo A1 + L)^T + (lambda_lo A1 + L) + 2 (lambda_hi - lambda_lo) max{lambda_max(sym A1), 0} I + dl I
        H_s = -Q + dl A1^T A1 + D dl A1^T A1,
    and (4.29a) G < 0, (4.29b) H < 0 are their Schur forms. Corrections to the print: block (1,4) is L^T = K~_e^T B^T
    (the printed K_e^T B^T does not fit), the last diagonal block is -D'/(eps + lambda_hi) I ("e + lambda_bar"),
    the cross term uses sym A1. ``cross_term="vertices"`` replaces the lambda_lo/sym-A1 step by the exact one:
    G_s is affine in lambda, so it is imposed at lambda_lo and at lambda_hi (two LMIs, never more conservative).

(4.38) -- unknown delay D in [D0 - dD, D0 + dD], predictor (4.30), control (4.31) [:func:`unknown_delay_lmi`]
    z2' = (chi A0 + lambda A1 + B K) z2 (4.32), dV_u/dt = -z2^T Q z2, Q = -[(lambda A1 + B K) + (..)^T] > 0;
    e2 = z2 - x: e2' = chi A0 e2 + lambda A1 e2 + L e2(t - D) + L (z2(t - D0) - z2(t - D)) (4.33). Write f(z) =
    (chi A0 + lambda A1 + B K) z, D_bar = D0 + dD. Besides Xi_Ve (with D <= D_bar) the two new terms of (4.34),
        2 e^T L int_{t-D}^{t-D0} f(z2)   and   -2 e^T L int_{t-D}^t L int_{r-D}^{r-D0} f(z2),
    are bounded term by term (chi A0 z, lambda A1 z, B K z, each with weight I) by
        dD (eps + lambda + 1) e^T e + int_{t-D}^{t-D0} z^T S z   and   D_bar dD (eps + lambda + 1) e^T L L^T e
        + int int z^T S z,   S = eps (L A0)^T L A0 + lambda (L A1)^T L A1 + (L B K)^T L B K  (S4 = S5 = S),
    so S3 = dD (eps + lambda + 1)(D_bar L L^T + I) (4.36). The functional V2 of the text is
        V2 = V_e2 + V_u + int_{t-D}^t int_r^t int_{d-D}^{d-D0} z^T S z + D int_{t-D}^{t-D0} int_r^{t-D0} z^T S z
             + dD int_{t-D0}^t z^T S z + D dD int_{t-D0}^t z^T S z + int_{t-D}^{t-D0} int_r^{t-D0} z^T S z.
    Differentiating (Case 1, D >= D0, D - D0 <= dD; Case 2 is the mirror image with the functional V3): the triple
    integral cancels the double remainder of the second term and leaves D int_{t-D}^{t-D0} z^T S z, which the
    D int int term cancels, leaving D (D - D0) z(t-D0)^T S z(t-D0), dominated by the -D dD z(t-D0)^T S z(t-D0) of the
    D dD int term; likewise for the first term with the last and the dD int terms. What remains is
        dV2/dt <= e^T [L11 + D_bar W1 + dD (eps + lambda + 1)(D_bar L L^T + I)] e + z^T [-Q + (D_bar dD + dD) S] z,
        W1 = eps L A0 A0^T L^T + lambda L A1 A1^T L^T + L L^T + (eps + lambda) I + L^T L,
        L11 = (lambda A1 + L)^T + (lambda A1 + L).
    So the weight of S5 is dD, not D0 dD as in (4.37)/(4.38b), and the corrected LMIs are
    (4.38a) the Schur form of the e-bracket: the printed matrix plus the column L with -D_bar' I (the Gamma_3 term
            D_bar L L^T of Xi_Ve, missing in the print);
    (4.38b) [-Q, X^T; X, -diag] < 0 with X = eps^1/2 L A0, lambda^1/2 L A1, L B K, each twice, diagonal blocks
            -(D_bar dD)^{-1} I and -dD^{-1} I: NEGATIVE diagonal (the printed positive blocks make it infeasible
            for every gain), the gain blocks transposed in the first row to match S4/S5, and dD' instead of dD' D0'.
    Given D0 and dD the LMIs are linear in K~_e (a feasibility SDP: maximise t with both matrices <= -t I, in the
    normalised Schur form with columns sqrt(c_i) C_i and diagonal -I, which Clarabel solves reliably); D_bar dD
    makes the largest dD a one-dimensional search (the best margin t*(dD) is non-increasing) by Brent's method on
    t*, every step certified with numpy.

(5.9) -- Chapter 5, linear region of the nested saturation [:func:`chapter5_lmi`]
    y' = psi' A0 y + A1 y + A2 y(t - D), A2 = -[I I; I I] in y = [p + v; v]: (4.19) with K_e -> A2 fixed and
    lambda = 1 (correct as printed), only D' free. In each axis (A0 A0^T = I2 (x) diag(1, 1, 0)) the Schur form is
    -(I + E) + D [(5 + 2 eps) E + (1 + eps) I] < 0, E = [1 1; 1 1] (the third axis has eps E replaced by 0), so
        D_max(eps) = 3 / (11 + 5 eps)      (0.272727 s at eps = 0, 0.260870 s at eps = 0.1),
    which the solver, a numpy bisection on the eigenvalues of G and this closed form reproduce
    (the thesis prints 0.2725 and 0.2608: truncated).

Each solve returns an :class:`LMIResult`: the bound, the gains, solver name and status, ``eig_margin``
= -lambda_max of the assembled LMI matrices (numpy) at the returned gains and bound (about 0 at the optimum of a
"maximise D" problem, positive for a strictly feasible feasibility problem), and ``certified_bound``, the largest
delay (or dD) for which the returned gains satisfy the LMIs strictly, from the Schur forms with numpy.

The bounds are sufficient conditions, valid only for the linear outer-loop model they are derived on (the
translational dynamics with an ideal inner loop). :meth:`LMIResult.cross_check` computes the exact
(frequency-domain) delay margin of the corresponding LTI error systems for constant chi in [-eps, eps] (and
lambda at its bounds), which every bound must not exceed.
"""
from __future__ import annotations

import json
import math
import time
import warnings
from dataclasses import dataclass, field

import cvxpy as cp
import numpy as np
import scipy.optimize

from orchestrator.errors import UserError
from orchestrator.analysis import frequency

_I3, _Z3 = np.eye(3), np.zeros((3, 3))
A0_BAR = frequency.A0_BAR
SOLVERS = ("CLARABEL", "SCS")
#: SCS needs tight tolerances for 1e-4 agreement with Clarabel on the bounds.
SOLVER_OPTIONS = {"CLARABEL": {}, "SCS": {"eps_abs": 1e-9, "eps_rel": 1e-9, "max_iters": 200_000}}
CROSS_TERMS = ("symmetric", "vertices")
ZERO_TOL = 1e-7   # |lambda_max| below this (at the optimum) counts as on the boundary


# ============================================================================================== models
@dataclass(frozen=True)
class Model:
    """The matrices of (4.11) in one coordinate choice."""

    name: str
    coordinates: str
    A0: np.ndarray
    A1: np.ndarray
    B: np.ndarray
    lam: float = 1.0

    @property
    def n(self) -> int:
        return self.A1.shape[0]

    @property
    def m(self) -> int:
        return self.B.shape[1]


def motion_model(coordinates: str = "pv") -> Model:
    """The N^psi outer loop (4.42): ``pv`` x = [p; v] (4.43), B = [0; I]; ``sum`` x = [p + v; v] (4.44), B = [I; I]."""
    A0, A1 = frequency.npsi_blocks()
    if coordinates == "pv":
        return Model("motion control (4.43)", "pv", A0, A1, np.vstack([_Z3, _I3]), 1.0)
    if coordinates == "sum":
        return Model("motion control (4.44)", "sum", A0, A1, np.vstack([_I3, _I3]), 1.0)
    raise UserError(f"coordinates {coordinates!r}: use 'pv' ((4.43), x = [p; v]) or 'sum' ((4.44), x = [p + v; v])")


def visual_servo_model() -> Model:
    """Section 4.4.2: x = [q - v; v], A1 = -[0 I; 0 0], B = [-I; I], lambda = 1/z* (nominal 1)."""
    A0, A1 = frequency.npsi_blocks()
    return Model("visual servoing (Section 4.4.2)", "image", A0, -A1, np.vstack([-_I3, _I3]), 1.0)


def pv_gain_to_sum(kp: float, kv: float) -> np.ndarray:
    """u = -kp p - kv v as K in (4.44): u = -kp (p + v) - (kv - kp) v, K = -[kp I, (kv - kp) I] (Section 4.5.1:
    -[2I, 3I] in (p, v) is -[2I, I] in (p + v, v))."""
    return np.hstack([-kp * _I3, -(kv - kp) * _I3])


#: Chapter 5: A1 and A2 of the linearised nested-saturation loop in y = [p + v; v].
CHAPTER5_A1 = np.block([[_Z3, _I3], [_Z3, _Z3]])
CHAPTER5_A2 = -np.block([[_I3, _I3], [_I3, _I3]])

# ---------------------------------------------------------------------------------------------- printed gains
# The gains printed in the thesis live with the predictor model (the FMUs can only bundle fmus modules).
from fmus.models.predictor import KE_4_5_1, KE_TILDE_4_5_1, KE_TILDE_4_5_2, KE_TILDE_4_6  # noqa: E402,F401


# ============================================================================================== result
@dataclass
class LMIResult:
    """One LMI problem solved. ``bound`` is D_max [s] (or the largest / given Delta D for (4.38)); ``gains`` maps
    ``Ke`` (n x n) or ``Ke_tilde`` (m x n) to numpy arrays; ``eig_margin`` = -lambda_max of the assembled LMI
    matrices at (gains, bound), checked with numpy; ``certified_bound`` the largest value for which the returned
    gains satisfy the LMIs strictly (numpy, Schur forms)."""

    lmi: str
    bound_name: str
    bound: float | None
    feasible: bool
    gains: dict[str, np.ndarray]
    solver: str
    status: str
    eig_margin: float
    certified_bound: float | None
    solve_time_s: float
    solves: int
    parameters: dict
    notes: list[str] = field(default_factory=list)
    model: Model | None = field(default=None, repr=False)

    def to_dict(self) -> dict:
        return {"lmi": self.lmi, "bound_name": self.bound_name, "bound": _jf(self.bound), "feasible": self.feasible,
                "gains": {k: np.asarray(v).tolist() for k, v in self.gains.items()}, "solver": self.solver,
                "status": self.status, "eig_margin": _jf(self.eig_margin),
                "certified_bound": _jf(self.certified_bound), "solve_time_s": self.solve_time_s,
                "solves": self.solves, "coordinates": self.model.coordinates if self.model else None,
                "parameters": _plain(self.parameters), "notes": list(self.notes)}

    def to_json(self, indent: int | None = 2) -> str:
        return json.dumps(self.to_dict(), indent=indent)

    def linear_systems(self) -> list[tuple[str, np.ndarray, np.ndarray, float]]:
        """(label, A, A_d, required) of the LTI error systems e' = A e + A_d e(t - D) the LMI was derived for
        (constant chi in {-eps, 0, eps}; lambda at its bounds for (4.29)); ``required`` is the delay each must
        tolerate according to the LMI (D_max, or D0 + dD for (4.38))."""
        m, p = self.model, self.parameters
        if m is None or self.bound is None:
            return []
        eps = p.get("epsilon", 0.0)
        if self.lmi == "(4.19)":
            Ad, lams, need = self.gains["Ke"], [p["lambda"]], self.bound
        elif self.lmi == "(4.29)":
            Ad, lams, need = m.B @ self.gains["Ke_tilde"], [p["lambda_min"], p["lambda_hat"], p["lambda_max"]], \
                self.bound
        elif self.lmi == "(4.38)":
            Ad, lams, need = m.B @ self.gains["Ke_tilde"], [p["lambda"]], p["d0"] + self.bound
        elif self.lmi == "(5.9)":
            Ad, lams, need = CHAPTER5_A2, [1.0], self.bound
        else:
            return []
        out = []
        for lam in lams:
            for chi in sorted({-eps, 0.0, eps}):
                out.append((f"chi = {chi:g}, lambda = {lam:g}", lam * m.A1 + chi * m.A0, Ad, need))
        return out

    def cross_check(self, method: str = "pencil") -> dict:
        """Exact delay margins (frequency domain) of :meth:`linear_systems`; ``ok`` when the LMI's requirement is
        at most every margin (the LMI bound is sufficient for the LTI members of the family)."""
        rows = []
        for label, A, Ad, need in self.linear_systems():
            mr = frequency.state_space_margin(A, Ad, method=method)
            rows.append({"system": label, "margin": _jf(mr.margin), "omega": mr.omega, "required": need,
                         "ok": bool(need <= mr.margin * (1 + 1e-9))})
        return {"systems": rows, "ok": all(r["ok"] for r in rows),
                "min_margin": _jf(min((r["margin"] if isinstance(r["margin"], float) else math.inf)
                                      for r in rows)) if rows else None}


def _jf(x):
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else ("inf" if x > 0 else "-inf" if x < 0 else "nan")


def _plain(obj):
    if isinstance(obj, dict):
        return {k: _plain(v) for k, v in obj.items()}
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    return obj


# ============================================================================================== assembly
def _schur_blocks(first, cols, diags, n: int):
    """Block rows of [first, C_1 .. C_k; C_i^T, -diag_i I] (works for numpy arrays and cvxpy expressions)."""
    I, Z = np.eye(n), np.zeros((n, n))
    rows = [[first] + list(cols)]
    for i, c in enumerate(cols):
        rows.append([c.T] + [(-diags[i] * I if j == i else Z) for j in range(len(cols))])
    return rows


def _assemble(rows, numeric: bool):
    if numeric:
        M = np.block(rows)
        return 0.5 * (M + M.T)
    M = cp.bmat(rows)
    return 0.5 * (M + M.T)


def _lmax(M: np.ndarray) -> float:
    return float(np.linalg.eigvalsh(0.5 * (M + M.T))[-1])


def _max_delay_affine(F: np.ndarray, W: np.ndarray) -> float:
    """sup { D >= 0 : F + D W < 0 } for symmetric F, W >= 0 (0 if F is not negative definite)."""
    F, W = 0.5 * (F + F.T), 0.5 * (W + W.T)
    try:
        L = np.linalg.cholesky(-F)
    except np.linalg.LinAlgError:
        return 0.0
    Li = np.linalg.inv(L)
    top = float(np.linalg.eigvalsh(Li @ W @ Li.T)[-1])
    return math.inf if top <= 0 else 1.0 / top


def _neg_def(M: np.ndarray) -> bool:
    try:
        np.linalg.cholesky(-0.5 * (M + M.T))
        return True
    except np.linalg.LinAlgError:
        return False


def _sym_max(A: np.ndarray) -> float:
    return float(np.linalg.eigvalsh(0.5 * (A + A.T))[-1])


# ---- (4.19)
def _blocks_419(Ke, Dp, eps, lam, model: Model):
    A0, A1, n = model.A0, model.A1, model.n
    I = np.eye(n)
    F11 = (lam * A1 + Ke).T + (lam * A1 + Ke)
    cols, diags = [math.sqrt(eps) * Ke @ A0, Ke, I, Ke.T], [Dp, Dp, Dp / (eps + lam), Dp]
    if lam > 0:
        cols.insert(1, Ke @ A1)
        diags.insert(1, Dp / lam)
    return _schur_blocks(F11, cols, diags, n)


def schur_419(Ke, eps: float, model: Model) -> tuple[np.ndarray, np.ndarray]:
    """(F, W) of (4.19): F + D W < 0."""
    A0, A1, lam, I = model.A0, model.A1, model.lam, np.eye(model.n)
    F = (lam * A1 + Ke).T + (lam * A1 + Ke)
    W = eps * Ke @ A0 @ A0.T @ Ke.T + lam * Ke @ A1 @ A1.T @ Ke.T + Ke @ Ke.T + (eps + lam) * I + Ke.T @ Ke
    return F, W


def lmi_419_matrix(Ke, D: float, eps: float, model: Model | None = None) -> np.ndarray:
    """The matrix of (4.19) at (K_e, D) (numpy; negative definite iff the LMI holds)."""
    model = model or motion_model("pv")
    return _assemble(_blocks_419(np.asarray(Ke, float), 1.0 / D, eps, model.lam, model), numeric=True)


# ---- (4.29)
def _lambda_setup(lam_min, lam_max, lam_hat):
    if not (0 < lam_min <= lam_max):
        raise UserError(f"lambda bounds: need 0 < lambda_min <= lambda_max, got {lam_min}, {lam_max}")
    lam_hat = 0.5 * (lam_min + lam_max) if lam_hat is None else float(lam_hat)
    dl = max(lam_hat - lam_min, lam_max - lam_hat)
    return lam_hat, dl


def _Q(model: Model, K: np.ndarray, lam: float, what: str) -> np.ndarray:
    M = lam * model.A1 + model.B @ K
    Q = -(M + M.T)
    if not _neg_def(-Q):
        raise UserError(f"{what}: K = {np.round(K, 6).tolist()} does not give dV/dt = -z^T Q z with Q > 0 for "
                        f"V = z^T z in the {model.coordinates!r} coordinates (Assumption 4.8/4.15; eigenvalues of Q: "
                        f"{np.round(np.linalg.eigvalsh(Q), 6).tolist()}). Section 4.3.2 uses (4.44) for this reason: "
                        f"u = -2p - 3v is -[2I, 3I] in (4.43) but -[2I, I] in (4.44).")
    return Q


def _blocks_429(Kt, Dp, eps, lam_lo, lam_hi, dl, model: Model, lam_vertex=None, cross_term="symmetric"):
    """G and H of (4.29) (corrected). With ``lam_vertex`` the G of the vertex form at that lambda."""
    A0, A1, B, n = model.A0, model.A1, model.B, model.n
    I = np.eye(n)
    L = B @ Kt
    if cross_term == "symmetric":
        lam_a, lam_b = lam_lo, lam_hi
        extra = (2.0 * (lam_hi - lam_lo) * max(_sym_max(A1), 0.0) + dl) * I
    else:
        lam_a = lam_b = lam_vertex
        extra = dl * I
    G11 = (lam_a * A1 + L).T + (lam_a * A1 + L) + extra
    cols = [math.sqrt(eps) * L @ A0, L, L.T, L @ A1, I]
    diags = [Dp, Dp / (1.0 + dl), Dp, Dp / lam_b, Dp / (eps + lam_b)]
    return _schur_blocks(G11, cols, diags, n)


def _blocks_429_H(Q, Dp, dl, model: Model):
    A1, n = model.A1, model.n
    if dl == 0:
        return [[-Q]]
    return _schur_blocks(-Q, [A1.T, A1.T], [1.0 / dl, Dp / dl], n)


def schur_429(Kt, eps, lam_lo, lam_hi, dl, Q, model: Model, cross_term="symmetric") -> list[tuple]:
    """[(F, W), ...] of (4.29): G (one, or one per vertex) and H, each F + D W < 0."""
    A0, A1, B, I = model.A0, model.A1, model.B, np.eye(model.n)
    L = B @ Kt
    out = []
    vertices = [None] if cross_term == "symmetric" else [lam_lo, lam_hi]
    for v in vertices:
        if v is None:
            lam_a, lam_b = lam_lo, lam_hi
            extra = 2.0 * (lam_hi - lam_lo) * max(_sym_max(A1), 0.0) + dl
        else:
            lam_a = lam_b = v
            extra = dl
        F = (lam_a * A1 + L).T + (lam_a * A1 + L) + extra * I
        W = (eps * L @ A0 @ A0.T @ L.T + (1 + dl) * L @ L.T + L.T @ L + lam_b * L @ A1 @ A1.T @ L.T
             + (eps + lam_b) * I)
        out.append((F, W))
    out.append((-Q + dl * A1.T @ A1, dl * A1.T @ A1))
    return out


# ---- (4.38)
def _weights_438(eps, lam, d0, dd):
    """sqrt of the Schur weights of the normalised (4.38a) and (4.38b) columns."""
    Db, c = d0 + dd, eps + lam + 1.0
    wa = [eps * Db, lam * Db, (eps + lam) * Db, Db, Db * (1.0 + dd * c), dd * c]
    wb = [eps * (Db + 1.0) * dd, lam * (Db + 1.0) * dd, (Db + 1.0) * dd]
    return [math.sqrt(max(w, 0.0)) for w in wa], [math.sqrt(max(w, 0.0)) for w in wb]


def _blocks_438(Kt, sa, sb, lam, Q, K, model: Model):
    """Normalised (4.38a), (4.38b): columns s_i C_i, diagonal -I. sa, sb: numbers or cvxpy parameters."""
    A0, A1, B, n = model.A0, model.A1, model.B, model.n
    I = np.eye(n)
    L = B @ Kt
    L11 = (lam * A1 + L).T + (lam * A1 + L)
    Ca = [L @ A0, L @ A1, I, L.T, L, I]
    a = _schur_blocks(L11, [s * C for s, C in zip(sa, Ca)], [1.0] * len(Ca), n)
    X = [L @ A0, L @ A1, L @ B @ K]
    b = _schur_blocks(-Q, [s * x.T for s, x in zip(sb, X)], [1.0] * len(X), n)
    return a, b


def schur_438(Kt, eps, lam, d0, dd, Q, K, model: Model) -> tuple[np.ndarray, np.ndarray]:
    """The two Schur complements of (4.38) (corrected): both must be negative definite."""
    A0, A1, B, I = model.A0, model.A1, model.B, np.eye(model.n)
    L = B @ Kt
    Db, c = d0 + dd, eps + lam + 1.0
    W1 = eps * L @ A0 @ A0.T @ L.T + lam * L @ A1 @ A1.T @ L.T + L @ L.T + (eps + lam) * I + L.T @ L
    a = (lam * A1 + L).T + (lam * A1 + L) + Db * W1 + dd * c * (Db * L @ L.T + I)
    S = eps * (L @ A0).T @ (L @ A0) + lam * (L @ A1).T @ (L @ A1) + (L @ B @ K).T @ (L @ B @ K)
    b = -Q + (Db + 1.0) * dd * S
    return a, b


def lmi_438_matrices(Kt, d0: float, dd: float, eps: float, K, lam: float = 1.0, model: Model | None = None):
    """(4.38a), (4.38b) (corrected, normalised form) at (K~_e, D0, dD) with numpy."""
    model = model or motion_model("sum")
    Q = _Q(model, np.asarray(K, float), lam, "(4.38)")
    sa, sb = _weights_438(eps, lam, d0, dd)
    a, b = _blocks_438(np.asarray(Kt, float), sa, sb, lam, Q, np.asarray(K, float), model)
    return _assemble(a, True), _assemble(b, True)


def _max_dd_for_gain(Kt, eps, lam, d0, Q, K, model, hi: float = 10.0) -> float:
    """Largest dD for which fixed K~_e satisfies (4.38) strictly (numpy bisection on the Schur forms)."""
    def ok(dd):
        a, b = schur_438(Kt, eps, lam, d0, dd, Q, K, model)
        return _neg_def(a) and _neg_def(b)
    if not ok(0.0):
        return 0.0
    lo = 0.0
    if ok(hi):
        return math.inf
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
        if hi - lo <= 1e-13 * max(1.0, hi):
            break
    return lo


# ---- (5.9)
def _blocks_59(Dp, eps, model: Model):
    A0, A1, A2, n = model.A0, CHAPTER5_A1, CHAPTER5_A2, model.n
    I = np.eye(n)
    G11 = A1.T + A2.T + A1 + A2
    cols = [math.sqrt(eps) * A2 @ A0, A2 @ A1, A2, I, A2.T]
    diags = [Dp, Dp, Dp, Dp / (eps + 1.0), Dp]
    return _schur_blocks(G11, cols, diags, n)


def lmi_59_matrix(D: float, eps: float) -> np.ndarray:
    """The matrix G of (5.9) at D (numpy)."""
    return _assemble(_blocks_59(1.0 / D, eps, motion_model("sum")), numeric=True)


def schur_59(eps: float) -> tuple[np.ndarray, np.ndarray]:
    A0, A1, A2, I = motion_model("sum").A0, CHAPTER5_A1, CHAPTER5_A2, np.eye(6)
    F = A1.T + A2.T + A1 + A2
    W = eps * A2 @ A0 @ A0.T @ A2.T + A2 @ A1 @ A1.T @ A2.T + A2 @ A2.T + (eps + 1.0) * I + A2.T @ A2
    return F, W


# ============================================================================================== solving
def _solver_name(solver: str) -> str:
    name = str(solver).upper()
    if name not in SOLVERS:
        raise UserError(f"solver {solver!r}: use one of {', '.join(SOLVERS)}")
    if name not in cp.installed_solvers():
        raise UserError(f"solver {name} is not installed in this environment (pip install {name.lower()})")
    return name


def _check_eps(eps: float) -> float:
    eps = float(eps)
    if not (eps >= 0 and math.isfinite(eps)):
        raise UserError(f"epsilon (the bound on |psi_dot| = |chi|) must be finite and >= 0, got {eps}")
    return eps


def _solve(problem: cp.Problem, solver: str) -> tuple[str, float]:
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "solution may be inaccurate": the numpy check decides
        try:
            problem.solve(solver=solver, **SOLVER_OPTIONS[solver])
            status = problem.status
        except cp.error.SolverError as exc:
            status = f"solver_error: {exc}"
    return status, time.perf_counter() - t0


def _usable(status: str) -> bool:
    return status in ("optimal", "optimal_inaccurate")


def known_delay_lmi(eps: float = 0.1, model: Model | None = None, solver: str = "CLARABEL") -> LMIResult:
    """(4.19): maximise D over K_e (minimise D' in one SDP), for |chi| <= eps. Default model (4.43)."""
    eps, solver = _check_eps(eps), _solver_name(solver)
    model = model or motion_model("pv")
    n = model.n
    Ke, Dp = cp.Variable((n, n)), cp.Variable(nonneg=True)
    M = _assemble(_blocks_419(Ke, Dp, eps, model.lam, model), numeric=False)
    status, dt = _solve(cp.Problem(cp.Minimize(Dp), [M << 0]), solver)
    params = {"epsilon": eps, "lambda": model.lam}
    if not _usable(status) or Dp.value is None or Dp.value <= 0:
        return LMIResult("(4.19)", "D_max", None, False, {}, solver, status, -math.inf, None, dt, 1, params,
                         model=model)
    Kv, D = np.asarray(Ke.value), 1.0 / float(Dp.value)
    margin = -_lmax(lmi_419_matrix(Kv, D, eps, model))
    cert = _max_delay_affine(*schur_419(Kv, eps, model))
    notes = ["the optimal K_e is not unique: another solver may return another K_e with the same D_max"]
    return LMIResult("(4.19)", "D_max", D, margin > -ZERO_TOL, {"Ke": Kv}, solver, status, margin, cert, dt, 1,
                     params, notes, model)


def known_delay_gain_bound(Ke, eps: float = 0.1, model: Model | None = None) -> float:
    """Largest D for which a given K_e satisfies (4.19) (numpy)."""
    return _max_delay_affine(*schur_419(np.asarray(Ke, float), _check_eps(eps), model or motion_model("pv")))


def unknown_lambda_lmi(eps: float = 0.1, lam_min: float = 0.95, lam_max: float = 1.05, K=None,
                       lam_hat: float | None = None, model: Model | None = None, cross_term: str = "symmetric",
                       solver: str = "CLARABEL") -> LMIResult:
    """(4.29) corrected: maximise D over K~_e for lambda in [lam_min, lam_max], estimate lam_hat (default the
    midpoint lambda*). Default: the visual-servoing model of Section 4.4.2 with K = [2I, -I] (Section 4.5.2)."""
    eps, solver = _check_eps(eps), _solver_name(solver)
    if cross_term not in CROSS_TERMS:
        raise UserError(f"cross term {cross_term!r}: use one of {', '.join(CROSS_TERMS)}")
    model = model or visual_servo_model()
    K = np.hstack([2 * _I3, -_I3]) if K is None else np.asarray(K, float)
    _check_shape(K, (model.m, model.n), "K")
    lam_hat, dl = _lambda_setup(lam_min, lam_max, lam_hat)
    Q = _Q(model, K, lam_hat, "(4.29)")
    Kt, Dp = cp.Variable((model.m, model.n)), cp.Variable(nonneg=True)
    cons = [_assemble(_blocks_429_H(Q, Dp, dl, model), numeric=False) << 0]
    for v in ([None] if cross_term == "symmetric" else [lam_min, lam_max]):
        cons.append(_assemble(_blocks_429(Kt, Dp, eps, lam_min, lam_max, dl, model, v, cross_term), False) << 0)
    status, dt = _solve(cp.Problem(cp.Minimize(Dp), cons), solver)
    params = {"epsilon": eps, "lambda_min": lam_min, "lambda_max": lam_max, "lambda_hat": lam_hat,
              "delta_lambda": dl, "K": K, "cross_term": cross_term}
    if not _usable(status) or Dp.value is None or Dp.value <= 0:
        return LMIResult("(4.29)", "D_max", None, False, {}, solver, status, -math.inf, None, dt, 1, params,
                         model=model)
    Ktv, D = np.asarray(Kt.value), 1.0 / float(Dp.value)
    margin = -max(_lmax(M) for M in lmi_429_matrices(Ktv, D, eps, lam_min, lam_max, K, lam_hat, model,
                                                     cross_term))
    cert = unknown_lambda_gain_bound(Ktv, eps, lam_min, lam_max, K, lam_hat, model, cross_term)
    notes = ["corrected (4.29): block (1,4) K~_e^T B^T, last block -D'/(eps + lambda_max) I, lambda cross term "
             "bounded with lambda_max of the symmetric part of A1" if cross_term == "symmetric" else
             "(4.29) in vertex form: G imposed at lambda_min and lambda_max (exact for the affine dependence)"]
    return LMIResult("(4.29)", "D_max", D, margin > -ZERO_TOL, {"Ke_tilde": Ktv}, solver, status, margin, cert, dt,
                     1, params, notes, model)


def lmi_429_matrices(Kt, D, eps, lam_min, lam_max, K, lam_hat=None, model=None, cross_term="symmetric"):
    """[G (or G at both vertices), H] of the corrected (4.29) with numpy."""
    model = model or visual_servo_model()
    lam_hat, dl = _lambda_setup(lam_min, lam_max, lam_hat)
    Q = _Q(model, np.asarray(K, float), lam_hat, "(4.29)")
    Kt, Dp = np.asarray(Kt, float), 1.0 / D
    mats = [_assemble(_blocks_429(Kt, Dp, eps, lam_min, lam_max, dl, model, v, cross_term), True)
            for v in ([None] if cross_term == "symmetric" else [lam_min, lam_max])]
    return mats + [_assemble(_blocks_429_H(Q, Dp, dl, model), True)]


def unknown_lambda_gain_bound(Kt, eps=0.1, lam_min=0.95, lam_max=1.05, K=None, lam_hat=None, model=None,
                              cross_term="symmetric") -> float:
    """Largest D for which a given K~_e satisfies the corrected (4.29) (numpy)."""
    model = model or visual_servo_model()
    K = np.hstack([2 * _I3, -_I3]) if K is None else np.asarray(K, float)
    lam_hat, dl = _lambda_setup(lam_min, lam_max, lam_hat)
    Q = _Q(model, K, lam_hat, "(4.29)")
    return min(_max_delay_affine(F, W) for F, W in schur_429(np.asarray(Kt, float), eps, lam_min, lam_max, dl, Q,
                                                             model, cross_term))


class _UnknownDelayProblem:
    """(4.38) for fixed (eps, lambda, K, D0) with the dD-dependent weights as cvxpy parameters (compiled once)."""

    def __init__(self, eps, lam, d0, K, model: Model, solver: str):
        self.eps, self.lam, self.d0, self.K, self.model, self.solver = eps, lam, d0, K, model, solver
        self.Q = _Q(model, K, lam, "(4.38)")
        self.Kt = cp.Variable((model.m, model.n))
        self.t = cp.Variable()
        sa0, sb0 = _weights_438(eps, lam, d0, 0.0)
        self.pa = [cp.Parameter(nonneg=True, value=v) for v in sa0]
        self.pb = [cp.Parameter(nonneg=True, value=v) for v in sb0]
        a, b = _blocks_438(self.Kt, self.pa, self.pb, lam, self.Q, K, model)
        A, Bm = _assemble(a, False), _assemble(b, False)
        self.problem = cp.Problem(cp.Maximize(self.t), [A << -self.t * np.eye(A.shape[0]),
                                                       Bm << -self.t * np.eye(Bm.shape[0]), self.t <= 1.0])
        self.time, self.solves = 0.0, 0

    def solve(self, dd: float):
        """(status, numpy margin, K~_e) at dD = dd."""
        sa, sb = _weights_438(self.eps, self.lam, self.d0, dd)
        for p, v in zip(self.pa + self.pb, sa + sb):
            p.value = v
        status, dt = _solve(self.problem, self.solver)
        self.time += dt
        self.solves += 1
        if not _usable(status) or self.Kt.value is None:
            return status, -math.inf, None
        Kt = np.asarray(self.Kt.value)
        a, b = lmi_438_matrices(Kt, self.d0, dd, self.eps, self.K, self.lam, self.model)
        return status, -max(_lmax(a), _lmax(b)), Kt


def unknown_delay_lmi(d0: float, delta_d: float | None = None, eps: float = 0.1, K=None, lam: float | None = None,
                      model: Model | None = None, solver: str = "CLARABEL", tol: float = 1e-7) -> LMIResult:
    """(4.38) corrected. With ``delta_d``: feasibility of D in [d0 - delta_d, d0 + delta_d] (maximising the
    eigenvalue margin over K~_e). Without: the largest delta_d for the given d0 (Brent's method on the best
    margin, each step certified with numpy; ``bound`` is the largest certified-feasible dD found).
    Default: coordinates (4.44) and K = -[2I, I] (u = -2p - 3v, Section 4.5.1)."""
    eps, solver = _check_eps(eps), _solver_name(solver)
    model = model or motion_model("sum")
    lam = model.lam if lam is None else float(lam)
    K = pv_gain_to_sum(2.0, 3.0) if K is None else np.asarray(K, float)
    _check_shape(K, (model.m, model.n), "K")
    if not (d0 > 0 and math.isfinite(d0)):
        raise UserError(f"(4.38): the delay estimate D0 must be positive, got {d0}")
    prob = _UnknownDelayProblem(eps, lam, float(d0), K, model, solver)
    params = {"epsilon": eps, "lambda": lam, "d0": float(d0), "K": K}
    notes = ["corrected (4.38): (4.38a) with the D_bar K~_e-term column, (4.38b) with negative diagonal blocks, "
             "transposed gain blocks and the S5 weight Delta D"]
    if delta_d is not None:
        if not (delta_d >= 0 and math.isfinite(delta_d)):
            raise UserError(f"(4.38): Delta D must be >= 0, got {delta_d}")
        status, margin, Kt = prob.solve(float(delta_d))
        params["delta_d"] = float(delta_d)
        if Kt is None:
            return LMIResult("(4.38)", "delta_D", float(delta_d), False, {}, solver, status, margin, None,
                             prob.time, prob.solves, params, notes, model)
        cert = _max_dd_for_gain(Kt, eps, lam, float(d0), prob.Q, K, model)
        return LMIResult("(4.38)", "delta_D", float(delta_d), margin > 0, {"Ke_tilde": Kt}, solver, status,
                         margin, cert, prob.time, prob.solves, params, notes, model)
    # largest dD
    best: dict = {"dd": None, "Kt": None, "status": "infeasible", "margin": -math.inf}

    def f(dd):
        status, margin, Kt = prob.solve(dd)
        if margin > 0 and (best["dd"] is None or dd > best["dd"]):
            best.update(dd=dd, Kt=Kt, status=status, margin=margin)
        return margin if math.isfinite(margin) else -1.0

    lo = 1e-9
    if f(lo) <= 0:
        notes.append(f"infeasible already for Delta D -> 0: D0 = {d0} s exceeds what (4.38a) allows")
        return LMIResult("(4.38)", "delta_D_max", 0.0, False, {}, solver, best["status"], -math.inf, None,
                         prob.time, prob.solves, params, notes, model)
    hi = max(0.05, 0.5 * d0)
    for _ in range(12):
        if f(hi) <= 0:
            break
        lo, hi = hi, 2.0 * hi
    else:
        raise UserError(f"(4.38): still feasible at Delta D = {hi} s; no finite largest Delta D found")
    try:
        scipy.optimize.brentq(f, lo, hi, xtol=tol, rtol=1e-12, maxiter=100)
    except (ValueError, RuntimeError):
        pass
    Kt = best["Kt"]
    dd = float(best["dd"])
    cert = _max_dd_for_gain(Kt, eps, lam, float(d0), prob.Q, K, model)
    if dd > d0:
        notes.append(f"Delta D > D0: the delay interval is clipped at 0 ([0, {d0 + dd:.6g}] s)")
    return LMIResult("(4.38)", "delta_D_max", dd, True, {"Ke_tilde": Kt}, solver, best["status"], best["margin"],
                     cert, prob.time, prob.solves, params, notes, model)


def unknown_delay_gain_bound(Kt, d0: float, eps: float = 0.1, K=None, lam: float = 1.0,
                             model: Model | None = None) -> float:
    """Largest dD for which a given K~_e satisfies the corrected (4.38) at D0 = d0 (numpy)."""
    model = model or motion_model("sum")
    K = pv_gain_to_sum(2.0, 3.0) if K is None else np.asarray(K, float)
    return _max_dd_for_gain(np.asarray(Kt, float), eps, lam, float(d0), _Q(model, K, lam, "(4.38)"), K, model)


def chapter5_lmi(eps: float = 0.1, solver: str = "CLARABEL") -> LMIResult:
    """(5.9): the largest D (only D' free: one SDP), with the closed form and a bisection in the notes."""
    eps, solver = _check_eps(eps), _solver_name(solver)
    model = Model("Chapter 5 linear region, y = [p + v; v]", "sum", motion_model("sum").A0, CHAPTER5_A1,
                  np.vstack([_I3, _I3]), 1.0)
    Dp = cp.Variable(nonneg=True)
    M = _assemble(_blocks_59(Dp, eps, model), numeric=False)
    status, dt = _solve(cp.Problem(cp.Minimize(Dp), [M << 0]), solver)
    params = {"epsilon": eps, "closed_form": chapter5_closed_form(eps)}
    if not _usable(status) or Dp.value is None or Dp.value <= 0:
        return LMIResult("(5.9)", "D_max", None, False, {}, solver, status, -math.inf, None, dt, 1, params,
                         model=model)
    D = 1.0 / float(Dp.value)
    margin = -_lmax(lmi_59_matrix(D, eps))
    cert = _max_delay_affine(*schur_59(eps))
    return LMIResult("(5.9)", "D_max", D, margin > -ZERO_TOL, {}, solver, status, margin, cert, dt, 1, params,
                     [f"closed form 3 / (11 + 5 eps) = {chapter5_closed_form(eps):.10f} s"], model)


def chapter5_closed_form(eps: float) -> float:
    """D_max of (5.9): 3 / (11 + 5 eps) (module text)."""
    return 3.0 / (11.0 + 5.0 * _check_eps(eps))


def chapter5_bisection(eps: float, tol: float = 1e-12) -> float:
    """D_max of (5.9) by bisection on D with numpy's eigenvalues of G (no solver)."""
    eps = _check_eps(eps)
    lo, hi = 0.0, 1.0
    while _lmax(lmi_59_matrix(hi, eps)) < 0:
        hi *= 2.0
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if mid > 0 and _lmax(lmi_59_matrix(mid, eps)) < 0 else (lo, mid)
    return lo


def _check_shape(M, shape, name):
    if np.shape(M) != tuple(shape):
        raise UserError(f"{name} must be {shape[0]} x {shape[1]}, got shape {np.shape(M)}")


# ============================================================================================== thesis gains
def check_thesis_gains(eps: float = 0.1) -> list[dict]:
    """The gains printed in Sections 4.5.1, 4.5.2 and 4.6 in the corrected LMIs: feasibility at the thesis'
    delays (numpy eigenvalues), the largest delay each gain admits, the optimum over the gain (Clarabel), and the
    exact frequency-domain margin of its error system (chi = 0 and +-eps)."""
    eps = _check_eps(eps)
    rows = []
    pv, sm, vs = motion_model("pv"), motion_model("sum"), visual_servo_model()

    def exact(A1, A0, Ad, lams):
        return min(frequency.state_space_margin(l * A1 + c * A0, Ad).margin for l in lams for c in (-eps, 0.0, eps))

    # (4.19), Section 4.5.1
    M = lmi_419_matrix(KE_4_5_1, 0.3, eps, pv)
    best = known_delay_lmi(eps, pv)
    rows.append({"gain": "K_e, Section 4.5.1", "lmi": "(4.19)", "coordinates": "pv", "at": {"D": 0.3},
                 "feasible": bool(-_lmax(M) > 0), "eig_margin": -_lmax(M),
                 "gain_bound": known_delay_gain_bound(KE_4_5_1, eps, pv), "bound_name": "D_max",
                 "printed_bound": 0.3, "optimal_bound": best.bound,
                 "exact_margin": exact(pv.A1, pv.A0, KE_4_5_1, [1.0])})
    # (4.29), Section 4.5.2
    K452 = np.hstack([2 * _I3, -_I3])
    mats = lmi_429_matrices(KE_TILDE_4_5_2, 0.204, eps, 0.95, 1.05, K452, None, vs)
    best = unknown_lambda_lmi(eps, 0.95, 1.05, K452, model=vs)
    gb = unknown_lambda_gain_bound(KE_TILDE_4_5_2, eps, 0.95, 1.05, K452, None, vs)
    rows.append({"gain": "K~_e, Section 4.5.2", "lmi": "(4.29)", "coordinates": "image",
                 "at": {"D": 0.204, "lambda": [0.95, 1.05]}, "feasible": bool(-max(map(_lmax, mats)) > 0),
                 "eig_margin": -max(map(_lmax, mats)), "gain_bound": gb, "bound_name": "D_max",
                 "printed_bound": 0.204, "optimal_bound": best.bound,
                 "exact_margin": exact(vs.A1, vs.A0, vs.B @ KE_TILDE_4_5_2, [0.95, 1.0, 1.05]),
                 "note": "the printed D_max = 0.204 s does not follow from (4.29): the printed gain satisfies the "
                         f"corrected LMI up to D = {gb:.4f} s and the optimum over K~_e is {best.bound:.4f} s"})
    # (4.38), Sections 4.5.1 and 4.6
    for label, Kt, d0, dd, kp, kv in (("K~_e, Section 4.5.1", KE_TILDE_4_5_1, 0.18, 0.02, 2.0, 3.0),
                                      ("K~_e, Section 4.6", KE_TILDE_4_6, 0.12, 0.05, 2.0, 4.0)):
        K = pv_gain_to_sum(kp, kv)
        a, b = lmi_438_matrices(Kt, d0, dd, eps, K, 1.0, sm)
        best = unknown_delay_lmi(d0, None, eps, K, model=sm)
        rows.append({"gain": label, "lmi": "(4.38)", "coordinates": "sum",
                     "at": {"D0": d0, "delta_D": dd, "u": f"-{kp:g} p - {kv:g} v"},
                     "feasible": bool(-max(_lmax(a), _lmax(b)) > 0), "eig_margin": -max(_lmax(a), _lmax(b)),
                     "gain_bound": unknown_delay_gain_bound(Kt, d0, eps, K, 1.0, sm), "bound_name": "delta_D_max",
                     "printed_bound": dd, "optimal_bound": best.bound,
                     "exact_margin": exact(sm.A1, sm.A0, sm.B @ Kt, [1.0])})
    return rows
