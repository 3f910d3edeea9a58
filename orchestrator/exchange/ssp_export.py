"""A resolved system for other hosts, as ``orchestrator export`` writes it (the command is orchestrator/cli/export.py).

The export reads the resolved System (orchestrator/scenario/system.py) only: its components with their FMU files, steps
and values (parameters, start values and the derived seeds), its element-wise connections with their delays on the
grid, the base step and the time span. Two formats:

* SSP 1.0 (``.ssp``, a zip): ``SystemStructure.ssd``, the FMUs under ``resources/``, one ``.ssv`` parameter set per
  component bound to it, each component's step as libcosim reads it (``osp:StepSizeHint``) and the base step in the
  DefaultExperiment (``osp:FixedStepAlgorithm``). The .ssd validates against the SSP 1.0 schema fmpy ships. A
  system with FMI 3.0 components is SSP 2.0 (ssp2.py): their connectors and parameter sets name the FMI 3
  variables, with their FMI 3 types and dimensions, and a connection to an array element gives its indices.
* OSP (a folder): ``OspSystemStructure.xml`` for libcosim / cosim-cli (per-simulator ``stepSize``,
  ``InitialValues``, ``VariableConnections``) with the FMUs beside it; FMI 2.0 components only.

Neither format has a connection delay. Each delayed scenario connection goes through a DelayLine FMU of its own
(native C, built in): ``n`` elements, ``delay`` the connection's delay on the grid, ``hold_first_sample`` unless the
connection gives ``initial`` values. Stepped at the base step by a Jacobi host (set inputs at t_k, step all, then
exchange), it hands its target the source's output of ``delay`` seconds earlier, which is what this master gives a
delayed connection under ``algorithm: jacobi``. The hosts these formats are for step Jacobi; the export says so
(printed, and in an annotation), and ``orchestrator run --set algorithm=jacobi`` is the run an export reproduces.
"""
from __future__ import annotations

import re
import shutil
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from orchestrator.errors import UserError
from orchestrator.exchange.ssp2 import as_ssp1, by_element, fmi3_variables

SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"
SSD = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSV = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
#: libcosim reads its annotations by the literal prefix "osp:" (boost property_tree), so the prefix is fixed too
OSP_ANNOTATIONS = "http://opensimulationplatform.com/SSP/OSPAnnotations"
OSP_ANNOTATION_TYPE = "com.opensimulationplatform"
OSP_STRUCTURE = "http://opensimulationplatform.com/MSMI/OSPSystemStructure"
#: this tool's own annotations: what the formats cannot say (delays, the original algorithm, recording choices)
QCS = "https://github.com/quadrotor-cosim/ssp-annotations"
QCS_ANNOTATION_TYPE = "org.quadrotor-cosim"

DELAY_LINE = "DelayLine"
DELAY_LINE_WIDTH = 16  # u[1..16], y[1..16]
FORMATS = ("ssp", "osp")

ALGORITHM_NOTE = ("this master steps Gauss-Seidel by default, libcosim and most SSP hosts step Jacobi (every "
                  "component from the values of the previous communication point): an export reproduces "
                  "'orchestrator run --set algorithm=jacobi', which adds one base step of lag on every "
                  "connection into an input that feeds directly through to an output")


@dataclass
class ExportComponent:
    name: str
    fmu: Path
    step: float
    values: list[tuple[str, str, Any]]  # (variable, FMI type, value), in the FMU's declaration order
    connectors: list[tuple[str, str, str]]  # (variable, "input" | "output", FMI type)
    delay: dict[str, Any] | None = None  # a DelayLine: the scenario connection it stands for
    direct_feedthrough: bool | None = None  # the scenario's override of the FMU's output dependencies
    fmi3: bool = False  # an FMI 3.0 FMU: SSP 2.0 connectors and parameters (ssp2.py)


