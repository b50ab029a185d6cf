"""Robot models: the Acrobot (section 2.1.1) and its planar-chain machinery."""

from .base import Robot

__all__ = ["Robot"]
