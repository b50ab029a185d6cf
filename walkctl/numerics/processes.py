"""Worker processes that never outlive their command.

A pool's workers are children of the command's process. If that process is killed (``kill -9``, an OOM kill)
it cannot stop them, and the workers of ``concurrent.futures`` then wait for work (or compile) for ever.
Every process pool of walkctl is made by :func:`process_pool`, whose workers start with
:func:`die_with_parent`: each asks the kernel for SIGTERM when its parent dies (Linux's ``PR_SET_PDEATHSIG``);
elsewhere, or where ``prctl`` is missing, a daemon thread in the worker polls the parent's pid every
:data:`POLL_SECONDS` and exits when it changes. Ctrl-C is left to the parent, which stops the pool
(:func:`stop_pool`).
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from multiprocessing.context import BaseContext
from typing import Any

_PR_SET_PDEATHSIG = 1
#: how often a worker without ``PR_SET_PDEATHSIG`` looks whether its parent still runs
POLL_SECONDS = 1.0


def _watch_parent(parent: int) -> None:
    """Exit this process as soon as ``parent`` is no longer its parent (it died: the worker was re-parented)."""
    while True:
        time.sleep(POLL_SECONDS)
        if os.getppid() != parent:
            os._exit(1)


def _parent_death_signal() -> bool:
    """Ask Linux for SIGTERM at the parent's death; False where that cannot be asked."""
    if not sys.platform.startswith("linux"):
        return False
    import ctypes

    try:
        return ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM) == 0
    except (OSError, AttributeError):
        return False


def die_with_parent() -> None:
    """In a worker process: exit with the parent (SIGTERM on its death), and ignore Ctrl-C (the parent's).

    A forked worker inherits its parent's handlers: the sweep's SIGTERM handler would turn the parent-death
    signal into a KeyboardInterrupt that the pool's worker loop catches and survives, so SIGTERM is reset.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    parent = os.getppid()
    if not _parent_death_signal():  # not Linux, or no prctl: poll
        threading.Thread(target=_watch_parent, args=(parent,), name="walkctl-parent-watch", daemon=True).start()
    if os.getppid() != parent:  # the parent died before the request took effect
        os._exit(1)


def _start_worker(initializer: Callable[..., Any] | None, initargs: tuple[Any, ...]) -> None:
    die_with_parent()
    if initializer is not None:
        initializer(*initargs)


def process_pool(workers: int, *, initializer: Callable[..., Any] | None = None, initargs: tuple[Any, ...] = (),
                 mp_context: BaseContext | None = None) -> ProcessPoolExecutor:
    """The process pool of every walkctl command: ``workers`` processes that die with the command.

    Parameters
    ----------
    workers
        The number of processes.
    initializer, initargs
        Run in each worker after :func:`die_with_parent` (e.g. single-threaded BLAS, a build cache).
    mp_context
        The multiprocessing context (default: the platform's).

    Returns
    -------
    ProcessPoolExecutor
        Stop it with :func:`stop_pool` on an interrupt or an error, ``shutdown`` otherwise.
    """
    return ProcessPoolExecutor(max_workers=workers, mp_context=mp_context, initializer=_start_worker,
                               initargs=(initializer, tuple(initargs)))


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


@contextmanager
def running_pool(workers: int) -> Iterator[ProcessPoolExecutor]:
    """A :func:`process_pool` for a ``with`` block: shut down when the block ends, and stopped at once
    (:func:`stop_pool`) when it raises, Ctrl-C included, since the remaining work is then not wanted."""
    pool = process_pool(workers)
    try:
        yield pool
    except BaseException:
        stop_pool(pool)
        raise
    pool.shutdown()