@dataclass
class ExportSystem:
    name: str
    start_time: float
    stop_time: float
    base_step: float
    algorithm: str
    components: list[ExportComponent]
    connections: list[tuple[str, str, str, str]]  # (source, output, target, input)
    scenario: dict[str, Any] = field(default_factory=dict)  # what only this tool reads back (annotation)
    #: components whose connected outputs libcosim publishes later than this master does (slow_feedthrough_warning)
    slow_feedthrough: list[tuple[str, float, int]] = field(default_factory=list)  # (name, step, base steps per step)

    def warnings(self) -> list[str]:
        return [slow_feedthrough_warning(name, step, ratio, self.base_step)
                for name, step, ratio in self.slow_feedthrough]


def slow_feedthrough_warning(name: str, step: float, ratio: int, base_step: float) -> str:
    """What differs for a component with direct feedthrough stepped slower than the base step. This master publishes
    its outputs one base step after its step starts (it computes and applies at once, as a feedthrough controller
    does), libcosim at the end of its step: downstream of it, libcosim runs ratio - 1 base steps later."""
    late = (ratio - 1) * base_step
    return (f"{name} has direct feedthrough and a step of {step:g} s ({ratio} base steps of {base_step:g} s): this "
            f"master shows its outputs {base_step:g} s after its step starts, libcosim at the end of its step, "
            f"{step:g} s after; every connection from {name} reaches its target {late:.6g} s later in libcosim than "
            f"in 'orchestrator run --set algorithm=jacobi' (as if its delays were {late:.6g} s longer)")


