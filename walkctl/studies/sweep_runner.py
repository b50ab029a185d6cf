"""One run of a sweep: a pure function of its case, so any worker anywhere gives the same record."""

from __future__ import annotations

import math
import threading
import time
import traceback
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..analysis.metrics import walk_metrics
from ..exceptions import WalkctlError
from ..io.experiment import load_experiment

if TYPE_CHECKING:
    from ..experiment.build import BuildCache


@dataclass(frozen=True)
class RunCase:
    """What a worker needs: the base experiment, the run's overrides and the wanted metrics."""

    index: int
    base_path: str
    overrides: tuple[str, ...]
    metrics: tuple[str, ...]
    keep_trajectory: bool = False


@dataclass
class RunRecord:
    """Outcome of one run; ``status`` is the walk's status, or ``error`` if the run raised."""

    index: int
    status: str
    message: str
    metrics: dict[str, float]
    wall_time: float
    trajectory: dict[str, Any] | None = field(default=None)

    def to_json(self) -> dict[str, Any]:
        return {"index": self.index, "status": self.status, "message": self.message,
                "metrics": {k: (None if not math.isfinite(v) else v) for k, v in self.metrics.items()},
                "wall_time": self.wall_time}

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> "RunRecord":
        return cls(d["index"], d["status"], d["message"],
                   {k: (math.nan if v is None else float(v)) for k, v in d["metrics"].items()}, d["wall_time"])


#: the build cache of a sweep's worker process (set by :func:`init_worker`; None in the main process)
_WORKER_CACHE: BuildCache | None = None


def init_worker() -> None:
    """Initializer of a sweep's worker process: single-threaded BLAS and a build cache for its runs."""
    global _WORKER_CACHE
    from ..experiment import BuildCache
    from ..numerics.threads import single_threaded_blas

    # (the pool's own start, numerics.processes.process_pool, has made the worker die with its parent)
    single_threaded_blas()
    _WORKER_CACHE = BuildCache()


#: the build caches of a Dask worker, one per thread: a worker may run several cases at once (``--nthreads``),
#: and the built observer's sensors keep state during a walk, so two threads never share one
_DASK_CACHES = threading.local()


def run_case_on_worker(case: RunCase) -> RunRecord:
    """:func:`run_case` on a Dask worker: each of its threads keeps one :class:`BuildCache` for every run it is
    given (made at its first run), as a local pool's worker does (:func:`init_worker`), so runs can be sent one
    by one and each reaches the journal as soon as it is done."""
    cache = getattr(_DASK_CACHES, "cache", None)
    if cache is None:
        from ..experiment import BuildCache

        cache = _DASK_CACHES.cache = BuildCache()
    return run_case(case, cache)


def run_case(case: RunCase, cache: BuildCache | None = None) -> RunRecord:
    """Simulate one case and compute its metrics; never raises for a bad run.

    ``cache`` (a :class:`~walkctl.experiment.BuildCache`) shares the built parts between runs; default: the
    worker process's own (:func:`init_worker`), none in the main process.
    """
    from ..analysis.feasibility import judge
    from ..analysis.tracking import swing_foot_clearance
    from ..experiment import build, poincare_analysis, walk
    from ..experiment.run import study_stop_on

    t0 = time.perf_counter()
    nan = {m: math.nan for m in case.metrics}
    try:
        loaded = load_experiment(case.base_path, list(case.overrides))
        built = build(loaded, cache=cache if cache is not None else _WORKER_CACHE)
        # a study of many walks: engine auto compiles; a walk counts as walked only while a robot could do it
        res = walk(loaded, built, planned_steps=math.inf, stop_on=study_stop_on(loaded))
        verdict = judge(built.plant, res, built.reference.period, loaded.config.feasibility)
        values = walk_metrics(built, res, swing_foot_clearance(built.plant, res, built.reference.period), verdict)
        if "spectral_radius" in case.metrics:
            pr = poincare_analysis(loaded, built, workers=1)[0]
            values["spectral_radius"] = pr.spectral_radius if pr.converged else math.nan
        traj = None
        if case.keep_trajectory:
            traj = {"t": res.t, "q": res.q, "qd": res.qd, "tau": res.tau, "step": res.step}
        return RunRecord(case.index, res.status, res.message, {m: float(values[m]) for m in case.metrics},
                         time.perf_counter() - t0, traj)
    except (WalkctlError, ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
        return RunRecord(case.index, "error", f"{type(exc).__name__}: {exc}", nan, time.perf_counter() - t0)
    except Exception as exc:  # noqa: BLE001 - a failing run must not stop the sweep; the trace is kept
        tb = traceback.format_exc(limit=3)
        return RunRecord(case.index, "error", f"{type(exc).__name__}: {exc}\n{tb}", nan, time.perf_counter() - t0)
