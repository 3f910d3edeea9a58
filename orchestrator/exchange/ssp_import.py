"""An SSP 1.0 or 2.0 archive as a scenario: ``orchestrator run SYSTEM.ssp``.

:func:`ssp_scenario` reads ``SystemStructure.ssd`` (checked against the SSP 1.0 schema fmpy ships), extracts the
archive into this process's FMU extraction folder, and returns the mapping a scenario file would hold, with the
line of the .ssd element behind every key (the error messages cite them). What is read:

* components (FMUs, ``application/x-fmu-sharedlibrary``) with their step (``osp:StepSizeHint``, libcosim's
  annotation) and parameter bindings: ``.ssv`` parameter sets in the archive or inline, ``prefix``, a parameter
  mapping (``.ssm``, in the archive or inline) with renaming and linear transformations; bindings of the system
  itself with hierarchical names (``plant.mass``), which take precedence, as the standard says; a name that
  matches no variable of the FMU is ignored, as the standard says, with a note;
* connections between component connectors (no transformations: the master has none);
* the DefaultExperiment (start and stop time) and the base step (``osp:FixedStepAlgorithm baseStepSize``, else the
  smallest step hint);
* this tool's own annotation (written by ``orchestrator export``): algorithm, seed, recording, divergence limit;
* of SSP 2.0 (ssp2.py), for FMI 3.0 components: the FMI 3 types, array connectors and parameters (values in
  row-major order), connections of whole arrays and of elements by their indices.

Not read (an error names them): nested systems, signal dictionaries, system connectors, connection
transformations, components that are not FMUs, units other than the FMU's own, Enumeration and Binary values,
String arrays; of SSP 2.0 also clocks and structural parameters (the schema check of its SSP 1.0 form names them).
"""
from __future__ import annotations

import hashlib
import re
import sys
import zipfile
from pathlib import Path, PurePosixPath
from typing import Any
from urllib.parse import unquote, urlparse

from orchestrator.errors import ScenarioError, UserError
from orchestrator.exchange.ssp2 import FLOATS, INTEGERS, as_ssp1, fmi3_variables

SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"
SSD = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSV = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
SSM = "http://ssp-standard.org/SSP1/SystemStructureParameterMapping"
OSP = "http://opensimulationplatform.com/SSP/OSPAnnotations"
QCS = "https://github.com/quadrotor-cosim/ssp-annotations"
NS = {"ssc": SSC, "ssd": SSD, "ssv": SSV, "ssm": SSM}

SSD_NAME = "SystemStructure.ssd"
MAX_XML_BYTES = 16 << 20
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


class _Reader:
    def __init__(self, path: Path, folder: Path):
        self.path, self.folder = path, folder
        self.lines: dict[tuple, int] = {}
        self.notes: list[str] = []

    def error(self, line: int | None, problem: str, file: str = SSD_NAME) -> ScenarioError:
        where = f"{file}, line {line}" if line else file
        return ScenarioError(str(self.path), "", f"{where}: {problem}")

    def xml(self, name: str, schema: str, line: int | None = None):
        from lxml import etree

        target = self.member(name, line)
        if not target.is_file():
            raise self.error(line, f"{name} is not in the archive")
        if target.stat().st_size > MAX_XML_BYTES:
            raise self.error(line, f"{name} is larger than {MAX_XML_BYTES >> 20} MiB")
        parser = etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=False, load_dtd=False)
        try:
            root = etree.parse(str(target), parser).getroot()
        except etree.XMLSyntaxError as exc:
            raise self.error(None, f"not well-formed XML: {exc}", name) from None
        problems = _schema_problems(root, schema)
        if problems:
            what = "SSP 1.0 schema" if not (root.get("version") or "").startswith("2.") else \
                "SSP 1.0 schema in its SSP 1.0 form (of SSP 2.0, this master reads FMI 3 types, dimensions and " \
                "connection indices)"
            raise self.error(None, f"does not follow the {what} (" + "; ".join(problems[:3]) + ")", name)
        return root

    def member(self, name: str, line: int | None = None, base: str = "") -> Path:
        """A file of the extracted archive named by a relative URI (resolved against ``base``, a member path)."""
        parsed = urlparse(name)
        if parsed.scheme or parsed.netloc:
            raise self.error(line, f"{name!r}: only files inside the archive (relative paths) can be read")
        rel = PurePosixPath(base).parent / unquote(parsed.path) if base else PurePosixPath(unquote(parsed.path))
        parts: list[str] = []
        for part in rel.parts:
            if part == "..":
                if not parts:
                    raise self.error(line, f"{name!r} points outside the archive")
                parts.pop()
            elif part not in (".", "/"):
                parts.append(part)
        return self.folder.joinpath(*parts)


