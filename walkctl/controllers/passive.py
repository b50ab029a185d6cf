"""Zero torque: the passive walker (e.g. the compass gait on a slope)."""

from __future__ import annotations

from typing import Any, Literal

import numpy as np

from ..fields import Strict
from ..robots.base import Array


class PassiveConfig(Strict):
    """Zero hip torque: a passive walker."""

    kind: Literal["passive"] = "passive"


class PassiveController:
    """Requests zero torque at every actuator."""

    def __init__(self, n_inputs: int):
        self._zero = np.zeros(n_inputs)

    @classmethod
    def from_config(cls, config: PassiveConfig, *, biped: Any, **_: Any) -> "PassiveController":
        """The registry's entry point: zero torque at every actuator of the full ``biped``."""
        return cls(biped.n_inputs)

    def torque(self, t: float, q: Array, qd: Array) -> Array:
        return self._zero.copy()

    def kernel(self) -> Any:
        from ..numerics.kernel_types import ControllerKernel
        from . import kernels

        return ControllerKernel(kernels.passive, np.array([float(self._zero.size)]))

    def describe(self) -> dict[str, Any]:
        return {"kind": "passive"}
