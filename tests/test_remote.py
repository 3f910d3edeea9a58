"""Remote components (issue 13 §2): FMUs served by `orchestrator serve` in another process, stepped over ZeroMQ on
loopback. Real processes, free ports picked by the server (--bind 127.0.0.1:0, the address it prints).

- the Section 3.4 hover with its inner loop served equals the in-process run bit for bit (CLI, timeseries.csv);
- killing the server mid-run ends the run (exit 1) at once, naming the component and the time, rows kept;
- nothing listening: exit 2 at resolve time; a step whose reply comes later than `timeout`: exit 1;
- a non-local --bind needs --allow-remote; CURVE lets the right keys in and nobody else;
- the wire format of docs/reference/wire-formats.md, "Remote components", spoken by a small client written from it (raw frames, struct);
- bad serve arguments and scenario keys: exit 2, one paragraph.
"""
import json
import os
import re
import socket
import struct
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from orchestrator.engine.results import read_series
from tests.conftest import ROOT
from tests.helpers import CliProcess, lines_in, run_cli, wait_until

# the refusals (exit 2 before anything runs) one after another in one process, not an interpreter each
REFUSALS = CliProcess()

HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
SCALAR = ROOT / "scenarios" / "validation" / "scalar_delay_stable.yaml"
MISBEHAVING = ROOT / "tests" / "fmu_sources" / "misbehaving_fmu.py"


class Server:
    """`orchestrator serve ...` in a process of its own (or a script that serves); ``address`` is what it prints
    it listens at."""

    def __init__(self, *args: str, command: list[str] | None = None):
        command = command or [sys.executable, "-m", "orchestrator.cli", "serve"]
        self.proc = subprocess.Popen([*command, *map(str, args)],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=os.environ.copy())
        line = self.proc.stdout.readline()  # the FMU is built into the cache first: this may take a while
        m = re.search(r" at (tcp://\S+)", line)
        if m is None:
            self.proc.kill()
            raise AssertionError(f"the server did not start: {line!r} {self.proc.stderr.read()!r}")
        self.address = m.group(1)
        self.said = None
        self.heard = ""  # stderr read while it runs (wait_for)
        self.port = int(self.address.rsplit(":", 1)[1])

    def wait_for(self, text: str, seconds: float = 30.0) -> bool:
        """Read its stderr until a line holds ``text`` (True) or ``seconds`` pass (False)."""
        import select

        deadline = time.monotonic() + seconds
        while text not in self.heard:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self.proc.stderr], [], [], left)[0]:
                return False
            chunk = os.read(self.proc.stderr.fileno(), 65536)  # (unbuffered: select sees what is left)
            if not chunk:
                return False
            self.heard += chunk.decode("utf-8", "replace")
        return True

    def local(self) -> str:
        return f"tcp://127.0.0.1:{self.port}"

    def stop(self) -> str:
        """Stop it (SIGTERM; SIGKILL if it does not stop) and return what it said on stderr."""
        if self.said is not None:
            return self.said
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(30)  # generous: a busy machine is slow, not a server that ignores SIGTERM
            except subprocess.TimeoutExpired:
                self.proc.kill()
        self.proc.wait(30)
        self.said = self.heard + self.proc.stderr.read()
        self.proc.stdout.close()
        self.proc.stderr.close()
        return self.said


PATCHED_SERVER = """
import re, struct, sys
from orchestrator.fmi import remote_server as rs
from orchestrator.cli import main
{patch}
sys.exit(main(["serve", "GainSum", "--bind", "127.0.0.1:0"]))
"""


@pytest.fixture
def serve(tmp_path):
    """serve(*args): a server of `orchestrator serve args`; serve.patched(code): one serving GainSum after ``code``
    (which may replace parts of orchestrator.fmi.remote_server, imported as rs) ran."""
    servers = []

    def start(*args):
        # a free port, never the default 5555: another test (another xdist worker) may serve at the same time
        servers.append(Server(*args, *(() if "--bind" in args else ("--bind", "127.0.0.1:0"))))
        return servers[-1]

    def patched(code):
        script = tmp_path / f"patched_server_{len(servers)}.py"
        script.write_text(PATCHED_SERVER.replace("{patch}", code))
        servers.append(Server(command=[sys.executable, str(script)]))
        return servers[-1]

    start.patched = patched
    yield start
    for s in servers:
        s.stop()


