"""The package's imports run one way (issue 24, "Layout that reads one way"): no module of orchestrator/ imports one
that imports it back, directly or around a circle, and no import goes up the layer order of the subpackages.

The graph is read from the source (AST), so an import inside a function, or under ``if TYPE_CHECKING:``, counts as
much as one at the top of a module: a lazy import is still a dependency. Importing ``a.b.c`` runs ``a/__init__.py``
and ``a/b/__init__.py`` first; those implicit edges are not counted (every package __init__ here is lazy or empty),
only the modules an import statement names."""
from __future__ import annotations

import ast
import functools
import re
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = "orchestrator"

# The layer order, lowest first: a module may import its own layer (without a circle) and the layers below it.
# docs/explanation/architecture.md states the same order (test_the_architecture_page_states_this_layer_order).
LAYERS: tuple[tuple[str, ...], ...] = (
    ("orchestrator.errors", "orchestrator.files", "orchestrator.extras"),  # leaves: errors, bounded reads, extras
    ("orchestrator.fmi",),  # FMU archives and instances, the step kernel, remote instances, the FMU build
    ("orchestrator.exchange",),  # SSP import and SSP/OSP export
    ("orchestrator.scenario",),  # what is connected: scenario files, systems, events, input tables
    ("orchestrator.engine",),  # how it is stepped and who watches it: master, links, observers, one run
    ("orchestrator.analysis",),  # LMIs, frequency margins, emulation, plots
    ("orchestrator.campaign",),  # delay-margin campaigns
    ("orchestrator.hil",),  # the MAVLink peer autopilot
    ("orchestrator.api",),  # the Python facade: orchestrator.load / run / Result
    ("orchestrator.cli",),  # the command line, on top; every __main__ module is a command too
    ("orchestrator",),  # the package __init__ (its attributes are the facade's, imported on first use)
)


