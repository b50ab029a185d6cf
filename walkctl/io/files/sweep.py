"""The ``sweep`` result kind (``walkctl sweep``, :mod:`walkctl.studies.sweep_store`): the axes, one row per run
(parameters, metrics, status, message, wall time) and the trajectories kept; :class:`SweepData` is what the report
and the API draw."""

from __future__ import annotations

import json
import math
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import h5py
import numpy as np
import yaml

from ...exceptions import ResultFileError
from .. import yaml_input
from ..hdf5 import atomic_h5, checked_dataset, write_group
from ..units import description_unit
from .dataset_units import TEXT, UNITS, _axis_units, _per_column
from .layout import _arrays
from .schema import _parse_config, _plain, _root, _strings_array, verify_file

PENDING = "pending"
COMPLETED = "completed"


def _num(value: object) -> str:
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def write_sweep_file(path: Path, attrs: dict[str, Any], config_yaml: str, overrides: list[str],
                     axes: list[tuple[str, list[Any]]], params: list[tuple[Any, ...]], metric_names: list[str],
                     metric_descriptions: list[str], records: dict[int, Any],
                     trajectories: dict[int, dict[str, Any]]) -> dict[str, int]:
    """A ``sweep`` file from its run records (``index -> record`` with status, message, metrics, wall_time).

    Returns the count of runs per status (``pending`` for runs without a record).
    """
    n = len(params)
    status = [records[i].status if i in records else PENDING for i in range(n)]
    counts: dict[str, int] = {}
    for s in status:
        counts[s] = counts.get(s, 0) + 1
    base = _parse_config(config_yaml)
    with atomic_h5(path) as f:
        _root(f, "sweep", config_yaml, overrides, [], None)
        f.attrs.update(attrs)
        f.attrs.update({"complete": PENDING not in counts, "counts": json.dumps(counts),
                        "status": "complete" if PENDING not in counts else "incomplete",
                        "message": ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))})
        axis_units = _write_axes(f, axes, base)
        # a column of a non-numeric axis is NaN in params: its values are in params_json
        params_units = _per_column([(u if u != TEXT else "NaN: text in params_json", [p]) for u, (p, _) in
                                    zip(axis_units, axes)])
        metric_units = _per_column([(description_unit(d) or "1", [k]) for k, d in
                                    zip(metric_names, metric_descriptions)])
        m = np.array([[records[i].metrics.get(k, math.nan) if i in records else math.nan for k in metric_names]
                      for i in range(n)]).reshape(n, len(metric_names))
        g = write_group(f, "runs", {
            "params": np.array([[_numeric(v) for v in p] for p in params]).reshape(n, -1),
            "params_json": _strings_array([json.dumps(list(p)) for p in params]),
            "metrics": m, "status": _strings_array(status),
            "message": _strings_array([records[i].message if i in records else "" for i in range(n)]),
            "wall_time": np.array([records[i].wall_time if i in records else math.nan for i in range(n)])},
            {**UNITS["runs"], "params": params_units or "1", "metrics": metric_units or "1"})
        g["metrics"].attrs["names"] = json.dumps(metric_names)
        g["metrics"].attrs["descriptions"] = json.dumps(metric_descriptions)
        for i, traj in sorted(trajectories.items()):
            write_group(g, f"trajectories/{i}", traj, UNITS["runs/trajectories/<i>"])
    return counts


def _write_axes(f: h5py.File, axes: list[tuple[str, list[Any]]], base: dict[str, Any]) -> list[str]:
    """``/axes/axis_<i>``: each axis's values (numbers, else their JSON text) and config path; returns their units."""
    ax = f.create_group("axes")
    units = []
    for i, (axis_path, values) in enumerate(axes):
        nums = [_numeric(v) for v in values]
        numeric = not any(math.isnan(x) for x in nums)
        data = np.array(nums) if numeric else _strings_array([json.dumps(v) for v in values])
        units.append(_axis_units(axis_path, numeric, base))
        checked_dataset(ax, f"axis_{i}", data, units[-1]).attrs["path"] = axis_path
    return units



def _numeric(v: object) -> float:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else math.nan


