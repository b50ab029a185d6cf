"""The Acrobot walker of sections 2.1.1 and 2.2.

Coordinates follow (2.8): the stance leg points from the pivot along
``(sin q1, cos q1)``, the swing leg from the hip along
``(sin(q1+q2), cos(q1+q2))``; standing upright with straight legs is
``q = (0, pi)``.  Angles grow clockwise (towards +x).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from .base import Array
from .planar_chain import PlanarChain


@dataclass(frozen=True)
class AcrobotParameters:
    """Link parameters of the Acrobot (2.19) plus a hip point mass.

    Attributes
    ----------
    m1, m2 : float
        Link masses [kg] (stance, swing).
    l1, l2 : float
        Link lengths [m].
    lc1 : float
        Distance from the stance foot to the stance-leg centre of mass [m].
    lc2 : float
        Distance from the hip to the swing-leg centre of mass [m].
    I1, I2 : float
        Moments of inertia about the centres of mass [kg m^2].
    m_hip : float
        Point mass at the hip [kg].
    g : float
        Gravity [m/s^2].
    slope : float
        Ground slope [rad], positive downhill in +x.
    """

    m1: float
    m2: float
    l1: float
    l2: float
    lc1: float
    lc2: float
    I1: float
    I2: float
    m_hip: float
    g: float
    slope: float

    @property
    def thetas(self) -> tuple[float, float, float, float, float]:
        """Material parameters (2.19), with the hip mass added to the stance link's tip."""
        t1 = self.m1 * self.lc1**2 + (self.m2 + self.m_hip) * self.l1**2 + self.I1
        t2 = self.m2 * self.lc2**2 + self.I2
        t3 = self.m2 * self.l1 * self.lc2
        t4 = self.m1 * self.lc1 + (self.m2 + self.m_hip) * self.l1
        t5 = self.m2 * self.lc2
        return t1, t2, t3, t4, t5

    @property
    def total_mass(self) -> float:
        return self.m1 + self.m2 + self.m_hip


