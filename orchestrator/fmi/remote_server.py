"""The server of ``orchestrator serve FMU`` (the command is orchestrator/cli/serve.py): an FMU served to masters
over ZeroMQ (the wire format is in remote.py and README.md, "Remote components").

One ROUTER socket takes every client; each connection (a ROUTER identity) gets an FMU instance of its own,
created by its INSTANTIATE and freed by FREE or when the connection closes (the socket's monitor reports the
disconnection of the file descriptor the connection's messages came from). Clients are served in turn, one
message at a time: a client whose FMU hangs holds up the others, which is what one board running one inner
loop is anyway. Replies never block: a client that does not read them is dropped when its send queue is full.
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from orchestrator.errors import UserError
from orchestrator.fmi.fmi3 import open_instance
from orchestrator.fmi.fmu import FmuCallError, FmuInstance, FmuModel, RealPort, TypedPort
from orchestrator.fmi.remote import (ENTER_INITIALIZATION_MODE, ERROR, EXIT_INITIALIZATION_MODE, FLAG_TERMINATED,
                                     FREE, FUNCTION_CODES, GET_BOOLEAN, GET_INTEGER, GET_REAL, HELLO, INSTANTIATE,
                                     MAX_MESSAGE_BYTES, MESSAGE_NAMES, PROTOCOL, REPLY, REPLY_BIT, REQUEST,
                                     SET_BOOLEAN, SET_INTEGER, SET_OUTPUTS, SET_REAL, SET_STRING, SETUP_EXPERIMENT,
                                     DO_STEP, TIMES)

DEFAULT_BIND = "127.0.0.1:5555"
#: how long a stopped server waits for an FMU call in progress to return before the process ends anyway
STOP_GRACE_S = 5
#: log text sent with one reply at most (the newest lines are kept)
MAX_LOG_BYTES = 64 << 10


class ProtocolError(Exception):
    """A message the server cannot take: answered with an ERROR reply carrying this text."""


@dataclass
class _Client:
    number: int
    fd: int | None = None  # the connection's file descriptor (zmq.SRCFD): how a disconnection is matched to it
    instance: FmuInstance | None = None
    stream: RealPort | None = None  # the outputs every DO_STEP reply carries (SET_OUTPUTS)
    ports: dict = field(default_factory=dict)  # value-reference lists read before, by bytes
    step_end: float | None = None  # t + h of the instance's last DO_STEP: the protocol cannot go back in time


@dataclass(frozen=True)
class ServerKeys:
    """CURVE keys of a server: its key pair and the public keys of the clients it lets in (Z85)."""

    public: bytes
    secret: bytes
    clients: frozenset[bytes]


class ModelServer:
    """Serves one FMU at one address. ``values``: parameters set on every instance right after it is created
    (the master's own parameter values come after them)."""

    def __init__(self, model: FmuModel, xml: bytes, values: dict[str, Any], bind: str,
                 keys: ServerKeys | None = None, out=None):
        from orchestrator.extras import require

        zmq = require("zmq", "orchestrator serve")

        self.zmq = zmq
        self.model, self.xml, self.values, self.keys = model, xml, values, keys
        self.out = out if out is not None else sys.stderr
        self.clients: dict[bytes, _Client] = {}
        self._stalled: set[bytes] = set()  # identities dropped because they do not read their replies
        self._numbered = 0
        self.ctx = zmq.Context()
        self.auth = None
        self.router = self.ctx.socket(zmq.ROUTER)
        self.router.setsockopt(zmq.LINGER, 0)
        self.router.setsockopt(zmq.ROUTER_MANDATORY, 1)  # a reply to a vanished client raises instead of vanishing
        self.router.setsockopt(zmq.MAXMSGSIZE, MAX_MESSAGE_BYTES)
        self.router.setsockopt(zmq.IPV6, int(bind.startswith("tcp://[")))
        if keys is not None:
            from zmq.auth.thread import ThreadAuthenticator

            self.auth = ThreadAuthenticator(self.ctx)
            self.auth.start()
            self.auth.configure_curve_callback("*", credentials_provider=_AllowedKeys(keys.clients, self._say))
            self.router.curve_server = True
            self.router.curve_publickey = keys.public
            self.router.curve_secretkey = keys.secret
        self.monitor = self.router.get_monitor_socket(zmq.EVENT_DISCONNECTED)
        try:
            self.router.bind(bind)
        except zmq.ZMQError as exc:
            self.close()
            raise UserError(f"--bind: cannot listen at {bind}: {exc}") from None
        self.address = self.router.getsockopt(zmq.LAST_ENDPOINT).decode()
        self._string_names = {v.vr: v.name for v in model.variables.values() if v.type == "String"}

    def _say(self, text: str) -> None:
        print(f"orchestrator serve: {text}", file=self.out, flush=True)

    # -------------------------------------------------------------- loop
    def serve(self, until=None) -> None:
        """Answer messages until ``until()`` is true (checked every 0.2 s) or KeyboardInterrupt."""
        zmq = self.zmq
        poller = zmq.Poller()
        poller.register(self.router, zmq.POLLIN)
        poller.register(self.monitor, zmq.POLLIN)
        while until is None or not until():
            events = dict(poller.poll(200))
            if self.router in events or self.monitor in events:
                # Disconnections are matched by file descriptor (SRCFD; ZMQ_ROUTER_NOTIFY is a draft API that
                # pyzmq's libzmq is built without), and a new connection may reuse a closed one's descriptor.
                # libzmq queues the DISCONNECTED event before it closes the descriptor, so before a new
                # connection can have it and send: reading the monitor before every message handles a closed
                # connection's event before any message of the one that reuses its descriptor.
                self._disconnections()
                while self.router.poll(0):
                    self._answer(self.router.recv_multipart(copy=False))
                    self._disconnections()

    def _disconnections(self) -> None:
        if not self.monitor.poll(0):  # (called before every message: the usual case costs one poll)
            return
        from zmq.utils.monitor import recv_monitor_message

        while self.monitor.poll(0):
            fd = recv_monitor_message(self.monitor)["value"]
            for identity, client in list(self.clients.items()):
                if client.fd == fd:
                    self._drop(identity, "disconnected")

    def _drop(self, identity: bytes, why: str, always: bool = False) -> None:
        client = self.clients.pop(identity)
        freed = self._free(client)
        if freed:  # (a master that only fetched the model description goes without a word)
            self._say(f"client {client.number} {why}; its instance {freed!r} is freed")
        elif always:
            self._say(f"client {client.number} {why}; dropped")

    @staticmethod
    def _free(client: _Client) -> str | None:
        inst, client.instance, client.stream = client.instance, None, None
        client.ports.clear()
        client.step_end = None
        if inst is None:
            return None
        inst.close()
        return inst.name

    def _answer(self, frames) -> None:
        identity = frames[0].bytes
        if identity in self._stalled:  # dropped for not reading its replies: its further requests go unanswered
            return
        message = frames[-1].bytes
        client = self.clients.get(identity)
        if client is None:
            self._numbered += 1
            client = self.clients[identity] = _Client(self._numbered)
        try:
            client.fd = frames[-1].get(self.zmq.SRCFD)
        except Exception:  # a libzmq without the (deprecated) property: the client is freed when a reply fails
            pass
        try:
            reply = self._handle(client, message)
        except ProtocolError as exc:
            reply = REPLY.pack(ERROR, 3, 0, 0, 0) + str(exc).encode("utf-8")
        except Exception as exc:  # a fault of the server itself: the client hears of it, the others keep going
            self._say(f"client {client.number}: {type(exc).__name__}: {exc}")
            reply = REPLY.pack(ERROR, 3, 0, 0, 0) + f"the server failed: {type(exc).__name__}: {exc}".encode()
        try:  # never blocks: a client that sends and does not read would otherwise hold up every other one
            self.router.send_multipart([f.bytes for f in frames[:-1]] + [reply], flags=self.zmq.NOBLOCK)
        except self.zmq.ZMQError as exc:
            if identity not in self.clients:
                return
            if exc.errno == self.zmq.EAGAIN:  # its replies fill the send queue (SNDHWM): it does not read them
                if len(self._stalled) >= 1024:  # (identities are per connection: forget the oldest ones)
                    self._stalled.clear()
                self._stalled.add(identity)
                self._drop(identity, "does not read its replies", always=True)
            else:  # the client is gone (EHOSTUNREACH): free what it had
                self._drop(identity, "went away before its reply")

    # -------------------------------------------------------------- messages
    def _handle(self, client: _Client, message: bytes) -> bytes:
        if len(message) < REQUEST.size:
            raise ProtocolError(f"a message of {len(message)} bytes is shorter than the 8-byte header")
        kind, _, version, n = REQUEST.unpack_from(message)
        body = memoryview(message)[REQUEST.size:]
        if kind == HELLO:
            if version != PROTOCOL:
                raise ProtocolError(f"this server speaks protocol version {PROTOCOL}, the client {version}")
            return REPLY.pack(HELLO | REPLY_BIT, 0, 0, 0, len(self.xml)) + self.xml
        if kind == INSTANTIATE:
            return self._instantiate(client, bytes(body))
        if kind == FREE:
            freed = self._free(client)
            if freed:
                self._say(f"client {client.number} freed its instance {freed!r}")
            return REPLY.pack(FREE | REPLY_BIT, 0, 0, 0, 0)
        if kind not in MESSAGE_NAMES:
            raise ProtocolError(f"unknown message type {kind}")
        inst = client.instance
        if inst is None:
            raise ProtocolError(f"{MESSAGE_NAMES[kind]} before INSTANTIATE: this connection has no FMU instance "
                                "(it was never made, was freed, or failed fatally)")
        handler = self._HANDLERS[kind]
        status, function, flags, count, data = handler(self, client, inst, n, body)
        log = self._log(inst)
        if status == 4:  # fatal: FMI 2.0 allows only freeing the instance
            self._say(f"client {client.number}: instance {inst.name!r} failed fatally; freed")
            self._free(client)
        return REPLY.pack(kind | REPLY_BIT, status, function, flags, count) + data + log

    @staticmethod
    def _log(inst: FmuInstance) -> bytes:
        if not inst.log:
            return b""
        text = "".join(line + "\n" for line in inst.log).encode("utf-8", "replace")
        inst.log.clear()  # sent: the server keeps no log of its own that grows with the run
        return text[-MAX_LOG_BYTES:]

    def _instantiate(self, client: _Client, body: bytes) -> bytes:
        name, sep, guid = body.partition(b"\0")
        if not sep:
            raise ProtocolError("INSTANTIATE carries the instance name, a NUL byte and the GUID")
        if guid.decode("utf-8", "replace") != self.model.guid:
            raise ProtocolError(f"the master expects GUID {guid.decode('utf-8', 'replace')}, this server serves "
                                f"{self.model.model_identifier} with GUID {self.model.guid} (resolve the scenario "
                                "again)")
        self._free(client)
        name = name.decode("utf-8", "replace")
        try:
            inst = open_instance(self.model, name)  # an FmuInstance3 for an FMI 3.0 FMU
        except FmuCallError as exc:
            text = "".join(line + "\n" for line in exc.log).encode("utf-8", "replace")
            code = FUNCTION_CODES.get(exc.function, FUNCTION_CODES["fmi2Instantiate"])
            return REPLY.pack(INSTANTIATE | REPLY_BIT, exc.status, code, 0, 0) + text
        client.instance = inst
        status, function = self._fmi(inst.set_values, self.values) if self.values else (0, 0)
        self._say(f"client {client.number} instantiated {name!r}")
        return REPLY.pack(INSTANTIATE | REPLY_BIT, status, function, 0, 0) + self._log(inst)

    @staticmethod
    def _fmi(call, *args) -> tuple[int, int]:
        """(status, function code) of an FmuInstance call that raises FmuCallError above warning."""
        try:
            call(*args)
        except FmuCallError as exc:
            return exc.status, FUNCTION_CODES.get(exc.function, 0)
        return 0, 0

    def _failed(self, inst, status: int, fmi2_function: str) -> tuple[int, int]:
        """(status, function code) of a call that returned a status: an FMI 3.0 instance names the fmi3Set* of
        the type that failed (its fail raises FmuCallError naming it)."""
        if status <= 1:
            return status, 0
        if inst.model.fmi_version == "3.0":
            return self._fmi(inst.fail, status)
        return status, FUNCTION_CODES[fmi2_function]

    @staticmethod
    def _arrays(body: memoryview, n: int, item: str, what: str, extra: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """(values, value references) of a body of n values of ``item`` then n uint32."""
        size = np.dtype(item).itemsize
        if len(body) != extra + n * (size + 4):
            raise ProtocolError(f"{what} with {n} values must have {REQUEST.size + extra + n * (size + 4)} bytes, "
                                f"got {REQUEST.size + len(body)}")
        values = np.frombuffer(body, dtype=item, count=n, offset=extra)
        vrs = np.frombuffer(body, dtype="<u4", count=n, offset=extra + n * size)
        return values, vrs

    @staticmethod
    def _exact(body: memoryview, size: int, what: str) -> None:
        if len(body) != size:
            raise ProtocolError(f"{what} must have {REQUEST.size + size} bytes, got {REQUEST.size + len(body)}")

    def _setup(self, client, inst, n, body):
        self._exact(body, TIMES.size, "SETUP_EXPERIMENT")
        start, stop = TIMES.unpack_from(body)
        return (*self._fmi(inst.setup_experiment, start, stop), 0, 0, b"")

    def _enter(self, client, inst, n, body):
        self._exact(body, 0, "ENTER_INITIALIZATION_MODE")
        return (*self._fmi(inst.enter_initialization_mode), 0, 0, b"")

    def _exit(self, client, inst, n, body):
        self._exact(body, 0, "EXIT_INITIALIZATION_MODE")
        return (*self._fmi(inst.exit_initialization_mode), 0, 0, b"")

    @staticmethod
    def _finite(values, vrs, what: str) -> None:
        """ProtocolError naming the first value that is NaN or infinite: no FMU input means that."""
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            i = int(bad[0])
            raise ProtocolError(f"{what}: the value of value reference {int(vrs[i])} is {float(values[i])!r}, "
                                "not a finite number")

    def _set_real(self, client, inst, n, body):
        values, vrs = self._arrays(body, n, "<f8", "SET_REAL")
        self._finite(values, vrs, "SET_REAL")
        status = inst.set_real_status(vrs, values) if n else 0
        return (*self._failed(inst, status, "fmi2SetReal"), 0, 0, b"")

    def _set_discrete(self, client, inst, n, body, kind: str):
        values, vrs = self._arrays(body, n, "<i4", f"SET_{kind.upper()}")
        port = TypedPort([int(v) for v in vrs], kind)
        port.values[:] = values != 0 if kind == "Boolean" else values
        status = inst.write_typed_status(port) if n else 0
        return (*self._failed(inst, status, f"fmi2Set{kind}"), 0, 0, b"")

    def _set_string(self, client, inst, n, body):
        if len(body) < 4 * n:
            raise ProtocolError(f"SET_STRING with {n} values is shorter than its {n} value references")
        vrs = np.frombuffer(body, dtype="<u4", count=n)
        texts = bytes(body[4 * n:]).split(b"\0")
        if len(texts) != n + 1 or texts[-1]:
            raise ProtocolError(f"SET_STRING with {n} values needs {n} NUL-terminated strings after the value "
                                "references")
        values = {}
        for vr, text in zip(vrs, texts):
            if int(vr) not in self._string_names:
                raise ProtocolError(f"{self.model.model_identifier} has no String variable with value reference {vr}")
            values[self._string_names[int(vr)]] = text.decode("utf-8", "replace")
        return (*self._fmi(inst.set_values, values), 0, 0, b"")

    def _port(self, client, body: memoryview, n: int, what: str, kind: str | None = None):
        self._exact(body, 4 * n, what)
        key = (kind, bytes(body))
        port = client.ports.get(key)
        if port is None:
            vrs = np.frombuffer(body, dtype="<u4").tolist()
            port = RealPort(vrs) if kind is None else TypedPort(vrs, kind)
            if len(client.ports) >= 64:  # a client reading ever new lists: do not keep them all
                client.ports.clear()
            client.ports[key] = port
        return port

    def _get_real(self, client, inst, n, body):
        port = self._port(client, body, n, "GET_REAL")
        status, function = self._fmi(inst.read, port) if n else (0, 0)
        return (status, function, 0, n, _le64(port.values)) if status <= 1 else (status, function, 0, 0, b"")

    def _get_discrete(self, client, inst, n, body, kind: str):
        port = self._port(client, body, n, f"GET_{kind.upper()}", kind)
        status, function = self._fmi(inst.read_typed, port) if n else (0, 0)
        if status > 1:
            return (status, function, 0, 0, b"")
        return (status, function, 0, n, np.ascontiguousarray(port.values, "<i4").tobytes())

    def _set_outputs(self, client, inst, n, body):
        self._exact(body, 4 * n, "SET_OUTPUTS")
        client.stream = RealPort(np.frombuffer(body, dtype="<u4").tolist()) if n else None
        return (0, 0, 0, 0, b"")

    def _do_step(self, client, inst, n, body):
        if len(body) < TIMES.size:
            raise ProtocolError("DO_STEP starts with t and h (two float64)")
        t, h = TIMES.unpack_from(body)
        values, vrs = self._arrays(body, n, "<f8", "DO_STEP", extra=TIMES.size)
        if not (math.isfinite(t) and math.isfinite(h) and h > 0.0):
            raise ProtocolError(f"DO_STEP with t = {t!r} s, h = {h!r} s: t must be finite and h positive and finite")
        end = client.step_end
        if end is not None and t < end - 1e-9 * max(1.0, abs(end)):
            # a repeated DO_STEP (a client resending after a lost reply) would step the FMU twice
            raise ProtocolError(f"DO_STEP at t = {t!r} s is back in time: this instance's last step ended at "
                                f"t = {end!r} s (the protocol has no state restore; after a lost reply start over "
                                "with INSTANTIATE)")
        self._finite(values, vrs, "DO_STEP")
        if n:  # the same inputs change step after step: a port per list, set from its own buffers
            port = self._port(client, body[TIMES.size + 8 * n:], n, "DO_STEP")
            port.values[:] = values
            status, function = self._fmi(inst.write, port)
            if status > 1:
                return (status, function, 0, 0, b"")
        status, function = self._fmi(inst.do_step, t, h)
        client.step_end = t + h
        if status > 1:
            flags = FLAG_TERMINATED if status == 2 and inst.terminated() else 0
            return (status, function, flags, 0, b"")
        port = client.stream
        if port is None:
            return (0, 0, 0, 0, b"")
        status, function = self._fmi(inst.read, port)
        return (status, function, 0, port.n, _le64(port.values)) if status <= 1 else (status, function, 0, 0, b"")

    _HANDLERS = {SETUP_EXPERIMENT: _setup, ENTER_INITIALIZATION_MODE: _enter, EXIT_INITIALIZATION_MODE: _exit,
                 SET_REAL: _set_real, SET_INTEGER: lambda s, *a: s._set_discrete(*a, "Integer"),
                 SET_BOOLEAN: lambda s, *a: s._set_discrete(*a, "Boolean"), SET_STRING: _set_string,
                 GET_REAL: _get_real, GET_INTEGER: lambda s, *a: s._get_discrete(*a, "Integer"),
                 GET_BOOLEAN: lambda s, *a: s._get_discrete(*a, "Boolean"), SET_OUTPUTS: _set_outputs,
                 DO_STEP: _do_step}

    def close(self) -> None:
        """Free every instance (fmi2Terminate, fmi2FreeInstance) and stop listening."""
        for identity in list(self.clients):
            self._free(self.clients.pop(identity))
        if self.auth is not None:
            self.auth.stop()
        try:
            self.router.disable_monitor()
        except Exception:
            pass
        self.monitor.close(linger=0)
        self.router.close(linger=0)
        self.ctx.term()


def _le64(values: np.ndarray) -> bytes:
    return np.ascontiguousarray(values, dtype="<f8").tobytes()


class _AllowedKeys:
    """The CURVE callback: a client key is let in when it is one of the given public keys."""

    def __init__(self, keys: frozenset[bytes], say):
        self.keys, self.say = keys, say

    def callback(self, domain: str, key: bytes) -> bool:
        if key in self.keys:
            return True
        self.say(f"refused a connection whose CURVE key {key.decode(errors='replace')} is not an allowed client key")
        return False


# ---------------------------------------------------------------------------------------------- command line
