"""Vicon + AHRS measurements (Sections 2.2 and 3.4): sampling, velocity filter, noise, bias, seeding, the FMU."""
import math
from functools import partial
from pathlib import Path

import numpy as np
import pytest

from fmus.models.sensors import MeasurementModel, wrap_angle, yaw_rate
from tests.helpers import fmu_in_initialization, real_port

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "fmus" / "components" / "measurements_fmu.py"
QUIET = dict(noise=False)
OUTPUTS = ("p_meas", "v_meas", "eta_meas", "omega_meas", "psi_dot_meas")


def constant(p=(0.1, -0.2, -1.0), eta=(0.05, -0.03, 0.4), omega=(0.01, 0.02, -0.03)):
    values = tuple(np.array(x, dtype=float) for x in (p, eta, omega))
    return lambda t: values


def drive(model, signals, n, h, t0=0.0):
    """Start at t0 and take n steps of h; returns time and each output at t0 and after every step."""
    model.start(t0, *signals(t0))
    rows, times, messages = [_outputs(model)], [t0], []
    for k in range(1, n + 1):
        t = t0 + k * h
        messages += model.step(t, h, *signals(t))
        rows.append(_outputs(model))
        times.append(t)
    out = {name: np.array([r[i] for r in rows]) for i, name in enumerate(OUTPUTS)}
    out["t"], out["messages"] = np.array(times), messages
    return out


def _outputs(model):
    return (model.p_meas.copy(), model.v_meas.copy(), model.eta_meas.copy(), model.omega_meas.copy(),
            model.psi_dot_meas)


def changes(x):
    """Indices k >= 1 at which x[k] differs from x[k - 1]."""
    diff = np.any(np.diff(x, axis=0) != 0, axis=tuple(range(1, x.ndim))) if x.ndim > 1 else np.diff(x) != 0
    return np.flatnonzero(diff) + 1


# ---------------------------------------------------------------------------------------------- velocity filter
def test_position_ramp_gives_its_slope_after_settling_with_first_order_lag_tau():
    tau, period, h, ts = 0.02, 0.01, 0.001, 0.1
    c = np.array([1.5, -0.7, 0.2])
    ramp = lambda t: (c * max(0.0, t - ts), np.zeros(3), np.zeros(3))  # noqa: E731
    out = drive(MeasurementModel(velocity_filter_time_constant=tau, vicon_rate=1 / period, **QUIET), ramp, 1000, h)
    samples = np.arange(0, 1001, 10)  # the 100 Hz instants
    t, v = out["t"][samples], out["v_meas"][samples]
    # exact discretisation of s/(tau s + 1) under a first-order hold: v(t_k) = c (1 - exp(-(t_k - t_s)/tau))
    expected = c * (1.0 - np.exp(-np.maximum(t - ts, 0.0) / tau))[:, None]
    assert np.abs(v - expected).max() < 1e-12
    at_tau = np.flatnonzero(np.isclose(t, ts + tau))[0]
    assert np.allclose(v[at_tau], c * (1 - math.exp(-1)), rtol=0, atol=1e-12)  # 63 % after one tau: lag tau
    settled = t >= ts + tau * math.log(np.abs(c).max() / 1e-10)
    assert settled.sum() > 40 and np.abs(v[settled] - c).max() < 1e-9
    assert np.abs(out["p_meas"][samples] - c * np.maximum(t - ts, 0.0)[:, None]).max() == 0.0


@pytest.mark.parametrize("tau", [0.02, 0.05, 0.0])
def test_constant_acceleration_is_tracked_with_lag_tau(tau):
    period, accel = 0.01, np.array([2.0, -1.0, 9.8])
    parabola = lambda t: (0.5 * accel * t * t, np.zeros(3), np.zeros(3))  # noqa: E731
    out = drive(MeasurementModel(velocity_filter_time_constant=tau, **QUIET), parabola, 200, period)
    lag = (out["t"][:, None] - out["v_meas"] / accel)[-1]
    # L = T/2 + T/(exp(T/tau) - 1) = tau + T^2/(12 tau) + O(T^4/tau^3); T/2 for the plain difference (tau = 0)
    exact = period / 2 + (period / math.expm1(period / tau) if tau > 0 else 0.0)
    assert np.abs(lag - exact).max() < 1e-9
    if tau > 0:
        assert exact == pytest.approx(tau + period ** 2 / (12 * tau), abs=period ** 4 / (360 * tau ** 3))


