"""The FMU state's byte format (fmi2SerializeFMUstate): a JSON document and a blob of array bytes, never
pickle, so that bytes from elsewhere cannot run code (see fmus/shell/__init__.py, "Serialized FMU state")."""
from __future__ import annotations

import collections
import enum
import json
import math
import struct
import sys
import types
from typing import Any

import numpy as np

from .declarations import StateFormatError

# The package this module was bundled in ("fmus" in the source tree, qcs_<id>_<hash> inside an FMU): the only
# place classes and functions of a serialized state may come from.
_PACKAGE = __name__.rsplit(".", 2)[0]  # (this module is PACKAGE.shell.state)

# ---------------------------------------------------------------------------------------------- state codec
STATE_MAGIC = b"QCSSTATE"
STATE_FORMAT_VERSION = 1
_BIT_GENERATORS = ("PCG64", "PCG64DXSM", "MT19937", "Philox", "SFC64")
_MAX_DEPTH = 200


def encode_state(state: Any, identity: str) -> bytes:
    """Bytes of ``state`` in the serialized-state format (fmus/shell/__init__.py)."""
    encoder = _StateEncoder()
    document = json.dumps(encoder.encode(state, 0), allow_nan=False, separators=(",", ":")).encode("utf-8")
    ident = identity.encode("utf-8")
    return (STATE_MAGIC + struct.pack("<HH", STATE_FORMAT_VERSION, len(ident)) + ident
            + struct.pack("<Q", len(document)) + document + bytes(encoder.blob))


def decode_state(data: bytes, identity: str) -> Any:
    """The state encoded in ``data``; StateFormatError unless it is a well-formed state of ``identity``."""
    data = bytes(data)
    fixed = len(STATE_MAGIC) + 4
    if data[:len(STATE_MAGIC)] == STATE_MAGIC and len(data) < fixed:
        raise StateFormatError(f"serialized FMU state is truncated ({len(data)} bytes, shorter than its header)")
    if data[:len(STATE_MAGIC)] != STATE_MAGIC:
        raise StateFormatError(f"not a serialized FMU state of this tool (no {STATE_MAGIC.decode()} header; "
                               "states of other FMUs and pickles are refused)")
    version, ident_len = struct.unpack_from("<HH", data, len(STATE_MAGIC))
    if version != STATE_FORMAT_VERSION:
        raise StateFormatError(f"serialized FMU state has format version {version}; this FMU reads version "
                               f"{STATE_FORMAT_VERSION}")
    if len(data) < fixed + ident_len + 8:
        raise StateFormatError("serialized FMU state is truncated (header)")
    found = data[fixed:fixed + ident_len].decode("utf-8", "replace")
    if found != identity:
        raise StateFormatError(f"serialized FMU state belongs to {found!r}, not to this FMU ({identity!r}); a "
                               "state only loads into the build it came from")
    (doc_len,) = struct.unpack_from("<Q", data, fixed + ident_len)
    start = fixed + ident_len + 8
    if len(data) < start + doc_len:
        raise StateFormatError(f"serialized FMU state is truncated ({len(data)} bytes, the document alone "
                               f"ends at byte {start + doc_len})")
    try:
        document = json.loads(data[start:start + doc_len].decode("utf-8"),
                              parse_constant=_refuse_constant)
    except (UnicodeDecodeError, ValueError, RecursionError) as exc:
        raise StateFormatError(f"serialized FMU state: malformed document ({type(exc).__name__}: {exc})") from None
    decoder = _StateDecoder(memoryview(data)[start + doc_len:])
    try:
        return decoder.decode(document, 0)
    except StateFormatError:
        raise
    except (KeyError, TypeError, ValueError, IndexError, AttributeError, RecursionError) as exc:
        raise StateFormatError(f"serialized FMU state: malformed value ({type(exc).__name__}: {exc})") from None


def _refuse_constant(name: str):
    raise StateFormatError(f"serialized FMU state: {name} is not a JSON value")


def _allowed_module(module: str) -> bool:
    return module == _PACKAGE or module.startswith(_PACKAGE + ".")


