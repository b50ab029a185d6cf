"""The generalized Acrobot embedded in the 4-link (section 3.2).

With the knees held on the constraining functions, ``q3 = phi3(q2)`` and
``q4 = phi4(q2)`` ((3.36) with :math:`\\bar q_3 = \\bar q_4 = 0`), the 4-link moves
as a two-link underactuated robot in :math:`\\bar q = (q_1, q_2)`:

.. math::
    \\bar D(q_2)\\ddot{\\bar q} + \\bar h(\\bar q, \\dot{\\bar q}) = \\begin{bmatrix}0\\\\ u\\end{bmatrix},
    \\qquad \\bar D = J^\\top D J,\\quad J = \\partial\\Psi/\\partial\\bar q,\\quad
    u = \\tau_2 + \\phi_3'\\tau_3 + \\phi_4'\\tau_4,

which is (3.41)-(3.47) derived again by Lagrangian reduction (the printed
:math:`\\bar\\phi` of (3.44) carries a stray :math:`\\dot q_2`, and (3.42) applies the
curvature terms to the wrong factor).  The coordinates (3.40) are those of the
Acrobot with these matrices,

.. math::
    \\xi_1 = q_1 + \\gamma(q_2),\\ \\gamma' = \\bar d_{12}/\\bar d_{11},\\quad
    \\xi_2 = \\bar d_{11}\\dot q_1 + \\bar d_{12}\\dot q_2,\\quad \\xi_3 = -\\bar G_1,\\quad
    \\xi_4 = \\dot\\xi_3,

and they obey (3.48).  :math:`\\gamma` has no closed form here; it is tabulated by
Gauss-Legendre quadrature and interpolated by a cubic Hermite spline that uses
the exact integrand as its slope.  :class:`EmbeddedAcrobot` offers the same
generalized-Acrobot interface as :class:`~walkctl.robots.acrobot.Acrobot`, so the
linearization, the references and every Chapter 5 controller run on it unchanged.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np

from ..robots.base import Array
from ..trajectories.knee_constraints import KneeConstraint


def reduced_terms_to_xi(terms: tuple[Any, ...], qd1: Any, qd2: Any) -> tuple[Any, ...]:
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
    """The Acrobot embedded in a 4-link by the knee constraints phi3, phi4.

    Parameters
    ----------
    four_link : FourLink
        The full model.
    phi3, phi4 : KneeConstraint
        Stance- and swing-knee constraining functions.
    postures : (ndarray, ndarray)
        Full start and end postures of the step, shape (4,) each; their knees lie
        on the constraints.
    step_length : float
        D [m] of that step.
    knee_poles : (float, float)
        Poles [1/s] of the knee error loop ``e'' + kd e' + kp e = 0`` that keeps the knees
        on the constraints (:class:`~walkctl.controllers.embedded.KneeConstraintController`).
    gamma_margin : float
        gamma is tabulated on the step's hip range widened by this much on each side [rad].
    """

    n_dof = 2
    n_inputs = 1

    def __init__(self, four_link: Any, phi3: KneeConstraint, phi4: KneeConstraint, postures: tuple[Array, Array],
                 step_length: float, knee_poles: tuple[float, float] = (-20.0, -20.0), gamma_margin: float = 1.0,
                 gamma_samples: int = 1201):
        self.four_link = four_link
        self.phi3, self.phi4 = phi3, phi4
        self.full_postures = (np.array(postures[0], dtype=float), np.array(postures[1], dtype=float))
        self.step_length = float(step_length)
        self.knee_poles = (float(knee_poles[0]), float(knee_poles[1]))
        self.params = four_link.params
        self._last_key: tuple[float, float, float, float] | None = None
        self._last_terms: tuple[float, ...] = ()
        q2a, q2b = sorted((self.full_postures[0][1], self.full_postures[1][1]))
        self._build_gamma(q2a - gamma_margin, q2b + gamma_margin, gamma_samples)
        q0 = self.full_postures[0]
        self.singularity_scale = abs(self.phi_terms(q0[0], q0[1])[0]) * four_link.params.g * \
            four_link.total_mass * four_link.leg_length

    # ----------------------------------------------------------- constraints
    def knees(self, q2: Any) -> tuple[Any, ...]:
        """(phi3, phi3', phi3'', phi4, phi4', phi4'') at q2."""
        return (*self.phi3.evaluate(q2), *self.phi4.evaluate(q2))

    def lift(self, q: Array) -> Array:
        """Psi(qbar) = (q1, q2, phi3(q2), phi4(q2)), shape (4,)."""
        return np.array([q[0], q[1], self.phi3(float(q[1])), self.phi4(float(q[1]))])

    def lift_state(self, x: Array) -> Array:
        """(q, qd) of the 4-link on the constraints from (q1, q2, qd1, qd2); shape (..., 4) -> (..., 8)."""
        x = np.asarray(x, dtype=float)
        q1, q2, qd1, qd2 = np.moveaxis(x, -1, 0)
        f3, df3, _ = self.phi3.evaluate(q2)
        f4, df4, _ = self.phi4.evaluate(q2)
        return np.stack(np.broadcast_arrays(q1, q2, f3, f4, qd1, qd2, df3 * qd2, df4 * qd2), axis=-1)

    def constraint_error(self, q: Array, qd: Array) -> Array:
        """(qbar3, qbar4, qbar3', qbar4') of (3.36): the knees' distance from their constraints."""
        f3, df3, _, f4, df4, _ = self.knees(float(q[1]))
        return np.array([q[2] - f3, q[3] - f4, qd[2] - df3 * qd[1], qd[3] - df4 * qd[1]])

    # ------------------------------------------------- generalized-Acrobot API
    def terms(self, q1: Any, q2: Any, qd1: Any, qd2: Any, sin: Callable[[Any], Any] = math.sin,
              cos: Callable[[Any], Any] = math.cos) -> tuple[Any, ...]:
        """(d11, d12, d22, dd11, h1, h2, s, ds1, ds2, hess) of the embedded model; see
        :meth:`walkctl.robots.four_link.FourLink.embedded_terms`.  The last float call is memoised:
        a controller and the knee loop ask for the same state within one right-hand side."""
        if sin is math.sin:
            # plain floats: the generated code is several times slower on numpy scalars
            key = (float(q1), float(q2), float(qd1), float(qd2))
            if key == self._last_key:
                return self._last_terms
            out = self.four_link.embedded_terms(*key, *self.knees(key[1]))
            self._last_key, self._last_terms = key, out
            return out
        return self.four_link.embedded_terms(q1, q2, qd1, qd2, *self.knees(q2), sin=sin, cos=cos)

    def xi_alpha_beta_terms(self, q1: Any, q2: Any, qd1: Any, qd2: Any, sin: Callable[[Any], Any] = math.sin,
                            cos: Callable[[Any], Any] = math.cos) -> tuple[Any, ...]:
        """(xi2, xi3, xi4, alpha, beta, d11) of (3.40) and (3.48), floats or jets."""
        return reduced_terms_to_xi(self.terms(q1, q2, qd1, qd2, sin, cos), qd1, qd2)

    def reduced_acceleration(self, q1: Any, q2: Any, qd1: Any, qd2: Any, u: Any,
                             sin: Callable[[Any], Any] = math.sin, cos: Callable[[Any], Any] = math.cos
                             ) -> tuple[Any, Any]:
        """qbar'' = Dbar^{-1} ((0, u) - hbar), floats or jets."""
        d11, d12, d22, _, h1, h2, *_ = self.terms(q1, q2, qd1, qd2, sin, cos)
        det = d11 * d22 - d12 * d12
        r1, r2 = -h1, u - h2
        return (d22 * r1 - d12 * r2) / det, (d11 * r2 - d12 * r1) / det

    def mu_factor_terms(self, q1: Any, q2: Any, sin: Callable[[Any], Any] = math.sin,
                        cos: Callable[[Any], Any] = math.cos) -> tuple[Any, Any, Any]:
        """(psi1, psi2, psi3) of (5.46) for the embedded model, floats or jets.

        .. math:: \\psi_1 = \\frac{\\partial\\bar d_{11}^{-1}}{\\partial q_2}\\frac{\\partial q_2}{\\partial\\xi_1},\\quad
                  \\psi_2 = \\bar d_{11}^{-1},\\quad
                  \\psi_3 = \\frac{\\partial\\bar d_{11}^{-1}}{\\partial q_2}\\frac{\\partial q_2}{\\partial\\xi_3}
        """
        zero = 0.0 * q2
        d11, d12, _, dd11, _, _, _, ds1, ds2, _ = self.terms(q1, q2, zero, zero, sin, cos)
        det1 = ds2 - ds1 * d12 / d11
        dinv = -dd11 / (d11 * d11)
        return dinv * (-ds1 / det1), 1.0 / d11, dinv / det1

    def phi_terms(self, q1: float, q2: float) -> tuple[float, float, float, float]:
        """(d11, d12, ds/dq1, ds/dq2): the entries of Phi_1 and Phi_2 for (3.40)."""
        d11, d12, _, _, _, _, _, ds1, ds2, _ = self.terms(q1, q2, 0.0, 0.0)
        return d11, d12, ds1, ds2

    def mass_matrix(self, q: Array) -> Array:
        """Dbar(q2) = J^T D J of (3.41), shape (2, 2)."""
        d11, d12, d22, *_ = self.terms(float(q[0]), float(q[1]), 0.0, 0.0)
        return np.array([[d11, d12], [d12, d22]])

    # ------------------------------------------------------------------ gamma
    def _build_gamma(self, lo: float, hi: float, samples: int) -> None:
        x = np.linspace(lo, hi, samples)
        nodes, weights = np.polynomial.legendre.leggauss(8)
        ratio = lambda q2: self.phi_terms(0.0, q2)[1] / self.phi_terms(0.0, q2)[0]  # noqa: E731
        slopes = np.array([ratio(float(v)) for v in x])
        pieces = [0.0]
        for a, b in zip(x[:-1], x[1:]):
            mid, half = 0.5 * (a + b), 0.5 * (b - a)
            pieces.append(half * sum(w * ratio(float(mid + half * n)) for n, w in zip(nodes, weights)))
        values = np.cumsum(pieces)
        # gamma(pi) = 0 for straight legs: the Acrobot's convention up to a constant
        self._g_x0, self._g_h = float(x[0]), float(x[1] - x[0])
        self._g_v, self._g_s = values.tolist(), slopes.tolist()
        self._g_last = samples - 2
        self.gamma_range = (float(lo), float(hi))

    def gamma(self, q2: float) -> float:
        """Primitive of dbar12/dbar11 (3.40), cubic Hermite between quadrature nodes (clamped cubic outside)."""
        u = (q2 - self._g_x0) / self._g_h
        i = min(max(int(math.floor(u)), 0), self._g_last)
        t = u - i
        h = self._g_h
        v0, v1, s0, s1 = self._g_v[i], self._g_v[i + 1], self._g_s[i] * h, self._g_s[i + 1] * h
        t2 = t * t
        return (v0 * (2 * t2 * t - 3 * t2 + 1) + s0 * (t2 * t - 2 * t2 + t) + v1 * (3 * t2 - 2 * t2 * t)
                + s1 * (t2 * t - t2))

    # ------------------------------------------------------------- postures
    def symmetric_posture(self, step_length: float) -> tuple[Array, Array]:
        """(q1, q2) of the step's start and end postures, which the constraints were built for."""
        if not math.isclose(step_length, self.step_length, rel_tol=1e-12):
            raise ValueError(f"this embedding was built for D = {self.step_length} m, not {step_length} m")
        return self.full_postures[0][:2].copy(), self.full_postures[1][:2].copy()

    @property
    def leg_length(self) -> float:
        return self.four_link.leg_length

    @property
    def symmetric_legs(self) -> bool:
        return self.four_link.symmetric_legs

    @property
    def total_mass(self) -> float:
        return self.four_link.total_mass

    # ----------------------------------------------- kinematics through Psi
    def joint_positions(self, q: Array) -> Array:
        return self.four_link.joint_positions(self.lift(q))

    def swing_foot_height(self, q: Array) -> float:
        return self.four_link.swing_foot_height(self.lift(q))

    def swing_foot_forward(self, q: Array) -> float:
        return self.four_link.swing_foot_forward(self.lift(q))

    def swing_knee_height(self, q: Array) -> float:
        return self.four_link.swing_knee_height(self.lift(q))

    def hip_height(self, q: Array) -> float:
        return self.four_link.hip_height(self.lift(q))

    def swing_foot_height_gradient(self, q: Array) -> Array:
        """d(swing-foot height)/dqbar = grad_q(height) J, shape (2,)."""
        g = self.four_link.swing_foot_height_gradient(self.lift(q))
        _, df3, _, _, df4, _ = self.knees(float(q[1]))
        return np.array([g[0], g[1] + g[2] * df3 + g[3] * df4])

    # ---------------------------------------------------------------- impact
    def impact_map(self, q: Array, qd: Array) -> tuple[Array, Array]:
        """Impact and relabeling of the 4-link on the constraints, projected back to (q1, q2)."""
        x = self.lift_state(np.concatenate((np.asarray(q, dtype=float)[:2], np.asarray(qd, dtype=float)[:2])))
        qp, qdp = self.four_link.impact_map(x[:4], x[4:])
        return qp[:2], qdp[:2]

    def impact_velocity_matrix(self, q: Array) -> Array:
        """The 2x2 matrix of (4.22): (qd1, qd2)(0) from (qd1, qd2)(T) with qd3,4(T) = f3,4 qd2(T)."""
        full = self.four_link.impact_velocity_matrix(self.lift(q))
        _, f3, _, _, f4, _ = self.knees(float(q[1]))
        return np.column_stack((full[:2, 0], full[:2, 1] + f3 * full[:2, 2] + f4 * full[:2, 3]))

    def describe(self) -> dict[str, Any]:
        return {"phi3": self.phi3.describe(), "phi4": self.phi4.describe(), "knee_poles": list(self.knee_poles),
                "postures": [p.tolist() for p in self.full_postures], "gamma_range": list(self.gamma_range)}
