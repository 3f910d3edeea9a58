"""The one module that touches FMI: model descriptions, instances, and fast real-valued get/set.

Everything above this layer (system, master, observers) deals in names, value references and numpy arrays.
The hot path calls the raw ctypes functions FMPy loaded, with argument arrays built once per port: FMPy's
``setReal``/``getReal`` rebuild ctypes arrays from Python lists on every call, which costs more than the
pythonfmu callback itself for a dozen values.
"""
from __future__ import annotations

import atexit
import ctypes
import dataclasses
import hashlib
import os
import re
import shutil
import stat
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath
from typing import Any

import numpy as np

from orchestrator.errors import UserError

try:
    from orchestrator.fmi import _fmi_step  # the compiled step kernel (orchestrator/fmi/_fmi_step.c)
except ImportError:  # installed without a C compiler: StepKernel runs its Python implementation instead
    _fmi_step = None

_INDEXED = re.compile(r"^(?P<base>.+)\[(?P<index>\d+(?:,\d+)*)\]$")

FMI2_STATUS = {0: "ok", 1: "warning", 2: "discard", 3: "error", 4: "fatal", 5: "pending"}


class FmuCallError(Exception):
    """An FMI call returned error/fatal/discard; carries the FMU's log text."""

    def __init__(self, instance: str, function: str, status: int, log: list[str]):
        self.instance, self.function, self.status, self.log = instance, function, status, log
        text = "\n".join(log[-20:]) if log else "(the FMU logged nothing)"
        super().__init__(f"{function} returned {FMI2_STATUS.get(status, status)} in {instance}; FMU log:\n{text}")


@dataclass(frozen=True)
class Variable:
    name: str
    vr: int
    type: str  # Real | Integer | Boolean | String | Enumeration
    causality: str
    variability: str
    initial: str | None
    start: str | None
    description: str
    unit: str | None = None
    min: float | None = None  # declared bounds (inclusive), checked against scenario values before instantiation
    max: float | None = None
    allowed: tuple[str, ...] | None = None  # allowed values of a String parameter (our FMUs' vendor annotation)
    exclusive_min: bool = False  # the value must be above min, not equal to it (our FMUs' vendor annotation)
    fmi3_type: str | None = None  # an FMI 3.0 FMU's type of it (Float32, UInt8, ...); None in FMI 2.0


@dataclass
class FmuModel:
    """An FMI 2.0 co-simulation FMU: its parsed model description and extracted folder."""

    path: Path | None  # None: a model description without a file (a remote component's)
    guid: str
    model_identifier: str
    model_name: str
    generation_tool: str
    variables: dict[str, Variable]
    #: output name -> names of the inputs it depends on directly (None: undeclared, i.e. all inputs)
    output_dependencies: dict[str, tuple[str, ...] | None]
    unzip_dir: Path | None = field(default=None, repr=False)
    #: initial unknown -> the inputs it depends on in Initialization Mode, where the FMU declares them
    #: (ModelStructure/InitialUnknowns with a dependencies attribute; undeclared ones are left out)
    initial_dependencies: dict[str, tuple[str, ...]] = field(default_factory=dict)
    #: what fmpy's validation found that does not matter to co-simulation (shown as notes before a run)
    notes: list[str] = field(default_factory=list)
    #: an FMI 3.0 FMU's arrays behind its element variables (FMI 3 instances: orchestrator/fmi/fmi3.py); None
    #: for FMI 2.0
    fmi3: Fmi3Layout | None = field(default=None, repr=False)

    @property
    def fmi_version(self) -> str:
        return "2.0" if self.fmi3 is None else "3.0"

    def by_causality(self, causality: str) -> list[Variable]:
        return [v for v in self.variables.values() if v.causality == causality]

    def vector(self, name: str, causality: str | None = None) -> list[Variable] | None:
        """Members name[1]..name[n] of a structured vector, in index order; None if there are none."""
        members = []
        for v in self.variables.values():
            m = _INDEXED.match(v.name)
            if m and m.group("base") == name and "," not in m.group("index"):
                if causality is None or v.causality == causality:
                    members.append((int(m.group("index")), v))
        if not members:
            return None
        members.sort(key=lambda p: p[0])
        if [i for i, _ in members] != list(range(1, len(members) + 1)):
            return None
        return [v for _, v in members]

    def feedthrough_inputs(self) -> set[str]:
        """Inputs on which some output depends directly."""
        inputs = {v.name for v in self.by_causality("input")}
        if not self.output_dependencies:
            return set()
        result: set[str] = set()
        for deps in self.output_dependencies.values():
            result |= inputs if deps is None else set(deps)
        return result & inputs

    def extract(self) -> Path:
        if self.path is None:
            raise RuntimeError(f"{self.model_identifier}: a model description without an FMU file has no binary")
        if self.unzip_dir is None:
            self.unzip_dir = _extract(self.path)
        return self.unzip_dir


#: (path, mtime, size) -> the model read from that FMU file: a campaign worker loads the same FMUs for every run
_models_read: dict[tuple[str, int, int], FmuModel] = {}


def load_model(path: Path) -> FmuModel:
    """Read an FMU's model description; raise UserError if it is not an FMI 2.0 or 3.0 co-simulation FMU. A file read
    before (same path, modification time and size) is not parsed again: the copy returned shares only its
    (frozen) variables."""
    path = Path(path)
    if not path.is_file():
        raise UserError(f"FMU file {path} does not exist" if not path.exists() else
                        f"FMU file {path} is not a regular file")
    st = path.stat()
    key = (str(path.resolve()), st.st_mtime_ns, st.st_size)
    if key not in _models_read:
        _models_read[key] = _read_model(path)
    model = _models_read[key]
    return dataclasses.replace(model, variables=dict(model.variables),
                               output_dependencies=dict(model.output_dependencies),
                               initial_dependencies=dict(model.initial_dependencies), notes=list(model.notes))


def _read_model(path: Path) -> FmuModel:
    try:
        with zipfile.ZipFile(path) as zf:
            check_archive(zf, path, "FMU")
            xml = read_member(zf, path, "modelDescription.xml", MAX_MODEL_DESCRIPTION_BYTES)
    except (zipfile.BadZipFile, KeyError, OSError) as exc:
        raise UserError(f"{path} is not a readable FMU: {type(exc).__name__}: {exc}") from None
    model = model_from_xml(xml, str(path))
    _check_binary(path, model.model_identifier, model.fmi_version)
    model.path = path.resolve()
    return model


# ------------------------------------------------------------------------------------------ archive limits
#: What an FMU or SSP archive may hold, uncompressed: a zip bomb (a few MB expanding to GBs) stops here. The
#: sizes are checked in the zip directory first and counted again while extracting, since a directory can lie.
#: Our own FMUs hold a few dozen files of a few MB.
MAX_ARCHIVE_MEMBERS = 10_000
MAX_MEMBER_BYTES = 1 << 30
MAX_ARCHIVE_BYTES = 4 << 30
MAX_MODEL_DESCRIPTION_BYTES = 16 << 20
_CHUNK = 1 << 20


def size_text(n: int) -> str:
    for unit, shift in (("GiB", 30), ("MiB", 20), ("KiB", 10)):
        if n >= 1 << shift and n % (1 << shift) == 0:
            return f"{n >> shift} {unit}"
    return f"{n} bytes"


def _member_problem(m: zipfile.ZipInfo) -> str | None:
    """Why a member cannot be extracted safely: a name reaching outside the folder, or a link."""
    name = m.filename.replace("\\", "/")
    parts = PurePosixPath(name).parts
    if name.startswith("/") or ".." in parts or (parts and ":" in parts[0]):
        return "would be written outside its folder"
    if stat.S_ISLNK(m.external_attr >> 16):
        return "is a symbolic link (links are not extracted)"
    return None


