"""Wind of Section 3.4 (fmus.models.turbulence, fmus/components/wind_fmu.py): MIL-F-8785C scales, the filters,
step-independent statistics and spectra, the dt-vs-sqrt(dt) noise bug, determinism, the 1-cosine gust, the FMU."""
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
import scipy.signal
from scipy.integrate import quad, quad_vec

from fmus.models.matrix_exponential import zoh_discretize
from fmus.models.turbulence import (FOOT, TurbulenceBank, WindModel, discretize, low_altitude_scales,
                                    one_minus_cosine, propagate, resolve_scales, spectrum, stationary_covariance,
                                    turbulence_system)
from tests.helpers import fmu_in_initialization, real_port

ROOT = Path(__file__).resolve().parent.parent
V_TEST = 5.0  # with Table 3.2's V = 0.05 m/s, L_u / V is 188 s: statistics would need days of simulated time
SPAN = 0.5
SCALES = resolve_scales(1.2, 3.0)  # Table 3.2: height 1.2 m, W20 = 3 m/s
SIGMA = np.array([SCALES.sigma_u, SCALES.sigma_v, SCALES.sigma_w])
LENGTHS = np.array([SCALES.L_u, SCALES.L_v, SCALES.L_w])
CORRELATION_TIMES = 4000  # of the slowest component (u): sample sigma within ~1 % (1 std)


def bank(model="von_karman", seed=0, **kw):
    return TurbulenceBank(*turbulence_system(model, V_TEST, SCALES, SPAN, **kw), seed)


def long_run(model, h, seed=1):
    b = bank(model, seed)
    steps = int(CORRELATION_TIMES * SCALES.L_u / V_TEST / h)
    return b, b.run(steps, h)


_RUNS = {}


def cached_run(model, h):
    if (model, h) not in _RUNS:
        _RUNS[(model, h)] = long_run(model, h)
    return _RUNS[(model, h)]


# ------------------------------------------------------------------------------------------ parameters
def test_low_altitude_scales_convert_feet_and_take_the_height_magnitude():
    s = low_altitude_scales(-1.2, 3.0)  # NED p3 = -1.2 m: the magnitude is used
    h_ft = 1.2 / FOOT
    assert s.L_w == pytest.approx(1.2)  # L_w = h (Table 3.2: 1.2 m)
    assert s.L_u == s.L_v == pytest.approx(1.2 / (0.177 + 0.000823 * h_ft) ** 1.2)  # = 9.379 m
    assert s.L_u == pytest.approx(9.379, abs=1e-3)
    assert s.sigma_w == pytest.approx(0.3)  # 0.1 W20, W20 in m/s (Table 3.2)
    assert s.sigma_u == s.sigma_v == pytest.approx(0.3 / (0.177 + 0.000823 * h_ft) ** 0.4)
    # at 500 ft the standard's formula in feet, converted back, is what the metre input gives
    s500 = low_altitude_scales(500 * FOOT, 1.0)
    assert s500.L_u / FOOT == pytest.approx(500 / (0.177 + 0.000823 * 500) ** 1.2)
    # overrides: a value > 0 wins, 0 is derived
    o = resolve_scales(1.2, 3.0, L=(0.0, 4.0, 0.0), sigma=(0.0, 0.0, 0.7))
    assert (o.L_u, o.L_v, o.L_w, o.sigma_w) == (pytest.approx(s.L_u), 4.0, pytest.approx(1.2), 0.7)
    assert resolve_scales(0.0, 0.0, L=(1, 2, 3), sigma=(4, 5, 6)) == type(s)(1, 2, 3, 4, 5, 6)
    with pytest.raises(ValueError):
        resolve_scales(0.0, 3.0)


