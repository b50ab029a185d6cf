"""The generalized Acrobot of any planar biped (section 3.2).

With every joint beyond the pivot and the hip held on its constraint,
``q_k = phi_k(q2)`` for k >= 3 ((3.36) with :math:`\\bar q_k = 0`), a biped moves
as a two-link underactuated robot in :math:`\\bar q = (q_1, q_2)`:

.. math::
    \\bar D(q_2)\\ddot{\\bar q} + \\bar h(\\bar q, \\dot{\\bar q}) = \\begin{bmatrix}0\\\\ u\\end{bmatrix},
    \\qquad \\bar D = J^\\top D J,\\quad J = \\partial\\Psi/\\partial\\bar q,\\quad
    u = \\tau_2 + \\sum_k \\phi_k'\\tau_k,

which is (3.41)-(3.47) derived again by Lagrangian reduction (the printed
:math:`\\bar\\phi` of (3.44) carries a stray :math:`\\dot q_2`, and (3.42) applies the
curvature terms to the wrong factor; ``docs/thesis-corrections.md``).  The
coordinates (3.40) are those of the Acrobot with these matrices,

.. math::
    \\xi_1 = q_1 + \\gamma(q_2),\\ \\gamma' = \\bar d_{12}/\\bar d_{11},\\quad
    \\xi_2 = \\bar d_{11}\\dot q_1 + \\bar d_{12}\\dot q_2,\\quad \\xi_3 = -\\bar G_1,\\quad
    \\xi_4 = \\dot\\xi_3,

and they obey (3.48).  A two-joint biped (the Acrobot, the compass gait) is its
own generalized Acrobot with no constraint.  :math:`\\gamma` has a closed form only for
two links ((3.24), whose arctan branch needs fixing, ``docs/thesis-corrections.md``
item 4); here it is tabulated by Gauss-Legendre quadrature of the exact
integrand and interpolated by a cubic Hermite spline that uses the integrand as
its slope, continuous everywhere by construction.  Without constraints the
integrand is 2 pi-periodic and the table covers one period, extended by that
period's increment; with constraints it covers the step's hip range widened by
a margin.
"""

from __future__ import annotations

import math
from typing import Sequence, cast

import numpy as np

from ..numerics import Array, Description
from ..numerics.jets import RealT, Trig
from ..robots.base import Robot
from .joint_constraints import JointConstraint


def reduced_terms_to_xi(terms: tuple[RealT, ...], qd1: RealT, qd2: RealT) -> tuple[RealT, ...]:
    """(xi2, xi3, xi4, alpha, beta, d11) from ``(d11, d12, d22, dd11, h1, h2, s, ds1, ds2, hess)``.

    .. math::
        \\alpha = \\nabla s\\,\\bar D^{-1}\\begin{bmatrix}0\\\\1\\end{bmatrix},\\qquad
        \\beta = \\dot{\\bar q}^\\top\\nabla^2 s\\,\\dot{\\bar q} - \\nabla s\\,\\bar D^{-1}\\bar h .
    """
    d11, d12, d22, _, h1, h2, s, ds1, ds2, hess = terms
    det = d11 * d22 - d12 * d12
    a1 = (-d22 * h1 + d12 * h2) / det
    a2 = (-d11 * h2 + d12 * h1) / det
    alpha = (ds2 * d11 - ds1 * d12) / det
    beta = hess + ds1 * a1 + ds2 * a2
    return d11 * qd1 + d12 * qd2, s, ds1 * qd1 + ds2 * qd2, alpha, beta, d11


