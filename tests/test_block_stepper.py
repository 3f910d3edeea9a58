"""The block stepper (issue 21, "A master that keeps up"): _fmi_step.advance runs whole blocks of macro steps in C,
calling Python back only for the Python-side runners. Each test runs one scenario with the block stepper (the
default with the compiled kernel) and with today's per-step Python loop over the same compiled kernel
(QCS_STEP_KERNEL=c-step, the reference), and requires the same recording bit for bit, the same outcome, steps and
summary. The scenarios are short: each covers one thing the master's loop does besides stepping FMUs."""
import copy

import numpy as np
import pytest
import yaml

import orchestrator
from orchestrator.engine.master import Master
from orchestrator.fmi import fmu as fmu_module
from tests.conftest import ROOT

pytestmark = pytest.mark.skipif(fmu_module._fmi_step is None, reason="needs the compiled step kernel")

HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
CLOCK_KEYS = ("wall_time_s", "real_time_factor", "remote", "realtime")  # measured, not computed


def run_with(monkeypatch, scenario, stepping, **kwargs):
    """(result, the number of blocks _fmi_step.advance ran) with QCS_STEP_KERNEL set for ``stepping``."""
    if stepping == "block":
        monkeypatch.delenv("QCS_STEP_KERNEL", raising=False)
    else:
        monkeypatch.setenv("QCS_STEP_KERNEL", stepping)
    blocks = []
    original = Master._advance_block

    def counted(self, k0, k1):
        blocks.append((k0, k1))
        return original(self, k0, k1)

    with monkeypatch.context() as patch:
        patch.setattr(Master, "_advance_block", counted)
        result = orchestrator.run(copy.deepcopy(scenario) if isinstance(scenario, dict) else scenario, **kwargs)
    return result, blocks


def assert_same(monkeypatch, scenario, reference="c-step", **kwargs):
    """Run ``scenario`` both ways; they must agree in every recorded bit, outcome, step count and summary."""
    block, blocks = run_with(monkeypatch, scenario, "block", **kwargs)
    loop, loop_blocks = run_with(monkeypatch, scenario, reference, **kwargs)
    assert blocks and not loop_blocks  # each ran the stepping it was meant to
    assert block.labels == loop.labels
    assert block.rows.shape == loop.rows.shape and len(block.rows) > 1
    assert block.rows.tobytes() == loop.rows.tobytes(), np.nanmax(np.abs(block.rows - loop.rows))
    a = {k: v for k, v in block.summary.items() if k not in CLOCK_KEYS + ("step_kernel",)}
    b = {k: v for k, v in loop.summary.items() if k not in CLOCK_KEYS + ("step_kernel",)}
    assert a == b
    return block, blocks


def test_the_all_native_hover_and_the_blocks_it_runs(monkeypatch):
    result, blocks = assert_same(monkeypatch, HOVER, set={"stop_time": 0.5, "implementation": "native"})
    assert result.outcome.status == "completed"
    assert {c["implementation"] for c in result.summary["components"].values()} == {"native"}
    # the observers (divergence guard, flight verdict) see every 50th step: the blocks end there, not sooner
    assert blocks == [(k, k + 50) for k in range(0, 500, 50)]


MULTI_RATE = {  # native twins: cheap to instantiate (the pythonfmu FMUs are stepped by the tests further down)
    "stop_time": 0.6, "base_step": 0.01, "implementation": "native",
    "components": {
        "src": {"fmu": "SignalSource", "parameters": {"shape": "sine", "amplitude": 1.0, "frequency": 1.3}},
        # slow, no feedthrough: its outputs are published when its step ends (the pending writes)
        "integ": {"fmu": "LinearStateSpace", "step": 0.03, "direct_feedthrough": False,
                  "parameters": {"A": [[-1.0]], "B": [[1.0]], "C": [[1.0]]}},
        # slow with feedthrough, fed through a delay
        "gain": {"fmu": "GainSum", "step": 0.02, "parameters": {"nu": 2, "ny": 1, "K": [[2.0, -1.0]]}},
        # connected to nobody: its recorded output is read from the FMU at record time
        "free": {"fmu": "SignalSource", "parameters": {"shape": "ramp", "amplitude": 3.0}},
    },
    "connections": [{"from": "src.y", "to": "integ.u[1]", "delay": 0.03},
                    {"from": "integ.y[1]", "to": "gain.u[1]"},
                    {"from": "src.y", "to": "gain.u[2]", "delay": 0.06, "initial": 0.25}],
    "record": {"variables": ["src.y", "integ.y[1]", "gain.y[1]", "gain.u[2]", "free.y"], "interval": 0.03},
}


