"""The 4-link walker (knees and hip) of sections 2.1.2, 2.2 and 3.2.

Joint order of (2.26), not along the chain (`NOTES.md`, Conventions):
``q1`` is the pivot (absolute angle of the stance shank), ``q2`` the hip,
``q3`` the stance knee and ``q4`` the swing knee.  The absolute link angles
from the stance foot are

* stance shank ``q1``, stance thigh ``q1 + q3``,
* swing thigh ``q1 + q3 + q2``, swing shank ``q1 + q3 + q2 + q4``,

and a link at angle ``a`` points along ``(sin a, cos a)`` from its proximal
joint, as in (2.8).  Standing upright with straight legs is
``q = (0, pi, 0, 0)``; with the knees locked straight (``q3 = q4 = 0``) the
model is the Acrobot of (2.20)-(2.22) with the equivalent legs.

The thesis prints only the energies (2.25)-(2.26) (`NOTES.md` item 8).  D, C
and G are derived with sympy in :mod:`walkctl.robots.four_link_codegen` and
evaluated by the generated scalar code in
:mod:`walkctl.robots._four_link_generated`; :attr:`FourLink.chain` gives the
same quantities numerically, for cross-checks and for the impact (2.30)-(2.36).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _four_link_generated as gen
from .base import Array
from .planar_chain import PlanarChain

#: link angles = ANGLE_MAP @ q, chain order (stance shank, stance thigh, swing thigh, swing shank)
ANGLE_MAP = np.array([[1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 1.0, 0.0], [1.0, 1.0, 1.0, 0.0], [1.0, 1.0, 1.0, 1.0]])

#: keyword fields of :meth:`FourLink.create` and their defaults: uniform rods
#: of 2.5 kg and 0.5 m for thigh and shank, so that a straight leg is the
#: default Acrobot leg (5 kg, 1 m, centre of mass at 0.5 m, I = m l^2/12).
#: The thesis gives no numbers (`NOTES.md`, Conventions).  ``None`` inertia
#: means a uniform rod, m l^2/12.
DEFAULT_FIELDS: dict[str, float | None] = {
    "shank_mass": 2.5, "shank_length": 0.5, "shank_com": 0.25, "shank_inertia": None,
    "thigh_mass": 2.5, "thigh_length": 0.5, "thigh_com": 0.25, "thigh_inertia": None,
    "hip_mass": 0.0, "gravity": 9.81, "slope": 0.0,
}


@dataclass(frozen=True)
class FourLinkParameters:
    """Two identical legs of a shank and a thigh, plus a hip point mass.

    Both centre-of-mass distances are measured from the lower end of the
    segment (the foot for the shank, the knee for the thigh), so one set of
    numbers describes both legs whichever of them is the stance leg.

    Attributes
    ----------
    m_shank, m_thigh : float
        Segment masses [kg].
    l_shank, l_thigh : float
        Segment lengths [m].
    c_shank : float
        Distance from the foot to the shank's centre of mass [m].
    c_thigh : float
        Distance from the knee to the thigh's centre of mass [m].
    I_shank, I_thigh : float
        Moments of inertia about the centres of mass [kg m^2].
    m_hip : float
        Point mass at the hip [kg].
    g : float
        Gravity [m/s^2].
    slope : float
        Ground slope [rad], positive downhill in +x.
    """

    m_shank: float
    m_thigh: float
    l_shank: float
    l_thigh: float
    c_shank: float
    c_thigh: float
    I_shank: float
    I_thigh: float
    m_hip: float
    g: float
    slope: float

    @property
    def links(self) -> tuple[tuple[float, float, float, float], ...]:
        """(mass, length, centre of mass from the proximal joint, inertia) per chain link.

        The chain runs stance foot -> hip -> swing foot, so on the swing side
        the proximal joint is the upper end: the swing thigh's centre of mass
        is ``l_thigh - c_thigh`` from the hip and the swing shank's
        ``l_shank - c_shank`` from the swing knee.
        """
        return (
            (self.m_shank, self.l_shank, self.c_shank, self.I_shank),
            (self.m_thigh, self.l_thigh, self.c_thigh, self.I_thigh),
            (self.m_thigh, self.l_thigh, self.l_thigh - self.c_thigh, self.I_thigh),
            (self.m_shank, self.l_shank, self.l_shank - self.c_shank, self.I_shank),
        )

    @property
    def p(self) -> tuple[float, ...]:
        """Flat parameter tuple of the generated code, order ``_four_link_generated.PARAMETER_NAMES``."""
        return tuple(float(v) for link in self.links for v in link) + (float(self.m_hip), float(self.g))

    @property
    def total_mass(self) -> float:
        return 2.0 * (self.m_shank + self.m_thigh) + self.m_hip


class FourLink:
    """Swing-phase model (2.7) of the 4-link, impact (2.30)-(2.36) with relabeling (2.41)-(2.42).

    Build it with :meth:`create` (keyword fields, see :data:`DEFAULT_FIELDS`)
    or from :class:`FourLinkParameters`.  ``tau = (tau_hip, tau_stance_knee,
    tau_swing_knee)`` acts on ``(q2, q3, q4)``; the pivot ``q1`` is not actuated.
    """

    n_dof = 4
    n_inputs = 3

    def __init__(self, params: FourLinkParameters):
        self.params = params
        self.p = params.p
        links = np.array(params.links)
        self.chain = PlanarChain(
            angle_map=ANGLE_MAP.copy(),
            lengths=links[:, 1].copy(),
            com=links[:, 2].copy(),
            masses=links[:, 0].copy(),
            inertias=links[:, 3].copy(),
            # joints: stance foot, stance knee, hip, swing knee, swing foot
            joint_masses=np.array([0.0, 0.0, params.m_hip, 0.0, 0.0]),
            gravity=params.g,
        )
        self._lengths = tuple(float(v) for v in links[:, 1])
        self._sin_slope = math.sin(params.slope)
        self._cos_slope = math.cos(params.slope)
        self._B = np.vstack((np.zeros((1, 3)), np.eye(3)))

    @classmethod
    def create(cls, config: Any = None, **fields_: Any) -> FourLink:
        """Build from keyword fields (names and defaults in :data:`DEFAULT_FIELDS`).

        ``config`` may be any object with those attributes (a future config
        model); its values are used, with ``fields_`` overriding them.
        """
        unknown = set(fields_) - set(DEFAULT_FIELDS)
        if unknown:
            raise TypeError(f"unknown 4-link field(s): {', '.join(sorted(unknown))}")
        values = dict(DEFAULT_FIELDS)
        if config is not None:
            values.update({k: getattr(config, k) for k in DEFAULT_FIELDS if hasattr(config, k)})
        values.update(fields_)
        for seg in ("shank", "thigh"):
            if values[f"{seg}_inertia"] is None:
                values[f"{seg}_inertia"] = values[f"{seg}_mass"] * values[f"{seg}_length"] ** 2 / 12.0
            if not 0.0 <= values[f"{seg}_com"] <= values[f"{seg}_length"]:
                raise ValueError(f"{seg}_com ({values[f'{seg}_com']}) must lie on the {seg}")
        return cls(FourLinkParameters(
            m_shank=values["shank_mass"], m_thigh=values["thigh_mass"],
            l_shank=values["shank_length"], l_thigh=values["thigh_length"],
            c_shank=values["shank_com"], c_thigh=values["thigh_com"],
            I_shank=values["shank_inertia"], I_thigh=values["thigh_inertia"],
            m_hip=values["hip_mass"], g=values["gravity"], slope=values["slope"],
        ))

    @property
    def symmetric_legs(self) -> bool:
        """Whether the two legs are physically identical (they swap roles at every impact)."""
        (m0, l0, c0, i0), (m1, l1, c1, i1), (m2, l2, c2, i2), (m3, l3, c3, i3) = self.params.links
        return (m0 == m3 and l0 == l3 and i0 == i3 and math.isclose(c0, l3 - c3)
                and m1 == m2 and l1 == l2 and i1 == i2 and math.isclose(c1, l2 - c2))

    @property
    def total_mass(self) -> float:
        return self.params.total_mass

    # ------------------------------------------------------- (2.7) from (2.25)-(2.26)
    def mass_matrix(self, q: Array) -> Array:
        """D(q), the Hessian of the kinetic energy (2.25) in qd, shape (4, 4)."""
        d00, d01, d02, d03, d11, d12, d13, d22, d23, d33 = gen.mass_matrix_terms(self.p, *_floats(q))
        return np.array([[d00, d01, d02, d03], [d01, d11, d12, d13], [d02, d12, d22, d23], [d03, d13, d23, d33]])

    def coriolis_matrix(self, q: Array, qd: Array) -> Array:
        """C(q, qd) from the Christoffel symbols of D (so Ddot - 2C is skew), shape (4, 4)."""
        return np.array(gen.coriolis_terms(self.p, *_floats(q), *_floats(qd)), dtype=float).reshape(4, 4)

    def gravity_vector(self, q: Array) -> Array:
        """G(q) = dV/dq of the potential (2.26), shape (4,)."""
        return np.array(gen.gravity_terms(self.p, *_floats(q)))

    def bias(self, q: Array, qd: Array) -> Array:
        """h(q, qd) = C(q, qd) qd + G(q), shape (4,)."""
        return np.array(gen.bias_terms(self.p, *_floats(q), *_floats(qd)))

    def input_matrix(self) -> Array:
        """B with D qdd + C qd + G = B tau, shape (4, 3): hip, stance knee, swing knee."""
        return self._B.copy()

    def acceleration(self, q: Array, qd: Array, tau: Array) -> Array:
        """qdd from (2.7), shape (4,)."""
        d00, d01, d02, d03, d11, d12, d13, d22, d23, d33, h0, h1, h2, h3 = gen.dynamics_terms(
            self.p, *_floats(q), *_floats(qd))
        t1, t2, t3 = _floats(tau)
        return np.array(spd_solve4((d00, d01, d02, d03, d11, d12, d13, d22, d23, d33),
                                   (-h0, t1 - h1, t2 - h2, t3 - h3)))

    def dynamics_terms(self, q: Array, qd: Array) -> tuple[float, ...]:
        """The 10 upper-triangle entries of D and the 4 of h = C qd + G, one generated pass (floats)."""
        return gen.dynamics_terms(self.p, *_floats(q), *_floats(qd))

    def energy(self, q: Array, qd: Array) -> float:
        """Kinetic plus potential energy (2.25)-(2.26) [J]."""
        qd = np.asarray(qd, dtype=float)
        return 0.5 * float(qd @ self.mass_matrix(q) @ qd) + self.chain.potential_energy(q)

    # ------------------------------------------------------------------ kinematics
    def joint_positions(self, q: Array) -> Array:
        """Stance foot, stance knee, hip, swing knee, swing foot, shape (5, 2), stance foot at the origin."""
        return self.chain.joint_positions(q)

    def center_of_mass(self, q: Array) -> Array:
        """Centre of mass relative to the stance foot, shape (2,)."""
        return self.chain.center_of_mass(q)

    def _joint(self, q: Array, index: int) -> tuple[float, float]:
        # closed form, cheaper than the chain for the guard functions
        q1, q2, q3, q4 = _floats(q)
        angles = (q1, q1 + q3, q1 + q3 + q2, q1 + q3 + q2 + q4)
        x = y = 0.0
        for length, a in zip(self._lengths[:index], angles):
            x += length * math.sin(a)
            y += length * math.cos(a)
        return x, y

    def _height(self, xy: tuple[float, float]) -> float:
        return xy[0] * self._sin_slope + xy[1] * self._cos_slope

    def swing_foot_position(self, q: Array) -> Array:
        """Swing foot relative to the stance foot, shape (2,)."""
        return np.array(self._joint(q, 4))

    def swing_foot_height(self, q: Array) -> float:
        """Distance of the swing foot above the (sloped) ground [m]."""
        return self._height(self._joint(q, 4))

    def swing_foot_forward(self, q: Array) -> float:
        """Distance of the swing foot ahead of the stance foot along the ground [m]."""
        x, y = self._joint(q, 4)
        return x * self._cos_slope - y * self._sin_slope

    def swing_knee_height(self, q: Array) -> float:
        """Distance of the swing knee above the (sloped) ground [m]."""
        return self._height(self._joint(q, 3))

    def hip_height(self, q: Array) -> float:
        """Height of the hip above the (sloped) ground [m]."""
        return self._height(self._joint(q, 2))

    def hip_jacobian(self, q: Array) -> Array:
        """d(hip position)/dq, shape (2, 4)."""
        _, Jj = self.chain._point_jacobians(q)
        return Jj[2]

    def swing_foot_height_gradient(self, q: Array) -> Array:
        """d(swing-foot height)/dq, shape (4,)."""
        _, Jj = self.chain._point_jacobians(q)
        return self._sin_slope * Jj[-1][0] + self._cos_slope * Jj[-1][1]

    @property
    def leg_length(self) -> float:
        """Length of a straight leg, l_shank + l_thigh [m]."""
        return self.params.l_shank + self.params.l_thigh

    # ---------------------------------------------------------------------- impact
    def relabel(self, q: Array, qd: Array) -> tuple[Array, Array]:
        """Swap the legs, corrected form of (2.41)-(2.42) (`NOTES.md` item 1).

        The new chain runs from the old swing foot back to the old stance foot,
        so each link keeps its place but is traversed the other way (angle + pi):

        .. math::
            \\tilde q_1 = q_1 + q_2 + q_3 + q_4 - \\pi,\\quad \\tilde q_2 = 2\\pi - q_2,\\quad
            \\tilde q_3 = -q_4,\\quad \\tilde q_4 = -q_3,

            \\dot{\\tilde q}_1 = \\dot q_1 + \\dot q_2 + \\dot q_3 + \\dot q_4,\\quad
            \\dot{\\tilde q}_2 = -\\dot q_2,\\quad \\dot{\\tilde q}_3 = -\\dot q_4,\\quad
            \\dot{\\tilde q}_4 = -\\dot q_3.

        (2.41)-(2.42) print the first components with the opposite sign.
        """
        q1, q2, q3, q4 = _floats(q)
        w1, w2, w3, w4 = _floats(qd)
        return (np.array([q1 + q2 + q3 + q4 - math.pi, 2 * math.pi - q2, -q4, -q3]),
                np.array([w1 + w2 + w3 + w4, -w2, -w4, -w3]))

    def impact_map(self, q: Array, qd: Array) -> tuple[Array, Array]:
        """Rigid impact (2.30)-(2.36) at the swing foot, then relabeling.

        Returns ``(q_plus, qd_plus)``, each of shape (4,).  The extended inertia
        matrix is derived from the kinetic energy with a free base (`NOTES.md` item 2).
        """
        qde_plus, _ = self.chain.impact_velocities(q, qd)
        return self.relabel(q, qde_plus[:4])

    def impact_velocity_matrix(self, q: Array) -> Array:
        """Phi_Imp(q), the 4-link analogue of (2.40): qd_plus = Phi_Imp(q) qd_minus, shape (4, 4)."""
        cols = [self.impact_map(q, e)[1] for e in np.eye(4)]
        return np.column_stack(cols)

    # ------------------------------------------------------ embedded Acrobot, section 3.2
    def embedded_terms(self, q1: Any, q2: Any, qd1: Any, qd2: Any,
                       f3: Any, df3: Any, ddf3: Any, f4: Any, df4: Any, ddf4: Any,
                       sin: Callable[[Any], Any] = math.sin, cos: Callable[[Any], Any] = math.cos) -> tuple[Any, ...]:
        """Terms of the embedded generalized Acrobot (3.36)-(3.47), floats or jets.

        With the knees on the constraint ``q3 = phi3(q2)``, ``q4 = phi4(q2)``
        (``f, df, ddf`` = phi, phi', phi'' at ``q2``), ``Psi = (q1, q2, phi3, phi4)``
        and ``J = dPsi/d(q1, q2)``, shape (4, 2), returns
        ``(d11, d12, d22, dd11, h1, h2, s, ds1, ds2, hess)``:

        * ``Dbar = J^T D(Psi) J`` (3.41) and ``dd11 = d(dbar11)/dq2`` along the constraint;
        * ``hbar = J^T (C qd + G + D (0, 0, phi3'' qd2^2, phi4'' qd2^2))`` at
          ``qd = J qbar_dot``, the corrected (3.42)-(3.43), so that
          ``Dbar qbar'' + hbar = (0, tau2 + phi3' tau3 + phi4' tau4)``;
        * ``s = xi3 = -G1(Psi)`` (`NOTES.md` item 3), ``ds1, ds2`` its total
          derivatives and ``hess = qbar_dot^T d2s/dqbar2 qbar_dot``, the
          corrected (3.45)-(3.46), so ``xi4 = ds1 qd1 + ds2 qd2`` and
          ``xi4' = hess + ds1 qdd1 + ds2 qdd2``.
        """
        return gen.embedded_terms(self.p, q1, q2, qd1, qd2, f3, df3, ddf3, f4, df4, ddf4, sin, cos)


def spd_solve4(d: tuple[float, ...], b: tuple[float, ...]) -> tuple[float, float, float, float]:
    """Solve D x = b for a symmetric positive definite 4x4 D (upper triangle ``d``, row-major) by Cholesky.

    Scalar code: about 3 times faster than building an array for ``numpy.linalg.solve`` at this size.
    """
    d00, d01, d02, d03, d11, d12, d13, d22, d23, d33 = d
    l00 = math.sqrt(d00)
    l10, l20, l30 = d01 / l00, d02 / l00, d03 / l00
    l11 = math.sqrt(d11 - l10 * l10)
    l21, l31 = (d12 - l20 * l10) / l11, (d13 - l30 * l10) / l11
    l22 = math.sqrt(d22 - l20 * l20 - l21 * l21)
    l32 = (d23 - l30 * l20 - l31 * l21) / l22
    l33 = math.sqrt(d33 - l30 * l30 - l31 * l31 - l32 * l32)
    y0 = b[0] / l00
    y1 = (b[1] - l10 * y0) / l11
    y2 = (b[2] - l20 * y0 - l21 * y1) / l22
    y3 = (b[3] - l30 * y0 - l31 * y1 - l32 * y2) / l33
    x3 = y3 / l33
    x2 = (y2 - l32 * x3) / l22
    x1 = (y1 - l21 * x2 - l31 * x3) / l11
    x0 = (y0 - l10 * x1 - l20 * x2 - l30 * x3) / l00
    return x0, x1, x2, x3


def _floats(v: Any) -> list[float]:
    # plain floats: the generated scalar code is several times slower on numpy scalars
    return v.tolist() if isinstance(v, np.ndarray) else [float(x) for x in v]

