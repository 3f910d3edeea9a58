"""Wind of Section 3.4: von Karman (or Dryden) turbulence, a mean wind and a discrete 1-cosine gust (numpy only).

Sources: the thesis, Section 3.4 "Wind gust disturbance" and Table 3.2; MIL-F-8785C, Section 3.7 (atmospheric
disturbances: the low-altitude scale lengths and intensities, the von Karman and Dryden spectra with their
angular-rate forms, the discrete gust); the rational von Karman forming filters are those of the Simulink
"Von Karman Wind Turbulence Model (Continuous)" block, the thesis' reference [94].

Forming filters (T = L/V, V the airspeed, L the scale length of the component)
-----------------------------------------------------------------------------
von Karman, the thesis' H_u, H_v, H_w::

    H_u = sigma_u sqrt(2 L_u / (pi V)) (1 + 0.25 T s) / (1 + 1.357 T s + 0.1987 T^2 s^2)
    H_v = sigma_v sqrt(L_v / (pi V)) (1 + 2.7478 T s + 0.3398 T^2 s^2)
          / (1 + 2.9958 T s + 1.9754 T^2 s^2 + 0.1539 T^3 s^3)                     (H_w alike with L_w, sigma_w)

The thesis prints H_u's numerator as ``sigma_u sqrt(2 L_u/(pi V)) + 0.25 L_u/V s`` (and H_v, H_w likewise): a
typesetting slip; the gain multiplies the whole numerator, as in MIL-F-8785C and [94]. These are the standard
rational approximations of the von Karman spectra Phi_u = sigma^2 (2L/(pi V)) / (1 + (1.339 L w/V)^2)^(5/6) and
Phi_v = sigma^2 (L/(pi V)) (1 + 8/3 (1.339 L w/V)^2) / (1 + (1.339 L w/V)^2)^(11/6) (within 0.15 dB (u) and
0.2 dB (v, w) of them for 0.1 <= w L/V <= 10), but their tails fall as w^-2 instead of w^-5/3, so their variance
is 0.9687 sigma_u^2 and 0.9623 sigma_v^2: the realised sigma is 1.6 % (u) and 1.9 % (v, w) below the specified
one. Kept as printed by
default; ``normalize_variance=True`` rescales the gains so the variance is exactly sigma^2.

Dryden (MIL-F-8785C): H_u = sigma_u sqrt(2 L_u/(pi V)) / (1 + T s),
H_v = sigma_v sqrt(L_v/(pi V)) (1 + sqrt(3) T s) / (1 + T s)^2 (H_w alike); variance exactly sigma^2.

Angular rates (MIL-F-8785C, the same for both models; b the span, here the rotor span 2 l = 0.5 m)::

    H_p = sigma_w sqrt(0.8 / V) (pi / (4 b))^(1/6) / (L_w^(1/3) (1 + (4 b/(pi V)) s))   (own white noise)
    q_g = (s/V) / (1 + (4 b/(pi V)) s) w_g,      r_g = -(s/V) / (1 + (3 b/(pi V)) s) v_g

The standard writes q_g with +-, r_g with -+ (the sign depends on the axes of the gust gradient); we take
q_g = +dw/dx, r_g = -dv/dx as in the brief. The forms were derived for wings (b the wingspan); for a quadrotor
b = rotor span is a modelling choice of ours, the thesis gives no value. Note sigma_p does not depend on V and
with Table 3.2 it is large (about 0.4 rad/s); that is what "adds the wind turbulence as a disturbance to the
rotational rates [94]" gives with these numbers.

Noise convention (the classic factor pi)
----------------------------------------
MIL-F-8785C spectra are one-sided in w: sigma^2 = int_0^inf Phi(w) dw. With Phi = |H(jw)|^2 the filters must be
driven by white noise of two-sided intensity pi (E[n(t) n(t')] = pi delta(t - t')), not 1 (which would give
sigma / sqrt(pi)). We realise each filter in state space driven by unit-intensity white noise and put sqrt(pi)
into B. One-sided PSD per Hz of an output: P(f) = 2 pi |H(j 2 pi f)|^2 (``spectrum`` returns |H|^2).

Discretisation (independent of the step)
----------------------------------------
The filter bank is one linear system x' = A x + B n, y = C x (von Karman 11 states: u 2, v 3, w 3, p 1, q 1,
r 1; Dryden 8; 4 unit white noises for u, v, w, p; q and r are filters of the v, w states, so they stay
strictly proper). Over a step h it is advanced exactly: x_{k+1} = Ad x_k + w_k, Ad = e^{A h},
w_k ~ N(0, Qd), Qd = int_0^h e^{As} B B^T e^{A^T s} ds (Van Loan: one matrix exponential of
[[-A, BB^T], [0, A^T]] h, taken over h / 2^k with ||A|| h / 2^k <= 1 and doubled back, so long steps do not
overflow the -A block). Qd is positive definite (each filter is controllable from its noise) but badly
conditioned for small h; it is factored by Cholesky, Qd = F F^T with F lower triangular and a non-negative
diagonal: the one such factor, so a seed gives the same turbulence on every machine (an eigendecomposition leaves
the signs of its vectors to the LAPACK kernel). All of the linear algebra here goes through portable_linalg, whose
bits do not depend on the CPU or the BLAS build, and w_k = F z_k with z_k ~ N(0, I). The initial state is drawn
from the stationary covariance P (A P + P A^T + B B^T = 0, solved by Kronecker vectorisation), so the statistics hold from t = 0;
P - Ad P Ad^T = Qd, so they hold at every step and for every step size. All of this is computed per decoupled
group of states (u; v with r; w with q; p), so the blocks stay exactly independent. Ad and F are cached per
step size. (A zero-order hold of the noise instead needs per-step noise of variance 1/h, i.e. amplitude
1/sqrt(h); scaling it with h, a common bug, makes sigma depend on the step.)

Parameters from altitude (MIL-F-8785C low altitude, h < 1000 ft; h in feet in the standard)
------------------------------------------------------------------------------------------
L_w = h, L_u = L_v = h / (0.177 + 0.000823 h_ft)^1.2, sigma_w = 0.1 W20,
sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h_ft)^0.4, with h_ft = h / 0.3048: the polynomial is evaluated
in feet, the lengths are converted back to metres (the thesis' formulas with h in metres give 9.52 m instead of
9.38 m for L_u at 1.2 m). The thesis uses the desired height for p3^n (NED, negative): we use |height|; Table 3.2's
L_w = 1.2 m is that height. sigma = 0.1 W20 is linear, so sigma has the unit of W20: the thesis says knots but
Table 3.2 gives W20 = 3 m/s; we take m/s (sigma_w = 0.3 m/s). The standard states the low-altitude forms for
h < 1000 ft (a warning is issued above); how far below 10 ft they are meant to hold we could not check (nor
how [94] treats such heights); the thesis applies them at 1.2 m = 3.9 ft and we follow it. Every
scale and sigma can be set directly instead (a value > 0 overrides).

Axes (NED)
----------
u is along the mean-wind direction ``heading`` (rad from n1 = north toward n2 = east), v 90 degrees to its right
(horizontal), w along +n3 (down, as the body z axis of MIL-F-8785C: w > 0 is a downdraft). The air velocity in N
is mean_wind + u e_u + v e_v + w n3. The rate disturbance [p_g, q_g, r_g] is in these turbulence axes and added
to the body rates by the plant: exact when the yaw equals the heading, an approximation otherwise (the thesis
does not say; the FMU has no attitude input).

Discrete gust (MIL-F-8785C 3.7.3.1): v = V_m/2 (1 - cos(pi x/d_m)) for 0 <= x <= d_m and V_m beyond; we write it
in time (x = V (t - t_start), duration = d_m / V). ``pulse`` gives the full 1-cosine, rising and falling within
the duration. Amplitudes per u, v, w axis; the gust has no angular-rate part. Model ``none``: the mean wind only.

With Table 3.2 (and b = 0.5 m) the filters' stationary standard deviations are u 0.586, v 0.584, w 0.294 m/s
(specified 0.595, 0.595, 0.3) and p_g 0.428, q_g 0.320, r_g 0.388 rad/s; they do not depend on V (the spectra
are functions of w/V), only the time scales do: at V = 0.05 m/s, L_u/V = 188 s and 4b/(pi V) = 12.7 s, so a
run of the thesis' length sees a slowly drifting rate offset rather than turbulence (the FMU warns when a run
is shorter than five correlation times L/V).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .matrix_exponential import expm
from .portable_linalg import cholesky_psd, matmul, matvec, norm1, solve

FOOT = 0.3048  # m
MODELS = ("von_karman", "dryden", "discrete_gust", "none")
TURBULENT = ("von_karman", "dryden")
GUST_SHAPES = ("rise_hold", "pulse")
LOW_ALTITUDE_LIMIT = 1000.0 * FOOT  # m, MIL-F-8785C low-altitude region
MIN_CORRELATION_TIMES = 5.0  # a shorter run warns: its sample sigma is off by ~ sqrt(1 / (2 * 5)) = 30 %
NOISE_INTENSITY = math.pi  # two-sided intensity of the driving white noise for one-sided MIL spectra
OUTPUTS = ("u", "v", "w", "p", "q", "r")


@dataclass(frozen=True)
class TurbulenceScales:
    """Scale lengths [m] and intensities [m/s] of u, v, w."""
    L_u: float
    L_v: float
    L_w: float
    sigma_u: float
    sigma_v: float
    sigma_w: float


def low_altitude_scales(height: float, W20: float) -> TurbulenceScales:
    """MIL-F-8785C low-altitude L and sigma (thesis Section 3.4), height in m (sign ignored), W20 in m/s."""
    h = abs(float(height))
    if h <= 0.0:
        raise ValueError("height must be nonzero to derive the turbulence scales (or set L_u, L_v, L_w)")
    poly = 0.177 + 0.000823 * (h / FOOT)  # the standard's polynomial, h in feet
    L_uv = h / poly ** 1.2  # L_u = L_v = h / (0.177 + 0.000823 h)^1.2, the length in the unit of h
    sigma_w = 0.1 * W20  # sigma_w = 0.1 W20
    sigma_uv = sigma_w / poly ** 0.4  # sigma_u / sigma_w = 1 / (0.177 + 0.000823 h)^0.4
    return TurbulenceScales(L_uv, L_uv, h, sigma_uv, sigma_uv, sigma_w)


def resolve_scales(height: float, W20: float, L=(0.0, 0.0, 0.0), sigma=(0.0, 0.0, 0.0)) -> TurbulenceScales:
    """low_altitude_scales with each L_i, sigma_i > 0 given in ``L``, ``sigma`` taking precedence."""
    given = [float(v) for v in (*L, *sigma)]
    if any(v < 0.0 for v in given):
        raise ValueError(f"scale lengths and intensities must be >= 0 (0 = from height and W20), got {given}")
    if all(v > 0.0 for v in given):
        return TurbulenceScales(*given)
    derived = low_altitude_scales(height, W20)
    values = [g if g > 0.0 else d for g, d in zip(given, (derived.L_u, derived.L_v, derived.L_w, derived.sigma_u,
                                                         derived.sigma_v, derived.sigma_w))]
    return TurbulenceScales(*values)


# ---------------------------------------------------------------------------------------- forming filters
# Normalised polynomials in sigma = T s, ascending powers; the gain K multiplies the numerator.
_VON_KARMAN_U = ((1.0, 0.25), (1.0, 1.357, 0.1987))
_VON_KARMAN_VW = ((1.0, 2.7478, 0.3398), (1.0, 2.9958, 1.9754, 0.1539))
_DRYDEN_U = ((1.0,), (1.0, 1.0))
_DRYDEN_VW = ((1.0, math.sqrt(3.0)), (1.0, 2.0, 1.0))


def gust_filters(model: str, V: float, scales: TurbulenceScales):
    """[(K, T, num, den)] of H_u, H_v, H_w: H(s) = K num(T s) / den(T s), polynomials in ascending powers."""
    if model == "von_karman":
        forms = (_VON_KARMAN_U, _VON_KARMAN_VW, _VON_KARMAN_VW)
    elif model == "dryden":
        forms = (_DRYDEN_U, _DRYDEN_VW, _DRYDEN_VW)
    else:
        raise ValueError(f"no turbulence filters for model {model!r}")
    s = scales
    gains = (s.sigma_u * math.sqrt(2.0 * s.L_u / (math.pi * V)),  # sigma_u sqrt(2 L_u / (pi V))
             s.sigma_v * math.sqrt(s.L_v / (math.pi * V)),  # sigma_v sqrt(L_v / (pi V))
             s.sigma_w * math.sqrt(s.L_w / (math.pi * V)))  # sigma_w sqrt(L_w / (pi V))
    times = (s.L_u / V, s.L_v / V, s.L_w / V)
    return [(k, t, num, den) for k, t, (num, den) in zip(gains, times, forms)]


def _canonical(num, den):
    """Controllable canonical (A, b, c) of the strictly proper num(x)/den(x), ascending coefficients."""
    n = len(den) - 1
    lead = den[-1]
    a = np.zeros((n, n))
    a[:-1, 1:] = np.eye(n - 1)
    a[-1, :] = -np.asarray(den[:-1]) / lead
    b = np.zeros(n)
    b[-1] = 1.0
    c = np.zeros(n)
    c[:len(num)] = np.asarray(num) / lead
    return a, b, c


def turbulence_system(model: str, V: float, scales: TurbulenceScales, span: float,
                      normalize_variance: bool = False):
    """(A, B, C) of the whole filter bank: y = [u, v, w, p, q, r] = C x, x' = A x + B n, n unit white (4)."""
    if V <= 0.0:
        raise ValueError(f"airspeed V must be positive, got {V}")
    if span <= 0.0:
        raise ValueError(f"span must be positive, got {span}")
    filters = gust_filters(model, V, scales)
    n_states = sum(len(den) - 1 for _, _, _, den in filters) + 3
    A = np.zeros((n_states, n_states))
    B = np.zeros((n_states, 4))
    C = np.zeros((6, n_states))
    rows = []
    start = 0
    for i, (k, t, num, den) in enumerate(filters):
        # K G(T s) with G = c (x I - a)^-1 b is realised as (a / T, b / T, K c): states stay O(1) for any T.
        a, b, c = _canonical(num, den)
        n = len(b)
        block = slice(start, start + n)
        A[block, block] = a / t
        B[block, i] = math.sqrt(NOISE_INTENSITY) * b / t
        C[i, block] = k * c
        rows.append(block)
        start += n
    if normalize_variance:
        for i, block in enumerate(rows):
            var = float(matvec(C[i:i + 1, block], matvec(stationary_covariance(A[block, block], B[block, i:i + 1]),
                                                          C[i, block]))[0])
            target = (scales.sigma_u, scales.sigma_v, scales.sigma_w)[i] ** 2
            B[block, i] *= math.sqrt(target / var)
    s = scales
    ip, iq, ir = start, start + 1, start + 2
    # p_g: MIL-F-8785C, H_p = sigma_w sqrt(0.8/V) (pi/(4b))^(1/6) / (L_w^(1/3) (1 + (4b/(pi V)) s))
    tau_p = 4.0 * span / (math.pi * V)
    A[ip, ip] = -1.0 / tau_p
    B[ip, 3] = math.sqrt(NOISE_INTENSITY) / tau_p
    C[3, ip] = s.sigma_w * math.sqrt(0.8 / V) * (math.pi / (4.0 * span)) ** (1.0 / 6.0) / s.L_w ** (1.0 / 3.0)
    # q_g = (s/V) / (1 + tau_q s) w_g = (w_g - z_q) / (V tau_q), z_q' = (w_g - z_q) / tau_q, tau_q = 4b/(pi V)
    tau_q = 4.0 * span / (math.pi * V)
    A[iq, :] += C[2] / tau_q
    A[iq, iq] -= 1.0 / tau_q
    C[4] = C[2] / (V * tau_q)
    C[4, iq] = -1.0 / (V * tau_q)
    # r_g = -(s/V) / (1 + tau_r s) v_g = -(v_g - z_r) / (V tau_r), tau_r = 3b/(pi V)
    tau_r = 3.0 * span / (math.pi * V)
    A[ir, :] += C[1] / tau_r
    A[ir, ir] -= 1.0 / tau_r
    C[5] = -C[1] / (V * tau_r)
    C[5, ir] = 1.0 / (V * tau_r)
    return A, B, C