def test_multi_rate_delays_and_a_recorded_only_output(monkeypatch):
    result, blocks = assert_same(monkeypatch, MULTI_RATE)
    assert len(np.unique(result["integ.y[1]"])) > 10 and len(np.unique(result["free.y"])) > 10
    # the divergence guard looks every 50 steps: the blocks end there
    assert blocks == [(0, 50), (50, 60)]


def test_a_channel_model_with_loss_and_jitter(monkeypatch):
    scenario = {
        "stop_time": 0.8, "base_step": 0.01, "seed": 3, "implementation": "native",
        "components": {"src": {"fmu": "SignalSource", "parameters": {"shape": "ramp", "amplitude": 1.0}},
                       "rx": {"fmu": "GainSum", "parameters": {"nu": 1, "ny": 1, "K": [[1.0]]}}},
        "connections": [{"from": "src.y", "to": "rx.u[1]",
                         "channel": {"delay": 0.03, "jitter": {"distribution": "uniform", "spread": 0.02},
                                     "loss": {"model": "bernoulli", "rate": 0.3}}}],
        "record": {"variables": ["rx.u[1]", "rx.y[1]"]},
    }
    result, _ = assert_same(monkeypatch, scenario)
    u = result["rx.u[1]"]
    assert 10 < len(np.unique(u)) < len(u) - 10  # samples arrived, and some were lost or held


def test_events_override_outputs_of_a_slow_component(monkeypatch):
    scenario = copy.deepcopy(MULTI_RATE)
    scenario["events"] = [{"at": 0.2, "override": {"src.y": 5.0}}, {"at": 0.3, "bias": {"integ.y[1]": 1.0}},
                          {"at": 0.4, "reset": ["src.y"]},
                          {"when": "gain.y[1] > 4", "description": "high", "reset": ["integ.y[1]"]}]
    result, blocks = assert_same(monkeypatch, scenario)
    assert [e["description"] for e in result.summary["events"]].count("high") == 1
    assert 5.0 in result["src.y"]
    assert len(blocks) > 2  # the events' steps end blocks


def test_events_change_a_parameter_and_override_in_the_hover(monkeypatch):
    events = [{"at": 0.1, "set": {"ref.point": [0.3, 0.0, -1.2]}}, {"at": 0.2, "override": {"outer.T": 9.0}},
              {"at": 0.25, "bias": {"outer.phi_d": 0.01}}, {"at": 0.3, "reset": ["outer.T", "outer.phi_d"]}]
    scenario = yaml.safe_load(HOVER.read_text()) | {"stop_time": 0.4, "events": events, "implementation": "native"}
    result, _ = assert_same(monkeypatch, scenario)
    assert 9.0 in result["outer.T"] and result["ref.p_d[1]"][-1] == 0.3


@pytest.fixture(scope="module")
def discrete_probe(fmu_cache):
    from orchestrator.fmi.build import build_fmu

    return str(build_fmu(ROOT / "tests" / "fmu_sources" / "discrete_probe_fmu.py").path)


def test_integer_and_boolean_ports_and_an_input_table(monkeypatch, tmp_path, discrete_probe):
    table = tmp_path / "d_in.csv"
    table.write_text("time,n_in,b_in\n0,1,0\n0.035,4,1\n0.06,9,0\n0.2,-3,1\n")
    scenario = {
        "stop_time": 0.3, "base_step": 0.01,
        "components": {"d": {"fmu": discrete_probe, "inputs_from": str(table), "parameters": {"offset": 0}},
                       # slow and without feedthrough: its Integer/Boolean outputs go through the pending writes
                       "e": {"fmu": discrete_probe, "step": 0.02, "direct_feedthrough": False,
                             "parameters": {"offset": 100}}},
        "connections": [{"from": "d.steps", "to": "e.n_in", "delay": 0.04},
                        {"from": "d.parity", "to": "e.b_in", "delay": 0.04}],
        "record": {"variables": ["d.n_out", "d.b_out", "e.n_out", "e.b_out", "e.steps", "e.parity"]},
    }
    result, _ = assert_same(monkeypatch, scenario)
    assert result["d.n_out"][-1] == -3 and result["e.steps"][-1] > 5


@pytest.fixture(scope="module")
def misbehaving(fmu_cache):
    from orchestrator.fmi.build import build_fmu

    return str(build_fmu(ROOT / "tests" / "fmu_sources" / "misbehaving_fmu.py").path)


