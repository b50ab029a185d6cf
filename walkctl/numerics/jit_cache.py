"""numba's disk cache for walkctl's kernels, invalidated by any change of the code they are compiled from.

numba (0.68) keys a cached function by the content hash of its own source file only. walkctl's walk
kernel inlines the closed loop of ``simulation/kernels/loop.py``, reads constants such as
``CONTACT_RESOLUTION`` of ``simulation/guards.py`` at compile time, and the plugins' kernels call helpers
of ``numerics/kernels.py``: after an edit (or an upgrade) of one of those files alone, numba would load
the old machine code and the walk would silently run the old physics. :class:`KernelCacheLocator` gives
every numba function defined in walkctl, or in a model module it generated, a source stamp that also
covers :func:`kernel_sources`: every walkctl module that uses numba and every walkctl module those import,
transitively. It keeps the cache in walkctl's user cache directory
(:func:`walkctl.numerics.cache.cache_dir`, under ``numba/``), or under ``$NUMBA_CACHE_DIR/walkctl`` when
that is set, so a wheel install in a read-only site-packages caches as well.

Every walkctl module that compiles with ``cache=True`` imports this module first (importing registers the
locator with numba, ahead of numba's own; functions outside walkctl fall through to those).
"""

from __future__ import annotations

import ast
import functools
import hashlib
import os
from pathlib import Path

from numba.core import caching, config

from .cache import cache_dir, write_text_atomic

PACKAGE = Path(__file__).resolve().parents[1]


def walkctl_imports(path: Path) -> set[Path]:
    """The walkctl modules (files) that ``path`` imports, at any depth of its code."""
    rel = path.relative_to(PACKAGE.parent).with_suffix("").parts
    package = list(rel[:-1])
    out: set[Path] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package[:len(package) - node.level + 1] if node.level else []
            mod = ".".join(base + ([node.module] if node.module else [])) if node.level else (node.module or "")
            names = [mod] + [f"{mod}.{a.name}" for a in node.names]
        for name in names:
            if not name.startswith("walkctl"):
                continue
            target = PACKAGE.parent.joinpath(*name.split("."))
            for candidate in (target.with_suffix(".py"), target / "__init__.py"):
                if candidate.is_file():
                    out.add(candidate)
    return out


def _imports_numba(path: Path) -> bool:
    text = path.read_text(encoding="utf-8")
    if "numba" not in text:  # most modules: no parse
        return False
    for node in ast.parse(text).body:
        if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "numba":
            return True
        if isinstance(node, ast.Import) and any(a.name.split(".")[0] == "numba" for a in node.names):
            return True
    return False


@functools.lru_cache(maxsize=1)
def kernel_sources() -> tuple[Path, ...]:
    """walkctl's modules that use numba, and every walkctl module they import (transitively)."""
    todo = [p for p in PACKAGE.rglob("*.py") if _imports_numba(p)]
    seen: set[Path] = set()
    while todo:
        path = todo.pop()
        if path not in seen:
            seen.add(path)
            todo.extend(walkctl_imports(path) - seen)
    return tuple(sorted(seen))


@functools.lru_cache(maxsize=1)
def sources_fingerprint() -> str:
    """sha256 over the contents of :func:`kernel_sources`.

    Finding those sources parses the package (80 ms, a twentieth of a ``walkctl simulate``), so the result is
    kept on disk under a key of every package file's path, size and modification time: any change of any
    file finds it again.
    """
    stats = hashlib.sha256()
    for path in sorted(PACKAGE.rglob("*.py")):
        st = path.stat()
        stats.update(f"{path.relative_to(PACKAGE)}:{st.st_size}:{st.st_mtime_ns};".encode())
    memo = cache_dir("numba") / f"sources-{stats.hexdigest()[:24]}.txt"
    try:
        return memo.read_text(encoding="ascii").strip()
    except OSError:
        pass
    h = hashlib.sha256()
    for path in kernel_sources():
        h.update(str(path.relative_to(PACKAGE)).encode())
        h.update(path.read_bytes())
    digest = h.hexdigest()
    try:
        write_text_atomic(memo, digest)
    except OSError:  # a read-only cache: recompute next time
        pass
    return digest


def _ours(py_file: str) -> bool:
    path = Path(py_file).resolve()
    return path.is_relative_to(PACKAGE) or path.is_relative_to(cache_dir("models").resolve())


class KernelCacheLocator(caching._SourceFileBackedLocatorMixin, caching._CacheLocator):
    """numba's cache locator for walkctl's kernels (see the module's docstring)."""

    def __init__(self, py_func, py_file):
        self._py_file = py_file
        self._lineno = py_func.__code__.co_firstlineno
        root = Path(config.CACHE_DIR) / "walkctl" if config.CACHE_DIR else cache_dir("numba")
        self._cache_path = os.fspath(root / self.get_suitable_cache_subpath(py_file))

    def get_cache_path(self) -> str:
        return self._cache_path

    def get_source_stamp(self) -> tuple[object, str]:
        return super().get_source_stamp(), sources_fingerprint()

    @classmethod
    def from_function(cls, py_func, py_file):
        if not os.path.exists(py_file) or not _ours(py_file):
            return None
        return super().from_function(py_func, py_file)


#: the locator list numba's function and cfunc caches share (``CacheImpl`` since numba 0.61, ``_CacheImpl`` before)
_LOCATORS = getattr(caching, "CacheImpl", None) or getattr(caching, "_CacheImpl")
if KernelCacheLocator not in _LOCATORS._locator_classes:
    _LOCATORS._locator_classes.insert(0, KernelCacheLocator)
