"""Event functions of the hybrid simulation, as small frozen dataclasses.

Each guard is a callable ``g(t, x)`` with the ``terminal`` and ``direction``
fields that :func:`scipy.integrate.solve_ivp` reads, and a ``status`` naming
what its firing means.  ``x`` is the plant state ``(q, qd)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..linearization.acrobot_xi import SINGULAR_TOLERANCE
from ..robots.base import Array


@dataclass(frozen=True)
class SwingFootImpact:
    """Swing-foot height reaching zero from above (2.2), guard of the impact.

    A crossing counts only with the foot at least ``min_forward`` [m] ahead of
    the stance foot: a straight-legged Acrobot passes its foot through the
    ground at mid-step (`NOTES.md` item 12), which is not an impact.
    """

    robot: Any
    min_forward: float
    terminal: bool = True
    direction: float = -1.0
    status: str = "impact"

    def __call__(self, t: float, x: Array) -> float:
        return self.robot.swing_foot_height(x[: self.robot.n_dof])

    def accepts(self, x: Array) -> bool:
        return self.robot.swing_foot_forward(x[: self.robot.n_dof]) > self.min_forward


@dataclass(frozen=True)
class HipTooLow:
    """The hip dropping below ``min_height`` [m]: the robot has fallen."""

    robot: Any
    min_height: float
    terminal: bool = True
    direction: float = -1.0
    status: str = "fell"

    def __call__(self, t: float, x: Array) -> float:
        return self.robot.hip_height(x[: self.robot.n_dof]) - self.min_height


@dataclass(frozen=True)
class NearSingular:
    """The state approaching the singular set det(Phi_2) = 0 of the linearization."""

    linearization: Any
    margin: float = 10 * SINGULAR_TOLERANCE
    terminal: bool = True
    direction: float = 0.0
    status: str = "singular"

    def __call__(self, t: float, x: Array) -> float:
        return abs(self.linearization.singularity_measure(x[:2])) - self.margin
