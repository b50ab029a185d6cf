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
keyed by a fingerprint of the structure and :data:`GENERATOR_VERSION`, and
imported from there.  The derivation and the printing, which need sympy, are in
:mod:`.biped_symbolic`, imported only to generate a model that is not in the cache.
"""

from __future__ import annotations

import importlib.util
import sys
import threading
import time
from pathlib import Path
from types import ModuleType
from typing import Any

from ..numerics.cache import cache_dir, fingerprint, write_text_atomic
from .biped_table import BipedTopology

#: bump when the generated code changes for the same structure
GENERATOR_VERSION = 5

_lock = threading.Lock()
_loaded: dict[str, tuple[ModuleType, float]] = {}


def parameter_names(topo: BipedTopology) -> tuple[str, ...]:
    """Order of the flat parameter tuple: (m, l, c, I) per segment, the point masses, g."""
    names = [f"{p}{k}" for k in range(topo.n) for p in ("m", "l", "c", "I")]
    names += [f"mp{j}" for j in range(len(topo.point_masses))]
    return tuple(names) + ("g",)


_SYMBOLIC = ("BipedSymbolic", "derive", "generate_sources")


def __getattr__(name: str) -> Any:
    """The symbolic part (:mod:`.biped_symbolic`, sympy) on first use of one of its names."""
    if name in _SYMBOLIC:
        from . import biped_symbolic

        return getattr(biped_symbolic, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


# ------------------------------------------------------------------- the cache
def model_key(topo: BipedTopology) -> str:
    return fingerprint({"structure": topo.structure(), "generator": GENERATOR_VERSION})


def _import(path: Path, name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:  # pragma: no cover
        raise ImportError(f"cannot import the generated model {path}")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def generated_paths(topo: BipedTopology) -> tuple[Path, Path]:
    key = model_key(topo)
    folder = cache_dir("models")
    return folder / f"biped_{key}.py", folder / f"biped_{key}_kernels.py"


def load_model(topo: BipedTopology, kernels: bool = False) -> ModuleType:
    """The generated module (or its numba kernel module) for ``topo``, generating it on first use.

    Returns the imported module; ``generation_seconds`` on it tells how long
    sympy took when this process generated it (0 when it came from the cache).
    """
    py_path, nb_path = generated_paths(topo)
    name = f"walkctl_generated.{py_path.stem}" + ("_kernels" if kernels else "")
    with _lock:
        if name in _loaded:
            return _loaded[name][0]
        seconds = 0.0
        if not (py_path.is_file() and nb_path.is_file()):
            from .biped_symbolic import generate_sources  # sympy: only to generate

            start = time.perf_counter()
            py_src, nb_src = generate_sources(topo)
            seconds = time.perf_counter() - start
            write_text_atomic(nb_path, nb_src)
            write_text_atomic(py_path, py_src)
        module = _import(nb_path if kernels else py_path, name)
        module.generation_seconds = seconds  # type: ignore[attr-defined]
        _loaded[name] = (module, seconds)
        return module
