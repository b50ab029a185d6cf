"""``run_sweep``: expand a sweep, run what is missing, keep every record, write the result."""

from __future__ import annotations

import itertools
import math
import signal
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterator

from ..io.experiment import load_experiment
from .sweep_execute import dask_records, local_records
from .sweep_runner import RunCase
from .sweep_spec import Sweep
from .sweep_store import (
    Journal,
    fingerprint_mismatch,
    journal_path,
    pending,
    stored_fingerprint,
    sweep_fingerprint,
    write_sweep,
)

if TYPE_CHECKING:
    from types import FrameType

    from rich.progress import Task
    from rich.text import Text


@dataclass
class SweepOutcome:
    path: Path
    counts: dict[str, int]
    total: int
    ran: int
    interrupted: str = ""

    @property
    def complete(self) -> bool:
        return "pending" not in self.counts

    @property
    def all_walked(self) -> bool:
        return self.complete and set(self.counts) <= {"completed"}


@contextmanager
def _sigterm_as_interrupt() -> Iterator[None]:
    def handler(signum: int, frame: FrameType | None) -> None:
        raise KeyboardInterrupt(f"signal {signum}")

    try:
        previous = signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not in the main thread
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


#: the most runs one sweep may have (each is a journal line and a row of the result)
MAX_RUNS = 5_000_000


def expand_runs(sweep: Sweep, limit: int | None = None) -> tuple[list[tuple[Any, ...]], int]:
    """(the first ``limit`` runs, the number of runs of the whole sweep), without expanding more than kept.

    Raises
    ------
    ConfigError
        More than :data:`MAX_RUNS` runs would be kept.
    """
    from ..exceptions import ConfigError

    values = sweep.axis_values
    zipped = sweep.spec.combine == "zip"
    total = min(map(len, values)) if zipped else math.prod(map(len, values))
    kept = min(total, limit) if limit else total
    if kept > MAX_RUNS:
        raise ConfigError(f"{sweep.source}: the sweep has {total:,} runs ({' x '.join(str(len(v)) for v in values)}"
                          f"); at most {MAX_RUNS:,} are accepted in one sweep. Use fewer values or samples, or "
                          f"--limit.")
    combos = zip(*values) if zipped else itertools.product(*values)
    return list(itertools.islice(combos, kept)), total


def sweep_output(sweep: Sweep, output: str | Path | None) -> Path:
    """``--output``, else the sweep's ``output`` with ``{name}`` filled in (no other placeholder: a format string
    would let a sweep file reach attributes, ``{name.__class__}``), tagged ``-<6 hex>`` by ``--set`` overrides
    (:func:`walkctl.experiment.run.overrides_tag`)."""
    from ..exceptions import ConfigError

    if output is not None:
        return Path(output)
    template = sweep.spec.output
    filled = template.replace("{name}", sweep.spec.name)
    if "{" in filled or "}" in filled or not filled.strip():
        raise ConfigError(f"{sweep.source}: field 'output' ({template[:80]!r}) must be a file path with at most the "
                          f"placeholder {{name}} (the sweep's name).")
    path = Path(filled)
    if sweep.extra_overrides:  # as for an experiment: a --set sweep does not replace the sweep as written
        from ..experiment.run import overrides_tag

        path = path.with_name(f"{path.stem}-{overrides_tag(sweep.extra_overrides)}{path.suffix}")
    return path


def _check_output(path: Path, sweep: Sweep, fingerprint: dict[str, Any], has_journal: bool, overwrite: bool) -> None:
    """Refuse an output that is one of the sweep's inputs, or an existing result of another sweep."""
    from ..exceptions import ConfigError
    from ..io.outputs import check_output

    # the inputs, a directory, a device or FIFO (never opened), an unwritable place: before the first run
    inputs = (("the sweep file", sweep.source), ("its base experiment", sweep.base_path))
    check_output(path, inputs=inputs, source=sweep.source)
    check_output(journal_path(path), inputs=inputs, source=sweep.source, what="journal")
    if not path.exists() or has_journal or overwrite:
        return
    stored = stored_fingerprint(path)
    if stored is None:
        raise ConfigError(f"{sweep.source}: the output {path} exists and is not a result of this sweep; it is "
                          f"replaced only with --overwrite. Give another --output, or --overwrite.")
    changed = fingerprint_mismatch(stored, fingerprint)
    if changed:
        raise ConfigError(f"{sweep.source}: the output {path} holds the result of another version of this sweep "
                          f"({changed} differs); it is replaced only with --overwrite. Give another --output, or "
                          f"--overwrite.")


