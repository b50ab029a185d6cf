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

from typing import TYPE_CHECKING, cast

import numpy as np

from ..exceptions import ConfigError, SingularityError
from ..numerics import Description
from ..numerics.jit import compiled, inlined
from ..numerics.kernel_types import DYN, GA, GA_BASE, address, call_dyn, call_ga
from ..robots.base import Array, GeneralizedAcrobot, KernelRobot, Robot
from .base import Controller

if TYPE_CHECKING:
    from ..numerics.kernel_types import ControllerKernel


@inlined
def constrained_joint_torques(u, q, qd, g, C, dyn, n, mc, acc, tau):  # noqa: ANN001, ANN201 - numba types
    """The joint torques tau (n - 1,) that realize the generalized Acrobot's input ``u`` on the whole robot.

    The loop sets the hip's acceleration from u, each constrained joint's to
    phi'' qd2^2 + phi' qdd2 - kp (q - phi) - kd (qd - phi' qd2), the stance ankle's from the first row of
    D qdd + h = B tau, and reads the joint torques off the other rows.  Both engines call it (the compiled
    engine's :func:`walkctl.simulation.kernels.loop.requested_torque` inlines it).

    Parameters
    ----------
    u : float, N m
        The generalized Acrobot's input.
    q, qd : (n,), rad and rad/s
        The state (or its estimate).
    g : (GA_BASE + 3 mc + 1,), SI
        The model's ga output at (q1, q2, qd1, qd2) (:data:`walkctl.numerics.kernel_types.CTRL_ARGUMENTS`).
    C : (C,), -
        The model's constraints: C[1], C[2] are kp [1/s^2] and kd [1/s].
    dyn : (n (n + 1)/2 + n,), SI
        The model robot's dyn output at (q, qd): D's upper triangle row-major, then h.
    n, mc : int
        Joints and constrained joints (mc = n - 2).
    acc : (n,), rad/s^2
        Scratch: the accelerations.
    tau : (n - 1,), N m
        The result.
    """
    kp, kd = C[1], C[2]
    d11, d12, d22, h1, h2 = g[0], g[1], g[2], g[4], g[5]
    det = d11 * d22 - d12 * d12
    a2 = (d11 * (u - h2) - d12 * (-h1)) / det
    qd2 = qd[1]
    acc[0] = 0.0
    acc[1] = a2
    for i in range(mc):
        f, df, ddf = g[10 + 3 * i], g[11 + 3 * i], g[12 + 3 * i]
        acc[2 + i] = df * a2 + ddf * qd2 * qd2 - kp * (q[2 + i] - f) - kd * (qd[2 + i] - df * qd2)
    hoff = n * (n + 1) // 2
    s = 0.0
    for j in range(1, n):
        s += dyn[j] * acc[j]
    acc[0] = -(s + dyn[hoff]) / dyn[0]
    for r in range(1, n):
        val = dyn[hoff + r]
        for j in range(n):
            a, b = (r, j) if r <= j else (j, r)
            val += dyn[a * n - a * (a - 1) // 2 + (b - a)] * acc[j]
        tau[r - 1] = val


@compiled
def _torques_from_python(ga, dyn_fn, P, C, u, q, qd, g, dyn, acc, tau):  # noqa: ANN001, ANN202 - numba types
    """:func:`constrained_joint_torques` with the model's ga and dyn computed first (the scipy engine's call)."""
    call_ga(ga, P, C, q[0], q[1], qd[0], qd[1], g)
    call_dyn(dyn_fn, P, q, qd, dyn)
    constrained_joint_torques(u, q, qd, g, C, dyn, q.size, int(C[0]), acc, tau)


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

    def __getattr__(self, name: str) -> object:
        if name == "inner":  # not yet set (unpickling)
            raise AttributeError(name)
        return getattr(self.inner, name)

    def torque(self, t: float, q: Array, qd: Array) -> Array:
        """The joint torques: the inner kernel's u through :func:`constrained_joint_torques`, as compiled."""
        q = np.ascontiguousarray(q, dtype=float)
        qd = np.ascontiguousarray(qd, dtype=float)
        u = float(self.inner.torque(t, q[:2], qd[:2])[0])
        buffers = self.__dict__.get("_buffers")
        if buffers is None:
            from ..linearization.kernels import constraint_data

            mk = cast(KernelRobot, self.model.robot).kernel()
            buffers = self.__dict__["_buffers"] = (
                address(mk.ga, GA, "the model's ga"), address(mk.dyn, DYN, "the model's dyn"),
                np.ascontiguousarray(mk.params, dtype=float), constraint_data(self.model),
                GA_BASE + 3 * len(self.model.constrained_joints) + 1)
        ga, dyn_fn, P, C, g_size = buffers
        n = self._n
        g, dyn, acc, tau = np.zeros(g_size), np.zeros(n * (n + 1) // 2 + n), np.zeros(n), np.zeros(n - 1)
        _torques_from_python(ga, dyn_fn, P, C, u, q, qd, g, dyn, acc, tau)
        if not np.all(np.isfinite(tau)):
            raise SingularityError(f"the constrained-joint loop is undefined at t = {t:.6g}, q = {q.tolist()}")
        return tau

    def __getstate__(self) -> dict[str, object]:  # the kernel addresses belong to one process
        state = dict(self.__dict__)
        state.pop("_buffers", None)
        return state

    def oracle_torque(self, t: float, q: Array, qd: Array) -> Array:
        """The loop in Python around the inner design's Python law (the test oracle of :meth:`torque`)."""
        n = self._n
        qf = q.tolist() if isinstance(q, np.ndarray) else list(q)
        qdf = qd.tolist() if isinstance(qd, np.ndarray) else list(qd)
        q1, q2, qd1, qd2 = qf[0], qf[1], qdf[0], qdf[1]
        oracle = getattr(self.inner, "oracle_torque", self.inner.torque)  # a law without a kernel is its own
        u = float(oracle(t, np.array([q1, q2]), np.array([qd1, qd2]))[0])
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

    def kernel(self) -> ControllerKernel | None:
        """The inner design's kernel, its output u taken through the engine's constrained-joint loop."""
        import dataclasses

        inner = getattr(self.inner, "kernel", None)
        if inner is None:
            return None
        k = inner()
        return None if k is None else dataclasses.replace(k, wrap=True, model=self.model)

    def describe(self) -> Description:
        return {**self.inner.describe(), "embedding": {"constraint_poles": list(self.model.constraint_poles),
                                                       "kp": self.kp, "kd": self.kd,
                                                       "constrained_joints": list(self.model.constrained_joints)}}


#: the 0.1.0 name, kept for one release
KneeConstraintController = ConstrainedJointController
