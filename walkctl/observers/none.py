"""The trivial observer: full, exact state measurement."""

from __future__ import annotations

from typing import Any

from ..robots.base import Array


class NoObserver:
    """Passes the true state through; the controller works on (q, qd)."""

    n_states = 0

    def __init__(self, robot: Any = None):
        pass

    def estimate(self, t: float, q: Array, qd: Array, z: Array) -> tuple[Array, Array]:
        return q, qd

    def describe(self) -> dict[str, Any]:
        return {"kind": "none"}
