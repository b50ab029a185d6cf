"""Torque saturation plugins: ``none`` and ``clip`` (+/- tau_max)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..robots.base import Array


class NoSaturation:
    """Applied torque = requested torque."""

    def apply(self, tau: Array) -> Array:
        return tau

    def describe(self) -> dict[str, Any]:
        return {"kind": "none"}


class ClipSaturation:
    """Symmetric clipping of every actuator to [-tau_max, tau_max] [N m]."""

    def __init__(self, tau_max: float):
        if not tau_max > 0:
            raise ValueError(f"tau_max must be positive, got {tau_max}")
        self.tau_max = float(tau_max)

    def apply(self, tau: Array) -> Array:
        return np.clip(tau, -self.tau_max, self.tau_max)

    def describe(self) -> dict[str, Any]:
        return {"kind": "clip", "tau_max": self.tau_max}