# ---------------------------------------------------------------------- the plan, from the resolved System
def plan(system) -> ExportSystem:
    """The components and connections an export writes: the System's, with a DelayLine per delayed scenario
    connection (split in groups of 16 elements, the DelayLine's width)."""
    from orchestrator.fmi.build import builtin_fmu_path

    spec = system.scenario.spec
    for name, comp in system.components.items():
        table = getattr(comp, "inputs_from", None)
        if table is not None:
            raise system.scenario.error(("components", name, "inputs_from"), "inputs read from a CSV table cannot be "
                                        "exported: SSP and OSP have no input tables (connect a source FMU instead, "
                                        "or leave the key out to export the system without them)")
        if getattr(comp, "remote", None) is not None:
            raise system.scenario.error(("components", name, "remote"), f"a remote component ({comp.remote}) "
                                        "cannot be exported: SSP and OSP archive the FMU files themselves (export "
                                        "with fmu: and the served FMU's file instead)")
    used: dict[str, set[str]] = {n: set() for n in system.components}
    for c in system.connections:
        used[c.source].add(c.source_var.name)
        used[c.target].add(c.target_var.name)
    for comp, var in system.record:
        if var.causality in ("input", "output"):
            used[comp].add(var.name)

    for c in system.connections:
        if c.channel is not None and not c.channel.model.is_plain:
            raise system.scenario.error(("connections", c.index, "channel"), "a channel with a time-varying delay, "
                                        "jitter, loss or rate reduction cannot be exported: SSP and OSP connections "
                                        "have no channel models (a constant channel delay exports as a DelayLine)")
    delayed: dict[int, list] = {}
    direct = []
    for c in system.connections:
        if c.delay_steps > 0:
            delayed.setdefault(c.index, []).append(c)
        else:
            direct.append(c)

    lines: dict[str, list[ExportComponent]] = {n: [] for n in system.components}
    connections: list[tuple[str, str, str, str]] = []
    taken = set(system.components)
    dl_path = None
    for index, elements in delayed.items():
        if dl_path is None:
            try:
                dl_path = builtin_fmu_path(DELAY_LINE)
            except KeyError:
                raise UserError(f"the scenario has delayed connections, which the export puts through the "
                                f"built-in {DELAY_LINE} FMU, but this installation has none (orchestrator fmus "
                                f"lists the built-in FMUs)") from None
        first = elements[0]
        if any(c.source_var.type != "Real" for c in elements):
            raise UserError(f"connection {index} ({first.source}.{first.source_var.name} -> {first.target}."
                            f"{first.target_var.name}) is a delayed {first.source_var.type} connection; the "
                            f"{DELAY_LINE} FMU that stands for a delay in an export carries Real signals only")
        groups = [elements[i:i + DELAY_LINE_WIDTH] for i in range(0, len(elements), DELAY_LINE_WIDTH)]
        for g, group in enumerate(groups):
            name = _unique(f"delay_{first.source}_{first.target}_{index}" + (f"_{g + 1}" if len(groups) > 1 else ""),
                           taken)
            hold = all(c.initial is None for c in group)
            values: list[tuple[str, str, Any]] = [("n", "Integer", len(group)), ("delay", "Real", first.delay),
                                                  ("hold_first_sample", "Boolean", hold)]
            if not hold:
                values += [(f"initial[{j + 1}]", "Real", 0.0 if c.initial is None else c.initial)
                           for j, c in enumerate(group)]
            connectors = [(f"u[{j + 1}]", "input", "Real") for j in range(len(group))] + \
                         [(f"y[{j + 1}]", "output", "Real") for j in range(len(group))]
            info = {"connection": index, "from": f"{first.source}.{_vector_name(group, 'source')}",
                    "to": f"{first.target}.{_vector_name(group, 'target')}", "delay": first.delay,
                    "requested_delay": first.requested_delay, "delay_steps": first.delay_steps,
                    "initial": "first sample" if hold else [c.initial for c in group]}
            lines[first.source].append(ExportComponent(name, dl_path, system.base_step, values, connectors, info))
            for j, c in enumerate(group):
                connections.append((c.source, c.source_var.name, name, f"u[{j + 1}]"))
                connections.append((name, f"y[{j + 1}]", c.target, c.target_var.name))
    connections = [(c.source, c.source_var.name, c.target, c.target_var.name) for c in direct] + connections

    components: list[ExportComponent] = []
    for name, comp in system.components.items():
        variables = comp.model.variables
        given = _whole_arrays(system, name, comp.model, comp.values) if comp.model.fmi_version == "3.0" else \
            comp.values
        values = [(v, variables[v].type, given[v]) for v in variables if v in given]
        connectors = [(v.name, v.causality, v.type) for v in variables.values() if v.name in used[name]]
        components.append(ExportComponent(name, comp.model.path, comp.step, values, connectors,
                                          direct_feedthrough=spec.components[name].direct_feedthrough,
                                          fmi3=comp.model.fmi_version == "3.0"))
        # a DelayLine right after its source: hosts that initialize in declaration order see its first sample
        components.extend(lines[name])

    sources = {c.source for c in system.connections}
    slow = [(name, comp.step, comp.step_ratio) for name, comp in system.components.items()
            if comp.step_ratio > 1 and comp.feedthrough_inputs and name in sources]
    record = [f"{c}.{v.name}" for c, v in system.record]
    scenario = {"name": system.scenario.name, "algorithm": system.algorithm, "seed": spec.seed,
                "divergence_limit": spec.divergence_limit, "delay_rounding": spec.delay_rounding,
                "record_interval": system.record_every * system.base_step, "record": record,
                "file": str(system.scenario.path), "sha256": system.scenario.hash()}
    return ExportSystem(system.scenario.name, system.start_time,
                        system.start_time + system.n_steps * system.base_step, system.base_step, system.algorithm,
                        components, connections, scenario, slow)


def _whole_arrays(system, name: str, model, values: dict[str, Any]) -> dict[str, Any]:
    """An FMI 3.0 component's values with every element of each array one of them is in (an SSP 2.0 parameter is
    a whole variable): the others at their start values, which is what fmi3Set* of the array sends for them."""
    elements = by_element(fmi3_variables(model.path))
    out = dict(values)
    for element in values:
        for other in elements[element][0].elements:
            if other in out:
                continue
            var = model.variables[other]
            if var.start is None or var.type not in ("Real", "Integer", "Boolean"):
                raise system.scenario.error(("components", name), f"{element} is given, so the SSP 2.0 parameter "
                                            f"set holds the whole array {elements[element][0].name}, but "
                                            f"{other} has no start value to complete it with (give all its "
                                            "elements)")
            out[other] = float(var.start) if var.type == "Real" else int(var.start) if var.type == "Integer" \
                else var.start.strip().lower() in ("true", "1")
    return out