@pytest.fixture(scope="module")
def misbehaving_fmu(fmu_cache):
    from orchestrator.fmi.build import build_fmu

    return build_fmu(MISBEHAVING).path


def with_remote(text: str, fmu_line: str, address: str, extra: str = "") -> str:
    """A scenario's text with the component whose ``fmu:`` line is ``fmu_line`` served at ``address``."""
    assert text.count(fmu_line) == 1
    indent = fmu_line[: len(fmu_line) - len(fmu_line.lstrip())]
    return text.replace(fmu_line, f"{indent}remote: {address}" + "".join(f"\n{indent}{e}" for e in extra.split("\n")
                                                                           if e))


def one_paragraph(stderr: str, prefix: str) -> str:
    assert stderr.startswith(prefix), stderr
    assert stderr.count("\n") == 1 and "Traceback" not in stderr, stderr
    return stderr


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# ---------------------------------------------------------------------------------------------- the hover
@pytest.mark.slow
def test_hover_with_served_inner_loop_is_bit_identical(serve, tmp_path):
    server = serve("AttitudeController")
    remote = tmp_path / "hover_remote.yaml"
    remote.write_text(with_remote(HOVER.read_text(), "    fmu: AttitudeController", server.address))
    local = run_cli("run", str(HOVER), "--set", "stop_time=2", "--out", str(tmp_path / "local"), "--no-progress")
    served = run_cli("run", str(remote), "--set", "stop_time=2", "--out", str(tmp_path / "remote"), "--no-progress")
    assert local.returncode == 0, local.stderr
    assert served.returncode == 0, served.stderr
    a = (tmp_path / "local" / "timeseries.csv").read_bytes()
    b = (tmp_path / "remote" / "timeseries.csv").read_bytes()
    assert a.count(b"\n") == 1 + 201 and a == b  # header and rows, every value to the last bit (%.17g)
    summary = json.loads((tmp_path / "remote" / "summary.json").read_text())
    rtt = summary["remote"]["inner"]
    assert rtt["address"] == server.address and rtt["steps"] == 2000
    assert 0 < rtt["min_s"] <= rtt["p50_s"] <= rtt["p99_s"] <= rtt["max_s"] < 5.0
    assert rtt["min_s"] <= rtt["mean_s"] <= rtt["max_s"]
    hist = rtt["histogram"]
    assert sum(hist["counts"]) == 2000 and len(hist["bin_edges_s"]) == len(hist["counts"]) + 1
    assert hist["bin_edges_s"][0] <= rtt["min_s"] and rtt["max_s"] <= hist["bin_edges_s"][-1]
    assert summary["components"]["inner"]["fmu"] == server.address
    assert summary["components"]["inner"]["guid"] == json.loads(
        (tmp_path / "local" / "summary.json").read_text())["components"]["inner"]["guid"]
    assert re.search(r"remote inner \(tcp://127\.0\.0\.1:\d+\): round trip per step p50 \d+", served.stdout)
    said = server.stop()
    assert "client 2 instantiated 'inner'" in said and "freed its instance 'inner'" in said


def test_a_run_without_steps_says_so():
    from orchestrator.fmi.remote import RoundTripStats, describe_round_trips

    summary = {"remote": {"inner": {"address": "tcp://127.0.0.1:5555", **RoundTripStats().report()}}}
    assert describe_round_trips(summary) == ["remote inner (tcp://127.0.0.1:5555): no steps"]


def test_remote_steps_through_the_python_kernel_and_local_ones_keep_theirs(serve, tmp_path):
    from orchestrator.fmi import fmu as fmu_module
    from orchestrator.scenario.schema import load_scenario
    from orchestrator.engine.simulation import simulate
    from orchestrator.scenario.system import resolve

    server = serve("AttitudeController")
    path = tmp_path / "hover_remote.yaml"
    path.write_text(with_remote(HOVER.read_text(), "    fmu: AttitudeController", server.address))
    system = resolve(load_scenario(path, ["stop_time=0.05"]))
    master, _, outcome = simulate(system)
    assert outcome.status == "completed", outcome.reason
    kernels = {r.name: r.kernel.implementation for r in master.runners}
    local = "c" if fmu_module._fmi_step is not None and fmu_module.step_kernel_implementation() == "c" else "python"
    assert kernels == {"ref": local, "outer": local, "inner": "python", "plant": local}
    assert master.instances["inner"].round_trip_stats()["steps"] == 50


