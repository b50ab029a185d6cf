"""Symbolic model of any biped table and its code generator, with a disk cache.

From the topology of a :class:`~walkctl.robots.biped_table.BipedTopology`
(not its numbers, which stay symbolic parameters) sympy derives

* :math:`D(q)`, the Hessian of the kinetic energy (the generalization of
  (2.15) and (2.25)) in :math:`\\dot q`;
* :math:`C(q, \\dot q)` from the Christoffel symbols of D, so that
  :math:`\\dot D - 2C` is skew-symmetric, and :math:`G = \\partial\\mathcal V/\\partial q`
  ((2.16), (2.26));
* the extended model of the impact (2.27)-(2.36): the mass-weighted Jacobian of
  the centre of mass (the coupling block of :math:`D_e`, derived from the
  kinetic energy with a free base, which corrects the signs of (2.27)) and the
  swing-foot Jacobian :math:`E_2`;
* the terms of the generalized Acrobot embedded by the constraints
  :math:`q_k = \\phi_k(q_2)`, k >= 3, the corrected (3.41)-(3.47)
  (``docs/thesis-corrections.md``):
  :math:`\\bar D = J^\\top D(\\Psi) J`,
  :math:`\\bar h = J^\\top(C\\dot q + G + D(0, 0, \\phi_k''\\dot q_2^2))`,
  :math:`s = \\xi_3 = -G_1(\\Psi)` with its total derivatives.

Every expression goes through :func:`sympy.cse` and is printed as plain
Python with ``+ - * /`` only, into two modules: one whose functions take
``sin``/``cos`` as arguments, so the same code runs on floats and on
:class:`~walkctl.numerics.jets.Jet`, and one of numba kernels
(``@njit(cache=True)``) for the compiled engine.  Both are written on first
use to the user cache directory (:func:`walkctl.numerics.cache.cache_dir`),
keyed by a fingerprint of the structure, of the generator's own source (this
module and :mod:`.biped_symbolic`, templates included) and of sympy's version,
with a manifest of their checksums, and loaded from there when the cache is
trusted and the checksums match (:mod:`walkctl.numerics.cache`).  The derivation and the printing, which need sympy, are in
:mod:`.biped_symbolic`, imported only to generate a model that is not in the cache.
"""

from __future__ import annotations

import functools
import hashlib
import json
import sys
import threading
import time
from pathlib import Path
from types import ModuleType
from typing import Any

from ..numerics import cache
from ..numerics.cache import fingerprint
from .biped_format import GENERATOR_VERSION
from .biped_table import BipedTopology

_lock = threading.Lock()
_loaded: dict[str, tuple[ModuleType, float]] = {}
#: the entries this process verified or generated: (paths, sources, seconds) by the cache path of the module
_entries: dict[str, tuple[Path, Path, str, str, float]] = {}


_SYMBOLIC = ("BipedSymbolic", "derive", "generate_sources")