def check_archive(zf: zipfile.ZipFile, path: Path, what: str) -> list[zipfile.ZipInfo]:
    """The members of an FMU or SSP archive (``what``), or a UserError naming the file and the limit it exceeds
    by its zip directory: too many members, a member or the whole too large, an unsafe name, a link."""
    members = zf.infolist()
    if len(members) > MAX_ARCHIVE_MEMBERS:
        raise UserError(f"{path}: the {what} holds {len(members)} files, more than the {MAX_ARCHIVE_MEMBERS} this "
                        f"master extracts (orchestrator.fmi.fmu.MAX_ARCHIVE_MEMBERS); is it an {what} at all?")
    total = 0
    for m in members:
        problem = _member_problem(m)
        if problem:
            raise UserError(f"{path}: the {what} member {m.filename!r} {problem}; refusing to extract the {what}")
        if m.file_size > MAX_MEMBER_BYTES:
            raise UserError(f"{path}: the {what} member {m.filename!r} is {size_text(m.file_size)} uncompressed, "
                            f"more than the limit of {size_text(MAX_MEMBER_BYTES)} per file "
                            f"(orchestrator.fmi.fmu.MAX_MEMBER_BYTES); a zip bomb?")
        total += m.file_size
    if total > MAX_ARCHIVE_BYTES:
        raise UserError(f"{path}: the {what} is {size_text(total)} uncompressed, more than the limit of "
                        f"{size_text(MAX_ARCHIVE_BYTES)} (orchestrator.fmi.fmu.MAX_ARCHIVE_BYTES); a zip bomb?")
    return members


def read_member(zf: zipfile.ZipFile, path: Path, name: str, limit: int) -> bytes:
    """A member's bytes, at most ``limit`` of them (counted as read: the directory's size may lie)."""
    info = zf.getinfo(name)
    too_large = f"{path}: its {name} is larger than the limit of {size_text(limit)}; is it an FMU at all?"
    if info.file_size > limit:
        raise UserError(too_large)
    with zf.open(info) as f:
        data = f.read(limit + 1)
    if len(data) > limit:
        raise UserError(too_large)
    return data


def extract_archive(path: Path, target: Path, what: str) -> None:
    """Extract an FMU or SSP archive into ``target`` (made here, through a temporary sibling, so a failed
    extraction leaves nothing to reuse), within the limits above; a UserError names the file and the limit."""
    tmp = target.with_name(target.name + f".{os.getpid()}.partial")
    try:
        with zipfile.ZipFile(path) as zf:
            members = check_archive(zf, path, what)
            total = 0
            for m in members:
                out = tmp.joinpath(*PurePosixPath(m.filename.replace("\\", "/")).parts)
                if m.is_dir():
                    out.mkdir(parents=True, exist_ok=True)
                    continue
                out.parent.mkdir(parents=True, exist_ok=True)
                written = 0
                with zf.open(m) as src, open(out, "wb") as dst:
                    while chunk := src.read(_CHUNK):
                        written += len(chunk)
                        total += len(chunk)
                        if written > min(m.file_size, MAX_MEMBER_BYTES) or total > MAX_ARCHIVE_BYTES:
                            raise UserError(f"{path}: the {what} member {m.filename!r} holds more than its zip "
                                            f"directory says ({size_text(m.file_size)}), or more than the limits "
                                            f"of {size_text(MAX_MEMBER_BYTES)} per file and "
                                            f"{size_text(MAX_ARCHIVE_BYTES)} in all; a damaged {what} or a zip bomb")
                        dst.write(chunk)
        try:
            tmp.rename(target)
        except OSError:
            if not target.is_dir():  # else another process extracted the same archive first
                raise
    except (zipfile.BadZipFile, zipfile.LargeZipFile, EOFError, NotImplementedError) as exc:
        raise UserError(f"{path}: the {what} cannot be extracted (damaged?): {type(exc).__name__}: {exc}") from None
    except OSError as exc:
        raise UserError(f"{path}: the {what} cannot be extracted into {target.parent}: {exc}") from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def model_from_xml(xml: bytes, where: str) -> FmuModel:
    """An FmuModel from the text of a modelDescription.xml (an FMU's, or one a remote component's server sent:
    orchestrator/fmi/remote.py), without a file behind it (``path`` None); ``where`` names its origin in errors.
    UserError if it is not an FMI 2.0 or 3.0 co-simulation model description."""
    import io

    from fmpy import read_model_description

    archive = io.BytesIO()  # fmpy reads a model description from a file, a folder or an FMU: give it a tiny FMU
    with zipfile.ZipFile(archive, "w") as zf:
        zf.writestr("modelDescription.xml", xml)
    archive.seek(0)
    try:
        md = read_model_description(archive, validate=False)
        extras = _variable_extras(xml)
    except Exception as exc:  # lxml's XMLSyntaxError, fmpy's own for a broken document
        raise UserError(f"{where} is not a readable FMU: {type(exc).__name__}: {exc}") from None
    if md.fmiVersion not in ("2.0", "3.0"):
        raise UserError(f"{where} is an FMI {md.fmiVersion} FMU; this master imports FMI 2.0 and 3.0 "
                        "co-simulation FMUs")
    if md.coSimulation is None:
        raise UserError(f"{where} has no co-simulation interface (model exchange only); "
                        "export it for co-simulation")
    if md.fmiVersion == "3.0":
        return _fmi3_model(md, xml, where)
    variables = {}
    for v in md.modelVariables:
        unit, lo, hi, allowed, exclusive = extras.get(v.name, (None, None, None, None, False))
        variables[v.name] = Variable(v.name, int(v.valueReference), v.type, v.causality or "local",
                                     v.variability or "continuous", v.initial,
                                     None if v.start is None else str(v.start), v.description or "",
                                     unit, lo, hi, allowed, exclusive)
    deps: dict[str, tuple[str, ...] | None] = {}
    for unknown in md.outputs:
        deps[unknown.variable.name] = (None if unknown.dependencies is None
                                       else tuple(d.name for d in unknown.dependencies))
    inputs = {v.name for v in md.modelVariables if v.causality == "input"}
    initial = {u.variable.name: tuple(d.name for d in u.dependencies if d.name in inputs)
               for u in md.initialUnknowns if u.dependencies is not None}
    return FmuModel(None, md.guid, md.coSimulation.modelIdentifier, md.modelName,
                    md.generationTool or "", variables, deps, initial_dependencies=initial,
                    notes=_validate(xml, md, where))


# ------------------------------------------------------------------------------------------------ FMI 3.0
#: FMI 3.0 variable types -> the master's kinds (its ports carry Real as float64, Integer and Boolean as C int;
#: an FMI 3 Enumeration is an Int64). Binary parameters and start values are set (hex strings, as fmpy reads
#: them); nothing connects or records a Binary.
FMI3_KINDS = {"Float64": "Real", "Float32": "Real", "Int8": "Integer", "UInt8": "Integer", "Int16": "Integer",
              "UInt16": "Integer", "Int32": "Integer", "UInt32": "Integer", "Int64": "Integer",
              "UInt64": "Integer", "Enumeration": "Enumeration", "Boolean": "Boolean", "String": "String",
              "Binary": "Binary"}
#: the value range of each FMI 3 integer type (Enumeration: Int64)
FMI3_INTEGER_RANGES = {"Int8": (-2 ** 7, 2 ** 7), "UInt8": (0, 2 ** 8), "Int16": (-2 ** 15, 2 ** 15),
                       "UInt16": (0, 2 ** 16), "Int32": (-2 ** 31, 2 ** 31), "UInt32": (0, 2 ** 32),
                       "Int64": (-2 ** 63, 2 ** 63), "UInt64": (0, 2 ** 64), "Enumeration": (-2 ** 63, 2 ** 63)}


