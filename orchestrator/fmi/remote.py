"""Remote components: an FMU served by ``orchestrator serve`` (orchestrator/fmi/remote_server.py) in another process or
on another host, stepped by the master in lockstep over ZeroMQ.

This module holds the wire format both sides share, the handshake that fetches a served FMU's model description
when a scenario is resolved, and ``RemoteInstance``: the instance interface of ``FmuInstance`` (fmu.py) whose FMI
calls are messages, so that the master steps a remote component like a local one. README.md, "Remote
components", documents the format for other implementations (a C program on a board).

Per communication step the master sends one DO_STEP message (time, step size and the Real inputs whose bits
changed) and the server answers with the status and the outputs; everything else (parameters, initialization,
Integer and Boolean ports) is one request per FMI call. The Python step kernel calls ``_set_real``, ``_do_step``
and ``_get_real`` as it calls an FMU's C functions: inputs are kept until the step's message, outputs come with
its reply.

Where the format's table leaves room (the answers a board's implementation needs):

* the item count n: HELLO 0 (the version is in bytes 2-3), its reply the bytes of modelDescription.xml;
  INSTANTIATE the bytes of its body (the server reads the whole frame); SETUP_EXPERIMENT, ENTER/EXIT and FREE 0
  (SETUP_EXPERIMENT's two float64 are not items); SET_REAL/INTEGER/BOOLEAN the values (one value reference
  each); SET_STRING the strings; GET_* the value references asked, their reply the values; SET_OUTPUTS the value
  references; DO_STEP the changed inputs (t and h are not items), its reply the SET_OUTPUTS values; an ERROR
  reply 0, its text running to the end of the frame. A reply's log follows its n items, to the end of the frame.
* the GUID in INSTANTIATE runs from after the NUL to the end of the frame, not NUL-terminated (a NUL would be part
  of it and not match), compared as text with the served FMU's.
* request identity: there is no request id. A connection has one request outstanding (REQ); its reply is the next
  frame, whose type byte is the request's | 0x80, or 0xFF.
* a lost reply cannot be resumed: the master ends the run at its timeout. A DO_STEP resent after its first copy
  was executed is an ERROR reply (its t is before the end of the last step: no FMU is stepped twice); so are a
  DO_STEP back in time, a t or h not finite or h <= 0, and a NaN or infinite value in DO_STEP or SET_REAL
  (orchestrator/fmi/remote_server.py). To go on after a lost reply, start over: INSTANTIATE frees the instance and
  makes a new one, whose time starts again (closing the connection frees it too).
"""
from __future__ import annotations

import ctypes
import math
import os
import re
import struct
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from orchestrator.errors import UserError
from orchestrator.fmi.fmu import FmuCallError, FmuModel, RealPort, StepKernel, TypedPort, model_from_xml, values_by_type

PROTOCOL = 1
#: request: message type, 0, protocol version (HELLO) or 0, item count; then the body
REQUEST = struct.Struct("<BBHI")
#: reply: request type | REPLY_BIT, fmi2Status, function code, flags, item count; then the body and the log
REPLY = struct.Struct("<BBBBI")
#: DO_STEP's header: REQUEST, then t and h
STEP_HEAD = struct.Struct("<BBHIdd")
TIMES = struct.Struct("<dd")

HELLO, INSTANTIATE, SETUP_EXPERIMENT, ENTER_INITIALIZATION_MODE, EXIT_INITIALIZATION_MODE = 1, 2, 3, 4, 5
SET_REAL, SET_INTEGER, SET_BOOLEAN, SET_STRING, GET_REAL, GET_INTEGER, GET_BOOLEAN = 6, 7, 8, 9, 10, 11, 12
SET_OUTPUTS, DO_STEP, FREE = 13, 14, 15
REPLY_BIT = 0x80
ERROR = 0xFF  # the reply to a message the server could not take (malformed, unknown, out of order)
FLAG_TERMINATED = 1  # DO_STEP reply: fmi2GetBooleanStatus(fmi2Terminated) is true (after fmi2Discard)
MESSAGE_NAMES = {HELLO: "HELLO", INSTANTIATE: "INSTANTIATE", SETUP_EXPERIMENT: "SETUP_EXPERIMENT",
                 ENTER_INITIALIZATION_MODE: "ENTER_INITIALIZATION_MODE",
                 EXIT_INITIALIZATION_MODE: "EXIT_INITIALIZATION_MODE", SET_REAL: "SET_REAL",
                 SET_INTEGER: "SET_INTEGER", SET_BOOLEAN: "SET_BOOLEAN", SET_STRING: "SET_STRING",
                 GET_REAL: "GET_REAL", GET_INTEGER: "GET_INTEGER", GET_BOOLEAN: "GET_BOOLEAN",
                 SET_OUTPUTS: "SET_OUTPUTS", DO_STEP: "DO_STEP", FREE: "FREE"}
