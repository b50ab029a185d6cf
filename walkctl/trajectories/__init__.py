"""Reference gaits: the pseudo-passive step of section 4.1.1."""

from .base import Trajectory

__all__ = ["Trajectory"]