def test_an_fmu_failing_mid_block_keeps_the_rows_before_it(monkeypatch, misbehaving):
    scenario = {
        "stop_time": 1.0, "base_step": 0.01,
        "components": {"src": {"fmu": "SignalSource", "parameters": {"shape": "ramp", "amplitude": 1.0}},
                       "bad": {"fmu": misbehaving, "parameters": {"at": 0.37, "how": "raise"}}},
        "connections": [{"from": "src.y", "to": "bad.u[1]"}],
        "record": {"variables": ["bad.y[1]"]},
    }
    result, blocks = assert_same(monkeypatch, scenario)
    assert result.outcome.status == "failed" and result.outcome.component == "bad"
    assert "fmi2DoStep" in result.outcome.reason and result.summary["steps"] == 36
    assert len(result.rows) == 37 and blocks == [(0, 50)]  # the failure came in the middle of the first block


def test_an_exception_in_a_python_side_runner_mid_block_keeps_the_rows_before_it(monkeypatch, tmp_path,
                                                                                 probe_fmu):
    import orchestrator.engine.master as master_module

    table_step = master_module._table_step

    def interrupted_at_37(s, k, t):
        if k == 37:
            raise KeyboardInterrupt
        return table_step(s, k, t)

    monkeypatch.setattr(master_module, "_table_step", interrupted_at_37)
    (tmp_path / "probe_in.csv").write_text("time,u[1],u[2]\n0,0,1\n1,10,-1\n")
    scenario = {"stop_time": 1.0, "base_step": 0.01,
                "components": {"probe": {"fmu": str(probe_fmu), "inputs_from": str(tmp_path / "probe_in.csv")}},
                "record": {"variables": ["probe.y[1]", "probe.u[2]"]}}
    result, blocks = assert_same(monkeypatch, scenario)
    assert result.outcome.status == "interrupted" and result.summary["steps"] == 37
    assert len(result.rows) == 38 and blocks == [(0, 50)]


class StopAt:
    """An observer that asks the master to stop (as a signal handler does) when it sees step ``k``."""

    def __init__(self, k):
        self.k = k

    def start(self, master):
        pass

    def next_step(self, k):
        return self.k if k < self.k else None

    def observe(self, master, k):
        if k == self.k:
            master.request_stop("stopped", "asked to stop")

    def finish(self, master, outcome):
        pass


def test_request_stop(monkeypatch):
    result, _ = assert_same(monkeypatch, MULTI_RATE, observers=[StopAt(23)])
    assert result.outcome.status == "stopped" and result.summary["steps"] == 23


def test_the_python_kernel_path_still_runs_and_agrees(monkeypatch):
    assert_same(monkeypatch, MULTI_RATE, reference="python")


@pytest.mark.slow  # a server process of its own
def test_a_remote_component_is_called_back(monkeypatch, tmp_path):
    from tests.test_remote import Server, with_remote

    server = Server("AttitudeController", "--bind", "127.0.0.1:0")
    try:
        raw = yaml.safe_load(with_remote(HOVER.read_text(), "    fmu: AttitudeController", server.address))
        raw["record"]["variables"].append("inner.eta[1]")  # a feedthrough input: read from the served FMU
        path = tmp_path / "hover_remote.yaml"
        path.write_text(yaml.safe_dump(raw))
        result, _ = assert_same(monkeypatch, path, set={"stop_time": 0.1})
        assert np.array_equal(result["inner.eta[1]"][1:], result["plant.eta[1]"][1:])
    finally:
        server.stop()


def test_the_stepping_is_chosen_by_argument_or_environment(monkeypatch):
    from orchestrator.scenario.schema import load_scenario
    from orchestrator.scenario.system import resolve

    system = resolve(load_scenario(HOVER, ["stop_time=0.01", "implementation=native"]))
    monkeypatch.delenv("QCS_STEP_KERNEL", raising=False)
    assert Master(system).stepping == "block" and Master(system, stepping="per-step").stepping == "per-step"
    monkeypatch.setenv("QCS_STEP_KERNEL", "c-step")
    assert Master(system).stepping == "per-step" and Master(system).step_kernel == "c"
    monkeypatch.setenv("QCS_STEP_KERNEL", "python")
    assert Master(system).stepping == "per-step" and Master(system).step_kernel == "python"
    with pytest.raises(ValueError, match="block stepping needs the compiled step kernel"):
        Master(system, stepping="block")
    with pytest.raises(ValueError, match="stepping must be one of block, per-step"):
        Master(system, stepping="fast")


def test_a_kernel_built_from_another_layout_is_refused(monkeypatch):
    installed = fmu_module._fmi_step

    class OtherBuild:  # a compiled kernel whose BlockPlan has one field more
        @staticmethod
        def block_layout():
            unit, read, plan = installed.block_layout()
            return unit, read, (plan[0] + 8,) + plan[1:]

    fmu_module.check_block_layout()  # the installed one matches
    monkeypatch.setattr(fmu_module, "_fmi_step", OtherBuild)
    with pytest.raises(RuntimeError, match="block stepper's layout differs"):
        fmu_module.check_block_layout()