@dataclass(frozen=True)
class Fmi3Layout:
    """How an FMI 3.0 FMU's variables appear to the master: every element of an array is a variable of its own,
    named as FMI 2.0 names an indexed scalar (``p[2]``, ``K[1,3]``, row-major as FMI 3.0 serializes arrays), with
    a value reference of the master's (its position in these arrays). fmi3Set*/fmi3Get* take whole arrays, so
    an instance sets and gets all elements of a variable at once (orchestrator/fmi/fmi3.py)."""

    vr: np.ndarray  # element -> the FMU's value reference of its variable
    first: np.ndarray  # element -> the first element of its variable
    size: np.ndarray  # element -> the number of elements of its variable
    type: tuple[str, ...]  # element -> the FMI 3 type of its variable (Float64, Int32, ...)
    start: tuple[Any, ...]  # element -> its start value (None: none declared)
    #: the FMU's time-based periodic input clocks (orchestrator/fmi/fmi3.py ticks them in Event Mode)
    clocks: tuple[Fmi3Clock, ...] = ()
    #: element -> the value reference of the clock that its variable's value changes on (-1: not clocked)
    clock_of: np.ndarray | None = None


@dataclass(frozen=True)
class Fmi3Clock:
    """A time-based periodic Clock of an FMI 3.0 FMU: it ticks at start time + shift + i interval.
    ``interval``/``shift`` are the model description's for intervalVariability constant, None for fixed
    (read with fmi3GetIntervalDecimal/fmi3GetShiftDecimal after initialization)."""

    name: str
    vr: int
    causality: str  # input: the master activates it; output: the FMU does (eventHandlingNeeded from fmi3DoStep)
    interval_variability: str  # constant | fixed (input clocks only)
    interval: float | None
    shift: float | None


def _fmi3_shape(v) -> tuple[int, ...]:
    shape = []
    for d in v.dimensions:
        shape.append(int(d.start) if d.start is not None else int(d.variable.start))
    return tuple(shape)


def _fmi3_starts(v, n: int) -> list:
    if v.start is None:
        return [None] * n
    if v.type == "String":
        return [v.start] * n if n == 1 else list(v.start) if isinstance(v.start, (list, tuple)) else [v.start] * n
    items = v.start if isinstance(v.start, (list, tuple)) else str(v.start).split()
    return [str(x) for x in items] if len(items) == n else [str(v.start)] * n


def _fmi3_model(md, xml: bytes, where: str) -> FmuModel:
    """An FmuModel of an FMI 3.0 co-simulation model description, its arrays flattened into element variables
    (Fmi3Layout). Its clocks are no ports: the time-based periodic ones the master supports are in the layout
    (_fmi3_clocks), any other kind refuses the FMU."""
    import itertools

    notes = _validate(xml, md, where)
    clocks = _fmi3_clocks(md, xml, where)
    extras = _variable_extras(xml, fmi3=True)
    variables: dict[str, Variable] = {}
    elements: dict[str, list[str]] = {}  # FMI 3 variable name -> its element names
    vrs, firsts, sizes, types, starts, clock_of = [], [], [], [], [], []
    for v in md.modelVariables:
        if v.type == "Clock":  # ticked by the instance, not a port
            continue
        shape = _fmi3_shape(v)
        n = int(np.prod(shape)) if shape else 1
        names = [v.name] if not shape else [
            f"{v.name}[{','.join(str(i + 1) for i in index)}]" for index in itertools.product(*map(range, shape))]
        first = len(vrs)
        unit, lo, hi, allowed, exclusive = extras.get(v.name, (None, None, None, None, False))
        kind = FMI3_KINDS.get(v.type, v.type)
        for name, start in zip(names, _fmi3_starts(v, n)):
            variables[name] = Variable(name, len(vrs), kind, v.causality or "local", v.variability or
                                       ("continuous" if kind == "Real" else "discrete"), v.initial,
                                       None if start is None else str(start), v.description or "",
                                       unit, lo, hi, allowed, exclusive, fmi3_type=v.type)
            vrs.append(int(v.valueReference))
            firsts.append(first)
            sizes.append(n)
            types.append(v.type)
            starts.append(start)
            clock_of.append(int(v.clocks[0].valueReference) if v.clocks else -1)
        elements[v.name] = names
    deps: dict[str, tuple[str, ...] | None] = {}
    for unknown in md.outputs:
        given = None if unknown.dependencies is None else tuple(
            e for d in unknown.dependencies for e in elements.get(d.name, ()))
        for name in elements.get(unknown.variable.name, ()):  # an output clock is no port
            deps[name] = given
    inputs = {v.name for v in md.modelVariables if v.causality == "input"}
    initial = {}
    for u in md.initialUnknowns:
        if u.dependencies is not None:
            given = tuple(e for d in u.dependencies if d.name in inputs for e in elements.get(d.name, ()))
            initial.update({name: given for name in elements.get(u.variable.name, ())})
    layout = Fmi3Layout(np.asarray(vrs, dtype=np.uint32), np.asarray(firsts, dtype=np.intp),
                        np.asarray(sizes, dtype=np.intp), tuple(types), tuple(starts), clocks,
                        np.asarray(clock_of, dtype=np.int64))
    return FmuModel(None, md.guid, md.coSimulation.modelIdentifier, md.modelName, md.generationTool or "",
                    variables, deps, initial_dependencies=initial, notes=notes, fmi3=layout)


_CLOCK_KINDS = {"fixed": "fixed periodic clock", "tunable": "tunable periodic clock",
                "changing": "changing aperiodic clock", "countdown": "countdown aperiodic clock",
                "triggered": "triggered clock"}


def _fmi3_clocks(md, xml: bytes, where: str) -> tuple[Fmi3Clock, ...]:
    """The FMU's clocks, each a time-based periodic input Clock of constant or fixed interval; any other kind
    refuses the FMU, naming the clock and what it is. fmpy does not read the interval attributes: they are read
    here from the XML."""
    import xml.etree.ElementTree as ET

    declared = [v for v in md.modelVariables if v.type == "Clock"]
    if not declared:
        return ()
    names = ", ".join(v.name for v in declared[:6]) + (", ..." if len(declared) > 6 else "")
    unsupported = "this master supports time-based periodic clocks in Event Mode: input clocks of " \
                  "intervalVariability constant or fixed, output clocks of intervalVariability constant, and no " \
                  "other kind"
    if not md.coSimulation.hasEventMode:
        raise UserError(f"{where} declares clocks ({names}) but its CoSimulation element does not say "
                        f'hasEventMode="true": clocks tick in Event Mode only, so they are not supported in this '
                        f"FMU; {unsupported}")
    attributes = {e.get("name"): e.attrib for e in ET.fromstring(xml).iter("Clock")}
    clocks = []
    for v in declared:
        a = attributes.get(v.name, {})
        kind = a.get("intervalVariability", "")
        problem = None
        if v.causality not in ("input", "output"):
            problem = f"a {v.causality} clock"
        elif v.causality == "output" and kind != "constant":
            problem = f'an output clock of intervalVariability="{kind}" (a ' \
                      f'{_CLOCK_KINDS.get(kind, kind + " clock")} ticking when the FMU decides, between the ' \
                      f"master's communication points)"
        elif v.dimensions:
            problem = "an array of clocks"
        elif kind not in ("constant", "fixed"):
            problem = f'intervalVariability="{kind}" (a {_CLOCK_KINDS.get(kind, "clock of an unknown kind")})'
        interval = shift = None
        if problem is None and kind == "constant":
            try:
                if a.get("intervalDecimal") is not None:
                    interval, shift = float(a["intervalDecimal"]), float(a.get("shiftDecimal", "0"))
                elif a.get("intervalCounter") is not None:
                    resolution = int(a.get("resolution", "1"))
                    interval = int(a["intervalCounter"]) / resolution
                    shift = int(a.get("shiftCounter", "0")) / resolution
            except (ValueError, ZeroDivisionError):
                interval = None
            if interval is None or not interval > 0 or not shift >= 0:
                problem = "a constant clock without a positive intervalDecimal (or intervalCounter/resolution) " \
                          "and a shift >= 0"
        if problem is not None:
            raise UserError(f"{where}: clock {v.name!r} is {problem}, which is not supported: {unsupported}")
        clocks.append(Fmi3Clock(v.name, int(v.valueReference), v.causality, kind, interval, shift))
    return tuple(clocks)


