"""fmus/shell/ (issue 24, "Layout"): the component base class split by concern into a package whose modules, like
the rest of fmus/, import one way; what the components and tests import from ``fmus.shell`` is still there."""
from __future__ import annotations

import ast
from pathlib import Path

from tests.conftest import ROOT

FMUS = ROOT / "fmus"


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports_of(path: Path) -> set[str]:
    """The fmus modules ``path`` imports at run time (imports under ``if TYPE_CHECKING:`` are for annotations)."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    skipped = {id(n) for node in ast.walk(tree) if isinstance(node, ast.If)
               and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING" for n in ast.walk(node)}
    found = set()
    for node in ast.walk(tree):
        if id(node) in skipped:
            continue
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            if module.startswith("fmus"):
                found.add(module)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("fmus"))
    return found - {name}


def graph() -> dict[str, set[str]]:
    modules = {module_name(p): p for p in FMUS.rglob("*.py")}
    return {name: {m for m in imports_of(path) if m in modules} for name, path in modules.items()}


def test_the_shell_is_a_package_of_one_concern_per_module():
    assert not (FMUS / "shell.py").exists()
    files = {p.name: len(p.read_text().splitlines()) for p in (FMUS / "shell").glob("*.py")}
    assert set(files) == {"__init__.py", "declarations.py", "access.py", "description.py", "state.py", "slave.py"}
    assert max(files.values()) < 500, files


def test_imports_within_fmus_go_one_way():
    edges = graph()
    for name, targets in edges.items():
        layer = name.split(".")[1] if "." in name else ""
        for target in targets:
            target_layer = target.split(".")[1] if "." in target else ""
            # components use the shell and the models; the shell and the models use neither each other nor
            # the components
            assert (layer, target_layer) in {("components", "shell"), ("components", "models"), ("shell", "shell"),
                                             ("models", "models"), ("", "components")}, f"{name} imports {target}"
    finished: set[str] = set()

    def visit(node: str, path: tuple[str, ...]) -> None:
        assert node not in path, "import circle: " + " -> ".join(path + (node,))
        if node not in finished:
            for target in sorted(edges[node]):
                visit(target, path + (node,))
            finished.add(node)

    for name in sorted(edges):
        visit(name, ())

def test_what_components_and_hosts_import_from_fmus_shell_is_there():
    import fmus.shell as shell
    from fmus.shell.state import _PACKAGE

    for name in ("FmuShell", "ParameterError", "UsageError", "VariableAccessError", "StateFormatError", "UNITS",
                 "decode_state", "encode_state", "_MAX_PLANS", "BUILD_INFO_FILE", "TOOL_NAME"):
        assert hasattr(shell, name), name
    # the only package a serialized state's classes may come from is the one the shell is bundled in
    assert _PACKAGE == "fmus"
    state = shell.encode_state({"x": [1.0, 2.0]}, "probe")
    assert shell.decode_state(state, "probe") == {"x": [1.0, 2.0]}