def __getattr__(name: str) -> Any:
    """The symbolic part (:mod:`.biped_symbolic`, sympy) on first use of one of its names."""
    if name in _SYMBOLIC:
        from . import biped_symbolic

        return getattr(biped_symbolic, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


# ------------------------------------------------------------------- the cache
#: the generator's source files (in the package): the derivation, the printer, the templates and the writer of
#: the entry points' docstrings
_GENERATOR_FILES = ("robots/biped_codegen.py", "robots/biped_symbolic.py", "robots/biped_format.py",
                    "numerics/kernel_data.py")
_GENERATOR_DIR = Path(__file__).parents[1]


def _sympy_version() -> str:
    """sympy's version without importing it (its import takes half a second; a cached model needs no sympy)."""
    from importlib import metadata

    try:
        return metadata.version("sympy")
    except metadata.PackageNotFoundError:  # pragma: no cover
        return "none"


@functools.lru_cache(maxsize=1)
def generator_fingerprint() -> str:
    """sha256 of the generator's source text (this module, :mod:`.biped_symbolic` and
    :mod:`walkctl.numerics.kernel_data`) and of sympy's version.

    Part of every model's key: a generated module or kernel written by another version of the templates or
    of the derivation is never loaded.
    """
    h = hashlib.sha256(_sympy_version().encode())
    for name in _GENERATOR_FILES:
        h.update(name.encode())
        h.update((_GENERATOR_DIR / name).read_bytes())
    return h.hexdigest()


def model_key(topo: BipedTopology) -> str:
    """The cache key of ``topo``'s generated modules: its structure, :data:`GENERATOR_VERSION` and
    :func:`generator_fingerprint`."""
    return fingerprint({"structure": topo.structure(), "generator": GENERATOR_VERSION,
                        "source": generator_fingerprint()})


def generated_paths(topo: BipedTopology) -> tuple[Path, Path]:
    """The generated module and kernel module of ``topo`` in the cache in use (they may not exist yet)."""
    key = model_key(topo)
    folder = cache.cache_dir("models")
    return folder / f"biped_{key}.py", folder / f"biped_{key}_kernels.py"


def _manifest_path(py_path: Path) -> Path:
    return py_path.with_name(py_path.stem + ".manifest.json")


def _sha(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _read_entry(py_path: Path, nb_path: Path, top: Path) -> tuple[tuple[str, str] | None, str]:
    """The verified sources of a cached model and "", or None and why it is not usable ("missing": absent).

    The manifest holds the sha256 of both modules; it is written last, so an entry whose writing was killed
    has none, or checksums that do not match.
    """
    manifest = _manifest_path(py_path)
    payload, why = cache.read_checked(manifest, top)
    if payload is None:
        return None, why
    for path in (py_path, nb_path):  # before the try: in strict mode an untrusted file is an error
        reason = cache.entry_untrusted(path, top)
        if reason is not None:
            return None, f"untrusted: {reason}"
    try:
        sums = json.loads(payload)
        texts = []
        for path in (py_path, nb_path):
            text = path.read_text(encoding="utf-8")
            if _sha(text) != sums[path.name]:
                return None, "damaged" if text.strip() else "empty"
            texts.append(text)
    except (OSError, ValueError, KeyError, TypeError):  # a missing or undecodable module, a garbled manifest
        return None, "damaged"
    return (texts[0], texts[1]), ""


def _write_entry(py_path: Path, nb_path: Path, py_src: str, nb_src: str) -> None:
    for path, text in ((nb_path, nb_src), (py_path, py_src)):
        cache.write_private(path, text.encode("utf-8"))
    sums = {py_path.name: _sha(py_src), nb_path.name: _sha(nb_src)}
    cache.write_checked(_manifest_path(py_path), json.dumps(sums, sort_keys=True).encode())


def _exec(path: Path, source: str, name: str) -> ModuleType:
    """The module ``name`` from ``source`` (already verified), with ``path`` as its file (numba's cache
    locates and stamps its kernels by that file)."""
    module = ModuleType(name)
    module.__file__ = str(path)
    sys.modules[name] = module
    exec(compile(source, str(path), "exec"), module.__dict__)  # noqa: S102  (walkctl's own verified output)
    return module


def _sources(topo: BipedTopology, py_path: Path, nb_path: Path) -> tuple[Path, Path, str, str, float]:
    """The paths and verified sources of ``topo``'s modules, generating them when the cache has none.

    Returns the paths the sources are at (in the cache in use, or in the private folder when the cache cannot
    be written), the sources, and the seconds sympy took (0 when they came from the cache).
    """
    top = cache.state().root
    found, why = _read_entry(py_path, nb_path, top)
    if found is None:
        with cache.entry_lock(py_path.with_suffix(".lock"), f"the model {py_path.stem}"):
            found, why = _read_entry(py_path, nb_path, top)  # built by the process we waited for?
            if found is None:
                if why != "missing":
                    cache.note(f"the cached model {py_path} is {why}: regenerating it")
                from .biped_symbolic import generate_sources  # sympy: only to generate

                start = time.perf_counter()
                py_src, nb_src = generate_sources(topo)
                seconds = time.perf_counter() - start
                try:
                    _write_entry(py_path, nb_path, py_src, nb_src)
                except OSError as exc:
                    private = cache.private_root() / "models"
                    private.mkdir(exist_ok=True)
                    cache.note(f"cannot write the model to the cache {py_path.parent} ({exc.strerror}): it is "
                               f"compiled in memory for this run; set {cache.CACHE_ENV} to a writable folder of "
                               f"your own to keep it", key=f"unwritable:{py_path.parent}")
                    py_path, nb_path = private / py_path.name, private / nb_path.name
                    _write_entry(py_path, nb_path, py_src, nb_src)
                return py_path, nb_path, py_src, nb_src, seconds
    return py_path, nb_path, found[0], found[1], 0.0


def load_model(topo: BipedTopology, kernels: bool = False) -> ModuleType:
    """The generated module (or its numba kernel module) for ``topo``, generating it on first use.

    Returns the module; ``generation_seconds`` on it tells how long sympy took when this process generated
    it (0 when it came from the cache).  A cached entry is run only when the cache is trusted and the
    entry's manifest matches (:mod:`walkctl.numerics.cache`); else it is regenerated, with a note.
    """
    py_path, nb_path = generated_paths(topo)
    base = f"walkctl_generated.{py_path.stem}"
    name = base + ("_kernels" if kernels else "")
    with _lock:
        if name in _loaded:
            return _loaded[name][0]
        entry = _entries.get(str(py_path))
        if entry is None:
            entry = _entries[str(py_path)] = _sources(topo, py_path, nb_path)
            seconds = entry[4]
        else:  # the other module of an entry this process has verified (or generated: not again)
            seconds = 0.0
        py_path, nb_path, py_src, nb_src = entry[:4]
        module = _exec(nb_path if kernels else py_path, nb_src if kernels else py_src, name)
        module.generation_seconds = seconds  # type: ignore[attr-defined]  # a generated module's own
        _loaded[name] = (module, seconds)
        return module