#: fmpy's problems that do not matter to co-simulation, which are notes rather than errors: units are only
#: shown in messages here, never converted. Everything else fmpy finds (the schema, causality and variability,
#: start values, the ModelStructure the master takes the feedthrough from) refuses the FMU.
HARMLESS_PROBLEM = re.compile(r'^The (display )?unit "[^"]*" of (the )?variable')
_validated: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {}  # sha256 of the XML -> (refused, harmless)
_schemas: dict[str, Any] = {}  # FMI major version -> fmpy's XML schema of its model description


def _validate(xml: bytes, md, where: str) -> list[str]:
    """fmpy's validation (fmpy.validation: the FMI 2.0 schema, then validate_model_description with the
    ModelStructure; variable names are not checked against the naming convention: the master uses them as they
    are, and fmpy's grammar costs half a second per FMU), once per model description text. A UserError lists
    the problems that refuse the FMU; the harmless ones are returned as notes."""
    key = hashlib.sha256(xml).hexdigest()
    if key not in _validated:
        import fmpy
        from fmpy.validation import validate_model_description
        from lxml import etree

        major = md.fmiVersion[0]
        if major not in _schemas:
            _schemas[major] = etree.XMLSchema(file=str(Path(fmpy.__file__).parent / "schema" / f"fmi{major}" /
                                                       f"fmi{major}ModelDescription.xsd"))
        schema = _schemas[major]
        parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)
        if schema.validate(etree.fromstring(xml, parser)):
            problems = validate_model_description(md, validate_variable_names=False, validate_model_structure=True)
        else:
            problems = [f"line {e.line}: {e.message}" for e in schema.error_log]
        _validated[key] = (tuple(p for p in problems if not HARMLESS_PROBLEM.match(p)),
                           tuple(p for p in problems if HARMLESS_PROBLEM.match(p)))
    refused, harmless = _validated[key]
    if refused:
        shown = "; ".join(p.rstrip(".") for p in refused[:10]) + (f"; and {len(refused) - 10} more" if len(refused) > 10 else "")
        raise UserError(f"{where} is not a valid FMI {md.fmiVersion} FMU: fmpy's validation (fmpy.validation) finds "
                        f"{len(refused)} problem(s) in its modelDescription.xml: {shown}. Fix the FMU's model "
                        f"description (a master cannot rely on what it declares otherwise)")
    return [f"{where}: {p} (fmpy's validation; harmless for co-simulation)" for p in harmless]


def _check_binary(path: Path, model_identifier: str, fmi_version: str = "2.0") -> None:
    """An FMU without a binary for this platform cannot be instantiated here: say so before the run starts."""
    import fmpy

    folder = fmpy.platform_tuple if fmi_version == "3.0" else fmpy.platform  # FMI 3.0 2.5.1: x86_64-linux
    wanted = f"binaries/{folder}/{model_identifier}{fmpy.sharedLibraryExtension}"
    try:
        with zipfile.ZipFile(path) as zf:
            names = set(zf.namelist())
    except (zipfile.BadZipFile, OSError) as exc:
        raise UserError(f"{path} is not a readable FMU: {exc}") from None
    if wanted not in names:
        from fmpy import supported_platforms

        has = [p for p in supported_platforms(str(path)) if p != "c-code"]
        sources = " (it ships C sources: compile them for this platform, e.g. with fmpy's compile_platform_binary)" \
            if any(n.startswith("sources/") and n.endswith(".c") for n in names) else ""
        raise UserError(f"{path} has no binary for this platform ({wanted} is missing; it has binaries for "
                        f"{', '.join(has) or 'no platform'}){sources}")


#: The vendor annotation in which our FMUs list what FMI 2.0 cannot say about parameters (fmus/shell/):
#: <Tool name="quadrotor-cosim"><ParameterChecks><String variable="form" allowed="a b"/>
#: <ExclusiveMin variable="arm_length"/> (a base name covers its elements J[1]..J[3])</ParameterChecks></Tool>
VENDOR_TOOL = "quadrotor-cosim"


def _variable_extras(xml: bytes, fmi3: bool = False) -> dict[str, tuple]:
    """unit, min, max, allowed strings and exclusive minimum per variable, read from modelDescription.xml itself:
    fmpy does not read min/max of FMI 2.0 Integer variables, nor vendor annotations. FMI 3.0 puts the attributes
    on the variable's element itself, FMI 2.0 on its type child."""
    import xml.etree.ElementTree as ET

    root = ET.fromstring(xml)
    out: dict[str, tuple] = {}
    mv = root.find("ModelVariables")
    for sv in (mv if mv is not None else []):
        typed = sv if fmi3 else next(iter(sv), None)
        if typed is None:
            continue
        bounds = []
        for attr in ("min", "max"):
            text = typed.get(attr)
            try:
                bounds.append(None if text is None else float(text))
            except ValueError:
                bounds.append(None)
        out[sv.get("name")] = [typed.get("unit"), bounds[0], bounds[1], None, False]
    for tool in root.iterfind("VendorAnnotations/Tool"):
        if tool.get("name") != VENDOR_TOOL:
            continue
        for item in tool.iter("String"):
            name, allowed = item.get("variable"), item.get("allowed")
            if name in out and allowed is not None:
                out[name][3] = tuple(allowed.split())
        for item in tool.iter("ExclusiveMin"):
            base = item.get("variable") or ""
            for name, extra in out.items():
                if name == base or (name.startswith(base + "[") and name.endswith("]")):
                    extra[4] = True
    return {name: tuple(extra) for name, extra in out.items()}


_extracted: dict[tuple[str, float], Path] = {}
_extract_root: Path | None = None
EXTRACT_PREFIX = "qcs_fmus_"


def extraction_root() -> Path:
    """This process's folder of extracted FMUs, ``<tmp>/qcs_fmus_<pid>_<random>``, removed at exit. Folders of
    processes that died without removing theirs (killed, crashed) are swept when a new one is made: the pid in
    the name says whose a folder is."""
    global _extract_root
    if _extract_root is None or not _extract_root.is_dir():
        sweep_stale_extractions()
        _extract_root = Path(tempfile.mkdtemp(prefix=f"{EXTRACT_PREFIX}{os.getpid()}_"))
        _extracted.clear()
        atexit.register(_remove_extractions, _extract_root, os.getpid())
    return _extract_root


def _remove_extractions(root: Path, owner: int) -> None:
    if os.getpid() == owner:  # not in a forked child that exits through Python: the folder is its parent's
        shutil.rmtree(root, ignore_errors=True)


#: folders in the old naming (no pid) are removed once they are this old
_LEGACY_AGE_S = 24 * 3600


def sweep_stale_extractions(tmp: Path | None = None) -> list[Path]:
    """Remove the extraction folders of processes that no longer run (only ours: same user). Returns them."""
    import time

    removed = []
    base = Path(tmp or tempfile.gettempdir())
    try:
        candidates = list(base.glob(f"{EXTRACT_PREFIX}*"))
    except OSError:
        return removed
    uid = os.getuid() if hasattr(os, "getuid") else None
    for folder in candidates:
        try:
            st = folder.lstat()
            if not folder.is_dir() or folder.is_symlink() or (uid is not None and st.st_uid != uid):
                continue
            pid_text, _, rest = folder.name[len(EXTRACT_PREFIX):].partition("_")
            if pid_text.isdigit() and len(rest) == 8:  # qcs_fmus_<pid>_<mkdtemp's 8 characters>
                if _process_alive(int(pid_text)):
                    continue
            elif time.time() - st.st_mtime < _LEGACY_AGE_S:
                continue
            shutil.rmtree(folder, ignore_errors=True)
            removed.append(folder)
        except OSError:
            continue
    return removed


def _process_alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process with that pid: not ours to judge, keep the folder
        return True
    except OSError:
        return True
    return True


def _extract(path: Path) -> Path:
    # One extraction per FMU file and process tree: campaigns instantiate the same FMU many times, and the
    # simulation processes forked off one command share its folder (a finished extraction is never rewritten).
    key = (str(path.resolve()), path.stat().st_mtime)
    root = extraction_root()
    if key in _extracted and _extracted[key].is_dir():
        return _extracted[key]
    target = root / f"{path.stem}_{hashlib.sha256(repr(key).encode()).hexdigest()[:12]}"
    if not target.is_dir():
        extract_archive(path, target, "FMU")
    _extracted[key] = target
    return target


