"""Mode parameters switched in flight (issue 14 §2): tunable parameters set in Step Mode through FMI, between two
steps, take effect at the next step; fixed ones are refused with fmi2Error and a one-line message naming them.

The instances are driven through orchestrator.fmi.fmu.FmuInstance (fmpy's FMU2Slave and this project's FMI binary),
as the master's scenario events will drive them."""
from pathlib import Path

import numpy as np
import pytest

from orchestrator.fmi.fmu import FmuCallError, load_model
from tests import test_predictor
from tests.helpers import fmu_in_initialization, real_port

ROOT = Path(__file__).resolve().parent.parent
H = 0.01
RNG_SEED = 14


@pytest.fixture(scope="module")
def built():
    """``built(script)``: the FMU of fmus/components/<script>.py, built once and validated (tunable variables
    keep the model description valid)."""
    from orchestrator.fmi.build import build_fmu, validate

    paths = {}

    def get(script):
        if script not in paths:
            paths[script] = build_fmu(ROOT / "fmus" / "components" / f"{script}.py").path
            assert validate(paths[script]) == []
        return paths[script]
    return get


@pytest.fixture(scope="module")
def predictor_fmu(built):
    return built("predictor_fmu")


def _run(path, parameters, inputs, outputs, sequence, switch=None, h=H):
    """Outputs after initialization and after each step (rows), with ``sequence[k]`` set as the inputs before
    step k; ``switch`` = (k, values): set ``values`` in Step Mode just before step k (or, for a function,
    call it with the model and the instance there)."""
    model, inst = fmu_in_initialization(path, "x", parameters)
    port_in = real_port(model, inputs) if inputs else None
    port_out = real_port(model, outputs)
    if port_in is not None:
        port_in.values[:] = sequence[0]
        inst.write(port_in)
    inst.exit_initialization_mode()
    rows = [inst.read(port_out).copy()]
    for k, values in enumerate(sequence):
        if switch is not None and switch[0] == k:
            if callable(switch[1]):
                switch[1](model, inst)
            else:
                inst.set_values(switch[1])
        if port_in is not None:
            port_in.values[:] = values
            inst.write(port_in)
        inst.do_step(k * h, h)
        rows.append(inst.read(port_out).copy())
    log = list(inst.log)
    inst.close()
    return np.array(rows), log


def _variability(path, name):
    return load_model(path).variables[name].variability


# ------------------------------------------------------------------------------------------------ Predictor
PRED_IN, PRED_OUT = test_predictor.IN_NAMES, test_predictor.OUT_NAMES


def _predictor_inputs(n):
    return test_predictor._input_sequence(n)


@pytest.mark.parametrize("form", ["known_delay", "known_delay_control"])
def test_predictor_switched_on_in_flight(predictor_fmu, form):
    """DLY_PRED_ON switched on at step 30: the outputs equal the always-off run up to the switch, bit for bit,
    and the always-on run from the next step on (z ran all along); on at t = 0 equals always-on."""
    assert _variability(predictor_fmu, "enabled") == "tunable"
    seq = _predictor_inputs(60)
    common = {"form": form, "delay": 0.05}
    off, _ = _run(predictor_fmu, {**common, "enabled": False}, PRED_IN, PRED_OUT, seq)
    on, _ = _run(predictor_fmu, {**common, "enabled": True}, PRED_IN, PRED_OUT, seq)
    switched, log = _run(predictor_fmu, {**common, "enabled": False}, PRED_IN, PRED_OUT, seq,
                         switch=(30, {"enabled": True}))
    assert not [line for line in log if line.startswith("[error]")]
    assert np.array_equal(switched[:31], off[:31])  # rows 0..30: t = 0 .. 0.30 s, before the switch acts
    assert np.array_equal(switched[31:], on[31:])  # from t = 0.31 s: the prediction of a run on all along
    assert not np.array_equal(on[31:, :6], off[31:, :6])  # and that is a change
    assert np.array_equal(off[:, 9:], on[:, 9:])  # z and the prediction error do not depend on the mode
    at_zero, _ = _run(predictor_fmu, {**common, "enabled": False}, PRED_IN, PRED_OUT, seq,
                      switch=(0, {"enabled": True}))
    assert np.array_equal(at_zero[1:], on[1:]) and np.array_equal(at_zero[0], off[0])
    back_off, _ = _run(predictor_fmu, {**common, "enabled": True}, PRED_IN, PRED_OUT, seq,
                       switch=(30, {"enabled": False}))
    assert np.array_equal(back_off[:31], on[:31]) and np.array_equal(back_off[31:], off[31:])


