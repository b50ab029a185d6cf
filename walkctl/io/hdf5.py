"""HDF5 plumbing: atomic writes (temporary file, flushed, then renamed), groups, provenance.

What the files hold is defined in :mod:`walkctl.io.files`.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import subprocess
from contextlib import contextmanager
from importlib import metadata
from pathlib import Path
from typing import Any, Iterator, Mapping

import h5py
import numpy as np

_PACKAGES = ("walkctl", "numpy", "scipy", "sympy", "numba", "llvmlite", "pydantic", "h5py", "control", "cvxpy",
             "matplotlib", "typer", "pyyaml", "threadpoolctl")


def package_versions() -> dict[str, str]:
    """The installed versions of walkctl and the packages it computes with (``not installed`` for a missing one).

    Returns
    -------
    dict of str to str
        Package name to version, in the order of ``_PACKAGES``.
    """
    out = {}
    for name in _PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def _revision_of(directory: Path) -> str | None:
    try:
        rev = subprocess.run(["git", "rev-parse", "HEAD"], cwd=directory, capture_output=True, text=True, timeout=5)
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=directory,
                               capture_output=True, text=True, timeout=5)
    except (OSError, subprocess.SubprocessError):
        return None
    if rev.returncode != 0:
        return None
    return rev.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")


def git_revision() -> str:
    """The git revision of the walkctl source tree.

    For an installed (non-editable) package, whose files are outside any
    checkout, the revision of the working directory's checkout is given
    instead, marked as such; 'unknown' if neither exists.
    """
    own = _revision_of(Path(__file__).resolve().parent)
    if own is not None:
        return own
    cwd = _revision_of(Path.cwd())
    return f"installed package; working directory at {cwd}" if cwd is not None else "unknown"


def provenance(config_yaml: str, overrides: list[str], specs: list[dict[str, Any]]) -> dict[str, str]:
    """Root attributes every walkctl HDF5 file carries: what made it, from what, and on which machine.

    Parameters
    ----------
    config_yaml
        The resolved experiment (YAML).
    overrides
        The ``--set`` arguments.
    specs
        ``{id, entry_point, defaults}`` of every registry plugin used.

    Returns
    -------
    dict of str to str
        ``walkctl_version``, ``config``, ``overrides`` (JSON), ``git_revision``, ``created``,
        ``package_versions`` (JSON), ``machine`` (JSON: :func:`walkctl.numerics.machine.machine`, the CPU, the
        numerical packages, the BLAS in use) and ``specs`` (JSON); ``docs/result-format.md`` describes them.
    """
    from .. import __version__
    from ..numerics.machine import machine

    return {
        "walkctl_version": __version__,
        "config": config_yaml,
        "overrides": json.dumps(list(overrides)),
        "git_revision": git_revision(),
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "package_versions": json.dumps(package_versions()),
        "machine": json.dumps(machine()),
        "specs": json.dumps(specs),
    }


@contextmanager
def atomic_h5(path: str | os.PathLike[str]) -> Iterator[h5py.File]:
    """Open a temporary HDF5 file beside ``path``; on success it is flushed to disk and renamed onto ``path``
    (:func:`walkctl.io.atomic.atomic_path`)."""
    from ..numerics.atomic import atomic_path

    with atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as f:
            yield f


def checked_dataset(group: h5py.Group, name: str, value: object, units: str) -> h5py.Dataset:
    """A dataset with its ``units`` attribute, and with HDF5's Fletcher-32 checksum where the data allow one
    (numeric, not scalar, not empty), so that bytes changed on disk are found when the file is read instead of
    drawn as numbers.

    ``units`` is required so that no dataset is written without them (the strings are defined in
    :data:`walkctl.io.files.units.UNITS`).
    """
    data = np.asarray(value)
    filtered = data.ndim >= 1 and data.size > 0 and data.dtype.kind in "biufc"
    ds = group.create_dataset(name, data=data, fletcher32=filtered)
    ds.attrs["units"] = units
    return ds


def write_group(parent: h5py.Group, name: str, arrays: dict[str, Any], units: Mapping[str, str],
                attrs: dict[str, Any] | None = None) -> h5py.Group:
    """The group ``name`` with one :func:`checked_dataset` per array (its units from ``units``, by name) and
    the attributes ``attrs`` (JSON unless a plain scalar).

    Raises
    ------
    KeyError
        For an array without units: a dataset added to the schema needs its entry in the units table.
    """
    g = parent.require_group(name)
    for key, value in arrays.items():
        if key not in units:
            raise KeyError(f"/{g.name.strip('/')}/{key} has no units; add them to walkctl.io.files.dataset_units.UNITS")
        checked_dataset(g, key, value, units[key])
    for key, value in (attrs or {}).items():
        g.attrs[key] = attribute_value(value)
    return g


def attribute_value(value: object) -> object:
    """A group attribute as :func:`write_group` stores it: a plain scalar as it is, anything else as JSON."""
    return value if isinstance(value, (str, int, float, bool, np.number)) else json.dumps(value)
