"""The hybrid zero dynamics of a gait of virtual constraints, and its restricted Poincaré map.

On the surface y = 0 (:class:`~.virtual_constraints.VirtualConstraints`) the state is (theta, sigma),
sigma the angular momentum about the stance foot.  With q1 the stance leg's absolute angle and every other
coordinate relative, sigma is the momentum conjugate to the unactuated q1, :math:`\\sigma = (D\\dot q)_1`, and
no joint torque changes it (Westervelt et al., 2007, chapter 5):

.. math::
    \\sigma = I(\\theta)\\,\\dot\\theta,\\quad I(\\theta) = D_{1\\cdot}(q(\\theta))\\,\\frac{dq}{d\\theta},\\qquad
    \\dot\\sigma = \\kappa(\\theta) = -\\frac{\\partial V}{\\partial q_1}(q(\\theta)).

So :math:`\\zeta = \\sigma^2/2` obeys :math:`d\\zeta/d\\theta = I\\kappa`, and with
:math:`V_{zd}(\\theta) = -\\int_{\\theta^+}^{\\theta} I\\kappa\\,d\\tau`,
:math:`\\zeta(\\theta) = \\zeta^+ - V_{zd}(\\theta)`.
The impact maps :math:`\\sigma^- \\mapsto \\sigma^+ = \\delta\\,\\sigma^-` with
:math:`\\delta = D_{1\\cdot}(q^+)\\,\\Delta_{imp}(q^-)\\,\\omega^- / I(\\theta^-)`, so the restricted Poincaré
map
on the section :math:`\\theta = \\theta^-` is

.. math:: \\zeta^-_{k+1} = \\delta^2\\zeta^-_k - V_{zd}(\\theta^-),

with the fixed point :math:`\\zeta^* = -V_{zd}(\\theta^-)/(1 - \\delta^2)`, exponentially stable when
:math:`0 < \\delta^2 < 1` (Westervelt, Grizzle and Koditschek 2003), and a walk when the
momentum never vanishes over the step: :math:`\\delta^2\\zeta^* > \\max_{\\theta}V_{zd}(\\theta)`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..numerics import Array
from ..robots.base import Robot, over_samples
from .virtual_constraints import VirtualConstraints

#: panels of the tabulated V_zd over the step
PANELS = 64
#: the 8-point Gauss-Legendre rule on [-1, 1]: its nodes and weights
GAUSS_NODES, GAUSS_WEIGHTS = (tuple(float(v) for v in a) for a in np.polynomial.legendre.leggauss(8))


@dataclass(frozen=True)
class RestrictedMap:
    """The restricted Poincaré map zeta- -> delta^2 zeta- - V_zd(theta-) and its fixed point.

    Attributes
    ----------
    delta2 : float
        delta^2, the impact's factor on zeta [1].
    v_minus : float
        V_zd(theta-) [kg^2 m^4/s^2 per unit zeta, i.e. (kg m^2/s)^2].
    v_max : float
        The largest V_zd over the step.
    zeta_star : float
        The fixed point's zeta- (nan when delta^2 >= 1).
    """

    delta2: float
    v_minus: float
    v_max: float
    zeta_star: float

    @property
    def exists(self) -> bool:
        """A fixed point with momentum over the whole step: delta^2 zeta* > max V_zd and zeta* > 0."""
        return bool(self.delta2 < 1.0 and self.zeta_star > 0.0 and self.delta2 * self.zeta_star > self.v_max)

    @property
    def stable(self) -> bool:
        return bool(self.exists and 0.0 < self.delta2 < 1.0)

    @property
    def sigma_minus(self) -> float:
        """The fixed point's pre-impact momentum sqrt(2 zeta*) [kg m^2/s] (positive: walking forward)."""
        return math.sqrt(2.0 * self.zeta_star) if self.zeta_star > 0.0 else math.nan

    def __call__(self, zeta_minus: float) -> float:
        return self.delta2 * zeta_minus - self.v_minus