# ---------------------------------------------------------------------------------------------- sampling
@pytest.mark.parametrize("rate, every", [(100.0, 10), (200.0, 5), (50.0, 20)])
def test_vicon_is_sample_and_hold_at_its_rate(rate, every):
    moving = lambda t: (np.array([t, 2 * t, -t]), np.array([0.1, 0.0, t]), np.array([t, 0.0, 0.0]))  # noqa: E731
    out = drive(MeasurementModel(vicon_rate=rate, seed=1), moving, 200, 0.001)
    for name in ("p_meas", "v_meas"):
        assert changes(out[name]).tolist() == list(range(every, 201, every))
    # the AHRS samples at every FMU step by default, at ahrs_rate when given
    assert changes(out["eta_meas"]).tolist() == list(range(1, 201))
    held = drive(MeasurementModel(ahrs_rate=250.0, seed=1), moving, 200, 0.001)
    for name in ("eta_meas", "omega_meas", "psi_dot_meas"):
        assert changes(held[name]).tolist() == list(range(4, 201, 4))
    assert out["messages"] == [] and held["messages"] == []


def test_off_grid_step_samples_at_first_boundary_after_each_instant_and_warns_once():
    c = np.array([0.3, -0.1, 0.05])
    ramp = lambda t: (c * t, np.zeros(3), np.zeros(3))  # noqa: E731
    h = 0.003  # does not divide the 5 ms period of 200 Hz
    out = drive(MeasurementModel(vicon_rate=200.0, **QUIET), ramp, 400, h)
    # instants 5, 10, 15, 20 ms ... are taken at the boundaries 6, 12, 15, 21 ms ...
    taken = np.round(out["t"][changes(out["p_meas"])] * 1000).astype(int)
    assert taken[:6].tolist() == [6, 12, 15, 21, 27, 30]
    assert len(out["messages"]) == 1 and "does not divide" in out["messages"][0]
    # the derivative uses the actual intervals, so the ramp is still exact after settling
    assert np.abs(out["v_meas"][-50:] - c).max() < 1e-9
    coarse = drive(MeasurementModel(vicon_rate=200.0, **QUIET), ramp, 50, 0.01)  # step longer than the period
    assert changes(coarse["p_meas"]).tolist() == list(range(1, 51))
    assert "effective rate is the step rate" in coarse["messages"][0]


# ---------------------------------------------------------------------------------------------- noise, bias
def test_noise_statistics_match_the_parameters():
    sigma_p = np.array([1e-3, 2e-3, 5e-4])
    sigma_eta = np.array([0.01, 0.005, 0.02])
    sigma_omega = np.array([0.01, 0.03, 0.002])
    truth = constant()
    p, eta, omega = truth(0.0)
    period, tau, n = 0.01, 0.02, 20000
    out = drive(MeasurementModel(position_noise=sigma_p, eta_noise=sigma_eta, omega_noise=sigma_omega, seed=5,
                                 velocity_filter_time_constant=tau), truth, n, period)
    for name, true, sigma in (("p_meas", p, sigma_p), ("eta_meas", eta, sigma_eta), ("omega_meas", omega, sigma_omega)):
        err = out[name] - true
        assert np.allclose(err.std(axis=0), sigma, rtol=0.03)
        assert np.all(np.abs(err.mean(axis=0)) < 4 * sigma / math.sqrt(n))
    # the differentiated noise: sigma (1 - a) sqrt(2 / (1 + a)) / T (sensors module docstring)
    a = math.exp(-period / tau)
    assert np.allclose(out["v_meas"][100:].std(axis=0), sigma_p * (1 - a) * math.sqrt(2 / (1 + a)) / period,
                       rtol=0.05)


def test_defaults_are_a_vicon_and_an_ahrs():
    m = MeasurementModel()
    assert m.vicon.rate == 100.0 and m.vicon.tau == 0.02 and np.all(m.vicon.std == 1e-3)
    assert np.allclose(m.ahrs.noise_std, [math.radians(0.5)] * 3 + [0.01] * 3) and m.ahrs.rate == 0.0
    assert np.all(m.ahrs.bias0 == 0) and np.all(m.ahrs.walk_std == 0)


