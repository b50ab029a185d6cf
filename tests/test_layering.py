"""The package's layers: a module imports only from its own layer or lower ones, lazily or not.

Layers, bottom up: the shared base modules (exceptions, fields, registry), numerics, robots,
linearization, trajectories, controllers, observers, simulation, analysis, io, experiment, studies,
report, cli.  Every ``import`` in every function body counts, so no cycle hides behind a lazy import.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "walkctl"
LAYERS = ["exceptions", "fields", "registry", "numerics", "robots", "linearization", "trajectories", "controllers",
          "observers", "simulation", "analysis", "io", "experiment", "studies", "report", "cli"]
#: the base modules share the bottom layer
RANK = {name: max(0, i - 2) for i, name in enumerate(LAYERS)}
#: the package's front door and ``python -m walkctl`` re-export from every layer
TOP = {"__init__", "__main__"}


def _imports(path: Path) -> list[tuple[int, str]]:
    """(line, top-level walkctl subpackage or module) of every import of walkctl in the file."""
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    out = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = parts[:len(parts) - node.level + (1 if path.name == "__init__.py" else 0)]
                mod = ".".join(base + ([node.module] if node.module else []))
                names = [mod] if node.module else [f"{mod}.{a.name}" for a in node.names]
            else:
                names = [node.module or ""]
        else:
            continue
        for name in names:
            bits = name.split(".")
            if bits[0] == "walkctl" and len(bits) > 1:
                out.append((node.lineno, bits[1]))
    return out


def _layer(path: Path) -> str:
    return path.relative_to(PACKAGE).parts[0].removesuffix(".py")


FILES = sorted(p for p in PACKAGE.rglob("*.py") if _layer(p) not in TOP)


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_module_imports_no_upper_layer(path):
    own = _layer(path)
    assert own in RANK, f"{own} is not in the list of layers of this test"
    upward = [f"line {line}: {target}" for line, target in _imports(path)
              if target not in TOP and RANK.get(target, -1) > RANK[own]]
    assert not upward, f"{path.relative_to(PACKAGE)} ({own}) imports upper layers: {', '.join(upward)}"


def test_every_package_is_a_layer():
    tops = {_layer(p) for p in PACKAGE.rglob("*.py")} - TOP
    assert tops <= set(RANK), tops - set(RANK)


def test_the_import_scan_sees_relative_absolute_and_lazy_imports():
    found = {target for _, target in _imports(PACKAGE / "simulation" / "compiled.py")}
    assert {"linearization", "robots", "simulation", "numerics", "observers", "trajectories"} <= found
    found = {target for _, target in _imports(PACKAGE / "experiment" / "__init__.py")}
    assert found == {"experiment"}
