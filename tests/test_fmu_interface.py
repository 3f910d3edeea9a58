"""The built-in FMUs as any FMI 2.0 host sees them: declared units, bounds and allowed strings, the FMU-side
parameter checks, outputs read in Initialization Mode, the step grid taken from the first fmi2DoStep."""
import shutil
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from tests.helpers import fmu_in_initialization

from fmus import COMPONENTS

TOOL = "quadrotor-cosim"
FREE_TEXT = {("MavlinkBridge", "connection")}  # String parameters that take any text (a connection string)


@pytest.fixture(scope="module")
def built(fmu_cache):
    from orchestrator.fmi.build import builtin_fmu_path

    return {name: builtin_fmu_path(name) for name in COMPONENTS}


def _description(path):
    with zipfile.ZipFile(path) as z:
        return ET.fromstring(z.read("modelDescription.xml"))


def _variables(root):
    return {v.get("name"): v for v in root.find("ModelVariables")}


def _checks(root):
    """(allowed strings by variable, variables whose min is exclusive) from the tool's vendor annotation."""
    tool = root.find(f"VendorAnnotations/Tool[@name='{TOOL}']")
    if tool is None:
        return {}, set()
    checks = tool.find("ParameterChecks")
    allowed = {s.get("variable"): s.get("allowed").split() for s in checks.findall("String")}
    return allowed, {e.get("variable") for e in checks.findall("ExclusiveMin")}


def test_bounds_units_and_allowed_strings_are_declared(built):
    from fmpy import read_model_description

    plant = read_model_description(str(built["QuadrotorPlant"]))
    by_name = {v.name: v for v in plant.modelVariables}
    assert by_name["arm_length"].min == "0.0" and by_name["arm_length"].unit == "m"
    assert by_name["mass"].unit == "kg" and by_name["J[2]"].unit == "kg.m2" and by_name["tau[1]"].unit == "N.m"
    assert by_name["p[3]"].unit == "m" and by_name["omega[1]"].unit == "rad/s" and by_name["T"].unit == "N"
    units = {u.name: u.baseUnit for u in plant.unitDefinitions}
    assert (units["N.m"].kg, units["N.m"].m, units["N.m"].s) == (1, 2, -2)
    assert (units["m/s2"].m, units["m/s2"].s) == (1, -2)
    assert plant.defaultExperiment.stepSize == "0.001"
    lss = {v.name: v for v in read_model_description(str(built["LinearStateSpace"])).modelVariables}
    assert (lss["ny"].type, lss["ny"].min, lss["ny"].max) == ("Integer", "1", "8")

    allowed, exclusive = _checks(_description(built["QuadrotorPlant"]))
    assert allowed == {"input_mode": ["thrust_torque", "rotor_speeds"]}
    assert {"arm_length", "mass", "J", "thrust_coefficient"} <= exclusive
    allowed, _ = _checks(_description(built["Predictor"]))
    assert allowed["form"] == ["known_delay", "known_delay_control", "unknown_lambda", "unknown_delay"]


@pytest.mark.parametrize("name", sorted(COMPONENTS))
def test_every_fmu_declares_its_strings_and_defaults_within_bounds(built, name):
    root = _description(built[name])
    allowed, exclusive = _checks(root)
    assert root.find("DefaultExperiment") is not None
    for var_name, element in _variables(root).items():
        typed = element[0]
        if element.get("causality") == "parameter" and typed.tag == "String" and (name, var_name) not in FREE_TEXT:
            assert typed.get("start") in allowed[var_name], var_name  # every String parameter lists its values
        if typed.tag in ("Real", "Integer") and typed.get("start") is not None:
            start = float(typed.get("start"))
            base = var_name.split("[")[0]
            if typed.get("min") is not None:
                low = float(typed.get("min"))
                assert start > low if base in exclusive else start >= low, var_name
            if typed.get("max") is not None:
                assert start <= float(typed.get("max")), var_name