#: which FMI call a reply's status comes from (1-7 are the step kernel's codes, StepKernel.CALLS)
FUNCTIONS = {0: None, **StepKernel.CALLS, 8: "fmi2SetString", 9: "fmi2Instantiate", 10: "fmi2SetupExperiment",
             11: "fmi2EnterInitializationMode", 12: "fmi2ExitInitializationMode", 13: "fmi2Terminate"}
#: an FMI 3.0 FMU's functions, from 16 on: its lifecycle, fmi3DoStep, then fmi3Set<T> and fmi3Get<T> per type
FMI3_TYPES = ("Float64", "Float32", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64",
              "Boolean", "String", "Binary")
FUNCTIONS.update(enumerate(("fmi3InstantiateCoSimulation", "fmi3EnterInitializationMode",
                            "fmi3ExitInitializationMode", "fmi3DoStep", "fmi3Terminate",
                            *(f"fmi3{op}{t}" for t in FMI3_TYPES for op in ("Set", "Get"))), start=16))
FUNCTION_CODES = {name: code for code, name in FUNCTIONS.items() if name}

#: the largest message either side takes (a model description, a long list of values)
MAX_MESSAGE_BYTES = 16 << 20
DEFAULT_TIMEOUT = 5.0
#: instantiation and initialization load and set up the FMU on the server: they may take longer than a step
SETUP_TIMEOUT = 30.0
ADDRESS = re.compile(r"^tcp://(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):(?P<port>\d{1,5})$")
_LITTLE = sys.byteorder == "little"


def check_address(address: str) -> str:
    """The scenario's ``remote:`` value, or ValueError saying what is expected."""
    m = ADDRESS.match(address)
    if m is None or not 0 < int(m.group("port")) < 65536:
        raise ValueError(f"remote: {address!r} is not a server address; expected tcp://HOST:PORT (e.g. "
                         "tcp://127.0.0.1:5555, the address `orchestrator serve` prints)")
    return address


@dataclass(frozen=True)
class CurveKeys:
    """ZeroMQ CURVE keys of a master (Z85 text): the server's public key and this client's key pair."""

    server_public: bytes
    client_public: bytes
    client_secret: bytes


@dataclass(frozen=True)
class RemoteEndpoint:
    """Where a remote component is served, how long to wait for a reply, and the CURVE keys if it needs them."""

    address: str
    timeout: float = DEFAULT_TIMEOUT
    curve: CurveKeys | None = None

    def __str__(self) -> str:
        return self.address


def load_key(path: Path, secret: bool) -> tuple[bytes, bytes | None]:
    """(public, secret) of a ZeroMQ certificate file (``orchestrator serve --generate-keys`` writes them), or
    ValueError naming the file and what it lacks."""
    from orchestrator.extras import require

    auth = require("zmq.auth", "reading a CURVE key file")
    try:
        public, secret_key = auth.load_certificate(str(path))
    except (OSError, ValueError) as exc:
        raise ValueError(f"cannot read the CURVE key file {path}: {getattr(exc, 'strerror', None) or exc}") from None
    if not public:
        raise ValueError(f"{path} holds no CURVE public key (expected a certificate file written by "
                         "`orchestrator serve --generate-keys`)")
    if secret and not secret_key:
        raise ValueError(f"{path} holds only a public key; give the .key_secret file, which holds the key pair")
    return public, secret_key


# ---------------------------------------------------------------------------------------------- transport
class LinkError(Exception):
    """No reply: ``kind`` is "timeout", "lost" (the connection broke) or "refused" (the handshake failed)."""

    def __init__(self, kind: str, detail: str):
        super().__init__(detail)
        self.kind, self.detail = kind, detail


