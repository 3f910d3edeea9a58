"""WindC (fmus/native/wind), the native C twin of the pythonfmu Wind: the same model description, the same wind
bit for bit for every model (von Karman and Dryden turbulence with numpy's random stream, the 1-cosine gusts, the
mean wind alone) and step sizes (the discretisation, its stationary start and its factor are the Python model's
operation for operation), the same log, the same refusals with the same messages, enabled switched in flight,
an FMU state that restores the filters and the random stream, and the shipped disturbed scenarios unchanged, bit
for bit, with it in place of Wind."""
import math

import numpy as np
import pytest

from orchestrator.fmi.build import build_fmu, builtin_components, builtin_fmu_path
from tests.conftest import ROOT
from tests.native_twins import (Twin, assert_refused_as_python, assert_state_restores, compare_descriptions,
                                compile_sources_alone, run_swapped)

SOURCE = ROOT / "fmus" / "native" / "wind"
PYTHON, NATIVE = "Wind", "WindC"
OUTPUTS = [f"{n}[{i}]" for n in ("gust_velocity", "rate_disturbance", "uvw") for i in (1, 2, 3)]


@pytest.fixture(scope="module")
def paths(fmu_cache):
    return {name: builtin_fmu_path(name) for name in (PYTHON, NATIVE)}


def _pair(paths, tmp, tag, parameters, start_time=0.0, stop_time=None):
    """The Python Wind and WindC with `parameters`, in Initialization Mode (a stop time when given)."""
    twins = [Twin(paths[name], tmp, f"{name}_{tag}") for name in paths]
    for t in twins:
        if stop_time is None:
            t.slave.setupExperiment(startTime=start_time)
        else:
            t.slave.setupExperiment(startTime=start_time, stopTime=stop_time)
        t.set(parameters)
        t.slave.enterInitializationMode()
    return twins


def _run_both(twins, steps, start_time=0.0, rng=None, changes=None, initializing=True):
    """The outputs now (in Initialization Mode, left first when `initializing`), then after each of `steps` steps
    (1 ms, or of random size from `rng`: 0.5 ms .. 40 s); changes[k] is set in Step Mode before step k. One array
    per FMU."""
    outputs = [[t.reals(OUTPUTS)] for t in twins]
    for t in twins:
        if initializing:
            t.slave.exitInitializationMode()
    time = start_time
    for k in range(steps):
        h = 0.001 if rng is None else float(rng.choice([0.001, 0.0005, 0.002, 0.037, 1.5, 40.0]))
        for t, out in zip(twins, outputs):
            if changes and k in changes:
                t.set(changes[k])
            t.slave.doStep(time, h)
            out.append(t.reals(OUTPUTS))
        time += h
    return [np.array(out) for out in outputs]


# ---------------------------------------------------------------------------------------------- the FMU itself
def test_it_is_a_builtin_with_the_variables_of_the_python_wind(paths):
    assert builtin_components()[NATIVE] == SOURCE
    assert build_fmu(SOURCE).path == paths[NATIVE]
    assert compare_descriptions(paths[PYTHON], paths[NATIVE]) == 33


def test_its_sources_compile_on_their_own(paths, tmp_path):
    compile_sources_alone(paths[NATIVE], tmp_path)


# ---------------------------------------------------------------------------------------------- every model
MODELS = {
    "von_karman_table_3_2": {"seed": 7},
    "von_karman_normalized": {"normalize_variance": True, "seed": 3, "height": -1.0},
    "von_karman_scales_given": {"L_u": 3.0, "L_w": 7.0, "sigma_v": 0.2, "W20": 5.0, "seed": 11},
    "von_karman_fast_air": {"V": 3.0, "height": 20.0, "heading": 0.7, "mean_wind": [1.0, -0.5, 0.1],
                            "span": 0.3, "seed": 2},
    "dryden": {"model": "dryden", "seed": 5, "heading": -2.1},
    "dryden_normalized_all_given": {"model": "dryden", "normalize_variance": True, "V": 10.0, "span": 2.0,
                                    "L_u": 4.0, "L_v": 5.0, "L_w": 6.0, "sigma_u": 0.5, "sigma_v": 0.4,
                                    "sigma_w": 0.3, "height": 0.0},
    "discrete_gust_rise_hold": {"model": "discrete_gust", "gust_amplitude": [1.0, 2.0, -0.5], "gust_start": 0.1,
                                "gust_duration": 0.15, "heading": 0.3, "mean_wind": [0.2, 0.0, 0.0]},
    "discrete_gust_pulse": {"model": "discrete_gust", "gust_shape": "pulse", "gust_amplitude": [0.0, -1.5, 0.7],
                            "gust_start": 0.05, "gust_duration": 0.2, "heading": 1.3},
    "none": {"model": "none", "mean_wind": [1.0, 2.0, 3.0], "heading": 1.1},
}