class Acrobot:
    """Swing-phase model (2.20)-(2.22) and impact map (2.36) with relabeling.

    Build it with :meth:`create` (identical legs, the config fields of
    :class:`walkctl.config.AcrobotConfig`) or from :class:`AcrobotParameters`.
    """

    n_dof = 2
    n_inputs = 1

    def __init__(self, params: AcrobotParameters):
        self.params = params
        self.theta = params.thetas
        self.chain = PlanarChain(
            angle_map=np.array([[1.0, 0.0], [1.0, 1.0]]),
            lengths=np.array([params.l1, params.l2]),
            com=np.array([params.lc1, params.lc2]),
            masses=np.array([params.m1, params.m2]),
            inertias=np.array([params.I1, params.I2]),
            joint_masses=np.array([0.0, params.m_hip, 0.0]),
            gravity=params.g,
        )
        self._sin_slope = math.sin(params.slope)
        t1, t2, t3 = self.theta[:3]
        a, b = t1 + t2, 2.0 * t3
        self._gamma_k = math.sqrt((a - b) / (a + b))
        self._gamma_gain = (t2 - t1) / math.sqrt(a * a - b * b)
        self._cos_slope = math.cos(params.slope)

    @classmethod
    def create(cls, **fields: Any) -> "Acrobot":
        """Build from the fields of :class:`walkctl.config.AcrobotConfig`."""
        from ..config import AcrobotConfig

        cfg = fields.pop("config", None) or AcrobotConfig(**fields)
        inertia = cfg.leg_inertia if cfg.leg_inertia is not None else cfg.leg_mass * cfg.leg_length**2 / 12.0
        return cls(AcrobotParameters(
            m1=cfg.leg_mass, m2=cfg.leg_mass, l1=cfg.leg_length, l2=cfg.leg_length,
            lc1=cfg.leg_com, lc2=cfg.leg_length - cfg.leg_com, I1=inertia, I2=inertia,
            m_hip=cfg.hip_mass, g=cfg.gravity, slope=cfg.slope,
        ))

    @property
    def symmetric_legs(self) -> bool:
        p = self.params
        return (p.l1 == p.l2 and p.m1 == p.m2 and p.I1 == p.I2 and math.isclose(p.lc1, p.l2 - p.lc2))

    # ---------------------------------------------------------------- (2.20)-(2.22)
    def mass_matrix(self, q: Array) -> Array:
        """D(q) of (2.20), shape (2, 2)."""
        t1, t2, t3, _, _ = self.theta
        c2 = math.cos(q[1])
        return np.array([[t1 + t2 + 2 * t3 * c2, t2 + t3 * c2], [t2 + t3 * c2, t2]])

    def coriolis_matrix(self, q: Array, qd: Array) -> Array:
        """C(q, qd) of (2.21), shape (2, 2)."""
        t3 = self.theta[2]
        s2 = math.sin(q[1])
        return np.array([[-t3 * s2 * qd[1], -t3 * s2 * (qd[0] + qd[1])], [t3 * s2 * qd[0], 0.0]])

    def gravity_vector(self, q: Array) -> Array:
        """G(q) of (2.22), shape (2,)."""
        _, _, _, t4, t5 = self.theta
        g = self.params.g
        s1, s12 = math.sin(q[0]), math.sin(q[0] + q[1])
        return np.array([-t4 * g * s1 - t5 * g * s12, -t5 * g * s12])

    def input_matrix(self) -> Array:
        """B with D qdd + C qd + G = B tau, shape (2, 1): the hip is actuated."""
        return np.array([[0.0], [1.0]])

    def acceleration(self, q: Array, qd: Array, tau: Array) -> Array:
        """qdd from (2.7) with closed-form 2x2 inversion, shape (2,)."""
        a1, a2 = self._accel(q[0], q[1], qd[0], qd[1], float(tau[0]))
        return np.array([a1, a2])

    def _accel(self, q1: float, q2: float, qd1: float, qd2: float, tau: float) -> tuple[float, float]:
        return acrobot_acceleration(self.theta, self.params.g, q1, q2, qd1, qd2, tau)

    # ------------------------------------------------------------------ kinematics
    def joint_positions(self, q: Array) -> Array:
        """Stance foot, hip and swing foot, shape (3, 2), stance foot at the origin."""
        return self.chain.joint_positions(q)

    def center_of_mass(self, q: Array) -> Array:
        """Centre of mass relative to the stance foot, shape (2,)."""
        return self.chain.center_of_mass(q)

    def energy(self, q: Array, qd: Array) -> float:
        """Kinetic plus potential energy (2.15)-(2.16) [J]."""
        qd = np.asarray(qd, dtype=float)
        return 0.5 * float(qd @ self.mass_matrix(q) @ qd) + self.chain.potential_energy(q)

    def swing_foot_position(self, q: Array) -> Array:
        p = self.params
        return np.array([p.l1 * math.sin(q[0]) + p.l2 * math.sin(q[0] + q[1]),
                         p.l1 * math.cos(q[0]) + p.l2 * math.cos(q[0] + q[1])])

    def swing_foot_height(self, q: Array) -> float:
        """Distance of the swing foot above the (sloped) ground [m]."""
        x, y = self.swing_foot_position(q)
        return float(x * self._sin_slope + y * self._cos_slope)

    def swing_foot_forward(self, q: Array) -> float:
        """Distance of the swing foot ahead of the stance foot along the ground [m]."""
        x, y = self.swing_foot_position(q)
        return float(x * self._cos_slope - y * self._sin_slope)

    def hip_height(self, q: Array) -> float:
        """Height of the hip above the ground [m]."""
        l1 = self.params.l1
        return float(l1 * (math.sin(q[0]) * self._sin_slope + math.cos(q[0]) * self._cos_slope))

    def hip_jacobian(self, q: Array) -> Array:
        """d(hip position)/dq, shape (2, 2)."""
        _, Jj = self.chain._point_jacobians(q)
        return Jj[1]

    @property
    def leg_length(self) -> float:
        return self.params.l1

    # ------------------------------------------ generalized-Acrobot interface (3.29)-(3.35)
    # The linearization, the references and the controllers see a robot only
    # through these methods, so the embedded Acrobot of the 4-link
    # (:class:`walkctl.linearization.embedding.EmbeddedAcrobot`) can stand in for it.
    def gamma(self, q2: float) -> float:
        """Continuous primitive of d12/d11, (3.23)-(3.24) with the branch fixed (`NOTES.md` item 4).

        .. math:: \\gamma(q_2) = \\frac{q_2}{2} + \\frac{\\theta_2-\\theta_1}{\\sqrt{(\\theta_1+\\theta_2)^2
                  - 4\\theta_3^2}}\\Big[\\operatorname{atan2}(k\\sin h, \\cos h) + n\\pi\\Big],
                  \\quad h = q_2/2 - n\\pi,\\ n = \\operatorname{round}(q_2/2\\pi)
        """
        n = round(q2 / (2.0 * math.pi))
        h = 0.5 * q2 - n * math.pi
        return 0.5 * q2 + self._gamma_gain * (math.atan2(self._gamma_k * math.sin(h), math.cos(h)) + n * math.pi)

    def xi_alpha_beta_terms(self, q1: Any, q2: Any, qd1: Any, qd2: Any,
                            sin: Callable[[Any], Any] = math.sin, cos: Callable[[Any], Any] = math.cos) -> tuple[Any, ...]:
        """(xi2, xi3, xi4, alpha, beta, d11), floats or jets; see :func:`xi_alpha_beta_terms`."""
        return xi_alpha_beta_terms(self.theta, self.params.g, q1, q2, qd1, qd2, sin, cos)

    def reduced_acceleration(self, q1: Any, q2: Any, qd1: Any, qd2: Any, tau: Any,
                             sin: Callable[[Any], Any] = math.sin, cos: Callable[[Any], Any] = math.cos) -> tuple[Any, Any]:
        """(qdd1, qdd2) for the hip input ``tau``, floats or jets."""
        return acrobot_acceleration(self.theta, self.params.g, q1, q2, qd1, qd2, tau, sin, cos)

    def mu_factor_terms(self, q1: Any, q2: Any, sin: Callable[[Any], Any] = math.sin,
                        cos: Callable[[Any], Any] = math.cos) -> tuple[Any, Any, Any]:
        """(psi1, psi2, psi3) of (5.46), floats or jets; see :func:`mu_factor_terms`."""
        return mu_factor_terms(self.theta, self.params.g, q1, q2, sin, cos)

    def phi_terms(self, q1: float, q2: float) -> tuple[float, float, float, float]:
        """(d11, d12, ds/dq1, ds/dq2) with s = xi3 = -G1: the entries of Phi_1 and Phi_2, (3.34)-(3.35)."""
        t1, t2, t3, t4, t5 = self.theta
        g = self.params.g
        c2, c1, c12 = math.cos(q2), math.cos(q1), math.cos(q1 + q2)
        return t1 + t2 + 2 * t3 * c2, t2 + t3 * c2, g * (t4 * c1 + t5 * c12), g * t5 * c12

    @property
    def singularity_scale(self) -> float:
        """Scale of det(Phi_2), for the relative singularity test."""
        t1, t2, t3, t4, t5 = self.theta
        return (t1 + t2 + 2 * abs(t3)) * g_scale(t4, t5, self.params.g)

    def symmetric_posture(self, step_length: float) -> tuple[Array, Array]:
        """q(0) and q(T) of a symmetric step; see :func:`walkctl.trajectories.reference_step.symmetric_posture`."""
        from ..trajectories.reference_step import symmetric_posture

        return symmetric_posture(self, step_length)

    def swing_foot_height_gradient(self, q: Array) -> Array:
        """d(swing-foot height)/dq, shape (2,)."""
        _, Jj = self.chain._point_jacobians(q)
        return self._sin_slope * Jj[-1][0] + self._cos_slope * Jj[-1][1]

    def lift_state(self, x: Array) -> Array:
        """The full state from the (q1, q2, qd1, qd2) of the generalized Acrobot: the identity here."""
        return np.asarray(x, dtype=float)

    # ---------------------------------------------------------------------- impact
    def relabel(self, q: Array, qd: Array) -> tuple[Array, Array]:
        """Swap the legs, corrected form of (2.37)-(2.38) (`NOTES.md` item 1).

        .. math::
            \\tilde q_1 = q_1 + q_2 - \\pi,\\quad \\tilde q_2 = 2\\pi - q_2,\\quad
            \\dot{\\tilde q}_1 = \\dot q_1 + \\dot q_2,\\quad \\dot{\\tilde q}_2 = -\\dot q_2
        """
        q = np.asarray(q, dtype=float)
        qd = np.asarray(qd, dtype=float)
        return (np.array([q[0] + q[1] - math.pi, 2 * math.pi - q[1]]),
                np.array([qd[0] + qd[1], -qd[1]]))

    def impact_map(self, q: Array, qd: Array) -> tuple[Array, Array]:
        """Rigid impact (2.30)-(2.36) at the swing foot, then relabeling.

        Returns ``(q_plus, qd_plus)``, each of shape (2,).  The extended inertia
        matrix is derived from the kinetic energy (`NOTES.md` item 2).
        """
        qde_plus, _ = self.chain.impact_velocities(q, qd)
        return self.relabel(q, qde_plus[:2])

    def impact_velocity_matrix(self, q: Array) -> Array:
        """Phi_Imp(q) of (2.40): qd_plus = Phi_Imp(q) qd_minus, shape (2, 2)."""
        cols = [self.impact_map(q, e)[1] for e in np.eye(2)]
        return np.column_stack(cols)


