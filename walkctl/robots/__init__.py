"""Robot models: any planar biped from its segment table (section 2), and the contracts of a robot."""

from .base import GeneralizedAcrobot, Robot, capabilities

__all__ = ["GeneralizedAcrobot", "Robot", "capabilities"]
