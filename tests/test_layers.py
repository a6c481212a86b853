"""The package's layers (docs/architecture.md): each module imports only its own layer
and the layers below it, and reference_solver imports nothing of damper_analysis. Read
from the source (every import statement, also those inside functions), so a shortcut
through a lazy import is caught too."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "damper_analysis"
# lowest first; a module may import from its own layer and any earlier one
LAYERS = ["model", "results", "engines", "runner", "studies", "cli"]


def layer_of(module: str) -> int | None:
    """The layer index of a damper_analysis module name (None for the package root)."""
    parts = module.split(".")
    if parts[0] != "damper_analysis" or len(parts) == 1:
        return None
    return LAYERS.index(parts[1])


def imports(path: Path, absolute: bool = True) -> list[tuple[int, str]]:
    """(line, imported module) of every import statement in a file; with `absolute`, a
    relative import is an error (the package spells its layers out)."""
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            assert not (absolute and node.level), f"{path}:{node.lineno}: relative import"
            out.append((node.lineno, node.module or ""))
    return out


MODULES = sorted(p for p in PACKAGE.rglob("*.py") if p.name != "__init__.py" or p.parent != PACKAGE)


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_module_imports_only_its_layer_and_below(path):
    rel = path.relative_to(PACKAGE).with_suffix("")
    own = LAYERS.index(rel.parts[0])
    for line, module in imports(path):
        layer = layer_of(module)
        if layer is not None:
            assert layer <= own, f"{rel}:{line} imports {module}, a layer above {LAYERS[own]}"


def test_every_module_is_in_a_layer():
    tops = {p.relative_to(PACKAGE).parts[0].removesuffix(".py") for p in PACKAGE.iterdir() if p.name != "__init__.py"}
    tops -= {"__pycache__"}
    assert tops <= set(LAYERS), f"modules outside the layers: {sorted(tops - set(LAYERS))}"


def test_reference_solver_knows_nothing_of_the_package():
    for path in sorted((ROOT / "reference_solver").glob("*.py")):
        for line, module in imports(path, absolute=False):
            assert not module.startswith("damper_analysis"), f"{path.name}:{line} imports {module}"


def module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    return ".".join(rel.parts[:-1] if rel.name == "__init__" else rel.parts)


def import_graph() -> dict[str, set[str]]:
    """module -> the package modules it imports (every import statement, lazy ones too; a
    `from package import name` counts the package and, if it is one, the submodule)."""
    names = {module_name(p): p for p in PACKAGE.rglob("*.py")}
    graph = {}
    for name, path in names.items():
        deps = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                deps |= {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module:
                deps |= {node.module, *(f"{node.module}.{a.name}" for a in node.names)}
        graph[name] = {d for d in deps if d in names} - {name}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected groups of more than one module (Tarjan): each is a cycle."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                out.append(sorted(group))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_import_graph_has_no_cycle():
    """No two modules import each other, however indirectly or lazily: each can be read and
    tested with only what it imports (model/scene.py and model/contact_damping.py once did)."""
    graph = import_graph()
    assert len(graph) > 50 and graph["damper_analysis.model.scene"] >= {"damper_analysis.model.contact_damping"}
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]  # the check itself
    assert cycles(graph) == []
