"""HDF5 result files, written atomically (temporary file, then rename).

Layout (see ``docs/result-format.md``)::

    /                      attrs: walkctl_version, config (resolved YAML), overrides (JSON),
                                  git_revision, created, status, message, package_versions (JSON),
                                  specs (JSON: the registry spec of every plugin used)
    /reference/            t, q, qd, xi, w, tau, mu ; attrs: the tuned design (JSON in 'design')
    /simulation/           t, q, qd, tau, tau_requested, step, t_step
    /simulation/impacts/   t, q_minus, qd_minus, q_plus, qd_plus
    /analysis/             attrs: controller description (JSON), derived numbers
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

from ..exceptions import ResultFileError

_PACKAGES = ("walkctl", "numpy", "scipy", "pydantic", "h5py", "control", "cvxpy", "matplotlib", "typer", "pyyaml")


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


def reference_arrays(reference: Any, n: int = 701) -> dict[str, Any]:
    """The sampled reference over [0, T] as stored in ``/reference``."""
    t = np.linspace(0.0, reference.period, n)
    full = reference.full_state(t)  # the 4-link's knees follow their constraints
    dof = full.shape[-1] // 2
    return {"t": t, "q": full[:, :dof], "qd": full[:, dof:], "xi": reference.xi(t), "w": reference.w(t),
            "tau": reference.tau(t), "mu": reference.mu(t)}


def read_attrs(path: str | os.PathLike[str]) -> dict[str, Any]:
    try:
        with h5py.File(path, "r") as f:
            return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
    except (OSError, KeyError) as exc:
        raise ResultFileError(f"cannot read {path}: {exc}") from exc


def read_group(path: str | os.PathLike[str], name: str) -> dict[str, Any]:
    """All datasets of one group as arrays, plus its attributes under ``'attrs'``."""
    try:
        with h5py.File(path, "r") as f:
            if name not in f:
                raise ResultFileError(f"{path} has no group /{name}")
            g = f[name]
            out: dict[str, Any] = {k: g[k][()] for k in g if isinstance(g[k], h5py.Dataset)}
            out["attrs"] = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in g.attrs.items()}
            for k in g:
                if isinstance(g[k], h5py.Group):
                    out[k] = {kk: g[k][kk][()] for kk in g[k]}
            return out
    except OSError as exc:
        raise ResultFileError(f"cannot read {path}: {exc}") from exc
