"""The package's layers: a module imports only from its own layer or lower ones, lazily or not.

Layers, bottom up: the shared base modules (exceptions, fields, registry), numerics, robots,
linearization, trajectories, controllers, observers, simulation, analysis, io, experiment, studies,
report, api, cli.  Every ``import`` in every function body counts, so no cycle hides behind a lazy import.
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
    found = set(_imports(PACKAGE / "simulation" / "compiled.py"))
    assert {"linearization", "robots", "simulation", "numerics", "observers", "trajectories"} <= found
    found = set(_imports(PACKAGE / "experiment" / "__init__.py"))
    assert found == {"experiment"}
    found = set(_imports(PACKAGE / "api" / "__init__.py"))  # a package's modules are its layer's
    assert found == {"api", "io"}
