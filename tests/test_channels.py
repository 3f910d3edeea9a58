"""Channel models on connections (orchestrator/engine/channel_models.py): time-varying delay, jitter, loss, rate
reduction, ordering, shared realisations, and what summary.json reports about them.

The source is a ramp y = t on a 10 ms grid, so the value a receiver holds names the sample it came from
(j = y / h): every property is checked on the sample indices the receiver actually got."""
from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest

import orchestrator
from orchestrator.errors import UserError
from orchestrator.scenario.schema import load_yaml_file

H = 0.01
ROOT = Path(__file__).resolve().parents[1]


def ramp_scenario(channel=None, delay=None, stop=4.0, seed=0, receivers=1, channels=None, algorithm=None):
    components = {"src": {"fmu": "SignalSource", "parameters": {"shape": "ramp", "amplitude": 1.0}}}
    connections, record = [], []
    for i in range(receivers):
        components[f"rx{i}"] = {"fmu": "GainSum", "parameters": {"nu": 1, "ny": 1, "K": [[1.0]]}}
        conn = {"from": "src.y", "to": f"rx{i}.u[1]"}
        ch = channel[i] if isinstance(channel, list) else channel
        if ch is not None:
            conn["channel"] = copy.deepcopy(ch)
        if delay is not None:
            conn["delay"] = delay
        connections.append(conn)
        record.append(f"rx{i}.u[1]")
    sc = {"stop_time": stop, "base_step": H, "seed": seed, "components": components, "connections": connections,
          "record": {"variables": record}}
    if channels:
        sc["channels"] = copy.deepcopy(channels)
    if algorithm:
        sc["algorithm"] = algorithm
    return sc


def samples(result, receiver=0):
    """time steps k and the sample index j each receiver held at t_k"""
    rows = result.rows
    k = np.rint(rows[:, 0] / H).astype(np.int64)
    j = np.rint(rows[:, 1 + receiver] / H).astype(np.int64)
    assert np.allclose(rows[:, 1 + receiver], j * H, atol=1e-9, rtol=0)  # the values are samples of the ramp
    return k, j


def run(sc):
    result = orchestrator.run(sc)
    assert result.outcome.status == "completed", result.outcome.reason
    return result


# ---------------------------------------------------------------------- time-varying delay
def test_constant_channel_equals_the_plain_delay_bit_for_bit():
    raw, _ = load_yaml_file(ROOT / "scenarios/validation/scalar_delay_stable.yaml")
    plain = run(copy.deepcopy(raw))
    for delay in (1.0, {"table": [[0.0, 1.0], [40.0, 1.0]], "interpolation": "linear"},
                  {"table": [[0.0, 1.0]]}):
        sc = copy.deepcopy(raw)
        conn = sc["connections"][1]
        conn["channel"] = {"delay": delay}
        del conn["delay"]
        linked = run(sc)
        assert np.array_equal(plain.rows, linked.rows), delay
        assert plain.summary["connections"][1]["delay_s"] == linked.summary["connections"][1]["delay_s"] == 1.0


@pytest.mark.parametrize("interpolation", ["hold", "linear"])
def test_table_delay_delivers_the_source_at_t_minus_d_of_t_on_the_grid(interpolation):
    table = [[0.0, 0.1], [1.0, 0.1], [2.0, 0.3], [3.0, 0.05], [3.5, 0.2]]  # falls and rises no faster than time
    result = run(ramp_scenario({"delay": {"table": table, "interpolation": interpolation}}))
    k, j = samples(result)
    times = [r[0] for r in table]
    newest = 0
    for kk, jj in zip(k, j):
        t = kk * H
        i = max(0, np.searchsorted(times, t, side="right") - 1)
        if interpolation == "hold" or i == len(table) - 1:
            d = table[i][1]
        else:
            (t0, d0), (t1, d1) = table[i], table[i + 1]
            d = d0 + (d1 - d0) * (t - t0) / (t1 - t0)
        # the newest sample at or before t - d(t); before the first one, the source's initial output (sample 0).
        # Where d jumps up (hold at t = 2 and 3.5) t - d(t) goes back: the receiver keeps the newer sample it has
        nominal = max(0, math.floor((t - d) / H + 1e-9))
        newest = max(newest, nominal)
        assert jj == newest, (t, d, jj, newest)
        if interpolation == "linear":
            assert jj == nominal  # d never grows faster than time: exactly src(t - d(t))