class EmbeddedAcrobot:
    """The generalized Acrobot of a biped whose joints k >= 3 follow ``constraints``.

    Parameters
    ----------
    robot : PlanarBiped
        The full model.
    constraints : sequence of JointConstraint
        phi_k for the joints q3..qn in coordinate order (empty for a two-joint biped).
    postures : (ndarray, ndarray)
        Full start and end postures of the step, shape (n,) each; the constrained
        joints lie on their constraints there.
    step_length : float
        D [m] of that step.
    constraint_poles : (float, float)
        Poles [1/s] of the loop ``e'' + kd e' + kp e = 0`` that holds each constrained
        joint on its constraint (:class:`~walkctl.controllers.embedded.ConstrainedJointController`).
    gamma_margin : float
        With constraints, gamma is tabulated on the step's hip range widened by this much [rad].
    """

    n_dof = 2
    n_inputs = 1

    def __init__(self, robot: Robot, constraints: Sequence[JointConstraint], postures: tuple[Array, Array],
                 step_length: float, constraint_poles: tuple[float, float] = (-20.0, -20.0),
                 gamma_margin: float = 1.0, gamma_samples: int = 1201):
        if len(constraints) != robot.n_dof - 2:
            raise ValueError(f"the generalized Acrobot of a {robot.n_dof}-joint biped needs {robot.n_dof - 2} "
                             f"joint constraints (for {', '.join(robot.joint_names[2:]) or 'no joint'}), got "
                             f"{len(constraints)}")
        self.robot = robot
        self.constraints = tuple(constraints)
        self.constrained_joints = tuple(robot.joint_names[2:])
        self.full_postures = (np.array(postures[0], dtype=float), np.array(postures[1], dtype=float))
        self.step_length = float(step_length)
        self.constraint_poles = (float(constraint_poles[0]), float(constraint_poles[1]))
        self._last_key: tuple[float, float, float, float] | None = None
        self._last_terms: tuple[float, ...] = ()
        if self.constraints:
            q2a, q2b = sorted((self.full_postures[0][1], self.full_postures[1][1]))
            self._build_gamma(q2a - gamma_margin, q2b + gamma_margin, gamma_samples, periodic=False)
        else:
            self._build_gamma(0.0, 2.0 * math.pi, 2 * gamma_samples, periodic=True)
        # scale of det(Phi_2) = d11 ds2 - d12 ds1: the largest |d11| over gamma's table times g M L; for a
        # two-joint biped with identical legs this is (theta1 + theta2 + 2|theta3|) g (theta4 + theta5)
        self.singularity_scale = self._d11_max * robot.gravity * robot.total_mass * robot.leg_length

    # ----------------------------------------------------------- constraints
    def constraint_values(self, q2: RealT) -> tuple[RealT, ...]:
        """(phi_k, phi_k', phi_k'') at q2 for every constrained joint, flattened in coordinate order."""
        out: tuple[RealT, ...] = ()
        for c in self.constraints:
            out += c.evaluate(q2)
        return out

    def lift(self, q: Array) -> Array:
        """Psi(qbar) = (q1, q2, phi_3(q2), ..., phi_n(q2)), shape (n,)."""
        q2 = float(q[1])
        return np.array([q[0], q[1], *(c(q2) for c in self.constraints)])

    def lift_state(self, x: Array) -> Array:
        """(q, qd) of the biped on the constraints from (q1, q2, qd1, qd2); shape (..., 4) -> (..., 2n)."""
        x = np.asarray(x, dtype=float)
        q1, q2, qd1, qd2 = np.moveaxis(x, -1, 0)
        vals = [c.evaluate(q2) for c in self.constraints]
        cols = [q1, q2, *(v[0] for v in vals), qd1, qd2, *(v[1] * qd2 for v in vals)]
        return np.stack(np.broadcast_arrays(*cols), axis=-1)

    def constraint_error(self, q: Array, qd: Array) -> Array:
        """(qbar_k, then qbar_k') of (3.36): each constrained joint's distance from its constraint."""
        q2, qd2 = float(q[1]), float(qd[1])
        vals = [c.evaluate(q2) for c in self.constraints]
        pos = [float(q[2 + i]) - v[0] for i, v in enumerate(vals)]
        vel = [float(qd[2 + i]) - v[1] * qd2 for i, v in enumerate(vals)]
        return np.array(pos + vel)

    # ------------------------------------------------- generalized-Acrobot API
    def terms(self, q1: RealT, q2: RealT, qd1: RealT, qd2: RealT, sin: Trig = math.sin,
              cos: Trig = math.cos) -> tuple[RealT, ...]:
        """(d11, d12, d22, dd11, h1, h2, s, ds1, ds2, hess); see :meth:`PlanarBiped.embedded_terms`.
        The last float call is memoised: a controller and the constraint loop ask for the same state
        within one right-hand side."""
        if sin is math.sin:
            # plain floats: the generated code is several times slower on numpy scalars
            key = (float(cast(float, q1)), float(cast(float, q2)), float(cast(float, qd1)), float(cast(float, qd2)))
            if key == self._last_key:
                return cast("tuple[RealT, ...]", self._last_terms)
            out = self.robot.embedded_terms(*key, *self.constraint_values(key[1]))
            self._last_key, self._last_terms = key, out
            return cast("tuple[RealT, ...]", out)
        return self.robot.embedded_terms(q1, q2, qd1, qd2, *self.constraint_values(q2), sin=sin, cos=cos)

    def xi_alpha_beta_terms(self, q1: RealT, q2: RealT, qd1: RealT, qd2: RealT, sin: Trig = math.sin,
                            cos: Trig = math.cos) -> tuple[RealT, ...]:
        """(xi2, xi3, xi4, alpha, beta, d11) of (3.29)-(3.30) / (3.40), (3.48), floats or jets."""
        return reduced_terms_to_xi(self.terms(q1, q2, qd1, qd2, sin, cos), qd1, qd2)

    def reduced_acceleration(self, q1: RealT, q2: RealT, qd1: RealT, qd2: RealT, u: RealT,
                             sin: Trig = math.sin, cos: Trig = math.cos
                             ) -> tuple[RealT, RealT]:
        """qbar'' = Dbar^{-1} ((0, u) - hbar), floats or jets."""
        d11, d12, d22, _, h1, h2, *_ = self.terms(q1, q2, qd1, qd2, sin, cos)
        det = d11 * d22 - d12 * d12
        r1, r2 = -h1, u - h2
        return (d22 * r1 - d12 * r2) / det, (d11 * r2 - d12 * r1) / det

    def mu_factor_terms(self, q1: RealT, q2: RealT, sin: Trig = math.sin,
                        cos: Trig = math.cos) -> tuple[RealT, RealT, RealT]:
        """(psi1, psi2, psi3) of (5.46): mu1 = xi2 psi1, mu2 = psi2, mu3 = xi2 psi3; floats or jets.

        .. math:: \\psi_1 = \\frac{\\partial\\bar d_{11}^{-1}}{\\partial q_2}\\frac{\\partial q_2}{\\partial\\xi_1},\\quad
                  \\psi_2 = \\bar d_{11}^{-1},\\quad
                  \\psi_3 = \\frac{\\partial\\bar d_{11}^{-1}}{\\partial q_2}\\frac{\\partial q_2}{\\partial\\xi_3}

        with the second row of :math:`\\Phi_1^{-1}` giving dq2/d(xi1, xi3).
        """
        zero = 0.0 * q2
        d11, d12, _, dd11, _, _, _, ds1, ds2, _ = self.terms(q1, q2, zero, zero, sin, cos)
        det1 = ds2 - ds1 * d12 / d11
        dinv = -dd11 / (d11 * d11)
        return dinv * (-ds1 / det1), 1.0 / d11, dinv / det1

    def phi_terms(self, q1: float, q2: float) -> tuple[float, float, float, float]:
        """(d11, d12, ds/dq1, ds/dq2): the entries of Phi_1 and Phi_2, (3.34)-(3.35)."""
        d11, d12, _, _, _, _, _, ds1, ds2, _ = self.terms(q1, q2, 0.0, 0.0)
        return d11, d12, ds1, ds2

    def mass_matrix(self, q: Array) -> Array:
        """Dbar(q2) = J^T D J of (3.41), shape (2, 2)."""
        d11, d12, d22, *_ = self.terms(float(q[0]), float(q[1]), 0.0, 0.0)
        return np.array([[d11, d12], [d12, d22]])

    # ------------------------------------------------------------------ gamma
    def _build_gamma(self, lo: float, hi: float, samples: int, periodic: bool) -> None:
        x = np.linspace(lo, hi, samples)
        nodes, weights = np.polynomial.legendre.leggauss(8)

        def ratio(q2: float) -> float:
            d11, d12, *_ = self.phi_terms(0.0, q2)
            return d12 / d11

        self._d11_max = max(abs(self.phi_terms(0.0, float(v))[0]) for v in x)
        slopes = np.array([ratio(float(v)) for v in x])
        pieces = [0.0]
        for a, b in zip(x[:-1], x[1:]):
            mid, half = 0.5 * (a + b), 0.5 * (b - a)
            pieces.append(half * sum(w * ratio(float(mid + half * n)) for n, w in zip(nodes, weights)))
        values = np.cumsum(pieces)
        # gamma = 0 at the start of the table (q2 = 0 without constraints, as the closed form (3.24)); only
        # differences of gamma enter the tracking errors
        self._g_x0, self._g_h = float(x[0]), float(x[1] - x[0])
        self._g_v, self._g_s = values.tolist(), slopes.tolist()
        self._g_last = samples - 2
        self._g_period = (hi - lo) if periodic else 0.0
        self._g_increment = float(values[-1]) if periodic else 0.0
        self.gamma_range = (-math.inf, math.inf) if periodic else (float(lo), float(hi))

    def gamma(self, q2: float) -> float:
        """Primitive of dbar12/dbar11 (3.23)/(3.40), cubic Hermite between quadrature nodes.

        Periodic extension without constraints; with constraints, the end cubics continue outside the table.
        """
        shift = 0.0
        if self._g_period:
            turns = math.floor((q2 - self._g_x0) / self._g_period)
            q2 -= turns * self._g_period
            shift = turns * self._g_increment
        u = (q2 - self._g_x0) / self._g_h
        i = min(max(int(math.floor(u)), 0), self._g_last)
        t = u - i
        h = self._g_h
        v0, v1, s0, s1 = self._g_v[i], self._g_v[i + 1], self._g_s[i] * h, self._g_s[i + 1] * h
        t2 = t * t
        return (v0 * (2 * t2 * t - 3 * t2 + 1) + s0 * (t2 * t - 2 * t2 + t) + v1 * (3 * t2 - 2 * t2 * t)
                + s1 * (t2 * t - t2)) + shift

    # ------------------------------------------------------------- postures
    def symmetric_posture(self, step_length: float) -> tuple[Array, Array]:
        """(q1, q2) of the step's start and end postures, which the constraints were built for."""
        if not math.isclose(step_length, self.step_length, rel_tol=1e-12):
            raise ValueError(f"this embedding was built for D = {self.step_length} m, not {step_length} m")
        return self.full_postures[0][:2].copy(), self.full_postures[1][:2].copy()

    @property
    def leg_length(self) -> float:
        return float(self.robot.leg_length)

    @property
    def symmetric_legs(self) -> bool:
        return bool(self.robot.symmetric_legs)

    @property
    def total_mass(self) -> float:
        return float(self.robot.total_mass)

    @property
    def gravity(self) -> float:
        return float(self.robot.gravity)

    @property
    def slope(self) -> float:
        return float(self.robot.slope)

    # ----------------------------------------------- kinematics through Psi
    def joint_positions(self, q: Array) -> Array:
        return self.robot.joint_positions(self.lift(q))

    def swing_foot_height(self, q: Array) -> float:
        return self.robot.swing_foot_height(self.lift(q))

    def swing_foot_forward(self, q: Array) -> float:
        return self.robot.swing_foot_forward(self.lift(q))

    def hip_height(self, q: Array) -> float:
        return self.robot.hip_height(self.lift(q))

    def point_height(self, q: Array, name: str) -> float:
        """Height above the (sloped) ground of a named point of the biped [m]."""
        x, y = self.robot.joint_positions(self.lift(q))[self.robot.point_names.index(name)]
        return float(x * math.sin(self.slope) + y * math.cos(self.slope))

    def swing_foot_height_gradient(self, q: Array) -> Array:
        """d(swing-foot height)/dqbar = grad_q(height) J, shape (2,)."""
        g = self.robot.swing_foot_height_gradient(self.lift(q))
        slopes = self.constraint_values(float(q[1]))[1::3]
        return np.array([g[0], g[1] + sum(gk * s for gk, s in zip(g[2:], slopes))])

    # ---------------------------------------------------------------- impact
    def impact_map(self, q: Array, qd: Array) -> tuple[Array, Array]:
        """Impact and relabeling of the biped on the constraints, projected back to (q1, q2)."""
        x = self.lift_state(np.concatenate((np.asarray(q, dtype=float)[:2], np.asarray(qd, dtype=float)[:2])))
        n = self.robot.n_dof
        qp, qdp = self.robot.impact_map(x[:n], x[n:])
        return qp[:2], qdp[:2]

    def impact_velocity_matrix(self, q: Array) -> Array:
        """The 2x2 matrix of (4.22): (qd1, qd2)(0) from (qd1, qd2)(T) with qd_k(T) = phi_k' qd2(T)."""
        if not self.constraints:
            return self.robot.impact_velocity_matrix(np.asarray(q, dtype=float))
        full = self.robot.impact_velocity_matrix(self.lift(q))
        slopes = self.constraint_values(float(q[1]))[1::3]
        col2 = full[:2, 1] + sum(s * full[:2, 2 + i] for i, s in enumerate(slopes))
        return np.column_stack((full[:2, 0], col2))

    def describe(self) -> Description:
        return {"constraints": {name: c.describe() for name, c in zip(self.constrained_joints, self.constraints)},
                "constraint_poles": list(self.constraint_poles),
                "postures": [p.tolist() for p in self.full_postures], "gamma_range": list(self.gamma_range)}