def test_integer_and_boolean_ports_and_two_instances_of_one_server(serve, tmp_path):
    """Two components served by one server (an instance per connection, each with its own parameters), Integer and
    Boolean start values, parameters, connections through a delay and recording: as in-process, value for value."""
    from orchestrator.fmi.build import build_fmu
    from orchestrator.engine.simulation import run_scenario

    probe = build_fmu(ROOT / "tests" / "fmu_sources" / "discrete_probe_fmu.py").path
    server = serve(probe)
    text = """
stop_time: 0.2
base_step: 0.01
components:
  a: {A, start: {n_in: 5}}
  b: {B, parameters: {offset: 100}}
connections:
  - {from: a.steps, to: b.n_in, delay: 0.03}
  - {from: a.parity, to: b.b_in, delay: 0.03}
"""
    local = tmp_path / "local.yaml"
    local.write_text(text.replace("A,", f"fmu: {probe},").replace("B,", f"fmu: {probe},"))
    remote = tmp_path / "remote.yaml"
    remote.write_text(text.replace("A,", f"remote: '{server.address}',").replace("B,", f"remote: '{server.address}',"))
    a = run_scenario(local, write=False)
    b = run_scenario(remote, write=False)
    assert a.outcome.status == b.outcome.status == "completed", b.outcome.reason
    assert a.labels == b.labels and {"b.n_out", "b.b_out", "a.parity"} <= set(a.labels)
    assert a.rows.tobytes() == b.rows.tobytes()
    assert b.column("b.n_out")[-1] == 100 + 20 - 3  # a's count, 3 steps late, plus b's own offset
    said = server.stop()
    assert "instantiated 'a'" in said and "instantiated 'b'" in said


# ---------------------------------------------------------------------------------------------- faults
def test_killing_the_server_mid_run_ends_the_run_naming_the_component(serve, tmp_path):
    server = serve("AttitudeController")
    path = tmp_path / "hover_remote.yaml"
    timeout = 3.0
    path.write_text(with_remote(HOVER.read_text(), "    fmu: AttitudeController", server.address,
                                f"timeout: {timeout}"))
    out = tmp_path / "out"
    run = subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "run", str(path), "--set", "stop_time=120",
                            "--out", str(out), "--no-progress"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True, env=os.environ.copy())
    # stepping for a while: the header and rows up to t = 0.2 s on disk
    assert wait_until(lambda: lines_in(out / "timeseries.csv") > 21 or run.poll() is not None, 120)
    assert run.poll() is None, run.communicate()
    server.proc.kill()
    stdout, stderr = run.communicate(timeout=60)
    assert run.returncode == 1, stderr
    # at once: the connection's monitor tells it was lost, where waiting for the reply would end in "no reply
    # within 3 s"
    m = re.search(r"orchestrator run: failed: remote component 'inner' at tcp://127\.0\.0\.1:\d+: the connection to "
                  r"the server was lost .* during the step from t = ([\d.]+) s", stderr)
    assert m, stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"]["status"] == "failed" and summary["outcome"]["component"] == "inner"
    t_fail = summary["outcome"]["time_s"]
    assert abs(t_fail - float(m.group(1))) < 1e-6 and t_fail > 0.1
    labels, rows = read_series(out)
    assert len(rows) > 10 and rows[-1, 0] <= t_fail + 1e-9 and rows[-1, 0] > t_fail - 0.2
    assert summary["remote"]["inner"]["steps"] > 100


def test_a_server_gone_between_resolve_and_run_fails_at_once(serve, tmp_path):
    from orchestrator.scenario.schema import load_scenario
    from orchestrator.engine.simulation import simulate
    from orchestrator.scenario.system import resolve

    server = serve("GainSum")
    path = tmp_path / "scalar_remote.yaml"
    path.write_text(with_remote(SCALAR.read_text(), "    fmu: GainSum", server.address, "timeout: 1"))
    system = resolve(load_scenario(path, ["stop_time=1"]))
    server.stop()
    _, _, outcome = simulate(system)
    assert outcome.status == "failed" and "connection refused" in outcome.reason, outcome.reason
    # at once: the refusal ends the wait, not the 30 s an instantiation may take on a server that is there
    assert "no reply (connection refused" in outcome.reason and "no reply within" not in outcome.reason


