"""Start and end postures of a symmetric step of any biped.

A step of length D starts with both feet on the (sloped) ground, the swing
foot D behind the stance foot, and ends in the posture that the relabeling
maps onto the start: ``q(T) = relabel(q(0))`` (the relabeling is an
involution), with the swing foot D ahead.  The joints beyond q1, q2 take given
values at the start, either relative (``start``) or as the absolute angle of
their segment from the vertical (``absolute``, e.g. a torso's lean); (q1, q2)
then solve the two foot equations by Newton's method.

For the Acrobot this is the closed form of section 4.1.1: with
:math:`\\theta_0 = \\arcsin(D/2l)`, :math:`q(0) = (s - \\theta_0, \\pi + 2\\theta_0)` and
:math:`q(T) = (s + \\theta_0, \\pi - 2\\theta_0)`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Mapping, cast

import numpy as np

from ..numerics import Array

if TYPE_CHECKING:
    from .base import Robot
    from .planar_biped import PlanarBiped


def symmetric_posture(robot: Robot, step_length: float, start: Mapping[str, float] | None = None,
                      absolute: Mapping[str, float] | None = None, *, tol: float = 1e-14,
                      max_iter: int = 60) -> tuple[Array, Array]:
    """q(0) and q(T) of a symmetric step of length D [m]; see the module docstring.

    Parameters
    ----------
    robot : PlanarBiped
    step_length : float
        D, the distance between the feet along the ground [m].
    start, absolute : mapping joint name -> angle [rad], optional
        The joints beyond q1, q2 at the start, relative or as their segment's absolute angle; the
        others are 0 (straight).

    Raises
    ------
    ValueError
        For a step that does not fit the legs, an unknown joint, or no converged posture.
    """
    start = dict(start or {})
    absolute = dict(absolute or {})
    names = list(robot.joint_names)
    extra = names[2:]
    unknown = sorted((set(start) | set(absolute)) - set(extra))
    if unknown:
        raise ValueError(f"joint(s) {', '.join(unknown)} cannot be given at the start of a step; accepted: "
                         f"{', '.join(extra) or 'none (a two-joint biped)'}")
    both = sorted(set(start) & set(absolute))
    if both:
        raise ValueError(f"joint(s) {', '.join(both)} given both relative and absolute")
    D = float(step_length)
    L = float(robot.leg_length)
    if not 0 < D < 2 * L:
        raise ValueError(f"step length {D} m must be in (0, {2 * L:g}) m for legs of {L:g} m")
    topo = cast("PlanarBiped", robot).topology  # a robot with a segment table
    A = topo.angle_map
    s = robot.slope
    along = np.array([math.cos(s), -math.sin(s)])
    normal = np.array([math.sin(s), math.cos(s)])

    def posture(q12: Array) -> Array:
        q = np.zeros(robot.n_dof)
        q[:2] = q12
        for j in range(2, robot.n_dof):
            q[j] = start.get(names[j], 0.0)
        # absolute angles: set in table order, parents first, so each sees its parent's final angle
        for k in range(topo.n):
            j = topo.segments[k].coordinate
            if names[j] in absolute:
                q[j] = absolute[names[j]] - (A[k] @ q - q[j])
        return q

    def residual(q12: Array) -> Array:
        foot = robot.swing_foot_position(posture(q12))
        return np.array([foot @ along + D, foot @ normal])

    th = math.asin(D / (2 * L))
    x = np.array([s - th, math.pi + 2 * th])
    for _ in range(max_iter):
        r = residual(x)
        J = np.empty((2, 2))
        for i, h in enumerate((1e-7, 1e-7)):
            e = np.zeros(2)
            e[i] = h
            J[:, i] = (residual(x + e) - residual(x - e)) / (2 * h)
        step = np.linalg.solve(J, r)
        x = x - step
        if np.max(np.abs(step)) < tol:
            break
    q0 = posture(x)
    if np.max(np.abs(residual(x))) > 1e-11:
        raise ValueError(f"no start posture puts the swing foot {D} m behind the stance foot with "
                         f"{dict(start) | dict(absolute)}; residual {np.max(np.abs(residual(x))):.3g} m")
    qT, _ = robot.relabel(q0, np.zeros(robot.n_dof))
    return q0, qT