@pytest.mark.parametrize("fmu, values, message", [
    ("QuadrotorPlant", {"arm_length": 0.0}, "QuadrotorPlant: parameter arm_length = 0: must be > 0"),
    ("OuterLoop", {"k1[2]": -1.0}, "OuterLoop: parameter k1[2] = -1: must be > 0"),
    ("LinearStateSpace", {"ny": -1}, "LinearStateSpace: parameter ny = -1: must be >= 1"),
    ("Camera", {"n_points": 9}, "Camera: parameter n_points = 9: must be <= 8"),
    ("Predictor", {"form": "lqg"}, "Predictor: parameter form = 'lqg': allowed values are known_delay, "
                                   "known_delay_control, unknown_lambda, unknown_delay"),
    ("QuadrotorPlant", {"rotor_speed_min": 900.0, "rotor_speed_max": 800.0},
     "QuadrotorPlant: parameter rotor_speed_max = 800: must be > rotor_speed_min = 900.0 (or 0: no limit)"),
])
def test_a_bad_parameter_fails_initialization_with_one_line(built, fmu, values, message):
    from orchestrator.fmi.fmu import FmuCallError

    _, inst = fmu_in_initialization(built[fmu], "bad", values)
    with pytest.raises(FmuCallError):
        inst.exit_initialization_mode()
    errors = [line for line in inst.log if line.startswith("[error]")]
    assert errors == [f"[error] {message}"]
    # The FMU logs no traceback; the binary's own fatal report (pythonfmu's only way to fail this call) may.
    assert not any("Traceback" in line for line in inst.log if not line.startswith("[fatal] Fatal py exception"))
    inst.close()


def test_an_unexpected_exception_keeps_its_traceback(probe_fmu):
    from orchestrator.fmi.fmu import FmuCallError

    _, inst = fmu_in_initialization(probe_fmu, "tb", {"fail_in_init": True})
    with pytest.raises(FmuCallError):
        inst.exit_initialization_mode()
    errors = [line for line in inst.log if line.startswith("[error]")]
    assert len(errors) == 1 and errors[0].startswith("[error] QcsTestProbe: initialization failed:\nTraceback")
    assert "RuntimeError: probe asked to fail in initialization" in errors[0]
    inst.close()


# ---------------------------------------------------------------------------------------------- Initialization Mode
PARAMETERS = {  # parameters that make the outputs depend on the inputs (the defaults give zeros for these)
    "GainSum": {"nu": 2, "ny": 2, "K[1,1]": 2.0, "K[2,2]": -0.5, "c[1]": 0.25},
    "LinearStateSpace": {"nx": 1, "nu": 2, "ny": 1, "C[1,1]": 1.0, "D[1,2]": 3.0, "x0[1]": 0.5},
    "Camera": {"pixel_noise": 0.3},
    "QuadrotorPlant": {"p0[3]": -1.0, "v0[1]": 0.2, "eta0[3]": 0.1},
}


class RawSlave:
    """fmpy's low-level FMU2Slave on an extracted copy of an FMU."""

    def __init__(self, path, name):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                               modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.slave.instantiate(loggingOn=False)
        self.vars = {v.name: v for v in self.md.modelVariables}

    def refs(self, causality):
        return [v.valueReference for v in self.md.modelVariables if v.causality == causality and v.type == "Real"]

    def set(self, values):
        for name, value in values.items():
            v = self.vars[name]
            setter = {"Real": self.slave.setReal, "Integer": self.slave.setInteger,
                      "String": self.slave.setString, "Boolean": self.slave.setBoolean}[v.type]
            setter([v.valueReference], [value])

    def close(self):
        self.slave.terminate()
        self.slave.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def _input_values(slave, seed):
    rng = np.random.default_rng(seed)
    values = {v.name: float(rng.uniform(-0.4, 0.4)) for v in slave.md.modelVariables if v.causality == "input"}
    if "features_valid" in values:
        values["features_valid"] = 1.0
    if "T" in values:
        values["T"] = 15.0
    return values


