"""The closed forms of the Acrobot walker, sections 2.1.1 and 3.1: (2.19)-(2.22), (3.24), (3.29)-(3.35).

The model that walkctl simulates is the table-built
:class:`~walkctl.robots.planar_biped.PlanarBiped` (``configs/robots/acrobot.yaml``);
these hand-derived formulas of the thesis are an independent reference for it
(the tests compare the two to 1e-12) and give the material parameters theta
that section 3.1.1's bracket (3.8) is written in.

Coordinates follow (2.8): the stance leg points from the pivot along
``(sin q1, cos q1)``, the swing leg from the hip along
``(sin(q1+q2), cos(q1+q2))``; standing upright with straight legs is
``q = (0, pi)``.  Angles grow clockwise (towards +x).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

from ..numerics import Array
from ..numerics.jets import RealT, Trig

if TYPE_CHECKING:
    from .base import Robot
    from .planar_biped import PlanarBiped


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

    @classmethod
    def from_robot(cls, robot: Robot) -> "AcrobotParameters":
        """The parameters of a two-joint :class:`~walkctl.robots.planar_biped.PlanarBiped`.

        Raises
        ------
        ValueError
            If the robot is not a two-segment biped.
        """
        topo = cast("PlanarBiped", robot).topology  # a robot with a segment table (else AttributeError)
        if topo.n != 2:
            raise ValueError(f"the Acrobot's closed forms need a two-joint biped, not {topo.n} joints")
        a, b = topo.segments
        hip = sum(m for j, m in topo.point_masses if topo.points[j][0] == robot.joint_names[1])
        return cls(m1=a.mass, m2=b.mass, l1=a.length, l2=b.length, lc1=a.com, lc2=b.com, I1=a.inertia,
                   I2=b.inertia, m_hip=hip, g=robot.gravity, slope=robot.slope)


def closed_form_gamma(theta: tuple[float, ...], q2: float) -> float:
    """Continuous primitive of d12/d11 in closed form, (3.23)-(3.24) with the branch fixed
    (``docs/thesis-corrections.md`` item 4); gamma(0) = 0.

    .. math:: \\gamma(q_2) = \\frac{q_2}{2} + \\frac{\\theta_2-\\theta_1}{\\sqrt{(\\theta_1+\\theta_2)^2
              - 4\\theta_3^2}}\\Big[\\operatorname{atan2}(k\\sin h, \\cos h) + n\\pi\\Big],
              \\quad h = q_2/2 - n\\pi,\\ n = \\operatorname{round}(q_2/2\\pi),\\ k = \\sqrt{(a-b)/(a+b)}

    with a = theta1 + theta2, b = 2 theta3.
    """
    t1, t2, t3 = theta[:3]
    a, b = t1 + t2, 2.0 * t3
    k = math.sqrt((a - b) / (a + b))
    gain = (t2 - t1) / math.sqrt(a * a - b * b)
    n = round(q2 / (2.0 * math.pi))
    h = 0.5 * q2 - n * math.pi
    return 0.5 * q2 + gain * (math.atan2(k * math.sin(h), math.cos(h)) + n * math.pi)


def closed_form_matrices(theta: tuple[float, ...], g: float, q: Array, qd: Array) -> tuple[Array, Array, Array]:
    """D (2.20), C (2.21) and G (2.22) of the Acrobot, as numpy arrays."""
    import numpy as np

    t1, t2, t3, t4, t5 = theta
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    s1, s12 = math.sin(q[0]), math.sin(q[0] + q[1])
    D = np.array([[t1 + t2 + 2 * t3 * c2, t2 + t3 * c2], [t2 + t3 * c2, t2]])
    C = np.array([[-t3 * s2 * qd[1], -t3 * s2 * (qd[0] + qd[1])], [t3 * s2 * qd[0], 0.0]])
    G = np.array([-t4 * g * s1 - t5 * g * s12, -t5 * g * s12])
    return D, C, G


def acrobot_acceleration(theta: tuple[float, ...], g: float, q1: RealT, q2: RealT, qd1: RealT, qd2: RealT, tau: RealT,
                         sin: Trig = math.sin, cos: Trig = math.cos) -> tuple[RealT, RealT]:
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


def xi_alpha_beta_terms(theta: tuple[float, ...], g: float, q1: RealT, q2: RealT, qd1: RealT, qd2: RealT,
                        sin: Trig = math.sin, cos: Trig = math.cos) -> tuple[RealT, ...]:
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


def mu_factor_terms(theta: tuple[float, ...], g: float, q1: RealT, q2: RealT,
                    sin: Trig = math.sin, cos: Trig = math.cos) -> tuple[RealT, RealT, RealT]:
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
