"""The 0.1.0 trajectory kind ``four_link_pseudo_passive``: a deprecated alias of ``pseudo_passive``.

Its knee fields map onto joint constraints: ``knee_bend`` c bends the stance
knee to -c at the start (``end_knee_bend`` the swing knee to its value, c by
default), ``stance_bend`` and ``swing_bend`` are the mid-step bends b of (4.3).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

from ..fields import ASSUMED, quantity
from .gait import StepDesignConfig
from .pseudo_passive import PseudoPassiveConfig, tune
from .reference_step import ReferenceStep

if TYPE_CHECKING:
    from ..robots.base import Robot


class FourLinkPseudoPassiveConfig(StepDesignConfig):
    """Deprecated: the pseudo-passive 4-link step of section 4.1.2 by knee fields; use pseudo_passive."""

    kind: Literal["four_link_pseudo_passive"] = "four_link_pseudo_passive"
    step_length: float = quantity(0.2, "m", ASSUMED + "; picked by a scan", "step length D", gt=0, le=5)
    step_time: float = quantity(0.5, "s", ASSUMED + "; picked by a scan", "step time T", gt=0, le=10)
    knee_bend: float = quantity(0.2, "rad", ASSUMED, "knee bend c at both ends of the step", ge=0, le=1.0)
    end_knee_bend: float | None = quantity(None, "rad", ASSUMED, "the swing knee's bend at the start (null: "
                                           "knee_bend)", ge=0, le=1.0)
    stance_bend: float = quantity(-0.1, "rad", "b_stance of (4.3)", "mid-step change of the stance knee",
                                  ge=-1.0, le=1.0)
    swing_bend: float = quantity(0.3, "rad", "b_swing of (4.3)", "mid-step bend of the swing knee", ge=-1.5, le=1.5)
    require_clearance: bool = True

    def to_generic(self) -> PseudoPassiveConfig:
        fields = self.model_dump(exclude={"kind", "knee_bend", "end_knee_bend", "stance_bend", "swing_bend",
                                          "constraints"})
        swing = self.knee_bend if self.end_knee_bend is None else self.end_knee_bend
        return PseudoPassiveConfig(**fields, constraints={
            "stance_knee": {"start": -self.knee_bend, "bend": self.stance_bend},
            "swing_knee": {"start": swing, "bend": self.swing_bend}})


def four_link_pseudo_passive(config: FourLinkPseudoPassiveConfig, *, robot: Robot,
                             xi2_0: float | None = None) -> ReferenceStep:
    """Registry entry point of the deprecated kind."""
    return tune(config.to_generic(), robot=robot, xi2_0=xi2_0)