def _vector_name(group, end: str) -> str:
    names = [getattr(c, f"{end}_var").name for c in group]
    if len(names) == 1:
        return names[0]
    return f"{names[0]}..{names[-1]}"


def _unique(name: str, taken: set[str]) -> str:
    base, n = name, 2
    while name in taken:
        name, n = f"{base}_{n}", n + 1
    taken.add(name)
    return name


# ---------------------------------------------------------------------- SSP
def _text(value: Any, fmi_type: str) -> str:
    if fmi_type == "Boolean":
        return "true" if value else "false"
    if fmi_type == "Real":
        return repr(float(value))  # shortest text that reads back as the same double
    return str(value)


_SSV_TYPE = {"Real": "Real", "Integer": "Integer", "Boolean": "Boolean", "String": "String",
             "Enumeration": "Integer"}


def _resource_names(export: ExportSystem) -> dict[str, str]:
    """A file name under resources/ per distinct FMU file (model identifier, numbered when two differ)."""
    names: dict[str, str] = {}
    taken: set[str] = set()
    for comp in export.components:
        key = str(comp.fmu)
        if key not in names:
            stem = re.sub(r"[^A-Za-z0-9_.-]", "_", comp.fmu.stem) or "model"
            names[key] = _unique(stem, taken) + ".fmu"
    return names


