"""Virtual constraints y = H0 q - h_d(s) of hybrid zero dynamics, impact-invariant by construction.

One output per actuated joint, a Bézier polynomial :math:`h_d` of degree M in the normalized phase s
(:mod:`walkctl.linearization.phase`, :mod:`.bezier`); :math:`H = [H_0; c]` must be invertible, so that the
surface :math:`y = 0` is the curve

.. math::
    q(\\theta) = H^{-1}\\begin{bmatrix}h_d(s(\\theta))\\\\ \\theta\\end{bmatrix},\\qquad
    \\frac{dq}{d\\theta} = H^{-1}\\begin{bmatrix}h_d'(s)/\\Delta\\theta\\\\ 1\\end{bmatrix},\\qquad
    \\frac{d^2q}{d\\theta^2} = H^{-1}\\begin{bmatrix}h_d''(s)/\\Delta\\theta^2\\\\ 0\\end{bmatrix},

with :math:`\\Delta\\theta = \\theta^- - \\theta^+`.  Impact invariance (Westervelt et al., 2007, chapters 5-6;
Westervelt, Grizzle and Koditschek 2003) fixes the first two coefficients
from the last two: the pre-impact posture :math:`q^- = H^{-1}[\\alpha_M; \\theta^-]`, with :math:`\\theta^-`
putting the swing foot on the ground; :math:`q^+` its relabeling, :math:`\\theta^+ = c\\,q^+`; the
pre-impact velocity ray
:math:`\\omega^- = dq/d\\theta(\\theta^-) = H^{-1}[M(\\alpha_M - \\alpha_{M-1})/\\Delta\\theta; 1]`; then

.. math::
    \\alpha_0 = H_0 q^+,\\qquad
    \\alpha_1 = \\alpha_0 + \\frac{\\Delta\\theta}{M}\\,
      \\frac{H_0\\,\\Delta_{imp}(q^-)\\,\\omega^-}{c\\,\\Delta_{imp}(q^-)\\,\\omega^-},

:math:`\\Delta_{imp}` the impact's velocity map with relabeling (2.40).  The relabeling is affine,
:math:`q^+ = R q^- + r`, so :math:`H_0 q^+` is written with the robot's own relabeling rather than a matrix R.
Every pre-impact velocity along the ray then lands on the surface: :math:`y(q^+) = 0` and
:math:`\\dot y(q^+, \\dot q^+) = 0`.  The same construction in TROPIC's
``optimization/@NLP/EnforceHZDInvariance.m`` and in ``walker_cond.m`` of
``peterminh227/the-biped_5DoF_VPP_walking``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from scipy.optimize import brentq

from ..linearization.phase import PhaseVariable
from ..numerics import Array
from ..robots.base import Robot
from .bezier import bezier


@dataclass(frozen=True)
class VirtualConstraints:
    """h_d(s) for the outputs H0 q, over the phase ``phase`` from ``theta_plus`` to ``theta_minus``.

    Attributes
    ----------
    H0 : ndarray, shape (p, n)
        The controlled quantities (p = n - 1, one per actuated joint).
    phase : PhaseVariable
        theta = c q.
    alpha : ndarray, shape (p, M + 1)
        Bézier coefficients [rad].
    theta_plus, theta_minus : float
        The phase at the start and at the end of the step [rad].
    """

    H0: Array
    phase: PhaseVariable
    alpha: Array
    theta_plus: float
    theta_minus: float
    H_inv: Array = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        H = np.vstack((np.asarray(self.H0, dtype=float), self.phase.row))
        if H.shape[0] != H.shape[1]:
            raise ValueError(f"H = [H0; c] must be square: H0 has {H.shape[0] - 1} rows for {H.shape[1]} joints")
        cond = np.linalg.cond(H)
        if not np.isfinite(cond) or cond > 1e10:
            raise ValueError(f"H = [H0; c] is singular (condition number {cond:.3g}): the phase c q must not be a "
                             f"combination of the outputs H0 q")
        if self.theta_minus == self.theta_plus:
            raise ValueError("the phase must change over the step (theta_minus == theta_plus)")
        object.__setattr__(self, "H_inv", np.linalg.inv(H))

    @property
    def degree(self) -> int:
        return int(np.shape(self.alpha)[1]) - 1

    @property
    def span(self) -> float:
        """Delta theta = theta_minus - theta_plus [rad]."""
        return self.theta_minus - self.theta_plus

    def s(self, theta: float) -> float:
        """The normalized phase (theta - theta+)/(theta- - theta+)."""
        return (theta - self.theta_plus) / self.span

    def surface(self, theta: float) -> tuple[Array, Array, Array]:
        """(q, dq/dtheta, d2q/dtheta2) of the zero-dynamics surface at phase theta, each shape (n,)."""
        h, dh, ddh = bezier(self.alpha, self.s(theta), 2)
        d = self.span
        return (self.H_inv @ np.append(h, theta), self.H_inv @ np.append(dh / d, 1.0),
                self.H_inv @ np.append(ddh / (d * d), 0.0))

    def surface_batch(self, theta: Array) -> tuple[Array, Array, Array]:
        """:meth:`surface` at N phases: (q, dq/dtheta, d2q/dtheta2), each shape (N, n)."""
        theta = np.asarray(theta, dtype=float).ravel()
        h, dh, ddh = bezier(self.alpha, (theta - self.theta_plus) / self.span, 2)
        d = self.span
        ones, zeros = np.ones((1, theta.size)), np.zeros((1, theta.size))
        return ((self.H_inv @ np.vstack((h, theta[None, :]))).T, (self.H_inv @ np.vstack((dh / d, ones))).T,
                (self.H_inv @ np.vstack((ddh / (d * d), zeros))).T)

    def outputs(self, q: Array, qd: Array) -> tuple[Array, Array]:
        """(y, dy/dt), each shape (p,): the distance of the state from the surface."""
        q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
        h, dh = bezier(self.alpha, self.s(self.phase(q)), 1)
        return self.H0 @ q - h, self.H0 @ qd - dh * self.phase.rate(qd) / self.span

    def decoupling(self, robot: Robot, q: Array, qd: Array) -> tuple[Array, Array, Array]:
        """(A, b, (y, dy/dt)) with d2y/dt2 = A tau + b on the full model, A shape (p, n - 1), b shape (p,).

        .. math::
            \\ddot y = L\\ddot q - h_d''(s)\\,\\dot s^2,\\quad L = H_0 - \\frac{h_d'(s)\\,c}{\\Delta\\theta},\\quad
            \\ddot q = D^{-1}(B\\tau - h)\\ \\Rightarrow\\ A = L D^{-1} B,\\ b = -L D^{-1} h - h_d''\\dot s^2 .
        """
        q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
        s_dot = self.phase.rate(qd) / self.span
        h, dh, ddh = bezier(self.alpha, self.s(self.phase(q)), 2)
        L = self.H0 - np.outer(dh, self.phase.row) / self.span
        D = np.asarray(robot.mass_matrix(q), dtype=float)
        B = np.asarray(robot.input_matrix(), dtype=float)
        bias = np.asarray(robot.bias(q, qd), dtype=float)
        LDinv = np.linalg.solve(D.T, L.T).T
        y, y_dot = self.H0 @ q - h, self.H0 @ qd - dh * s_dot
        return LDinv @ B, -LDinv @ bias - ddh * s_dot * s_dot, np.concatenate((y, y_dot))

    # ------------------------------------------------------------ construction
    @classmethod
    def impact_invariant(cls, robot: Robot, H0: Array, phase: PhaseVariable, free: Array,
                         theta_minus_guess: float, search: float = 0.5) -> "VirtualConstraints":
        """The virtual constraints whose alpha_0, alpha_1 make the surface invariant under the impact.

        Parameters
        ----------
        robot : Robot
            The full model (its relabeling, impact map and swing-foot height).
        H0 : ndarray, shape (p, n)
        phase : PhaseVariable
        free : ndarray, shape (p, M - 1)
            alpha_2 .. alpha_M [rad]; alpha_M is the pre-impact value of H0 q.
        theta_minus_guess : float
            The phase at which the swing foot should land [rad]: the root of the swing-foot height along
            q = H^-1 [alpha_M; theta] nearest to it, within ``search`` rad, with the foot ahead of the stance foot.

        Raises
        ------
        ValueError
            H singular, or no landing root near the guess.
        """
        free = np.asarray(free, dtype=float)
        H0 = np.asarray(H0, dtype=float)
        p, n = H0.shape
        M = free.shape[1] + 1
        H = np.vstack((H0, phase.row))
        cond = np.linalg.cond(H) if H.shape[0] == H.shape[1] else math.inf
        if not np.isfinite(cond) or cond > 1e10:
            raise ValueError(f"H = [H0; c] is singular or not square (condition number {cond:.3g}): the phase c q "
                             f"must not be a combination of the outputs H0 q")
        H_inv = np.linalg.inv(H)
        a_M = free[:, -1]

        def posture(theta: float) -> Array:
            return H_inv @ np.append(a_M, theta)

        theta_m = _landing_root(robot, posture, theta_minus_guess, search)
        q_minus = posture(theta_m)
        q_plus, _ = robot.relabel(q_minus, np.zeros(n))
        theta_p = phase(q_plus)
        span = theta_m - theta_p
        omega = H_inv @ np.append(M * (free[:, -1] - free[:, -2]) / span, 1.0)
        v_plus = np.asarray(robot.impact_velocity_matrix(q_minus), dtype=float) @ omega
        rate = phase.rate(v_plus)
        if abs(rate) < 1e-12:
            raise ValueError("the impact stops the phase (c Delta omega- = 0): no impact-invariant surface")
        a0 = H0 @ q_plus
        a1 = a0 + span / M * (H0 @ v_plus) / rate
        return cls(H0, phase, np.column_stack((a0, a1, free)), float(theta_p), float(theta_m))


def _landing_root(robot: Robot, posture: Callable[[float], Array], guess: float, search: float) -> float:
    grid = np.linspace(guess - search, guess + search, 201)
    heights = np.array([robot.swing_foot_height(posture(t)) for t in grid])
    roots = []
    for a, b, ha, hb in zip(grid[:-1], grid[1:], heights[:-1], heights[1:]):
        if ha == 0.0 or ha * hb < 0.0:
            r = a if ha == 0.0 else brentq(lambda t: robot.swing_foot_height(posture(t)), a, b, xtol=1e-15,
                                            rtol=1e-15)
            if robot.swing_foot_forward(posture(r)) > 0.0:
                roots.append(r)
    if not roots:
        raise ValueError(f"the swing foot does not land with the foot ahead between theta = {grid[0]:.3f} and "
                         f"{grid[-1]:.3f} rad on the posture H^-1 [alpha_M; theta]")
    return float(min(roots, key=lambda r: abs(r - guess)))
