"""The machine a result was computed on: what can change its last digits (issue 21).

:func:`machine` gathers, in one record, the CPU model, the versions of the numerical packages (numpy, scipy,
numba, llvmlite), the BLAS libraries in use (threadpoolctl), the CPU LLVM compiles the kernels for, and the
environment variables that choose other code for the same CPU (``NUMBA_CPU_NAME``, ``OPENBLAS_CORETYPE``, ...).
Every result file stores it as its root attribute ``machine`` (:func:`walkctl.io.hdf5.provenance`), the run's
page shows it (:func:`machine_rows`), and so does the provenance of ``walkctl reproduce``.
"""

from __future__ import annotations

import functools
import os
import platform
from importlib import metadata
from pathlib import Path
from typing import Any, Mapping

#: the packages whose versions the record gives (the ones whose code computes the numbers)
NUMERICAL_PACKAGES = ("numpy", "scipy", "numba", "llvmlite")
#: environment variables that make numba or OpenBLAS run other code on the same CPU; recorded when set
CPU_ENVIRONMENT = ("NUMBA_CPU_NAME", "NUMBA_CPU_FEATURES", "OPENBLAS_CORETYPE")
#: the file whose ``model name`` line names the CPU (Linux)
CPUINFO = Path("/proc/cpuinfo")
#: the fields kept of each BLAS threadpoolctl reports
BLAS_FIELDS = ("internal_api", "version", "architecture", "threading_layer", "num_threads")


def cpu_model(cpuinfo: Path = CPUINFO) -> tuple[str, str]:
    """The CPU model and where it was read.

    Parameters
    ----------
    cpuinfo
        The Linux CPU description (``/proc/cpuinfo``); its first ``model name`` line names the CPU.

    Returns
    -------
    tuple of str
        ``(model, source)``: ``source`` is ``"/proc/cpuinfo"`` (the file's ``model name``),
        ``"platform.processor()"`` (the fallback where the file is missing or names no model, e.g. macOS,
        Windows, some ARM kernels) or ``"unknown"`` (neither gave a name; the model is then ``"unknown"``).
    """
    try:
        with open(cpuinfo, encoding="utf-8", errors="replace") as f:
            for line in f:
                key, sep, value = line.partition(":")
                if sep and key.strip() == "model name" and value.strip():
                    return value.strip(), str(cpuinfo)
    except OSError:
        pass
    name = platform.processor().strip()
    if name:
        return name, "platform.processor()"
    return "unknown", "unknown"


def _version(name: str) -> str:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "not installed"


def _llvm_host_cpu() -> str:
    """The CPU LLVM (llvmlite) detects on this machine: the one numba compiles for unless ``NUMBA_CPU_NAME``
    names another."""
    try:
        import llvmlite.binding as llvm
    except ImportError:
        return "not installed"
    return str(llvm.get_host_cpu_name())


@functools.lru_cache(maxsize=1)
def _fixed() -> dict[str, Any]:
    """The part of the record that cannot change while the process runs (read once)."""
    model, source = cpu_model()
    return {"cpu_model": model, "cpu_model_source": source, "architecture": platform.machine() or "unknown",
            "system": platform.platform(), "python": platform.python_version(),
            "versions": {name: _version(name) for name in NUMERICAL_PACKAGES}, "llvm_host_cpu": _llvm_host_cpu()}


def _owner(filepath: str) -> str:
    """Which package ships a BLAS library, from its path: ``numpy`` or ``scipy`` (their wheels' ``numpy.libs``,
    ``scipy.libs`` or ``<package>/.libs``), ``scipy_openblas`` (the ``scipy-openblas32/64`` wheels), else
    ``system`` (a library outside the wheels, which both may share)."""
    parts = Path(filepath).parts
    for name in ("numpy", "scipy"):
        if f"{name}.libs" in parts or any(a == name and b == ".libs" for a, b in zip(parts, parts[1:])):
            return name
    if any(p.startswith("scipy_openblas") for p in parts):
        return "scipy_openblas"
    return "system"


def blas() -> list[dict[str, Any]]:
    """The BLAS libraries loaded for numpy and scipy, as threadpoolctl reports them.

    numpy's and scipy's linear algebra are imported first, so that both libraries are loaded (a run that has not
    imported ``scipy.linalg`` yet pays for its import here, once).

    Returns
    -------
    list of dict
        One entry per library, ordered by ``used_by``: ``used_by`` (``numpy``, ``scipy``, ``scipy_openblas``
        for the separate ``scipy-openblas`` wheels, ``system`` for a shared library), ``library`` (the file's
        name), and
        threadpoolctl's ``internal_api`` (``openblas``, ``mkl``, ``blis``, ...), ``version``, ``architecture``
        (OpenBLAS's core type, e.g. ``Haswell``, ``SkylakeX``, ``Zen``), ``threading_layer`` and
        ``num_threads`` where it reports them.
    """
    import numpy.linalg  # noqa: F401  (loads numpy's BLAS)
    import scipy.linalg  # noqa: F401  (loads scipy's BLAS)
    from threadpoolctl import threadpool_info

    out = []
    for info in threadpool_info():
        if info.get("user_api") != "blas":
            continue
        path = str(info.get("filepath", ""))
        entry: dict[str, Any] = {"used_by": _owner(path), "library": Path(path).name}
        entry.update({k: info[k] for k in BLAS_FIELDS if info.get(k) is not None})
        out.append(entry)
    return sorted(out, key=lambda e: (e["used_by"], e["library"]))  # threadpoolctl's order is the loader's