def test_filters_are_the_thesis_and_mil_forms():
    w = np.array([0.05, 0.3, 1.0, 3.0, 20.0])
    s, V, b = SCALES, V_TEST, SPAN
    jw = 1j * w
    Tu, Tv, Tw = s.L_u / V, s.L_v / V, s.L_w / V

    def vk3(T, L, sig):  # thesis H_v, H_w
        return sig * np.sqrt(L / (math.pi * V)) * (1 + 2.7478 * T * jw + 0.3398 * (T * jw) ** 2) / (
            1 + 2.9958 * T * jw + 1.9754 * (T * jw) ** 2 + 0.1539 * (T * jw) ** 3)

    Hu = s.sigma_u * np.sqrt(2 * s.L_u / (math.pi * V)) * (1 + 0.25 * Tu * jw) / (
        1 + 1.357 * Tu * jw + 0.1987 * (Tu * jw) ** 2)
    Hv, Hw = vk3(Tv, s.L_v, s.sigma_v), vk3(Tw, s.L_w, s.sigma_w)
    Hp = s.sigma_w * np.sqrt(0.8 / V) * (math.pi / (4 * b)) ** (1 / 6) / (
        s.L_w ** (1 / 3) * (1 + 4 * b / (math.pi * V) * jw))
    Hq = (jw / V) / (1 + 4 * b / (math.pi * V) * jw) * Hw
    Hr = -(jw / V) / (1 + 3 * b / (math.pi * V) * jw) * Hv
    got = spectrum(*turbulence_system("von_karman", V, s, b), w)
    expected = np.abs(np.stack([Hu, Hv, Hw, Hp, Hq, Hr], axis=1)) ** 2
    assert np.allclose(got, expected, rtol=1e-10)
    # Dryden (MIL-F-8785C)
    Du = s.sigma_u * np.sqrt(2 * s.L_u / (math.pi * V)) / (1 + Tu * jw)
    Dw = s.sigma_w * np.sqrt(s.L_w / (math.pi * V)) * (1 + math.sqrt(3) * Tw * jw) / (1 + Tw * jw) ** 2
    got = spectrum(*turbulence_system("dryden", V, s, b), w)
    assert np.allclose(got[:, [0, 2]], np.abs(np.stack([Du, Dw], axis=1)) ** 2, rtol=1e-10)
    # the rational von Karman forms approximate the exact spectra within 0.25 dB over 0.1..10 V/L
    for T, L, sig, col, exact in ((Tu, s.L_u, s.sigma_u, 0, lambda x: 2 / (1 + x ** 2) ** (5 / 6)),
                                  (Tw, s.L_w, s.sigma_w, 2, lambda x: (1 + 8 / 3 * x ** 2) / (1 + x ** 2) ** (11 / 6))):
        ww = np.logspace(-1, 1, 21) / T
        phi = sig ** 2 * L / (math.pi * V) * exact(1.339 * L * ww / V)
        vk = spectrum(*turbulence_system("von_karman", V, s, b), ww)[:, col]
        assert np.abs(10 * np.log10(vk / phi)).max() < 0.25


def test_variance_is_the_integral_of_the_one_sided_spectrum():
    """The pi convention: sigma^2 = int_0^inf |H|^2 dw, which the state-space noise intensity must reproduce."""
    for model in ("von_karman", "dryden"):
        A, B, C = turbulence_system(model, V_TEST, SCALES, SPAN)
        std = TurbulenceBank(A, B, C, 0).stationary_std
        for i in range(6):
            integral = quad(lambda w: spectrum(A, B, C, w)[0, i], 0, np.inf, limit=400, epsabs=0)[0]
            assert math.sqrt(integral) == pytest.approx(std[i], rel=1e-5)
    vk = TurbulenceBank(*turbulence_system("von_karman", V_TEST, SCALES, SPAN), 0).stationary_std[:3] / SIGMA
    assert vk == pytest.approx([0.98423, 0.98099, 0.98099], abs=1e-5)  # the rational forms' variance deficit
    normalized = bank(normalize_variance=True).stationary_std[:3]
    assert normalized == pytest.approx(SIGMA, rel=1e-12)
    assert bank("dryden").stationary_std[:3] == pytest.approx(SIGMA, rel=1e-12)


