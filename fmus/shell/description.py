"""The model description an FmuShell writes: pythonfmu's, with the ModelStructure, units, bounds and allowed
strings it leaves out (see fmus/shell/__init__.py)."""
from __future__ import annotations

from xml.etree.ElementTree import Element, SubElement

from .declarations import TOOL_NAME, UNITS, _xml_number


class ModelDescription:
    """FmuShell's to_xml."""

    def to_xml(self, model_options: dict[str, str] = dict()) -> Element:  # noqa: B006 (pythonfmu's signature)
        root = super().to_xml(model_options)
        if self.constant_step:
            root.find("CoSimulation").set("canHandleVariableCommunicationStepSize", "false")
        index_of = {v.name: i + 1 for i, v in enumerate(self.vars.values())}
        self._write_units_and_bounds(root)
        structure = root.find("ModelStructure")
        for child in list(structure):
            structure.remove(child)
        if self._outputs:
            outputs = SubElement(structure, "Outputs")
            for name, deps in self._outputs.items():
                attrib = {"index": str(index_of[name])}
                if deps is not None:
                    expanded = self._expand_inputs(deps)
                    attrib["dependencies"] = " ".join(str(index_of[d]) for d in expanded)
                    attrib["dependenciesKind"] = " ".join("dependent" for _ in expanded)
                SubElement(outputs, "Unknown", attrib)
            # Calculated outputs must be listed as initial unknowns (FMI 2.0 section 2.2.8); pythonfmu omits them.
            initial = SubElement(structure, "InitialUnknowns")
            for name in sorted(self._outputs, key=index_of.get):
                SubElement(initial, "Unknown", {"index": str(index_of[name])})
        return root

    def _write_units_and_bounds(self, root: Element) -> None:
        used_units: set[str] = set()
        for element in root.find("ModelVariables"):
            attribute = self._element_of.get(element.get("name"))
            declared = self._declared.get(attribute) if attribute else None
            if declared is None:
                continue
            typed = element[0]  # the Real / Integer / Boolean / String child
            if declared.unit is not None and typed.tag == "Real":
                typed.set("unit", declared.unit)
                used_units.add(declared.unit)
            if typed.tag in ("Real", "Integer"):
                if declared.min is not None:
                    typed.set("min", _xml_number(declared.min, typed.tag))
                if declared.max is not None:
                    typed.set("max", _xml_number(declared.max, typed.tag))
        children = list(root)
        # FMI 2.0 order: CoSimulation, UnitDefinitions, TypeDefinitions, LogCategories, DefaultExperiment,
        # VendorAnnotations, ModelVariables, ModelStructure.
        if used_units:
            units = Element("UnitDefinitions")
            for name in sorted(used_units):
                unit = SubElement(units, "Unit", {"name": name})
                exponents = UNITS[name]
                if exponents is not None:
                    SubElement(unit, "BaseUnit", {k: str(v) for k, v in exponents.items()})
            root.insert(children.index(root.find("CoSimulation")) + 1, units)
        strings = [(n, d) for n, d in self._declared.items() if d.allowed is not None]
        exclusive = [(n, d) for n, d in self._declared.items() if d.exclusive_min]
        if strings or exclusive:
            annotations = Element("VendorAnnotations")
            tool = SubElement(annotations, "Tool", {"name": TOOL_NAME})
            checks = SubElement(tool, "ParameterChecks")
            for name, declared in strings:
                SubElement(checks, "String", {"variable": name, "allowed": " ".join(declared.allowed)})
            for name, _ in exclusive:
                SubElement(checks, "ExclusiveMin", {"variable": name})
            root.insert(list(root).index(root.find("ModelVariables")), annotations)

    def _expand_inputs(self, deps: tuple[str, ...]) -> list[str]:
        # A dependency may name a whole vector input ("u" for u[1]..u[n]).
        out: list[str] = []
        for d in deps:
            if d in self._inputs:
                out.append(d)
            else:
                members = [n for n in self._inputs if n.startswith(d + "[")]
                if not members:
                    raise ValueError(f"output dependency {d!r} names no input of {type(self).__name__}")
                out.extend(members)
        return out
