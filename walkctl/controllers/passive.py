"""Zero torque: the passive walker (e.g. the compass gait on a slope)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

import numpy as np

from ..fields import Strict
from ..numerics import Description
from ..numerics.jit import entry_point
from ..numerics.kernel_data import Slot, documented
from ..numerics.kernel_types import CTRL, CTRL_ARGUMENTS, ControllerKernel, controller_layout
from ..robots.base import Array
from .law import KernelTorque

if TYPE_CHECKING:
    from ..robots.base import Robot


class PassiveConfig(Strict):
    """Zero hip torque: a passive walker."""

    kind: Literal["passive"] = "passive"


#: K of :func:`passive_kernel`
LAYOUT = controller_layout(Slot("actuators", 1, "-", "the number m of actuators (each gets zero torque)"))
AT = LAYOUT.at


@entry_point(CTRL)
@documented(CTRL_ARGUMENTS, K=LAYOUT)
def passive_kernel(t, q, qd, g, C, R, K, out, work):  # noqa: ANN001, ANN201 - numba types (CTRL)
    """Zero torque at every actuator: out[:m] = 0."""
    for j in range(int(K[AT.actuators])):
        out[j] = 0.0


class PassiveController(KernelTorque):
    """Requests zero torque at every actuator."""

    def __init__(self, n_inputs: int):
        self._zero = np.zeros(n_inputs)
        self.kernel_outputs = n_inputs

    @classmethod
    def from_config(cls, config: PassiveConfig, *, biped: Robot, **_: object) -> "PassiveController":
        """The registry's entry point: zero torque at every actuator of the full ``biped``."""
        return cls(biped.n_inputs)

    def oracle_torque(self, t: float, q: Array, qd: Array) -> Array:
        """The law in Python (the test oracle of :func:`passive_kernel`)."""
        return self._zero.copy()

    def kernel(self) -> ControllerKernel:
        """The law both engines run: :func:`passive_kernel`."""
        return ControllerKernel(passive_kernel, LAYOUT.pack(actuators=float(self._zero.size)), layout=LAYOUT)

    def describe(self) -> Description:
        return {"kind": "passive"}
