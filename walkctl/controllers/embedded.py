"""4-link torques from any generalized-Acrobot controller, through the embedding (section 3.2).

The hip law comes from a Chapter 5 controller built on the embedded Acrobot
(:class:`~walkctl.linearization.embedding.EmbeddedAcrobot`): it returns the
embedded input ``u`` and so fixes :math:`\\ddot{\\bar q} = \\bar D^{-1}((0, u) - \\bar h)`.
The knees follow their constraints by feedback linearization of the actuated
joints (the new inputs of (3.36) set to a stabilizing PD on the constraint error):

.. math::
    \\ddot q_k = \\phi_k'\\ddot q_2 + \\phi_k''\\dot q_2^2 - k_p\\bar q_k - k_d\\dot{\\bar q}_k,
    \\quad k = 3, 4,

with :math:`(s - p_1)(s - p_2) = s^2 + k_d s + k_p` from the configured knee poles.
:math:`\\ddot q_1` then follows from the unactuated row of (2.7), and the three
torques from the actuated rows: :math:`\\tau = (D\\ddot q + C\\dot q + G)_{2..4}`.
On the constraint surface this realizes :math:`\\dot\\xi_4 = w` of (3.48) exactly.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..robots.base import Array


class KneeConstraintController:
    """Wraps ``inner`` (built on ``model``) into a controller of the full 4-link ``robot``.

    Attributes other than the ones below are forwarded to ``inner``, so the
    analysis code sees the Chapter 5 design (gains, conditions, reference).
    """

    def __init__(self, robot: Any, model: Any, inner: Any):
        self.robot = robot
        self.model = model
        self.inner = inner
        p1, p2 = model.knee_poles
        self.kp, self.kd = p1 * p2, -(p1 + p2)

    def __getattr__(self, name: str) -> Any:
        if name == "inner":  # not yet set (unpickling)
            raise AttributeError(name)
        return getattr(self.inner, name)

    def torque(self, t: float, q: Array, qd: Array) -> Array:
        q1, q2, q3, q4 = float(q[0]), float(q[1]), float(q[2]), float(q[3])
        qd1, qd2, qd3, qd4 = float(qd[0]), float(qd[1]), float(qd[2]), float(qd[3])
        u = float(self.inner.torque(t, np.array([q1, q2]), np.array([qd1, qd2]))[0])
        _, a2 = self.model.reduced_acceleration(q1, q2, qd1, qd2, u)
        f3, df3, ddf3, f4, df4, ddf4 = self.model.knees(q2)
        kp, kd = self.kp, self.kd
        a3 = df3 * a2 + ddf3 * qd2 * qd2 - kp * (q3 - f3) - kd * (qd3 - df3 * qd2)
        a4 = df4 * a2 + ddf4 * qd2 * qd2 - kp * (q4 - f4) - kd * (qd4 - df4 * qd2)
        d00, d01, d02, d03, d11, d12, d13, d22, d23, d33, h0, h1, h2, h3 = self.robot.dynamics_terms(q, qd)
        a1 = -(d01 * a2 + d02 * a3 + d03 * a4 + h0) / d00
        return np.array([d01 * a1 + d11 * a2 + d12 * a3 + d13 * a4 + h1,
                         d02 * a1 + d12 * a2 + d22 * a3 + d23 * a4 + h2,
                         d03 * a1 + d13 * a2 + d23 * a3 + d33 * a4 + h3])

    def describe(self) -> dict[str, Any]:
        return {**self.inner.describe(), "embedding": {"knee_poles": list(self.model.knee_poles),
                                                       "kp": self.kp, "kd": self.kd}}