@pytest.mark.parametrize("name", sorted(MODELS))
def test_every_model_gives_the_python_wind_bit_for_bit(paths, tmp_path, name):
    """400 steps of 1 ms (past the gusts; turbulence: the normals of 12 of numpy's blocks of 32 steps), then
    100 of mixed sizes up to 40 s (each size its own discretisation, long ones halved and doubled back)."""
    twins = _pair(paths, tmp_path, name, MODELS[name], stop_time=50.0)
    fixed = _run_both(twins, 400)
    mixed = _run_both(twins, 100, start_time=0.4, rng=np.random.default_rng(sorted(MODELS).index(name)),
                      initializing=False)
    assert fixed[0].tobytes() == fixed[1].tobytes()
    assert mixed[0].tobytes() == mixed[1].tobytes()
    moving = fixed[0][:, 6:] if name != "none" else fixed[0][:, :3]
    assert np.ptp(moving, axis=0).max() > (0.01 if name != "none" else -1.0)  # the wind did blow
    assert np.all(np.isfinite(mixed[0]))
    python, native = ([m for s, m in t.log if s in (0, 1)] for t in twins)
    assert native == [m.replace("Wind: ", "WindC: ", 1) for m in python], (python, native)
    turbulent = name.startswith(("von_karman", "dryden"))
    short = turbulent and name != "dryden_normalized_all_given"  # there L/V = 0.6 s: 50 s are long enough
    assert len(python) == turbulent + short  # the scales in use, and a run shorter than 5 L/V
    assert not turbulent or python[0].startswith(f"Wind: {MODELS[name].get('model', 'von_karman')}, L_u = ")
    for t in twins:
        t.close()


def test_the_warnings_of_a_short_run_and_a_high_altitude_are_the_python_ones(paths, tmp_path):
    twins = _pair(paths, tmp_path, "warnings", {"height": 400.0, "V": 0.5}, stop_time=12.5)
    for t in twins:
        t.slave.exitInitializationMode()
    python, native = (t.messages(1) for t in twins)
    assert len(python) == 2 and native == python, (python, native)
    assert "shorter than 5 correlation times" in native[0] and "above the MIL-F-8785C" in native[1]
    for t in twins:
        t.close()


def test_the_stream_of_numpys_blocks_is_the_stream_of_one_draw_at_a_time():
    """The Python bank draws its normals as n at the start, then (32, n) arrays; the twin draws one at a time."""
    n = 11
    blocks = np.random.default_rng(9)
    drawn = np.concatenate([blocks.standard_normal(n)] + [blocks.standard_normal((32, n)).ravel() for _ in range(3)])
    single = np.random.default_rng(9)
    assert drawn.tobytes() == np.array([single.standard_normal() for _ in range(n + 3 * 32 * n)]).tobytes()


def test_enabled_switched_in_flight_as_in_python(paths, tmp_path):
    """Off: zero from the next step while the filters go on; on again: the wind of a run never switched off."""
    twins = _pair(paths, tmp_path, "enabled", {"seed": 4})
    always = Twin(paths[NATIVE], tmp_path, "always_on")
    always.slave.setupExperiment(startTime=0.0)
    always.set({"seed": 4})
    always.slave.enterInitializationMode()
    python, native, on = _run_both(twins + [always], 300, changes={100: {"enabled": False}, 200: {"enabled": True}})
    assert python.tobytes() == native.tobytes()
    assert np.all(native[101:201] == 0.0) and np.all(native[100] != 0.0)
    assert native[201:].tobytes() == on[201:].tobytes()
    for t in twins + [always]:
        assert t.messages(3) == []
        t.close()


# ---------------------------------------------------------------------------------------------- refusals
@pytest.mark.parametrize("values", [
    {"model": "gale"},
    {"gust_shape": "square"},
    {"W20": -1.0},
    {"V": 0.0},
    {"L_u": -0.5},
    {"sigma_w": float("nan")},
    {"span": 0.0},
    {"model": "discrete_gust", "gust_duration": 0.0},
    {"seed": -1},
    {"height": 0.0},  # the scales cannot be derived
    {"model": "dryden", "height": 0.0, "L_u": 1.0, "L_v": 1.0, "L_w": 1.0},  # the intensities neither
], ids=lambda v: "_".join(f"{k}{x}" for k, x in v.items()))
def test_bad_parameters_are_refused_with_the_python_message(paths, values):
    assert_refused_as_python(paths, PYTHON, NATIVE, values)