def _schema_problems(root, schema: str) -> list[str]:
    import fmpy
    from lxml import etree

    xsd = etree.XMLSchema(file=str(Path(fmpy.__file__).parent / "ssp" / "schema" / schema))
    if (root.get("version") or "").startswith("2."):
        root = as_ssp1(root)
    if xsd.validate(root):
        return []
    return [f"line {e.line}: {e.message}" for e in xsd.error_log]


def _extract(path: Path) -> Path:
    """The archive's files in this process's extraction folder (removed at exit), within the archive limits of
    orchestrator/fmi/fmu.py (member count and sizes, names, links)."""
    from orchestrator.fmi.fmu import check_archive, extract_archive, extraction_root

    try:
        if not path.is_file():
            raise UserError(f"{path} is not a regular file (an SSP archive)")
        with open(path, "rb") as f:  # in chunks: an archive may be GBs
            digest = hashlib.file_digest(f, "sha256").hexdigest()[:16]
        archive = zipfile.ZipFile(path)
    except (OSError, zipfile.BadZipFile) as exc:
        raise UserError(f"{path} is not a readable SSP archive (a zip file): {exc}") from None
    folder = extraction_root() / f"ssp_{digest}"
    with archive:
        check_archive(archive, path, "SSP archive")
        if SSD_NAME not in archive.namelist():
            raise UserError(f"{path}: an SSP archive holds {SSD_NAME} at its top level; this one does not")
    if not (folder / SSD_NAME).is_file():
        extract_archive(path, folder, "SSP archive")
    return folder


