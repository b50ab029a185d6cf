"""Pseudo-passive reference step of section 4.1.1, registered as ``pseudo_passive``.

Design, with the symmetric posture of :func:`~walkctl.robots.postures.symmetric_posture`:

* xi1(0), xi3(0) from q(0) by (3.32); xi1(T), xi3(T) from q(T);
* w_ref = 0, so xi3 is linear in t and xi4 = (xi3(T) - xi3(0)) / T is constant:
  the centre of mass moves forward at constant speed, since xi3 = g M x_c
  (``docs/thesis-corrections.md`` item 3);
* xi2(0) is tuned by Brent's method so that the swing foot lands at t = T
  (:func:`~.tuning.tune_step`).

On a biped with more joints (the 4-link of section 4.1.2, a 5-link) the step
lives on its generalized Acrobot, with the constraints (4.3) of zero end slope
(:mod:`.gait`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

from .gait import StepDesignConfig
from .reference_step import ReferenceStep
from .tuning import Design, StepGeometry, tune_gait

if TYPE_CHECKING:
    from ..robots.base import Robot


class PseudoPassiveConfig(StepDesignConfig):
    """Pseudo-passive reference of section 4.1.1 (4.1.2 with constraints): w_ref = 0."""

    kind: Literal["pseudo_passive"] = "pseudo_passive"


def design(geometry: StepGeometry) -> Design:
    """xi2(0) -> (qd(0), (a, b) = (0, 0)) with xi4 = (xi3(T) - xi3(0))/T."""
    x3_0, x3_T = geometry.xi3()
    xi4 = (x3_T - x3_0) / geometry.step_time
    return lambda xi2_0: (geometry.velocities(xi2_0, xi4), (0.0, 0.0))


def tune(config: PseudoPassiveConfig, *, robot: Robot, xi2_0: float | None = None) -> ReferenceStep:
    """Tune xi2(0) (unless ``xi2_0`` is given, e.g. a reference reloaded from a result file) and build the step."""
    return tune_gait(config, robot, design, cyclic=False, xi2_0=xi2_0)
