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
import os
from pathlib import Path
from typing import Any, Iterable

from ..analysis.metrics import METRICS
from ..exceptions import ConfigError
from ..io.results import write_sweep_file
from .sweep_runner import RunRecord
from .sweep_spec import Sweep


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


def write_sweep(path: Path, sweep: Sweep, runs: list[tuple[Any, ...]], records: dict[int, RunRecord],
                trajectories: dict[int, dict[str, Any]], base_config: str, total: int | None = None) -> dict[str, int]:
    """Write the sweep's HDF5 file from its records (:func:`walkctl.io.results.write_sweep_file`); returns the
    count of runs per status."""
    metrics = list(sweep.spec.metrics)
    n = len(runs)
    attrs = {"sweep": sweep.text, "base_config": base_config, "combine": sweep.spec.combine, "seed": sweep.spec.seed,
             "metrics": json.dumps(metrics),
             "axes": json.dumps([ax.model_dump(mode="json", by_alias=True) for ax in sweep.spec.axes]),
             "combinations": total if total is not None else n, "shortened": total is not None and total > n}
    axes = [(sweep.spec.axes[i].path, list(values)) for i, values in enumerate(sweep.axis_values)]
    return write_sweep_file(path, attrs, base_config, list(sweep.spec.overrides), axes, runs, metrics,
                            [METRICS[k] for k in metrics], records, trajectories)


def pending(runs: Iterable[Any], done: dict[int, RunRecord]) -> list[int]:
    return [i for i, _ in enumerate(runs) if i not in done]