@dataclass
class SweepAxis:
    """One axis of a sweep.

    Attributes
    ----------
    path : str
        Config field swept, e.g. ``"saturation.tau_max"``.
    spec : dict
        The axis as written in the sweep file (``grid``, ``values`` or
        ``distribution`` with its parameters).
    values : ndarray
        The axis values: float if numeric, else the JSON text of each value.
    """

    path: str
    spec: dict[str, Any]
    values: np.ndarray

    @property
    def kind(self) -> str:
        """``"grid"``, ``"values"`` or ``"random"``."""
        return "grid" if "grid" in self.spec else "values" if "values" in self.spec else "random"

    @property
    def numeric(self) -> bool:
        return self.values.dtype.kind in "fiu"

    @property
    def random(self) -> bool:
        return self.kind == "random"

    def describe(self) -> str:
        """E.g. ``"grid 2 .. 24, 12 values"`` or ``"uniform in [4.5, 5.5], 200 samples"``."""
        s = self.spec
        if self.kind == "grid":
            g = s["grid"]
            return f"grid {_num(g.get('start'))} .. {_num(g.get('stop'))}, {g.get('num')} values"
        if self.kind == "values":
            vals = s.get("values", [])
            text = ", ".join(json.dumps(v) for v in vals)
            return f"values [{text}]" if len(text) < 60 else f"{len(vals)} values [{text[:50]}...]"
        dist = s.get("distribution", "?")
        if dist == "normal":
            law = f"normal, mean {_num(s.get('mean'))}, std {_num(s.get('std'))}"
        else:
            law = f"{dist} in [{_num(s.get('low'))}, {_num(s.get('high'))}]"
        return f"{law}, {s.get('samples', len(self.values))} samples"


@dataclass
class SweepData:
    """Everything the report needs from a sweep file (arrays as NumPy).

    ``params``, ``metrics``, ``status``, ``message`` and ``wall_time`` have one
    row per run written to the file, ordered as the sweep's runs
    (``itertools.product`` over the axes, last axis fastest, for
    ``combine: product``).
    """

    path: Path
    attrs: dict[str, Any]
    spec: dict[str, Any]
    axes: list[SweepAxis]
    metric_names: list[str]
    metric_descriptions: list[str]
    params: np.ndarray
    params_json: list[str]
    metrics: np.ndarray
    status: np.ndarray
    message: list[str]
    wall_time: np.ndarray
    counts: dict[str, int] = field(default_factory=dict)

    @property
    def name(self) -> str:
        """The sweep's name (from its sweep file), else the file stem."""
        return str(self.spec.get("name") or self.path.stem)

    @property
    def description(self) -> str:
        return str(self.spec.get("description") or "")

    @property
    def combine(self) -> str:
        return str(self.attrs.get("combine", self.spec.get("combine", "product")))

    @property
    def n_runs(self) -> int:
        """Runs written to the file (made or pending)."""
        return len(self.status)

    @property
    def n_combinations(self) -> int:
        """Runs of the whole sweep: the product (or, for zip, the common length) of the axis lengths."""
        lengths = [len(a.values) for a in self.axes]
        if not lengths:
            return self.n_runs
        return int(np.prod(lengths)) if self.combine == "product" else min(lengths)

    @property
    def complete(self) -> bool:
        return bool(self.attrs.get("complete", PENDING not in self.counts))

    @property
    def ran(self) -> np.ndarray:
        """Whether each run was made (its status is not ``pending``), shape (N,)."""
        return self.status != PENDING

    @property
    def walked(self) -> np.ndarray:
        """Whether each run walked every step: the ``walked`` metric if recorded, else the status."""
        if "walked" in self.metric_names:
            w = self.metrics[:, self.metric_names.index("walked")]
            return np.isfinite(w) & (w > 0.5) & self.ran
        return self.status == COMPLETED

    def metric(self, name: str) -> np.ndarray:
        """The values of one metric, shape (N,)."""
        return self.metrics[:, self.metric_names.index(name)]

    @property
    def random_axes(self) -> list[int]:
        """Indices of the Monte Carlo axes."""
        return [i for i, a in enumerate(self.axes) if a.random]

    @property
    def is_2d_grid(self) -> bool:
        """A product of exactly two numeric grid or list axes."""
        return (self.combine == "product" and len(self.axes) == 2
                and all(a.numeric and not a.random for a in self.axes))

    @property
    def is_1d_grid(self) -> bool:
        """A single grid or list axis."""
        return len(self.axes) == 1 and not self.axes[0].random


def _strings(ds: h5py.Dataset) -> list[str]:
    return [str(s) for s in ds.asstr()[()]] if ds.shape else []


