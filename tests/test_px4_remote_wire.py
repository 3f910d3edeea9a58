"""Remote components, the wire format a board may implement (issue 20): a DO_STEP back in time and a NaN or
infinite input are ERROR replies (the connection stays usable), so a client resending a DO_STEP after a lost
reply cannot step the FMU twice."""
import struct
import xml.etree.ElementTree as ET

import pytest

from tests.test_remote import misbehaving_fmu, raw_client, serve  # noqa: F401


@pytest.fixture
def ask(serve, misbehaving_fmu):  # noqa: F811
    server = serve(misbehaving_fmu)
    ctx, sock = raw_client(server.address)

    def ask(kind: int, n: int, body: bytes = b"", version: int = 0):
        sock.send(struct.pack("<BBHI", kind, 0, version, n) + body)
        reply = sock.recv()
        rkind, status, function, flags, count = struct.unpack_from("<BBBBI", reply)
        return rkind, status, count, reply[8:]

    yield ask
    sock.close()
    ctx.term()


def started(ask):
    """HELLO, INSTANTIATE, setup and initialization; the value references by name."""
    _, _, n, body = ask(1, 0, version=1)
    root = ET.fromstring(body[:n])
    vr = {v.get("name"): int(v.get("valueReference")) for v in root.iter("ScalarVariable")}
    name = b"wire\0" + root.get("guid").encode()
    assert ask(2, len(name), name)[:2] == (0x82, 0)
    assert ask(3, 0, struct.pack("<dd", 0.0, 10.0))[:2] == (0x83, 0)
    assert ask(9, 1, struct.pack("<I", vr["how"]) + b"behave\0")[:2] == (0x89, 0)
    assert ask(4, 0)[:2] == (0x84, 0) and ask(5, 0)[:2] == (0x85, 0)
    assert ask(13, 1, struct.pack("<I", vr["y[1]"]))[:2] == (0x8D, 0)
    return vr


def step(ask, vr, t, h, *inputs):
    values = b"".join(struct.pack("<d", u) for u in inputs)
    refs = struct.pack("<I", vr["u[1]"]) if inputs else b""
    return ask(14, len(inputs), struct.pack("<dd", t, h) + values + refs)


def test_a_do_step_back_in_time_is_an_error_reply_and_the_connection_goes_on(ask):
    vr = started(ask)
    assert step(ask, vr, 0.0, 0.1, 1.0)[:2] == (0x8E, 0)
    kind, status, n, text = step(ask, vr, 0.0, 0.1, 2.0)  # resent after a "lost" reply: would step twice
    assert (kind, status, n) == (0xFF, 3, 0)
    assert b"DO_STEP at t = 0.0 s is back in time: this instance's last step ended at t = 0.1 s" in text
    kind, status, n, body = step(ask, vr, 0.1, 0.1)
    assert (kind, status, n) == (0x8E, 0, 1) and struct.unpack_from("<d", body) == (1.0,)  # the 2.0 was not set
    name_body = ask(1, 0, version=1)[3]
    root = ET.fromstring(name_body)
    name = b"again\0" + root.get("guid").encode()
    assert ask(2, len(name), name)[:2] == (0x82, 0)  # a new instance starts its time again
    assert ask(3, 0, struct.pack("<dd", 0.0, 10.0))[:2] == (0x83, 0)
    assert ask(9, 1, struct.pack("<I", vr["how"]) + b"behave\0")[:2] == (0x89, 0)
    assert ask(4, 0)[:2] == (0x84, 0) and ask(5, 0)[:2] == (0x85, 0)
    assert step(ask, vr, 0.0, 0.1)[:2] == (0x8E, 0)


@pytest.mark.parametrize("value, shown", [(float("nan"), b"nan"), (float("inf"), b"inf"), (float("-inf"), b"-inf")])
def test_a_nan_or_infinite_input_is_an_error_reply_naming_its_value_reference(ask, value, shown):
    vr = started(ask)
    kind, status, _, text = step(ask, vr, 0.0, 0.1, value)
    assert (kind, status) == (0xFF, 3)
    assert f"DO_STEP: the value of value reference {vr['u[1]']} is ".encode() + shown + b", not a finite number" \
        in text
    kind, status, _, text = ask(6, 1, struct.pack("<dI", value, vr["u[1]"]))  # SET_REAL likewise
    assert (kind, status) == (0xFF, 3) and b"SET_REAL: the value of value reference" in text
    assert step(ask, vr, 0.0, 0.1, 0.5)[:2] == (0x8E, 0)  # refused before anything was set or stepped


@pytest.mark.parametrize("t, h", [(0.0, 0.0), (0.0, -0.1), (float("nan"), 0.1), (0.0, float("inf"))])
def test_a_do_step_without_a_finite_time_and_positive_step_is_an_error_reply(ask, t, h):
    vr = started(ask)
    kind, status, _, text = step(ask, vr, t, h)
    assert (kind, status) == (0xFF, 3) and b"t must be finite and h positive and finite" in text