def ssd_document(export: ExportSystem, fmu_names: dict[str, str]) -> bytes:
    from lxml import etree

    nsmap = {"ssd": SSD, "ssc": SSC, "ssv": SSV, "osp": OSP_ANNOTATIONS, "qcs": QCS}
    fmi3 = {comp.name: by_element(fmi3_variables(comp.fmu)) for comp in export.components if comp.fmi3}
    _refuse_enumeration_connectors(export, fmi3)
    root = etree.Element(f"{{{SSD}}}SystemStructureDescription", nsmap=nsmap, version="2.0" if fmi3 else "1.0",
                         name=export.name, generationTool=f"quadrotor-cosim {_version()}")
    system = etree.SubElement(root, f"{{{SSD}}}System", name=export.name)
    elements = etree.SubElement(system, f"{{{SSD}}}Elements")
    for comp in export.components:
        e = etree.SubElement(elements, f"{{{SSD}}}Component", name=comp.name, source=f"resources/{fmu_names[str(comp.fmu)]}",
                             type="application/x-fmu-sharedlibrary")
        if comp.connectors:
            connectors = etree.SubElement(e, f"{{{SSD}}}Connectors")
            for var, kind, fmi_type, shape in _connectors(comp, fmi3.get(comp.name)):
                c = etree.SubElement(connectors, f"{{{SSD}}}Connector", name=var, kind=kind)
                etree.SubElement(c, f"{{{SSC}}}{fmi_type}")
                for size in shape:
                    etree.SubElement(c, f"{{{SSC}}}Dimension", size=str(size))
        if comp.values:
            bindings = etree.SubElement(e, f"{{{SSD}}}ParameterBindings")
            etree.SubElement(bindings, f"{{{SSD}}}ParameterBinding", source=f"resources/{comp.name}.ssv")
        annotations = etree.SubElement(e, f"{{{SSD}}}Annotations")
        a = etree.SubElement(annotations, f"{{{SSC}}}Annotation", type=OSP_ANNOTATION_TYPE)
        etree.SubElement(a, f"{{{OSP_ANNOTATIONS}}}StepSizeHint", value=repr(comp.step))
        if comp.direct_feedthrough is not None:  # decides the Gauss-Seidel order and reads, not Jacobi's
            a = etree.SubElement(annotations, f"{{{SSC}}}Annotation", type=QCS_ANNOTATION_TYPE)
            etree.SubElement(a, f"{{{QCS}}}DirectFeedthrough", value=_text(comp.direct_feedthrough, "Boolean"))
        if comp.delay is not None:
            a = etree.SubElement(annotations, f"{{{SSC}}}Annotation", type=QCS_ANNOTATION_TYPE)
            d = comp.delay
            initial = d["initial"] if isinstance(d["initial"], str) else " ".join(repr(x) for x in d["initial"])
            etree.SubElement(a, f"{{{QCS}}}ConnectionDelay", connection=str(d["connection"]), source=d["from"],
                             target=d["to"], delay=repr(d["delay"]), requestedDelay=repr(d["requested_delay"]),
                             delaySteps=str(d["delay_steps"]), initial=initial)
    connections = etree.SubElement(system, f"{{{SSD}}}Connections")
    for src, out, dst, inp in export.connections:
        c = etree.SubElement(connections, f"{{{SSD}}}Connection", startElement=src)
        _end(c, "start", out, fmi3.get(src))
        c.set("endElement", dst)
        _end(c, "end", inp, fmi3.get(dst))
    if not len(connections):
        system.remove(connections)
    experiment = etree.SubElement(root, f"{{{SSD}}}DefaultExperiment", startTime=repr(export.start_time),
                                  stopTime=repr(export.stop_time))
    annotations = etree.SubElement(experiment, f"{{{SSD}}}Annotations")
    a = etree.SubElement(annotations, f"{{{SSC}}}Annotation", type=OSP_ANNOTATION_TYPE)
    algorithm = etree.SubElement(a, f"{{{OSP_ANNOTATIONS}}}Algorithm")
    etree.SubElement(algorithm, f"{{{OSP_ANNOTATIONS}}}FixedStepAlgorithm", baseStepSize=repr(export.base_step))
    annotations = etree.SubElement(root, f"{{{SSD}}}Annotations")
    a = etree.SubElement(annotations, f"{{{SSC}}}Annotation", type=QCS_ANNOTATION_TYPE)
    s = export.scenario
    scenario = etree.SubElement(a, f"{{{QCS}}}Scenario", name=str(s["name"]), algorithm=s["algorithm"],
                                hostAlgorithm="jacobi", seed=str(s["seed"]), delayRounding=s["delay_rounding"],
                                recordInterval=repr(s["record_interval"]), file=s["file"], sha256=s["sha256"])
    if s["divergence_limit"] is not None:
        scenario.set("divergenceLimit", repr(float(s["divergence_limit"])))
    etree.SubElement(scenario, f"{{{QCS}}}Note").text = ALGORITHM_NOTE
    for label in s["record"]:
        etree.SubElement(scenario, f"{{{QCS}}}Record", variable=label)
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def _connectors(comp: ExportComponent, fmi3) -> list[tuple[str, str, str, tuple[int, ...]]]:
    """(name, kind, SSP type, dimensions) of a component's connectors: its variables' for FMI 2.0; for FMI 3.0 one
    per FMI 3 variable one of whose elements is used, of its FMI 3 type and shape (SSP 2.0)."""
    if fmi3 is None:
        return [(var, kind, fmi_type, ()) for var, kind, fmi_type in comp.connectors]
    out: dict[str, tuple[str, str, str, tuple[int, ...]]] = {}
    for element, kind, _ in comp.connectors:
        var = fmi3[element][0]
        out.setdefault(var.name, (var.name, kind, var.type, var.shape))
    return list(out.values())


def _end(connection, end: str, variable: str, fmi3) -> None:
    """A connection's startConnector/endConnector, and for an element of an FMI 3 array its indices."""
    if fmi3 is None or fmi3[variable][1] is None:
        connection.set(f"{end}Connector", variable)
        return
    var, indices = fmi3[variable]
    connection.set(f"{end}Connector", var.name)
    connection.set(f"{end}Indices", " ".join(map(str, indices)))


