"""The robot kinds of walkctl 0.1.0, ``acrobot`` and ``four_link``: deprecated aliases of biped tables.

``robot: {kind: acrobot, leg_mass: 6}`` and ``robot: {kind: four_link, ...}``
still load, for one release, and build the same :class:`~.planar_biped.PlanarBiped`
as the equivalent table (``configs/robots/acrobot.yaml``, ``four_link.yaml``),
with a :class:`DeprecationWarning` from the registry (the specs are marked deprecated).  Their fields keep working in ``plant:``.
"""

from __future__ import annotations

from typing import Literal

from pydantic import model_validator

from ..fields import ASSUMED, Strict, quantity
from .biped_table import PlanarBipedConfig
from .planar_biped import PlanarBiped


class AcrobotConfig(Strict):
    """Deprecated: two identical legs with a point mass at the hip; use ``kind: planar_biped``."""

    kind: Literal["acrobot"] = "acrobot"
    leg_mass: float = quantity(5.0, "kg", ASSUMED, "mass m of one leg", gt=0, le=1e3)
    leg_length: float = quantity(1.0, "m", ASSUMED, "length l of one leg", gt=0, le=10)
    leg_com: float = quantity(0.5, "m", ASSUMED + "; uniform leg", "distance a from the foot to the leg's centre of "
                              "mass (lc1 of (2.19); lc2 = l - a)", ge=0, le=10)
    leg_inertia: float | None = quantity(None, "kg m^2", ASSUMED + "; null means a uniform rod m l^2/12",
                                         "moment of inertia of one leg about its centre of mass", ge=0, le=1e3)
    hip_mass: float = quantity(0.0, "kg", ASSUMED, "point mass at the hip", ge=0, le=1e3)
    gravity: float = quantity(9.81, "m/s^2", "standard gravity, rounded", "gravitational acceleration g", gt=0, le=100)
    slope: float = quantity(0.0, "rad", ASSUMED, "ground slope, positive downhill", ge=-0.5, le=0.5)

    @model_validator(mode="after")
    def _com_on_leg(self) -> "AcrobotConfig":
        if self.leg_com > self.leg_length:
            raise ValueError(f"leg_com ({self.leg_com}) must not exceed leg_length ({self.leg_length})")
        return self

    def to_table(self) -> PlanarBipedConfig:
        return PlanarBipedConfig(
            description="Acrobot (from the deprecated kind 'acrobot')",
            segments=({"name": "stance_leg", "parent": None, "joint": "pivot", "length": self.leg_length,
                       "mass": self.leg_mass, "com": self.leg_com, "inertia": self.leg_inertia},
                      {"name": "swing_leg", "parent": "stance_leg", "joint": "hip", "mirror": "stance_leg"}),
            point_masses=({"at": "hip", "mass": self.hip_mass},), hip="hip", swing_foot="swing_leg",
            gravity=self.gravity, slope=self.slope)


class FourLinkConfig(Strict):
    """Deprecated: the 4-link of section 2.1.2 by segment fields; use ``kind: planar_biped``."""

    kind: Literal["four_link"] = "four_link"
    shank_mass: float = quantity(2.5, "kg", ASSUMED, "mass of one shank", gt=0, le=1e3)
    shank_length: float = quantity(0.5, "m", ASSUMED, "length of one shank", gt=0, le=10)
    shank_com: float = quantity(0.25, "m", ASSUMED, "distance from the foot to the shank's centre of mass",
                                ge=0, le=10)
    shank_inertia: float | None = quantity(None, "kg m^2", ASSUMED + "; null means a uniform rod",
                                           "moment of inertia of one shank about its centre of mass", ge=0, le=1e3)
    thigh_mass: float = quantity(2.5, "kg", ASSUMED, "mass of one thigh", gt=0, le=1e3)
    thigh_length: float = quantity(0.5, "m", ASSUMED, "length of one thigh", gt=0, le=10)
    thigh_com: float = quantity(0.25, "m", ASSUMED, "distance from the knee to the thigh's centre of mass",
                                ge=0, le=10)
    thigh_inertia: float | None = quantity(None, "kg m^2", ASSUMED + "; null means a uniform rod",
                                           "moment of inertia of one thigh about its centre of mass", ge=0, le=1e3)
    hip_mass: float = quantity(0.0, "kg", ASSUMED, "point mass at the hip", ge=0, le=1e3)
    gravity: float = quantity(9.81, "m/s^2", "standard gravity, rounded", "gravitational acceleration g", gt=0, le=100)
    slope: float = quantity(0.0, "rad", ASSUMED, "ground slope, positive downhill", ge=-0.5, le=0.5)

    def to_table(self) -> PlanarBipedConfig:
        return PlanarBipedConfig(
            description="4-link (from the deprecated kind 'four_link')",
            segments=({"name": "stance_shank", "parent": None, "joint": "pivot", "length": self.shank_length,
                       "mass": self.shank_mass, "com": self.shank_com, "inertia": self.shank_inertia},
                      {"name": "stance_thigh", "parent": "stance_shank", "joint": "stance_knee",
                       "length": self.thigh_length, "mass": self.thigh_mass, "com": self.thigh_com,
                       "inertia": self.thigh_inertia},
                      {"name": "swing_thigh", "parent": "stance_thigh", "joint": "hip", "mirror": "stance_thigh"},
                      {"name": "swing_shank", "parent": "swing_thigh", "joint": "swing_knee",
                       "mirror": "stance_shank"}),
            point_masses=({"at": "hip", "mass": self.hip_mass},), hip="hip", swing_foot="swing_shank",
            gravity=self.gravity, slope=self.slope)


def acrobot(config: AcrobotConfig, **_: object) -> PlanarBiped:
    """Registry entry point of the deprecated kind ``acrobot``."""
    return PlanarBiped(config.to_table())


def four_link(config: FourLinkConfig, **_: object) -> PlanarBiped:
    """Registry entry point of the deprecated kind ``four_link``."""
    return PlanarBiped(config.to_table())
