"""The FMU build pipeline: every FMU validates clean, bundles what it needs, rebuilds only on change, and
runs under an independent importer (libcosim)."""
import shutil
import zipfile

import pytest

from orchestrator.fmi import build
from orchestrator.fmi.build import build_fmu, builtin_components, bundled_modules, source_hash, validate
from orchestrator.fmi.fmu import load_model
from tests.conftest import PROBE_SOURCE

ALL_SOURCES = {**builtin_components(), "QcsTestProbe": PROBE_SOURCE}
PYTHONFMU_SOURCES = {name: path for name, path in ALL_SOURCES.items() if path.suffix == ".py"}  # not native C


@pytest.mark.parametrize("name", sorted(ALL_SOURCES))
def test_fmu_validates_clean(name):
    result = build_fmu(ALL_SOURCES[name])
    assert result.model_identifier == name
    assert validate(result.path) == []


@pytest.mark.parametrize("name", sorted(PYTHONFMU_SOURCES))
def test_fmu_is_self_contained_with_unique_module_names(name):
    path = build_fmu(ALL_SOURCES[name]).path
    with zipfile.ZipFile(path) as z:
        names = z.namelist()
    resources = [n for n in names if n.startswith("resources/") and not n.startswith("resources/pythonfmu/")]
    packages = {n.split("/")[1] for n in resources if n.count("/") >= 2}
    assert len(packages) == 1, packages
    (package,) = packages
    assert package.startswith(f"qcs_{name.lower()}_")
    # the shell base class and every model module the script imports travel inside the FMU
    assert f"resources/{package}/shell/__init__.py" in names
    for mod in bundled_modules(ALL_SOURCES[name]):
        rel = mod.replace("fmus.", "", 1).replace(".", "/")
        assert f"resources/{package}/{rel}.py" in names or f"resources/{package}/{rel}/__init__.py" in names


def test_bundles_follow_imports_transitively():
    mods = bundled_modules(builtin_components()["LinearStateSpace"])
    assert "fmus.models.linear_state_space" in mods
    assert "fmus.models.matrix_exponential" in mods  # imported by linear_state_space, not by the script
    assert "fmus.shell" in mods
    assert "fmus.models.gain_sum" not in mods


