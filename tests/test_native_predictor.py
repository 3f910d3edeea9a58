"""PredictorC (fmus/native/predictor), the native C twin of the pythonfmu Predictor: the same model description,
the same outputs bit for bit for every form of Section 4.3, both control sources and both coordinates ((4.43),
(4.44)) with random gains and inputs (its arithmetic is the Python model's, operation for operation, the Pade
exponential of the step included), the same step rule (the grid of the first step) and refusals with the same
messages, the same tunable DLY_PRED_ON, an FMU state that restores the histories, and the shipped Chapter 4
scenarios unchanged, bit for bit, with it in place of Predictor."""
import math

import numpy as np
import pytest

import orchestrator
from orchestrator.fmi.build import build_fmu, builtin_components, builtin_fmu_path
from orchestrator.scenario.system import resolve
from tests.conftest import ROOT
from tests.native_twins import (assert_refused_as_python, assert_state_restores, compare_descriptions,
                                compile_sources_alone, pair, run_completed, run_swapped)

SOURCE = ROOT / "fmus" / "native" / "predictor"
PYTHON, NATIVE = "Predictor", "PredictorC"
VECTORS = {"p_D": 3, "v_D": 3, "p_d": 3, "v_d": 3, "a_d": 3, "u": 3}
INPUTS = [f"{n}[{i}]" for n, size in VECTORS.items() for i in range(1, size + 1)] + ["psi", "psi_dot"]
OUTPUTS = [f"{n}[{i}]" for n, size in (("p_pred", 3), ("v_pred", 3), ("u_correction", 3), ("z", 6),
                                         ("prediction_error", 6)) for i in range(1, size + 1)]
G = 9.81


@pytest.fixture(scope="module")
def paths(fmu_cache):
    return {name: builtin_fmu_path(name) for name in (PYTHON, NATIVE)}


# ---------------------------------------------------------------------------------------------- the FMU itself
def test_it_is_a_builtin_with_the_variables_of_the_python_predictor(paths, tmp_path):
    assert builtin_components()[NATIVE] == SOURCE
    assert build_fmu(SOURCE).path == paths[NATIVE]
    assert compare_descriptions(paths[PYTHON], paths[NATIVE], constant_step=True) == 122
    compile_sources_alone(paths[NATIVE], tmp_path)


def test_implementation_native_picks_the_twin():
    loaded = orchestrator.load(ROOT / "scenarios" / "chapter4" / "section_4_5_1_unknown_delay.yaml",
                               set={"stop_time": 0.01, "implementation": "native"})
    pred = resolve(loaded).components["pred"]
    assert (pred.model.model_identifier, pred.implementation) == (NATIVE, "native")