def ssp_scenario(path: str | Path) -> tuple[dict[str, Any], dict[tuple, int], Path]:
    """The scenario mapping of an SSP archive, the .ssd line of each key, and the folder the archive was extracted
    to (the components' ``fmu`` entries are absolute paths in it)."""
    path = Path(path)
    folder = _extract(path)
    r = _Reader(path, folder)
    root = r.xml(SSD_NAME, "SystemStructureDescription.xsd")
    system = root.find("ssd:System", NS)
    raw: dict[str, Any] = {"name": root.get("name") or path.stem}
    lines = r.lines

    for tag, what in (("ssd:Connectors/ssd:Connector", "connectors of the system itself"),
                      ("ssd:Elements/ssd:System", "nested systems"),
                      ("ssd:Elements/ssd:SignalDictionaryReference", "signal dictionaries"),
                      ("ssd:SignalDictionaries", "signal dictionaries")):
        found = system.find(tag, NS)
        if found is not None:
            raise r.error(found.sourceline, f"{what} are not supported; this master runs one flat system of FMU "
                                            f"components")

    components: dict[str, Any] = {}
    models: dict[str, Any] = {}
    hints: list[float] = []
    for e in system.findall("ssd:Elements/ssd:Component", NS):
        name = e.get("name")
        if not _NAME.match(name or ""):
            raise r.error(e.sourceline, f"component name {name!r}: this master needs names made of letters, digits "
                                        f"and _ (not starting with a digit)")
        if name in components:
            raise r.error(e.sourceline, f"component {name!r} is declared twice")
        kind = e.get("type", "application/x-fmu-sharedlibrary")
        if kind != "application/x-fmu-sharedlibrary":
            raise r.error(e.sourceline, f"component {name!r} has type {kind!r}; only FMUs "
                                        f"(application/x-fmu-sharedlibrary) can be run")
        fmu = r.member(e.get("source"), e.sourceline)
        if not fmu.is_file():
            raise r.error(e.sourceline, f"component {name!r}: its source {e.get('source')!r} is not in the archive")
        entry: dict[str, Any] = {"fmu": str(fmu)}
        lines[("components", name)] = lines[("components", name, "fmu")] = e.sourceline
        hint = e.find(f"ssd:Annotations/ssc:Annotation[@type='com.opensimulationplatform']/{{{OSP}}}StepSizeHint",
                      NS)
        if hint is not None:
            entry["step"] = _number(r, hint, "value")
            hints.append(entry["step"])
            lines[("components", name, "step")] = hint.sourceline
        ours = e.find(f"ssd:Annotations/ssc:Annotation[@type='org.quadrotor-cosim']/{{{QCS}}}DirectFeedthrough", NS)
        if ours is not None and ours.get("value") in ("true", "false"):
            entry["direct_feedthrough"] = ours.get("value") == "true"
        components[name] = entry
        models[name] = _model(r, fmu, e.sourceline)

    values: dict[str, dict[str, tuple[Any, int]]] = {n: {} for n in components}
    for e in system.findall("ssd:Elements/ssd:Component", NS):
        for var, value, line in _bindings(r, e):
            values[e.get("name")][var] = (value, line)
    for var, value, line in _bindings(r, system):  # the system's own bindings take precedence
        comp, _, name = var.partition(".")
        if comp in values and name:
            values[comp][name] = (value, line)
        else:
            r.notes.append(f"{SSD_NAME}, line {line}: the system's parameter {var!r} names no component variable "
                           f"(ignored, as SSP says)")
    for name, vals in values.items():
        model = models[name]
        if model.fmi_version == "3.0":
            vals = _fmi3_elements(r, name, Path(components[name]["fmu"]), vals)
        for var, (value, line) in vals.items():
            v = model.variables.get(var)
            if isinstance(value, list) and v is not None:
                raise r.error(line, f"{name}.{var}: {len(value)} values for one scalar variable")
            if v is None:
                r.notes.append(f"{SSD_NAME}, line {line}: {name} ({model.model_identifier}) has no variable {var!r} "
                               f"(ignored, as SSP says)")
                continue
            section = "parameters" if v.causality == "parameter" else "start"
            components[name].setdefault(section, {})[var] = value
            lines[("components", name, section, var)] = line
    raw["components"] = components

    connections = []
    for i, c in enumerate(system.findall("ssd:Connections/ssd:Connection", NS)):
        if c.get("startElement") is None or c.get("endElement") is None:
            raise r.error(c.sourceline, "a connection to a connector of the system itself is not supported")
        for t in ("LinearTransformation", "BooleanMappingTransformation", "IntegerMappingTransformation",
                  "EnumerationMappingTransformation"):
            if c.find(f"ssc:{t}", NS) is not None:
                raise r.error(c.sourceline, f"connection {c.get('startElement')}.{c.get('startConnector')} -> "
                                            f"{c.get('endElement')}.{c.get('endConnector')} has a {t}; this master "
                                            f"connects values unchanged")
        connections.append({"from": _endpoint(r, c, "start", models), "to": _endpoint(r, c, "end", models)})
        lines[("connections", i)] = lines[("connections", i, "from")] = lines[("connections", i, "to")] = c.sourceline
    raw["connections"] = connections

    experiment = root.find("ssd:DefaultExperiment", NS)
    if experiment is not None:
        for attr, key in (("startTime", "start_time"), ("stopTime", "stop_time")):
            if experiment.get(attr) is not None:
                raw[key] = _number(r, experiment, attr)
                lines[(key,)] = experiment.sourceline
        algorithm = experiment.find(f"ssd:Annotations/ssc:Annotation[@type='com.opensimulationplatform']/"
                                    f"{{{OSP}}}Algorithm/{{{OSP}}}FixedStepAlgorithm", NS)
        if algorithm is not None and algorithm.get("baseStepSize") is not None:
            raw["base_step"] = _number(r, algorithm, "baseStepSize")
            lines[("base_step",)] = algorithm.sourceline
    if "base_step" not in raw and hints:
        raw["base_step"] = min(hints)

    ours = root.find(f"ssd:Annotations/ssc:Annotation[@type='org.quadrotor-cosim']/{{{QCS}}}Scenario", NS)
    if ours is not None:
        _our_annotation(r, ours, raw)

    for note in r.notes:
        print(f"note: {path}: {note}", file=sys.stderr)
    return raw, lines, folder