class _StateEncoder:
    def __init__(self):
        self.blob = bytearray()
        self.ids: dict[int, int] = {}
        self.alive: list[Any] = []  # keeps encoded objects alive so that their id()s stay unique

    def _register(self, value: Any) -> int | None:
        key = id(value)
        if key in self.ids:
            return self.ids[key]
        self.ids[key] = len(self.ids)
        self.alive.append(value)
        return None

    def encode(self, value: Any, depth: int) -> Any:
        if depth > _MAX_DEPTH:
            raise ValueError("FMU state nested too deeply to serialize")
        t = type(value)
        if value is None or t is bool or t is int or t is str:
            return value
        if t is float:
            return value if math.isfinite(value) else {"$": "float", "v": repr(value)}
        if t is tuple:
            return {"$": "tuple", "v": [self.encode(v, depth + 1) for v in value]}
        if isinstance(value, np.generic):
            scalar = np.asarray(value)
            return {"$": "npscalar", "dtype": scalar.dtype.newbyteorder("<").str,
                    "hex": scalar.astype(scalar.dtype.newbyteorder("<")).tobytes().hex()}
        if isinstance(value, enum.Enum):
            return {"$": "enum", "class": self._class_name(t), "name": value.name}
        if isinstance(value, (types.FunctionType, type)):
            return {"$": "function", "name": self._class_name(value)}
        seen = self._register(value)
        if seen is not None:
            return {"$": "ref", "id": seen}
        ref = self.ids[id(value)]
        if t is list:
            return {"$": "list", "id": ref, "v": [self.encode(v, depth + 1) for v in value]}
        if t is dict:
            return {"$": "dict", "id": ref, "k": [self.encode(k, depth + 1) for k in value],
                    "v": [self.encode(v, depth + 1) for v in value.values()]}
        if t is collections.deque:
            return {"$": "deque", "id": ref, "maxlen": value.maxlen, "v": [self.encode(v, depth + 1) for v in value]}
        if t is np.ndarray:
            if value.dtype.hasobject or value.dtype.fields is not None:
                raise TypeError(f"cannot serialize an array of dtype {value.dtype}")
            order = "F" if value.flags.f_contiguous and not value.flags.c_contiguous else "C"
            little = value.dtype.newbyteorder("<")
            raw = value.astype(little, copy=False).tobytes(order=order)
            offset = len(self.blob)
            self.blob += raw
            return {"$": "ndarray", "id": ref, "dtype": little.str, "shape": list(value.shape), "order": order,
                    "offset": offset, "nbytes": len(raw)}
        if t is np.random.Generator:
            bit_generator = value.bit_generator
            return {"$": "generator", "id": ref, "bit_generator": type(bit_generator).__name__,
                    "state": self.encode(bit_generator.state, depth + 1)}
        name = self._class_name(t)
        attributes = {}
        if hasattr(value, "__dict__"):
            attributes.update(vars(value))
        for slot in _slots_of(t):
            if hasattr(value, slot):
                attributes[slot] = getattr(value, slot)
        return {"$": "object", "id": ref, "class": name,
                "attributes": {k: self.encode(v, depth + 1) for k, v in attributes.items()}}

    @staticmethod
    def _class_name(obj: Any) -> str:
        module, qualname = getattr(obj, "__module__", ""), getattr(obj, "__qualname__", "")
        if not _allowed_module(module) or "<" in qualname:
            raise TypeError(f"cannot serialize {obj!r}: only classes and functions of {_PACKAGE} are allowed")
        return f"{module}:{qualname}"


