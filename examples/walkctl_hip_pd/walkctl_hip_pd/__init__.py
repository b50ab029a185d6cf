"""An example walkctl plugin: a controller in one module (law, config, kernel data, registration).

The law is a PD on the hip angle of the reference step,

.. math:: \\tau = k_p (q_2^{ref}(t) - q_2) + k_d (\\dot q_2^{ref}(t) - \\dot q_2),

a deliberately simple law (it does not stabilize the walk the way the Chapter 5 designs do) that shows
every piece a plugin needs.  Use it in an experiment as ``controller: {kind: hip_pd, kp: 200, kd: 20}``
after ``pip install -e examples/walkctl_hip_pd``; check it with ``walkctl check-plugin hip_pd``.  See
``docs/plugins.md``.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np

import walkctl
from walkctl.controllers.law import KernelTorque
from walkctl.fields import Strict, quantity
from walkctl.numerics.jit import entry_point
from walkctl.numerics.kernel_data import Slot, documented
from walkctl.numerics.kernel_types import CTRL, CTRL_ARGUMENTS, ControllerKernel, controller_layout
from walkctl.numerics.kernels import spline_scalar
from walkctl.trajectories.kernels import AT as REF
from walkctl.trajectories.kernels import COLUMN


class HipPDConfig(Strict):
    """The config block: its fields, with units and bounds, are what the YAML may set."""

    kind: Literal["hip_pd"] = "hip_pd"
    kp: float = quantity(200.0, "N m/rad", "example choice", "stiffness", gt=0, le=1e5)
    kd: float = quantity(20.0, "N m s/rad", "example choice", "damping", gt=0, le=1e4)


#: the kernel's data K, declared once: the kernel reads K[AT.kp], the controller packs it by name
LAYOUT = controller_layout(Slot("kp", 1, "N m/rad", "stiffness"), Slot("kd", 1, "N m s/rad", "damping"))
AT = LAYOUT.at


@entry_point(CTRL)
@documented(CTRL_ARGUMENTS, K=LAYOUT)
def hip_pd_kernel(t, q, qd, g, C, R, K, out, work):  # noqa: ANN001, ANN201 - a numba signature (CTRL)
    """The law, which both engines run: the torque goes to out[0]."""
    q2_ref = spline_scalar(R, REF.table, t, COLUMN.q2)  # the reference's table, by name
    qd2_ref = spline_scalar(R, REF.table, t, COLUMN.qd2)
    out[0] = K[AT.kp] * (q2_ref - q[1]) + K[AT.kd] * (qd2_ref - qd[1])


class HipPDController(KernelTorque):
    """tau = kp (q2_ref - q2) + kd (qd2_ref - qd2), the reference indexed by the time since the last impact.

    ``torque`` (from :class:`~walkctl.controllers.law.KernelTorque`) runs :func:`hip_pd_kernel`;
    ``oracle_torque`` is the law in Python, which ``walkctl check-plugin`` compares with it.
    """

    def __init__(self, reference: Any, kp: float, kd: float):
        self.reference = reference
        self.kp, self.kd = kp, kd

    @classmethod
    def from_config(cls, config: HipPDConfig, *, reference: Any, **_: Any) -> "HipPDController":
        """The registry calls this with the config and the context (robot, reference, biped, ...)."""
        return cls(reference, config.kp, config.kd)

    def kernel(self) -> ControllerKernel:
        """The compiled law, its data K packed by name, and the reference whose table it reads."""
        return ControllerKernel(hip_pd_kernel, LAYOUT.pack(kp=self.kp, kd=self.kd), reference=self.reference,
                                layout=LAYOUT)

    def oracle_torque(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """The same law in Python: the test oracle of the kernel (no engine calls it)."""
        q2_ref, qd2_ref = float(self.reference.q(t)[1]), float(self.reference.qd(t)[1])
        return np.array([self.kp * (q2_ref - q[1]) + self.kd * (qd2_ref - qd[1])])

    def describe(self) -> dict[str, Any]:
        return {"kind": "hip_pd", "kp": self.kp, "kd": self.kd}


def register_plugins() -> None:
    """The entry point: register the controller (lazily importable as "module:attr" too)."""
    walkctl.register("controller", "hip_pd", HipPDController.from_config, config=HipPDConfig,
                     requires=("two_joints",))