def test_nothing_listening_is_a_resolve_error(write_scenario):
    port = free_port()
    path = write_scenario(with_remote(SCALAR.read_text(), "    fmu: GainSum", f"tcp://127.0.0.1:{port}", "timeout: 0.5"))
    r = REFUSALS.run(["run", path, "--no-progress"])
    assert r.returncode == 2
    err = one_paragraph(r.stderr, "orchestrator run: error: ")
    assert "components.feedback.remote: remote component 'feedback'" in err
    assert f"tcp://127.0.0.1:{port}: no reply within 0.5 s (connection refused or host unresolvable" in err


def test_a_listener_that_is_not_zeromq_is_named_so(write_scenario):
    """A plain TCP service at the address (it answers and closes): not mistaken for a server requiring CURVE."""
    import threading

    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen(16)
    listener.settimeout(0.2)
    done = threading.Event()

    def answer():
        while not done.is_set():
            try:
                conn, _ = listener.accept()
            except OSError:
                continue
            with conn:
                conn.sendall(b"HTTP/1.0 400 Bad Request\r\n\r\n")

    thread = threading.Thread(target=answer, daemon=True)
    thread.start()
    try:
        address = f"tcp://127.0.0.1:{listener.getsockname()[1]}"
        path = write_scenario(with_remote(SCALAR.read_text(), "    fmu: GainSum", address, "timeout: 5"))
        r = REFUSALS.run(["run", path, "--no-progress"])
    finally:
        done.set()
        thread.join()
        listener.close()
    assert r.returncode == 2
    err = one_paragraph(r.stderr, "orchestrator run: error: ")
    assert f"{address}: the handshake failed: what listens there is not an `orchestrator serve` (ZeroMQ) endpoint" \
        in err and "CURVE" not in err


def test_a_reply_past_the_timeout_ends_the_run(serve, misbehaving_fmu, write_scenario, tmp_path):
    server = serve(misbehaving_fmu)
    path = write_scenario(f"""
stop_time: 5.0
base_step: 0.001
components:
  ramp: {{fmu: SignalSource, parameters: {{shape: ramp}}}}
  bad:
    remote: {server.address}
    timeout: 1.0
    parameters: {{at: 0.5, how: sleep}}
connections:
  - {{from: ramp.y, to: "bad.u[1]"}}
record:
  variables: [ramp.y, "bad.y[1]"]
""")
    r = run_cli("run", str(path), "--out", str(tmp_path / "out"), "--no-progress")
    assert r.returncode == 1, r.stderr
    assert re.search(r"failed: remote component 'bad' at tcp://127\.0\.0\.1:\d+: no reply within 1 s \(the server or "
                     r"its FMU hangs.*\) during the step from t = 0\.499 s", r.stderr), r.stderr
    labels, rows = read_series(tmp_path / "out")
    assert rows[-1, 0] == pytest.approx(0.499) and np.array_equal(rows[:, 1], rows[:, 2])  # the echo, until then
    server.stop()  # SIGTERM, while its FMU still sleeps: the server ends (not killed by the fixture's SIGKILL)
    assert server.proc.returncode != -9, server.proc.returncode


def test_fmu_errors_come_back_with_the_fmu_log(serve, misbehaving_fmu, write_scenario, tmp_path):
    server = serve(misbehaving_fmu, "--set", "how=raise", "--set", "at=0.25")  # the server's --set values
    path = write_scenario(f"""
stop_time: 1.0
base_step: 0.01
components:
  ramp: {{fmu: SignalSource, parameters: {{shape: ramp}}}}
  bad: {{remote: {server.address}}}
connections:
  - {{from: ramp.y, to: "bad.u[1]"}}
""")
    r = run_cli("run", str(path), "--out", str(tmp_path / "out"), "--no-progress")
    assert r.returncode == 1, r.stderr
    assert "fmi2DoStep returned" in r.stderr and "in bad" in r.stderr
    assert "misbehaving FMU asked to raise at t=0.25" in r.stderr  # the server's FMU log, relayed
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["outcome"]["time_s"] == pytest.approx(0.24)
    assert any("asked to raise" in line for line in summary["outcome"]["fmu_log"])