def acrobot_acceleration(theta: tuple[float, ...], g: float, q1: Any, q2: Any, qd1: Any, qd2: Any, tau: Any,
                         sin: Callable[[Any], Any] = math.sin, cos: Callable[[Any], Any] = math.cos) -> tuple[Any, Any]:
    """qdd of (2.7) with D inverted in closed form.

    Written once for floats and for :class:`~walkctl.trajectories.jets.Jet`
    arguments (pass the jet ``sin``/``cos``), so derivatives through the model
    use the very same formula.
    """
    t1, t2, t3, t4, t5 = theta
    c2, s2 = cos(q2), sin(q2)
    s1, s12 = sin(q1), sin(q1 + q2)
    d11 = t1 + t2 + 2 * t3 * c2
    d12 = t2 + t3 * c2
    h1 = -t3 * s2 * (2 * qd1 * qd2 + qd2 * qd2) - t4 * g * s1 - t5 * g * s12
    h2 = t3 * s2 * qd1 * qd1 - t5 * g * s12
    det = d11 * t2 - d12 * d12
    r1, r2 = -h1, tau - h2
    return (t2 * r1 - d12 * r2) / det, (d11 * r2 - d12 * r1) / det


def g_scale(t4: float, t5: float, g: float) -> float:
    """Magnitude of the gravity row of Phi_2, used to normalise det(Phi_2)."""
    return g * (abs(t4) + abs(t5))


