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

For walkctl's functions, numba's cache files go through :class:`CheckedIndexDataCacheFile`: each ``.nbi`` and
``.nbc`` is written with the sha256 of its content and loaded (unpickled) only when the file passes the trust
check of :mod:`walkctl.numerics.cache` and its checksum matches; a damaged file is recompiled over, with a
note. An entry is compiled under a lock (:func:`walkctl.numerics.cache.acquire_lock`), taken when numba finds
no usable entry and released when it has saved the new one, so two processes do not compile the same kernel
at once. A cache that cannot be written (read-only, full) is read as it is; what it lacks is compiled in
memory for the run, with a note.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import io
import os
import pickle
import re
from collections.abc import Callable
from pathlib import Path
from typing import TypeGuard

from numba.core import caching, config

from . import cache
from .cache import cache_dir

PACKAGE = Path(__file__).resolve().parents[1]


def _type_checking_block(node: ast.AST) -> TypeGuard[ast.If]:
    """Whether ``node`` is ``if TYPE_CHECKING:`` (or ``if typing.TYPE_CHECKING:``): imports for annotations only."""
    if not isinstance(node, ast.If):
        return False
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _runtime_nodes(tree: ast.AST) -> list[ast.AST]:
    """Every node of ``tree`` that can run: all but the bodies of ``if TYPE_CHECKING:`` (their ``else`` runs)."""
    out: list[ast.AST] = []
    todo = [tree]
    while todo:
        node = todo.pop()
        out.append(node)
        if _type_checking_block(node):
            todo.extend(node.orelse)
            continue
        todo.extend(ast.iter_child_nodes(node))
    return out


def walkctl_imports(path: Path, packages: bool = True) -> set[Path]:
    """The walkctl modules (files) that ``path`` imports when it runs, at any depth of its code.

    Imports under ``if TYPE_CHECKING:`` are left out: they name types for annotations and never run, so they
    change no compiled kernel (the cache stamp) and may name an upper layer (the layering rule) or close a
    circle (the cycle rule) without importing it.

    ``packages``: a ``from package import module`` counts the package's ``__init__`` as well (which Python runs
    first); False: the module it names only (a name that is not a module still counts the ``__init__``), as
    the module graph of ``tests/test_layering.py`` has it.
    """
    rel = path.relative_to(PACKAGE.parent).with_suffix("").parts
    package = list(rel[:-1])
    out: set[Path] = set()
    for node in _runtime_nodes(ast.parse(path.read_text(encoding="utf-8"))):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package[:len(package) - node.level + 1] if node.level else []
            mod = ".".join(base + ([node.module] if node.module else [])) if node.level else (node.module or "")
            names = [f"{mod}.{a.name}" for a in node.names]
            if packages or not all(_module_file(name) for name in names):
                names.insert(0, mod)
        for name in names:
            if name.startswith("walkctl") and (found := _module_file(name)) is not None:
                out.add(found)
    return out


