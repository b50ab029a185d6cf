"""The interface of a state observer in the hybrid loop."""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

from ..robots.base import Array


@runtime_checkable
class Observer(Protocol):
    """Estimates the plant state ``(q, qd)`` for the controller.

    ``n_states`` is the size of the observer's own state ``z``, integrated
    with the plant; ``estimate`` returns ``(q_hat, qd_hat)``.
    """

    n_states: int

    def estimate(self, t: float, q: Array, qd: Array, z: Array) -> tuple[Array, Array]: ...
    def describe(self) -> dict[str, Any]: ...