def ssv_document(comp: ExportComponent) -> bytes:
    from lxml import etree

    if comp.fmi3:
        return _ssv2_document(comp)
    root = etree.Element(f"{{{SSV}}}ParameterSet", nsmap={"ssv": SSV, "ssc": SSC}, version="1.0", name=comp.name)
    parameters = etree.SubElement(root, f"{{{SSV}}}Parameters")
    for var, fmi_type, value in comp.values:
        p = etree.SubElement(parameters, f"{{{SSV}}}Parameter", name=var)
        etree.SubElement(p, f"{{{SSV}}}{_SSV_TYPE.get(fmi_type, 'String')}", value=_text(value, fmi_type))
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def _ssv2_document(comp: ExportComponent) -> bytes:
    """An FMI 3.0 component's parameter set (SSP 2.0): one parameter per FMI 3 variable, of its FMI 3 type, an
    array's values in row-major order with its dimensions (plan completed the arrays: _whole_arrays)."""
    from lxml import etree

    fmi3 = by_element(fmi3_variables(comp.fmu))
    given = {var: (fmi_type, value) for var, fmi_type, value in comp.values}
    root = etree.Element(f"{{{SSV}}}ParameterSet", nsmap={"ssv": SSV, "ssc": SSC}, version="2.0", name=comp.name)
    parameters = etree.SubElement(root, f"{{{SSV}}}Parameters")
    done: set[str] = set()
    for element, _, _ in comp.values:
        var = fmi3[element][0]
        if var.name in done:
            continue
        done.add(var.name)
        if var.type in ("String", "Binary", "Enumeration") and var.shape:
            raise UserError(f"{comp.name}.{var.name}: an array of {var.type} values cannot be exported (an SSP "
                            f"2.0 parameter set of this tool holds Float, Int, UInt and Boolean arrays)")
        p = etree.SubElement(parameters, f"{{{SSV}}}Parameter", name=var.name)
        text = " ".join(_text(given[e][1], given[e][0]) for e in var.elements)
        etree.SubElement(p, f"{{{SSV}}}{'Int64' if var.type == 'Enumeration' else var.type}", value=text)
        for size in var.shape:
            etree.SubElement(p, f"{{{SSC}}}Dimension", size=str(size))
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def schema_problems(document: bytes, schema: str = "SystemStructureDescription.xsd") -> list[str]:
    """What the SSP 1.0 schema fmpy ships says about an .ssd (or, with its schema name, .ssv) document (of SSP 2.0:
    about its SSP 1.0 form, ssp2.as_ssp1)."""
    import fmpy
    from lxml import etree

    xsd = etree.XMLSchema(file=str(Path(fmpy.__file__).parent / "ssp" / "schema" / schema))
    tree = etree.fromstring(document)
    if (tree.get("version") or "").startswith("2."):
        tree = as_ssp1(tree)
    if xsd.validate(tree):
        return []
    return [f"line {e.line}: {e.message}" for e in xsd.error_log]


def _refuse_enumeration_connectors(export: ExportSystem, fmi3: dict) -> None:
    """An SSP Enumeration connector must name an enumeration the .ssd declares (ssc:Enumerations, with its items),
    which this exporter does not write, nor does `orchestrator run X.ssp` read; refused here, not as an .ssd that
    fails its schema."""
    found = [f"{comp.name}.{var}" for comp in export.components
             for var, _, fmi_type, _ in _connectors(comp, fmi3.get(comp.name)) if fmi_type == "Enumeration"]
    if found:
        raise UserError(f"{', '.join(found)}: Enumeration variables cannot be connectors of an SSP export (SSP "
                        f"declares an enumeration type with its items in the .ssd, which this exporter does not "
                        f"write and `orchestrator run X.ssp` does not read); expected them neither connected nor "
                        f"recorded (an Enumeration parameter is exported as its integer value)")


def write_ssp(export: ExportSystem, out: Path) -> None:
    names = _resource_names(export)
    ssd = ssd_document(export, names)
    problems = schema_problems(ssd)
    if problems:  # a bug of this exporter, not of the user's input
        raise RuntimeError("the exported SystemStructure.ssd does not validate: " + "; ".join(problems[:5]))
    ssvs = {comp.name: ssv_document(comp) for comp in export.components if comp.values}
    for name, ssv in ssvs.items():
        problems = schema_problems(ssv, "SystemStructureParameterValues.xsd")
        if problems:
            raise RuntimeError(f"the exported {name}.ssv does not validate: " + "; ".join(problems[:5]))
    tmp = out.with_name(out.name + ".partial")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ssd)
        for name, ssv in ssvs.items():
            z.writestr(f"resources/{name}.ssv", ssv)
        for source, name in names.items():
            z.write(source, f"resources/{name}")
    tmp.replace(out)