class _Link:
    """A REQ socket to a server, with a monitor that tells a lost connection or a refused handshake at once
    instead of after the timeout."""

    EVENTS = ("EVENT_CONNECTED", "EVENT_CONNECT_RETRIED", "EVENT_DISCONNECTED", "EVENT_HANDSHAKE_SUCCEEDED",
              "EVENT_HANDSHAKE_FAILED_NO_DETAIL", "EVENT_HANDSHAKE_FAILED_PROTOCOL", "EVENT_HANDSHAKE_FAILED_AUTH")

    def __init__(self, endpoint: RemoteEndpoint):
        from orchestrator.extras import require

        zmq = require("zmq", "a remote component")

        self.zmq = zmq
        self.endpoint = endpoint
        self.ctx = zmq.Context()  # our own: the run's process may be a fork of the one that resolved the scenario
        self.sock = self.ctx.socket(zmq.REQ)
        self.sock.setsockopt(zmq.LINGER, 0)
        self.sock.setsockopt(zmq.MAXMSGSIZE, MAX_MESSAGE_BYTES)
        self.sock.setsockopt(zmq.IPV6, int(endpoint.address.startswith("tcp://[")))
        if endpoint.curve is not None:
            self.sock.curve_serverkey = endpoint.curve.server_public
            self.sock.curve_publickey = endpoint.curve.client_public
            self.sock.curve_secretkey = endpoint.curve.client_secret
        mask = 0
        for name in self.EVENTS:
            mask |= getattr(zmq, name)
        self.monitor = self.sock.get_monitor_socket(mask)
        try:
            self.sock.connect(endpoint.address)
        except zmq.ZMQError as exc:  # a host the address pattern lets through but ZeroMQ cannot parse ("_", "...")
            self.close()
            raise UserError(f"{endpoint.address}: ZeroMQ cannot connect to this address ({os.strerror(exc.errno)}); expected "
                            "tcp://HOST:PORT with HOST a host name or an IP address (e.g. tcp://127.0.0.1:5555, the "
                            "address `orchestrator serve` prints)") from None
        self.poller = zmq.Poller()
        self.poller.register(self.sock, zmq.POLLIN)
        self.poller.register(self.monitor, zmq.POLLIN)
        self.established = False  # a handshake succeeded (so a disconnection is a lost peer)
        self.refused = False  # a connection attempt was refused (nothing listens there)
        self.connected = False  # TCP connected at least once
        self.broken: LinkError | None = None
        self.refuse_ends = False  # a refused connection ends the wait at once (the server was there and is gone)

    def exchange(self, message: bytes, timeout: float) -> bytes:
        """Send a request and wait at most ``timeout`` seconds for its reply; LinkError if none comes."""
        if self.broken is not None:
            raise self.broken
        sock = self.sock
        sock.send(message, copy=True)
        deadline = time.monotonic() + timeout
        wait = timeout
        while True:
            events = self.poller.poll(wait * 1000.0)
            for s, _ in events:
                if s is sock:  # a reply that arrived is taken even if the connection closed right after it
                    return sock.recv(copy=True)
            if events:
                self._read_events()
                if self.refuse_ends and self.refused and not self.connected:  # the server is gone: no use waiting
                    self.broken = LinkError("refused", f"no reply ({self._why_silent()})")
                    raise self.broken
            wait = deadline - time.monotonic()
            if wait <= 0:
                self.broken = LinkError("timeout", self._silence(timeout))
                raise self.broken

    def _silence(self, timeout: float) -> str:
        return f"no reply within {timeout:g} s ({self._why_silent()})"

    def _why_silent(self) -> str:
        if self.refused and not self.connected:  # (ZeroMQ retries an unresolvable host name the same way)
            why = "connection refused or host unresolvable: nothing listens there (is `orchestrator serve` running?)"
        elif not self.connected:
            why = "no connection could be made (host unreachable or a firewall?)"
        elif not self.established:
            why = "the connection was made but the ZeroMQ handshake did not complete"
        else:
            why = "the server or its FMU hangs, or the network lost the message"
        return why

    def _read_events(self) -> None:
        from zmq.utils.monitor import recv_monitor_message

        zmq = self.zmq
        while self.monitor.poll(0):
            message = recv_monitor_message(self.monitor)
            event = message["event"]
            if event == zmq.EVENT_CONNECT_RETRIED:
                self.refused = True
            elif event == zmq.EVENT_CONNECTED:
                self.connected = True
            elif event == zmq.EVENT_HANDSHAKE_SUCCEEDED:
                self.established = True
            elif event == zmq.EVENT_DISCONNECTED and self.established:
                self.broken = LinkError("lost", "the connection to the server was lost (the server stopped, or "
                                                "the network failed)")
                raise self.broken
            elif event in (zmq.EVENT_HANDSHAKE_FAILED_AUTH, zmq.EVENT_HANDSHAKE_FAILED_PROTOCOL,
                           zmq.EVENT_HANDSHAKE_FAILED_NO_DETAIL):
                # a protocol failure's value is ZeroMQ's error code: only a mechanism mismatch says that one side
                # uses CURVE and the other not; a listener that is no ZeroMQ socket ends with "no detail"
                mismatch = (event == zmq.EVENT_HANDSHAKE_FAILED_PROTOCOL
                            and message["value"] == zmq.PROTOCOL_ERROR_ZMTP_MECHANISM_MISMATCH)
                if not mismatch and event != zmq.EVENT_HANDSHAKE_FAILED_AUTH:
                    # (a CURVE server may also close before its error reaches us: then ask its greeting)
                    mismatch = _greeting_mechanism(self.endpoint.address) == (
                        b"NULL" if self.endpoint.curve is not None else b"CURVE")
                if event == zmq.EVENT_HANDSHAKE_FAILED_AUTH and self.endpoint.curve is not None:
                    why = ("the server refused this client's CURVE key: it is not among the client keys the "
                           "server allows (--curve-client-key)")
                elif mismatch and self.endpoint.curve is None:
                    why = ("the server refused the connection's security handshake: it requires CURVE "
                           "authentication (give the component curve: {server_key: ..., client_key: ...})")
                elif mismatch:
                    why = "the CURVE handshake failed: the server does not use CURVE"
                elif self.endpoint.curve is not None:
                    why = ("the CURVE handshake failed: the server's public key is not the one given as "
                           "curve.server_key, or what listens there is not an `orchestrator serve` (ZeroMQ) endpoint")
                else:
                    why = ("the handshake failed: what listens there is not an `orchestrator serve` (ZeroMQ) "
                           "endpoint")
                self.broken = LinkError("refused", why)
                raise self.broken

    def close(self) -> None:
        try:
            self.sock.disable_monitor()
        except Exception:
            pass
        self.monitor.close(linger=0)
        self.sock.close(linger=0)
        self.ctx.term()


