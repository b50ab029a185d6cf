"""HDF5 plumbing: atomic writes (temporary file, flushed, then renamed), groups, provenance.

What the files hold is defined in :mod:`walkctl.io.results`.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import subprocess
import tempfile
from contextlib import contextmanager
from importlib import metadata
from pathlib import Path
from typing import Any, Iterator

import h5py
import numpy as np

_PACKAGES = ("walkctl", "numpy", "scipy", "sympy", "numba", "pydantic", "h5py", "control", "cvxpy", "matplotlib",
             "typer", "pyyaml")


def package_versions() -> dict[str, str]:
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
    """Root attributes every walkctl HDF5 file carries."""
    from .. import __version__

    return {
        "walkctl_version": __version__,
        "config": config_yaml,
        "overrides": json.dumps(list(overrides)),
        "git_revision": git_revision(),
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "package_versions": json.dumps(package_versions()),
        "specs": json.dumps(specs),
    }


@contextmanager
def atomic_h5(path: str | os.PathLike[str]) -> Iterator[h5py.File]:
    """Open a temporary HDF5 file beside ``path``; rename it onto ``path`` on success."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        with h5py.File(tmp, "w") as f:
            yield f
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_group(parent: h5py.Group, name: str, arrays: dict[str, Any], attrs: dict[str, Any] | None = None) -> h5py.Group:
    g = parent.require_group(name)
    for key, value in arrays.items():
        g.create_dataset(key, data=np.asarray(value))
    for key, value in (attrs or {}).items():
        g.attrs[key] = value if isinstance(value, (str, int, float, bool, np.number)) else json.dumps(value)
    return g
