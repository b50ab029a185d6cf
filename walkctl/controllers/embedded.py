"""Torques of any biped from a generalized-Acrobot controller, through the embedding (section 3.2).

The hip law comes from a Chapter 5 controller built on the generalized Acrobot
(:class:`~walkctl.linearization.embedding.EmbeddedAcrobot`): it returns the
embedded input ``u`` and so fixes :math:`\\ddot{\\bar q} = \\bar D^{-1}((0, u) - \\bar h)`.
Every constrained joint follows its constraint by feedback linearization of
the actuated joints (the new inputs of (3.36) set to a stabilizing PD on the
constraint error):

.. math::
    \\ddot q_k = \\phi_k'\\ddot q_2 + \\phi_k''\\dot q_2^2 - k_p\\bar q_k - k_d\\dot{\\bar q}_k,
    \\quad k = 3, \\dots, n,

with :math:`(s - p_1)(s - p_2) = s^2 + k_d s + k_p` from the configured
constraint poles.  :math:`\\ddot q_1` then follows from the unactuated row of
(2.7), and the torques from the actuated rows:
:math:`\\tau = (D\\ddot q + C\\dot q + G)_{2..n}`.  On the constraint surface this
realizes :math:`\\dot\\xi_4 = w` of (3.48) exactly.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..exceptions import ConfigError
from ..robots.base import Array, GeneralizedAcrobot, Robot
from .base import Controller


class ConstrainedJointController:
    """Wraps ``inner`` (built on ``model``) into a controller of the whole ``robot``.

    Attributes other than the ones below are forwarded to ``inner``, so the
    analysis code sees the Chapter 5 design (gains, conditions, reference).
    """

    def __init__(self, robot: Robot, model: GeneralizedAcrobot, inner: Controller):
        n = robot.n_dof
        if tuple(robot.actuated) != tuple(range(1, n)):
            raise ConfigError(f"a generalized-Acrobot controller drives every joint but the pivot, but the robot "
                              f"actuates only {', '.join(robot.joint_names[j] for j in robot.actuated)}; make every "
                              f"joint beyond the pivot actuated in the robot table.")
        self.robot = robot
        self.model = model
        self.inner = inner
        p1, p2 = model.constraint_poles
        self.kp, self.kd = p1 * p2, -(p1 + p2)
        self._n = n

    def __getattr__(self, name: str) -> Any:
        if name == "inner":  # not yet set (unpickling)
            raise AttributeError(name)
        return getattr(self.inner, name)

    def torque(self, t: float, q: Array, qd: Array) -> Array:
        n = self._n
        qf, qdf = q.tolist() if isinstance(q, np.ndarray) else list(q), qd.tolist() if isinstance(qd, np.ndarray) else list(qd)
        q1, q2, qd1, qd2 = qf[0], qf[1], qdf[0], qdf[1]
        u = float(self.inner.torque(t, np.array([q1, q2]), np.array([qd1, qd2]))[0])
        _, a2 = self.model.reduced_acceleration(q1, q2, qd1, qd2, u)
        vals = self.model.constraint_values(q2)
        kp, kd = self.kp, self.kd
        a = [0.0, a2]
        for i in range(n - 2):
            f, df, ddf = vals[3 * i], vals[3 * i + 1], vals[3 * i + 2]
            a.append(df * a2 + ddf * qd2 * qd2 - kp * (qf[2 + i] - f) - kd * (qdf[2 + i] - df * qd2))
        terms = self.robot.dynamics_terms(q, qd)
        # upper triangle of D row-major, then h
        D = np.empty((n, n))
        k = 0
        for i in range(n):
            for j in range(i, n):
                D[i, j] = D[j, i] = terms[k]
                k += 1
        h = terms[k:]
        row0 = D[0]
        a[0] = -(sum(row0[j] * a[j] for j in range(1, n)) + h[0]) / row0[0]
        acc = np.array(a)
        return D[1:] @ acc + np.asarray(h[1:])

    def kernel(self) -> Any:
        """The inner design's kernel, its output u taken through the engine's constrained-joint loop."""
        import dataclasses

        inner = getattr(self.inner, "kernel", None)
        if inner is None:
            return None
        k = inner()
        return None if k is None else dataclasses.replace(k, wrap=True, model=self.model)

    def describe(self) -> dict[str, Any]:
        return {**self.inner.describe(), "embedding": {"constraint_poles": list(self.model.constraint_poles),
                                                       "kp": self.kp, "kd": self.kd,
                                                       "constrained_joints": list(self.model.constrained_joints)}}


#: the 0.1.0 name, kept for one release
KneeConstraintController = ConstrainedJointController
