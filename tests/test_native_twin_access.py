"""The access rules of qcs_fmi2_twin.h on both of its paths: a get or set the hot path lets through (declared,
of the call's type, settable in this phase) and one it hands to the full check (a refusal anywhere in the call,
a tunable parameter in Step Mode). Every call is made on a twin and on its Python FMU side by side: the same
refusals with the same messages, nothing changed by a refused call, the same values after the accepted ones."""
import pytest

from orchestrator.fmi.build import builtin_fmu_path
from tests.native_twins import Twin

PAIRS = {"GainSum": "GainSumC", "OuterLoop": "OuterLoopC"}


@pytest.fixture(scope="module")
def paths(fmu_cache):
    return {name: builtin_fmu_path(name) for pair in PAIRS.items() for name in pair}


def stepping(paths, tmp_path, python, parameters):
    """The Python FMU and its twin, with `parameters`, after fmi2ExitInitializationMode."""
    twins = [Twin(paths[name], tmp_path, name) for name in (python, PAIRS[python])]
    for t in twins:
        t.slave.setupExperiment(startTime=0.0)
        t.set(parameters)
        t.slave.enterInitializationMode()
        t.slave.exitInitializationMode()
    return twins


def refusal(twin, call, *args):
    """The error message of a call that must be refused (fmi2Error), without the FMU's name."""
    before = len(twin.messages(3))
    with pytest.raises(Exception):
        getattr(twin.slave, call)(*args)
    messages = twin.messages(3)
    assert len(messages) == before + 1, messages
    return messages[-1]


def test_gain_sum_c_refuses_and_accepts_each_call_as_the_python_gain_sum(paths, tmp_path):
    twins = stepping(paths, tmp_path, "GainSum", {"nu": 2, "ny": 2, "K": [[1.0, 2.0, 0, 0, 0, 0, 0, 0],
                                                                          [3.0, 4.0, 0, 0, 0, 0, 0, 0]] + [[0] * 8] * 6})
    vr = twins[0].vars
    u, y, k11, nu = (vr[n].valueReference for n in ("u[1]", "y[1]", "K[1,1]", "nu"))
    calls = [  # each: a first reference the hot path would pass, then the one refused
        ("getReal", [y, 9999]),
        ("setReal", [u, u + 1, y], [5.0, 6.0, 1.0]),
        ("setReal", [u, k11], [5.0, 1.0]),
        ("setInteger", [nu], [3]),
    ]
    for name, refs, *values in calls:
        messages = [refusal(t, name, refs, *values) for t in twins]
        assert messages[0] == messages[1], (name, refs)
    for t in twins:  # nothing of the refused sets was taken: u is still 0
        t.slave.doStep(0.0, 0.01)
    assert [t.reals(["y[1]", "y[2]"]) for t in twins] == [[0.0, 0.0]] * 2
    for t in twins:  # the hot path: inputs set and outputs read in Step Mode
        t.slave.setReal([u, u + 1], [5.0, 6.0])
        t.slave.doStep(0.01, 0.01)
    assert [t.reals(["y[1]", "y[2]"]) for t in twins] == [[17.0, 39.0]] * 2
    assert [t.slave.getInteger([nu]) for t in twins] == [[2]] * 2
    assert twins[1].messages(3) == twins[0].messages(3) and len(twins[1].messages(3)) == len(calls)
    # a value reference of another type: pythonfmu's TypeError (fmi2Fatal, the instance lost), the twin's own
    # refusal in the shell's words (the instance stays usable)
    assert refusal(twins[1], "getInteger", [nu, u]) == f"fmi2GetInteger: u[1] (value reference {u}) is not of type Integer"
    assert refusal(twins[1], "setBoolean", [u], [True]) == f"fmi2SetBoolean: u[1] (value reference {u}) is not of type Boolean"
    assert twins[1].reals(["y[1]"]) == [17.0]
    for t in twins:
        t.close()


def test_outer_loop_c_takes_a_tunable_and_refuses_a_fixed_parameter_in_one_call_as_the_python_one(paths, tmp_path):
    twins = stepping(paths, tmp_path, "OuterLoop", {"controller": "body_nested"})
    vr = twins[0].vars
    saturation, controller = vr["saturation"].valueReference, vr["controller"].valueReference
    messages = [refusal(t, "setString", [saturation, controller], ["hard", "linear"]) for t in twins]
    assert messages[0] == messages[1] and "controller (value reference" in messages[0]
    outputs = ["T", "phi_d", "theta_d", "u[1]"]
    for t in twins:
        t.slave.setReal([vr["p[1]"].valueReference], [0.4])
        t.slave.setString([saturation], ["hard"])  # tunable: retuned, from the next step
        t.slave.doStep(0.0, 0.01)
    assert [t.slave.getString([saturation]) for t in twins] == [[b"hard"]] * 2
    first, second = (t.reals(outputs) for t in twins)
    assert first == second and first[3] != 0.0  # the position error moved the command
    for t in twins:
        t.close()