def _endpoint(r: _Reader, c, end: str, models: dict) -> str:
    """The master's name of a connection's start or end: ``element.connector``, and of one element of an FMI 3
    array ``element.connector[i,j]`` from its indices (SSP 2.0: one per dimension, from 1 as FMI 3 names them)."""
    element, connector, indices = c.get(f"{end}Element"), c.get(f"{end}Connector"), c.get(f"{end}Indices")
    if indices is None:
        return f"{element}.{connector}"
    model = models.get(element)
    if model is None or model.fmi_version != "3.0":
        raise r.error(c.sourceline, f"{end}Indices={indices!r} on {element}.{connector}: indices select an element "
                                    f"of an FMI 3.0 array, and {element} is "
                                    f"{'no component' if model is None else 'an FMI 2.0 FMU'}")
    var = fmi3_variables(model.path).get(connector)
    numbers = indices.split()
    if var is None or len(numbers) != len(var.shape) or not all(
            n.isdigit() and 1 <= int(n) <= size for n, size in zip(numbers, var.shape)):
        shape = "no such variable" if var is None else \
            f"{'a scalar' if not var.shape else 'an array of shape ' + 'x'.join(map(str, var.shape))}"
        raise r.error(c.sourceline, f"{end}Indices={indices!r} on {element}.{connector} ({shape}): expected one "
                                    f"index per dimension, each from 1 to its size")
    return f"{element}.{var.element(tuple(int(n) for n in numbers))}"


def _fmi3_elements(r: _Reader, name: str, fmu: Path, vals: dict[str, tuple[Any, int]]) -> dict[str, tuple[Any, int]]:
    """An FMI 3.0 component's parameter values by the master's element names: an array parameter's values (a
    list, row-major) spread over its elements."""
    variables = fmi3_variables(fmu)
    out: dict[str, tuple[Any, int]] = {}
    for var, (value, line) in vals.items():
        v = variables.get(var)
        if v is None or not v.shape:
            out[var] = (value, line)
            continue
        given = value if isinstance(value, list) else [value]
        if len(given) != len(v.elements):
            raise r.error(line, f"{name}.{var} is an array of shape {'x'.join(map(str, v.shape))} "
                                f"({len(v.elements)} values, row-major); the parameter gives {len(given)}")
        out.update({element: (x, line) for element, x in zip(v.elements, given)})
    return out


def _our_annotation(r: _Reader, e, raw: dict) -> None:
    """What ``orchestrator export`` keeps for this tool only: the original scenario's run settings."""
    if e.get("algorithm") in ("gauss-seidel", "jacobi"):
        raw["algorithm"] = e.get("algorithm")
    if e.get("delayRounding") in ("error", "nearest"):
        raw["delay_rounding"] = e.get("delayRounding")
    if e.get("seed") is not None:
        try:
            raw["seed"] = int(e.get("seed"))
        except ValueError:
            raise r.error(e.sourceline, f"seed {e.get('seed')!r} is not a whole number") from None
    if e.get("divergenceLimit") is not None:
        raw["divergence_limit"] = _number(r, e, "divergenceLimit")
    record: dict[str, Any] = {}
    if e.get("recordInterval") is not None:
        record["interval"] = _number(r, e, "recordInterval")
    variables = [x.get("variable") for x in e.findall(f"{{{QCS}}}Record")]
    if variables:
        record["variables"] = variables
    if record:
        raw["record"] = record
        r.lines[("record",)] = e.sourceline


def _number(r: _Reader, e, attr: str, file: str = SSD_NAME) -> float:
    text = e.get(attr)
    try:
        return float(text)
    except (TypeError, ValueError):
        raise r.error(e.sourceline, f"{attr}={text!r} is not a number", file) from None


def _model(r: _Reader, fmu: Path, line: int):
    from orchestrator.fmi.fmu import load_model

    try:
        return load_model(fmu)
    except UserError as exc:
        raise r.error(line, str(exc)) from None


