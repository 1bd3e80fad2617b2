"""The project's import graph, read from the source: no cycle between its modules,
the layers pointing one way (dynamics <- planners <- servo, service), and only
``dynamics/oracle.py`` importing pinocchio in library code.

Every import counts, at module level or inside a function: a lazy import that
closes a cycle is still a cycle of dependencies. ``from a.b import c`` depends
on the module ``a.b.c`` when that is a module, else on ``a.b``.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("dynamics", "planners", "servo", "service")
#: What each layer may import from the project.
ALLOWED = {"dynamics": {"dynamics"}, "planners": {"dynamics", "planners"},
           "servo": {"dynamics", "planners", "servo"},
           "service": {"dynamics", "planners", "servo", "service"}}


def _modules() -> dict[str, Path]:
    out = {}
    for pkg in PACKAGES:
        for path in (ROOT / pkg).rglob("*.py"):
            parts = path.relative_to(ROOT).with_suffix("").parts
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            out[name] = path
    return out


MODULES = _modules()


def _target(name: str) -> str | None:
    """The project module ``name`` refers to (itself, or its package), else None."""
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _imports(name: str, path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    base = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(t for a in node.names if (t := _target(a.name)))
        elif isinstance(node, ast.ImportFrom):
            mod = node.module or ""
            if node.level:
                up = base.split(".")[:len(base.split(".")) - node.level + 1]
                mod = ".".join([*up, mod] if mod else up)
            for a in node.names:
                t = _target(f"{mod}.{a.name}") if f"{mod}.{a.name}" in MODULES else _target(mod)
                if t:
                    out.add(t)
    out.discard(name)
    return out


GRAPH = {name: _imports(name, path) for name, path in MODULES.items()}


def test_the_graph_is_read() -> None:
    assert "planners.switching.planner" in GRAPH["planners.switching"]
    assert "dynamics.model" in GRAPH["planners.problem"]
    assert len(MODULES) > 60


def test_no_import_cycle() -> None:
    """Depth-first search for a back edge; the failure names the whole cycle."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(GRAPH[node]):
            if state.get(nxt) == 1:
                cycle = [*stack[stack.index(nxt):], nxt]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = 2

    for node in sorted(GRAPH):
        if node not in state:
            visit(node)


@pytest.mark.parametrize("layer", PACKAGES)
def test_layers_point_down(layer: str) -> None:
    bad = sorted(f"{m} -> {t}" for m, targets in GRAPH.items() if m.split(".")[0] == layer
                 for t in targets if t.split(".")[0] not in ALLOWED[layer])
    assert not bad, bad


def test_only_the_oracle_imports_pinocchio() -> None:
    users = []
    for name, path in MODULES.items():
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                     [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            if any(n.split(".")[0] == "pinocchio" for n in names):
                users.append(name)
    assert set(users) == {"dynamics.oracle"}, users