class _StateDecoder:
    def __init__(self, blob: memoryview):
        self.blob = blob
        self.objects: dict[int, Any] = {}

    def _remember(self, doc: dict, value: Any) -> Any:
        ref = doc["id"]
        if type(ref) is not int or ref in self.objects:
            raise StateFormatError(f"serialized FMU state: bad or repeated object id {ref!r}")
        self.objects[ref] = value
        return value

    def decode(self, doc: Any, depth: int) -> Any:
        if depth > _MAX_DEPTH:
            raise StateFormatError("serialized FMU state is nested too deeply")
        t = type(doc)
        if doc is None or t is bool or t is int or t is str or t is float:
            return doc
        if t is list:
            raise StateFormatError("serialized FMU state: untagged list")
        if t is not dict or "$" not in doc:
            raise StateFormatError("serialized FMU state: untagged value")
        tag = doc["$"]
        if tag == "float":
            if doc["v"] not in ("nan", "inf", "-inf"):
                raise StateFormatError(f"serialized FMU state: bad float {doc['v']!r}")
            return float(doc["v"])
        if tag == "tuple":
            return tuple(self.decode(v, depth + 1) for v in _items(doc["v"]))
        if tag == "ref":
            if doc["id"] not in self.objects:
                raise StateFormatError(f"serialized FMU state: reference to unknown object {doc['id']!r}")
            return self.objects[doc["id"]]
        if tag == "list":
            out = self._remember(doc, [])
            out.extend(self.decode(v, depth + 1) for v in _items(doc["v"]))
            return out
        if tag == "dict":
            out = self._remember(doc, {})
            keys, values = _items(doc["k"]), _items(doc["v"])
            if len(keys) != len(values):
                raise StateFormatError("serialized FMU state: dict with unequal keys and values")
            for k, v in zip(keys, values):
                out[self.decode(k, depth + 1)] = self.decode(v, depth + 1)
            return out
        if tag == "deque":
            maxlen = doc["maxlen"]
            if maxlen is not None and (type(maxlen) is not int or maxlen < 0):
                raise StateFormatError(f"serialized FMU state: bad deque maxlen {maxlen!r}")
            out = self._remember(doc, collections.deque(maxlen=maxlen))
            out.extend(self.decode(v, depth + 1) for v in _items(doc["v"]))
            return out
        if tag == "ndarray":
            return self._remember(doc, self._array(doc))
        if tag == "npscalar":
            dtype = _plain_dtype(doc["dtype"])
            raw = bytes.fromhex(doc["hex"])
            if len(raw) != dtype.itemsize:
                raise StateFormatError("serialized FMU state: numpy scalar of the wrong size")
            return np.frombuffer(raw, dtype=dtype)[0].astype(dtype.newbyteorder("="))
        if tag == "generator":
            name = doc["bit_generator"]
            if name not in _BIT_GENERATORS:
                raise StateFormatError(f"serialized FMU state: unknown bit generator {name!r}")
            bit_generator = getattr(np.random, name)()
            generator = self._remember(doc, np.random.Generator(bit_generator))
            bit_generator.state = self.decode(doc["state"], depth + 1)
            return generator
        if tag == "enum":
            cls = _resolve(doc["class"])
            if not (isinstance(cls, type) and issubclass(cls, enum.Enum)):
                raise StateFormatError(f"serialized FMU state: {doc['class']} is not an enumeration")
            return cls[doc["name"]]
        if tag == "function":
            found = _resolve(doc["name"])
            if not isinstance(found, (types.FunctionType, type)):
                raise StateFormatError(f"serialized FMU state: {doc['name']} is not a function or class")
            return found
        if tag == "object":
            cls = _resolve(doc["class"])
            if not isinstance(cls, type) or issubclass(cls, enum.Enum):
                raise StateFormatError(f"serialized FMU state: {doc['class']} is not a class")
            obj = self._remember(doc, object.__new__(cls))
            attributes = doc["attributes"]
            if type(attributes) is not dict:
                raise StateFormatError("serialized FMU state: object attributes are not a mapping")
            slots = set(_slots_of(cls))
            for key, value in attributes.items():
                decoded = self.decode(value, depth + 1)
                if key in slots:
                    object.__setattr__(obj, key, decoded)
                elif hasattr(obj, "__dict__"):
                    obj.__dict__[key] = decoded
                else:
                    raise StateFormatError(f"serialized FMU state: {doc['class']} has no attribute {key!r}")
            return obj
        raise StateFormatError(f"serialized FMU state: unknown tag {tag!r}")

    def _array(self, doc: dict) -> np.ndarray:
        dtype = _plain_dtype(doc["dtype"])
        shape = tuple(_items(doc["shape"]))
        if not all(type(n) is int and n >= 0 for n in shape) or doc["order"] not in ("C", "F"):
            raise StateFormatError(f"serialized FMU state: bad array shape {shape!r} or order")
        offset, nbytes = doc["offset"], doc["nbytes"]
        if type(offset) is not int or type(nbytes) is not int or offset < 0 or nbytes != math.prod(shape) * \
                dtype.itemsize or offset + nbytes > len(self.blob):
            raise StateFormatError(f"serialized FMU state is truncated or malformed (array of {nbytes!r} bytes at "
                                   f"{offset!r}, data section of {len(self.blob)} bytes)")
        flat = np.frombuffer(self.blob[offset:offset + nbytes], dtype=dtype)
        return flat.reshape(shape, order=doc["order"]).astype(dtype.newbyteorder("="), order="K", copy=True)


def _items(value: Any) -> list:
    if type(value) is not list:
        raise StateFormatError("serialized FMU state: expected a list")
    return value


def _plain_dtype(text: Any) -> np.dtype:
    if type(text) is not str or len(text) > 8:
        raise StateFormatError(f"serialized FMU state: bad dtype {text!r}")
    try:
        dtype = np.dtype(text)
    except TypeError:
        raise StateFormatError(f"serialized FMU state: bad dtype {text!r}") from None
    if dtype.kind not in "biufc" or dtype.hasobject:
        raise StateFormatError(f"serialized FMU state: dtype {text!r} is not a plain number type")
    return dtype


def _resolve(name: Any) -> Any:
    """A class or function of this FMU's bundled package, named ``module:qualname``; never imports."""
    if type(name) is not str or name.count(":") != 1:
        raise StateFormatError(f"serialized FMU state: bad class name {name!r}")
    module_name, qualname = name.split(":")
    if not _allowed_module(module_name) or module_name not in sys.modules:
        raise StateFormatError(f"serialized FMU state names {name!r}, which is not part of this FMU")
    found: Any = sys.modules[module_name]
    for part in qualname.split("."):
        if not part.isidentifier() or part.startswith("__"):
            raise StateFormatError(f"serialized FMU state: bad class name {name!r}")
        found = getattr(found, part, None)
        if found is None:
            raise StateFormatError(f"serialized FMU state names {name!r}, which does not exist in this FMU")
    if getattr(found, "__module__", None) != module_name:
        raise StateFormatError(f"serialized FMU state names {name!r}, which is not defined in this FMU")
    return found


def _slots_of(cls: type) -> list[str]:
    slots: list[str] = []
    for klass in cls.__mro__:
        declared = klass.__dict__.get("__slots__", ())
        slots.extend([declared] if isinstance(declared, str) else declared)
    return [s for s in slots if s not in ("__dict__", "__weakref__")]