def _bindings(r: _Reader, element) -> list[tuple[str, Any, int]]:
    """(name, value, .ssd line) of every parameter an element's ParameterBindings give, later bindings last."""
    out = []
    for b in element.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS):
        line = b.sourceline
        kind = b.get("type", "application/x-ssp-parameter-set")
        if kind != "application/x-ssp-parameter-set":
            raise r.error(line, f"parameter binding of type {kind!r}: only SSP parameter sets "
                                f"(application/x-ssp-parameter-set) can be read")
        if b.get("sourceBase", "SSD") != "SSD":
            raise r.error(line, "parameter binding with sourceBase='component' (a file inside the FMU) is not "
                                "supported; put the parameter set into the archive")
        if b.get("source") is not None:
            ssv = b.get("source")
            root = r.xml(_member_name(r, ssv, line), "SystemStructureParameterValues.xsd", line)
            file = ssv
        else:
            root = b.find("ssd:ParameterValues/ssv:ParameterSet", NS)
            file = SSD_NAME
            if root is None:
                continue
        mapping = _mapping(r, b)
        prefix = b.get("prefix", "")
        for p in root.findall("ssv:Parameters/ssv:Parameter", NS):
            name = prefix + p.get("name")
            value = _value(r, p, file)
            if name in mapping:
                target, transform = mapping[name]
                if transform is not None:
                    if not isinstance(value, float):
                        raise r.error(line, f"parameter {name!r}: a linear transformation applies to Real values "
                                            f"only")
                    value = transform[0] * value + transform[1]
                name = target
            out.append((name, value, line))
    return out


def _member_name(r: _Reader, uri: str, line: int) -> str:
    return str(r.member(uri, line).relative_to(r.folder))


def _value(r: _Reader, p, file: str) -> Any:
    """A parameter's value; of an SSP 2.0 array parameter (ssc:Dimension) or value list, the list of them."""
    for kind in ("Real", "Integer", "Boolean", "String", "Enumeration", "Binary") + FLOATS + INTEGERS:
        e = p.find(f"ssv:{kind}", NS)
        if e is None:
            continue
        if kind in ("String", "Enumeration", "Binary"):
            if kind == "String" and e.find("ssv:Value", NS) is None and e.get("value") is not None:
                return e.get("value")
            raise r.error(e.sourceline, f"parameter {p.get('name')!r}: {kind} values are not supported"
                                        f"{' (of String: scalar ones only)' if kind == 'String' else ''}", file)
        items = (e.get("value") or "").split()
        try:
            if kind in ("Real",) + FLOATS:
                values = [float(x) for x in items]
            elif kind == "Boolean":
                values = [{"true": True, "1": True, "false": False, "0": False}[x] for x in items]
            else:
                values = [int(x) for x in items]
        except (KeyError, ValueError):
            raise r.error(e.sourceline, f"parameter {p.get('name')!r}: value={e.get('value')!r} is not a list of "
                                        f"{kind} values", file) from None
        array = p.find("ssc:Dimension", NS) is not None
        if not values or (len(values) > 1 and not array):
            raise r.error(e.sourceline, f"parameter {p.get('name')!r}: value={e.get('value')!r} must be one "
                                        f"{kind} value (a list only with Dimension elements)", file)
        return values if array else values[0]
    raise r.error(p.sourceline, f"parameter {p.get('name')!r} has no value", file)


def _mapping(r: _Reader, binding) -> dict[str, tuple[str, tuple[float, float] | None]]:
    """source name -> (target name, (factor, offset) or None) of a binding's ParameterMapping."""
    m = binding.find("ssd:ParameterMapping", NS)
    if m is None:
        return {}
    if m.get("source") is not None:
        if m.get("sourceBase", "SSD") != "SSD":
            raise r.error(m.sourceline, "a parameter mapping with sourceBase='component' is not supported")
        root = r.xml(_member_name(r, m.get("source"), m.sourceline), "SystemStructureParameterMapping.xsd",
                     m.sourceline)
        file = m.get("source")
    else:
        root = m.find("ssm:ParameterMapping", NS)
        file = SSD_NAME
        if root is None:
            return {}
    out = {}
    for entry in root.findall("ssm:MappingEntry", NS):
        transform = None
        for child in entry:
            tag = child.tag.split("}")[-1] if isinstance(child.tag, str) else ""
            if tag == "LinearTransformation":
                transform = (float(child.get("factor", 1.0)), float(child.get("offset", 0.0)))
            elif tag and tag != "Annotations":
                raise r.error(child.sourceline, f"mapping entry {entry.get('source')!r}: {tag} is not supported "
                                                f"(only LinearTransformation)", file)
        out[entry.get("source")] = (entry.get("target"), transform)
    return out
