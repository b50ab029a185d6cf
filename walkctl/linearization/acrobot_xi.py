"""Partial exact feedback linearization of order 3 (section 3.1.3).

The coordinates (3.29) are

.. math::
    \\xi_1 = p = q_1 + \\gamma(q_2),\\quad \\xi_2 = \\sigma = \\partial\\mathcal L/\\partial\\dot q_1,\\quad
    \\xi_3 = \\dot\\sigma,\\quad \\xi_4 = \\ddot\\sigma,

with the dynamics (3.30) :math:`\\dot\\xi = (\\xi_2/d_{11}, \\xi_3, \\xi_4, \\alpha\\tau_2 + \\beta)`.

Corrections to the printed text (``docs/thesis-corrections.md``):

* item 3 -- the sign of (3.26): :math:`\\dot\\sigma = \\partial\\mathcal L/\\partial q_1 = -G_1(q)
  = \\theta_4 g\\sin q_1 + \\theta_5 g\\sin(q_1+q_2) = g(m_1+m_2)x_c`, so (3.27) reads
  :math:`\\dot\\sigma = g M x_c`;
* item 4 -- the arctan of (3.24) jumps at :math:`q_2 = \\pi`.  :func:`AcrobotLinearization.gamma`
  uses ``atan2`` with an explicit branch index, so :math:`\\gamma` is the continuous
  primitive of :math:`d_{12}/d_{11}` on the whole real line.

The singular set is :math:`\\det\\Phi_2 = 0`.  One finds
:math:`\\det\\Phi_1 = \\det\\Phi_2/d_{11}` and :math:`\\alpha = \\det\\Phi_2/\\det D`,
so alpha = 0, Phi_1 singular and Phi_2 singular are the same set, which depends on
q only.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..exceptions import SingularityError
from ..robots.base import Array, GeneralizedAcrobot

#: relative size of det(Phi_2) below which the transformation counts as singular
SINGULAR_TOLERANCE = 1e-6
#: the simulation and the reference integration stop this far (relative) from the singular set
SINGULAR_MARGIN = 10 * SINGULAR_TOLERANCE


class AcrobotLinearization:
    """The map T(q, qd) = xi of (3.31)-(3.35), its inverse, alpha and beta.

    Parameters
    ----------
    robot : GeneralizedAcrobot
        The generalized Acrobot of a biped
        (:class:`~walkctl.linearization.embedding.EmbeddedAcrobot`, (3.40) and (3.48)).
    """

    def __init__(self, robot: GeneralizedAcrobot):
        self.robot = robot
        self._terms = robot.xi_alpha_beta_terms
        self.gamma = robot.gamma
        self._det_scale = robot.singularity_scale

    # ------------------------------------------------------------ coordinates
    def p(self, q: Array) -> float:
        """xi1 = p(q) of (3.23)."""
        return float(q[0]) + self.gamma(float(q[1]))

    def xi(self, q: Array, qd: Array) -> Array:
        """xi = T(q, qd) of (3.29)-(3.32), shape (4,)."""
        return np.array(self._xi(q[0], q[1], qd[0], qd[1]))

    def _xi(self, q1: float, q2: float, qd1: float, qd2: float) -> tuple[float, float, float, float]:
        xi2, xi3, xi4, *_ = self._terms(q1, q2, qd1, qd2)
        return q1 + self.gamma(q2), xi2, xi3, xi4

    def phi1(self, q: Array) -> Array:
        """Phi_1 = d(xi1, xi3)/dq of (3.34), shape (2, 2)."""
        d11, d12, ds1, ds2 = self.robot.phi_terms(float(q[0]), float(q[1]))
        return np.array([[1.0, d12 / d11], [ds1, ds2]])

    def phi2(self, q: Array | Sequence[float]) -> Array:
        """Phi_2 with (xi2, xi4) = Phi_2(q) qd, (3.35), shape (2, 2)."""
        d11, d12, ds1, ds2 = self.robot.phi_terms(float(q[0]), float(q[1]))
        return np.array([[d11, d12], [ds1, ds2]])

    def singularity_measure(self, q: Array) -> float:
        """det(Phi_2(q)) relative to its scale; zero on the singular set."""
        d11, d12, ds1, ds2 = self.robot.phi_terms(float(q[0]), float(q[1]))
        return float(d11 * ds2 - d12 * ds1) / self._det_scale

    def alpha_beta(self, q: Array, qd: Array) -> tuple[float, float]:
        """alpha(q) and beta(q, qd) of xi4' = alpha tau2 + beta, (3.30).

        .. math::
            \\alpha = \\nabla s\\, D^{-1} B,\\qquad
            \\beta = \\dot q^\\top \\nabla^2 s\\, \\dot q - \\nabla s\\, D^{-1}(C\\dot q + G),
            \\qquad s(q) = \\xi_3 = -G_1(q).
        """
        r = self._xi_alpha_beta(q[0], q[1], qd[0], qd[1])
        return r[4], r[5]

    def _xi_alpha_beta(self, q1: float, q2: float, qd1: float, qd2: float) -> tuple[float, ...]:
        """(xi1, xi2, xi3, xi4, alpha, beta, d11) in one pass; the controllers' hot path."""
        xi2, xi3, xi4, alpha, beta, d11 = self._terms(q1, q2, qd1, qd2)
        return q1 + self.gamma(q2), xi2, xi3, xi4, alpha, beta, d11

    def check_regular(self, q: Array) -> None:
        """Raise :class:`SingularityError` on (or near) the singular set."""
        m = self.singularity_measure(q)
        if not abs(m) > SINGULAR_TOLERANCE:
            raise SingularityError(
                f"the linearizing transformation is singular at q = ({q[0]:.6g}, {q[1]:.6g}): "
                f"relative det(Phi_2) = {m:.3g} (alpha = 0, Phi_1 and Phi_2 not invertible)")

    # ---------------------------------------------------------------- inverse
    def inverse(self, xi: Array, q_guess: Array, *, tol: float = 1e-13, max_iter: int = 50) -> tuple[Array, Array]:
        """(q, qd) from xi: Newton on (xi1, xi3) = (p(q), s(q)), then qd = Phi_2^{-1} (xi2, xi4).

        Raises
        ------
        SingularityError
            If Newton does not converge or Phi_1, Phi_2 are singular on the way.
        """
        q = np.array(q_guess, dtype=float)
        target = np.array([xi[0], xi[2]])
        for _ in range(max_iter):
            self.check_regular(q)
            x1, _, x3, _ = self._xi(q[0], q[1], 0.0, 0.0)
            r = np.array([x1, x3]) - target
            step = np.linalg.solve(self.phi1(q), r)
            q -= step
            if np.max(np.abs(step)) < tol:
                break
        else:
            raise SingularityError(
                f"Newton inversion of (xi1, xi3) = ({xi[0]:.6g}, {xi[2]:.6g}) did not converge in {max_iter} "
                f"iterations from q = {np.asarray(q_guess).tolist()}; last step {np.max(np.abs(step)):.3g} rad")
        self.check_regular(q)
        qd = np.linalg.solve(self.phi2(q), np.array([xi[1], xi[3]]))
        return q, qd

    # ------------------------------------------------------- error dynamics
    def mu_factors(self, q: Array) -> tuple[float, float, float]:
        """(mu1/xi2, mu2, mu3/xi2) at q, for (5.5)-(5.7).

        .. math::
            \\mu_1 = \\xi_2\\frac{\\partial d_{11}^{-1}}{\\partial q_2}\\frac{\\partial q_2}{\\partial\\xi_1},\\quad
            \\mu_2 = d_{11}^{-1},\\quad
            \\mu_3 = \\xi_2\\frac{\\partial d_{11}^{-1}}{\\partial q_2}\\frac{\\partial q_2}{\\partial\\xi_3},

        with the second row of :math:`\\Phi_1^{-1}` giving dq2/d(xi1, xi3).
        """
        return self.robot.mu_factor_terms(q[0], q[1])


@dataclass(frozen=True)
class NearSingularEvent:
    """solve_ivp event: the state within ``margin`` (relative det(Phi_2)) of the singular set; terminal."""

    linearization: AcrobotLinearization
    margin: float = SINGULAR_MARGIN
    terminal: bool = True
    direction: float = 0.0

    def __call__(self, t: float, x: Array) -> float:
        return abs(self.linearization.singularity_measure(x[:2])) - self.margin