def run_sweep(sweep: Sweep, *, output: str | Path | None = None, resume: bool = False, fresh: bool = False,
              scheduler: str | None = None, workers: int | None = None, limit: int | None = None,
              progress: bool = True, overwrite: bool = False) -> SweepOutcome:
    """Run the sweep's missing runs and write its HDF5 file.

    Parameters
    ----------
    scheduler : str, optional
        ``None`` for the local process pool, ``"local"`` for a Dask LocalCluster,
        or ``"tcp://host:port"`` for an existing Dask scheduler.
    limit : int, optional
        Only the first ``limit`` runs (a shortened sweep, e.g. in CI).
    overwrite : bool
        Replace an existing result of another sweep (or of another version of this one).

    Raises
    ------
    ConfigError
        Before any run: a bad base, axis path or value, an existing journal without ``resume``/``fresh``, a
        journal or result of another version of the sweep (naming what changed), an output that is an input.
    ResultFileError
        A damaged journal.
    """
    path = sweep_output(sweep, output)
    base = load_experiment(sweep.base_path, list(sweep.overrides))  # fails early on a bad base
    runs, total = expand_runs(sweep, limit)
    fingerprint = sweep_fingerprint(sweep, base.resolved_yaml(), len(runs))  # resolves every axis value
    has_journal = journal_path(path).exists() and not fresh
    _check_output(path, sweep, fingerprint, has_journal, overwrite)
    keep = sweep.spec.keep_trajectories
    journal = Journal(journal_path(path), fingerprint, resume, fresh, keep)
    todo = pending(runs, journal.records)
    metrics = tuple(sweep.spec.metrics)
    cases = (RunCase(i, str(sweep.base_path), sweep.overrides_for(runs[i]), metrics, keep) for i in todo)
    interrupted = ""
    ran = 0
    records = (local_records(cases, workers) if scheduler is None else dask_records(cases, scheduler, workers))
    try:
        with _sigterm_as_interrupt(), _progress(progress, len(runs), len(runs) - len(todo)) as advance:
            try:
                for rec in records:
                    journal.append(rec)
                    ran += 1
                    advance()
            except KeyboardInterrupt as exc:
                interrupted = f"interrupted ({str(exc) or 'Ctrl-C'})"
            except BrokenProcessPool as exc:
                interrupted = f"a worker process died ({exc})"
            finally:
                if hasattr(records, "close"):
                    records.close()
    except BaseException:
        journal.close(remove=not journal.records)  # e.g. an unreachable scheduler: no journal left to block
        raise
    if interrupted and not pending(runs, journal.records):
        # the signal came after the last run was in (while the pool shut down): the sweep is complete, and
        # "interrupted, --resume" would send the user to resume a sweep with nothing left to run
        interrupted = ""
    trajectories = journal.trajectories_of(sorted(journal.records)) if keep else {}
    counts = write_sweep(path, sweep, runs, journal.records, trajectories, base.resolved_yaml(), total, fingerprint)
    journal.close(remove="pending" not in counts)  # a journal on disk means an unfinished sweep
    return SweepOutcome(path, counts, len(runs), ran, interrupted)


@contextmanager
def _progress(enabled: bool, total: int, done: int) -> Iterator[Any]:
    if not enabled:
        yield lambda: None
        return
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    class Rate(TextColumn):
        def render(self, task: Task) -> Text:  # runs per second
            from rich.text import Text

            return Text(f"{task.speed:.2f} runs/s" if task.speed else "- runs/s")

    with Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(), Rate(""), TimeElapsedColumn(),
                  TextColumn("eta"), TimeRemainingColumn(), transient=False) as bar:
        task = bar.add_task("runs", total=total, completed=done)
        yield lambda: bar.advance(task)