def coerce_value(var: Variable, value: Any) -> Any:
    """Check and convert a scenario value for an FMU variable; raise ValueError with what was expected."""
    t = var.type
    if t == "Real":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"expected a number for Real variable {var.name!r}, got {value!r}")
        return _within_bounds(var, float(value))
    if t in ("Integer", "Enumeration"):
        if isinstance(value, bool) or not (isinstance(value, int) or (isinstance(value, float) and value.is_integer())):
            raise ValueError(f"expected an integer for {t} variable {var.name!r}, got {value!r}")
        if var.fmi3_type in FMI3_INTEGER_RANGES:
            lo, hi = FMI3_INTEGER_RANGES[var.fmi3_type]
            if not lo <= value < hi:
                raise ValueError(f"{var.name} = {value}: an FMI 3.0 {var.fmi3_type} holds {lo}..{hi - 1}")
        elif not -2 ** 31 <= value < 2 ** 31:
            raise ValueError(f"{var.name} = {value}: FMI 2.0 Integer values are 32-bit")
        return _within_bounds(var, int(value))
    if t == "Boolean":
        if not isinstance(value, bool):
            raise ValueError(f"expected true or false for Boolean variable {var.name!r}, got {value!r}")
        return value
    if t == "String":
        if not isinstance(value, str):
            raise ValueError(f"expected a string for String variable {var.name!r}, got {value!r}")
        if var.allowed is not None and value not in var.allowed:
            from orchestrator.errors import did_you_mean
            raise ValueError(f"{var.name} = {value!r} is not one of {', '.join(var.allowed)}"
                             f"{did_you_mean(value, var.allowed)}")
        return value
    if t == "Binary":  # as fmpy reads a Binary start value: hexadecimal digits, two per byte
        if isinstance(value, str):
            try:
                return bytes.fromhex(value).hex()
            except ValueError:
                pass
        raise ValueError(f"expected a string of hexadecimal digits, two per byte (such as \"0a0b0c\"), for "
                         f"Binary variable {var.name!r}, got {value!r}")
    raise ValueError(f"variables of type {t} are not supported")


def _within_bounds(var: Variable, value):
    unit = f" {var.unit}" if var.unit else ""
    if var.min is not None and var.exclusive_min and value <= var.min:
        raise ValueError(f"{var.name} = {value:g}{unit} must be above {var.min:g}{unit}{_bound_note(var)}")
    if var.min is not None and value < var.min:
        raise ValueError(f"{var.name} = {value:g}{unit} is below its minimum {var.min:g}{unit}"
                         f"{_bound_note(var)}")
    if var.max is not None and value > var.max:
        raise ValueError(f"{var.name} = {value:g}{unit} is above its maximum {var.max:g}{unit}"
                         f"{_bound_note(var)}")
    return value


def _bound_note(var: Variable) -> str:
    return f" ({var.description})" if var.description else ""


class RealPort:
    """A fixed list of Real value references with a ctypes value buffer and a numpy view of it."""

    __slots__ = ("vrs", "n", "vr_array", "buffer", "values")

    def __init__(self, vrs: list[int]):
        self.vrs = np.asarray(vrs, dtype=np.uint32)
        self.n = len(vrs)
        self.vr_array = (ctypes.c_uint * self.n)(*vrs)
        self.buffer = (ctypes.c_double * self.n)()
        self.values = np.ctypeslib.as_array(self.buffer) if self.n else np.zeros(0)


#: FMI types whose values are C ints (fmi2Integer, fmi2Boolean; an Enumeration is set as an Integer)
DISCRETE_TYPES = ("Integer", "Enumeration", "Boolean")


class TypedPort:
    """A fixed list of Integer or Boolean value references with a C int buffer and a numpy view of it."""

    __slots__ = ("kind", "vrs", "n", "vr_array", "buffer", "values")

    def __init__(self, vrs: list[int], kind: str):
        self.kind = "Boolean" if kind == "Boolean" else "Integer"
        self.vrs = np.asarray(vrs, dtype=np.uint32)
        self.n = len(vrs)
        self.vr_array = (ctypes.c_uint * self.n)(*vrs)
        self.buffer = (ctypes.c_int * self.n)()
        self.values = np.ctypeslib.as_array(self.buffer) if self.n else np.zeros(0, dtype=np.intc)


def values_by_type(model: FmuModel, values: dict[str, Any]) -> dict[str, tuple[list[int], list[Any]]]:
    """Values by variable name grouped by the FMI call that sets them: type -> (value references, values), an
    Enumeration as an Integer."""
    groups: dict[str, tuple[list[int], list[Any]]] = {}
    for name, value in values.items():
        var = model.variables[name]
        vrs, vals = groups.setdefault("Integer" if var.type == "Enumeration" else var.type, ([], []))
        vrs.append(var.vr)
        vals.append(value)
    return groups


def callback_functions(logger):
    """fmi2CallbackFunctions with this Python logger(env, instance_name, status, category, message) and the C
    runtime's calloc/free; the struct holds the ctypes callbacks, so keeping it keeps them alive."""
    from fmpy import calloc, free
    from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                           fmi2CallbackLoggerTYPE, fmi2StepFinishedTYPE)

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    callbacks.stepFinished = fmi2StepFinishedTYPE()
    return callbacks


#: (slave class, GUID, extracted folder, model identifier) -> an fmpy slave with the FMU's library loaded and its FMI
#: functions typed, never instantiated: an instance of that FMU starts as a shallow copy of it (fmpy types the
#: functions of every new slave by inspecting their signatures, about 6 ms, a fifth of a native campaign run). The
#: library stays loaded while the process lives, as in hosts that keep a model loaded across its instances: one
#: per FMU file (each is extracted once per process, _extract), never unloaded under a live copy.
_slave_templates: dict[tuple, Any] = {}


def _new_slave(slave_class, model: "FmuModel", instance_name: str):
    """A fresh fmpy slave of ``model`` named ``instance_name``: its own component and callbacks once instantiated,
    the shared library and the typed function table (read-only) shared with the other slaves of that FMU."""
    import copy

    key = (slave_class, model.guid, str(model.extract()), model.model_identifier)
    template = _slave_templates.get(key)
    if template is None:
        template = slave_class(guid=model.guid, unzipDirectory=key[2], modelIdentifier=model.model_identifier,
                               instanceName=instance_name)
        _slave_templates[key] = template
    slave = copy.copy(template)
    slave.instanceName, slave.component, slave.callbacks = instance_name, None, None
    slave.freeLibrary = _keep_library  # its freeInstance frees the instance only: the template holds the library
    return slave


def _keep_library() -> None:
    """freeLibrary of a slave copied from a template: the library is the template's, and stays loaded."""