# ---------------------------------------------------------------------- OSP
def osp_document(export: ExportSystem, fmu_names: dict[str, str]) -> bytes:
    from lxml import etree

    root = etree.Element(f"{{{OSP_STRUCTURE}}}OspSystemStructure", nsmap={None: OSP_STRUCTURE}, version="0.1")
    root.append(_comment(f" {export.name}: exported by quadrotor-cosim {_version()} from "
                              f"{export.scenario['file']}. {ALGORITHM_NOTE}. "
                              f"The scenario's algorithm: {export.algorithm}. "
                              + "".join(f"Warning: {w}. " for w in export.warnings())))
    etree.SubElement(root, f"{{{OSP_STRUCTURE}}}StartTime").text = repr(export.start_time)
    etree.SubElement(root, f"{{{OSP_STRUCTURE}}}EndTime").text = repr(export.stop_time)
    etree.SubElement(root, f"{{{OSP_STRUCTURE}}}BaseStepSize").text = repr(export.base_step)
    etree.SubElement(root, f"{{{OSP_STRUCTURE}}}Algorithm").text = "fixedStep"
    simulators = etree.SubElement(root, f"{{{OSP_STRUCTURE}}}Simulators")
    for comp in export.components:
        if comp.delay is not None:
            d = comp.delay
            simulators.append(_comment(
                f" {comp.name} stands for scenario connection {d['connection']}: {d['from']} -> {d['to']} with "
                f"delay {d['delay']!r} s ({d['delay_steps']} base steps; requested {d['requested_delay']!r} s), "
                f"initial value: {d['initial']} "))
        s = etree.SubElement(simulators, f"{{{OSP_STRUCTURE}}}Simulator", name=comp.name,
                             source=fmu_names[str(comp.fmu)], stepSize=repr(comp.step))
        if comp.values:
            values = etree.SubElement(s, f"{{{OSP_STRUCTURE}}}InitialValues")
            for var, fmi_type, value in comp.values:
                v = etree.SubElement(values, f"{{{OSP_STRUCTURE}}}InitialValue", variable=var)
                etree.SubElement(v, f"{{{OSP_STRUCTURE}}}{_SSV_TYPE.get(fmi_type, 'String')}",
                                 value=_text(value, fmi_type))
    if export.connections:
        connections = etree.SubElement(root, f"{{{OSP_STRUCTURE}}}Connections")
        for src, out, dst, inp in export.connections:
            c = etree.SubElement(connections, f"{{{OSP_STRUCTURE}}}VariableConnection")
            etree.SubElement(c, f"{{{OSP_STRUCTURE}}}Variable", simulator=src, name=out)
            etree.SubElement(c, f"{{{OSP_STRUCTURE}}}Variable", simulator=dst, name=inp)
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def _comment(text: str):
    from lxml import etree

    return etree.Comment(text.replace("--", "- -"))  # XML comments cannot hold "--"


def write_osp(export: ExportSystem, out: Path) -> None:
    fmi3 = [comp.name for comp in export.components if comp.fmi3]
    if fmi3:
        raise UserError(f"{', '.join(fmi3)}: FMI 3.0 components cannot be exported as an OSP system structure, "
                        "whose variables are FMI 2.0 ScalarVariables (an FMI 3 array has no variable per "
                        "element); export with --format ssp, which writes SSP 2.0 for them")
    names = _resource_names(export)
    document = osp_document(export, names)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    try:
        (tmp / "OspSystemStructure.xml").write_bytes(document)
        for source, name in names.items():
            shutil.copy2(source, tmp / name)
        if out.exists():
            shutil.rmtree(out)
        tmp.rename(out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _version() -> str:
    try:
        from importlib.metadata import version
        return version("quadrotor-cosim")
    except Exception:
        return "0+unknown"
