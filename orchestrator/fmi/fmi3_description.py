"""The FMI 3.0 model description of a native twin, generated from its FMI 2.0 modelDescription.xml (issue 22), so
that the two cannot drift: the indexed scalars ``x[1]..x[n]`` (and ``K[1,1]..K[r,c]``, row-major) become one
array variable with its Dimensions, at the value reference of its first element (the FMI 3 wrapper,
fmus/native/common/qcs_fmi3_twin.h, addresses an array there); the types map Real -> Float64, Integer -> Int32,
Boolean -> Boolean, String -> String; units, bounds, start values, descriptions, causality and variability are
copied (``initial`` where it is not FMI 3's default). The independent variable FMI 3 wants declared is ``time``
at the value reference after the last one. Outputs and initial unknowns keep their dependencies, mapped onto
the array variables (an FMI 2 InitialUnknown without a list depends on every known, as its FMI 3 one without a
list does). The vendor annotations (the parameter checks) move to an Annotation of the same tool."""
from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import escape, quoteattr

from orchestrator.errors import UserError

FMI3_TYPES = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "String": "String"}
_ELEMENT = re.compile(r"^(?P<base>.+)\[(?P<i>\d+)(?:,(?P<j>\d+))?\]$")
_SHARED = ("description", "causality", "variability", "initial")  # equal over an array's elements
_TYPE_SHARED = ("unit", "min", "max", "quantity", "displayUnit", "nominal")
# FMI 3's default `initial` of a causality (left out when the FMI 2 description says the same)
_DEFAULT_INITIAL = {"parameter": "exact", "output": "calculated", "local": "calculated"}


@dataclass
class _Variable:
    name: str
    vr: int
    type: str  # the FMI 2 type element name
    attrs: dict[str, str]
    type_attrs: dict[str, str]
    starts: list[str] = field(default_factory=list)
    shape: tuple[int, ...] = ()  # () a scalar; (n,) a vector; (r, c) a matrix
    indices: list[int] = field(default_factory=list)  # the FMI 2 ModelVariables indices (1-based) it collects


def _fail(source: str, what: str) -> UserError:
    return UserError(f"{source}: cannot generate the FMI 3.0 model description: {what}")


def _collect(root: ET.Element, source: str) -> list[_Variable]:
    variables: list[_Variable] = []
    arrays: dict[str, _Variable] = {}
    for index, sv in enumerate(root.iter("ScalarVariable"), start=1):
        typed = next((child for child in sv if child.tag in FMI3_TYPES), None)
        if typed is None:
            raise _fail(source, f"variable {sv.get('name')!r} has none of the types {', '.join(FMI3_TYPES)}")
        name, vr = sv.get("name", ""), int(sv.get("valueReference", "-1"))
        attrs = {k: sv.get(k) for k in _SHARED if sv.get(k) is not None}
        type_attrs = {k: typed.get(k) for k in _TYPE_SHARED if typed.get(k) is not None}
        start = typed.get("start")
        m = _ELEMENT.match(name)
        if not m:
            variables.append(_Variable(name, vr, typed.tag, attrs, type_attrs, [start] if start is not None else [],
                                       (), [index]))
            continue
        position = (int(m["i"]),) if m["j"] is None else (int(m["i"]), int(m["j"]))
        array = arrays.get(m["base"])
        if array is None:
            array = arrays[m["base"]] = _Variable(m["base"], vr, typed.tag, attrs, type_attrs, [], position, [])
            variables.append(array)
        elif (array.type, array.attrs, array.type_attrs) != (typed.tag, attrs, type_attrs) \
                or len(position) != len(array.shape) or vr != array.vr + len(array.indices):
            raise _fail(source, f"{name} differs from {m['base']}'s first element in its type, attributes or "
                                f"value reference (an FMI 3 array has consecutive value references and one type)")
        array.shape = tuple(max(a, b) for a, b in zip(array.shape, position))
        array.indices.append(index)
        if start is not None:
            array.starts.append(start)
    for var in variables:
        expected = 1
        for n in var.shape:
            expected *= n
        if var.shape and len(var.indices) != expected:
            raise _fail(source, f"{var.name} has {len(var.indices)} elements, not the {expected} of its shape "
                                f"{'x'.join(map(str, var.shape))}")
        if var.starts and len(var.starts) != len(var.indices):
            raise _fail(source, f"{var.name}: some elements have a start value and some not")
    return variables


def _variable_xml(var: _Variable) -> str:
    fmi3 = FMI3_TYPES[var.type]
    attrs = {"name": var.name, "valueReference": str(var.vr)}
    if "description" in var.attrs:
        attrs["description"] = var.attrs["description"]
    attrs["causality"] = var.attrs.get("causality", "local")
    variability = var.attrs.get("variability", "continuous")
    if variability == "continuous" and fmi3 != "Float64":
        variability = "discrete"  # only a float is continuous in FMI 3 (FMI 2 has the same rule, never reached)
    attrs["variability"] = variability
    initial = var.attrs.get("initial")
    if initial and initial != _DEFAULT_INITIAL.get(attrs["causality"]):
        attrs["initial"] = initial
    if var.starts and fmi3 != "String":
        attrs["start"] = " ".join(var.starts)
    attrs.update(var.type_attrs)
    head = f"    <{fmi3} " + " ".join(f"{k}={quoteattr(v)}" for k, v in attrs.items())
    children = [f'      <Dimension start="{n}"/>' for n in var.shape]
    if fmi3 == "String":
        children = [f"      <Start value={quoteattr(s)}/>" for s in var.starts] + children
    if not children:
        return head + "/>"
    return "\n".join([head + ">", *children, f"    </{fmi3}>"])


