"""Thread limits for worker processes."""

from __future__ import annotations


def single_threaded_blas() -> None:
    """Limit BLAS to one thread in a worker process: the matrices here are tiny, and idle BLAS
    threads of two processes compete for the same two cores."""
    from threadpoolctl import threadpool_limits

    threadpool_limits(1)