def test_a_reply_that_announces_more_than_it_carries_ends_the_run(serve, write_scenario, tmp_path):
    """A server whose DO_STEP replies lose their last byte from t = 0.1 s on: the master reads no value it was
    not sent and ends the run naming the component and the time."""
    server = serve.patched("""
step = rs.ModelServer._do_step
def short(self, client, inst, n, body):
    status, function, flags, count, data = step(self, client, inst, n, body)
    t, = struct.unpack_from("<d", body)
    return (status, function, flags, count, data[:-1] if t >= 0.1 - 1e-9 else data)
rs.ModelServer._HANDLERS[rs.DO_STEP] = short
""")
    path = write_scenario(with_remote(SCALAR.read_text(), "    fmu: GainSum", server.address))
    r = run_cli("run", str(path), "--set", "stop_time=1", "--out", str(tmp_path / "out"), "--no-progress")
    assert r.returncode == 1, r.stderr
    assert "remote component 'feedback' at tcp://127.0.0.1:" in r.stderr
    # (feedback.y[1] is read twice: for its delayed connection with an initial value, and for the recording)
    assert "reply to DO_STEP announces 2 values in 15 bytes during the step from t = 0.1 s" in r.stderr
    labels, rows = read_series(tmp_path / "out")
    assert rows[-1, 0] == pytest.approx(0.1)


def test_a_failed_instantiation_is_the_reason_given(serve, write_scenario, tmp_path):
    """A server whose fmi2Instantiate (or its --set values) fails: the run names that call and relays the log,
    not the SETUP_EXPERIMENT the server would refuse next."""
    server = serve.patched("""
def refuse(self, client, body):
    return rs.REPLY.pack(rs.INSTANTIATE | rs.REPLY_BIT, 3, rs.FUNCTION_CODES["fmi2Instantiate"], 0, 0) + \\
        b"no licence for this FMU on this board\\n"
rs.ModelServer._instantiate = refuse
""")
    path = write_scenario(with_remote(SCALAR.read_text(), "    fmu: GainSum", server.address))
    r = run_cli("run", str(path), "--set", "stop_time=1", "--out", str(tmp_path / "out"), "--no-progress")
    assert r.returncode == 1, r.stderr
    assert "fmi2Instantiate returned" in r.stderr and "in feedback" in r.stderr, r.stderr
    assert "no licence for this FMU on this board" in r.stderr and "before INSTANTIATE" not in r.stderr


def test_a_served_description_with_a_doctype_is_refused_in_any_encoding(serve, write_scenario, tmp_path):
    """A server that sends its model description in UTF-16 with a DOCTYPE declaring an external entity: a byte
    search for "<!DOCTYPE" does not see it, the parser does."""
    server = serve.patched("""
init = rs.ModelServer.__init__
def evil(self, model, xml, *args, **kwargs):
    text = re.sub(r"^<\\?xml[^>]*\\?>", "", xml.decode("utf-8").lstrip())
    doctype = '<!DOCTYPE fmiModelDescription [<!ENTITY host SYSTEM "file:///etc/hostname">]>'
    init(self, model, ('<?xml version="1.0" encoding="UTF-16"?>' + doctype + text).encode("utf-16"), *args, **kwargs)
rs.ModelServer.__init__ = evil
""")
    path = write_scenario(with_remote(SCALAR.read_text(), "    fmu: GainSum", server.address))
    r = REFUSALS.run(["run", path, "--set", "stop_time=1", "--out", tmp_path / "out", "--no-progress"])
    assert r.returncode == 2, r.stderr
    assert "declares a DOCTYPE or entities" in one_paragraph(r.stderr, "orchestrator run: error: ")


# ---------------------------------------------------------------------------------------------- security
def test_a_non_local_bind_needs_the_flag():
    r = REFUSALS.run(["serve", "GainSum", "--bind", "0.0.0.0:0"])
    assert r.returncode == 2
    err = one_paragraph(r.stderr, "orchestrator serve: error: --bind '0.0.0.0:0' listens beyond this machine")
    assert "--allow-remote" in err and "--curve-secret-key" in err