class FmuInstance:
    """One instance of an FmuModel, with its log; the master holds one per component."""

    #: its _set_real, _get_real and _do_step are the FMU's C functions, which the compiled step kernel calls
    #: directly (a RemoteInstance's are Python: the Python step kernel calls those)
    NATIVE_CALLS = True

    def __init__(self, model: FmuModel, instance_name: str):
        from fmpy.fmi2 import FMU2Slave

        if model.fmi3 is not None:  # the master opens those through orchestrator.fmi.fmi3.open_instance
            raise UserError(f"{model.path or model.model_identifier} is an FMI 3.0 FMU: it runs in the master "
                            "(orchestrator run), not served to a remote master (orchestrator serve) or in other "
                            "FMI 2.0-only hosts here")
        self.model = model
        self.name = instance_name
        self.log: list[str] = []
        self._slave = _new_slave(FMU2Slave, model, instance_name)

        def logger(env, name, status, category, message):
            # the message is a printf format without arguments (FMI 2.0 2.1.5): our FMUs' binary escapes % as %%
            text = message.decode("utf-8", "replace").replace("%%", "%") if message else ""
            self.log.append(f"[{FMI2_STATUS.get(status, status)}] {text}")

        # Keep references: ctypes callbacks must outlive the instance.
        self._callbacks = callback_functions(logger)
        self._alive = False
        try:
            self._slave.instantiate(callbacks=self._callbacks, loggingOn=True)
        except Exception as exc:
            raise FmuCallError(instance_name, "fmi2Instantiate", 3, self.log + [str(exc)]) from None
        self._alive = True
        self._component = self._slave.component
        f = self._slave._functions
        self._get_real = f["fmi2GetReal"]
        self._set_real = f["fmi2SetReal"]
        self._do_step = f["fmi2DoStep"]
        self._typed = {("get", "Integer"): f["fmi2GetInteger"], ("set", "Integer"): f["fmi2SetInteger"],
                       ("get", "Boolean"): f["fmi2GetBoolean"], ("set", "Boolean"): f["fmi2SetBoolean"]}

    # -------------------------------------------------------------- lifecycle
    def _check(self, function: str, status: int) -> None:
        if status > 1:
            if status == 4:
                self._alive = False  # a fatal instance must not be called again (FMI 2.0: only freeInstance)
            raise FmuCallError(self.name, function, status, self.log)

    def setup_experiment(self, start_time: float, stop_time: float) -> None:
        self._call(self._slave.setupExperiment, "fmi2SetupExperiment", startTime=start_time, stopTime=stop_time)

    def enter_initialization_mode(self) -> None:
        self._call(self._slave.enterInitializationMode, "fmi2EnterInitializationMode")

    def exit_initialization_mode(self) -> None:
        self._call(self._slave.exitInitializationMode, "fmi2ExitInitializationMode")

    def _call(self, fn, name: str, **kwargs) -> None:
        from fmpy.fmi1 import FMICallException

        try:
            fn(**kwargs)
        except FMICallException as exc:
            self._check(name, int(getattr(exc, "status", 3)))

    def set_values(self, values: dict[str, Any]) -> None:
        """Set typed values by variable name (parameters, start values) outside the hot path."""
        from fmpy.fmi1 import FMICallException

        groups = values_by_type(self.model, values)
        setters = {"Real": self._slave.setReal, "Integer": self._slave.setInteger,
                   "Boolean": self._slave.setBoolean,
                   "String": self._slave.setString}
        for kind, (vrs, vals) in groups.items():
            try:
                setters[kind](vrs, vals)
            except FMICallException as exc:
                self._check(f"fmi2Set{kind}", int(getattr(exc, "status", 3)))

    def get_real_by_name(self, names: list[str]) -> list[float]:
        return list(self._slave.getReal([self.model.variables[n].vr for n in names]))

    # -------------------------------------------------------------- hot path
    def fail(self, code: int) -> None:
        """Raise FmuCallError for a nonzero StepKernel code."""
        self._check(StepKernel.CALLS[code >> 4], code & 15)

    def read(self, port: RealPort) -> np.ndarray:
        """fmi2GetReal into the port's buffer; returns the numpy view (valid until the next read)."""
        status = self._get_real(self._component, port.vr_array, port.n, port.buffer)
        if status > 1:
            self._check("fmi2GetReal", status)
        return port.values

    def write(self, port: RealPort) -> None:
        """fmi2SetReal of the port's buffer (fill ``port.values`` first)."""
        status = self._set_real(self._component, port.vr_array, port.n, port.buffer)
        if status > 1:
            self._check("fmi2SetReal", status)

    def write_subset(self, port: RealPort, index: np.ndarray) -> None:
        status = self.set_real_status(port.vrs[index], port.values[index])
        if status > 1:
            self._check("fmi2SetReal", status)

    def set_real_status(self, vrs: np.ndarray, values: np.ndarray) -> int:
        """fmi2SetReal of value references and values given as arrays; returns the status (the caller checks)."""
        vrs = np.ascontiguousarray(vrs, dtype=np.uint32)
        values = np.ascontiguousarray(values, dtype=np.float64)
        return self._set_real(self._component, vrs.ctypes.data_as(ctypes.POINTER(ctypes.c_uint)), len(vrs),
                              values.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))

    def do_step(self, t: float, h: float) -> None:
        status = self._do_step(self._component, t, h, 1)
        if status > 1:
            self._check("fmi2DoStep", status)

    def read_typed(self, port: TypedPort) -> np.ndarray:
        """fmi2GetInteger / fmi2GetBoolean into the port's buffer; returns the numpy view."""
        status = self._typed["get", port.kind](self._component, port.vr_array, port.n, port.buffer)
        if status > 1:
            self._check(f"fmi2Get{port.kind}", status)
        return port.values

    def write_typed_status(self, port: TypedPort, index: np.ndarray | None = None) -> int:
        """fmi2SetInteger / fmi2SetBoolean of the port's buffer (or of the elements ``index``); returns the status."""
        if index is None:
            return self._typed["set", port.kind](self._component, port.vr_array, port.n, port.buffer)
        vrs = np.ascontiguousarray(port.vrs[index], dtype=np.uint32)
        values = np.ascontiguousarray(port.values[index], dtype=np.intc)
        return self._typed["set", port.kind](self._component, vrs.ctypes.data_as(ctypes.POINTER(ctypes.c_uint)),
                                             len(vrs), values.ctypes.data_as(ctypes.POINTER(ctypes.c_int)))

    def terminated(self) -> bool:
        """fmi2GetBooleanStatus(fmi2Terminated): whether the FMU asked to end the simulation (after fmi2Discard)."""
        value = ctypes.c_int(0)
        try:
            status = self._slave._functions["fmi2GetBooleanStatus"](self._component, 3, ctypes.byref(value))
        except Exception:
            return False
        return status <= 1 and bool(value.value)

    # -------------------------------------------------------------- state, teardown
    def get_state(self):
        return self._slave.getFMUstate()

    def set_state(self, state) -> None:
        self._slave.setFMUstate(state)

    def close(self) -> None:
        """Terminate and free; safe to call twice and after a failure."""
        if not self._alive:
            return
        self._alive = False
        terminate_and_free(self._slave)


def terminate_and_free(slave) -> None:
    """fmi2Terminate/fmi3Terminate and free an fmpy slave, whatever state a failure left it in."""
    try:
        slave.terminate()
    except Exception:
        pass  # an instance that failed may refuse terminate; freeing it is what matters
    try:
        slave.freeInstance()
    except Exception:
        pass


# ---------------------------------------------------------------------------------------------- step kernel
def step_kernel_implementation() -> str:
    """"c" when the compiled kernel is installed (the default), else "python"; QCS_STEP_KERNEL=python forces
    the Python one (the tests run both and compare their results bit for bit)."""
    if os.environ.get("QCS_STEP_KERNEL", "").lower() == "python" or _fmi_step is None:
        return "python"
    return "c"


def step_kernel_note() -> str | None:
    """What to tell a user whose installation lacks the compiled kernel (None when it is there or not wanted)."""
    if _fmi_step is None and os.environ.get("QCS_STEP_KERNEL", "").lower() != "python":
        return ("the compiled step kernel (orchestrator.fmi._fmi_step) is not installed, so the FMU steps run through "
                "its Python implementation: same results, about 1.5 times the time per FMU step; reinstall with a C "
                "compiler (pip install .) to get it")
    return None


#: Marks an input the master has never set, so its first value is always set: a signalling NaN with a payload
#: that no arithmetic produces (every NaN an operation returns is quiet), kept as bits, never as a float.
NEVER_SET_BITS = np.uint64(0x7FF4_0000_DEAD_BEEF)