def test_fixed_parameter_in_step_mode_is_an_fmi_error_naming_it(predictor_fmu):
    """A fixed parameter set after initialization: fmi2Error, one line naming it, nothing set, the instance
    goes on exactly as if the call had not been made."""
    seq = _predictor_inputs(20)
    plain, _ = _run(predictor_fmu, {"delay": 0.05}, PRED_IN, PRED_OUT, seq)

    def set_fixed(model, inst):
        for name, value in (("delay", 0.1), ("form", "unknown_delay"), ("Ke[1,1]", 0.0)):
            with pytest.raises(FmuCallError) as failed:
                inst.set_values({name: value})
            assert failed.value.status == 3  # fmi2Error: the instance stays usable
    refused, log = _run(predictor_fmu, {"delay": 0.05}, PRED_IN, PRED_OUT, seq, switch=(5, set_fixed))
    assert np.array_equal(refused, plain)  # nothing was set, the run goes on unchanged
    errors = [line for line in log if line.startswith("[error]")]
    delay_vr = load_model(predictor_fmu).variables["delay"].vr
    assert errors[0] == (f"[error] Predictor: fmi2SetReal: delay (value reference {delay_vr}) is a fixed parameter: "
                         "it can only be set before fmi2ExitInitializationMode (tunable parameters of this FMU: "
                         "enabled)")
    assert "form (value reference" in errors[1] and "fmi2SetString" in errors[1]
    assert "Ke[1,1] (value reference" in errors[2]
    assert len(errors) == 3
    assert all("\n" not in line and "Traceback" not in line for line in errors)


def test_fixed_parameters_are_set_freely_before_and_in_initialization(predictor_fmu):
    model, inst = fmu_in_initialization(predictor_fmu, "x", {"delay": 0.05})
    inst.set_values({"delay": 0.03, "form": "known_delay_control"})  # in Initialization Mode
    inst.exit_initialization_mode()
    inst.do_step(0.0, H)
    assert not [line for line in inst.log if line.startswith("[error]")]
    inst.close()


def test_predictor_state_keeps_the_mode(predictor_fmu):
    """getFMUstate before a switch, setFMUstate after it: the mode comes back with the state (the parameter
    variable and the model agree), and the run from there is the one before the switch."""
    model, inst = fmu_in_initialization(predictor_fmu, "x", {"delay": 0.05, "enabled": False})
    port_in, port_out = real_port(model, PRED_IN), real_port(model, PRED_OUT)
    seq = _predictor_inputs(30)
    port_in.values[:] = seq[0]
    inst.write(port_in)
    inst.exit_initialization_mode()

    def drive(rows_of):
        out = []
        for k in rows_of:
            port_in.values[:] = seq[k]
            inst.write(port_in)
            inst.do_step(k * H, H)
            out.append(inst.read(port_out).copy())
        return np.array(out)

    drive(range(10))
    state = inst.get_state()
    first = drive(range(10, 30))
    inst.set_state(state)
    inst.set_values({"enabled": True})
    switched = drive(range(10, 30))
    inst.set_state(state)
    assert inst._slave.getBoolean([model.variables["enabled"].vr]) == [False]
    again = drive(range(10, 30))
    inst.close()
    assert np.array_equal(again, first) and not np.array_equal(switched[:, :6], first[:, :6])


# ------------------------------------------------------------------------------------------------ OuterLoop
OL_IN = ([f"{n}[{i}]" for n in ("p", "v", "eta", "omega") for i in (1, 2, 3)] + ["psi_dot"]
         + [f"{n}[{i}]" for n in ("p_d", "v_d", "a_d") for i in (1, 2, 3)] + ["psi_d"]
         + [f"u_offset[{i}]" for i in (1, 2, 3)])
OL_OUT = ["T", "phi_d", "theta_d", "u[1]", "u[2]", "u[3]", "phi_m", "theta_m", "T_max"]


