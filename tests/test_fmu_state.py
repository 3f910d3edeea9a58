"""fmi2SerializeFMUstate / fmi2DeSerializeFMUstate of the built-in FMUs: bit-exact continuation from the bytes in
a fresh instance, and refusal (without running anything) of bytes that are not a state of that very FMU."""
import json
import os
import pickle
import struct

import numpy as np
import pytest

from tests.helpers import fmu_in_initialization, real_port

from fmus import COMPONENTS

#: the pythonfmu FMUs, whose state our shell serialises (the native DelayLine has its own format and tests)
SHELL_FMUS = sorted(name for name, source in COMPONENTS.items() if source.suffix == ".py")

H = 0.01
PARAMETERS = {  # make the hidden state non-trivial: random generators in use, integrators and histories filled
    "Camera": {"pixel_noise": 0.3},
    "GainSum": {"nu": 2, "ny": 2, "K[1,1]": 2.0, "K[2,1]": 1.0},
    "LinearStateSpace": {"nx": 2, "nu": 1, "ny": 1, "A[1,2]": 1.0, "A[2,1]": -2.0, "A[2,2]": -0.3, "B[2,1]": 1.0,
                         "C[1,1]": 1.0},
    "Predictor": {"delay": 0.05},
    "IbvsController": {"delay": 0.05},
    "AttitudeController": {"ki[1]": 0.5, "ki[3]": 0.2},
    "OuterLoop": {"controller": "body_nested_integral", "integral": True},
    "Measurements": {"eta_bias_random_walk[1]": 0.01},
}


@pytest.fixture(scope="module")
def built(fmu_cache):
    from orchestrator.fmi.build import builtin_fmu_path

    return {name: builtin_fmu_path(name) for name in SHELL_FMUS}


def _started(path, name, values, instance="a"):
    model, inst = fmu_in_initialization(path, instance, values)
    inst.exit_initialization_mode()
    return model, inst


def _run(model, inst, inputs, k0):
    """Step with the given input rows from step k0; the outputs after each step."""
    # (the Real ports: a Boolean output such as the plant's landed is read through another port type)
    names_in = [v.name for v in model.by_causality("input") if v.type == "Real"]
    names_out = [v.name for v in model.by_causality("output") if v.type == "Real"]
    port_in, port_out = real_port(model, names_in), real_port(model, names_out)
    rows = []
    for k, row in enumerate(inputs, start=k0):
        if names_in:
            port_in.values[:] = row[:len(names_in)]
            inst.write(port_in)
        inst.do_step(k * H, H)
        rows.append(inst.read(port_out).copy())
    return np.array(rows)


def _inputs(model, n, seed):
    rng = np.random.default_rng(seed)
    names = [v.name for v in model.by_causality("input")]
    rows = rng.uniform(-0.3, 0.3, size=(n, max(len(names), 1)))
    for j, name in enumerate(names):
        if name == "features_valid":
            rows[:, j] = 1.0
        elif name == "T":
            rows[:, j] = 15.68
    return rows


@pytest.mark.parametrize("name", SHELL_FMUS)
def test_serialized_state_continues_bit_for_bit_in_a_fresh_instance(built, name):
    values = PARAMETERS.get(name, {})
    model, inst = _started(built[name], name, values)
    seq = _inputs(model, 30, seed=7)
    _run(model, inst, seq[:15], 0)
    state = inst._slave.getFMUstate()
    data = inst._slave.serializeFMUstate(state)
    inst._slave.freeFMUstate(state)
    assert data[:8] == b"QCSSTATE" and b"\x80\x04\x95" not in data[:16]  # our format, not a pickle
    expected = _run(model, inst, seq[15:], 15)
    inst.close()

    model, fresh = _started(built[name], name, values, "b")
    _run(model, fresh, _inputs(model, 3, seed=8), 0)  # somewhere else entirely
    restored = fresh._slave.deSerializeFMUstate(data)
    fresh._slave.setFMUstate(restored)
    fresh._slave.freeFMUstate(restored)
    assert _run(model, fresh, seq[15:], 15).tobytes() == expected.tobytes()
    fresh.close()


@pytest.fixture(scope="module")
def predictor_state(built):
    model, inst = _started(built["Predictor"], "Predictor", PARAMETERS["Predictor"], "source")
    _run(model, inst, _inputs(model, 10, seed=3), 0)
    state = inst._slave.getFMUstate()
    data = inst._slave.serializeFMUstate(state)
    inst._slave.freeFMUstate(state)
    inst.close()
    return bytes(data)


def _refused(built, fmu, data, message):
    """Deserialize ``data`` into a fresh instance of ``fmu``; it must fail and log ``message``."""
    from fmpy.fmi1 import FMICallException

    _, inst = _started(built[fmu], fmu, {}, "target")
    with pytest.raises(FMICallException):
        inst._slave.deSerializeFMUstate(data)
    assert any(message in line for line in inst.log), inst.log
    inst._alive = False  # pythonfmu's binary reports fmi2Fatal here: no further call on this instance