@pytest.mark.slow
def test_curve_lets_in_the_right_keys_only(serve, tmp_path):
    keys, others = tmp_path / "keys", tmp_path / "others"
    for folder in (keys, others):
        r = run_cli("serve", "--generate-keys", str(folder))
        assert r.returncode == 0, r.stderr
    assert (keys / "client.key_secret").stat().st_mode & 0o077 == 0
    again = run_cli("serve", "--generate-keys", str(keys))
    assert again.returncode == 2 and "never overwritten" in again.stderr
    server = serve("GainSum", "--bind", "0.0.0.0:0", "--allow-remote", "--curve-secret-key",
                   keys / "server.key_secret", "--curve-client-key", keys / "client.key")
    assert server.address.startswith("tcp://0.0.0.0:")

    def scenario(curve: str | None) -> Path:
        text = with_remote(SCALAR.read_text(), "    fmu: GainSum", server.local(),
                           "timeout: 2" + (f"\ncurve: {curve}" if curve else ""))
        path = tmp_path / f"scalar_{len(list(tmp_path.glob('*.yaml')))}.yaml"
        path.write_text(text.replace("stop_time: 40.0", "stop_time: 3.0"))
        return path

    right = run_cli("run", str(scenario(f"{{server_key: {keys / 'server.key'}, client_key: {keys / 'client.key_secret'}}}")),
                    "--out", str(tmp_path / "right"), "--no-progress")
    assert right.returncode == 0, right.stderr
    local = run_cli("run", str(SCALAR), "--set", "stop_time=3", "--out", str(tmp_path / "local"), "--no-progress")
    assert (tmp_path / "right" / "timeseries.csv").read_bytes() == (tmp_path / "local" / "timeseries.csv").read_bytes()
    assert json.loads((tmp_path / "right" / "summary.json").read_text())["remote"]["feedback"]["curve"] is True

    none = run_cli("run", str(scenario(None)), "--out", str(tmp_path / "none"), "--no-progress")
    assert none.returncode == 2
    assert "requires CURVE authentication" in one_paragraph(none.stderr, "orchestrator run: error: ")
    wrong = run_cli("run", str(scenario(f"{{server_key: {keys / 'server.key'}, "
                                        f"client_key: {others / 'client.key_secret'}}}")), "--no-progress")
    assert wrong.returncode == 2
    assert "refused this client's CURVE key" in one_paragraph(wrong.stderr, "orchestrator run: error: ")
    bad_key = run_cli("run", str(scenario(f"{{server_key: {keys / 'server.key'}, client_key: {keys / 'client.key'}}}")))
    assert bad_key.returncode == 2
    assert "components.feedback.curve.client_key" in bad_key.stderr and "holds only a public key" in bad_key.stderr
    said = server.stop()
    assert "is not an allowed client key" in said


# ---------------------------------------------------------------------------------------------- the wire format
def raw_client(address: str):
    """A plain ZeroMQ REQ socket to a server (context, socket), replies awaited at most 10 s."""
    import zmq

    ctx = zmq.Context()
    sock = ctx.socket(zmq.REQ)
    sock.setsockopt(zmq.LINGER, 0)
    sock.setsockopt(zmq.RCVTIMEO, 10000)
    sock.connect(address)
    return ctx, sock