def test_discretisation_is_exact_and_stationary():
    A, B, C = turbulence_system("von_karman", V_TEST, SCALES, SPAN)
    P = stationary_covariance(A, B)
    assert np.allclose(A @ P + P @ A.T + B @ B.T, 0, atol=1e-13)
    assert np.allclose(P, scipy.linalg.solve_continuous_lyapunov(A, -B @ B.T), rtol=1e-10, atol=1e-14)
    for h in (0.002, 0.01, 0.3):
        ad, qd = discretize(A, B, h)
        assert np.allclose(ad, scipy.linalg.expm(A * h), rtol=1e-12, atol=1e-15)
        ref = quad_vec(lambda s: scipy.linalg.expm(A * s) @ B @ B.T @ scipy.linalg.expm(A.T * s), 0, h,
                       epsrel=1e-12)[0]
        assert np.allclose(qd, ref, rtol=1e-8, atol=1e-12 * np.abs(ref).max())
        assert np.allclose(ad @ P @ ad.T + qd, P, atol=1e-13)  # P stays the covariance at every step size
    # a long step with fast filters (V = 50 m/s, h = 2 s) would overflow the -A block without the halvings
    A50, B50, _ = turbulence_system("von_karman", 50.0, SCALES, SPAN)
    ad, qd = discretize(A50, B50, 2.0)
    P50 = stationary_covariance(A50, B50)
    assert np.isfinite(qd).all() and np.allclose(ad @ P50 @ ad.T + qd, P50, atol=1e-10)


def test_initial_state_is_drawn_from_the_stationary_distribution():
    first = np.array([WindModel(V=V_TEST, seed=s).bank.output for s in range(2000)])
    assert first.std(axis=0) / bank().stationary_std == pytest.approx(np.ones(6), abs=0.05)


# ------------------------------------------------------------------------------------------ statistics
@pytest.mark.parametrize("h", [0.002, 0.01])
def test_sigma_within_5_percent_of_specification_at_two_steps(h):
    b, y = cached_run("von_karman", h)
    realised = y.std(axis=0)
    err = realised[:3] / SIGMA - 1
    print(f"h = {h}: sigma_u, v, w errors vs specification {np.round(100 * err, 2)} %, "
          f"p, q, r vs filter {np.round(100 * (realised[3:] / b.stationary_std[3:] - 1), 2)} %")
    assert np.abs(err).max() < 0.05
    assert np.abs(realised / b.stationary_std - 1).max() < 0.05
    duration = len(y) * h
    assert (np.abs(y.mean(axis=0))[:3] < 4 * SIGMA * np.sqrt(2 * LENGTHS / (V_TEST * duration))).all()


def test_dryden_sigma_within_5_percent():
    _, y = cached_run("dryden", 0.01)
    err = y.std(axis=0)[:3] / SIGMA - 1
    print(f"Dryden h = 0.01: sigma errors {np.round(100 * err, 2)} %")
    assert np.abs(err).max() < 0.05


def _band_db(y, fs, col, A, B, C):
    """Band averages (5 per decade) of Welch's PSD against the continuous 2 pi |H(j 2 pi f)|^2, in dB."""
    f_break = V_TEST / (2 * math.pi * LENGTHS[col])  # w = V / L
    nperseg = 1 << int(math.ceil(math.log2(20 * fs / (f_break / math.sqrt(10)))))
    f, pxx = scipy.signal.welch(y[:, col], fs=fs, nperseg=nperseg)
    edges = f_break * np.logspace(-0.5, 0.5, 6)
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = (f >= lo) & (f < hi)
        model = 2 * math.pi * spectrum(A, B, C, 2 * math.pi * f[sel])[:, col]
        out.append(10 * math.log10(pxx[sel].mean() / model.mean()))
    return np.array(out)


