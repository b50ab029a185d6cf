"""Worker processes that never outlive their command.

A pool's workers are children of the command's process. If that process is killed (``kill -9``, an OOM kill)
it cannot stop them, and the workers of ``concurrent.futures`` then wait for work forever. Each worker asks
the kernel for SIGTERM when its parent dies (Linux's ``PR_SET_PDEATHSIG``) and leaves Ctrl-C to its parent,
which stops the pool (:func:`stop_pool`); on other systems the parent's own cleanup is all there is.
"""

from __future__ import annotations

import os
import signal
import sys
from concurrent.futures import ProcessPoolExecutor

_PR_SET_PDEATHSIG = 1


def die_with_parent() -> None:
    """In a worker process: exit with the parent (SIGTERM on its death), and ignore Ctrl-C (the parent's).

    A forked worker inherits its parent's handlers: the sweep's SIGTERM handler would turn the parent-death
    signal into a KeyboardInterrupt that the pool's worker loop catches and survives, so SIGTERM is reset.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    parent = os.getppid()
    if sys.platform.startswith("linux"):
        import ctypes

        try:
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
        except (OSError, AttributeError):  # no prctl: rely on the parent's cleanup
            pass
    if os.getppid() != parent:  # the parent died before the request took effect
        os._exit(1)


def stop_pool(pool: ProcessPoolExecutor) -> None:
    """Stop a pool now: cancel the queued work and terminate the workers, whose runs in flight are lost.

    ``shutdown(cancel_futures=True)`` alone waits for the runs in flight (6-10 s per sweep run), and the
    interpreter joins the workers at exit; the executor keeps its processes in ``_processes``.
    """
    pool.shutdown(wait=False, cancel_futures=True)
    processes = list((getattr(pool, "_processes", None) or {}).values())
    for p in processes:
        if p.is_alive():
            p.terminate()
    for p in processes:
        p.join(timeout=5)
