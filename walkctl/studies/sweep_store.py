"""Sweep results: an append-only journal while running, one HDF5 file at the end.

Every finished run is appended to ``<result>.journal.jsonl`` and flushed to
disk at once (its trajectory, with ``keep_trajectories``, first, as
``<result>.journal.d/run-<index>.npz``), so killing the sweep loses only the
runs in flight; ``--resume`` reads the journal and runs only what is missing.
A line torn by a kill is cut off before the journal is appended to again.
The HDF5 file is written atomically from the journal, complete or not; once it
holds every run, the journal and its trajectories are removed, so a journal on
disk always means an unfinished sweep.

The journal's header holds the sweep's fingerprint (:func:`sweep_fingerprint`):
the sweep file, the fully resolved configuration of the base experiment and of
every value of every axis (config blocks included), ``$WALKCTL_CONFIG_PATH``,
the walkctl version and the number of runs. Resuming under another fingerprint
is refused, naming what changed; the HDF5 file stores it too, so that a finished
result is replaced only by the same sweep (or with ``--overwrite``).

HDF5 layout::

    /            attrs: kind = "sweep", sweep (the sweep file), base_config (resolved YAML of the base
                        experiment with the sweep's overrides), combine, seed, metrics (JSON), axes (JSON),
                        complete (every run of the file was made), combinations (runs of the full sweep),
                        shortened (--limit kept fewer), counts (JSON: runs per status), fingerprint (JSON),
                        + provenance
    /axes/axis_<i>                 values of axis i (float, or JSON text for non-numeric values)
    /runs/params (N, n_axes)       numeric parameters (NaN where not numeric); params_json (N,) as text
    /runs/metrics (N, n_metrics)   attrs names (JSON), descriptions (JSON)
    /runs/status (N,)              walk status, "error", or "pending" if never run
    /runs/message (N,)  /runs/wall_time (N,)
    /runs/trajectories/<index>/    t, q, qd, tau, step (only with keep_trajectories)

Every dataset has a ``units`` attribute (``docs/result-format.md``).
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
from pathlib import Path
from typing import Any, Iterable

import numpy as np

from ..analysis.metrics import METRICS
from ..exceptions import ResultFileError
from ..io.files.schema import root_attributes
from ..io.files.sweep import write_sweep_file
from .sweep_runner import RunRecord
from .sweep_spec import Sweep

#: what the fingerprint is made of, in the order a mismatch names them
FINGERPRINT_PARTS = {"sweep": "the sweep file", "base": "the base experiment or one of its config blocks",
                     "axes": "a config block or value named by an axis", "config_path": "$WALKCTL_CONFIG_PATH",
                     "version": "the walkctl version", "runs": "the number of runs (--limit)"}


def journal_path(result: Path) -> Path:
    return result.with_name(result.name + ".journal.jsonl")


def trajectory_dir(result: Path) -> Path:
    return result.with_name(result.name + ".journal.d")


def _digest(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def sweep_fingerprint(sweep: Sweep, base_yaml: str, n_runs: int) -> dict[str, Any]:
    """The parts of the sweep's fingerprint (:data:`FINGERPRINT_PARTS`).

    Every value of every axis is resolved on the base once (``load_experiment`` with the axis's override), so an
    edited config block an axis names changes the fingerprint, and a bad axis path or value is a
    :class:`~walkctl.exceptions.ConfigError` before any run. Values are resolved per axis, not per run: the
    runs combine them, and a block's content does not depend on the other axes. Of a numeric axis only the
    smallest and the largest value are resolved (about 20 ms each): a number names no block, and the schema's
    bounds are intervals, so the two ends check them all.
    """
    from .. import __version__
    from ..io.experiment import CONFIG_PATH_ENV, load_experiment

    resolved = []
    for ax, values in zip(sweep.spec.axes, sweep.axis_values):
        numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)
        checked = [min(values), max(values)] if numeric and values else values
        for v in dict.fromkeys(json.dumps(v, sort_keys=True) for v in checked):
            loaded = load_experiment(sweep.base_path, [*sweep.overrides, f"{ax.path}={v}"])
            resolved.append(loaded.resolved_yaml())
    return {"sweep": _digest(sweep.text), "base": _digest(base_yaml), "axes": _digest("\n---\n".join(resolved)),
            "config_path": os.environ.get(CONFIG_PATH_ENV, ""), "version": __version__, "runs": n_runs}


def fingerprint_mismatch(stored: dict[str, Any], current: dict[str, Any]) -> str:
    """What differs between two fingerprints, in words ('' if nothing)."""
    return ", ".join(what for key, what in FINGERPRINT_PARTS.items() if stored.get(key) != current.get(key))


class Journal:
    """Append-only record of finished runs, safe against a kill between two lines or inside one.

    Parameters
    ----------
    path : Path
        The journal file (:func:`journal_path`).
    fingerprint : dict
        :func:`sweep_fingerprint` of the sweep being run.
    resume : bool
        Read the records of an existing journal (refused if its fingerprint differs).
    fresh : bool
        Discard an existing journal and its trajectories.
    keep_trajectories : bool
        Records count as done only with their trajectory file.

    Raises
    ------
    ConfigError
        An existing journal without ``resume`` or ``fresh``, or of another sweep.
    ResultFileError
        A journal whose header or a line before the last is not a record.
    """

    def __init__(self, path: Path, fingerprint: dict[str, Any], resume: bool, fresh: bool,
                 keep_trajectories: bool = False):
        from ..exceptions import ConfigError

        self.path = path
        self.fingerprint = fingerprint
        self.trajectories = trajectory_dir(path.with_name(path.name.removesuffix(".journal.jsonl")))
        self.keep_trajectories = keep_trajectories
        self.records: dict[int, RunRecord] = {}
        self.torn = 0
        if path.exists() and not (resume or fresh):
            raise ConfigError(f"{path} holds the runs of an interrupted sweep. Continue it with --resume, or "
                              f"discard them with --fresh.")
        if path.exists() and resume:
            self._read()
        else:
            path.parent.mkdir(parents=True, exist_ok=True)
            shutil.rmtree(self.trajectories, ignore_errors=True)
            _write_durably(path, json.dumps({"fingerprint": fingerprint}) + "\n")
        self._file = open(path, "a", encoding="utf-8")

    def _read(self) -> None:
        from ..exceptions import ConfigError

        raw = self.path.read_bytes()
        complete = raw[:raw.rfind(b"\n") + 1]
        if len(complete) < len(raw):  # the last line was torn by a kill: cut it off before appending
            self.torn = 1
            with open(self.path, "r+b") as f:
                f.truncate(len(complete))
                os.fsync(f.fileno())
        lines = complete.decode("utf-8", errors="replace").splitlines()
        try:
            header = json.loads(lines[0])["fingerprint"]
            if not isinstance(header, dict):
                raise TypeError
        except (IndexError, KeyError, TypeError, json.JSONDecodeError):
            raise ResultFileError(f"{self.path}: the journal's first line is not a walkctl sweep header; it is "
                                  f"not this version's journal or it is damaged. Move it away, or start again "
                                  f"with --fresh.") from None
        changed = fingerprint_mismatch(header, self.fingerprint)
        if changed:
            raise ConfigError(f"{self.path}: {changed} changed since these runs were made; resuming would mix two "
                              f"sweeps. Restore it, or start again with --fresh.")
        for k, line in enumerate(lines[1:], start=2):
            try:
                rec = RunRecord.from_json(json.loads(line))
            except (json.JSONDecodeError, KeyError, TypeError, ValueError):
                raise ResultFileError(f"{self.path}: line {k} is not a run record (the journal is damaged). Move "
                                      f"it away, or start again with --fresh.") from None
            if self.keep_trajectories and not self._trajectory_file(rec.index).exists():
                continue  # its trajectory was lost: run it again
            self.records[rec.index] = rec

    def _trajectory_file(self, index: int) -> Path:
        return self.trajectories / f"run-{index}.npz"

    def append(self, rec: RunRecord) -> None:
        """Journal a finished run (its trajectory first, atomically), flushed to disk."""
        if rec.trajectory is not None:
            self.trajectories.mkdir(parents=True, exist_ok=True)
            target = self._trajectory_file(rec.index)
            tmp = target.with_name(f".{target.name}.{os.getpid()}.tmp")
            arrays: dict[str, Any] = {k: np.asarray(v) for k, v in rec.trajectory.items()}
            with open(tmp, "wb") as f:
                np.savez(f, **arrays)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, target)
        self.records[rec.index] = RunRecord(rec.index, rec.status, rec.message, rec.metrics, rec.wall_time)
        self._file.write(json.dumps(self.records[rec.index].to_json()) + "\n")
        self._file.flush()
        os.fsync(self._file.fileno())

    def trajectories_of(self, indices: Iterable[int]) -> dict[int, dict[str, Any]]:
        """The journaled trajectories of these runs (those that have one)."""
        out = {}
        for i in indices:
            f = self._trajectory_file(i)
            if f.exists():
                with np.load(f) as data:
                    out[i] = {k: data[k] for k in data.files}
        return out

    def close(self, remove: bool = False) -> None:
        """Close; ``remove`` (the result holds every run) deletes the journal and its trajectories."""
        self._file.close()
        if remove:
            self.path.unlink(missing_ok=True)
            shutil.rmtree(self.trajectories, ignore_errors=True)


def _write_durably(path: Path, text: str) -> None:
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())


def write_sweep(path: Path, sweep: Sweep, runs: list[tuple[Any, ...]], records: dict[int, RunRecord],
                trajectories: dict[int, dict[str, Any]], base_config: str, total: int | None = None,
                fingerprint: dict[str, Any] | None = None) -> dict[str, int]:
    """Write the sweep's HDF5 file from its records (:func:`walkctl.io.files.sweep.write_sweep_file`); returns the
    count of runs per status."""
    metrics = list(sweep.spec.metrics)
    n = len(runs)
    attrs = {"sweep": sweep.text, "base_config": base_config, "combine": sweep.spec.combine, "seed": sweep.spec.seed,
             "metrics": json.dumps(metrics),
             "axes": json.dumps([ax.model_dump(mode="json", by_alias=True) for ax in sweep.spec.axes]),
             "combinations": total if total is not None else n, "shortened": total is not None and total > n,
             "fingerprint": json.dumps(fingerprint or {})}
    axes = [(sweep.spec.axes[i].path, list(values)) for i, values in enumerate(sweep.axis_values)]
    return write_sweep_file(path, attrs, base_config, list(sweep.overrides), axes, runs, metrics,
                            [METRICS[k] for k in metrics], records, trajectories)


def stored_fingerprint(path: Path) -> dict[str, Any] | None:
    """The fingerprint of an existing sweep result (None: not a walkctl sweep file, or none stored)."""
    attrs = root_attributes(path, "kind", "fingerprint")
    if attrs.get("kind") != "sweep":
        return None
    try:
        value = json.loads(attrs.get("fingerprint", "null"))
    except (TypeError, ValueError):
        return None
    return value if isinstance(value, dict) and value else None


def pending(runs: Iterable[Any], done: dict[int, RunRecord]) -> list[int]:
    return [i for i, _ in enumerate(runs) if i not in done]
