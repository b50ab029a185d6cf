"""Sweep results: an append-only journal while running, one HDF5 file at the end.

Every finished run is appended to ``<result>.journal.jsonl`` and flushed to
disk at once, so killing the sweep loses only the runs in flight; ``--resume``
reads the journal and runs only what is missing.  The HDF5 file is written
atomically from the journal, complete or not.

HDF5 layout::

    /            attrs: kind = "sweep", sweep (the sweep file), base_config (resolved YAML of the base
                        experiment with the sweep's overrides), combine, seed, metrics (JSON), axes (JSON),
                        complete (every run of the file was made), combinations (runs of the full sweep),
                        shortened (--limit kept fewer), counts (JSON: runs per status), + provenance
    /axes/axis_<i>                 values of axis i (float, or JSON text for non-numeric values)
    /runs/params (N, n_axes)       numeric parameters (NaN where not numeric); params_json (N,) as text
    /runs/metrics (N, n_metrics)   attrs names (JSON), descriptions (JSON)
    /runs/status (N,)              walk status, "error", or "pending" if never run
    /runs/message (N,)  /runs/wall_time (N,)
    /runs/trajectories/<index>/    t, q, qd, tau, step (only with keep_trajectories)
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Iterable

import h5py
import numpy as np

from ..analysis.metrics import METRICS
from ..exceptions import ConfigError
from ..io.hdf5 import atomic_h5, provenance
from .runner import RunRecord
from .spec import Sweep


def journal_path(result: Path) -> Path:
    return result.with_name(result.name + ".journal.jsonl")


class Journal:
    """Append-only record of finished runs, safe against a kill between two lines."""

    def __init__(self, path: Path, fingerprint: str, resume: bool, fresh: bool):
        self.path = path
        self.records: dict[int, RunRecord] = {}
        if path.exists() and not (resume or fresh):
            raise ConfigError(f"{path} holds the runs of an interrupted sweep. Continue it with --resume, or "
                              f"discard them with --fresh.")
        if path.exists() and resume:
            self._read(fingerprint)
        else:
            path.parent.mkdir(parents=True, exist_ok=True)
            with open(path, "w") as f:
                f.write(json.dumps({"fingerprint": fingerprint}) + "\n")
        self._file = open(path, "a")

    def _read(self, fingerprint: str) -> None:
        with open(self.path) as f:
            lines = f.read().splitlines()
        header = json.loads(lines[0]) if lines else {}
        if header.get("fingerprint") != fingerprint:
            raise ConfigError(f"{self.path}: the sweep file or its base experiment changed since these runs were made; "
                              f"resuming would mix two sweeps. Use --fresh to start again.")
        for line in lines[1:]:
            try:
                rec = RunRecord.from_json(json.loads(line))
            except (json.JSONDecodeError, KeyError):
                continue  # a line cut short by a kill
            self.records[rec.index] = rec

    def append(self, rec: RunRecord) -> None:
        self.records[rec.index] = rec
        self._file.write(json.dumps(rec.to_json()) + "\n")
        self._file.flush()
        os.fsync(self._file.fileno())

    def close(self, remove: bool = False) -> None:
        self._file.close()
        if remove:
            self.path.unlink(missing_ok=True)


def _numeric(v: Any) -> float:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else math.nan


def write_sweep(path: Path, sweep: Sweep, runs: list[tuple[Any, ...]], records: dict[int, RunRecord],
                trajectories: dict[int, dict[str, Any]], base_config: str, total: int | None = None) -> dict[str, int]:
    """Write the sweep's HDF5 file from its records; returns the count of runs per status."""
    metrics = list(sweep.spec.metrics)
    n = len(runs)
    status = [records[i].status if i in records else "pending" for i in range(n)]
    counts: dict[str, int] = {}
    for s in status:
        counts[s] = counts.get(s, 0) + 1
    with atomic_h5(path) as f:
        f.attrs.update(provenance(base_config, list(sweep.spec.overrides), []))
        f.attrs.update({"kind": "sweep", "sweep": sweep.text, "base_config": base_config,
                        "combine": sweep.spec.combine, "seed": sweep.spec.seed, "metrics": json.dumps(metrics),
                        "axes": json.dumps([ax.model_dump(mode="json", by_alias=True) for ax in sweep.spec.axes]),
                        "complete": "pending" not in counts, "counts": json.dumps(counts),
                        "combinations": total if total is not None else n, "shortened": total is not None and total > n,
                        "status": "complete" if "pending" not in counts else "incomplete",
                        "message": ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))})
        axes = f.create_group("axes")
        for i, values in enumerate(sweep.axis_values):
            nums = [_numeric(v) for v in values]
            data = np.array(nums) if not any(math.isnan(x) for x in nums) else np.array([json.dumps(v) for v in values],
                                                                                     dtype=h5py.string_dtype())
            ds = axes.create_dataset(f"axis_{i}", data=data)
            ds.attrs["path"] = sweep.spec.axes[i].path
        g = f.create_group("runs")
        g.create_dataset("params", data=np.array([[_numeric(v) for v in p] for p in runs]).reshape(n, -1))
        g.create_dataset("params_json", data=np.array([json.dumps(list(p)) for p in runs], dtype=h5py.string_dtype()))
        m = np.array([[records[i].metrics.get(k, math.nan) if i in records else math.nan for k in metrics]
                      for i in range(n)]).reshape(n, len(metrics))
        ds = g.create_dataset("metrics", data=m)
        ds.attrs["names"] = json.dumps(metrics)
        ds.attrs["descriptions"] = json.dumps([METRICS[k] for k in metrics])
        g.create_dataset("status", data=np.array(status, dtype=h5py.string_dtype()))
        g.create_dataset("message", data=np.array([records[i].message if i in records else "" for i in range(n)],
                                                  dtype=h5py.string_dtype()))
        g.create_dataset("wall_time", data=np.array([records[i].wall_time if i in records else math.nan
                                                     for i in range(n)]))
        if trajectories:
            tg = g.create_group("trajectories")
            for i, traj in sorted(trajectories.items()):
                sub = tg.create_group(str(i))
                for k, v in traj.items():
                    sub.create_dataset(k, data=v)
    return counts


def pending(runs: Iterable[Any], done: dict[int, RunRecord]) -> list[int]:
    return [i for i, _ in enumerate(runs) if i not in done]