def module_files(root: Path) -> dict[str, Path]:
    """Module name -> file, for every .py file of the package under ``root``."""
    out = {}
    for path in sorted((root / PACKAGE).rglob("*.py")):
        parts = list(path.relative_to(root).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _target(name: str, modules: dict[str, Path]) -> str | None:
    """The module an imported dotted name lands in: itself, or its longest prefix that is a module (an attribute
    or a compiled extension such as orchestrator.fmi._fmi_step lands in its package)."""
    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        prefix = ".".join(parts[:i])
        if prefix in modules:
            return prefix
    return None


@functools.lru_cache(maxsize=None)
def _import_statements(source: str) -> tuple[tuple[int, str | None, tuple[str, ...], int], ...]:
    """Every import statement of a module's source, anywhere in it: (level, the module of a from-import ('' for
    `from . import x`; None for a plain import), the names, the line). Keyed by the text, so that the copies of
    the package the tests below alter are parsed again only in the file they changed."""
    out = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            out.append((0, None, tuple(a.name for a in node.names), node.lineno))
        elif isinstance(node, ast.ImportFrom):
            out.append((node.level, node.module or "", tuple(a.name for a in node.names), node.lineno))
    return tuple(out)


def import_graph(root: Path) -> tuple[dict[str, set[str]], list[str]]:
    """Module -> the package modules it imports, and the relative imports found (file:line)."""
    modules = module_files(root)
    graph: dict[str, set[str]] = {m: set() for m in modules}
    relative = []
    for name, path in modules.items():
        is_package = path.name == "__init__.py"
        for level, from_module, names, lineno in _import_statements(path.read_text(encoding="utf-8")):
            targets: list[str] = []
            if from_module is None:
                targets = list(names)
            else:
                if level:
                    relative.append(f"{path.relative_to(root)}:{lineno}")
                    base = name.split(".") if is_package else name.split(".")[:-1]
                    base = base[:len(base) - (level - 1)]
                    module = ".".join(base + ([from_module] if from_module else []))
                else:
                    module = from_module
                # the package's own metadata (from orchestrator import __version__) is read by running its
                # __init__, which every import of a submodule runs anyway: no edge, unlike its facade (run, load)
                targets = [f"{module}.{a}" if f"{module}.{a}" in modules else module for a in names
                           if not (module == PACKAGE and a.startswith("__"))]
            for t in targets:
                if t == PACKAGE or t.startswith(PACKAGE + "."):
                    hit = _target(t, modules)
                    if hit is not None and hit != name:
                        graph[name].add(hit)
    return graph, relative


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The import circles: each strongly connected component of more than one module (Tarjan), as one circle
    through it (a -> b -> ... -> a), in a stable order."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components: list[list[str]] = []

    def visit(v: str) -> None:  # the package has ~60 modules: recursion depth is no concern
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                components.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return [_circle_through(sorted(c), graph) for c in sorted(components)]


def _circle_through(component: list[str], graph: dict[str, set[str]]) -> list[str]:
    """A shortest circle from the component's first module back to it (breadth first inside the component)."""
    start, members = component[0], set(component)
    previous = {start: None}
    queue = [start]
    while queue:
        v = queue.pop(0)
        for w in sorted(graph[v] & members):
            if w == start:
                path = [v]
                while previous[path[-1]] is not None:
                    path.append(previous[path[-1]])
                return list(reversed(path)) + [start]
            if w not in previous:
                previous[w] = v
                queue.append(w)
    raise AssertionError(f"{component} is not strongly connected")


def layer_of(module: str) -> int | None:
    if module.rsplit(".", 1)[-1] == "__main__":
        return layer_of("orchestrator.cli")
    best = None
    for i, layer in enumerate(LAYERS):
        for prefix in layer:
            if module == prefix or (module.startswith(prefix + ".") and prefix != PACKAGE):
                best = i
    return best


def upward_imports(graph: dict[str, set[str]]) -> list[str]:
    problems = []
    for a in sorted(graph):
        for b in sorted(graph[a]):
            la, lb = layer_of(a), layer_of(b)
            if la is not None and lb is not None and lb > la:
                problems.append(f"{a} (layer {LAYERS[la][0]}) imports {b} (layer {LAYERS[lb][0]}, higher)")
    return problems


@pytest.fixture(scope="module")
def package_graph():
    return import_graph(ROOT)


def test_the_package_has_no_import_circle(package_graph):
    found = circles(package_graph[0])
    assert not found, "import circles:\n" + "\n".join(" -> ".join(c) for c in found)


def test_no_import_goes_up_the_layer_order(package_graph):
    problems = upward_imports(package_graph[0])
    assert not problems, "imports against the layer order:\n" + "\n".join(problems)


def test_every_module_has_a_layer(package_graph):
    unplaced = [m for m in package_graph[0] if layer_of(m) is None]
    assert not unplaced, f"modules in no layer of LAYERS (add their subpackage there): {unplaced}"


def test_imports_inside_the_package_are_absolute(package_graph):
    assert not package_graph[1], "relative imports (write them as orchestrator.x.y):\n" + "\n".join(package_graph[1])


def test_the_graph_sees_the_imports_it_must_see(package_graph):
    """The reader itself: a lazy import inside a method, an imported submodule and a compiled extension."""
    graph = package_graph[0]
    assert "orchestrator.engine.master" in graph["orchestrator.engine.simulation"]  # top-level from-import
    assert "orchestrator.api" in graph["orchestrator"]  # lazy, inside __getattr__
    assert "orchestrator.fmi" in graph["orchestrator.fmi.fmu"]  # from orchestrator.fmi import _fmi_step (a .so)


def _copy_package(tmp_path: Path) -> Path:
    shutil.copytree(ROOT / PACKAGE, tmp_path / PACKAGE, ignore=shutil.ignore_patterns("__pycache__", "*.so"))
    return tmp_path


def _append(path: Path, code: str) -> None:
    path.write_text(path.read_text(encoding="utf-8") + "\n\n" + code + "\n", encoding="utf-8")


def test_a_circle_added_on_purpose_fails(tmp_path):
    """A lazy import of the master from the signal history (the master imports the signal history): a circle
    inside one layer, which only the circle check can catch."""
    root = _copy_package(tmp_path)
    assert circles(import_graph(root)[0]) == []
    _append(root / PACKAGE / "engine" / "signal_history.py",
            "def _master():\n    from orchestrator.engine.master import Master\n\n    return Master")
    graph = import_graph(root)[0]
    assert circles(graph) == [["orchestrator.engine.master", "orchestrator.engine.signal_history",
                               "orchestrator.engine.master"]]
    assert upward_imports(graph) == []


def test_an_upward_import_added_on_purpose_fails(tmp_path):
    """The FMI layer importing the scenario layer under TYPE_CHECKING (a relative import, too): reported as
    going up, as a circle (scenario.system imports fmi.fmu), and as relative."""
    root = _copy_package(tmp_path)
    _append(root / PACKAGE / "fmi" / "fmu.py",
            "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from ..scenario.system import System")
    graph, relative = import_graph(root)
    assert upward_imports(graph) == ["orchestrator.fmi.fmu (layer orchestrator.fmi) imports "
                                     "orchestrator.scenario.system (layer orchestrator.scenario, higher)"]
    assert any("orchestrator.fmi.fmu" in c and "orchestrator.scenario.system" in c for c in circles(graph))
    fmu_py = root / PACKAGE / "fmi" / "fmu.py"
    assert relative == [f"{fmu_py.relative_to(root)}:{len(fmu_py.read_text().splitlines())}"]


def test_the_package_metadata_is_no_edge_its_facade_is(tmp_path):
    root = _copy_package(tmp_path)
    _append(root / PACKAGE / "cli" / "parsing.py", "def _version():\n    from orchestrator import __version__\n\n"
            "    return __version__")
    assert upward_imports(import_graph(root)[0]) == []
    _append(root / PACKAGE / "cli" / "parsing.py", "def _run():\n    from orchestrator import run\n\n    return run")
    assert upward_imports(import_graph(root)[0]) == [
        "orchestrator.cli.parsing (layer orchestrator.cli) imports orchestrator (layer orchestrator, higher)"]


def test_circle_finder_on_a_synthetic_graph():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a", "d"}, "d": set(), "e": {"e"}, "f": {"g"}, "g": {"f"}}
    assert circles(graph) == [["a", "b", "c", "a"], ["f", "g", "f"]]
    assert circles({"a": {"b"}, "b": {"c"}, "c": set()}) == []


def test_the_architecture_page_states_this_layer_order():
    page = (ROOT / "docs" / "explanation" / "architecture.md").read_text(encoding="utf-8")
    m = re.search(r"^Layer order \(lowest first\): (.+)$", page, re.M)
    assert m, "docs/explanation/architecture.md has no line 'Layer order (lowest first): ...'"
    stated = [tuple(n.strip().strip("`") for n in layer.split(",")) for layer in m.group(1).rstrip(".").split(" < ")]
    short = [tuple(p.removeprefix("orchestrator.") if p != PACKAGE else "orchestrator/__init__" for p in layer)
             for layer in LAYERS]
    assert stated == short