def test_constant_and_random_walk_bias():
    eta_bias, omega_bias = np.array([0.01, -0.02, 0.03]), np.array([0.002, 0.0, -0.004])
    truth = constant()
    _, eta, omega = truth(0.0)
    silent = dict(eta_noise=np.zeros(3), omega_noise=np.zeros(3))
    out = drive(MeasurementModel(eta_bias=eta_bias, omega_bias=omega_bias, **silent), truth, 50, 0.01)
    assert np.abs(out["eta_meas"] - eta - eta_bias).max() < 1e-15
    assert np.abs(out["omega_meas"] - omega - omega_bias).max() < 1e-15
    walk, h, n = np.array([0.001, 0.002, 0.004]), 0.01, 20000
    out = drive(MeasurementModel(omega_bias_random_walk=walk, **silent), truth, n, h, t0=3.0)
    bias = out["omega_meas"] - omega
    assert np.all(bias[0] == 0.0)  # the walk starts at the constant bias
    assert np.allclose(np.diff(bias, axis=0).std(axis=0), walk * math.sqrt(h), rtol=0.03)
    assert np.all(out["eta_meas"] == eta)


def test_noise_switch_off_passes_through_exactly():
    rng = np.random.default_rng(0)
    table = rng.uniform(-1, 1, size=(301, 9)) * [5, 5, 5, 3, 1.5, 3, 2, 2, 2]

    def signals(t):
        row = table[round(t / 0.001)]
        return row[:3], row[3:6], row[6:]

    biased = dict(eta_bias=[0.1, 0.1, 0.1], omega_bias=[0.1, 0.1, 0.1], omega_bias_random_walk=[1.0, 1.0, 1.0])
    out = drive(MeasurementModel(noise=False, **biased), signals, 300, 0.001)
    assert np.array_equal(out["eta_meas"], table[:, 3:6]) and np.array_equal(out["omega_meas"], table[:, 6:])
    samples = np.arange(0, 301, 10)
    assert np.array_equal(out["p_meas"][samples], table[samples, :3])
    assert np.array_equal(out["p_meas"], table[samples, :3][np.arange(301) // 10])  # held in between


def test_roll_and_yaw_are_wrapped():
    assert wrap_angle(math.pi) == math.pi and wrap_angle(-math.pi) == math.pi
    assert wrap_angle(0.3) == 0.3 and wrap_angle(-3.0) == -3.0
    assert wrap_angle(3.5) == pytest.approx(3.5 - 2 * math.pi, abs=1e-15)
    assert wrap_angle(-7.0) == pytest.approx(-7.0 + 2 * math.pi, abs=1e-15)
    near_pi = constant(eta=(3.1, 0.0, 3.1))
    out = drive(MeasurementModel(eta_bias=[0.1, 0.1, 0.1], eta_noise=np.zeros(3)), near_pi, 3, 0.01)
    assert np.allclose(out["eta_meas"], [3.2 - 2 * math.pi, 0.1, 3.2 - 2 * math.pi], atol=1e-14)


def test_psi_dot_meas_is_the_yaw_rate_of_2_8():
    phi, theta, psi = 0.3, -0.4, 1.0
    q, r = -0.5, 0.7
    out = drive(MeasurementModel(**QUIET), constant(eta=(phi, theta, psi), omega=(0.2, q, r)), 2, 0.01)
    expected = (math.sin(phi) * q + math.cos(phi) * r) / math.cos(theta)
    assert np.abs(out["psi_dot_meas"] - expected).max() < 1e-14
    noisy = drive(MeasurementModel(seed=3), constant(eta=(phi, theta, psi), omega=(0.2, q, r)), 20, 0.01)
    for k in range(21):
        e, w = noisy["eta_meas"][k], noisy["omega_meas"][k]
        assert noisy["psi_dot_meas"][k] == pytest.approx((math.sin(e[0]) * w[1] + math.cos(e[0]) * w[2])
                                                         / math.cos(e[1]), abs=1e-14)
        assert noisy["psi_dot_meas"][k] == yaw_rate(e, w)


# ---------------------------------------------------------------------------------------------- seeding
def test_same_seed_same_results_different_seeds_differ():
    moving = lambda t: (np.array([t, 0.0, -1.0]), np.array([0.0, 0.1, t]), np.zeros(3))  # noqa: E731
    walk = dict(eta_bias_random_walk=[1e-3] * 3, omega_bias_random_walk=[1e-3] * 3)
    first = drive(MeasurementModel(seed=42, **walk), moving, 300, 0.001)
    again = drive(MeasurementModel(seed=42, **walk), moving, 300, 0.001)
    other = drive(MeasurementModel(seed=43, **walk), moving, 300, 0.001)
    for name in OUTPUTS:
        assert np.array_equal(first[name], again[name])
        assert not np.any(first[name][10:] == other[name][10:])  # v_meas starts at v0 until the second sample
    # one stream per sensor: the Vicon realisation does not depend on the AHRS settings
    quiet_ahrs = drive(MeasurementModel(seed=42, eta_noise=np.zeros(3), ahrs_rate=100.0), moving, 300, 0.001)
    assert np.array_equal(first["p_meas"], quiet_ahrs["p_meas"])


def test_bad_parameters_are_named():
    for kwargs, word in ((dict(vicon_rate=0.0), "vicon_rate"), (dict(ahrs_rate=-1.0), "ahrs_rate"),
                         (dict(position_noise=[1e-3, -1.0, 0.0]), "position_noise"),
                         (dict(velocity_filter_time_constant=-0.1), "velocity_filter_time_constant"),
                         (dict(seed=-1), "seed"), (dict(eta_bias=[0.0, 0.0]), "eta_bias")):
        with pytest.raises(ValueError, match=word):
            MeasurementModel(**kwargs)
    assert "200 Hz" in MeasurementModel(vicon_rate=500.0).warnings[0]


# ---------------------------------------------------------------------------------------------- the FMU
@pytest.fixture(scope="module")
def measurements_fmu():
    from orchestrator.fmi.build import build_fmu, validate

    r = build_fmu(SCRIPT)
    assert validate(r.path) == []
    return r.path


def test_fmu_builds_validates_and_declares_its_dependencies(measurements_fmu):
    from orchestrator.fmi.fmu import load_model

    model = load_model(measurements_fmu)
    names = set(model.variables)
    for vec in ("p", "eta", "omega", "p_meas", "v_meas", "eta_meas", "omega_meas", "position_noise"):
        assert {f"{vec}[{i}]" for i in (1, 2, 3)} <= names
    assert {"psi_dot_meas", "seed", "noise", "vicon_rate", "velocity_filter_time_constant"} <= names
    assert model.feedthrough_inputs() == {f"{v}[{i}]" for v in ("p", "eta", "omega") for i in (1, 2, 3)}
    deps = {name: set(d) for name, d in model.output_dependencies.items()}
    assert deps["p_meas[2]"] == deps["v_meas[3]"] == {"p[1]", "p[2]", "p[3]"}
    assert deps["omega_meas[1]"] == {"omega[1]", "omega[2]", "omega[3]"}
    assert deps["psi_dot_meas"] == {f"{v}[{i}]" for v in ("eta", "omega") for i in (1, 2, 3)}


def _instance(fmu_path, name, values, t0=0.0):
    model, inst = fmu_in_initialization(fmu_path, name, values, stop_time=t0 + 10.0, start_time=t0)
    inst.exit_initialization_mode()
    vr = partial(real_port, model)
    inputs = vr([f"{v}[{i}]" for v in ("p", "eta", "omega") for i in (1, 2, 3)])
    outputs = vr([f"{v}[{i}]" for v in ("p_meas", "v_meas", "eta_meas", "omega_meas") for i in (1, 2, 3)]
                 + ["psi_dot_meas"])
    return inst, inputs, outputs


def _run(inst, inputs, outputs, k0, n, h, t0):
    rows = []
    for k in range(k0, k0 + n):
        t = t0 + k * h
        inputs.values[:] = [t, -t, -1.0 - 0.1 * t, 0.1, -0.05, math.sin(t), 0.2, -0.1, 0.3 * t]
        inst.write(inputs)
        inst.do_step(t, h)
        rows.append(inst.read(outputs).copy())
    return np.array(rows)


def test_fmu_is_seeded_and_restores_its_state_bit_for_bit(measurements_fmu):
    t0, h = 1.0, 0.002
    values = {"seed": 7, "eta_bias_random_walk[3]": 0.01, "omega_bias[1]": 0.02}
    inst, inputs, outputs = _instance(measurements_fmu, "meas", {**values, "p[3]": -1.0}, t0)
    initial = inst.read(outputs).copy()
    assert np.abs(initial[:3] - [0, 0, -1.0]).max() < 5e-3 and np.all(initial[3:6] == 0.0)  # valid at t0
    before = _run(inst, inputs, outputs, 0, 100, h, t0)
    assert changes(before[:, :3]).tolist() == list(range(4, 100, 5))  # 100 Hz from t0 with 2 ms steps
    snapshot, at_snapshot = inst.get_state(), before[-1]
    first = _run(inst, inputs, outputs, 100, 60, h, t0)
    inst.set_state(snapshot)
    assert np.array_equal(inst.read(outputs), at_snapshot)
    second = _run(inst, inputs, outputs, 100, 60, h, t0)
    assert np.array_equal(first, second)  # generators, filter and bias restored with the state
    twin, twin_in, twin_out = _instance(measurements_fmu, "twin", {**values, "p[3]": -1.0}, t0)
    assert np.array_equal(_run(twin, twin_in, twin_out, 0, 160, h, t0), np.vstack([before, first]))
    other, other_in, other_out = _instance(measurements_fmu, "other", {**values, "seed": 8, "p[3]": -1.0}, t0)
    assert not np.array_equal(_run(other, other_in, other_out, 0, 160, h, t0), np.vstack([before, first]))
    for i in (inst, twin, other):
        i.close()


def test_fmu_logs_an_off_grid_step(measurements_fmu):
    inst, inputs, outputs = _instance(measurements_fmu, "jitter", {"vicon_rate": 200.0})
    _run(inst, inputs, outputs, 0, 3, 0.003, 0.0)
    assert sum("does not divide" in line for line in inst.log) == 1
    inst.close()


def test_scenario_free_fall_measured_without_lag_and_with_a_connection_delay(measurements_fmu, write_scenario):
    from orchestrator.engine.simulation import run_scenario

    path = write_scenario(f"""
stop_time: 1.0
base_step: 0.001
seed: 11
components:
  plant: {{fmu: QuadrotorPlant}}
  meas:
    fmu: {measurements_fmu}
    parameters: {{noise: false}}
  late:
    fmu: {measurements_fmu}
    parameters: {{noise: false}}
connections:
  - {{from: plant.p, to: meas.p}}
  - {{from: plant.eta, to: meas.eta}}
  - {{from: plant.omega, to: meas.omega}}
  - {{from: plant.p, to: late.p, delay: 0.01}}
record:
  variables: [plant.p, plant.v, meas.p_meas, meas.v_meas, late.p_meas]
""")
    r = run_scenario(path, write=False)
    assert r.outcome.status == "completed"
    t, p3 = r.time, r.column("plant.p[3]")
    on_sample = np.flatnonzero(np.isclose((t * 100) % 1, 0) | np.isclose((t * 100) % 1, 1))
    assert np.array_equal(r.column("meas.p_meas[3]")[on_sample], p3[on_sample])  # Gauss-Seidel: no lag
    k = on_sample[on_sample >= 10]
    assert np.array_equal(r.column("late.p_meas[3]")[k], p3[k - 10])  # one 10 ms sample of connection delay
    lag = 0.01 / 2 + 0.01 / math.expm1(0.01 / 0.02)
    late = on_sample[t[on_sample] > 0.5]  # settled: v = g (t - L) at the samples (RK4 is exact for a parabola)
    assert np.abs(r.column("meas.v_meas[3]")[late] - 9.8 * (t[late] - lag)).max() < 1e-9
    seeded = [r.system.components[name].seed for name in ("meas", "late")]
    assert None not in seeded and seeded[0] != seeded[1]
