"""The numba decorators of walkctl's kernels, typed: every kernel is compiled with the same options.

``cache=True`` (numba's disk cache, located and stamped by :mod:`.jit_cache`) and ``_nrt=False`` (no numba
runtime: a kernel allocates nothing, so it runs without the GIL's bookkeeping and is callable by address).
numba's own stubs do not know ``_nrt``; these wrappers keep its ``type: ignore`` (one per decorator) here, so that
the kernel modules need none.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TypeVar

from numba import cfunc, njit

from . import jit_cache  # noqa: F401  (numba's cache keyed by every kernel source: before any cache=True)

if TYPE_CHECKING:
    from numba.core.ccallback import CFunc
    from numba.core.dispatcher import Dispatcher
    from numba.core.typing import Signature

F = TypeVar("F", bound=Callable[..., Any])


def compiled(function: F) -> F:
    """``numba.njit(cache=True, _nrt=False)``: a helper the kernels call (also callable from Python)."""
    return njit(cache=True, _nrt=False)(function)  # type: ignore[call-overload]  # stubs: no _nrt


def inlined(function: F) -> F:
    """As :func:`compiled`, inlined into its callers by numba (the engine's hot path)."""
    return njit(cache=True, _nrt=False, inline="always")(function)  # type: ignore[call-overload]  # stubs: no _nrt


def released(function: F) -> Dispatcher[F]:
    """As :func:`compiled`, releasing the GIL while it runs (``nogil=True``: the walk, run in parallel threads)."""
    return njit(cache=True, _nrt=False, nogil=True)(function)  # type: ignore[call-overload]  # stubs: no _nrt


def entry_point(signature: Signature) -> Callable[[Callable[..., object]], CFunc]:
    """``numba.cfunc(signature, cache=True, _nrt=False)``: a kernel the engine calls by address."""
    return cfunc(signature, cache=True, _nrt=False)  # type: ignore[call-arg]  # stubs: no _nrt