def _greeting_mechanism(address: str, timeout: float = 1.0) -> bytes | None:
    """The security mechanism a ZMTP 3 peer at a tcp:// address announces in its greeting (b"NULL", b"CURVE"),
    or None when what answers there is no ZeroMQ peer (or nothing answers)."""
    import socket

    m = ADDRESS.match(address)
    host, port = m.group("host").strip("[]"), int(m.group("port"))
    got = b""
    try:  # ZMTP 3 peers send their greeting in steps, each after the other side's: signature, version, mechanism
        with socket.create_connection((host, port), timeout=timeout) as conn:
            for send, until in ((b"", 10), (b"\xff" + bytes(8) + b"\x7f", 11), (b"\x03", 32)):
                conn.sendall(send)
                while len(got) < until:
                    chunk = conn.recv(64)
                    if not chunk:
                        return None
                    got += chunk
                if got[0] != 0xFF or got[9] != 0x7F:
                    return None
    except OSError:
        return None
    return got[12:32].rstrip(b"\0")


def _check_reply(reply: bytes, request: int, what: str, item: int = 1,
                 expected: int | None = None) -> tuple[int, int, int, int]:
    """(status, function, flags, count) of a reply whose body has count items of ``item`` bytes (``expected``
    of them when given, as a GET must, unless the status is above Warning), or ValueError for a malformed one or
    an ERROR reply."""
    if len(reply) < REPLY.size:
        raise ValueError(f"the server's reply to {what} is {len(reply)} bytes, shorter than a reply header")
    kind, status, function, flags, n = REPLY.unpack_from(reply)
    if kind == ERROR:
        text = reply[REPLY.size:].decode("utf-8", "replace").strip()
        raise ValueError(f"the server refused {what}: {text or '(no reason given)'}")
    if kind != request | REPLY_BIT:
        raise ValueError(f"the server answered {what} with a reply of type {kind} (expected "
                         f"{request | REPLY_BIT}): it does not speak this protocol")
    if len(reply) < REPLY.size + n * item or (expected is not None and status <= 1 and n != expected):
        raise ValueError(f"the server's reply to {what} announces {n} values in {len(reply) - REPLY.size} bytes"
                         + (f" (expected {expected} values)" if expected is not None else ""))
    return status, function, flags, n


