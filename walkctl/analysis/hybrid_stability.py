"""Analytic hybrid stability test of section 7.2, (7.5)-(7.10), for the extended analytical design.

Over one step the closed-loop error obeys :math:`\\bar e' = (\\tilde A + \\tilde B K)\\bar e` (5.34),
so :math:`e(T) = X^{-1}(T)\\,\\Phi(T)\\,X(0)\\,e_0` with :math:`\\Phi(T) = \\exp((\\tilde A+\\tilde BK)T)`.
(7.9) maps it through the Jacobian of the impact map in xi coordinates,
:math:`M_{7.9} = \\partial\\Delta_\\xi/\\partial\\xi\\; X^{-1}(T)\\Phi(T)X(0)`.

(7.9) assumes the impact happens at exactly t = T whatever the error.  It does
not: the guard h(q) = 0 moves the impact time by
:math:`\\delta t = -\\nabla_\\xi h\\,\\delta\\xi / (\\nabla_\\xi h\\,\\dot\\xi)`, which adds the saltation
projection :math:`S = I - \\dot\\xi\\,\\nabla_\\xi h / (\\nabla_\\xi h\\,\\dot\\xi)` before the impact:
:math:`M = \\partial\\Delta_\\xi/\\partial\\xi\\; S\\; X^{-1}(T)\\Phi(T)X(0)`.  Both are reported; the
numeric Poincaré map includes the effect, so it is the corrected matrix that must agree with it.
The test applies to a cyclic (multi-step) reference, whose end state the impact maps onto its start.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol, cast

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import expm

from ..controllers.base import Controller
from ..controllers.extended_analytical import transformation_at
from ..linearization.acrobot_xi import AcrobotLinearization
from ..robots.base import Array

if TYPE_CHECKING:
    from ..robots.base import GeneralizedAcrobot
    from ..trajectories.reference_step import ReferenceStep

#: what np.linalg.eigvals returns: a real array when every eigenvalue is real, else a complex one
Eigenvalues = NDArray[np.floating[Any]] | NDArray[np.complexfloating[Any, Any]]


class GainedController(Controller, Protocol):
    """A controller of the chain form of Chapter 5, as :func:`analytic_stability` reads it: its reference, its
    generalized Acrobot and its gains K (4,)."""

    reference: ReferenceStep
    robot: GeneralizedAcrobot
    K: Array


def impact_jacobian_xi(robot: GeneralizedAcrobot, reference: ReferenceStep, h: float = 1e-6) -> Array:
    """d xi+ / d xi- of impact and relabeling at the reference's end state, by central differences."""
    lin = AcrobotLinearization(robot)
    xT = reference.state(reference.period)
    q_guess = xT[:2]
    xi_minus = lin.xi(xT[:2], xT[2:])

    def F(xi: Array) -> Array:
        q, qd = lin.inverse(xi, q_guess)
        qp, qdp = robot.impact_map(q, qd)
        return lin.xi(qp, qdp)

    steps = h * np.maximum(1.0, np.abs(xi_minus))
    cols = [(F(xi_minus + s * e) - F(xi_minus - s * e)) / (2 * s) for s, e in zip(steps, np.eye(4))]
    return np.column_stack(cols)


def saltation_projection(robot: GeneralizedAcrobot, reference: ReferenceStep) -> Array:
    """S = I - xi' grad_xi(h) / (grad_xi(h) xi') at the reference's end (the moving impact time)."""
    lin = AcrobotLinearization(robot)
    T = reference.period
    xT = reference.state(T)
    q = xT[:2]
    grad_q = robot.swing_foot_height_gradient(q)
    dq_dxi13 = np.linalg.inv(lin.phi1(q))  # columns: d q / d xi1, d q / d xi3
    grad_xi = np.array([grad_q @ dq_dxi13[:, 0], 0.0, grad_q @ dq_dxi13[:, 1], 0.0])
    xi = reference.xi(T)
    d11 = robot.phi_terms(q[0], q[1])[0]
    xi_dot = np.array([xi[1] / d11, xi[2], xi[3], float(reference.w(T))])
    return np.eye(4) - np.outer(xi_dot, grad_xi) / (grad_xi @ xi_dot)


@dataclass(frozen=True)
class AnalyticStability:
    matrix_79: Array
    eigenvalues_79: Eigenvalues
    matrix: Array
    eigenvalues: Eigenvalues

    @property
    def spectral_radius(self) -> float:
        return float(np.max(np.abs(self.eigenvalues)))

    def as_dict(self) -> dict[str, Any]:
        return {"eigenvalues_7_9": [complex(e) for e in self.eigenvalues_79],
                "eigenvalues_with_saltation": [complex(e) for e in self.eigenvalues],
                "spectral_radius": self.spectral_radius}


def analytic_stability(controller: Controller) -> AnalyticStability:
    """The matrices of (7.9) and of (7.9) with the saltation projection, and their eigenvalues."""
    controller = cast("GainedController", controller)  # the analytic test's controllers: the chain form
    ref, robot = controller.reference, controller.robot
    T = ref.period
    X0 = transformation_at(ref, 0.0)[0]
    XT = transformation_at(ref, T)[0]
    companion = np.diag(np.ones(3), 1)
    companion[3] = controller.K
    flow = np.linalg.solve(XT, expm(companion * T) @ X0)
    J = impact_jacobian_xi(robot, ref)
    M79 = J @ flow
    M = J @ saltation_projection(robot, ref) @ flow
    return AnalyticStability(M79, np.linalg.eigvals(M79), M, np.linalg.eigvals(M))
