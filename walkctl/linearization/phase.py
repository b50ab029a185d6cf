"""A phase variable theta = c q of a planar biped, and its normalization s over a step.

Hybrid zero dynamics (Westervelt, Grizzle and Koditschek, IEEE TAC 48(1), 2003; Westervelt et al.,
*Feedback Control of Dynamic Bipedal Robot Locomotion*, 2007, chapters 5-6) parametrize a gait by one
quantity that is strictly monotone over the step.  walkctl takes it linear in the coordinates,

.. math:: \\theta = c\\,q, \\qquad s = \\frac{\\theta - \\theta^+}{\\theta^- - \\theta^+}\\in[0, 1],

so that with the outputs :math:`y = H_0 q - h_d(s)` the matrix :math:`H = [H_0; c]` maps postures to
(outputs, phase) linearly.  The default row is the *virtual-leg angle*, the angle from the vertical of
the line from the stance foot to the hip,

.. math:: \\theta_{vl}(q) = \\operatorname{atan2}(x_{hip}(q),\\, y_{hip}(q)),

which equals the stance leg's absolute angle q1 when that leg is straight, and is exactly linear in q
when femur and tibia are equally long and the knee angle enters symmetrically (RABBIT, the shipped
4-link): then it is q1 plus half the stance knee's angle.  For any other table, :func:`virtual_leg_phase`
returns the gradient of :math:`\\theta_{vl}` at a posture (the mid-step one by default), the
linearization the gait file records.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..numerics import Array
from ..robots.base import Robot


@dataclass(frozen=True)
class PhaseVariable:
    """theta(q) = c q.

    Attributes
    ----------
    c : tuple of float, length n
        The row [rad/rad].
    source : str
        How the row was obtained (recorded in a gait file).
    """

    c: tuple[float, ...]
    source: str = "given"

    @property
    def row(self) -> Array:
        """c as an array, shape (n,)."""
        return np.array(self.c, dtype=float)

    def __call__(self, q: Array) -> float:
        """theta at one posture q (n,) [rad]."""
        return float(np.dot(self.c, np.asarray(q, dtype=float)))

    def rate(self, qd: Array) -> float:
        """d theta/dt = c qd [rad/s]."""
        return float(np.dot(self.c, np.asarray(qd, dtype=float)))


def hip_position(robot: Robot, q: Array) -> Array:
    """The hip relative to the stance foot [m], shape (2,) (the table's point named ``hip``)."""
    names = tuple(robot.point_names)
    if "hip" not in names:
        raise ValueError(f"the robot has no point named 'hip' (its points: {', '.join(names)}); give the phase "
                         f"variable's row c explicitly")
    return np.asarray(robot.joint_positions(q), dtype=float)[names.index("hip")]


def virtual_leg_angle(robot: Robot, q: Array) -> float:
    """atan2(x_hip, y_hip): the stance-foot-to-hip line's angle from the vertical [rad], positive forward."""
    x, y = hip_position(robot, q)
    return math.atan2(float(x), float(y))


def virtual_leg_phase(robot: Robot, posture: Array) -> PhaseVariable:
    """The row c of the virtual-leg angle linearized at ``posture`` (n,).

    .. math::
        c = \\frac{\\partial\\theta_{vl}}{\\partial q}
          = \\frac{y\\,\\partial x/\\partial q - x\\,\\partial y/\\partial q}{x^2 + y^2}

    with (x, y) the hip and its Jacobian :meth:`Robot.hip_jacobian`.  Where the angle is linear in q
    (equal femur and tibia) this row is exact everywhere; ``source`` says at which posture it was taken.
    """
    q = np.asarray(posture, dtype=float)
    x, y = hip_position(robot, q)
    J = np.asarray(robot.hip_jacobian(q), dtype=float)
    c = (y * J[0] - x * J[1]) / (x * x + y * y)
    return PhaseVariable(tuple(float(v) for v in c),
                         source=f"virtual-leg angle linearized at q = {np.round(q, 6).tolist()}")