def test_sawtooth_delay_is_the_sampled_networks_hold():
    # d rises from 30 to 230 ms at the rate of time and drops back every 200 ms: the receiver holds the sample
    # taken at each period's start minus 30 ms, which is what a network sampling every 200 ms delivers
    # (on the base grid of 10 ms: off-grid sawtooth times are an error, tests/test_verdicts.py)
    result = run(ramp_scenario({"delay": {"sawtooth": {"low": 0.03, "high": 0.23}}}))
    k, j = samples(result)
    for kk, jj in zip(k, j):
        t = kk * H
        x = t / 0.2
        d = 0.03 + 0.2 * (x - math.floor(x + 1e-9))
        assert jj == max(0, math.floor((t - d) / H + 1e-9))
    late = k >= 30
    assert set(np.diff(j[late])) <= {0, 20}  # new samples only every 200 ms, 20 samples on
    link = result.summary["links"][0]
    assert link["delay_s"]["min"] == pytest.approx(0.03) and link["delay_s"]["max"] == pytest.approx(0.03)


def test_rate_reduction_delivers_every_kth_sample():
    result = run(ramp_scenario({"delay": 0.05, "every": 4}))
    k, j = samples(result)
    assert set(np.unique(j[k >= 5])) == set(range(0, 396, 4))
    assert np.all(j[k >= 5] == ((k[k >= 5] - 5) // 4) * 4)
    assert result.summary["links"][0]["packets_sent"] == 101  # rows 0, 4, ..., 400


# ---------------------------------------------------------------------- jitter, loss, ordering
def test_uniform_jitter_statistics_and_in_order_delivery():
    channel = {"delay": 0.2, "jitter": {"distribution": "uniform", "spread": 0.05}}
    result = run(ramp_scenario(channel, stop=400.0))
    k, j = samples(result)
    assert np.all(np.diff(j) >= 0)  # in order: a late sample never replaces a newer one
    link = result.summary["links"][0]
    # arrival = send + ceil((0.2 + U(-0.05, 0.05)) / h): 0.16 .. 0.25 s, ten grid values of equal weight
    assert link["delay_s"]["min"] == pytest.approx(0.16) and link["delay_s"]["max"] == pytest.approx(0.25)
    assert link["stale_discarded"] > 0.2 * link["packets_sent"]
    in_flight = link["packets_sent"] - link["packets_accepted"] - link["stale_discarded"]
    assert 0 <= in_flight <= 25  # sent in the last 0.25 s
    fresh = np.r_[False, np.diff(j) != 0]
    age = (k - j)[fresh]
    assert age.min() >= 16 and age.max() <= 25


def test_reordering_delivers_older_samples_after_newer_ones():
    channel = {"delay": 0.2, "jitter": {"distribution": "uniform", "spread": 0.05}, "order": "reorder"}
    result = run(ramp_scenario(channel, stop=100.0))
    k, j = samples(result)
    assert np.any(np.diff(j) < 0)
    assert result.summary["links"][0]["reordered"] > 0


def test_normal_jitter_is_truncated_to_the_declared_bounds():
    channel = {"delay": 0.05, "jitter": {"distribution": "normal", "sigma": 0.04}, "max_delay": 0.12,
               "order": "reorder"}
    result = run(ramp_scenario(channel, stop=200.0))
    delay = result.summary["links"][0]["delay_s"]
    assert delay["min"] >= 0.0 and delay["max"] == pytest.approx(0.12)  # redrawn within [0, max_delay]
    k, j = samples(result)
    fresh = np.r_[False, np.diff(j) != 0]
    assert (k - j)[fresh].max() <= 12


def test_normal_jitter_is_a_truncated_normal():
    from orchestrator.scenario.channels import Channel, ChannelModel, DelaySchedule, Jitter
    from orchestrator.engine.channel_models import Realisation
    jitter = Jitter("normal", sigma=0.01)
    channel = Channel("c", ChannelModel(DelaySchedule("constant", value=0.02), jitter), 0.05, seed=3, shared=False)
    realisation = Realisation(channel)
    draws = np.array([realisation.packet(p)[0] for p in range(20000)])
    assert abs(draws.std() - 0.01) < 0.0003 and abs(draws.mean()) < 0.0003  # before truncation: N(0, sigma)


def test_bernoulli_loss_rate_is_within_sampling_error():
    rate, n = 0.05, 40001
    result = run(ramp_scenario({"delay": 0.0, "loss": {"model": "bernoulli", "rate": rate}}, stop=(n - 1) * H))
    link = result.summary["links"][0]
    assert link["packets_sent"] == n
    assert abs(link["loss_rate"] - rate) < 4 * math.sqrt(rate * (1 - rate) / n)
    k, j = samples(result)
    held = k - j  # after a loss the receiver holds the last sample it got
    assert np.all(held >= 0) and (held > 0).sum() == link["packets_lost"]  # with no delay, a held step per loss


def test_gilbert_elliott_loss_rate_and_burst_length():
    n = 100001
    result = run(ramp_scenario({"loss": {"model": "gilbert_elliott", "rate": 0.05, "burst": 4}}, stop=(n - 1) * H))
    k, j = samples(result)
    held = np.r_[False, (k - j)[1:] > 0]  # a step where the newest sample was lost (delay 0)
    edges = np.flatnonzero(np.diff(np.r_[0, held.astype(int), 0]))
    bursts = edges[1::2] - edges[::2]
    assert abs(held.mean() - 0.05) < 0.01  # bursty: the sampling error is several times Bernoulli's
    assert abs(bursts.mean() - 4.0) < 0.4
    link = result.summary["links"][0]
    assert link["longest_loss_burst"] == bursts.max()
    assert result.summary["connections"][0]["channel"]["loss"]["mean_burst"] == pytest.approx(4.0)


def test_histogram_jitter_draws_the_empirical_values(tmp_path):
    (tmp_path / "delays.csv").write_text("extra_delay_s,weight\n0.0,3\n0.05,1\n")
    sc = ramp_scenario({"delay": 0.02, "jitter": {"distribution": "histogram", "file": "delays.csv"},
                        "order": "reorder"}, stop=200.0)
    path = tmp_path / "scenario.yaml"
    import yaml
    path.write_text(yaml.safe_dump(sc))
    result = orchestrator.run(path)
    link = result.summary["links"][0]
    assert link["delay_s"]["min"] == pytest.approx(0.02) and link["delay_s"]["max"] == pytest.approx(0.07)
    k, j = samples(result)
    fresh = np.r_[False, np.diff(j) != 0]
    assert set(np.unique((k - j)[fresh])) == {2, 7}
    from orchestrator.scenario.channels import Channel, ChannelModel, Jitter
    from orchestrator.engine.channel_models import Realisation
    channel = Channel("c", ChannelModel(jitter=Jitter("histogram", values=(0.0, 0.05), weights=(3, 1))), 0.05, 1,
                      False)
    realisation = Realisation(channel)
    draws = np.array([realisation.packet(p)[0] for p in range(40000)])
    assert abs((draws == 0.05).mean() - 0.25) < 4 * math.sqrt(0.25 * 0.75 / 40000)


def test_same_seed_same_realisation_other_seed_other_realisation():
    channel = {"delay": 0.1, "jitter": {"distribution": "uniform", "spread": 0.05},
               "loss": {"model": "bernoulli", "rate": 0.1}}
    a, b = run(ramp_scenario(channel, seed=7)), run(ramp_scenario(channel, seed=7))
    c = run(ramp_scenario(channel, seed=8))
    assert np.array_equal(a.rows, b.rows)
    assert not np.array_equal(a.rows, c.rows)


def test_connections_naming_one_channel_share_its_realisation():
    radio = {"delay": 0.1, "jitter": {"distribution": "uniform", "spread": 0.05},
             "loss": {"model": "gilbert_elliott", "rate": 0.1, "burst": 3}}
    shared = run(ramp_scenario(["radio", "radio"], receivers=2, channels={"radio": radio}, stop=50.0))
    assert np.array_equal(shared.rows[:, 1], shared.rows[:, 2])
    own = run(ramp_scenario([radio, radio], receivers=2, stop=50.0))  # inline: a channel each
    assert not np.array_equal(own.rows[:, 1], own.rows[:, 2])
    links = shared.summary["links"]
    assert [x["channel"] for x in links] == ["radio", "radio"] and links[0]["packets_lost"] == links[1]["packets_lost"]


def test_loss_draws_do_not_depend_on_the_jitter():
    # jitter and loss have their own streams: changing the jitter leaves which packets are lost alone
    base = {"delay": 0.1, "loss": {"model": "bernoulli", "rate": 0.2}}
    a = run(ramp_scenario(base, stop=20.0)).summary["links"][0]
    b = run(ramp_scenario({**base, "jitter": {"distribution": "uniform", "spread": 0.05}}, stop=20.0))
    assert b.summary["links"][0]["packets_lost"] == a["packets_lost"]


def test_jacobi_reads_the_link_a_step_earlier_for_a_feedthrough_input():
    gs = run(ramp_scenario({"delay": 0.05}))
    jac = run(ramp_scenario({"delay": 0.05}, algorithm="jacobi"))
    k, j_gs = samples(gs)
    _, j_jac = samples(jac)
    assert np.all(j_gs[k >= 6] == k[k >= 6] - 5)
    assert np.all(j_jac[k >= 6] == k[k >= 6] - 6)  # the feedthrough input's one step of Jacobi lag, as plain


# ---------------------------------------------------------------------- errors
@pytest.mark.parametrize("connection_extra, channels, message", [
    ({"delay": 0.1, "channel": {"delay": 0.1}}, None, "takes its delay from the channel"),
    ({"channel": "radoi"}, {"radio": {"delay": 0.1}}, "did you mean 'radio'"),
    ({"channel": {"jitter": {"distribution": "normal", "sigma": 0.01}}}, None, "declare max_delay"),
    ({"channel": {"delay": 0.2, "max_delay": 0.1}}, None, "max_delay 0.1 s is below"),
    ({"channel": {"delay": 0.01, "jitter": {"distribution": "uniform", "spread": 0.05}}}, None,
     "arrive before it was sent"),
    ({"channel": {"loss": {"model": "gilbert_elliott", "rate": 0.05}}}, None, "needs either rate and burst"),
    ({"channel": {"loss": {"model": "bernoulli", "rate": 0.1, "burst": 3}}}, None, "apply to model gilbert_elliott"),
    ({"channel": {"jitter": {"distribution": "uniform", "sigma": 0.1}}}, None, "needs spread"),
    ({"channel": {"delay": {"table": [[1.0, 0.1], [0.5, 0.2]]}}}, None, "does not increase"),
    ({"channel": {"delay": {"sawtooth": {"low": 0.2, "high": 0.1}}}}, None, "must be above low"),
    ({"channel": {"lost": 0.1}}, None, "did you mean 'loss'"),
])
def test_bad_channels_are_clear_errors(tmp_path, connection_extra, channels, message):
    sc = ramp_scenario()
    sc["connections"][0].update(connection_extra)
    if channels:
        sc["channels"] = channels
    path = tmp_path / "bad.yaml"
    import yaml
    path.write_text(yaml.safe_dump(sc))
    with pytest.raises(UserError) as info:
        orchestrator.run(path)
    text = str(info.value)
    assert message in text and "bad.yaml" in text


def test_a_declared_channel_no_connection_uses_is_an_error():
    sc = ramp_scenario(channels={"radio": {"delay": 0.1}})
    with pytest.raises(UserError, match="no connection names it"):
        orchestrator.run(sc)


def test_connections_sharing_a_channel_must_send_on_one_grid():
    sc = ramp_scenario(["radio", "radio"], receivers=2, channels={"radio": {"delay": 0.1}})
    sc["components"]["slow"] = {"fmu": "SignalSource", "step": 0.02, "parameters": {"shape": "ramp"}}
    sc["connections"][1]["from"] = "slow.y"
    with pytest.raises(UserError, match="same grid"):
        orchestrator.run(sc)


def test_export_refuses_a_channel_model(tmp_path):
    import subprocess
    import sys

    import yaml
    sc = ramp_scenario({"delay": 0.1, "loss": {"model": "bernoulli", "rate": 0.1}})
    path = tmp_path / "lossy.yaml"
    path.write_text(yaml.safe_dump(sc))
    proc = subprocess.run([str(Path(sys.executable).with_name("orchestrator")), "export", str(path), str(tmp_path / "x.ssp"),
                           "--format", "ssp"], capture_output=True, text=True)
    assert proc.returncode == 2 and "cannot be exported" in proc.stderr and "Traceback" not in proc.stderr


def test_set_changes_a_key_of_a_named_channel():
    sc = ramp_scenario(["radio"], channels={"radio": {"delay": 0.1}})
    result = orchestrator.run(sc, set=["channels.radio.loss.rate=0.5", "channels.radio.loss.model=bernoulli"])
    assert result.summary["connections"][0]["channel"]["loss"] == {"model": "bernoulli", "rate": 0.5}
    with pytest.raises(UserError, match="no channel 'radi'.*did you mean 'radio'"):
        orchestrator.run(sc, set=["channels.radi.delay=0.2"])


# ---------------------------------------------------------------------- found in review
def test_a_link_event_changes_loss_from_the_next_packet_on():
    sc = ramp_scenario({"delay": 0.05, "jitter": {"distribution": "uniform", "spread": 0.01},
                        "loss": {"model": "bernoulli", "rate": 0.0}})
    sc["events"] = [{"at": 1.0, "link": {"connection": 0, "loss": {"model": "bernoulli", "rate": 0.99}}}]
    link = run(sc).summary["links"][0]
    after = link["packets_sent"] - 101  # packets 0 .. 100 were sent before the change, at rows 0 .. 100
    assert link["packets_lost"] >= 0.95 * after and link["packets_lost"] <= after


def test_a_link_event_changes_the_rate():
    sc = ramp_scenario(delay=0.05)
    sc["events"] = [{"at": 1.0, "link": {"connection": 0, "every": 4}}]
    k, j = samples(run(sc))
    late = k >= 110
    assert np.all(j[late] % 4 == 0) and len(np.unique(j[late])) == len(j[late]) // 4 + (len(j[late]) % 4 > 0)


def test_connections_sharing_a_channel_share_truncated_normal_jitter_too():
    radio = {"delay": 0.05, "jitter": {"distribution": "normal", "sigma": 0.05}, "max_delay": 0.1, "order": "reorder"}
    shared = run(ramp_scenario(["radio", "radio"], receivers=2, channels={"radio": radio}))
    assert np.array_equal(shared.rows[:, 1], shared.rows[:, 2])


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_constant_channels_equal_plain_delays_with_initial_values_and_slow_components(algorithm):
    # a zero delay with an initial value (which a plain connection ignores), and a source slower than the base
    # step that publishes a step late (feedthrough), delayed with an initial value
    def chain(channel: bool):
        sc = ramp_scenario(delay=None, algorithm=algorithm)
        sc["components"]["mid"] = {"fmu": "GainSum", "step": 0.02, "parameters": {"nu": 1, "ny": 1, "K": [[1.0]]}}
        sc["connections"] = [{"from": "src.y", "to": "mid.u[1]", "initial": 5.0},
                             {"from": "mid.y[1]", "to": "rx0.u[1]", "initial": 5.0}]
        for conn, delay in zip(sc["connections"], (0.0, 0.04)):
            if channel:
                conn["channel"] = {"delay": delay}
            else:
                conn["delay"] = delay
        return run(sc)
    assert np.array_equal(chain(False).rows, chain(True).rows)


def test_a_time_varying_delay_with_jitter_rounds_the_nominal_arrival_then_the_jitter():
    result = run(ramp_scenario({"delay": {"table": [[0.0, 0.05]]}, "jitter": {"distribution": "uniform",
                                                                            "spread": 0.004}}, stop=20.0))
    delay = result.summary["links"][0]["delay_s"]
    assert delay["min"] == pytest.approx(0.05) and delay["max"] == pytest.approx(0.06)
    constant = run(ramp_scenario({"delay": 0.05, "jitter": {"distribution": "uniform", "spread": 0.004}}, stop=20.0))
    delay = constant.summary["links"][0]["delay_s"]  # rounded once: 0.046 .. 0.054 s up to the grid
    assert delay["min"] == pytest.approx(0.05) and delay["max"] == pytest.approx(0.06)
