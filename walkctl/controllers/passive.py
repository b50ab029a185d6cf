"""Zero torque: the passive walker (e.g. the compass gait on a slope)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..robots.base import Array, Robot


class PassiveController:
    """Requests zero torque at every actuator."""

    def __init__(self, robot: Robot, reference: Any = None):
        self._zero = np.zeros(robot.n_inputs)

    def torque(self, t: float, q: Array, qd: Array) -> Array:
        return self._zero.copy()

    def describe(self) -> dict[str, Any]:
        return {"kind": "passive"}