class _StepState(ctypes.Structure):
    """The C kernel's StepState (orchestrator/fmi/_fmi_step.c), field for field."""

    _fields_ = [("set_real", ctypes.c_void_p), ("get_real", ctypes.c_void_p), ("do_step", ctypes.c_void_p),
                ("component", ctypes.c_void_p), ("h", ctypes.c_double),
                ("ring", ctypes.c_void_p), ("ring_cols", ctypes.c_size_t), ("ring_mask", ctypes.c_longlong),
                ("n_in", ctypes.c_size_t), ("in_vrs", ctypes.c_void_p), ("in_offsets", ctypes.c_void_p),
                ("in_cols", ctypes.c_void_p), ("in_values", ctypes.c_void_p), ("last", ctypes.c_void_p),
                ("changed_vrs", ctypes.c_void_p), ("changed_values", ctypes.c_void_p),
                ("n_out", ctypes.c_size_t), ("out_vrs", ctypes.c_void_p), ("out_cols", ctypes.c_void_p),
                ("out_values", ctypes.c_void_p), ("progress", ctypes.c_void_p), ("id", ctypes.c_longlong),
                ("fmi_version", ctypes.c_longlong), ("n_in_vrs", ctypes.c_size_t), ("n_out_vrs", ctypes.c_size_t),
                ("terminated", ctypes.c_longlong),
                # FMI 3 ports with part of an array or Float32 variables (orchestrator/fmi/fmi3.py, Fmi3Mapping)
                ("set_float32", ctypes.c_void_p), ("get_float32", ctypes.c_void_p),
                ("in_map", ctypes.c_void_p), ("in_whole", ctypes.c_void_p), ("n_in_whole", ctypes.c_size_t),
                ("in_vrs32", ctypes.c_void_p), ("n_in_vrs32", ctypes.c_size_t), ("in_whole32", ctypes.c_void_p),
                ("n_in_whole32", ctypes.c_size_t),
                ("out_map", ctypes.c_void_p), ("out_whole", ctypes.c_void_p), ("n_out_whole", ctypes.c_size_t),
                ("out_vrs32", ctypes.c_void_p), ("n_out_vrs32", ctypes.c_size_t), ("out_whole32", ctypes.c_void_p),
                ("n_out_whole32", ctypes.c_size_t)]


def _state_layout() -> tuple[int, ...]:
    return (ctypes.sizeof(_StepState),) + tuple(getattr(_StepState, name).offset for name, _ in _StepState._fields_)


class BlockUnit(ctypes.Structure):
    """The block stepper's BlockUnit (orchestrator/fmi/_fmi_step.c): one entry of the master's step order."""

    _fields_ = [("kernel", ctypes.c_void_p), ("runner", ctypes.py_object), ("ratio", ctypes.c_longlong),
                ("n_pub", ctypes.c_size_t), ("pub_from", ctypes.c_void_p), ("pub_cols", ctypes.c_void_p),
                ("pub_values", ctypes.c_void_p), ("pub_due", ctypes.c_longlong)]


class BlockRead(ctypes.Structure):
    """The block stepper's BlockRead: the recorded-only variables of one component."""

    _fields_ = [("get_real", ctypes.c_void_p), ("component", ctypes.c_void_p), ("vrs", ctypes.c_void_p),
                ("n", ctypes.c_size_t), ("values", ctypes.c_void_p), ("positions", ctypes.c_void_p),
                ("python_read", ctypes.py_object)]


class BlockPlan(ctypes.Structure):
    """The block stepper's BlockPlan: what ``_fmi_step.advance`` runs (Master._advance_block fills it)."""

    _fields_ = [("ring", ctypes.c_void_p), ("ring_cols", ctypes.c_size_t), ("ring_mask", ctypes.c_longlong),
                ("t0", ctypes.c_double), ("h", ctypes.c_double), ("carry", ctypes.c_longlong),
                ("n_units", ctypes.c_size_t), ("units", ctypes.c_void_p), ("pending", ctypes.py_object),
                ("apply_pending", ctypes.py_object), ("rec_data", ctypes.c_void_p), ("rec_cols", ctypes.c_size_t),
                ("rec_every", ctypes.c_longlong), ("rec_row", ctypes.c_longlong), ("rec_total", ctypes.c_longlong),
                ("n_rec_channels", ctypes.c_size_t), ("rec_channels", ctypes.c_void_p),
                ("rec_positions", ctypes.c_void_p), ("n_reads", ctypes.c_size_t), ("reads", ctypes.c_void_p),
                ("k", ctypes.c_longlong), ("failed", ctypes.c_longlong)]


def check_block_layout() -> None:
    """Refuse a compiled kernel whose block structures are laid out otherwise than the ctypes ones above."""
    mine = tuple((ctypes.sizeof(t),) + tuple(getattr(t, name).offset for name, _ in t._fields_)
                 for t in (BlockUnit, BlockRead, BlockPlan))
    if _fmi_step is None or not hasattr(_fmi_step, "block_layout") or _fmi_step.block_layout() != mine:
        raise RuntimeError("orchestrator.fmi._fmi_step was built from another version of _fmi_step.c (its block "
                           "stepper's layout differs); reinstall the package (pip install .)")


def _contiguous(cols: np.ndarray) -> bool:
    return len(cols) > 0 and bool(np.all(np.diff(cols) == 1))