def spectrum(A, B, C, omega) -> np.ndarray:
    """|H(j omega)|^2 of each output (rows of C), the MIL one-sided PSD in rad/s: sigma^2 = int_0^inf dw.

    The one-sided PSD per Hz is 2 pi |H(j 2 pi f)|^2. Shape (len(omega), outputs).
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    n = A.shape[0]
    out = np.empty((omega.size, C.shape[0]))
    for i, w in enumerate(omega):
        g = C @ np.linalg.solve(1j * w * np.eye(n) - A, B)  # includes sqrt(pi)
        out[i] = (np.abs(g) ** 2).sum(axis=1) / NOISE_INTENSITY
    return out


# ---------------------------------------------------------------------------------------- discretisation
def stationary_covariance(A, B) -> np.ndarray:
    """P with A P + P A^T + B B^T = 0 (A Hurwitz), by Kronecker vectorisation (fine for a few dozen states)."""
    n = A.shape[0]
    eye = np.eye(n)
    lhs = np.kron(eye, A) + np.kron(A, eye)  # vec(A P + P A^T) for column-major vec
    p = solve(lhs, -matmul(B, B.T).reshape(-1, order="F")).reshape((n, n), order="F")
    return 0.5 * (p + p.T)


def discretize(A, B, h: float):
    """Exact discretisation of x' = A x + B n (n unit white) over h: (Ad, Qd), Van Loan's method."""
    if not h > 0.0:
        raise ValueError(f"step must be positive, got {h}")
    n = A.shape[0]
    norm = norm1(A) * h
    halvings = max(0, math.ceil(math.log2(norm))) if norm > 1.0 else 0
    sub = h / 2.0 ** halvings
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n] = -A * sub
    m[:n, n:] = matmul(B, B.T) * sub
    m[n:, n:] = A.T * sub
    e = expm(m)
    ad = e[n:, n:].T  # e^{A sub}
    qd = matmul(ad, e[:n, n:])  # Van Loan: Qd = F22^T F12
    for _ in range(halvings):  # x over 2 sub-steps: Ad^2, Ad Qd Ad^T + Qd
        qd = matmul(matmul(ad, qd), ad.T) + qd
        ad = matmul(ad, ad)
    return ad, 0.5 * (qd + qd.T)


def covariance_factor(Q) -> np.ndarray:
    """F with F F^T = Q for a symmetric positive semi-definite Q: its Cholesky factor (lower, diagonal >= 0).

    Unique for a positive definite Q, so the same seed draws the same turbulence on every machine; an
    eigendecomposition (the factor until issue 19) left the signs of the vectors, and the basis of nearly equal
    eigenvalues, to the LAPACK kernel the CPU selected. See portable_linalg.cholesky_psd for singular Q.
    """
    return cholesky_psd(Q)


def independent_groups(A, B) -> list[np.ndarray]:
    """State index sets of the decoupled subsystems: connected through A or a shared noise input of B.

    Ad, Qd and the stationary covariance are block diagonal over them; computing them per group keeps the
    blocks exactly decoupled and makes long runs (``TurbulenceBank.run``) several times cheaper.
    """
    n = A.shape[0]
    linked = (A != 0) | (A.T != 0) | ((np.abs(B) @ np.abs(B).T) != 0)
    group = -np.ones(n, dtype=int)
    count = 0
    for seed in range(n):
        if group[seed] >= 0:
            continue
        todo = [seed]
        group[seed] = count
        while todo:
            i = todo.pop()
            for j in np.flatnonzero(linked[i] & (group < 0)):
                group[j] = count
                todo.append(j)
        count += 1
    return [np.flatnonzero(group == g) for g in range(count)]


def _times(P, Y) -> np.ndarray:
    """P @ Y for a small P and Y of shape (n, N), by rows: no BLAS call (its threads only slow this down)."""
    out = np.empty((P.shape[0], Y.shape[1]))
    tmp = np.empty(Y.shape[1])
    for i in range(P.shape[0]):
        row = out[i]
        np.multiply(Y[0], P[i, 0], out=row)
        for j in range(1, P.shape[1]):
            np.multiply(Y[j], P[i, j], out=tmp)
            row += tmp
    return out


def _sparse_rows(m) -> list:
    """Each row of m as its nonzero entries (column, value), for :func:`_sparse_matvec`."""
    return [[(j, float(v)) for j, v in enumerate(row) if v != 0.0] for row in np.asarray(m, dtype=float)]


def _sparse_matvec(rows, x) -> list:
    """m @ x for m given by :func:`_sparse_rows`, summed in column order in Python floats (same bits anywhere)."""
    out = []
    for row in rows:
        total = 0.0
        for j, v in row:
            total += v * x[j]
        out.append(total)
    return out


def propagate(Ad, x0, inputs) -> np.ndarray:
    """States x_1..x_N of x_{k+1} = Ad x_k + inputs[k] (rows), computed as a parallel (doubling) scan in numpy.

    Equal to the sequential recursion up to rounding (about 1e-15 relative); O(N log N) but vectorised.
    """
    y = np.array(inputs, dtype=float).T.copy()  # (n, N): contiguous rows
    if y.shape[1] == 0:
        return y.T
    y[:, 0] += matvec(Ad, x0)
    power = np.array(Ad, dtype=float)
    shift = 1
    while shift < y.shape[1]:
        # after this pass y_k holds the inputs k - 2 shift + 1 .. k, each propagated to k
        y[:, shift:] += _times(power, y[:, :-shift])
        power = matmul(power, power)
        shift *= 2
    return y.T


class TurbulenceBank:
    """The filter bank with its random stream: exact steps of any size, stationary from the first sample."""

    _CACHE_SIZE = 16
    _CHUNK = 1 << 15
    _BLOCK = 32  # steps whose normals are drawn at once (the same stream as one draw per step, a third of the cost)

    def __init__(self, A, B, C, seed: int):
        self.A, self.B, self.C = np.asarray(A, float), np.asarray(B, float), np.asarray(C, float)
        self.groups = independent_groups(self.A, self.B)
        n = self.A.shape[0]
        self.covariance = np.zeros((n, n))
        factor = np.zeros((n, n))
        for g in self.groups:
            p = stationary_covariance(self.A[np.ix_(g, g)], self.B[g])
            self.covariance[np.ix_(g, g)] = p
            factor[np.ix_(g, g)] = covariance_factor(p)
        self.rng = np.random.default_rng(seed)
        self.x = matvec(factor, self.rng.standard_normal(n))
        self._c_rows = _sparse_rows(self.C)
        self._transitions: dict[float, tuple] = {}
        self._normals = np.zeros((0, n))  # rows drawn ahead for the next steps, the next one at _next
        self._next = 0

    @property
    def output(self) -> np.ndarray:
        return np.array(_sparse_matvec(self._c_rows, self.x.tolist()))

    @property
    def stationary_std(self) -> np.ndarray:
        """Exact standard deviation of each output of the filters (also of their sampled sequence)."""
        return np.sqrt(np.diag(matmul(matmul(self.C, self.covariance), self.C.T)))

    def transition(self, h: float):
        """(Ad, F, blocks, rows) for step h, cached: x_{k+1} = Ad x_k + F z_k, z_k ~ N(0, I); blocks per group;
        rows: [Ad F] by state, its nonzero entries as (column, value), columns of x first, then of z."""
        key = float(h)
        cached = self._transitions.get(key)
        if cached is None:
            if len(self._transitions) >= self._CACHE_SIZE:
                self._transitions.clear()
            n = self.A.shape[0]
            ad, f, blocks = np.zeros((n, n)), np.zeros((n, n)), []
            for g in self.groups:
                ad_g, qd_g = discretize(self.A[np.ix_(g, g)], self.B[g], key)
                f_g = covariance_factor(qd_g)
                ad[np.ix_(g, g)], f[np.ix_(g, g)] = ad_g, f_g
                blocks.append((g, ad_g, f_g))
            cached = self._transitions[key] = (ad, f, blocks, _sparse_rows(np.hstack([ad, f])))
        return cached

    def step(self, h: float) -> np.ndarray:
        self.advance(h)
        return self.output

    def advance(self, h: float) -> None:
        """:meth:`step` without computing the output."""
        rows = self.transition(h)[3]
        i = self._next
        if i == len(self._normals):
            self._normals, i = self.rng.standard_normal((self._BLOCK, self.x.size)).tolist(), 0
        self._next = i + 1
        self.x = np.array(_sparse_matvec(rows, self.x.tolist() + self._normals[i]))

    def run(self, steps: int, h: float) -> np.ndarray:
        """Outputs after each of ``steps`` steps of h, shape (steps, 6): ``steps`` calls of step(h) at once.

        Draws the same random numbers in the same order as the calls would, so the result equals theirs to
        rounding; for long runs (statistics, spectra) where a Python loop would take minutes.
        """
        blocks = self.transition(h)[2]
        out = np.zeros((steps, self.C.shape[0]))
        drawn = min(steps, len(self._normals) - self._next)  # normals step() drew ahead come first
        for k in range(drawn):
            out[k] = self.step(h)
        for first in range(drawn, steps, self._CHUNK):
            count = min(self._CHUNK, steps - first)
            z = self.rng.standard_normal((count, self.x.size))
            for g, ad_g, f_g in blocks:
                states = propagate(ad_g, self.x[g], _times(f_g, z[:, g].T).T)
                self.x[g] = states[-1]
                out[first:first + count] += _times(self.C[:, g], states.T).T
        return out


# ---------------------------------------------------------------------------------------- discrete gust
def one_minus_cosine(t: float, start: float, duration: float, shape: str = "rise_hold") -> float:
    """Unit 1-cosine gust at time t (MIL-F-8785C 3.7.3.1 in time; ``pulse``: rise and fall within duration)."""
    tau = t - start
    if tau <= 0.0:
        return 0.0
    if shape == "rise_hold":
        return 1.0 if tau >= duration else 0.5 * (1.0 - math.cos(math.pi * tau / duration))
    return 0.0 if tau >= duration else 0.5 * (1.0 - math.cos(2.0 * math.pi * tau / duration))


def wind_axes(heading: float) -> np.ndarray:
    """Columns e_u, e_v, e_w in N (NED): u along the heading, v to its right, w down."""
    c, s = math.cos(heading), math.sin(heading)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class WindModel:
    """Mean wind plus turbulence or a discrete gust; air velocity in N and the rate disturbance."""

    def __init__(self, model: str = "von_karman", *, W20: float = 3.0, V: float = 0.05, height: float = 1.2,
                 L=(0.0, 0.0, 0.0), sigma=(0.0, 0.0, 0.0), heading: float = 0.0, mean_wind=(0.0, 0.0, 0.0),
                 span: float = 0.5, gust_amplitude=(0.0, 0.0, 0.0), gust_start: float = 0.0,
                 gust_duration: float = 1.0, gust_shape: str = "rise_hold", normalize_variance: bool = False,
                 seed: int = 0):
        if model not in MODELS:
            raise ValueError(f"model must be one of {', '.join(MODELS)}, got {model!r}")
        if gust_shape not in GUST_SHAPES:
            raise ValueError(f"gust_shape must be one of {', '.join(GUST_SHAPES)}, got {gust_shape!r}")
        if model == "discrete_gust" and not gust_duration > 0.0:
            raise ValueError(f"gust_duration must be positive, got {gust_duration}")
        self.model = model
        self.V = float(V)
        self.height = abs(float(height))
        self.axes = wind_axes(float(heading))
        self.mean_wind = np.asarray(mean_wind, dtype=float).copy()
        self.gust_amplitude = np.asarray(gust_amplitude, dtype=float).copy()
        self.gust_start, self.gust_duration, self.gust_shape = float(gust_start), float(gust_duration), gust_shape
        self.scales = None
        self.bank = None
        if model in TURBULENT:
            self.scales = resolve_scales(height, W20, L, sigma)
            self.bank = TurbulenceBank(*turbulence_system(model, self.V, self.scales, float(span),
                                                          normalize_variance), seed)
        self.uvw = np.zeros(3)
        self.rates = np.zeros(3)
        self._update(0.0)

    @property
    def correlation_time(self) -> float:
        """Longest L / V [s]: the time to fly through the longest scale length (0 without turbulence)."""
        if self.scales is None:
            return 0.0
        return max(self.scales.L_u, self.scales.L_v, self.scales.L_w) / self.V

    def warnings(self, duration: float | None) -> list[str]:
        """Why the realised turbulence of a run of ``duration`` s may not show the specified statistics."""
        out = []
        if self.scales is None:
            return out
        tc = self.correlation_time
        if duration is not None and duration < MIN_CORRELATION_TIMES * tc:
            err = math.sqrt(tc / (2.0 * max(duration, 1e-300)))
            out.append(f"the run ({duration:.6g} s) is shorter than {MIN_CORRELATION_TIMES:g} correlation times "
                       f"L/V = {tc:.6g} s: its sample sigma may differ from the specified one by ~{100 * err:.0f} % "
                       f"or more (at V = {self.V:g} m/s the turbulence is nearly a random constant)")
        if self.height > LOW_ALTITUDE_LIMIT:
            out.append(f"height {self.height:g} m is above the MIL-F-8785C low-altitude region (1000 ft)")
        return out

    def start(self, t0: float) -> None:
        """Outputs at the start time (turbulence: the stationary initial state already drawn)."""
        self._update(t0)

    def step(self, t: float, h: float) -> None:
        """Advance from t to t + h; the outputs are those at t + h."""
        if self.bank is not None:
            self.bank.advance(h)
        self._update(t + h)

    def _update(self, t: float) -> None:
        if self.bank is not None:
            y = self.bank.output
            self.uvw[:] = y[:3]
            self.rates[:] = y[3:]
        elif self.model == "discrete_gust":
            self.uvw[:] = self.gust_amplitude * one_minus_cosine(t, self.gust_start, self.gust_duration,
                                                                 self.gust_shape)

    @property
    def air_velocity(self) -> np.ndarray:
        """Air velocity in N [m/s]: mean wind plus the gust components along e_u, e_v, e_w (a portable product:
        numpy's @ is the BLAS kernel's, whose bits vary with the CPU, and the native twin must match)."""
        return self.mean_wind + matvec(self.axes, self.uvw)
