"""Tracking controllers of Chapter 5 and torque saturation."""

from .base import Controller, Saturation

__all__ = ["Controller", "Saturation"]