def fetch_model(endpoint: RemoteEndpoint) -> FmuModel:
    """The handshake: the served FMU's model description, as an FmuModel without a file. UserError (naming the
    address and the timeout) when no server answers or the answer is not a model description."""
    link = _Link(endpoint)
    try:
        reply = link.exchange(REQUEST.pack(HELLO, 0, PROTOCOL, 0), endpoint.timeout)
    except LinkError as exc:
        raise UserError(f"{endpoint.address}: {exc.detail}") from None
    finally:
        link.close()
    try:
        status, _, _, count = _check_reply(reply, HELLO, "HELLO")
    except ValueError as exc:
        raise UserError(f"{endpoint.address}: {exc}") from None
    xml = reply[REPLY.size: REPLY.size + count]
    _refuse_a_doctype(xml, endpoint.address)  # entities could pull local files or URLs into the description
    return model_from_xml(xml, f"the model description served at {endpoint.address}")


def _refuse_a_doctype(xml: bytes, address: str) -> None:
    """UserError if a served model description declares a DOCTYPE (which entities need), in whatever encoding it
    is written, or is no well-formed XML: parsed by lxml (fmpy's parser, installed with it) without resolving
    entities, loading a DTD or touching the network, before fmpy parses it."""
    from lxml import etree

    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)
    try:
        docinfo = etree.fromstring(xml, parser).getroottree().docinfo
    except etree.XMLSyntaxError as exc:
        raise UserError(f"{address}: the model description it sent is no well-formed XML: {exc}") from None
    if docinfo.doctype or docinfo.internalDTD is not None:
        raise UserError(f"{address}: the model description it sent declares a DOCTYPE or entities, which a "
                        "modelDescription.xml never needs; refused")


# ---------------------------------------------------------------------------------------------- statistics
class RoundTripStats:
    """Round-trip times of the steps (send of DO_STEP to its reply), in a histogram of log-spaced bins so
    memory does not grow with the run. Percentiles are the upper edge of the bin they fall in (at most one bin,
    4.7 %, above the exact value), and never above the maximum."""

    PER_DECADE = 50
    LOW = -6  # 1 us
    EDGES = np.logspace(-6, 2, 8 * 50 + 1)  # 1 us .. 100 s

    def __init__(self):
        self.counts = [0] * (len(self.EDGES) - 1)
        self.n = 0
        self.total = 0.0
        self.max = 0.0
        self.min = math.inf

    def add(self, seconds: float) -> None:
        self.n += 1
        self.total += seconds
        if seconds > self.max:
            self.max = seconds
        if seconds < self.min:
            self.min = seconds
        i = int((math.log10(seconds) - self.LOW) * self.PER_DECADE) if seconds > 1e-6 else 0
        self.counts[min(max(i, 0), len(self.counts) - 1)] += 1

    def percentile(self, q: float) -> float | None:
        if not self.n:
            return None
        rank = max(1, math.ceil(q / 100.0 * self.n))
        seen = 0
        for i, c in enumerate(self.counts):
            seen += c
            if seen >= rank:
                return min(float(self.EDGES[i + 1]), self.max)
        return self.max

    def report(self) -> dict[str, Any]:
        used = [i for i, c in enumerate(self.counts) if c]
        lo, hi = (used[0], used[-1] + 1) if used else (0, 0)
        return {"steps": self.n, "mean_s": self.total / self.n if self.n else None,
                "min_s": self.min if self.n else None, "p50_s": self.percentile(50),
                "p99_s": self.percentile(99), "max_s": self.max if self.n else None,
                "histogram": {"bin_edges_s": [float(e) for e in self.EDGES[lo: hi + 1]] if used else [],
                              "counts": self.counts[lo:hi], "bins_per_decade": self.PER_DECADE}}


def _duration(seconds: float | None) -> str:
    if seconds is None:
        return "-"
    return f"{seconds * 1e6:.0f} us" if seconds < 1e-3 else f"{seconds * 1e3:.3g} ms" if seconds < 1 else \
        f"{seconds:.3g} s"


def describe_round_trips(summary: dict) -> list[str]:
    """One line per remote component of a run's summary: its measured round trip per step."""
    lines = []
    for name, r in (summary.get("remote") or {}).items():
        if not r["steps"]:  # (the run ended before its first step)
            lines.append(f"remote {name} ({r['address']}): no steps")
            continue
        lines.append(f"remote {name} ({r['address']}): round trip per step p50 {_duration(r['p50_s'])}, p99 "
                     f"{_duration(r['p99_s'])}, max {_duration(r['max_s'])}, mean {_duration(r['mean_s'])} over "
                     f"{r['steps']} steps")
    return lines