@pytest.mark.parametrize("name", sorted(COMPONENTS))
def test_outputs_read_in_initialization_mode_equal_those_after_exit(built, name):
    s = RawSlave(built[name], "init")
    try:
        outputs = s.refs("output")
        s.slave.setupExperiment(startTime=0.0, stopTime=1.0)
        python = name.removesuffix("C") if name.endswith("C") and name[:-1] in COMPONENTS else name  # a twin
        s.set(PARAMETERS.get(python, {}))
        s.slave.enterInitializationMode()
        s.set(_input_values(s, 1))
        first = np.array(s.slave.getReal(outputs))
        s.set(_input_values(s, 2))  # a host may set inputs again after reading
        during = np.array(s.slave.getReal(outputs))
        s.slave.exitInitializationMode()
        after = np.array(s.slave.getReal(outputs))
        assert during.tobytes() == after.tobytes()  # bit for bit
        assert np.any(after != 0.0)
        if python in ("OuterLoop", "GainSum", "LinearStateSpace", "Predictor", "Measurements", "AttitudeController"):
            assert np.any(first != during)  # feedthrough outputs followed the second set of inputs
    finally:
        s.close()


def test_outer_loop_thrust_is_not_stale_in_initialization_mode(built):
    s = RawSlave(built["OuterLoop"], "thrust")
    try:
        t_ref = [s.vars["T"].valueReference]
        s.slave.setupExperiment(startTime=0.0)
        s.slave.enterInitializationMode()
        assert s.slave.getReal(t_ref)[0] == pytest.approx(1.6 * 9.8)  # hover thrust, not the stale 0
        s.slave.exitInitializationMode()
    finally:
        s.close()


def test_initialization_messages_are_logged_once(built):
    from orchestrator.fmi.fmu import RealPort

    model, inst = fmu_in_initialization(built["Wind"], "wind", {})
    port = RealPort([model.variables["gust_velocity[1]"].vr])
    inst.read(port)
    inst.set_values({"W20": 2.0})
    inst.read(port)
    inst.exit_initialization_mode()
    scales = [line for line in inst.log if "Wind: von_karman, L_u" in line]
    assert len(scales) == 1 and "sigma_w = 0.2 m/s" in scales[0]  # from the run that stood (W20 = 2)
    inst.close()


# ---------------------------------------------------------------------------------------------- step grid
def _ibvs(built, values, name):
    model, inst = fmu_in_initialization(built["IbvsController"], name, values)
    inst.exit_initialization_mode()
    return model, inst


def test_step_grid_comes_from_the_first_do_step(built):
    from orchestrator.fmi.fmu import FmuCallError

    for fmu in ("Predictor", "IbvsController"):
        root = _description(built[fmu])
        assert root.find("CoSimulation").get("canHandleVariableCommunicationStepSize") == "false"
        assert "communication_step" not in _variables(root)
    _, inst = _ibvs(built, {"delay": 0.2}, "coarse")
    for k in range(5):
        inst.do_step(k * 0.05, 0.05)  # any step that divides the delay
    with pytest.raises(FmuCallError):
        inst.do_step(0.25, 0.01)
    errors = [line for line in inst.log if line.startswith("[error]")]
    assert len(errors) == 1 and "step size 0.01 s, but the first step was 0.05 s" in errors[0]
    inst.close()
    _, inst = _ibvs(built, {"delay": 0.25}, "off_grid")
    with pytest.raises(FmuCallError):
        inst.do_step(0.0, 0.1)
    errors = [line for line in inst.log if line.startswith("[error]")]
    assert len(errors) == 1 and "delay = 0.25 s is not a multiple of the predictor step 0.1 s" in errors[0]
    assert "Traceback" not in errors[0]
    inst.close()


def test_messages_logged_before_a_failed_initialization_are_kept():
    from pythonfmu.enums import Fmi2Status

    from fmus.shell import FmuShell, ParameterError

    class Failing(FmuShell):
        def __init__(self, **kwargs):
            super().__init__(**kwargs)
            self.add_parameter("gain", 1.0, "gain")

        def initialize(self):
            self.log("Failing: a warning first", Fmi2Status.warning)
            raise ParameterError("gain", self.gain, "must be something else")

    slave = Failing(instance_name="failing")
    slave.enter_initialization_mode()
    with pytest.raises(ParameterError):
        slave.exit_initialization_mode()
    assert [(m.status, m.msg) for m in slave.log_queue] == [
        (Fmi2Status.warning, "Failing: a warning first"),
        (Fmi2Status.error, "Failing: parameter gain = 1: must be something else")]