class _RunsCode:
    def __init__(self, marker):
        self.marker = marker

    def __reduce__(self):
        return os.system, (f"touch {self.marker}",)


def test_a_pickle_that_would_run_code_is_refused_and_not_run(built, tmp_path):
    marker = tmp_path / "pwned"
    payload = pickle.dumps({"variables": {}, "hidden": {"model": _RunsCode(marker)}})
    _refused(built, "Predictor", payload, "not a serialized FMU state of this tool")
    assert not marker.exists()


def _with_document(data, edit):
    """The state bytes with their JSON document changed by ``edit`` (header and identity kept)."""
    ident_len = struct.unpack_from("<H", data, 10)[0]
    start = 12 + ident_len
    doc_len = struct.unpack_from("<Q", data, start)[0]
    document = json.loads(data[start + 8:start + 8 + doc_len])
    edit(document)
    text = json.dumps(document).encode()
    return data[:start] + struct.pack("<Q", len(text)) + text + data[start + 8 + doc_len:]


def _first_object(node):
    if isinstance(node, dict):
        if node.get("$") == "object":
            return node
        children = node.values()
    elif isinstance(node, list):
        children = node
    else:
        return None
    for child in children:
        found = _first_object(child)
        if found is not None:
            return found
    return None


def test_foreign_and_malformed_states_are_refused(built, predictor_state):
    data = predictor_state
    _refused(built, "Predictor", data[: len(data) // 2], "truncated")
    _refused(built, "Predictor", data[:10], "truncated")
    _refused(built, "Predictor", data[:8] + struct.pack("<H", 7) + data[10:], "format version 7")
    _refused(built, "IbvsController", data, "belongs to 'Predictor")  # another FMU's state

    def foreign_class(document):
        _first_object(document)["class"] = "subprocess:Popen"

    _refused(built, "Predictor", _with_document(data, foreign_class), "'subprocess:Popen', which is not part of")

    def bad_array(document):
        found = []

        def walk(node):
            if isinstance(node, dict):
                if node.get("$") == "ndarray":
                    found.append(node)
                for v in node.values():
                    walk(v)
            elif isinstance(node, list):
                for v in node:
                    walk(v)
        walk(document)
        found[0]["offset"] = 10 ** 9

    _refused(built, "Predictor", _with_document(data, bad_array), "truncated or malformed")
    _refused(built, "Predictor", _with_document(data, lambda d: d.update({"$": "nope"})), "unknown tag 'nope'")
    header = data[:12 + struct.unpack_from("<H", data, 10)[0]]
    nested = b"[" * 100000 + b"]" * 100000  # bounded: refused, not a crash of the interpreter
    _refused(built, "Predictor", header + struct.pack("<Q", len(nested)) + nested, "malformed document")


def test_state_codec_round_trips_the_value_types_of_hidden_states():
    from collections import deque
    from dataclasses import dataclass

    from fmus.models.predictor import HistoryBuffer
    from fmus.shell import decode_state, encode_state

    shared = np.arange(6.0).reshape(2, 3)
    history = HistoryBuffer(3, 2)
    history.push(np.array([1.5, -0.0]))
    state = {"a": shared, "b": shared, "f": np.asfortranarray(np.eye(3)[:, ::-1]), "i": np.int64(-3),
             "g": np.random.default_rng(5), "d": deque([1, 2.5], maxlen=4), "t": (1, "x", None, float("nan")),
             "h": history, 3: -0.0, "inf": float("-inf"), "ints": np.array([1, 2], dtype=np.int32)}
    state["g"].standard_normal(3)
    back = decode_state(encode_state(state, "X"), "X")
    assert back["a"] is back["b"] and back["a"].tobytes() == shared.tobytes()
    assert back["f"].flags.f_contiguous and np.array_equal(back["f"], state["f"])
    assert type(back["i"]) is np.int64 and back["i"] == -3 and back["ints"].dtype == np.int32
    assert back["g"].standard_normal(4).tobytes() == state["g"].standard_normal(4).tobytes()
    assert back["d"] == state["d"] and back["d"].maxlen == 4
    assert back["t"][:3] == (1, "x", None) and np.isnan(back["t"][3]) and back["inf"] == float("-inf")
    assert type(back["h"]) is HistoryBuffer and back["h"].back(0).tobytes() == history.back(0).tobytes()
    assert str(back[3]) == "-0.0"

    @dataclass
    class Local:  # defined in a test, not in the FMU's package: refused when encoding
        x: int = 1

    with pytest.raises(TypeError):
        encode_state({"x": Local()}, "X")
