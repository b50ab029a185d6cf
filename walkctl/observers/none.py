"""The trivial observer: full, exact state measurement."""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

import numpy as np

from ..fields import Strict
from ..numerics import (
    Description,
    jit_cache,  # noqa: F401  (numba's cache keyed by every kernel source)
)
from ..numerics.jit import entry_point
from ..numerics.kernel_data import documented
from ..numerics.kernel_types import (
    OBS_DERIVATIVE,
    OBS_DERIVATIVE_ARGUMENTS,
    OBS_ESTIMATE,
    OBS_ESTIMATE_ARGUMENTS,
    OBS_IMPACT,
    OBS_IMPACT_ARGUMENTS,
    OBS_LATCH,
    OBS_LATCH_ARGUMENTS,
)
from ..robots.base import Array
from .compiled import KernelObserver

if TYPE_CHECKING:
    from ..numerics.kernel_types import ObserverKernel
    from .sensors import Sensor


class NoObserverConfig(Strict):
    """The controller sees the true state."""

    kind: Literal["none"] = "none"


class NoObserver(KernelObserver):
    """Passes the true state through; the controller works on (q, qd).

    The engines do not call its kernels (a loop without observer state uses the true state); ``estimate`` and
    the rest run them all the same, as every observer's do.
    """

    n_states: int = 0
    sample_period: float | None = None

    @classmethod
    def from_config(cls, config: NoObserverConfig, **_: object) -> "NoObserver":
        return cls()

    def initial_state(self, t: float, q: Array, qd: Array) -> Array:
        return np.zeros(0)

    def exact_state(self, q: Array, qd: Array) -> Array:
        return np.zeros(0)

    @property
    def kernel_sensors(self) -> list[Sensor]:
        """No sensors (the order of the kernel's sensor rows and of S)."""
        return []

    # ------------------------------------------------ test oracles (the laws the kernels replaced)
    def oracle_derivative(self, t: float, q: Array, qd: Array, z: Array, tau: Array) -> Array:
        """No state: nothing (a test oracle of :func:`none_derivative`)."""
        return np.zeros(0)

    def oracle_estimate(self, t: float, q: Array, qd: Array, z: Array) -> tuple[Array, Array]:
        """The true state (a test oracle of :func:`none_estimate`)."""
        return q, qd

    def oracle_impact(self, q: Array, qd: Array, z: Array) -> Array:
        """No state: nothing (a test oracle of :func:`none_impact`)."""
        return np.zeros(0)

    def oracle_latch(self, t_global: float, q: Array, qd: Array) -> None:
        """No sensors (a test oracle of :func:`none_latch`)."""

    def estimation_error(self, q: Array, qd: Array, z: Array, q_hat: Array | None = None) -> Array:
        return np.zeros(0)

    def kernel(self, horizon: float = 0.0) -> ObserverKernel:
        from ..numerics.kernel_types import ObserverKernel

        return ObserverKernel(none_estimate, none_derivative, none_impact, none_latch, np.zeros(1), np.zeros(1), 0)

    def describe(self) -> Description:
        return {"kind": "none"}


# ------------------------------------------------------------------------------- kernels
@entry_point(OBS_ESTIMATE)
@documented(OBS_ESTIMATE_ARGUMENTS)
def none_estimate(ga, t, x, S, O, P, C, out, work):  # noqa: ANN001, ANN201 - numba types
    """The true state: out = x (2n entries; the engine's loop copies it itself and does not call this)."""
    for i in range(out.size):
        out[i] = x[i]


@entry_point(OBS_DERIVATIVE)
@documented(OBS_DERIVATIVE_ARGUMENTS)
def none_derivative(ga, accel, t, x, tau, S, O, P, C, out, work):  # noqa: ANN001, ANN201 - numba types
    """No state: nothing to write."""


@entry_point(OBS_IMPACT)
@documented(OBS_IMPACT_ARGUMENTS)
def none_impact(ga, imp, x, S, O, P, C, out, work):  # noqa: ANN001, ANN201 - numba types
    """No state: nothing to write."""


@entry_point(OBS_LATCH)
@documented(OBS_LATCH_ARGUMENTS)
def none_latch(t_global, x, S, O):  # noqa: ANN001, ANN201 - numba types
    """No sensors: nothing to sample."""
