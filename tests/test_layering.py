"""The package's layers: a module imports only from its own layer or lower ones, lazily or not; and no module
imports itself through others.

Layers, bottom up: the shared base modules (exceptions, fields, registry), numerics, robots,
linearization, trajectories, controllers, observers, simulation, analysis, io, experiment, studies,
report, api, cli.  Every ``import`` in every function body counts, so no cycle hides behind a lazy import.

Inside a layer the modules form a graph without cycles (:func:`test_no_import_cycle`), function-level
imports included.  The rule for a package's ``__init__``: it is a module like the others, and its
re-exports import its modules; ``from . import module`` (or ``from walkctl.pkg import module``) is an import
of that module only, not of the ``__init__`` (Python runs the ``__init__`` first, but inside the package it
is already being imported, and the importer does not use it); ``from . import Name`` of a name that is not
a module imports the ``__init__``.  So an ``__init__`` that re-exports its modules is no cycle with them,
unless one of them takes a name from it: then the module needs the ``__init__``, which needs the module.
Two modules that share a name put it in a lower module that both import.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from walkctl.numerics.jit_cache import PACKAGE, walkctl_imports  # the installed package, which the tests run

LAYERS = ["exceptions", "fields", "registry", "numerics", "robots", "linearization", "trajectories", "controllers",
          "observers", "simulation", "analysis", "io", "experiment", "studies", "report", "api", "cli"]
#: the base modules share the bottom layer
RANK = {name: max(0, i - 2) for i, name in enumerate(LAYERS)}
#: the package's front door and ``python -m walkctl`` re-export from every layer
TOP = {"__init__", "__main__"}


def _imports(path: Path) -> list[str]:
    """The top-level walkctl subpackage or module of every walkctl module the file imports, at any depth of its
    code (the scanner of the kernel-cache fingerprint, :func:`walkctl.numerics.jit_cache.walkctl_imports`)."""
    return sorted({_layer(p) for p in walkctl_imports(path)})


def _layer(path: Path) -> str:
    return path.relative_to(PACKAGE).parts[0].removesuffix(".py")


FILES = sorted(p for p in PACKAGE.rglob("*.py") if _layer(p) not in TOP)


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_module_imports_no_upper_layer(path):
    own = _layer(path)
    assert own in RANK, f"{own} is not in the list of layers of this test"
    upward = [target for target in _imports(path) if target not in TOP and RANK.get(target, -1) > RANK[own]]
    assert not upward, f"{path.relative_to(PACKAGE)} ({own}) imports upper layers: {', '.join(upward)}"


def test_every_package_is_a_layer():
    tops = {_layer(p) for p in PACKAGE.rglob("*.py")} - TOP
    assert tops <= set(RANK), tops - set(RANK)


def test_the_import_scan_sees_relative_absolute_and_lazy_imports():
    found = set(_imports(PACKAGE / "simulation" / "engines" / "compiled.py"))
    assert {"linearization", "robots", "simulation", "numerics", "observers", "trajectories"} <= found
    found = set(_imports(PACKAGE / "experiment" / "__init__.py"))
    assert found == {"experiment"}
    found = set(_imports(PACKAGE / "api" / "__init__.py"))  # a package's modules are its layer's
    assert found == {"api", "io"}


def _module_graph() -> dict[Path, set[Path]]:
    """Every walkctl module (file) with the walkctl modules it imports, at any depth of its code; a package
    import of a module is an import of that module (the rule of this module's docstring)."""
    return {p: walkctl_imports(p, packages=False) - {p} for p in sorted(PACKAGE.rglob("*.py"))}


def _cycles(graph: dict[Path, set[Path]]) -> list[list[Path]]:
    """One cycle of imports (its modules in order, the first repeated at the end) per strongly connected
    component of more than one module (Tarjan's algorithm)."""
    index: dict[Path, int] = {}
    low: dict[Path, int] = {}
    stack: list[Path] = []
    components: list[set[Path]] = []

    def visit(v: Path) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = set()
            while True:
                w = stack.pop()
                component.add(w)
                if w == v:
                    break
            if len(component) > 1:
                components.append(component)

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return [_cycle_in(graph, component) for component in components]


def _cycle_in(graph: dict[Path, set[Path]], component: set[Path]) -> list[Path]:
    """A shortest path from the component's first module back to it, inside the component (breadth first)."""
    start = min(component)
    previous: dict[Path, Path] = {}
    todo = [start]
    while todo:
        v = todo.pop(0)
        for w in sorted(graph[v] & component):
            if w == start:
                path = [v]
                while path[-1] != start:
                    path.append(previous[path[-1]])
                return [start, *reversed(path[:-1]), start]
            if w not in previous:
                previous[w] = v
                todo.append(w)
    raise AssertionError("a strongly connected component without a cycle")


def test_no_import_cycle():
    cycles = [" -> ".join(str(p.relative_to(PACKAGE)) for p in cycle) for cycle in _cycles(_module_graph())]
    assert not cycles, "import cycles (move the shared name to a lower module):\n" + "\n".join(cycles)


def test_the_cycle_search_names_a_cycle_and_resolves_package_imports():
    a, b, c, d = (Path(name) for name in ("a.py", "b.py", "c.py", "d.py"))
    assert _cycles({a: {b}, b: {c}, c: {a, d}, d: set()}) == [[a, b, c, a]]
    assert _cycles({a: {b}, b: set(), c: {a}}) == []
    # ``from .engines import compiled`` is an import of engines/compiled.py, not of engines/__init__.py
    driver = walkctl_imports(PACKAGE / "simulation" / "driver.py", packages=False)
    assert PACKAGE / "simulation" / "engines" / "compiled.py" in driver
    assert PACKAGE / "simulation" / "engines" / "__init__.py" not in driver
    # ``from ..simulation import WalkResult`` takes a name from the package: its __init__
    assert PACKAGE / "simulation" / "__init__.py" in walkctl_imports(PACKAGE / "analysis" / "metrics.py",
                                                                       packages=False)


def test_the_command_line_and_its_list_import_no_numba():
    """``walkctl --help`` and ``walkctl list`` answer in a fraction of a second: the CLI's modules and the block
    listing import neither numba nor the simulation's engines (``walkctl.simulation`` imports its names on first
    use; measured: ``walkctl list`` 0.74 s, 2.9 s when it imported them)."""
    import subprocess
    import sys

    code = ("import sys; import walkctl.cli.main; from walkctl.io import blocks; "
            "bad = [m for m in ('numba', 'walkctl.simulation.driver') if m in sys.modules]; "
            "assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], check=True)
