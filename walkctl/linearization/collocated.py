"""Spong's collocated partial feedback linearization (3.16)-(3.17)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..robots.base import Array, Robot


@dataclass(frozen=True)
class CollocatedForm:
    """qdd1 = J v + R, qdd2 = v under the feedback tau2 = a v + b (3.16)-(3.17)."""

    tau_gain: float
    tau_offset: float
    J: float
    R: float

    def torque(self, v: float) -> float:
        return self.tau_gain * v + self.tau_offset


def collocated_linearization(robot: Robot, q: Array, qd: Array) -> CollocatedForm:
    """Feedback (3.16) that makes q2'' = v for a 2-DOF robot with q2 actuated.

    With F = C(q, qd) qd + G(q),

    .. math::
        \\tau_2 = \\Big(d_{22} - \\frac{d_{21}d_{12}}{d_{11}}\\Big)v + F_2 - \\frac{d_{21}}{d_{11}}F_1,
        \\qquad J = -\\frac{d_{12}}{d_{11}},\\quad R = -\\frac{F_1}{d_{11}}.

    (3.16) prints ``f_2 - d21 f_1/d11``; the f there is F = C qd + G of (2.7).
    """
    D = robot.mass_matrix(q)
    F = robot.coriolis_matrix(q, qd) @ np.asarray(qd, dtype=float) + robot.gravity_vector(q)
    d11, d12, d21, d22 = D[0, 0], D[0, 1], D[1, 0], D[1, 1]
    return CollocatedForm(
        tau_gain=float(d22 - d21 * d12 / d11),
        tau_offset=float(F[1] - d21 * F[0] / d11),
        J=float(-d12 / d11),
        R=float(-F[0] / d11),
    )