def _outer_loop_inputs(n):
    rng = np.random.default_rng(RNG_SEED)
    seq = np.zeros((n, len(OL_IN)))
    seq[:, 0:3] = rng.normal(scale=0.3, size=(n, 3)) + [0.5, -0.4, -0.8]  # far enough to saturate
    seq[:, 3:6] = rng.normal(scale=0.2, size=(n, 3))
    seq[:, 6:9] = rng.normal(scale=0.05, size=(n, 3)) + [0.0, 0.0, 0.3]
    seq[:, 9:12] = rng.normal(scale=0.1, size=(n, 3))
    seq[:, 12] = rng.normal(scale=0.1, size=n)
    seq[:, 13:16] = [0.0, 0.0, -1.2]
    return seq


def _outer_loop_reference(seq, controller, saturation, integral, k0=0):
    """Rows k0+1.. of the outputs of the model alone, started at step k0 with xi = 0."""
    from fmus.components.outer_loop_fmu import _M1, _M2, _M3
    from fmus.models.outer_loop import OuterLoopInputs, make_controller

    gains = [np.full(3, 0.9), np.full(3, 0.8), np.full(3, 3.6)]
    M = [np.full(3, m) for m in (_M1, _M2, _M3)]
    L = [0.99 * M[0], 0.99 * M[1], 0.95 * M[2]]
    model = make_controller(controller, gains=gains, M=M, L=L, saturation=saturation, integral=integral)

    def inputs(row):
        return OuterLoopInputs(p=row[0:3], v=row[3:6], eta=row[6:9], omega=row[9:12], psi_dot=row[12],
                               p_d=row[13:16], v_d=row[16:19], a_d=row[19:22], psi_d=row[22], u_offset=row[23:26])
    rows = []
    for k in range(k0, len(seq)):
        model.step(H, inputs(seq[k]))
        out = model.output(inputs(seq[k]))
        rows.append([out.T, out.phi_d, out.theta_d, *out.u])
    return np.array(rows)


@pytest.mark.parametrize("controller", ["npsi_nested", "body_tracking"])
def test_outer_loop_saturation_and_integral_switched_in_flight(built, controller):
    outer_loop_fmu = built("outer_loop_fmu")
    assert _variability(outer_loop_fmu, "saturation") == _variability(outer_loop_fmu, "integral") == "tunable"
    assert _variability(outer_loop_fmu, "controller") == _variability(outer_loop_fmu, "k1[1]") == "fixed"
    seq = _outer_loop_inputs(40)
    base = {"controller": controller}
    smooth, _ = _run(outer_loop_fmu, base, OL_IN, OL_OUT, seq)
    hard, _ = _run(outer_loop_fmu, {**base, "saturation": "hard"}, OL_IN, OL_OUT, seq)
    assert not np.array_equal(smooth, hard)
    switched, log = _run(outer_loop_fmu, base, OL_IN, OL_OUT, seq, switch=(20, {"saturation": "hard"}))
    assert np.array_equal(switched[:21], smooth[:21]) and np.array_equal(switched[21:], hard[21:])
    # the integrator keeps its state across a change of saturation
    integral = {**base, "integral": True}
    int_smooth, _ = _run(outer_loop_fmu, integral, OL_IN, OL_OUT, seq)
    int_hard, _ = _run(outer_loop_fmu, {**integral, "saturation": "hard"}, OL_IN, OL_OUT, seq)
    int_switched, _ = _run(outer_loop_fmu, integral, OL_IN, OL_OUT, seq, switch=(20, {"saturation": "hard"}))
    assert np.array_equal(int_switched[:21], int_smooth[:21]) and np.array_equal(int_switched[21:], int_hard[21:])
    # integral action switched on at step 20: the integral controller from xi = 0 there; the bounds change
    on, log = _run(outer_loop_fmu, base, OL_IN, OL_OUT, seq, switch=(20, {"integral": True}))
    assert np.array_equal(on[:21], smooth[:21])
    expected = _outer_loop_reference(seq, controller, "smooth", True, k0=20)
    assert np.allclose(on[21:, :6], expected, rtol=1e-13, atol=1e-15)
    assert not np.allclose(on[21:, :6], smooth[21:, :6], rtol=1e-6)
    assert on[21, 8] == int_smooth[0, 8] != smooth[0, 8]  # T_max of the three levels (outer M3) from then on
    assert not [line for line in log if line.startswith("[error]")]
    # and off again: the two-level law at once
    off, _ = _run(outer_loop_fmu, integral, OL_IN, OL_OUT, seq, switch=(20, {"integral": False}))
    assert np.array_equal(off[:21], int_smooth[:21]) and np.array_equal(off[21:], smooth[21:])