def _json(value: object, default: object) -> Any:
    try:
        out = json.loads(_plain(value))
    except (TypeError, ValueError):
        return default
    return out if isinstance(out, type(default)) else default


def _count(status: Iterable[object]) -> dict[str, int]:
    return dict(Counter(str(s) for s in status))


def read_sweep(path: str | Path) -> SweepData:
    """Read a sweep file written by ``walkctl sweep``.

    Parameters
    ----------
    path : str or Path
        The HDF5 sweep file.

    Returns
    -------
    SweepData

    Raises
    ------
    ResultFileError
        If the file does not exist, is not HDF5, is not a sweep file or has no
        ``/runs`` group.
    """
    path = Path(path)
    if not path.is_file():
        raise ResultFileError(f"{path}: no such sweep file")
    try:
        with h5py.File(path, "r") as f:
            attrs = {k: _plain(v) for k, v in f.attrs.items()}
            if attrs.get("kind") != "sweep":
                raise ResultFileError(f"{path}: not a sweep file (root attribute kind = {attrs.get('kind')!r})")
            if "runs" not in f:
                raise ResultFileError(f"{path}: no /runs group")
            # every dataset's checksum, the kept trajectories' too (read, checked, dropped: the table is wanted)
            verify_file(f, path, keep=lambda name: False)
            try:
                spec = yaml_input.loads(str(attrs.get("sweep", "")) or "") or {}
            except yaml.YAMLError:
                spec = {}
            axis_specs = _json(attrs.get("axes"), [])
            axes = []
            for i in range(len(f["axes"]) if "axes" in f else 0):
                ds = f[f"axes/axis_{i}"]
                values = np.asarray(ds[()], dtype=float) if ds.dtype.kind in "fiu" else np.array(_strings(ds))
                a_spec = axis_specs[i] if i < len(axis_specs) and isinstance(axis_specs[i], dict) else {}
                axes.append(SweepAxis(str(_plain(ds.attrs.get("path", a_spec.get("path", f"axis {i}")))),
                                      a_spec, values))
            runs = f["runs"]
            status = np.array(_strings(runs["status"]), dtype=object)
            n = len(status)
            m = runs["metrics"]
            names = _json(m.attrs.get("names"), _json(attrs.get("metrics"), []))
            descriptions = _json(m.attrs.get("descriptions"), [])
            descriptions += [""] * (len(names) - len(descriptions))
            return SweepData(
                path=path, attrs=attrs, spec=spec if isinstance(spec, dict) else {}, axes=axes,
                metric_names=[str(x) for x in names], metric_descriptions=[str(x) for x in descriptions],
                params=np.asarray(runs["params"][()], dtype=float).reshape(n, -1),
                params_json=_strings(runs["params_json"]) if "params_json" in runs else [""] * n,
                metrics=np.asarray(m[()], dtype=float).reshape(n, len(names)),
                status=status,
                message=_strings(runs["message"]) if "message" in runs else [""] * n,
                wall_time=np.asarray(runs["wall_time"][()], dtype=float) if "wall_time" in runs
                else np.full(n, math.nan),
                counts=_count(status))
    except OSError as exc:
        if isinstance(exc, ResultFileError):
            raise
        raise ResultFileError(f"{path}: cannot read as HDF5 ({exc})") from exc
    except KeyError as exc:
        raise ResultFileError(f"{path}: incomplete sweep file ({exc})") from exc




def read_sweep_trajectories(path: str | Path) -> dict[int, dict[str, np.ndarray]]:
    """The trajectories a sweep kept (``keep_trajectories``): run index -> ``{t, q, qd, tau, step}``; ``{}`` if none.

    Raises
    ------
    ResultFileError
        If the file cannot be read or a trajectory fails its checksum.
    """
    path = Path(path)
    try:
        with h5py.File(path, "r") as f:
            group = f.get("runs/trajectories")
            if not isinstance(group, h5py.Group):
                return {}
            verified = verify_file(f, path)
            spec = {"t": (), "q": (0,), "qd": (0,), "tau": (0,), "step": ()}
            return {int(k): {name: v for name, v in _arrays(f, f"runs/trajectories/{k}", spec, verified).items()}
                    for k in sorted(group, key=lambda k: int(k)) if k.isdigit()}
    except OSError as exc:
        if isinstance(exc, ResultFileError):
            raise
        raise ResultFileError(f"{path}: cannot read as HDF5 ({exc})") from exc
