"""State observers; ``none`` hands the true state to the controller."""

from .base import Observer

__all__ = ["Observer"]
