"""``run_sweep``: expand a sweep, run what is missing, keep every record, write the result."""

from __future__ import annotations

import signal
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator

from ..io.experiment import load_experiment
from .sweep_execute import dask_records, local_records
from .sweep_runner import RunCase, RunRecord
from .sweep_spec import Sweep
from .sweep_store import Journal, journal_path, pending, write_sweep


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
    def handler(signum: int, frame: Any) -> None:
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


def sweep_output(sweep: Sweep, output: str | Path | None) -> Path:
    return Path(output) if output is not None else Path(sweep.spec.output.format(name=sweep.spec.name))


def run_sweep(sweep: Sweep, *, output: str | Path | None = None, resume: bool = False, fresh: bool = False,
              scheduler: str | None = None, workers: int | None = None, limit: int | None = None,
              progress: bool = True) -> SweepOutcome:
    """Run the sweep's missing runs and write its HDF5 file.

    Parameters
    ----------
    scheduler : str, optional
        ``None`` for the local process pool, ``"local"`` for a Dask LocalCluster,
        or ``"tcp://host:port"`` for an existing Dask scheduler.
    limit : int, optional
        Only the first ``limit`` runs (a shortened sweep, e.g. in CI).
    """
    path = sweep_output(sweep, output)
    base = load_experiment(sweep.base_path, list(sweep.spec.overrides))  # fails early on a bad base
    runs = sweep.runs()[:limit] if limit else sweep.runs()
    journal = Journal(journal_path(path), sweep.fingerprint() + f":{len(runs)}", resume, fresh)
    todo = pending(runs, journal.records)
    metrics = tuple(sweep.spec.metrics)
    cases = [RunCase(i, str(sweep.base_path), sweep.overrides_for(runs[i]), metrics, sweep.spec.keep_trajectories)
             for i in todo]
    trajectories: dict[int, dict[str, Any]] = {}
    interrupted = ""
    ran = 0
    records = (local_records(cases, workers) if scheduler is None else dask_records(cases, scheduler, workers))
    with _sigterm_as_interrupt(), _progress(progress, len(runs), len(runs) - len(todo)) as advance:
        try:
            for rec in records:
                if rec.trajectory is not None:
                    trajectories[rec.index] = rec.trajectory
                journal.append(RunRecord(rec.index, rec.status, rec.message, rec.metrics, rec.wall_time))
                ran += 1
                advance()
        except KeyboardInterrupt as exc:
            interrupted = f"interrupted ({exc or 'Ctrl-C'})"
        except BrokenProcessPool as exc:
            interrupted = f"a worker process died ({exc})"
        finally:
            if hasattr(records, "close"):
                records.close()
    counts = write_sweep(path, sweep, runs, journal.records, trajectories, base.resolved_yaml(), len(sweep.runs()))
    journal.close(remove="pending" not in counts and not sweep.spec.keep_trajectories)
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
        def render(self, task: Any) -> Any:  # runs per second
            from rich.text import Text

            return Text(f"{task.speed:.2f} runs/s" if task.speed else "- runs/s")

    with Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(), Rate(""), TimeElapsedColumn(),
                  TextColumn("eta"), TimeRemainingColumn(), transient=False) as bar:
        task = bar.add_task("runs", total=total, completed=done)
        yield lambda: bar.advance(task)