def test_outer_loop_refuses_what_it_cannot_switch(built):
    outer_loop_fmu = built("outer_loop_fmu")
    seq = _outer_loop_inputs(10)
    plain, _ = _run(outer_loop_fmu, {"controller": "body_nested"}, OL_IN, OL_OUT, seq)

    def refused_changes(model, inst):
        for change in ({"integral": True}, {"saturation": "smoth"}, {"controller": "npsi_nested"}, {"k1[1]": 2.0}):
            with pytest.raises(FmuCallError) as failed:
                inst.set_values(change)
            assert failed.value.status == 3
        assert inst._slave.getBoolean([model.variables["integral"].vr]) == [False]  # the old values are kept
        assert inst._slave.getString([model.variables["saturation"].vr]) == [b"smooth"]
    refused, log = _run(outer_loop_fmu, {"controller": "body_nested"}, OL_IN, OL_OUT, seq,
                        switch=(3, refused_changes))
    errors = [line for line in log if line.startswith("[error]")]
    assert np.array_equal(refused, plain)
    assert errors[0] == ("[error] OuterLoop: integral = true with body_nested: use controller = "
                         "body_nested_integral (fmi2SetBoolean in Step Mode; the previous value is kept)")
    assert errors[1] == ("[error] OuterLoop: parameter saturation = 'smoth': allowed values are smooth, hard "
                         "(fmi2SetString in Step Mode; the previous value is kept)")
    assert "controller (value reference" in errors[2] and "is a fixed parameter" in errors[2]
    assert "k1[1] (value reference" in errors[3] and "tunable parameters of this FMU: integral, saturation" \
        in errors[3]


# ------------------------------------------------------------------------------------------------ Reference
REF_OUT = [f"{n}[{i}]" for n in ("p_d", "v_d", "a_d") for i in (1, 2, 3)] + ["psi_d", "psi_d_dot"]


def test_reference_switched_from_position_hold_to_the_triangle(built):
    """Position hold, then the triangle of Section 3.5.2 from t_s = 0.5 s on: the triangle started at t_s."""
    reference_fmu = built("reference_fmu")
    from fmus.models.references import PolylinePath

    for name in ("trajectory", "point[1]", "yaw"):
        assert _variability(reference_fmu, name) == "tunable"
    assert _variability(reference_fmu, "speed") == _variability(reference_fmu, "vertices[1,1]") == "fixed"
    n, k_s = 150, 50
    hover = {"trajectory": "hover", "point[1]": 0.1, "point[3]": -1.0, "speed": 0.08}
    held, _ = _run(reference_fmu, hover, [], REF_OUT, range(n))
    switched, log = _run(reference_fmu, hover, [], REF_OUT, range(n), switch=(k_s, {"trajectory": "triangle"}))
    assert not [line for line in log if line.startswith("[error]")]
    assert np.array_equal(switched[:k_s + 1], held[:k_s + 1])
    triangle = PolylinePath([[0.5, 0.5, -1.2], [-0.5, 0.5, -1.2], [-0.5, -0.5, -1.2]], 0.08, "loop",
                            start_time=(k_s - 1) * H + H)  # from the time of the outputs at the switch
    for k in range(k_s + 1, n + 1):
        p, v, a, psi, psi_dot, _ = triangle.sample_floats((k - 1) * H + H)  # the FMU's time
        assert np.array_equal(switched[k], [*p, *v, *a, psi, psi_dot])
    assert switched[k_s + 1, 0] == pytest.approx(0.5 - 0.08 * H)  # from the first vertex towards the second


def test_reference_set_point_change_keeps_the_time_origin(built):
    reference_fmu = built("reference_fmu")
    circle = {"trajectory": "circle", "radius": 0.3, "speed": 0.2, "yaw_amplitude": 0.1, "yaw_omega": 1.0}
    plain, _ = _run(reference_fmu, circle, [], REF_OUT, range(60))
    moved, _ = _run(reference_fmu, circle, [], REF_OUT, range(60), switch=(30, {"yaw": 0.5}))
    assert np.array_equal(moved[:31], plain[:31])
    assert np.allclose(moved[31:, 9], plain[31:, 9] + 0.5, rtol=0, atol=1e-15)  # the sinusoid goes on
    assert np.array_equal(moved[31:, :9], plain[31:, :9])


