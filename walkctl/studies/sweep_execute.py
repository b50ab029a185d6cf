"""Running the cases of a sweep: a local process pool by default, Dask on request.

Both executors yield :class:`RunRecord` objects as runs finish; the order does
not matter because every record carries its index and every run is a pure
function of its case.  Each local worker process keeps a
:class:`~walkctl.experiment.BuildCache`, so that a study of 1681 variants of
one experiment tunes its gait and designs its controller once per worker, not
1681 times, while every run still reaches the journal as soon as it is done.
Dask workers get the cases one by one, a few queued per worker, and keep a cache of their own
(:func:`~.sweep_runner.run_case_on_worker`): a killed Dask sweep loses only the runs in flight, as a local one.
"""

from __future__ import annotations

import itertools
import os
from concurrent.futures import FIRST_COMPLETED, Future, wait
from typing import Iterable, Iterator

from ..experiment import BuildCache
from .sweep_runner import RunCase, RunRecord, init_worker, run_case, run_case_on_worker

#: seconds to reach a Dask scheduler before the sweep is refused
CONNECT_TIMEOUT = 10.0
#: runs queued per worker beyond the one it runs: keeps the workers busy, and little to cancel on Ctrl-C
QUEUED_PER_WORKER = 2
#: the same for a Dask worker, whose runs cross the network and the scheduler (a few ms each)
DASK_QUEUED_PER_WORKER = 8


def local_records(cases: Iterable[RunCase], workers: int | None = None) -> Iterator[RunRecord]:
    """Run ``cases`` in a pool of ``workers`` processes (default: all cores); 1 runs in this process.

    Cases are taken lazily, a few per worker at a time. Closing the generator early (an interrupt) stops the
    pool at once (:func:`~walkctl.numerics.processes.stop_pool`): what finished has been yielded, the runs in
    flight are lost, and no worker outlives the command.
    """
    from ..numerics.processes import process_pool, stop_pool

    workers = workers or os.cpu_count() or 1
    if workers == 1:
        cache = BuildCache()
        for case in cases:
            yield run_case(case, cache)
        return
    pool = process_pool(workers, initializer=init_worker)
    queue = iter(cases)
    inflight: set[Future[RunRecord]] = {pool.submit(run_case, c)
                                        for c in itertools.islice(queue, workers * (1 + QUEUED_PER_WORKER))}
    finished = False
    try:
        while inflight:
            done, inflight = wait(inflight, return_when=FIRST_COMPLETED)
            for fut in done:
                nxt = next(queue, None)
                if nxt is not None:
                    inflight.add(pool.submit(run_case, nxt))
                yield fut.result()
        finished = True
    finally:
        if finished:
            pool.shutdown(wait=True)
        else:
            stop_pool(pool)


def dask_records(cases: Iterable[RunCase], scheduler: str, workers: int | None = None) -> Iterator[RunRecord]:
    """Run ``cases`` on a Dask cluster: ``scheduler`` is ``tcp://host:port`` or ``local``.

    ``local`` starts a ``LocalCluster`` of ``workers`` single-threaded processes.
    Requires the optional dependency ``dask[distributed]`` (``pip install walkctl[dask]``).
    """
    try:
        from dask.distributed import Client, LocalCluster
        from dask.distributed import as_completed as dask_as_completed
    except ImportError as exc:  # pragma: no cover - depends on the environment
        from ..exceptions import ConfigError

        raise ConfigError("the Dask executor needs dask[distributed]: pip install 'walkctl[dask]'") from exc
    cluster = None
    if scheduler == "local":
        import logging

        # silence_logs=ERROR: an interrupt cancels the runs in flight, which every worker would log as a warning
        # ("... ended with CancelledError") under the one paragraph that says what happened; errors still show
        cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.ERROR)
        client = Client(cluster)
    else:
        try:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT)
        except (OSError, ValueError) as exc:  # refused, unreachable (TimeoutError), or not an address
            from ..exceptions import ConfigError

            raise ConfigError(f"--scheduler {scheduler!r}: cannot connect to a Dask scheduler there within "
                              f"{CONNECT_TIMEOUT:g} s ({type(exc).__name__}: {str(exc)[:200]}); accepted: "
                              f"tcp://HOST:PORT of a running scheduler, or --dask local.") from None
    try:
        from ..numerics.threads import single_threaded_blas

        client.run(single_threaded_blas)
        queue = iter(cases)  # submitted lazily: a sweep of millions of runs is not a million futures at once
        running = dask_as_completed()

        def top_up() -> None:  # as many queued as the workers there are now (workers may join or leave)
            target = max(1, len(client.scheduler_info().get("workers", {})) or (workers or 1))
            while running.count() < target * (1 + DASK_QUEUED_PER_WORKER):
                case = next(queue, None)
                if case is None:
                    return
                running.add(client.submit(run_case_on_worker, case, pure=False))

        top_up()
        for fut in running:
            top_up()
            yield fut.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
