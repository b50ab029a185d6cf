"""Event functions of the hybrid simulation, as small frozen dataclasses.

Each guard is a callable ``g(t, x)`` with the ``terminal`` and ``direction``
fields that :func:`scipy.integrate.solve_ivp` reads, and a ``status`` naming
what its firing means.  ``x`` is the plant state ``(q, qd)``.

A fall ends at the root of its guard, so the last sample and ``x_final`` of a
fallen walk are the state at the fall event.  :class:`RateBound` makes that
true of a closed loop that diverges as well: without it such a walk runs on
to the next root (the singular set, say) or to the integrator's failure, and
its last samples hold rates of 2.5e5-2.9e8 rad/s (measured: docs/result-format.md).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from ..robots.base import Array, Robot

#: swing-foot heights below this [m] count as zero: just after an impact the new swing foot is on the ground, and
#: the sign of its rounding noise (1e-17 m) must not decide whether a crossing at the step's start is seen
CONTACT_RESOLUTION = 1e-12


class SingularityMeasure(Protocol):
    """Anything with the relative det(Phi_2) of the linearization (zero on its singular set)."""

    def singularity_measure(self, q: Array) -> float: ...


class Guard(Protocol):
    """An event of the walk: ``guard(t, x)`` crosses zero (in ``direction``) at the event; a ``terminal``
    one ends the integration piece, with ``status``."""

    @property
    def terminal(self) -> bool: ...
    @property
    def direction(self) -> float: ...
    @property
    def status(self) -> str: ...
    def __call__(self, t: float, x: Array) -> float: ...


@dataclass(frozen=True)
class SwingFootImpact:
    """Swing-foot height reaching zero from above (2.2), guard of the impact.

    A crossing counts only with the foot at least ``min_forward`` [m] ahead of
    the stance foot: a straight-legged Acrobot passes its foot through the
    ground at mid-step (its legs cannot shorten), which is not an impact.
    """

    robot: Robot
    min_forward: float
    terminal: bool = True
    direction: float = -1.0
    status: str = "impact"

    def __call__(self, t: float, x: Array) -> float:
        height = self.robot.swing_foot_height(x[: self.robot.n_dof])
        return 0.0 if abs(height) < CONTACT_RESOLUTION else height

    def accepts(self, x: Array) -> bool:
        return self.robot.swing_foot_forward(x[: self.robot.n_dof]) > self.min_forward


@dataclass(frozen=True)
class HipTooLow:
    """The hip dropping below ``min_height`` [m]: the robot has fallen."""

    robot: Robot
    min_height: float
    terminal: bool = True
    direction: float = -1.0
    status: str = "fell"

    def __call__(self, t: float, x: Array) -> float:
        return self.robot.hip_height(x[: self.robot.n_dof]) - self.min_height


@dataclass(frozen=True)
class NearSingular:
    """The state approaching the singular set det(Phi_2) = 0 of the linearization, within ``margin``."""

    linearization: SingularityMeasure
    margin: float
    terminal: bool = True
    direction: float = 0.0
    status: str = "singular"

    def __call__(self, t: float, x: Array) -> float:
        return abs(self.linearization.singularity_measure(x[:2])) - self.margin


@dataclass(frozen=True)
class RateBound:
    """A joint rate reaching ``max_rate`` [rad/s]: the closed loop diverges, and the walk ends there.

    A walking robot's joints turn at a few rad/s (under 40 rad/s in every shipped walk, 140 rad/s in the
    wildest fall); a law whose torque grows without bound, an unsaturated linearizing feedback near its
    singular set or a diverging observer, drives the rates to 2.5e5-2.9e8 rad/s within milliseconds.  Ending
    at the bound (``simulation.max_joint_rate``) stores the state where the robot left the physical range,
    with rates of that size, instead of the samples of the blow-up.  ``n`` is the number of joints.
    """

    n: int
    max_rate: float
    terminal: bool = True
    direction: float = -1.0
    status: str = "diverged"

    def __call__(self, t: float, x: Array) -> float:
        rate = 0.0
        for v in x[self.n:2 * self.n]:  # max |qd_j| as the compiled guard computes it
            rate = max(rate, abs(float(v)))
        return self.max_rate - rate