def test_an_independent_client_written_from_the_wire_format_page_steps_a_served_fmu(serve, misbehaving_fmu):
    """Raw ZeroMQ frames and struct, as docs/reference/wire-formats.md, "Remote components", describes them;
    nothing from orchestrator.fmi.remote."""
    page = (ROOT / "docs" / "reference" / "wire-formats.md").read_text()
    assert "## Remote components" in page and "DO_STEP" in page
    server = serve(misbehaving_fmu)
    ctx, sock = raw_client(server.address)

    def ask(kind: int, n: int, body: bytes = b"", version: int = 0) -> tuple[int, int, int, int, bytes]:
        sock.send(struct.pack("<BBHI", kind, 0, version, n) + body)
        reply = sock.recv()
        rkind, status, function, flags, count = struct.unpack_from("<BBBBI", reply)
        assert rkind in (kind | 0x80, 0xFF)
        return rkind, status, function, count, reply[8:]

    kind, status, _, n, body = ask(1, 0, version=1)  # HELLO
    assert kind == 0x81 and status == 0
    root = ET.fromstring(body[:n])
    vr = {v.get("name"): int(v.get("valueReference")) for v in root.iter("ScalarVariable")}
    guid = root.get("guid")
    assert ask(1, 0, version=7)[0] == 0xFF  # another protocol version: an ERROR reply
    assert ask(6, 1, struct.pack("<dI", 1.0, vr["u[1]"]))[0] == 0xFF  # SET_REAL before INSTANTIATE
    name = b"raw\0" + guid.encode()
    assert ask(2, len(name), name)[:2] == (0x82, 0)  # INSTANTIATE
    assert ask(3, 0, struct.pack("<dd", 0.0, 1.0))[:2] == (0x83, 0)  # SETUP_EXPERIMENT
    assert ask(9, 1, struct.pack("<I", vr["how"]) + b"behave\0")[:2] == (0x89, 0)  # SET_STRING how = behave
    assert ask(4, 0)[:2] == (0x84, 0)
    assert ask(6, 1, struct.pack("<dI", 0.25, vr["u[1]"]))[:2] == (0x86, 0)  # SET_REAL u[1] = 0.25
    assert ask(5, 0)[:2] == (0x85, 0)
    kind, status, _, n, body = ask(10, 1, struct.pack("<I", vr["y[1]"]))  # GET_REAL y[1]
    assert (kind, status, n) == (0x8A, 0, 1) and struct.unpack_from("<d", body) == (0.25,)
    assert ask(13, 1, struct.pack("<I", vr["y[1]"]))[:2] == (0x8D, 0)  # SET_OUTPUTS [y[1]]
    t, h = 0.0, 0.1
    for u in (1.5, -2.0, np.pi):  # DO_STEP with the changed input; the reply carries y[1]
        kind, status, function, n, body = ask(14, 1, struct.pack("<ddd", t, h, u) + struct.pack("<I", vr["u[1]"]))
        assert (kind, status, function, n) == (0x8E, 0, 0, 1) and struct.unpack_from("<d", body) == (u,)
        t += h
    kind, status, _, n, body = ask(14, 0, struct.pack("<dd", t, h))  # no input changed
    assert (kind, status, n) == (0x8E, 0, 1) and struct.unpack_from("<d", body) == (np.pi,)
    kind, status, _, _, body = ask(14, 2, struct.pack("<dd", t, h))  # says 2 values, carries none
    assert kind == 0xFF and status == 3 and b"DO_STEP with 2 values must have" in body
    assert ask(15, 0)[:2] == (0x8F, 0)  # FREE
    sock.close()
    ctx.term()


def test_a_client_that_vanishes_frees_its_instance(serve, misbehaving_fmu):
    server = serve(misbehaving_fmu)
    ctx, sock = raw_client(server.address)
    sock.send(struct.pack("<BBHI", 1, 0, 1, 0))
    root = ET.fromstring(sock.recv()[8:])
    name = b"gone\0" + root.get("guid").encode()
    sock.send(struct.pack("<BBHI", 2, 0, 0, len(name)) + name)
    assert sock.recv()[:2] == b"\x82\x00"
    sock.close()
    ctx.term()
    assert server.wait_for("disconnected; its instance 'gone' is freed"), server.stop()


def test_a_client_that_never_reads_its_replies_holds_up_nobody(serve):
    """A DEALER that sends 20,000 HELLOs and reads none of the replies fills the server's send queue: the server
    drops it instead of blocking, and another client is answered."""
    import zmq

    server = serve("GainSum")
    ctx = zmq.Context()
    greedy = ctx.socket(zmq.DEALER)
    greedy.setsockopt(zmq.LINGER, 0)
    greedy.setsockopt(zmq.RCVHWM, 1)
    greedy.setsockopt(zmq.SNDTIMEO, 2000)  # (a server that blocks stops reading: do not wait for it forever)
    greedy.connect(server.address)
    hello = struct.pack("<BBHI", 1, 0, 1, 0)
    try:
        for _ in range(20000):
            greedy.send_multipart([b"", hello])
    except zmq.Again:
        pass
    ctx2, sock = raw_client(server.address)
    sock.setsockopt(zmq.RCVTIMEO, 5000)
    sock.send(hello)
    assert sock.recv()[:2] == b"\x81\x00"
    for s in (sock, greedy):
        s.close()
    ctx2.term()
    ctx.term()
    assert re.search(r"client \d+ does not read its replies; dropped", server.stop())


