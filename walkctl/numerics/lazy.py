"""Names of a package imported on first use (PEP 562), so that importing the package stays light."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from importlib import import_module


def lazy_getattr(package: str, names: Mapping[str, str], namespace: dict[str, object]) -> Callable[[str], object]:
    """A module ``__getattr__`` for ``package``: ``names`` maps each name to the (relative) submodule that
    defines it; the value is imported on first use and kept in ``namespace`` (the package's ``globals()``), so
    the second use is a plain attribute."""

    def __getattr__(name: str) -> object:
        if name in names:
            value = getattr(import_module(names[name], package), name)
            namespace[name] = value
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    return __getattr__