class ZeroDynamics:
    """I(theta), kappa(theta), V_zd(theta) and delta of ``constraints`` on ``robot``."""

    def __init__(self, robot: Robot, constraints: VirtualConstraints):
        if tuple(robot.actuated) != tuple(range(1, robot.n_dof)):
            raise ValueError("the zero dynamics in (theta, sigma) need every joint but the stance pivot actuated")
        self.robot = robot
        self.constraints = constraints

    def inertia(self, theta: float) -> float:
        """I(theta) = D_1.(q) dq/dtheta [kg m^2]."""
        q, dq, _ = self.constraints.surface(theta)
        return float(np.asarray(self.robot.mass_matrix(q), dtype=float)[0] @ dq)

    def kappa(self, theta: float) -> float:
        """d sigma/dt = -dV/dq1 at q(theta) [N m]."""
        q, _, _ = self.constraints.surface(theta)
        return -float(np.asarray(self.robot.gravity_vector(q), dtype=float)[0])

    def integrand(self, theta: Array) -> Array:
        """I(theta) kappa(theta) at N phases, shape (N,), in one pass of the model over the samples."""
        q, dq, _ = self.constraints.surface_batch(theta)
        G = over_samples(self.robot, "gravity_vector", q).reshape(len(q), q.shape[1])
        return np.asarray(-self._inertia(q, dq) * G[:, 0], dtype=float)

    def inertia_batch(self, theta: Array) -> Array:
        """I(theta) at N phases, shape (N,)."""
        q, dq, _ = self.constraints.surface_batch(theta)
        return self._inertia(q, dq)

    def _inertia(self, q: Array, dq: Array) -> Array:
        """D_1.(q) dq/dtheta of N surface points (q, dq), each shape (N, n)."""
        D = over_samples(self.robot, "mass_matrix", q).reshape(len(q), q.shape[1], q.shape[1])
        return np.asarray(np.einsum("ki,ki->k", D[:, 0, :], dq), dtype=float)

    def potential_batch(self, theta: Array) -> Array:
        """V_zd at N phases, shape (N,): :meth:`potential`'s rule, every node evaluated in one pass."""
        vc = self.constraints
        edges, cumulative = self._tabulated()
        theta = np.asarray(theta, dtype=float).ravel()
        u = (theta - vc.theta_plus) / (vc.theta_minus - vc.theta_plus) * PANELS
        i = np.clip(np.floor(u).astype(int), 0, PANELS - 1)
        return np.asarray(-(cumulative[i] + gauss_legendre_batch(self.integrand, edges[i], theta)), dtype=float)

    def _tabulated(self) -> tuple[Array, Array]:
        """The panels' edges and the integral of I kappa from theta+ to each edge (computed once)."""
        table = self.__dict__.get("_table")
        if table is None:
            vc = self.constraints
            edges = np.linspace(vc.theta_plus, vc.theta_minus, PANELS + 1)
            pieces = gauss_legendre_batch(self.integrand, edges[:-1], edges[1:])
            table = self.__dict__["_table"] = (edges, np.concatenate(([0.0], np.cumsum(pieces))))
        return table

    def potential(self, theta: float) -> float:
        """V_zd(theta) = -int_{theta+}^{theta} I kappa [(kg m^2/s)^2].

        Composite 8-point Gauss-Legendre on :data:`PANELS` equal panels of the step, tabulated once: a fixed
        rule gives the same value on every machine (an adaptive one chooses its nodes by rounding), and the
        integrand, polynomial in s through smooth model terms, is integrated to about 1e-14 relative (the
        full-model checks of ``tests/test_zero_dynamics.py`` agree to 1.3e-13).
        """
        return float(self.potential_batch(np.array([theta]))[0])

    def state(self, theta: float, sigma: float) -> tuple[Array, Array]:
        """(q, qd) on the surface at phase theta with momentum sigma: qd = dq/dtheta * sigma / I(theta)."""
        q, dq, _ = self.constraints.surface(theta)
        return q, dq * sigma / float(np.asarray(self.robot.mass_matrix(q), dtype=float)[0] @ dq)

    def sigma(self, theta: float, sigma_plus: float) -> float:
        """sigma at theta from sigma+ at theta+ (nan where the momentum would vanish before theta)."""
        zeta = 0.5 * sigma_plus * sigma_plus - self.potential(theta)
        return math.copysign(math.sqrt(2.0 * zeta), sigma_plus) if zeta > 0.0 else math.nan

    def delta(self) -> float:
        """sigma+/sigma- of the impact along the pre-impact ray omega- [1]."""
        vc = self.constraints
        q_minus, omega, _ = vc.surface(vc.theta_minus)
        q_plus, _ = self.robot.relabel(q_minus, np.zeros_like(q_minus))
        v_plus = np.asarray(self.robot.impact_velocity_matrix(q_minus), dtype=float) @ omega
        return float(np.asarray(self.robot.mass_matrix(q_plus), dtype=float)[0] @ v_plus) / self.inertia(vc.theta_minus)

    def fixed_point_sigma_plus(self, rmap: RestrictedMap) -> float:
        """sigma+ of the fixed point: sqrt(2 delta^2 zeta*), signed so that theta runs from theta+ to theta-
        (sigma = I theta' with theta' of the sign of theta- - theta+)."""
        vc = self.constraints
        return math.copysign(math.sqrt(2.0 * rmap.delta2 * rmap.zeta_star), self.inertia(vc.theta_plus) * vc.span)

    def restricted_map(self, samples: int = 101) -> RestrictedMap:
        """The map on theta = theta-, its fixed point, and the largest V_zd over ``samples`` phases."""
        vc = self.constraints
        values = self.potential_batch(np.linspace(vc.theta_plus, vc.theta_minus, samples))
        d2 = self.delta() ** 2
        v_minus = values[-1]
        zeta = -v_minus / (1.0 - d2) if d2 < 1.0 else math.nan
        return RestrictedMap(d2, float(v_minus), float(max(values)), float(zeta))



def gauss_legendre(f: Callable[[float], float], a: float, b: float) -> float:
    """The 8-point Gauss-Legendre rule for the integral of ``f`` over [a, b]: fixed nodes, the same on every
    machine."""
    half, mid = 0.5 * (b - a), 0.5 * (a + b)
    return half * sum(w * f(mid + half * x) for x, w in zip(GAUSS_NODES, GAUSS_WEIGHTS))


def gauss_legendre_batch(f: Callable[[Array], Array], a: Array, b: Array) -> Array:
    """:func:`gauss_legendre` over the intervals [a_k, b_k] at once, shape (K,): ``f`` takes the 8 K nodes as one
    array and returns its values there."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    half, mid = 0.5 * (b - a), 0.5 * (a + b)
    values = np.asarray(f((mid[:, None] + half[:, None] * np.array(GAUSS_NODES)[None, :]).ravel()), dtype=float)
    return np.asarray(half * (values.reshape(len(a), -1) @ np.array(GAUSS_WEIGHTS)), dtype=float)
