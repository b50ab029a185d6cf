"""What every walkctl result file shares: the root attributes and the checks a file passes when it is read.

Result kinds, named by the root attribute ``kind`` (``docs/result-format.md``), each written and read by one
module of this package:

* ``walk`` -- ``walkctl simulate``: ``/reference``, ``/simulation`` (with ``/simulation/impacts``), ``/analysis``
  and, with a torque limit, ``/unsaturated`` (:mod:`.walk`);
* ``poincare`` -- ``walkctl poincare``: a walk plus ``/poincare`` (and ``/poincare/convergence``) (:mod:`.walk`,
  the group in :mod:`.poincare`);
* ``reference`` -- ``walkctl tune-trajectory``: ``/reference`` only (:mod:`.reference`);
* ``sweep`` and ``saturation_study`` -- written by :mod:`walkctl.studies` through :mod:`.sweep` and :mod:`.study`.

Every file carries the root attributes of :func:`walkctl.io.hdf5.provenance` (among them ``machine``: the CPU, the
numerical packages and the BLAS in use, read back by :func:`machine_of`; files written before it have none and
read as before), ``kind``, ``schema_version`` (:data:`SCHEMA_VERSION`; files of walkctl 0.1.0 have none and read
as version 1) and ``robot``: the joint names, actuated joints, point names and segment lines, so that figures need
no second copy of the kinematics.  Joint positions are stored per sample (``points``).  Every dataset has a
``units`` attribute, from :data:`walkctl.io.files.dataset_units.UNITS` (a dataset without an entry there is not written);
readers do not need it, so older files read as before.

A file before it is written, and the groups of a file as its readers see them, are :mod:`.layout`'s.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import h5py
import numpy as np
import yaml

from ...exceptions import ResultFileError
from .. import yaml_input
from ..hdf5 import provenance

if TYPE_CHECKING:
    from ...robots.base import Robot
    from ...robots.planar_biped import PlanarBiped

SCHEMA_VERSION = 2
KINDS = ("walk", "poincare", "reference", "sweep", "saturation_study")
#: root attribute ``checksums``: every numeric dataset (not scalar, not empty) carries HDF5's Fletcher-32
#: checksum (:func:`walkctl.io.hdf5.checked_dataset`); in a file without the attribute (written before it), the
#: checksums that are there are verified
CHECKSUMS = "fletcher32"
#: the per-sample datasets whose every value must be finite, and the groups that hold them
FINITE = ("t", "q", "qd", "tau")
_SAMPLE_GROUPS = ("simulation", "unsaturated", "reference", "runs/trajectories/")


def file_kind(path: str | Path) -> str:
    """The root ``kind`` of a result file (``walk`` for a 0.1.0 file with ``/simulation``).

    Raises
    ------
    ResultFileError
        If the file is missing or not a walkctl HDF5 file.
    """
    path = Path(path)
    if not path.is_file():
        raise ResultFileError(f"{path}: no such result file")
    try:
        with h5py.File(path, "r") as f:
            kind = _plain(f.attrs.get("kind", ""))
            if kind is not None and not isinstance(kind, str):
                raise ResultFileError(f"{path}: the root attribute 'kind' is {type(kind).__name__} "
                                      f"{str(kind)[:60]}, not one of {', '.join(KINDS)}; the file is not "
                                      f"walkctl's or was changed.")
            if kind:
                return str(kind)
            if "poincare" in f:
                return "poincare"
            if "simulation" in f:
                return "walk"
            if "reference" in f:
                return "reference"
    except OSError as exc:
        if isinstance(exc, ResultFileError):
            raise
        raise ResultFileError(f"{path}: cannot read as HDF5 ({exc})") from None
    raise ResultFileError(f"{path}: not a walkctl result file (no kind attribute and no /simulation or /reference)")


def machine_of(attrs: h5py.AttributeManager | dict[str, Any]) -> dict[str, Any]:
    """The machine a file was written on: its root attribute ``machine``, decoded
    (:func:`walkctl.numerics.machine.machine`).

    Parameters
    ----------
    attrs
        A file's root attributes (as read, or the ``attrs`` of :class:`WalkData`, :class:`SweepData` or
        :func:`read_study`).

    Returns
    -------
    dict
        ``cpu_model``, ``versions``, ``blas``, ...; ``{}`` for a file written before walkctl recorded the
        machine (or whose attribute is not a JSON object).
    """
    record = _json_attr(attrs, "machine")
    return record if isinstance(record, dict) else {}


def root_attributes(path: str | Path, *names: str) -> dict[str, Any]:
    """The root attributes ``names`` of an existing file, as plain values; ``{}`` if it is not HDF5 (for the
    checks made before a file is replaced)."""
    try:
        with h5py.File(path, "r") as f:
            return {k: _plain(f.attrs[k]) for k in names if k in f.attrs}
    except (OSError, ValueError):
        return {}


def robot_geometry(robot: Robot) -> dict[str, Any]:
    """What the report needs of a robot: joint, actuator and point names, segment lines, leg length."""
    return {"joints": list(robot.joint_names), "actuated": [robot.joint_names[j] for j in robot.actuated],
            "points": list(robot.point_names), "segments": [list(p) for p in robot.segment_lines],
            "swing_segments": [k in cast("PlanarBiped", robot).topology.swing_path for k in range(robot.n_dof)],
            "leg_length": float(robot.leg_length), "slope": float(robot.slope)}


def points_of(robot: Robot, q: np.ndarray) -> np.ndarray:
    """Joint positions of every sample, shape (N, n_points, 2)."""
    from ...robots.base import over_samples

    q = np.asarray(q, dtype=float).reshape(-1, robot.n_dof)
    return over_samples(robot, "joint_positions", q).reshape(len(q), len(robot.point_names), 2)


def root_attrs(kind: str, config_yaml: str, overrides: list[str], specs: list[dict[str, Any]],
               robot: Robot | None) -> dict[str, Any]:
    """The root attributes every result file starts with: provenance, ``kind``, ``schema_version``,
    ``checksums`` and (with a robot) ``robot``."""
    attrs: dict[str, Any] = dict(provenance(config_yaml, overrides, specs))
    attrs["kind"] = kind
    attrs["schema_version"] = SCHEMA_VERSION
    attrs["checksums"] = CHECKSUMS  # a reader then refuses a numeric dataset without one (rewritten)
    if robot is not None:
        attrs["robot"] = json.dumps(robot_geometry(robot))
    return attrs


def _root(f: h5py.File, kind: str, config_yaml: str, overrides: list[str], specs: list[dict[str, Any]],
          robot: Robot | None) -> None:
    f.attrs.update(root_attrs(kind, config_yaml, overrides, specs, robot))


def _json_attr(attrs: h5py.AttributeManager | dict[str, Any], key: str) -> Any:
    """A JSON-encoded attribute, decoded; ``{}`` if missing or not valid JSON."""
    raw = attrs.get(key)
    if raw is None:
        return {}
    if isinstance(raw, bytes):
        raw = raw.decode()
    try:
        return json.loads(raw)
    except (TypeError, ValueError):
        return {}


def _plain(value: Any) -> Any:
    """HDF5 attribute value as a plain Python object."""
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.generic):
        return value.item()
    return value


def _damaged(path: object, what: str) -> ResultFileError:
    return ResultFileError(f"{path}: {what}. The file was changed or damaged after walkctl wrote it; write it "
                           f"again (the command that made it).")


def _check_samples(path: object, name: str, value: np.ndarray) -> None:
    """A per-sample dataset (:data:`FINITE`) of a sample group: finite, and a time that never runs backwards."""
    if value.dtype.kind not in "biufc":
        return
    bad = ~np.isfinite(value)
    if bad.any():
        first = int(np.argwhere(bad)[0][0])
        raise _damaged(path, f"/{name} holds {int(bad.sum())} values that are not finite (NaN or inf; the first "
                             f"in row {first}); walkctl writes finite samples there")
    if name.rsplit("/", 1)[-1] == "t" and value.ndim == 1 and value.size > 1:
        back = np.flatnonzero(np.diff(value) < 0)
        if back.size:
            i = int(back[0])
            raise _damaged(path, f"/{name} runs backwards (row {i + 1}: {value[i + 1]:.6g} s after {value[i]:.6g} "
                                 f"s); time never decreases in a walkctl file")


def _is_sample(name: str) -> bool:
    group, _, leaf = name.rpartition("/")
    return leaf in FINITE and (group in _SAMPLE_GROUPS or group.startswith("runs/trajectories/"))


def verify_file(f: h5py.File, path: object | None = None, keep: Callable[[str], bool] = lambda name: True
                ) -> dict[str, np.ndarray]:
    """Read every dataset of an open result file once, so that each checksum is verified, and check the samples.

    Parameters
    ----------
    f
        The open file.
    path
        Names the file in messages (default: its file name).
    keep
        Which datasets' values to return (by name, without the leading ``/``); the others are read, checked
        and dropped (a sweep's trajectories, when only its table is wanted).

    Returns
    -------
    dict of str to ndarray
        The values read, by name, for the readers to use instead of reading again.

    Raises
    ------
    ResultFileError
        A dataset whose checksum fails (Fletcher-32 reads as an OSError), a numeric dataset without one in a
        file that says every one has one (root attribute ``checksums``), a per-sample dataset (t, q, qd, tau of
        a walk, a reference or a kept trajectory) with NaN or inf, or a time that runs backwards.
    """
    path = path if path is not None else f.filename
    required = _plain(f.attrs.get("checksums", "")) == CHECKSUMS
    found: list[tuple[str, h5py.Dataset]] = []  # the objects as visited: a lookup by path costs as much again
    f.visititems(lambda name, obj: found.append((name, obj)) if isinstance(obj, h5py.Dataset) else None)
    out: dict[str, np.ndarray] = {}
    for name, ds in found:
        numeric = ds.dtype.kind in "biufc" and ds.ndim >= 1 and ds.size > 0
        if numeric and required and not ds.fletcher32:
            raise _damaged(path, f"/{name} has no checksum, though walkctl writes one on every numeric dataset "
                                 f"(root attribute checksums = {CHECKSUMS})")
        if not numeric or not ds.fletcher32:
            continue  # strings and scalars carry no checksum: they are read and checked where they are used
        try:
            value = np.asarray(ds[()])
        except (OSError, ValueError, TypeError) as exc:  # a Fletcher-32 mismatch reads as OSError
            raise _damaged(path, f"/{name} cannot be read: its data fail their checksum or are damaged "
                                 f"({type(exc).__name__}: {str(exc)[:120]})") from None
        if _is_sample(name):
            _check_samples(path, name, value)
        if keep(name):
            out[name] = value
    return out


def _float_attr(attrs: h5py.AttributeManager, key: str) -> float:
    try:
        return float(attrs[key])
    except (KeyError, TypeError, ValueError):
        return math.nan


def _parse_config(text: object) -> dict[str, Any]:
    """The resolved experiment YAML, or ``{}`` if it cannot be parsed."""
    try:
        data = yaml_input.loads(_plain(text) or "")
    except yaml.YAMLError:
        return {}
    return data if isinstance(data, dict) else {}


def _check_lengths(path: Path | str, group: str, arrays: dict[str, np.ndarray]) -> None:
    """Every per-sample dataset of ``group`` has as many rows as its ``t``."""
    n = len(arrays.get("t", ()))
    bad = [f"{k} {len(v)}" for k, v in arrays.items() if k != "t" and len(v) and len(v) != n]
    if bad:
        raise ResultFileError(f"{path}: /{group} has {n} times but {', '.join(bad[:4])} rows; the file is not "
                              f"walkctl's or was changed.")


def _strings_array(values: list[str]) -> np.ndarray:
    """Strings as HDF5 variable-length UTF-8."""
    return np.array(values, dtype=h5py.string_dtype())