def _dependencies(unknown: ET.Element, vr_of_index: dict[int, int]) -> str:
    """The Output/InitialUnknown attributes after its valueReference: the dependency list on the FMI 3
    variables (duplicates of one array merged; an array's kind the first of its elements')."""
    listed = unknown.get("dependencies")
    if listed is None:
        return ""
    kinds = (unknown.get("dependenciesKind") or "").split()
    merged: dict[int, str] = {}
    for k, index in enumerate(listed.split()):
        merged.setdefault(vr_of_index[int(index)], kinds[k] if k < len(kinds) else "dependent")
    text = f' dependencies="{" ".join(map(str, merged))}"'
    if unknown.get("dependenciesKind") is not None:
        text += f' dependenciesKind="{" ".join(merged.values())}"'
    return text


def _structure(root: ET.Element, variables: list[_Variable], source: str) -> list[str]:
    vr_of_index = {i: var.vr for var in variables for i in var.indices}
    lines = []
    for section, tag in (("Outputs", "Output"), ("InitialUnknowns", "InitialUnknown")):
        seen: dict[int, str] = {}
        for unknown in root.findall(f"ModelStructure/{section}/Unknown"):
            index = int(unknown.get("index", "0"))
            if index not in vr_of_index:
                raise _fail(source, f"ModelStructure/{section} names index {index}, not a variable")
            vr, deps = vr_of_index[index], _dependencies(unknown, vr_of_index)
            if seen.setdefault(vr, deps) != deps:
                raise _fail(source, f"the elements of the array at value reference {vr} have different "
                                    f"{section} dependencies")
        lines += [f'    <{tag} valueReference="{vr}"{deps}/>' for vr, deps in seen.items()]
    return lines


def _element_xml(element: ET.Element, indent: str) -> str:
    ET.indent(element, space="  ", level=0)
    text = ET.tostring(element, encoding="unicode").strip().replace(" />", "/>")
    return "\n".join(indent + line for line in text.splitlines())


def fmi3_model_description(fmi2_description: Path, binary: str = "the FMI 3 wrapper is fmi3_*.c beside it") -> str:
    """The FMI 3.0 modelDescription.xml of the FMU whose FMI 2.0 one is ``fmi2_description`` (a native twin's, or
    a pythonfmu FMU's); ``binary`` says in its header comment where the FMI 3 binary comes from."""
    source = str(fmi2_description)
    try:
        root = ET.fromstring(Path(fmi2_description).read_bytes())
    except ET.ParseError as exc:
        raise _fail(source, f"not well-formed XML: {exc}") from None
    cosim = root.find("CoSimulation")
    if root.get("fmiVersion") != "2.0" or cosim is None or not root.get("guid"):
        raise _fail(source, "expected an FMI 2.0 co-simulation model description with a guid")
    variables = _collect(root, source)
    time_vr = max(var.vr + max(len(var.indices), 1) - 1 for var in variables) + 1
    model = root.get("modelName", "")

    def flag(name: str, fmi2_name: str | None = None, default: str = "false") -> str:
        return f'    {name}="{cosim.get(fmi2_name or name, default)}"'

    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f"<!-- The FMI 3.0 {escape(model)}, generated by orchestrator/fmi/fmi3_description.py from its FMI 2.0 "
             f"modelDescription.xml (the indexed\n     scalars as arrays at the value reference of their first "
             f"element, the time at {time_vr}); {binary}. -->",
             "<fmiModelDescription", '  fmiVersion="3.0"', f"  modelName={quoteattr(model)}",
             f"  instantiationToken={quoteattr(root.get('guid'))}"]
    if root.get("description"):
        lines.append(f"  description={quoteattr(root.get('description') + ', FMI 3.0')}")
    for name in ("author", "version", "copyright", "license", "generationTool", "variableNamingConvention"):
        if root.get(name):
            lines.append(f"  {name}={quoteattr(root.get(name))}")
    lines[-1] += ">"
    lines += ["  <CoSimulation", f"    modelIdentifier={quoteattr(cosim.get('modelIdentifier'))}",
              flag("needsExecutionTool"), flag("canBeInstantiatedOnlyOncePerProcess"),
              flag("canGetAndSetFMUState", "canGetAndSetFMUstate"),
              flag("canSerializeFMUState", "canSerializeFMUstate"),
              flag("providesDirectionalDerivatives", "providesDirectionalDerivative"),
              '    providesAdjointDerivatives="false"', '    providesPerElementDependencies="false"',
              flag("canHandleVariableCommunicationStepSize"), flag("maxOutputDerivativeOrder", default="0"),
              '    providesIntermediateUpdate="false"', '    mightReturnEarlyFromDoStep="false"',
              '    canReturnEarlyAfterIntermediateUpdate="false"', '    hasEventMode="false"',
              '    providesEvaluateDiscreteStates="false"/>']
    for section in ("UnitDefinitions", "LogCategories", "DefaultExperiment"):
        element = root.find(section)
        if element is not None:
            lines.append(_element_xml(element, "  "))
    lines += ["  <ModelVariables>",
              f'    <Float64 name="time" valueReference="{time_vr}" causality="independent" '
              f'variability="continuous" description="simulation time"/>',
              *map(_variable_xml, variables), "  </ModelVariables>",
              "  <ModelStructure>", *_structure(root, variables, source), "  </ModelStructure>"]
    tools = root.findall("VendorAnnotations/Tool")
    if tools:  # FMI 3 puts them last
        lines.append("  <Annotations>")
        for tool in tools:
            tool.tag = "Annotation"
            tool.attrib = {"type": tool.get("name")}
            lines.append(_element_xml(tool, "    "))
        lines.append("  </Annotations>")
    lines.append("</fmiModelDescription>")
    return "\n".join(lines) + "\n"
