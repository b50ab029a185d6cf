"""Interfaces of controllers and torque saturations."""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol, runtime_checkable

from ..numerics import Description
from ..robots.base import Array

if TYPE_CHECKING:
    from ..numerics.kernel_types import ControllerKernel


@runtime_checkable
class Controller(Protocol):
    """A tracking law indexed by the time since the last impact.

    ``torque(t, q, qd)`` returns the requested actuator torques, shape
    (n_inputs,).  It must be a pure function of its arguments, so that the
    simulation can recompute the torque at the recorded samples.
    """

    def torque(self, t: float, q: Array, qd: Array) -> Array: ...
    def describe(self) -> Description: ...


class KernelController(Controller, Protocol):
    """A :class:`Controller` with the compiled engine's kernel (None: this one has none, it runs on the scipy
    engine)."""

    def kernel(self) -> ControllerKernel | None: ...


@runtime_checkable
class Saturation(Protocol):
    """Maps requested torques to applied torques, shape (n_inputs,)."""

    def apply(self, tau: Array) -> Array: ...
    def describe(self) -> Description: ...


class KernelSaturation(Saturation, Protocol):
    """A :class:`Saturation` with the compiled engine's data: its limits for ``m`` inputs."""

    def kernel(self, m: int) -> Array: ...


class DesignConditions(Protocol):
    """The design conditions of a controller (Theorem 5.3.1 and its kin) over the controller times a walk uses:
    whether they hold, a one-line summary, and their values for the result file."""

    @property
    def holds(self) -> bool: ...
    def summary(self) -> str: ...
    def as_dict(self) -> Description: ...