def machine() -> dict[str, Any]:
    """The record of the machine: CPU, numerical packages, BLAS in use, CPU-selecting environment.

    Returns
    -------
    dict
        ``cpu_model`` and ``cpu_model_source`` (:func:`cpu_model`), ``architecture`` (``platform.machine()``),
        ``system`` (``platform.platform()``), ``python``, ``versions`` (of :data:`NUMERICAL_PACKAGES`),
        ``llvm_host_cpu`` (the CPU llvmlite detects, which numba compiles for unless ``NUMBA_CPU_NAME`` is
        set), ``blas`` (:func:`blas`, read at each call: the thread counts can change) and ``environment``
        (the variables of :data:`CPU_ENVIRONMENT` that are set, with their values; ``{}`` if none).
    """
    fixed = _fixed()
    env = {k: os.environ[k] for k in CPU_ENVIRONMENT if k in os.environ}
    return {**fixed, "versions": dict(fixed["versions"]), "blas": blas(), "environment": env}


def machine_rows(record: Mapping[str, Any]) -> list[tuple[str, str]]:
    """The record as (label, value) rows for a page, in a fixed order; what a record lacks is left out.

    Parameters
    ----------
    record
        A :func:`machine` record, or one read back from a file (``{}`` for a file written before walkctl
        recorded it: no rows).
    """
    rows: list[tuple[str, str]] = []
    if "cpu_model" in record:
        rows.append(("CPU", f"{record['cpu_model']} (from {record.get('cpu_model_source', 'unknown')})"))
    for key, label in (("architecture", "architecture"), ("llvm_host_cpu", "LLVM host CPU"),
                       ("system", "system"), ("python", "Python")):
        if key in record:
            rows.append((label, str(record[key])))
    versions = record.get("versions")
    if isinstance(versions, Mapping):
        rows += [(str(name), str(v)) for name, v in versions.items()]
    libraries = record.get("blas")
    if isinstance(libraries, list):
        rows += [(f"BLAS of {lib.get('used_by', '?')}", blas_text(lib)) for lib in libraries if isinstance(lib, Mapping)]
    environment = record.get("environment")
    if isinstance(environment, Mapping):
        rows += [(str(k), str(v)) for k, v in environment.items()]
    return rows


def blas_text(lib: Mapping[str, Any]) -> str:
    """One BLAS entry of :func:`blas` in words: ``openblas 0.3.27, core Haswell, pthreads, 2 threads (libopenblas...so)``."""
    parts = [f"{lib.get('internal_api', '?')} {lib.get('version', '')}".strip()]
    if "architecture" in lib:
        parts.append(f"core {lib['architecture']}")
    if "threading_layer" in lib:
        parts.append(str(lib["threading_layer"]))
    if "num_threads" in lib:
        parts.append(f"{lib['num_threads']} thread{'' if lib['num_threads'] == 1 else 's'}")
    return ", ".join(parts) + (f" ({lib['library']})" if lib.get("library") else "")


def machine_summary(record: Mapping[str, Any]) -> str:
    """The record in one line: CPU model, the numerical packages' versions, each BLAS, the environment set.

    For example ``Intel(R) Xeon(R) ...; numpy 2.4.6, scipy 1.17.1, numba 0.68.1, llvmlite 0.50.0; BLAS of numpy:
    openblas 0.3.31, core SkylakeX, pthreads, 2 threads; ...``; ``unknown`` for an empty record.
    """
    parts = []
    if "cpu_model" in record:
        parts.append(f"{record['cpu_model']} (LLVM: {record.get('llvm_host_cpu', '?')})")
    versions = record.get("versions")
    if isinstance(versions, Mapping):
        parts.append(", ".join(f"{k} {v}" for k, v in versions.items()))
    libraries = record.get("blas")
    if isinstance(libraries, list):
        parts += [f"BLAS of {lib.get('used_by', '?')}: {blas_text({**lib, 'library': ''})}" for lib in libraries
                  if isinstance(lib, Mapping)]
    environment = record.get("environment")
    if isinstance(environment, Mapping) and environment:
        parts.append(", ".join(f"{k}={v}" for k, v in environment.items()))
    return "; ".join(parts) or "unknown"