def xi_alpha_beta_terms(theta: tuple[float, ...], g: float, q1: Any, q2: Any, qd1: Any, qd2: Any,
                        sin: Callable[[Any], Any] = math.sin, cos: Callable[[Any], Any] = math.cos) -> tuple[Any, ...]:
    """(xi2, xi3, xi4, alpha, beta, d11) for floats or jets (pass the jet sin/cos)."""
    t1, t2, t3, t4, t5 = theta
    c2, s2 = cos(q2), sin(q2)
    s1, c1 = sin(q1), cos(q1)
    s12, c12 = sin(q1 + q2), cos(q1 + q2)
    d11 = t1 + t2 + 2 * t3 * c2
    d12 = t2 + t3 * c2
    ds1 = g * (t4 * c1 + t5 * c12)
    ds2 = g * t5 * c12
    xi2 = d11 * qd1 + d12 * qd2
    xi3 = g * (t4 * s1 + t5 * s12)
    xi4 = ds1 * qd1 + ds2 * qd2
    det = d11 * t2 - d12 * d12
    h1 = -t3 * s2 * (2 * qd1 * qd2 + qd2 * qd2) - g * (t4 * s1 + t5 * s12)
    h2 = t3 * s2 * qd1 * qd1 - g * t5 * s12
    # D^{-1} rows applied to -h and to B = (0, 1)
    a1 = (-t2 * h1 + d12 * h2) / det
    a2 = (-d11 * h2 + d12 * h1) / det
    alpha = (ds2 * d11 - ds1 * d12) / det
    hess = -g * (t4 * s1 + t5 * s12) * qd1 * qd1 - g * t5 * s12 * (2 * qd1 * qd2 + qd2 * qd2)
    beta = hess + ds1 * a1 + ds2 * a2
    return xi2, xi3, xi4, alpha, beta, d11


def mu_factor_terms(theta: tuple[float, ...], g: float, q1: Any, q2: Any,
                    sin: Callable[[Any], Any] = math.sin, cos: Callable[[Any], Any] = math.cos) -> tuple[Any, Any, Any]:
    """(psi1, psi2, psi3) of (5.46): mu1 = xi2 psi1, mu2 = psi2, mu3 = xi2 psi3; floats or jets."""
    t1, t2, t3, t4, t5 = theta
    c2, s2 = cos(q2), sin(q2)
    c1, c12 = cos(q1), cos(q1 + q2)
    d11 = t1 + t2 + 2 * t3 * c2
    d12 = t2 + t3 * c2
    ds1 = g * (t4 * c1 + t5 * c12)
    ds2 = g * t5 * c12
    det1 = ds2 - ds1 * d12 / d11
    dinv = 2 * t3 * s2 / (d11 * d11)
    return dinv * (-ds1 / det1), 1.0 / d11, dinv / det1