def test_a_fixed_parameter_is_refused_in_step_mode_and_the_wind_goes_on(paths, tmp_path):
    from fmpy.fmi1 import FMICallException

    twins = _pair(paths, tmp_path, "fixed", {"seed": 1})
    before = _run_both(twins, 10)
    for t in twins:
        with pytest.raises(FMICallException):
            t.set({"W20": 4.0})
    after = _run_both(twins, 10, start_time=0.01, initializing=False)
    assert before[0].tobytes() == before[1].tobytes() and after[0].tobytes() == after[1].tobytes()
    python, native = (t.messages(3) for t in twins)
    assert len(python) == 1 and native == python, (python, native)
    for t in twins:
        t.close()


def test_a_step_it_cannot_take_is_an_error_and_the_wind_stays(paths, tmp_path):
    from fmpy.fmi1 import FMICallException

    twins = _pair(paths, tmp_path, "zero_step", {})
    _run_both(twins, 5)
    for t in twins:
        with pytest.raises(FMICallException):
            t.slave.doStep(0.005, 0.0)
    native_twin = twins[1]
    assert native_twin.messages(3) == ["do_step at t=0.005 failed: step must be positive, got 0.0"]
    assert "step must be positive, got 0.0" in twins[0].messages(3)[-1]
    for t in twins:
        t.slave.doStep(0.005, 0.001)
    assert twins[0].reals(OUTPUTS) == twins[1].reals(OUTPUTS)
    for t in twins:
        t.close()


# ---------------------------------------------------------------------------------------------- FMU state
def test_fmu_state_and_its_serialization_restore_the_filters_and_the_random_stream(paths, tmp_path):
    def step(twin, k):
        twin.slave.doStep(k * 0.001, 0.001 if k % 7 else 0.002)  # two step sizes: the transition is state
        return twin.reals(OUTPUTS)

    reference, unrestored = assert_state_restores(paths[NATIVE], tmp_path, {"seed": 12}, step, 45, 300)
    assert reference.tobytes() != unrestored.tobytes()


# ---------------------------------------------------------------------------------------------- shipped scenarios
def test_implementation_native_picks_the_twin_for_the_wind():
    import orchestrator
    from orchestrator.scenario.system import resolve

    path = ROOT / "scenarios" / "chapter3" / "section_3_4_hover_disturbed.yaml"
    system = resolve(orchestrator.load(path, set={"stop_time": 0.3, "components.wind.implementation": "native"}))
    wind = system.components["wind"]
    assert (wind.model.model_identifier, wind.implementation) == (NATIVE, "native")


DISTURBED = (["chapter3/section_3_4_hover_disturbed.yaml", "chapter3/section_3_4_initial_velocity_disturbed.yaml",
              "chapter3/section_3_5_1_hover_integral_disturbed.yaml", "chapter3/section_3_5_2_triangle_disturbed.yaml"]
             + [f"chapter5/section_5_4_{path}_delay_{delay}_disturbed.yaml"
                for path in ("hover", "line") for delay in ("025", "125", "225")])


def test_the_sweep_covers_every_shipped_scenario_with_a_wind():
    from orchestrator.scenario.schema import load_document

    with_wind = []
    for path in sorted((ROOT / "scenarios").rglob("*.yaml")):
        raw, _, _ = load_document(path)  # a variant's components are in its base: read through it
        if any(isinstance(c, dict) and c.get("fmu") == PYTHON for c in (raw.get("components") or {}).values()):
            with_wind.append(path.relative_to(ROOT / "scenarios").as_posix())
    assert sorted(with_wind) == sorted(DISTURBED)


@pytest.mark.parametrize("scenario, stop_time", [
    (DISTURBED[0], 1.0),  # the representative quick case: 1000 steps; each one whole in the exhaustive pass
] + [pytest.param(path, None, marks=[pytest.mark.slow, pytest.mark.exhaustive]) for path in DISTURBED])
def test_shipped_disturbed_scenarios_with_the_native_wind_equal_the_python_ones_bit_for_bit(scenario, stop_time):
    """Every recorded signal bit for bit: the twin's arithmetic is the Python model's, its draws numpy's."""
    import orchestrator

    path = ROOT / "scenarios" / scenario
    stop = stop_time if stop_time is not None else float(orchestrator.load(path).raw["stop_time"])
    python, native = run_swapped(path, {PYTHON: NATIVE}, stop)
    assert python.shape == native.shape and python.shape[0] > 100
    assert python.tobytes() == native.tobytes()
    assert math.isfinite(float(np.abs(python).max()))