class StepKernel:
    """One co-simulation step of one instance at macro step k: read the inputs from the master's history,
    set those whose bits changed since they were last set, fmi2DoStep(t, h), get the outputs and write them
    to the history. The master's inner loop is a call of this per component step.

    The history is a ring of rows (a C-contiguous 2-D float64 array with a power-of-two number of rows): input
    i at step k is ``ring[(k + in_offsets[i]) & mask, in_cols[i]]``; output j goes to ``ring[(k + 1) & mask,
    out_cols[j]]``, or stays in ``out_port.values`` when ``out_cols`` is None (the master publishes it later).
    Call it as ``code = kernel.call(kernel.state, k, t)``; a nonzero code goes to ``FmuInstance.fail``. After
    a nonzero code row k + 1 and the port buffers hold unspecified values (the master discards that step);
    inputs count as given only once fmi2SetReal succeeded.
    ``call`` is the compiled kernel when installed (for a pythonfmu FMU it makes the FMI calls cheaper than
    ctypes can, and gathers without numpy), and the Python function ``_python_step`` otherwise.

    "Changed" means the bits differ: -0.0 after 0.0 is set (atan2 tells them apart), a NaN repeated is not.
    """

    CALLS = {1: "fmi2SetReal", 2: "fmi2DoStep", 3: "fmi2GetReal", 4: "fmi2SetInteger", 5: "fmi2SetBoolean",
             6: "fmi2GetInteger", 7: "fmi2GetBoolean"}

    __slots__ = ("implementation", "inst", "n_in", "n_out", "_keep", "c", "state", "call",
                 # the compiled kernel's state
                 "_last", "_changed_vrs", "_changed_values", "_struct",
                 # what _python_step reads (slots: it reads a dozen of them per step)
                 "set_real", "get_real", "do_step", "h", "in_vrs", "in_vr_values", "out_vrs", "ring", "mask",
                 "in_offsets", "in_cols", "in_values", "in_bits", "in_buffer", "out_values", "out_buffer",
                 "out_cols", "offset", "gather", "in_rows", "in_ptrs", "out_ptrs", "last", "last_bytes",
                 "changed", "all_changed", "progress", "ident")

    def __init__(self, inst: FmuInstance, in_port: RealPort, out_port: RealPort, h: float, ring: np.ndarray,
                 in_offsets, in_cols, out_cols, given: np.ndarray, known: np.ndarray,
                 implementation: str | None = None, progress: np.ndarray | None = None, ident: int = 0):
        """``given``/``known``: the input values the FMU already has (set during initialization) and which of
        them it has; the others are set at the first step whatever their value. ``progress``: an int64 array
        of at least 2 elements into which every step writes (k, ident) before it calls the FMU (a crash
        report's "which component, when")."""
        if progress is not None and (progress.dtype != np.int64 or progress.size < 2
                                     or not progress.flags.c_contiguous or not progress.flags.writeable):
            raise ValueError("the step kernel's progress must be a writeable contiguous int64 array of >= 2 values")
        rows = ring.shape[0] if ring.ndim == 2 else 0
        if ring.dtype != np.float64 or not ring.flags.c_contiguous or rows < 1 or rows & (rows - 1):
            raise ValueError("the step kernel's ring must be a C-contiguous float64 array of 2**n rows")
        if not ring.flags.writeable:
            raise ValueError("the step kernel's ring must be writeable")
        # packed copies: the C kernel reads them as plain arrays, whatever strides the caller's had
        in_offsets = np.ascontiguousarray(np.asarray(in_offsets, dtype=np.int64).reshape(-1))
        in_cols = np.ascontiguousarray(np.asarray(in_cols, dtype=np.int64).reshape(-1))
        if len(in_offsets) != in_port.n or len(in_cols) != in_port.n:
            raise ValueError(f"the step kernel needs {in_port.n} input offsets and columns")
        if out_cols is not None:
            out_cols = np.ascontiguousarray(np.asarray(out_cols, dtype=np.int64).reshape(-1))
            if len(out_cols) != out_port.n:
                raise ValueError(f"the step kernel needs {out_port.n} output columns")
        for cols in (in_cols, out_cols if out_cols is not None else in_cols):
            if len(cols) and (cols.min() < 0 or cols.max() >= ring.shape[1]):
                raise ValueError(f"step kernel column out of range 0..{ring.shape[1] - 1}")
        self.implementation = implementation or step_kernel_implementation()
        # an FMI 3.0 instance hands the compiled kernel its fmi3 functions when the ports hold whole Float64
        # variables (orchestrator/fmi/fmi3.py); FMI 2.0: (2, the instance's functions, the ports' vrs)
        native = inst.compiled_calls(in_port, out_port) if hasattr(inst, "compiled_calls") else \
            (2, inst._set_real, inst._get_real, inst._do_step, in_port.vr_array, in_port.n, out_port.vr_array,
             out_port.n) if getattr(inst, "NATIVE_CALLS", True) else None
        if native is None:  # no C function table to hand the compiled kernel
            self.implementation = "python"
        if self.implementation == "c" and _fmi_step is None:
            raise RuntimeError("the compiled step kernel orchestrator.fmi._fmi_step is not installed")
        self.inst = inst
        self.n_in, self.n_out = in_port.n, out_port.n
        self._keep = (in_port, out_port, ring, in_offsets, in_cols, out_cols, progress)  # the kernel holds their addresses
        last = np.empty(in_port.n, dtype=np.uint64)
        last[:] = NEVER_SET_BITS
        last[known] = np.asarray(given, dtype=np.float64)[known].view(np.uint64)
        self.c = inst._component
        mask = rows - 1
        if self.implementation == "c":
            self._last = last.view(np.float64)  # written by the kernel, only ever copied as bits
            self._changed_vrs = (ctypes.c_uint * max(in_port.n, 1))()
            self._changed_values = (ctypes.c_double * max(in_port.n, 1))()
            vp = ctypes.c_void_p
            version, set_real, get_real, do_step, in_vrs, n_in_vrs, out_vrs, n_out_vrs, *mapping = native
            self._struct = _StepState(
                ctypes.cast(set_real, vp), ctypes.cast(get_real, vp), ctypes.cast(do_step, vp),
                self.c, h, ring.ctypes.data, ring.shape[1], mask,
                in_port.n, ctypes.cast(in_vrs, vp), in_offsets.ctypes.data, in_cols.ctypes.data,
                ctypes.cast(in_port.buffer, vp), self._last.ctypes.data, ctypes.cast(self._changed_vrs, vp),
                ctypes.cast(self._changed_values, vp),
                out_port.n, ctypes.cast(out_vrs, vp), None if out_cols is None else out_cols.ctypes.data,
                ctypes.cast(out_port.buffer, vp), None if progress is None else progress.ctypes.data, ident,
                version, n_in_vrs, n_out_vrs, 0)
            if mapping:  # an FMI 3 port with part of an array or a Float32 (fmi3.Fmi3Mapping)
                mapping[0].fill(self._struct)
            self._keep += (native,)
            if version == 3:
                inst.kernel_started(self, in_port)
            if _fmi_step.state_layout() != _state_layout():
                raise RuntimeError("orchestrator.fmi._fmi_step was built from another version of _fmi_step.c (its "
                                   "StepState layout differs); reinstall the package (pip install .)")
            self.state = ctypes.addressof(self._struct)
            self.call = _fmi_step.step
            return
        # The Python implementation picks the cheapest numpy gather for the layout and, where the columns are
        # contiguous, lets fmi2GetReal write straight into the history row.
        dptr = ctypes.POINTER(ctypes.c_double)
        self.set_real, self.get_real, self.do_step, self.h = inst._set_real, inst._get_real, inst._do_step, h
        self.in_vrs, self.in_vr_values, self.out_vrs = in_port.vr_array, in_port.vrs, out_port.vr_array
        self.ring, self.mask, self.in_offsets, self.in_cols = ring, mask, in_offsets, in_cols
        self.in_values, self.in_bits, self.in_buffer = in_port.values, in_port.values.view(np.uint64), in_port.buffer
        self.out_values, self.out_buffer, self.out_cols = out_port.values, out_port.buffer, out_cols
        uniform = in_port.n > 0 and bool(np.all(in_offsets == in_offsets[0]))
        self.offset = int(in_offsets[0]) if uniform else 0
        if not in_port.n:
            self.gather = 0
        elif uniform and _contiguous(in_cols):  # a slice of one row: read in place
            self.gather = 1
            a, b = int(in_cols[0]), int(in_cols[-1]) + 1
            self.in_rows = [ring[i, a:b].view(np.uint64) for i in range(rows)]  # compared as bits
            self.in_ptrs = [ctypes.cast(v.ctypes.data, dptr) for v in self.in_rows]
        else:
            self.gather = 2 if uniform else 3
        self.out_ptrs = None
        if out_cols is not None and _contiguous(out_cols):
            a = int(out_cols[0])
            self.out_ptrs = [ctypes.cast(ring[i, a:].ctypes.data, dptr) for i in range(rows)]
        self.progress, self.ident = progress, ident
        self.last = last
        self.last_bytes = last.tobytes()
        self.changed = np.zeros(in_port.n, dtype=bool)
        self.all_changed = np.ones(in_port.n, dtype=bool).tobytes()
        self.state = self
        self.call = _python_step

    def last_given(self) -> np.ndarray:
        """The input values last given to the FMU (a copy; never-set inputs show as NaN)."""
        bits = (self._last.view(np.uint64) if self.implementation == "c" else self.last).copy()
        out = bits.view(np.float64).copy()
        out[bits == NEVER_SET_BITS] = np.nan
        return out


def _python_step(s: StepKernel, k: int, t: float) -> int:
    """StepKernel.call without the compiled kernel, with the same semantics and return codes."""
    if s.progress is not None:
        s.progress[0] = k
        s.progress[1] = s.ident
    if s.n_in:
        g = s.gather
        if g == 1:
            row = (k + s.offset) & s.mask
            bits, pointer = s.in_rows[row], s.in_ptrs[row]
        else:
            bits, pointer = s.in_bits, s.in_buffer
            if g == 2:
                s.ring[(k + s.offset) & s.mask].take(s.in_cols, out=s.in_values)
            else:
                s.in_values[:] = s.ring[(k + s.in_offsets) & s.mask, s.in_cols]
        current = bits.tobytes()
        if current != s.last_bytes:  # something changed: set exactly what changed
            if np.not_equal(bits, s.last, s.changed).tobytes() == s.all_changed:
                status = s.set_real(s.c, s.in_vrs, s.n_in, pointer)
            else:
                index = np.flatnonzero(s.changed)
                status = s.inst.set_real_status(s.in_vr_values[index], bits[index].view(np.float64))
            if status > 1:
                return 16 | status
            s.last[:] = bits
            s.last_bytes = current
    status = s.do_step(s.c, t, s.h, 1)
    if status > 1:
        return 32 | status
    if s.n_out:
        if s.out_ptrs is not None:
            status = s.get_real(s.c, s.out_vrs, s.n_out, s.out_ptrs[(k + 1) & s.mask])
        else:
            status = s.get_real(s.c, s.out_vrs, s.n_out, s.out_buffer)
            if status <= 1 and s.out_cols is not None:
                s.ring[(k + 1) & s.mask, s.out_cols] = s.out_values
        if status > 1:
            return 48 | status
    return 0