# ---------------------------------------------------------------------------------------------- every form
def _inputs(rng, k):
    """Inputs of step k: metres of error, any yaw, a yaw rate held for 7 steps (the step's exponential is kept
    while it stays) and sometimes 0; the applied u sometimes at or beyond g (the (4.45) mapping's fallback) and
    once exactly g n3 (free fall: no attitude)."""
    values = {n: rng.normal(0.0, 1.0, size) for n, size in VECTORS.items()}
    values["u"] = values["u"] * 3.0 + np.array([0.0, 0.0, G - 3.0 if k % 5 else G + 2.0])
    if k % 97 == 13:
        values["u"] = np.array([0.0, 0.0, G])
    block = np.random.default_rng(k // 7)
    values["psi"] = [float(rng.normal(0.0, 1.0)) + (2 * math.pi if k % 11 == 0 else 0.0)]
    values["psi_dot"] = [0.0 if k // 7 % 4 == 0 else float(block.normal(0.0, 0.5))]
    return np.concatenate([values[n] for n in (*VECTORS, "psi", "psi_dot")]).tolist()


def side_by_side(twins, rng, steps, h, changes=None):
    """Both FMUs fed the same inputs; outputs in Initialization Mode and after each step of size h (changes[k]
    set in Step Mode before step k). One array per FMU, and the inputs, row by row."""
    inputs = [_inputs(rng, k) for k in range(steps + 1)]
    for t in twins:
        t.slave.setReal([t.vars[n].valueReference for n in INPUTS], inputs[0])
    outputs = [[t.reals(OUTPUTS)] for t in twins]
    for t in twins:
        t.slave.exitInitializationMode()
    for k in range(steps):
        values = inputs[k + 1]
        for t, out in zip(twins, outputs):
            if changes and k in changes:
                t.set(changes[k])
            t.slave.setReal([t.vars[n].valueReference for n in INPUTS], values)
            t.slave.doStep(k * h, h)
            out.append(t.reals(OUTPUTS))
    return [np.array(out) for out in outputs], np.array(inputs)


FORMS = ("known_delay", "known_delay_control", "unknown_lambda", "unknown_delay")
VARIANTS = [(f, s, c) for f in FORMS for s in ("applied", "nominal") for c in ("pv", "sum")]


@pytest.mark.parametrize("form, control_source, coordinates", VARIANTS)
def test_every_form_equals_the_python_one_bit_for_bit(paths, tmp_path, form, control_source, coordinates):
    """Random gains, lambda^, mass and inputs; D = 20 steps (so the history wraps), D0 = 15 steps for
    unknown_delay; DLY_PRED_ON switched off and on again in flight."""
    seed = VARIANTS.index((form, control_source, coordinates))
    rng = np.random.default_rng(seed)
    h = 0.001 if seed % 3 else 0.004
    parameters = {"form": form, "control_source": control_source, "coordinates": coordinates,
                  "delay": 20 * h, "delay_estimate": 15 * h, "lambda_estimate": float(rng.uniform(0.9, 1.1)),
                  "mass": float(rng.uniform(1.0, 2.0)), "g": G, "Ke": rng.normal(0.0, 1.0, (6, 6)).tolist(),
                  "Ke_tilde": rng.normal(0.0, 1.0, (3, 6)).tolist(), "K": rng.normal(0.0, 1.0, (3, 6)).tolist()}
    twins = pair(paths, tmp_path, f"{form}_{control_source}_{coordinates}", parameters)
    (python, native), inputs = side_by_side(twins, rng, 120, h, changes={40: {"enabled": False},
                                                                        80: {"enabled": True}})
    assert python.tobytes() == native.tobytes()
    p_D = inputs[:, :3]
    assert np.all(python[41:81, :3] == p_D[41:81]) and np.all(python[41:81, 6:9] == 0.0)  # off: p_pred = p_D
    assert np.all(python[81:, :3] != p_D[81:])  # on again: the prediction
    corrections = np.abs(python[81:, 6:9]).max()
    assert (corrections == 0.0) == (form == "known_delay")  # (4.14a) corrects in z, the others in the control
    for t in twins:
        assert t.messages(3) == []
        t.close()


# ---------------------------------------------------------------------------------------------- the step rule
def _stepped(twins, steps):
    """Each FMU out of Initialization Mode, then the steps (t, h) while they are taken; their error messages."""
    from fmpy.fmi1 import FMICallException

    for t in twins:
        t.slave.exitInitializationMode()
        for time, h in steps:
            try:
                t.slave.doStep(time, h)
            except FMICallException:
                break
    return [t.messages(3) for t in twins]


@pytest.mark.parametrize("parameters, steps", [
    ({"delay": 0.0205}, [(0.0, 0.001)]),  # D off the host's grid, found at the first step
    ({"form": "unknown_delay", "delay_estimate": 0.1}, [(0.0, 0.03)]),
    ({}, [(0.0, 0.001), (0.001, 0.002)]),  # a step of another size than the first
    ({}, [(0.0, 0.0)]),
])
def test_steps_off_the_grid_are_refused_with_the_python_message(paths, tmp_path, parameters, steps):
    tag = "grid_" + "_".join(f"{k}{v}" for k, v in parameters.items()) + f"_{len(steps)}_{steps[-1][1]}"
    python, native = _stepped(pair(paths, tmp_path, tag, parameters), steps)
    assert len(python) == 1 and native == python and "do_step" in python[0], python


def test_a_yaw_rate_that_is_not_a_number_is_refused(paths, tmp_path):
    """The exponential of the step needs a finite matrix: both refuse the step; the Python FMU logs the
    traceback of its ValueError, the twin that error's last line."""
    twins = pair(paths, tmp_path, "nan_rate", {})
    for t in twins:
        t.set({"psi_dot": float("nan")})
    python, native = _stepped(twins, [(0.0, 0.001)])
    last = "ValueError: the matrix exponential needs a finite matrix"
    assert native == [f"do_step at t=0 failed: {last}"]
    assert len(python) == 1 and python[0].startswith("do_step at t=0 failed:") and python[0].rstrip().endswith(last)


def test_a_history_beyond_the_twin_s_bound_is_refused_at_the_first_step(paths, tmp_path):
    """The twin's state is plain values, so its history has a length bound (4000 steps) that the Python FMU
    has not: D = 5 s at 1 ms is refused, with a message that says so."""
    python, native = _stepped(pair(paths, tmp_path, "long", {"delay": 5.0}), [(0.0, 0.001), (0.001, 0.001)])
    assert python == []
    assert native == ["delay = 5.0 s is 5000 steps of 0.001 s: this twin keeps at most 4000 steps of history (the "
                      "Python Predictor has no such bound); the step is the host's (first do_step) (do_step at t=0)"]


def test_enabled_is_tunable_and_the_others_fixed_as_in_python(paths, tmp_path):
    from fmpy.fmi1 import FMICallException

    twins = pair(paths, tmp_path, "tunables", {})
    for t in twins:
        t.slave.exitInitializationMode()
        t.set({"enabled": False})
        for fixed in ({"delay": 0.1}, {"form": "unknown_delay"}, {"Ke": np.eye(6).tolist()}):
            with pytest.raises(FMICallException):
                t.set(fixed)
    assert twins[0].messages(3) == twins[1].messages(3) and len(twins[0].messages(3)) == 3
    for t in twins:
        t.close()


# ---------------------------------------------------------------------------------------------- refusals
NAN, INF = float("nan"), float("inf")


@pytest.mark.parametrize("values, begins", [
    ({"form": "smith"}, "parameter form = 'smith': allowed values are known_delay"),
    ({"coordinates": "image"}, "parameter coordinates"),  # Section 4.4.2's coordinates: model level only
    ({"control_source": "measured"}, "parameter control_source"),
    ({"delay": -0.1}, "parameter delay = -0.1: must be >= 0"),
    ({"delay_estimate": NAN}, "parameter delay_estimate = nan: must be a number"),
    ({"lambda_estimate": 0.0}, "parameter lambda_estimate = 0: must be > 0"),
    ({"mass": -1.6}, "parameter mass"),
    ({"g": NAN}, "parameter g"),
    ({"delay": INF}, "the predictor step must be positive, got inf"),
    ({"form": "unknown_delay", "delay_estimate": INF}, "the predictor step must be positive"),
    ({"Ke[2,3]": NAN}, "Ke must be finite: Ke[2,3] = nan"),
    ({"form": "unknown_lambda", "Ke_tilde[3,6]": -INF}, "Ke_tilde must be finite: Ke_tilde[3,6] = -inf"),
    ({"control_source": "nominal", "K[1,2]": INF}, "K must be finite: K[1,2] = inf"),
])
def test_bad_parameters_are_refused_with_the_python_message(paths, values, begins):
    assert_refused_as_python(paths, PYTHON, NATIVE, values, begins)


# ---------------------------------------------------------------------------------------------- FMU state
def test_fmu_state_and_its_serialization_restore_the_histories(paths, tmp_path):
    rng = np.random.default_rng(21)
    inputs = [_inputs(rng, k) for k in range(160)]

    def step(twin, k):
        twin.slave.setReal([twin.vars[n].valueReference for n in INPUTS], inputs[k])
        twin.slave.doStep(k * 0.002, 0.002)
        return twin.reals(OUTPUTS)

    parameters = {"form": "unknown_delay", "coordinates": "sum", "delay_estimate": 0.05}
    reference, unrestored = assert_state_restores(paths[NATIVE], tmp_path, parameters, step, 60, 160)
    assert reference.tobytes() != unrestored.tobytes()  # the histories of the first 60 steps are in the state


# ---------------------------------------------------------------------------------------------- shipped scenarios
SHIPPED = [f"chapter4/section_4_{name}.yaml" for name in (
    "5_1_known_delay_no_predictor", "5_1_known_delay_no_predictor_full_plant", "5_1_known_delay_predictor",
    "5_1_known_delay_predictor_full_plant", "5_1_known_delay_predictor_jitter_loss", "5_1_predictor_switched_on",
    "5_1_predictor_switched_on_early", "5_1_unknown_delay", "5_1_unknown_delay_full_plant", "6_circle",
    "6_circle_full_plant", "6_hover", "6_hover_full_plant")]
QUICK = "chapter4/section_4_5_1_predictor_switched_on_early.yaml"  # (4.14a), DLY_PRED_ON switched by an event


def test_the_scenarios_swapped_here_are_every_shipped_one_with_a_predictor():
    """A scenario has the Predictor when its file names it, or its base: does (read as text: loading every
    shipped scenario costs a second)."""
    import re

    def has_predictor(path):
        text = path.read_text()
        base = re.search(r"^base:\s*(\S+)", text, re.M)
        return bool(re.search(r"^\s*fmu:\s*Predictor\s*$", text, re.M)) or bool(
            base and has_predictor(path.parent / base.group(1)))

    found = sorted(str(p.relative_to(ROOT / "scenarios")) for p in (ROOT / "scenarios").glob("*/*.yaml")
                   if has_predictor(p))
    assert found == SHIPPED


def test_the_known_delay_predictor_switched_on_in_flight_equals_the_python_run_bit_for_bit():
    python, native = run_swapped(ROOT / "scenarios" / QUICK, {PYTHON: NATIVE}, 0.6)
    assert python.shape[0] == 61 and python.tobytes() == native.tobytes()


#: left to the exhaustive sweep (which flies every scenario of SHIPPED whole): a predictor configuration a slow
#: case compares on the simple plant (known_delay_no_predictor, unknown_delay, 6_circle, 6_hover), here on the
#: full plant, which the slow case known_delay_predictor_full_plant compares it in; and predictor_switched_on,
#: whose switch at 10 s is beyond the 1 s compared here: until then it is known_delay_no_predictor's run
EXHAUSTIVE_ONLY = tuple(f"chapter4/section_4_{name}.yaml" for name in (
    "5_1_known_delay_no_predictor_full_plant", "5_1_predictor_switched_on", "5_1_unknown_delay_full_plant",
    "6_circle_full_plant", "6_hover_full_plant"))


@pytest.mark.slow
@pytest.mark.parametrize("scenario", [pytest.param(s, marks=pytest.mark.exhaustive) if s in EXHAUSTIVE_ONLY else s
                                      for s in SHIPPED if s != QUICK])
def test_shipped_scenarios_with_the_native_predictor_equal_the_python_ones_bit_for_bit(scenario):
    python, native = run_swapped(ROOT / "scenarios" / scenario, {PYTHON: NATIVE}, 1.0)
    assert python.shape[0] > 100 and python.tobytes() == native.tobytes()


@pytest.mark.slow
@pytest.mark.exhaustive
@pytest.mark.parametrize("scenario", SHIPPED)
def test_shipped_scenarios_over_their_whole_length_equal_the_python_ones_bit_for_bit(scenario):
    stop_time = orchestrator.load(ROOT / "scenarios" / scenario).raw["stop_time"]
    python, native = run_swapped(ROOT / "scenarios" / scenario, {PYTHON: NATIVE}, stop_time)
    assert python.tobytes() == native.tobytes()


@pytest.mark.slow
def test_an_unknown_delay_campaign_variation_equals_the_python_run_bit_for_bit():
    """scenarios/campaigns/chapter4_unknown_delay_d0.yaml varies D0 of (4.30)-(4.31) and searches the true Vicon
    delay: its D0 = 0.24 s at a true delay of 0.25 s, with the twin in place of the predictor."""
    raw = orchestrator.load(ROOT / "scenarios" / "chapter4" / "section_4_5_1_unknown_delay.yaml").raw
    for connection in raw["connections"][:2]:
        connection["delay"] = 0.25
    settings = {"stop_time": 2.0, "pred.delay_estimate": 0.24}
    python, native = (run_completed(raw, swap, settings) for swap in ({}, {"pred": NATIVE}))
    assert np.asarray(python.rows).tobytes() == np.asarray(native.rows).tobytes()


# ---------------------------------------------------------------------------------------------- the model alone
# A driver of predictor_model.c without FMI: the system matrices of each coordinate system, and the general
# predictor of Section 4.3 run on (chi, u, x_D) read from stdin, its z, e_D and correction printed exactly (%a).
DRIVER = r"""
#include <stdio.h>
#include "predictor_model.h"

static void print(const double *x, int n) {
    for (int i = 0; i < n; i++) printf("%a ", x[i]);
    printf("\n");
}

int main(void) {
    static SyncPredictor p;
    double A0[6][6], A1[6][6], B[6][3], Ke_tilde[3][6], K[3][6], lam, delay, step, chi, u[3], x[6], out[6];
    char error[512];
    int form, source, coordinates, steps;
    for (int c = 0; c < PREDICTOR_N_COORDINATES; c++) {
        predictor_system_matrices((PredictorCoordinates)c, A0, A1, B);
        print(&A0[0][0], 36), print(&A1[0][0], 36), print(&B[0][0], 18);
    }
    if (scanf("%d %d %d %lf %lf %lf %d", &coordinates, &form, &source, &lam, &delay, &step, &steps) != 7) return 2;
    for (int i = 0; i < 18; i++) if (scanf("%lf", &Ke_tilde[i / 6][i % 6]) != 1) return 2;
    for (int i = 0; i < 18; i++) if (scanf("%lf", &K[i / 6][i % 6]) != 1) return 2;
    predictor_system_matrices((PredictorCoordinates)coordinates, A0, A1, B);
    if (!sync_predictor_build(&p, 6, 3, A0, A1, B, (PredictorForm)form, lam, NULL, Ke_tilde, K, delay, delay,
                              step, (PredictorControlSource)source, error, sizeof error)) {
        printf("%s\n", error);
        return 1;
    }
    for (int k = 0; k <= steps; k++) {
        if (scanf("%lf %lf %lf %lf", &chi, &u[0], &u[1], &u[2]) != 4) return 2;
        for (int i = 0; i < 6; i++) if (scanf("%lf", &x[i]) != 1) return 2;
        if (k == 0) {
            sync_predictor_start(&p, x);
        } else {
            if (!sync_predictor_discretize(&p, chi, error, sizeof error)) return 3;
            sync_predictor_advance(&p, chi, u);
            sync_predictor_sample(&p, x);
        }
        sync_predictor_correction(&p, out);
        print(p.z, 6), print(p.e_D, 6), print(out, 3);
    }
    return 0;
}
"""


def _hex_rows(lines):
    return [np.array([float.fromhex(x) for x in line.split()]) for line in lines]


@pytest.fixture(scope="module")
def model_driver(tmp_path_factory):
    """The driver compiled with the model source and the FMU build's code-generation flags."""
    import subprocess

    from orchestrator.fmi.build import C_FLAGS

    folder = tmp_path_factory.mktemp("predictor_driver")
    (folder / "driver.c").write_text(DRIVER)
    flags = [f for f in C_FLAGS if f not in ("-shared", "-fPIC", "-fvisibility=hidden")]
    subprocess.run(["gcc", *flags, "-Wall", "-Werror", "-I", str(SOURCE), "-I", str(SOURCE.parent / "common"),
                    str(folder / "driver.c"), str(SOURCE / "predictor_model.c"), "-o", str(folder / "driver"), "-lm"],
                   check=True)
    return folder / "driver"


@pytest.mark.parametrize("control_source", ["applied", "nominal"])
def test_the_visual_servoing_predictor_of_the_model_equals_the_python_one_bit_for_bit(model_driver, control_source):
    """Section 4.4.2's coordinates (4.46)-(4.47), which the FMU does not expose (nor does the Python one): the
    matrices of each coordinate system as fmus.models.predictor builds them (their zeros' signs included), and
    the predictor (4.23)-(4.25) with lambda^ = 1/z*, the K~_e and K of Section 4.5.2, on random inputs."""
    import subprocess

    from fmus.models.predictor import (COORDINATES, K_4_5_2_IMAGE, KE_TILDE_4_5_2, SynchronizationPredictor,
                                       system_matrices, visual_servoing_matrices)

    rng = np.random.default_rng(3)
    a0, a1, b, lam = visual_servoing_matrices(z_star=1.05)
    steps, h = 60, 0.005
    rows = [[float(rng.normal(0.0, 0.4)), *rng.normal(0.0, 1.0, 9).tolist()] for _ in range(steps + 1)]
    for k in range(1, steps + 1, 4):  # the yaw rate held over a few steps
        rows[k + 1:k + 4] = [[rows[k][0], *r[1:]] for r in rows[k + 1:k + 4]]
    gain = K_4_5_2_IMAGE  # u(z) = K z in the nominal predictor; unused with the applied control
    text = " ".join(map(repr, [2, 2, ["applied", "nominal"].index(control_source), lam, 0.05, h, steps,
                               *KE_TILDE_4_5_2.ravel().tolist(), *gain.ravel().tolist()]))
    text += "\n" + "\n".join(" ".join(map(repr, r)) for r in rows) + "\n"
    printed = subprocess.run([str(model_driver)], input=text, capture_output=True, text=True,
                             check=True).stdout.split("\n")
    matrices = _hex_rows(printed[:9])
    for c, name in enumerate(COORDINATES):
        for got, expected in zip(matrices[3 * c:3 * c + 3], system_matrices(name)):
            assert got.tobytes() == expected.ravel().tobytes(), name
    python = SynchronizationPredictor(a0, a1, b, form="unknown_lambda", lam=lam, Ke_tilde=KE_TILDE_4_5_2, K=gain,
                                      delay=0.05, step=h, control_source=control_source)
    expected = []
    for k, r in enumerate(rows):
        if k == 0:
            python.start(r[4:])
        else:
            python.advance(r[0], r[1:4])
            python.sample(r[4:])
        expected += [python.z, python.e_D, python.correction()]
    got = _hex_rows(printed[9:9 + 3 * (steps + 1)])
    assert np.concatenate(got).tobytes() == np.concatenate(expected).tobytes()
    assert len({float(r[0]) for r in rows}) > 10  # the exponential was taken again for each new yaw rate