def test_reference_refuses_a_mixed_call_with_a_fixed_parameter_and_keeps_its_state(built):
    reference_fmu = built("reference_fmu")
    model, inst = fmu_in_initialization(reference_fmu, "x", {"trajectory": "hover"})
    inst.exit_initialization_mode()
    port = real_port(model, REF_OUT)
    for k in range(5):
        inst.do_step(k * H, H)
    with pytest.raises(FmuCallError):  # one fmi2SetReal with a tunable and a fixed parameter: nothing is set
        inst.set_values({"point[1]": 3.0, "speed": 1.0})
    inst.set_values({"point[2]": 0.25})
    state = inst.get_state()
    inst.set_values({"trajectory": "line", "point[1]": 1.0, "point[2]": 1.0})
    inst.do_step(5 * H, H)
    line = inst.read(port).copy()
    inst.set_state(state)
    inst.do_step(5 * H, H)
    back = inst.read(port).copy()
    inst.close()
    assert back.tolist()[:3] == [0.0, 0.25, -1.2] and line[0] != back[0]


# ------------------------------------------------------------------------------------------------ Wind
WIND_OUT = [f"{n}[{i}]" for n in ("gust_velocity", "rate_disturbance", "uvw") for i in (1, 2, 3)]


def test_wind_switched_on_in_flight_is_the_wind_of_a_run_on_all_along(built):
    wind_fmu = built("wind_fmu")
    assert _variability(wind_fmu, "enabled") == "tunable" and _variability(wind_fmu, "W20") == "fixed"
    gusty = {"mean_wind[1]": 1.0, "seed": 3}
    on, _ = _run(wind_fmu, gusty, [], WIND_OUT, range(80))
    off, _ = _run(wind_fmu, {**gusty, "enabled": False}, [], WIND_OUT, range(80))
    switched, _ = _run(wind_fmu, {**gusty, "enabled": False}, [], WIND_OUT, range(80), switch=(40, {"enabled": True}))
    calm, _ = _run(wind_fmu, gusty, [], WIND_OUT, range(80), switch=(40, {"enabled": False}))
    assert not off.any() and np.all(on[:, 0] != 0.0) and np.ptp(on[:, 0]) > 0.0  # on at every step, turbulent
    assert not switched[:41].any() and np.array_equal(switched[41:], on[41:])
    assert np.array_equal(calm[:41], on[:41]) and not calm[41:].any()


# ------------------------------------------------------------------------------------------------ IbvsController
IBVS_IN = ["q[1]", "q[2]", "q[3]", "features_valid", "alpha", "v[1]", "v[2]", "v[3]", "eta[1]", "eta[2]", "eta[3]",
           "psi_dot"]
IBVS_OUT = ["T", "phi_d", "theta_d", "psi_d_out", "u[1]", "u[2]", "u[3]"] + [f"z[{i}]" for i in range(1, 7)]


def test_ibvs_predictor_switched_on_in_flight(built):
    ibvs_fmu = built("ibvs_controller_fmu")
    assert _variability(ibvs_fmu, "predictor_enabled") == "tunable"
    rng = np.random.default_rng(RNG_SEED)
    n = 60
    seq = np.zeros((n, len(IBVS_IN)))
    seq[:, 0:3] = rng.normal(scale=0.05, size=(n, 3)) + [-0.05, 0.02, 1.1]
    seq[:, 3] = 1.0
    seq[:, 4] = 0.8 + rng.normal(scale=0.01, size=n)
    seq[:, 5:8] = rng.normal(scale=0.1, size=(n, 3))
    seq[:, 10] = 0.1
    seq[:, 11] = rng.normal(scale=0.05, size=n)
    common = {"delay": 0.05}
    on, _ = _run(ibvs_fmu, common, IBVS_IN, IBVS_OUT, seq)
    off, _ = _run(ibvs_fmu, {**common, "predictor_enabled": False}, IBVS_IN, IBVS_OUT, seq)
    switched, _ = _run(ibvs_fmu, {**common, "predictor_enabled": False}, IBVS_IN, IBVS_OUT, seq,
                       switch=(30, {"predictor_enabled": True}))
    assert not np.array_equal(on[1:, :7], off[1:, :7])
    assert not np.array_equal(off[5, 7:], off[30, 7:])  # z runs while the predictor is off
    assert np.array_equal(switched[:31], off[:31])
    # z integrates the applied control, which differs before the switch: synchronized with the same x, not
    # equal to the always-on z; the law is (4.25) on that z from the next step on
    assert not np.array_equal(switched[31:], off[31:])
