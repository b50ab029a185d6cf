"""Cyclic multi-step reference of section 4.2.1, registered as ``multi_step``.

The step uses w_ref = a + b t and is designed through the impact so that the
velocities after impact and relabeling equal those at the start (4.6).  With
xi3(T) - xi3(0) = Delta (= g M D for the symmetric step, (4.9)) and the
polynomials of section 4.2.1, derived again (``docs/thesis-corrections.md`` item 6):

.. math::
    \\xi_4(0) = (\\Delta - aT^2/2 - bT^3/6)/T,\\qquad
    \\begin{bmatrix}\\xi_2(T)\\\\ \\xi_4(T)\\end{bmatrix} = v_0 + N\\begin{bmatrix}a\\\\ b\\end{bmatrix},\\quad
    v_0 = \\begin{bmatrix}\\xi_2(0) + \\xi_3(0)T + \\Delta T/2\\\\ \\Delta/T\\end{bmatrix},\\quad
    N = \\begin{bmatrix}-T^3/12 & -T^4/24\\\\ T/2 & T^2/3\\end{bmatrix}.

Cyclicity :math:`(\\xi_2, \\xi_4)(0) = M (\\xi_2, \\xi_4)(T^-)` with
:math:`M = \\Phi_2(q(0))\\,\\Phi_{Imp}(q(T))\\,\\Phi_2^{-1}(q(T))` gives the linear system

.. math::
    (M N - P)\\begin{bmatrix}a\\\\ b\\end{bmatrix} = \\begin{bmatrix}\\xi_2(0)\\\\ \\Delta/T\\end{bmatrix} - M v_0,
    \\qquad P = \\begin{bmatrix}0 & 0\\\\ -T/2 & -T^2/6\\end{bmatrix},

which is (4.13)-(4.14) with the T/6 of (4.14) corrected to T/2.  xi2(0) is then
tuned by Brent's method so that the swing foot lands at t = T.

On a biped with more joints the design runs on its generalized Acrobot
(section 4.2.2).  ``cyclic_constraints: true`` gives the constraints the end
slopes of (4.27)-(4.28), the thesis's design, so that the constrained joints
stay on their constraints through the impact; ``false`` keeps the zero slopes
of (4.3), so that only the Acrobot coordinates repeat and the constraint loop
absorbs the jump of the constrained joints' rates.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

import numpy as np
from pydantic import Field

from .gait import StepDesignConfig
from .reference_step import ReferenceStep
from .tuning import Design, StepGeometry, tune_gait

if TYPE_CHECKING:
    from ..numerics import Array
    from ..robots.base import Robot


class MultiStepConfig(StepDesignConfig):
    """Cyclic multi-step reference of section 4.2.1 (4.2.2 with constraints): w_ref = a + b t."""

    kind: Literal["multi_step"] = "multi_step"
    cyclic_constraints: bool = Field(True, description="constraint end slopes from (4.27)-(4.28) (the thesis's "
                                     "design), or the zero end slopes of (4.3); no effect on a two-joint biped")


def design(geometry: StepGeometry) -> Design:
    """xi2(0) -> (qd(0), (a, b)) solving the cyclicity system of the module docstring."""
    robot, T = geometry.robot, geometry.step_time
    lin = geometry.lin
    q0, qT = geometry.postures
    x3_0, x3_T = geometry.xi3()
    delta = x3_T - x3_0
    lin.check_regular(qT)
    M = lin.phi2(q0) @ robot.impact_velocity_matrix(qT) @ np.linalg.inv(lin.phi2(qT))
    N = np.array([[-T**3 / 12, -T**4 / 24], [T / 2, T**2 / 3]])
    P = np.array([[0.0, 0.0], [-T / 2, -T**2 / 6]])
    A = M @ N - P

    def coefficients(xi2_0: float) -> tuple[float, float]:
        v0 = np.array([xi2_0 + x3_0 * T + delta * T / 2, delta / T])
        a, b = np.linalg.solve(A, np.array([xi2_0, delta / T]) - M @ v0)
        return float(a), float(b)

    def design_(xi2_0: float) -> tuple[Array, tuple[float, float]]:
        a, b = coefficients(xi2_0)
        xi4_0 = (delta - a * T**2 / 2 - b * T**3 / 6) / T
        return geometry.velocities(xi2_0, xi4_0), (a, b)

    return design_


def tune(config: MultiStepConfig, *, robot: Robot, xi2_0: float | None = None) -> ReferenceStep:
    """Tune xi2(0) (unless given) so that the cyclic step lands at T; see the module docstring."""
    return tune_gait(config, robot, design, cyclic=config.cyclic_constraints, xi2_0=xi2_0)
