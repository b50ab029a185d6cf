"""Interfaces of controllers and torque saturations."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal, Protocol, runtime_checkable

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


@dataclass(frozen=True)
class TimeScale:
    """The one gain of a law that trades convergence within a step against torque at every step start
    (``walkctl tune-gains``): a config model declares it as the class attribute ``time_scale``.

    Attributes
    ----------
    field : str
        The config field (``theta``, ``epsilon``, ``decay_rate``).
    faster : {"larger", "smaller"}
        Which way the law converges faster (and asks for more torque after an impact).
    grid : tuple of float
        The values ``walkctl tune-gains`` tries by default, from the gentlest to the most aggressive.
    units : str
        The field's units.
    """

    field: str
    faster: Literal["larger", "smaller"]
    grid: tuple[float, ...]
    units: str

    def __post_init__(self) -> None:
        ordered = sorted(self.grid, reverse=self.faster == "smaller")
        if list(self.grid) != ordered or len(set(self.grid)) != len(self.grid):
            raise ValueError(f"the grid of {self.field} must run from the gentlest to the most aggressive value "
                             f"({self.faster} is faster), without repeats: {self.grid}")
