"""SSP 2.0 beside SSP 1.0: what an archive with FMI 3.0 components says, on both sides (ssp_export, ssp_import).

SSP 1.0 names connectors and parameters after FMI 2.0 ScalarVariables and knows five types (Real, Integer,
Boolean, String, Enumeration). An FMI 3.0 FMU has neither: its variables are typed Float64, Int32, ... and may be
arrays, and SSP 2.0 (the same namespaces, ``version="2.0"``) says so: a connector or parameter names the FMI 3
variable, carries its FMI 3 type and, for an array, its ``ssc:Dimension`` sizes; a connection to one element
gives its indices (``startIndices``/``endIndices``, one per dimension, from 1 as FMI 3 names elements:
``startConnector="p" startIndices="2"`` is the master's ``p[2]``); an array parameter's values are a
space-separated list in row-major order, as FMI 3 serializes arrays.

The master addresses each element of an FMI 3 array as a variable of its own (fmu.Fmi3Layout). This module maps
between those element names and (FMI 3 variable, indices), from the FMU's own model description, and holds the
schema check of an SSP 2.0 document: the SSP 1.0 schema fmpy ships, applied after the SSP 2.0 additions this
tool reads (the FMI 3 types, dimensions, indices) are mapped to their 1.0 forms; any other 2.0 construct (clocks,
structural parameters) fails that check, naming it.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path

SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"
SSD = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSV = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"

#: the SSP 2.0 types of FMI 3.0 variables (SSP 2.0, 4.x "Connector types"; an Enumeration stays one)
FLOATS = ("Float64", "Float32")
INTEGERS = ("Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64")
#: their SSP 1.0 counterparts, for the schema check of an SSP 2.0 document
SSP1_TYPE = {**{t: "Real" for t in FLOATS}, **{t: "Integer" for t in INTEGERS}}


@dataclass(frozen=True)
class Fmi3Variable:
    name: str
    type: str  # Float64, Int32, Boolean, ...
    causality: str
    shape: tuple[int, ...]  # () a scalar
    elements: tuple[str, ...]  # the master's element names, row-major (the variable's own name for a scalar)

    def element(self, indices: tuple[int, ...]) -> str:
        return f"{self.name}[{','.join(map(str, indices))}]"


_read: dict[tuple[str, int, int], dict[str, Fmi3Variable]] = {}


def fmi3_variables(fmu: Path) -> dict[str, Fmi3Variable]:
    """The variables of an FMI 3.0 FMU by name, with their element names as fmu._fmi3_model makes them."""
    from fmpy import read_model_description

    stat = Path(fmu).stat()
    key = (str(fmu), stat.st_mtime_ns, stat.st_size)
    if key not in _read:
        md = read_model_description(str(fmu), validate=False)
        variables = {}
        for v in md.modelVariables:
            shape = tuple(int(d.start) if d.start is not None else int(d.variable.start) for d in v.dimensions)
            names = (v.name,) if not shape else tuple(
                f"{v.name}[{','.join(str(i + 1) for i in index)}]"
                for index in itertools.product(*map(range, shape)))
            variables[v.name] = Fmi3Variable(v.name, v.type, v.causality or "local", shape, names)
        _read[key] = variables
    return _read[key]


def by_element(variables: dict[str, Fmi3Variable]) -> dict[str, tuple[Fmi3Variable, tuple[int, ...] | None]]:
    """The master's element name -> (its FMI 3 variable, its indices; None for a scalar)."""
    out = {}
    for var in variables.values():
        if not var.shape:
            out[var.name] = (var, None)
            continue
        for name, index in zip(var.elements, itertools.product(*(range(1, n + 1) for n in var.shape))):
            out[name] = (var, index)
    return out


def as_ssp1(root):
    """A copy of an SSD or SSV document of version 2.x with the SSP 2.0 additions this tool reads in their SSP 1.0
    forms (for the SSP 1.0 schema check only): version 1.0, the FMI 3 types as Real or Integer, no dimensions or
    connection indices, an array parameter's value list as its first value (its values are read, and each one
    checked, by ssp_import)."""
    import copy

    root = copy.deepcopy(root)
    root.set("version", "1.0")
    for e in list(root.iter()):
        if not isinstance(e.tag, str):
            continue
        namespace, _, local = e.tag[1:].partition("}")
        if local in SSP1_TYPE and namespace in (SSC, SSV):
            e.tag = f"{{{namespace}}}{SSP1_TYPE[local]}"
            if "value" in e.attrib and e.get("value").split():
                e.set("value", e.get("value").split()[0])
        elif local == "Dimension" and namespace == SSC:
            e.getparent().remove(e)
        elif local in ("Real", "Integer", "Boolean") and namespace == SSV and e.get("value"):
            e.set("value", e.get("value").split()[0])
        for attr in ("startIndices", "endIndices"):
            e.attrib.pop(attr, None)
        if local == "ParameterSet" and namespace == SSV:
            e.set("version", "1.0")
    return root
