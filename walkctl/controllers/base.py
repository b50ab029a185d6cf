"""Interfaces of controllers and torque saturations."""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

from ..robots.base import Array


@runtime_checkable
class Controller(Protocol):
    """A tracking law indexed by the time since the last impact.

    ``torque(t, q, qd)`` returns the requested actuator torques, shape
    (n_inputs,).  It must be a pure function of its arguments, so that the
    simulation can recompute the torque at the recorded samples.
    """

    def torque(self, t: float, q: Array, qd: Array) -> Array: ...
    def describe(self) -> dict[str, Any]: ...


@runtime_checkable
class Saturation(Protocol):
    """Maps requested torques to applied torques, shape (n_inputs,)."""

    def apply(self, tau: Array) -> Array: ...
    def describe(self) -> dict[str, Any]: ...
