"""The trivial observer: full, exact state measurement."""

from __future__ import annotations

from typing import Any, Literal

import numpy as np

from ..fields import Strict
from ..robots.base import Array


class NoObserverConfig(Strict):
    """The controller sees the true state."""

    kind: Literal["none"] = "none"


class NoObserver:
    """Passes the true state through; the controller works on (q, qd)."""

    n_states = 0
    sample_period = None

    @classmethod
    def from_config(cls, config: NoObserverConfig, **_: Any) -> "NoObserver":
        return cls()

    def initial_state(self, t: float, q: Array, qd: Array) -> Array:
        return np.zeros(0)

    def exact_state(self, q: Array, qd: Array) -> Array:
        return np.zeros(0)

    def derivative(self, t: float, q: Array, qd: Array, z: Array, tau: Array) -> Array:
        return np.zeros(0)

    def estimate(self, t: float, q: Array, qd: Array, z: Array) -> tuple[Array, Array]:
        return q, qd

    def impact(self, q: Array, qd: Array, z: Array) -> Array:
        return np.zeros(0)

    def latch(self, t_global: float, q: Array, qd: Array) -> None:
        pass

    def estimation_error(self, q: Array, qd: Array, z: Array, q_hat: Array | None = None) -> Array:
        return np.zeros(0)

    def kernel(self, horizon: float = 0.0) -> Any:
        from ..numerics.kernel_types import ObserverKernel
        from . import kernels as k

        return ObserverKernel(k.none_estimate, k.none_derivative, k.none_impact, k.none_latch, np.zeros(1),
                              np.zeros(1), 0)

    def describe(self) -> dict[str, Any]:
        return {"kind": "none"}
