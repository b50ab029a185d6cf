"""An example walkctl plugin: a controller, its config model, and its kernel for the compiled engine.

The law is a PD on the hip angle of the reference step,

.. math:: \\tau = k_p (q_2^{ref}(t) - q_2) + k_d (\\dot q_2^{ref}(t) - \\dot q_2),

a deliberately simple law (it does not stabilize the walk the way the Chapter 5 designs do) that shows
every piece a plugin needs.  Use it in an experiment as ``controller: {kind: hip_pd, kp: 200, kd: 20}``
after ``pip install -e examples/walkctl_hip_pd``.  See "Extending walkctl" in the README.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from numba import cfunc

import walkctl
from walkctl.fields import Strict, quantity
from walkctl.numerics.kernel_types import CTRL, ControllerKernel
from walkctl.numerics.kernels import spline_scalar
from walkctl.trajectories.kernels import R_TABLE

#: columns of the reference table (walkctl.trajectories.kernels): q2 and qd2
Q2, QD2 = 4, 6


class HipPDConfig(Strict):
    """The config block: its fields, with units and bounds, are what the YAML may set."""

    kind: Literal["hip_pd"] = "hip_pd"
    kp: float = quantity(200.0, "N m/rad", "example choice", "stiffness", gt=0, le=1e5)
    kd: float = quantity(20.0, "N m s/rad", "example choice", "damping", gt=0, le=1e4)


class HipPDController:
    """tau = kp (q2_ref - q2) + kd (qd2_ref - qd2), the reference indexed by the time since the last impact."""

    def __init__(self, reference: Any, kp: float, kd: float):
        self.reference = reference
        self.kp, self.kd = kp, kd

    @classmethod
    def from_config(cls, config: HipPDConfig, *, reference: Any, **_: Any) -> "HipPDController":
        """The registry calls this with the config and the context (robot, reference, biped, ...)."""
        return cls(reference, config.kp, config.kd)

    def torque(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """The scipy engine's law (and the reference of the kernel)."""
        q2_ref, qd2_ref = float(self.reference.q(t)[1]), float(self.reference.qd(t)[1])
        return np.array([self.kp * (q2_ref - q[1]) + self.kd * (qd2_ref - qd[1])])

    def kernel(self) -> ControllerKernel:
        """The compiled engine's law: the cfunc below, its data K = (kp, kd), and the reference it reads."""
        return ControllerKernel(hip_pd_kernel, np.array([self.kp, self.kd]), reference=self.reference)

    def describe(self) -> dict[str, Any]:
        return {"kind": "hip_pd", "kp": self.kp, "kd": self.kd}


@cfunc(CTRL, cache=True, _nrt=False)
def hip_pd_kernel(t, q, qd, g, C, R, K, out, work):  # noqa: ANN001 - a numba signature (CTRL)
    """The same law in compiled code: R is the reference table, K = (kp, kd); the torque goes to out[0]."""
    out[0] = K[0] * (spline_scalar(R, R_TABLE, t, Q2) - q[1]) + K[1] * (spline_scalar(R, R_TABLE, t, QD2) - qd[1])


def register_plugins() -> None:
    """The entry point: register the controller (lazily importable as "module:attr" too)."""
    walkctl.register("controller", "hip_pd", HipPDController.from_config, config=HipPDConfig,
                     requires=("two_joints",))
