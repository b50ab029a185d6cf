"""The interface of a state observer in the hybrid loop (Chapter 6)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol, runtime_checkable

from ..numerics import Description
from ..robots.base import Array

if TYPE_CHECKING:
    from ..numerics.kernel_types import ObserverKernel


@runtime_checkable
class Observer(Protocol):
    """Estimates the plant state ``(q, qd)`` for the controller from sensor outputs.

    The observer's own state ``z`` (``n_states`` entries) is integrated with the
    plant: ``derivative`` gives z' from the measurements and the applied torque,
    ``exact_state`` is the z whose estimate is exactly (q, qd), ``estimate`` turns z and the measurements into ``(q_hat, qd_hat)``, and
    ``impact`` maps z through the impact by applying the impact map to the
    estimated state (never to the true one).  ``latch`` samples the sensors;
    the simulation calls it at every sample instant (``sample_period``, None
    for continuous sensors) and at the start of every integration.

    An observer may name the units of z (and of its estimation error) in a
    class attribute ``state_units``, per column as in ``"rad (eta1), N m (eta3)"``;
    result files write it as the ``units`` of ``observer_state`` and
    ``estimation_error`` (optional, so that it is not part of the protocol).
    """

    n_states: int
    sample_period: float | None

    def initial_state(self, t: float, q: Array, qd: Array) -> Array: ...
    def exact_state(self, q: Array, qd: Array) -> Array: ...
    def derivative(self, t: float, q: Array, qd: Array, z: Array, tau: Array) -> Array: ...
    def estimate(self, t: float, q: Array, qd: Array, z: Array) -> tuple[Array, Array]: ...
    def impact(self, q: Array, qd: Array, z: Array) -> Array: ...
    def latch(self, t_global: float, q: Array, qd: Array) -> None: ...
    def describe(self) -> Description: ...
    def estimation_error(self, q: Array, qd: Array, z: Array, q_hat: Array | None = None) -> Array:
        """Estimated minus true, in the observer's own coordinates, at a recorded sample: ``q_hat`` is the
        estimate of q recorded with it (the measurement the observer used then)."""
        ...


class KernelObserverProtocol(Observer, Protocol):
    """An :class:`Observer` with the compiled engine's kernels (None: this one has none); ``horizon`` [s]
    bounds the global time, for the sensors' noise tables."""

    def kernel(self, horizon: float) -> ObserverKernel | None: ...


class OracleObserver(KernelObserverProtocol, Protocol):
    """A :class:`KernelObserverProtocol` with its laws in Python beside the kernels (the test oracles that
    ``walkctl check-plugin`` compares the kernels with)."""

    def oracle_latch(self, t_global: float, q: Array, qd: Array) -> None: ...
    def oracle_estimate(self, t: float, q: Array, qd: Array, z: Array) -> tuple[Array, Array]: ...
    def oracle_derivative(self, t: float, q: Array, qd: Array, z: Array, tau: Array) -> Array: ...
    def oracle_impact(self, q: Array, qd: Array, z: Array) -> Array: ...
