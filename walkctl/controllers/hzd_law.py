"""The input-output linearizing law of hybrid zero dynamics, in Python (Westervelt et al., 2007, chapter 6).

For outputs :math:`y = H_0 q - h_d(s)` with :math:`s = (c q - \\theta^+)/\\Delta\\theta`,

.. math::
    \\ddot y = L(q)\\,\\ddot q - h_d''(s)\\,\\dot s^2,\\qquad L = H_0 - \\frac{h_d'(s)\\,c}{\\Delta\\theta},\\qquad
    \\ddot q = D^{-1}(B\\tau - h),

so :math:`\\tau = (L D^{-1} B)^{-1}\\,(v + L D^{-1} h + h_d''\\dot s^2)` gives :math:`\\ddot y = v`, with the PD of
time scale epsilon :math:`v = -k_p y/\\epsilon^2 - k_d\\dot y/\\epsilon`.  On the surface (y = 0, dy/dt = 0) the
law keeps the robot on it exactly, and the robot moves by its zero dynamics
(:mod:`walkctl.trajectories.zero_dynamics`).  This is the law's reference form: the test oracle of the registered
``hzd`` controller's kernel (:func:`walkctl.controllers.hzd.hzd_kernel`), which both engines run.
"""

from __future__ import annotations

import numpy as np

from ..numerics import Array
from ..robots.base import Robot
from ..trajectories.virtual_constraints import VirtualConstraints


def hzd_torque(robot: Robot, constraints: VirtualConstraints, q: Array, qd: Array, epsilon: float = 0.1,
               kp: float = 1.0, kd: float = 2.0) -> Array:
    """The joint torques tau (n - 1,) [N m] that give d2y/dt2 = -kp y/eps^2 - kd dy/dt/eps."""
    A, b, e = constraints.decoupling(robot, q, qd)
    p = A.shape[0]
    v = -kp * e[:p] / epsilon**2 - kd * e[p:] / epsilon
    return np.asarray(np.linalg.solve(A, v - b), dtype=float)