def _module_file(name: str) -> Path | None:
    """The file of the walkctl module or package ``name`` (dotted), None if there is none."""
    target = PACKAGE.parent.joinpath(*name.split("."))
    for candidate in (target.with_suffix(".py"), target / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _imports_numba(path: Path) -> bool:
    """Whether the module compiles numba code: it imports numba, or walkctl's decorators (:mod:`.jit`)."""
    text = path.read_text(encoding="utf-8")
    if "numba" not in text and "jit import" not in text:  # most modules: no parse
        return False
    for node in ast.parse(text).body:
        if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "numba":
            return True
        if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[-1] == "jit" and (
                node.level > 0 or (node.module or "").startswith("walkctl.")):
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
    memo = numba_root() / f"sources-{stats.hexdigest()[:24]}.txt"
    payload, _ = cache.read_checked(memo, numba_root())
    if payload is not None and re.fullmatch(rb"[0-9a-f]{64}", payload):
        return payload.decode()
    h = hashlib.sha256()
    for path in kernel_sources():
        h.update(str(path.relative_to(PACKAGE)).encode())
        h.update(path.read_bytes())
    digest = h.hexdigest()
    try:
        cache.write_checked(memo, digest.encode())
    except OSError:  # a read-only or full cache: recompute next time
        pass
    return digest


def numba_root() -> Path:
    """The folder of numba's cache files for walkctl: ``numba/`` of the cache in use, or
    ``$NUMBA_CACHE_DIR/walkctl`` when that is set and trusted (else the private folder of the run)."""
    configured = getattr(config, "CACHE_DIR", "")  # $NUMBA_CACHE_DIR, as numba read it
    if not configured:
        return cache_dir("numba")
    top = Path(configured)
    reason = cache.untrusted_reason(top / "walkctl", top)
    if reason is not None:
        cache._not_used(top, reason, f"`chmod go-w {top}`, or unset NUMBA_CACHE_DIR")
        root = cache.private_root() / "numba"
    else:
        root = top / "walkctl"
    try:
        root.mkdir(parents=True, exist_ok=True, mode=0o700)
    except OSError:  # read-only: what is there is read
        pass
    return root


def _ours(py_file: str) -> bool:
    path = Path(py_file).resolve()
    private = cache.existing_private_root()
    roots = [PACKAGE, cache_dir("models").resolve()] + ([private.resolve()] if private is not None else [])
    return any(path.is_relative_to(p) for p in roots)


class KernelCacheLocator(caching._SourceFileBackedLocatorMixin, caching._CacheLocator):
    """numba's cache locator for walkctl's kernels (see the module's docstring)."""

    def __init__(self, py_func, py_file):
        self._py_file = py_file
        self._lineno = py_func.__code__.co_firstlineno
        private = cache.existing_private_root()
        # a model generated into the private folder (an unwritable cache) compiles there too
        if private is not None and Path(py_file).resolve().is_relative_to(private.resolve()):
            root = private / "numba"
        else:
            root = numba_root()
        self._top = root
        self._cache_path = os.fspath(root / self.get_suitable_cache_subpath(py_file))

    def get_cache_path(self) -> str:
        return self._cache_path

    def ensure_cache_path(self) -> None:
        """Create the folder when possible; unlike numba's, do not require it writable: a read-only warm cache
        is loaded as it is (and :class:`CheckedIndexDataCacheFile` says when a save cannot be written)."""
        try:
            os.makedirs(self._cache_path, mode=0o700, exist_ok=True)
        except OSError:
            pass

    def get_source_stamp(self) -> tuple[object, str]:
        return super().get_source_stamp(), sources_fingerprint()

    @classmethod
    def from_function(cls, py_func, py_file):
        if not os.path.exists(py_file) or not _ours(py_file):
            return None
        return super().from_function(py_func, py_file)


def index_is_intact(numba_cache: caching.Cache) -> bool:
    """Whether a numba function's cache index (``dispatcher._cache``) is there, trusted and intact (the walk
    kernel's tells whether the engine is compiled: :func:`walkctl.simulation.engines.compiled.engine_is_cached`)."""
    f = numba_cache._cache_file
    if not isinstance(f, CheckedIndexDataCacheFile):
        return os.path.exists(f._index_path)
    return bool(f._load_index())


class CheckedIndexDataCacheFile(caching.IndexDataCacheFile):
    """numba's index and data files, each framed with its checksum (:func:`walkctl.numerics.cache.write_checked`)
    and unpickled only when trusted and intact (see the module's docstring)."""

    def __init__(self, cache_path: str, filename_base: str, source_stamp: object, top: Path) -> None:
        super().__init__(cache_path, filename_base, source_stamp)
        self._top = top

    def _read(self, path: str) -> bytes | None:
        payload, why = cache.read_checked(Path(path), self._top)
        if payload is None and why != "missing":
            cache.note(f"a compiled kernel in the cache {self._top} is {why} ({Path(path).name}; a file of another "
                       f"walkctl version counts as damaged): not loaded, recompiling it and any other such",
                       key=f"bad-entry:{self._top}")
        return payload

    def _load_index(self) -> dict:
        payload = self._read(self._index_path)
        if payload is None:
            return {}
        f = io.BytesIO(payload)
        version = pickle.load(f)
        if version != self._version:
            return {}
        stamp, overloads = pickle.loads(f.read())
        return overloads if stamp == self._source_stamp else {}

    def _save_index(self, overloads: dict) -> None:
        f = io.BytesIO()
        pickle.dump(self._version, f, protocol=-1)
        f.write(self._dump((self._source_stamp, overloads)))
        cache.write_checked(Path(self._index_path), f.getvalue())

    def _load_data(self, name: str) -> object:
        payload = self._read(self._data_path(name))
        if payload is None:
            raise FileNotFoundError(name)  # numba's load() takes an OSError for a missing entry: it compiles
        return pickle.loads(payload)

    def _save_data(self, name: str, data: object) -> None:
        cache.write_checked(Path(self._data_path(name)), self._dump(data))

    def save(self, key: object, data: object) -> None:
        try:
            super().save(key, data)
        except OSError as exc:
            cache.note(f"cannot write compiled kernels to the cache {self._top} ({exc.strerror}): they are compiled "
                       f"in memory for this run; set {cache.CACHE_ENV} to a writable folder of your own to keep "
                       f"them", key=f"unwritable:{self._top}")


#: this process's build locks of numba entries, by index file: taken on a miss, released once saved
_held: dict[str, int | None] = {}


def _cache_init(self: caching.Cache, py_func: Callable[..., object], _init=caching.Cache.__init__) -> None:
    _init(self, py_func)
    locator = self._impl.locator
    if isinstance(locator, KernelCacheLocator):
        f = self._cache_file
        self._cache_file = CheckedIndexDataCacheFile(f._cache_path, f._index_name[:-len(".nbi")],
                                                     f._source_stamp, locator._top)


def _load_overload(self: caching.Cache, sig: object, target_context: object, _load=caching.Cache.load_overload) -> object:
    data = _load(self, sig, target_context)
    if data is not None or not isinstance(self._cache_file, CheckedIndexDataCacheFile):
        return data
    index = self._cache_file._index_path
    cache.release_lock(_held.pop(index, None))  # a compile of this process that failed before its save
    _held[index] = cache.acquire_lock(Path(index + ".lock"), f"the kernel {Path(index).stem}")
    data = _load(self, sig, target_context)  # compiled and saved by the process we waited for?
    if data is not None:
        cache.release_lock(_held.pop(index, None))
    return data


def _save_overload(self: caching.Cache, sig: object, data: object, _save=caching.Cache.save_overload) -> None:
    try:
        _save(self, sig, data)
    finally:
        if isinstance(self._cache_file, CheckedIndexDataCacheFile):
            cache.release_lock(_held.pop(self._cache_file._index_path, None))


if not getattr(caching.Cache, "_walkctl_checked", False):
    caching.Cache.__init__ = _cache_init  # type: ignore[method-assign]  # numba's cache, patched once
    caching.Cache.load_overload = _load_overload  # type: ignore[method-assign]  # numba's cache, patched
    caching.Cache.save_overload = _save_overload  # type: ignore[method-assign]  # numba's cache, patched
    caching.Cache._walkctl_checked = True  # type: ignore[attr-defined]  # walkctl's mark on numba's class

#: the locator list numba's function and cfunc caches share (``CacheImpl`` since numba 0.61, ``_CacheImpl`` before)
_LOCATORS = getattr(caching, "CacheImpl", None) or caching.__dict__["_CacheImpl"]
if KernelCacheLocator not in _LOCATORS._locator_classes:
    _LOCATORS._locator_classes.insert(0, KernelCacheLocator)