@pytest.mark.parametrize("h", [0.002, 0.01])
def test_psd_within_1_5_db_over_a_decade_around_the_break_frequency(h):
    b, y = cached_run("von_karman", h)
    deviations = np.array([_band_db(y, 1 / h, col, b.A, b.B, b.C) for col in range(3)])
    print(f"h = {h}: PSD deviation (dB, rows u, v, w; 5 bands over the decade)\n{np.round(deviations, 2)}")
    assert np.abs(deviations).max() < 1.5


@pytest.mark.parametrize("h", [0.002, 0.01])
def test_noise_scaled_with_dt_instead_of_sqrt_dt_fails_the_sigma_test(h):
    """A zero-order hold needs noise of variance 1/h per step (amplitude 1/sqrt(h)); scaling it with h instead
    (variance 1 per step, or tuned at one step) makes sigma depend on the step, which the sigma test catches."""
    A, B, C = turbulence_system("von_karman", V_TEST, SCALES, SPAN)
    g = next(g for g in TurbulenceBank(A, B, C, 0).groups if C[2, g].any())  # the w filter (and q)
    A, B, C = A[np.ix_(g, g)], B[g], C[2, g]
    phi, gamma = zoh_discretize(A, B, h)
    steps = int(CORRELATION_TIMES * SCALES.L_w / V_TEST / h)
    z = np.random.default_rng(3).standard_normal((steps, B.shape[1]))
    x0 = np.zeros(len(g))

    def sigma(amplitude):
        return (propagate(phi, x0, z @ (amplitude * gamma).T) @ C)[steps // 100:].std()  # skip the start

    right = sigma(1 / math.sqrt(h))  # white noise of variance 1/h held over the step
    bug = sigma(1.0)  # noise scaled with h (B h z instead of B sqrt(h) z): variance 1 per step
    tuned_bug = sigma(1 / math.sqrt(0.01))  # the same bug with its gain tuned at h = 10 ms
    exact_model = bank().run(steps, h)[:, 2].std()
    print(f"h = {h}: sigma_w exact {exact_model:.4f}, zoh 1/sqrt(h) {right:.4f}, zoh scaled with h {bug:.4f}, "
          f"tuned at 10 ms {tuned_bug:.4f}; specified {SCALES.sigma_w:.4f}")
    assert abs(exact_model / SCALES.sigma_w - 1) < 0.05
    assert abs(right / SCALES.sigma_w - 1) < 0.05
    assert abs(bug / SCALES.sigma_w - 1) > 0.05
    if h == 0.002:
        assert abs(tuned_bug / SCALES.sigma_w - 1) > 0.05  # right at 10 ms only: the two-step test catches it


# ------------------------------------------------------------------------------------------ determinism, API
def test_same_seed_bit_identical_different_seed_differs_and_run_equals_steps():
    def trace(seed):
        m = WindModel(V=V_TEST, seed=seed)
        rows = []
        for k in range(500):
            m.step(k * 0.01, 0.01)
            rows.append(np.concatenate([m.air_velocity, m.rates, m.uvw]))
        return np.array(rows)

    a, b, c = trace(11), trace(11), trace(12)
    assert np.array_equal(a, b)
    assert (a != c).mean() > 0.99
    b1, b2 = bank(seed=5), bank(seed=5)
    bulk = b1.run(3000, 0.002)
    stepped = np.array([b2.step(0.002) for _ in range(3000)])
    assert np.allclose(bulk, stepped, rtol=0, atol=1e-12)
    assert np.array_equal(bank(seed=5).run(3000, 0.002), bulk)


def test_axes_mean_wind_and_discrete_gust_shape():
    m = WindModel("discrete_gust", heading=math.pi / 2, mean_wind=(1.0, 0.0, 0.0), gust_amplitude=(2.0, 0.5, -1.0),
                  gust_start=1.0, gust_duration=2.0)
    m.start(0.0)
    h, times, values = 0.01, [], []
    for k in range(400):
        m.step(k * h, h)
        times.append((k + 1) * h)
        values.append(m.air_velocity.copy())
        assert np.array_equal(m.rates, np.zeros(3))
    t, v = np.array(times), np.array(values)
    shape = np.where(t <= 1.0, 0.0, np.where(t >= 3.0, 1.0, 0.5 * (1 - np.cos(math.pi * (t - 1.0) / 2.0))))
    # heading pi/2: u points east (n2), v to its right (south, -n1), w down (n3)
    expected = np.stack([1.0 - 0.5 * shape, 2.0 * shape, -1.0 * shape], axis=1)
    assert np.allclose(v, expected, atol=1e-12)
    assert v[np.argmin(np.abs(t - 2.0)), 1] == pytest.approx(1.0)  # half amplitude halfway
    pulse = [one_minus_cosine(t, 0.5, 1.0, "pulse") for t in (0.5, 0.75, 1.0, 1.25, 1.5, 2.0)]
    assert pulse == pytest.approx([0.0, 0.5, 1.0, 0.5, 0.0, 0.0], abs=1e-12)  # rises and falls within 1 s
    still = WindModel("none", mean_wind=(0.3, -0.2, 0.1))
    still.step(0.0, 0.01)
    assert np.array_equal(still.air_velocity, [0.3, -0.2, 0.1]) and not still.rates.any()
    with pytest.raises(ValueError):
        WindModel("gusty")
    with pytest.raises(ValueError):
        WindModel(V=0.0)


def test_correlation_time_and_short_run_warning():
    m = WindModel()  # Table 3.2: V = 0.05 m/s
    assert m.correlation_time == pytest.approx(SCALES.L_u / 0.05)  # 188 s
    assert any("correlation times" in w for w in m.warnings(20.0))
    assert WindModel(V=V_TEST).warnings(100.0) == []
    assert WindModel("discrete_gust").warnings(1.0) == []


# ------------------------------------------------------------------------------------------ the FMU
@pytest.fixture(scope="module")
def wind_fmu(fmu_cache):
    from orchestrator.fmi.build import build_fmu, validate

    r = build_fmu(ROOT / "fmus" / "components" / "wind_fmu.py")
    assert validate(r.path) == []
    return r.path


def _instance(path, stop, values):
    model, inst = fmu_in_initialization(path, "wind", values, stop_time=stop)
    inst.exit_initialization_mode()
    return model, inst


def test_wind_fmu_restores_state_bit_for_bit_and_matches_the_model(wind_fmu):
    model, inst = _instance(wind_fmu, 100.0, {"V": V_TEST, "seed": 42, "heading": 0.3, "mean_wind[1]": 1.5})
    names = [f"{n}[{i}]" for n in ("gust_velocity", "rate_disturbance", "uvw") for i in (1, 2, 3)]
    port = real_port(model, names)
    reference = WindModel(V=V_TEST, seed=42, heading=0.3, mean_wind=(1.5, 0, 0))
    assert np.array_equal(inst.read(port), np.concatenate([reference.air_velocity, reference.rates,
                                                           reference.uvw]))
    for k in range(100):
        inst.do_step(k * 0.01, 0.01)
        reference.step(k * 0.01, 0.01)
    assert np.array_equal(inst.read(port), np.concatenate([reference.air_velocity, reference.rates,
                                                           reference.uvw]))
    state = inst.get_state()

    def continuation():
        rows = []
        for k in range(100, 150):
            inst.do_step(k * 0.01, 0.01)
            rows.append(inst.read(port).copy())
        return np.array(rows)

    first = continuation()
    inst.set_state(state)
    second = continuation()
    assert np.array_equal(first, second) and np.ptp(first, axis=0).min() > 0
    assert not any("[warning]" in line for line in inst.log)
    inst.close()


def test_wind_fmu_warns_when_the_run_is_shorter_than_a_few_correlation_times(wind_fmu):
    _, inst = _instance(wind_fmu, 20.0, {})  # Table 3.2 defaults: L_u / V = 188 s
    assert any(line.startswith("[warning]") and "correlation times" in line for line in inst.log)
    inst.close()