# ---------------------------------------------------------------------------------------------- byte layout
def _le(values, dtype: str) -> bytes:
    """The little-endian bytes of an array as ``dtype`` ("<f8", "<u4", "<i4")."""
    return np.ascontiguousarray(values, dtype=dtype).tobytes()


def _native_f64(data: bytes) -> bytes:
    return data if _LITTLE else np.frombuffer(data, dtype="<f8").astype(np.float64).tobytes()


def _raw(pointer, n: int, size: int, dtype: str) -> bytes:
    """n values of ``size`` bytes at a ctypes pointer or array, as little-endian bytes."""
    data = ctypes.string_at(ctypes.cast(pointer, ctypes.c_void_p), n * size) if n else b""
    return data if _LITTLE else np.frombuffer(data, dtype=dtype[1:]).astype(dtype).tobytes()


class RemoteError(FmuCallError):
    """A remote component's server did not answer (timeout, lost connection, refused handshake) or answered
    with something that is not a reply: the run ends as a failed FMU call does, with this message."""

    def __init__(self, instance: str, function: str, log: list[str], message: str):
        super().__init__(instance, function, 3, log)
        self.args = (message,)


class RemoteInstance:
    """An instance of a served FMU, with FmuInstance's interface (see fmu.py); the master holds one per remote
    component. Real inputs set between two steps are sent with the next message (a step: only those whose
    bits changed, which is all the step kernel sets); the Real outputs read first after initialization are
    declared to the server (SET_OUTPUTS) and come back with every step's reply."""

    NATIVE_CALLS = False  # the step kernel calls the Python methods below: it runs its Python implementation

    def __init__(self, model: FmuModel, instance_name: str, endpoint: RemoteEndpoint):
        self.model, self.name, self.endpoint = model, instance_name, endpoint
        self.log: list[str] = []
        self.stats = RoundTripStats()
        self._component = None  # what the step kernel passes back as the FMI component
        self._pending: list[tuple[bytes, bytes, int]] = []  # (values, value references, count) not yet sent
        self._stream_key = None  # the ctypes array of value references the step replies carry
        self._stream_n = 0
        self._outputs = b""  # their values from the last step's reply (native doubles)
        self._fresh = False  # whether those are the FMU's current outputs (no input set since)
        self._terminated = False
        self._failure: tuple[str, int] | None = None  # the FMI function and status of the last failing reply
        self._typed = {("get", "Integer"): self._get_typed_raw(GET_INTEGER),
                       ("get", "Boolean"): self._get_typed_raw(GET_BOOLEAN)}
        self._alive = False
        self._link = _Link(endpoint)
        try:
            name = instance_name.encode("utf-8") + b"\0" + model.guid.encode("utf-8")
            # checked: a failed fmi2Instantiate (or a failed --set value of the server) is the run's reason, not
            # the "SETUP_EXPERIMENT before INSTANTIATE" its next request would be refused with
            self._link.refuse_ends = True  # (the handshake reached the server when the scenario was resolved)
            self._checked(INSTANTIATE, len(name), name, "fmi2Instantiate", setup=True)
            self._link.refuse_ends = False
        except BaseException:
            self._link.close()
            raise
        self._alive = True

    # -------------------------------------------------------------- messages
    def _exchange(self, message: bytes, request: int, function: str, timeout: float, t: float | None = None,
                  item: int = 0, expected: int | None = None) -> tuple:
        """(reply, status, function code, flags, count) of a request whose reply carries count values of ``item``
        bytes; RemoteError naming the component, the address and the step's time ``t`` (else the FMI call) when
        no proper reply comes."""
        try:
            reply = self._link.exchange(message, timeout)
            return (reply, *_check_reply(reply, request, MESSAGE_NAMES[request], item, expected))
        except (LinkError, ValueError) as exc:
            if isinstance(exc, ValueError):  # not a reply to this request: nothing more can be trusted
                self._link.broken = LinkError("lost", str(exc))
            when = f"during the step from t = {t:.6g} s" if t is not None else f"(in {function})"
            raise RemoteError(self.name, function, self.log, f"remote component {self.name!r} at "
                                                             f"{self.endpoint.address}: {exc} {when}") from None

    def _log_from(self, reply: bytes, offset: int) -> None:
        if len(reply) > offset:
            self.log.extend(reply[offset:].decode("utf-8", "replace").splitlines())

    def _call(self, request: int, count: int, body: bytes, function: str, setup: bool = False,
              reply_item: int = 0) -> tuple[int, bytes]:
        """One request and its reply: (status, body of the reply). Pending Real inputs go first."""
        if self._pending and request != SET_REAL:
            self._flush()
        timeout = max(self.endpoint.timeout, SETUP_TIMEOUT) if setup else self.endpoint.timeout
        reply, status, code, flags, n = self._exchange(REQUEST.pack(request, 0, 0, count) + body, request, function,
                                                       timeout, item=reply_item, expected=count if reply_item else None)
        end = REPLY.size + n * reply_item
        self._log_from(reply, end)
        if status > 1:
            self._failure = (FUNCTIONS.get(code) or function, status)
        return status, reply[REPLY.size: end]

    def _checked(self, request: int, count: int, body: bytes, function: str, setup: bool = False,
                 reply_item: int = 0) -> bytes:
        status, data = self._call(request, count, body, function, setup, reply_item)
        if status > 1:
            if status == 4:
                self._alive = False
            raise FmuCallError(self.name, self._failure[0], status, self.log)
        return data

    def _flush(self) -> None:
        pending, self._pending = self._pending, []
        values = b"".join(p[0] for p in pending)
        vrs = b"".join(p[1] for p in pending)
        self._checked(SET_REAL, sum(p[2] for p in pending), values + vrs, "fmi2SetReal")

    # -------------------------------------------------------------- lifecycle
    def setup_experiment(self, start_time: float, stop_time: float) -> None:
        self._checked(SETUP_EXPERIMENT, 0, TIMES.pack(start_time, stop_time), "fmi2SetupExperiment", setup=True)

    def enter_initialization_mode(self) -> None:
        self._checked(ENTER_INITIALIZATION_MODE, 0, b"", "fmi2EnterInitializationMode", setup=True)

    def exit_initialization_mode(self) -> None:
        self._checked(EXIT_INITIALIZATION_MODE, 0, b"", "fmi2ExitInitializationMode", setup=True)

    def set_values(self, values: dict[str, Any]) -> None:
        """Set typed values by variable name (parameters, start values): one request per type."""
        for kind, (vrs, vals) in values_by_type(self.model, values).items():
            n = len(vrs)
            if kind == "Real":
                self._pending.append((_le(vals, "<f8"), _le(vrs, "<u4"), n))
                self._flush()
            elif kind == "String":
                text = b"".join(str(v).encode("utf-8") + b"\0" for v in vals)
                self._checked(SET_STRING, n, _le(vrs, "<u4") + text, "fmi2SetString", setup=True)
            else:
                request = SET_BOOLEAN if kind == "Boolean" else SET_INTEGER
                ints = [int(bool(v)) if kind == "Boolean" else int(v) for v in vals]
                self._checked(request, n, _le(ints, "<i4") + _le(vrs, "<u4"), f"fmi2Set{kind}", setup=True)
        self._fresh = False

    def get_real_by_name(self, names: list[str]) -> list[float]:
        vrs = [self.model.variables[n].vr for n in names]
        data = self._checked(GET_REAL, len(vrs), _le(vrs, "<u4"), "fmi2GetReal", reply_item=8)
        return np.frombuffer(data, dtype="<f8").astype(float).tolist()

    # -------------------------------------------------------------- hot path
    def fail(self, code: int) -> None:
        """Raise FmuCallError for a nonzero StepKernel code, naming the FMI call that failed on the server."""
        function, status = self._failure or (StepKernel.CALLS[code >> 4], code & 15)
        if status == 4:
            self._alive = False
        raise FmuCallError(self.name, function, status, self.log)

    def _set_real(self, component, vr_array, n: int, values) -> int:
        """fmi2SetReal as the step kernel calls it (ctypes arrays or pointers): kept for the next message."""
        self._pending.append((_raw(values, n, 8, "<f8"), _raw(vr_array, n, 4, "<u4"), n))
        self._fresh = False
        return 0

    def set_real_status(self, vrs: np.ndarray, values: np.ndarray) -> int:
        self._pending.append((_le(values, "<f8"), _le(vrs, "<u4"), len(vrs)))
        self._fresh = False
        return 0

    def write(self, port: RealPort) -> None:
        self.set_real_status(port.vrs, port.values)

    def write_subset(self, port: RealPort, index: np.ndarray) -> None:
        self.set_real_status(port.vrs[index], port.values[index])

    def _do_step(self, component, t: float, h: float, no_prior: int) -> int:
        """fmi2DoStep as the step kernel calls it: one DO_STEP message with the pending inputs, its reply
        carries the status and the declared outputs. The round trip is timed."""
        pending = self._pending
        if pending:
            self._pending = []
            if len(pending) == 1:
                values, vrs, n = pending[0]
            else:
                values, vrs, n = b"".join(p[0] for p in pending), b"".join(p[1] for p in pending), \
                    sum(p[2] for p in pending)
            message = STEP_HEAD.pack(DO_STEP, 0, 0, n, t, h) + values + vrs
        else:
            message = STEP_HEAD.pack(DO_STEP, 0, 0, 0, t, h)
        t0 = time.perf_counter()
        reply, status, code, flags, count = self._exchange(message, DO_STEP, "fmi2DoStep", self.endpoint.timeout, t,
                                                           item=8)
        self.stats.add(time.perf_counter() - t0)
        end = REPLY.size + 8 * count
        self._outputs = _native_f64(reply[REPLY.size: end])
        self._log_from(reply, end)
        self._terminated = bool(flags & FLAG_TERMINATED)
        if status > 1:
            self._failure = (FUNCTIONS.get(code) or "fmi2DoStep", status)
            self._fresh = False
            return status
        self._fresh = self._stream_key is not None and count == self._stream_n
        return status

    def _get_real(self, component, vr_array, n: int, out) -> int:
        """fmi2GetReal as the step kernel calls it: the declared outputs come from the step's reply."""
        if self._fresh and vr_array is self._stream_key:
            ctypes.memmove(out, self._outputs, 8 * n)
            return 0
        status, data = self._read_real(vr_array, n)
        if status <= 1:
            ctypes.memmove(out, _native_f64(data), 8 * n)
        return status

    def _read_real(self, vr_array, n: int) -> tuple[int, bytes]:
        if self._stream_key is None and n:  # the first list read after initialization: the step replies carry it
            self._checked(SET_OUTPUTS, n, _raw(vr_array, n, 4, "<u4"), "fmi2GetReal")
            self._stream_key, self._stream_n = vr_array, n
        return self._call(GET_REAL, n, _raw(vr_array, n, 4, "<u4"), "fmi2GetReal", reply_item=8)

    def read(self, port: RealPort) -> np.ndarray:
        status = self._get_real(None, port.vr_array, port.n, port.buffer) if port.n else 0
        if status > 1:
            self.fail((3 << 4) | status)
        return port.values

    def do_step(self, t: float, h: float) -> None:
        status = self._do_step(None, t, h, 1)
        if status > 1:
            self.fail((2 << 4) | status)

    def _get_typed_raw(self, request: int):
        def get(component, vr_array, n: int, out) -> int:
            status, data = self._call(request, n, _raw(vr_array, n, 4, "<u4"), FUNCTIONS[request - 5], reply_item=4)
            if status <= 1 and n:
                ctypes.memmove(out, data if _LITTLE else np.frombuffer(data, "<i4").astype(np.intc).tobytes(), 4 * n)
            return status

        return get

    def read_typed(self, port: TypedPort) -> np.ndarray:
        status = self._typed["get", port.kind](None, port.vr_array, port.n, port.buffer)
        if status > 1:
            self.fail(((6 if port.kind == "Integer" else 7) << 4) | status)
        return port.values

    def write_typed_status(self, port: TypedPort, index: np.ndarray | None = None) -> int:
        vrs, values = (port.vrs, port.values) if index is None else (port.vrs[index], port.values[index])
        request = SET_BOOLEAN if port.kind == "Boolean" else SET_INTEGER
        status, _ = self._call(request, len(vrs), _le(values, "<i4") + _le(vrs, "<u4"), f"fmi2Set{port.kind}")
        self._fresh = False
        return status

    def terminated(self) -> bool:
        """Whether the last step's reply said the FMU asked to end the simulation (fmi2Terminated)."""
        return self._terminated

    def round_trip_stats(self) -> dict[str, Any]:
        return {"address": self.endpoint.address, "timeout_s": self.endpoint.timeout,
                "curve": self.endpoint.curve is not None, **self.stats.report()}

    # -------------------------------------------------------------- teardown
    def close(self) -> None:
        """Free the server's instance (fmi2Terminate, fmi2FreeInstance) and close the connection; safe to call
        twice and after a failure."""
        if self._link is None:
            return
        link, self._link = self._link, None
        try:
            if self._alive and link.broken is None:
                link.exchange(REQUEST.pack(FREE, 0, 0, 0), min(self.endpoint.timeout, 1.0))
        except Exception:  # no reply, or a request still unanswered (a run interrupted mid-step)
            pass  # the server frees the instance of a connection that closes anyway
        finally:
            self._alive = False
            link.close()