def test_rebuild_only_when_a_bundled_source_changes(tmp_path, monkeypatch):
    tree = tmp_path / "fmus"
    shutil.copytree(build.FMUS_ROOT, tree, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(build, "FMUS_ROOT", tree)
    lss = tree / "components" / "linear_state_space_fmu.py"
    gain = tree / "components" / "gain_sum_fmu.py"
    h_lss, h_gain = source_hash(lss), source_hash(gain)
    cache = tmp_path / "cache"
    first = build_fmu(gain, cache)
    assert first.rebuilt
    assert not build_fmu(gain, cache).rebuilt
    # editing a module only the state-space block bundles changes its hash, not the gain's
    exp = tree / "models" / "matrix_exponential.py"
    exp.write_text(exp.read_text() + "\n# edited\n")
    assert source_hash(lss) != h_lss
    assert source_hash(gain) == h_gain
    # editing the shell base class changes both
    shell = tree / "shell" / "slave.py"
    shell.write_text(shell.read_text() + "\n# edited\n")
    assert source_hash(gain) != h_gain
    rebuilt = build_fmu(gain, cache)
    assert rebuilt.rebuilt and rebuilt.path != first.path


def test_guid_is_derived_from_sources():
    a = load_model(build_fmu(builtin_components()["GainSum"]).path)
    b = load_model(build_fmu(builtin_components()["LinearStateSpace"]).path)
    assert a.guid != b.guid
    # force a rebuild of the same sources: the identity does not change
    again = load_model(build_fmu(builtin_components()["GainSum"], force=True).path)
    assert again.guid == a.guid


def test_model_structure_declares_feedthrough():
    gain = load_model(build_fmu(builtin_components()["GainSum"]).path)
    lss = load_model(build_fmu(builtin_components()["LinearStateSpace"]).path)
    src = load_model(build_fmu(builtin_components()["SignalSource"]).path)
    assert gain.output_dependencies["y[1]"] == tuple(f"u[{i}]" for i in range(1, 9))
    assert lss.output_dependencies["x[1]"] == ()
    assert src.feedthrough_inputs() == set()


def _libcosim_run(fmus: dict, setup, connect, steps: int, h: float = 0.01):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_step_size(int(round(h * 1e9)))
    idx, refs = {}, {}
    for name, path in fmus.items():
        idx[name] = ex.add_local_slave(CosimLocalSlave(fmu_path=str(path), instance_name=name))
    for name, i in idx.items():
        refs[name] = {(v.name.decode() if isinstance(v.name, bytes) else v.name): v.reference
                      for v in ex.slave_variables(i)}
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    setup(ex, idx, refs)
    for (a, va), (b, vb) in connect:
        assert ex.connect_real_variables(idx[a], refs[a][va], idx[b], refs[b][vb]) == 0  # libcosim C status
    assert ex.step(steps)
    return lambda name, var: obs.last_real_values(idx[name], [refs[name][var]])[0]


def test_all_fmus_run_under_libcosim(probe_fmu):
    """libcosim (C++, Jacobi) loads, initializes and steps each FMU; values agree with the math."""
    paths = {n: build_fmu(p).path for n, p in builtin_components().items()}
    fmus = {"src": paths["SignalSource"], "gain": paths["GainSum"], "plant": paths["LinearStateSpace"],
            "probe": probe_fmu}

    def setup(ex, idx, refs):
        ex.string_initial_value(idx["src"], refs["src"]["shape"], "ramp")
        ex.real_initial_value(idx["gain"], refs["gain"]["K[1,1]"], 3.0)
        for name, v in (("A[1,1]", 0.0), ("B[1,1]", 1.0), ("C[1,1]", 1.0)):
            ex.real_initial_value(idx["plant"], refs["plant"][name], v)

    connect = [(("src", "y"), ("gain", "u[1]")), (("src", "y"), ("plant", "u[1]")),
               (("gain", "y[1]"), ("probe", "u[1]"))]
    value = _libcosim_run(fmus, setup, connect, 100)
    assert value("src", "y") == pytest.approx(1.0)
    # Jacobi: the gain's output at t = 1 is computed from the ramp value one step earlier
    assert value("gain", "y[1]") == pytest.approx(3.0 * 0.99)
    # the integrator of a ZOH-held ramp sampled at 0, 0.01, ...: sum of k*0.01*0.01 for k < 100
    assert value("plant", "x[1]") == pytest.approx(sum(k * 1e-4 for k in range(100)), rel=1e-12)
    assert value("probe", "y[1]") == pytest.approx(3.0 * 0.98)


@pytest.mark.slow
def test_quadrotor_loop_runs_under_libcosim():
    """The four quadrotor FMUs, wired as scenarios/chapter3/section_3_4_hover.yaml, under libcosim (C++, Jacobi).

    libcosim's trajectory must agree with this master's Jacobi run (the same algorithm, independently
    implemented) much better than with its Gauss-Seidel run, and the vehicle must be on its way to p_d.
    """
    import numpy as np
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    from orchestrator.engine.simulation import run_scenario
    from orchestrator.scenario.schema import load_scenario
    from orchestrator.scenario.system import resolve
    from tests.conftest import ROOT

    scenario = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
    # rotor-inertia torques off: with them, one step of Jacobi lag destabilises the loop (README, Thesis notes)
    overrides = ["stop_time=3", "plant.rotor_inertia_torques=false"]
    system = resolve(load_scenario(scenario, overrides))
    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_step_size(int(1e6))
    idx = {n: ex.add_local_slave(CosimLocalSlave(fmu_path=str(c.model.path), instance_name=n))
           for n, c in system.components.items()}
    setters = {"Real": ex.real_initial_value, "Boolean": ex.boolean_initial_value,
               "Integer": ex.integer_initial_value, "String": ex.string_initial_value}
    for name, comp in system.components.items():
        for var, value in comp.values.items():
            v = comp.model.variables[var]
            setters[v.type](idx[name], v.vr, value)
    for c in system.connections:
        assert ex.connect_real_variables(idx[c.source], c.source_var.vr, idx[c.target], c.target_var.vr) == 0
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    assert ex.step(3000)
    plant_p = [system.components["plant"].model.variables[f"p[{i}]"].vr for i in (1, 2, 3)]
    p_libcosim = np.array(obs.last_real_values(idx["plant"], plant_p))

    def final_p(algorithm):
        r = run_scenario(scenario, write=False, overrides=overrides + [f"algorithm={algorithm}"])
        return np.array([r.column(f"plant.p[{i}]")[-1] for i in (1, 2, 3)])

    jacobi, gauss_seidel = final_p("jacobi"), final_p("gauss-seidel")
    assert np.abs(p_libcosim - jacobi).max() < 1e-3
    assert np.abs(p_libcosim - jacobi).max() < 0.5 * np.abs(p_libcosim - gauss_seidel).max()
    assert np.linalg.norm(p_libcosim - [0.0, 0.0, -1.2]) < 0.6  # from 1.25 m at t = 0