# ---------------------------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("args, expected", [
    (["AttitudeControler"], "'AttitudeControler' is neither a built-in FMU (did you mean 'AttitudeController'"),
    (["no/such.fmu"], "'no/such.fmu' is neither a built-in FMU nor an existing file"),
    (["AttitudeController", "--set", "kpp=1"], "served FMU (AttitudeController) has no variable 'kpp' (did you mean 'kp'"),
    (["AttitudeController", "--set", "kp=1"], "is a vector parameter of 3 elements"),
    (["AttitudeController", "--set", "torque_mode=fast"], "'fast' is not one of"),
    (["AttitudeController", "--set", "kp"], "expected NAME=VALUE"),
    (["AttitudeController", "--bind", "127.0.0.1:http"], "expected HOST:PORT"),
    ([], "give the FMU to serve"),
    (["AttitudeController", "--curve-client-key", "x.key"], "needs --curve-secret-key"),
    (["AttitudeController", "--curve-secret-key", "no/such.key_secret", "--curve-client-key", "x.key"],
     "CURVE key file no/such.key_secret does not exist"),
])
def test_bad_serve_arguments(args, expected):
    r = REFUSALS.run(["serve", *args])
    assert r.returncode == 2
    assert expected in one_paragraph(r.stderr, "orchestrator serve: error: ") and "error: serve:" not in r.stderr


@pytest.mark.parametrize("component, expected", [
    ("{fmu: GainSum, remote: 'tcp://127.0.0.1:5555'}", "components.feedback: give either fmu:"),
    ("{parameters: {K: [[-2.0]]}}", "components.feedback: fmu: is missing"),
    ("{remote: 'http://127.0.0.1:5555'}", "components.feedback.remote: remote: 'http://127.0.0.1:5555' is not a"),
    ("{remote: 'tcp://_:5555'}", "components.feedback.remote: remote component 'feedback': tcp://_:5555: ZeroMQ "
                                 "cannot connect to this address"),
    ("{remote: 'tcp://...:5555'}", "tcp://...:5555: ZeroMQ cannot connect to this address (Invalid argument)"),
    ("{fmu: GainSum, timeout: 2}", "components.feedback: timeout applies to a remote: component"),
    ("{remote: 'tcp://127.0.0.1:5555', timeout: 0}", "components.feedback.timeout: Input should be greater than 0"),
    ("{remote: 'tcp://127.0.0.1:5555', timeout: 1e300}",
     "components.feedback.timeout: Input should be less than or equal to 1000000"),
    ("{remote: 'tcp://127.0.0.1:5555', curve: {server_key: a, client_key: b, server: c}}",
     "components.feedback.curve.server: unknown key (did you mean 'server_key'?)"),
])
def test_bad_remote_keys_in_a_scenario(write_scenario, component, expected):
    text = SCALAR.read_text()
    start = text.index("  feedback:\n")
    end = text.index("\nconnections:")
    path = write_scenario(text[:start] + f"  feedback: {component}\n" + text[end:])
    r = REFUSALS.run(["run", path, "--no-progress"])
    assert r.returncode == 2
    assert expected in one_paragraph(r.stderr, "orchestrator run: error: ")


def test_a_remote_component_is_not_exported(serve, tmp_path):
    server = serve("GainSum")
    path = tmp_path / "scalar_remote.yaml"
    path.write_text(with_remote(SCALAR.read_text(), "    fmu: GainSum", server.address))
    r = REFUSALS.run(["export", path, "--format", "ssp", tmp_path / "out.ssp"])
    assert r.returncode == 2 and not (tmp_path / "out.ssp").exists()
    assert "components.feedback.remote: a remote component" in one_paragraph(r.stderr, "orchestrator export: error: ")
