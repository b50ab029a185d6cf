r"""Numeric check of the involutivity argument of section 3.1.1.

With x = (q1, qd1, q2, qd2) and the Acrobot in the form (3.1), (3.5), this
builds f and g symbolically (sympy, with the robot's numbers substituted),
forms the brackets, and evaluates at sample states:

* rank of Delta_1 = span{g, ad_f g} (should be 2);
* the residual of [g, ad_f g] outside Delta_1 (should vanish: Delta_1 is
  involutive) and its coefficient on g against (3.8).  Symbolically the
  coefficient is :math:`-2\theta_3\sin x_3(\theta_1+\theta_3\cos x_3)(\theta_2+\theta_3\cos x_3)
  /(\theta_1\theta_2-\theta_3^2\cos^2 x_3)^2`: (3.8) prints it with a plus sign.  The
  sign does not depend on the bracket convention, and it does not matter for
  the argument (any multiple of g lies in Delta_1);
* the residuals of [g, ad_f^2 g] and [ad_f g, ad_f^2 g] outside Delta_2 (nonzero:
  Delta_2 is not involutive, so the Acrobot is not fully linearizable);
* L_g sigma = L_g L_f sigma = 0 and L_g L_f^2 sigma = alpha: sigma has relative
  degree 3, and alpha matches :class:`AcrobotLinearization`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..robots.acrobot import AcrobotParameters
from ..robots.base import Robot
from .acrobot_xi import AcrobotLinearization
from .embedding import EmbeddedAcrobot


@dataclass(frozen=True)
class InvolutivityReport:
    """Worst values over the sample states."""

    samples: int
    delta1_min_singular_value: float
    bracket_residual_delta1: float
    coefficient_38_error: float
    bracket_residual_delta2: float
    lie_g_sigma: float
    lie_g_lf_sigma: float
    alpha_error: float

    @property
    def delta1_involutive(self) -> bool:
        return self.bracket_residual_delta1 < 1e-9

    @property
    def delta2_involutive(self) -> bool:
        return self.bracket_residual_delta2 < 1e-9

    def lines(self) -> list[str]:
        return [
            f"sample states: {self.samples}",
            f"rank Delta_1 = span(g, ad_f g): smallest singular value {self.delta1_min_singular_value:.3e} (rank 2)",
            f"[g, ad_f g] outside Delta_1 (relative): {self.bracket_residual_delta1:.3e} -> "
            f"Delta_1 {'involutive' if self.delta1_involutive else 'NOT involutive'}",
            f"[g, ad_f g] against (3.8) with its sign corrected: max relative error {self.coefficient_38_error:.3e}",
            f"[g, ad_f^2 g], [ad_f g, ad_f^2 g] outside Delta_2 (relative, worst): {self.bracket_residual_delta2:.3e} -> "
            f"Delta_2 {'involutive' if self.delta2_involutive else 'not involutive (no full linearization)'}",
            f"L_g sigma = {self.lie_g_sigma:.3e}, L_g L_f sigma = {self.lie_g_lf_sigma:.3e} (relative degree 3)",
            f"L_g L_f^2 sigma against alpha(q): max relative error {self.alpha_error:.3e}",
        ]


def _fields(robot: Robot):
    params = AcrobotParameters.from_robot(robot)
    t1, t2, t3, t4, t5 = params.thetas
    g0 = params.g
    x1, x2, x3, x4 = x = sp.symbols("x1:5")
    c2 = sp.cos(x3)
    D = sp.Matrix([[t1 + t2 + 2 * t3 * c2, t2 + t3 * c2], [t2 + t3 * c2, t2]])
    C = sp.Matrix([[-t3 * sp.sin(x3) * x4, -t3 * sp.sin(x3) * (x2 + x4)], [t3 * sp.sin(x3) * x2, 0]])
    G = sp.Matrix([-t4 * g0 * sp.sin(x1) - t5 * g0 * sp.sin(x1 + x3), -t5 * g0 * sp.sin(x1 + x3)])
    Dinv = D.inv()
    acc = -Dinv * (C * sp.Matrix([x2, x4]) + G)
    bcol = Dinv * sp.Matrix([0, 1])
    f = sp.Matrix([x2, acc[0], x4, acc[1]])
    g = sp.Matrix([0, bcol[0], 0, bcol[1]])
    X = sp.Matrix(x)
    bracket = lambda a, b: b.jacobian(X) * a - a.jacobian(X) * b  # noqa: E731  [a, b]
    adfg = bracket(f, g)
    adf2g = bracket(f, adfg)
    gb1 = bracket(g, adfg)
    gb2 = bracket(g, adf2g)
    gb3 = bracket(adfg, adf2g)
    sigma = D[0, 0] * x2 + D[0, 1] * x4
    lf = lambda h: (sp.Matrix([h]).jacobian(X) * f)[0]  # noqa: E731
    lg = lambda h: (sp.Matrix([h]).jacobian(X) * g)[0]  # noqa: E731
    lf_sigma = lf(sigma)
    exprs = [g, adfg, adf2g, gb1, gb2, gb3, sp.Matrix([lg(sigma), lg(lf_sigma), lg(lf(lf_sigma))])]
    return sp.lambdify(x, exprs, "numpy")


def check_involutivity(robot: Robot, samples: int = 20, seed: int = 0) -> InvolutivityReport:
    """Evaluate the brackets at ``samples`` random states near the walking posture of a two-joint biped.

    f and g are built from the closed forms (2.20)-(2.22) with the table's numbers
    (:class:`~walkctl.robots.acrobot.AcrobotParameters`); alpha from the generated model.
    """
    from ..robots.postures import symmetric_posture

    fn = _fields(robot)
    step = 0.5 * robot.leg_length
    lin = AcrobotLinearization(EmbeddedAcrobot(robot, (), symmetric_posture(robot, step), step))
    t1, t2, t3 = AcrobotParameters.from_robot(robot).thetas[:3]
    rng = np.random.default_rng(seed)
    worst = dict(sv=np.inf, r1=0.0, c38=0.0, r2=0.0, lg=0.0, lglf=0.0, alpha=0.0)
    for _ in range(samples):
        q1, q2 = rng.uniform(-0.4, 0.4), np.pi + rng.uniform(-0.6, 0.6)
        qd1, qd2 = rng.uniform(-2, 2), rng.uniform(-3, 3)
        g, adfg, adf2g, gb1, gb2, gb3, lies = (np.asarray(a, dtype=float).ravel() for a in fn(q1, qd1, q2, qd2))
        D1 = np.column_stack((g, adfg))
        D2 = np.column_stack((g, adfg, adf2g))
        worst["sv"] = min(worst["sv"], np.linalg.svd(D1, compute_uv=False)[-1] / np.linalg.norm(D1))
        coef, *_ = np.linalg.lstsq(D1, gb1, rcond=None)
        worst["r1"] = max(worst["r1"], float(np.linalg.norm(D1 @ coef - gb1)) / max(float(np.linalg.norm(gb1)), 1e-300))
        c = np.cos(q2)
        c38 = -2 * t3 * np.sin(q2) * (t1 + t3 * c) * (t2 + t3 * c) / (t1 * t2 - t3**2 * c**2) ** 2  # (3.8), sign fixed
        err38 = float(np.linalg.norm(gb1 - c38 * g)) / max(float(np.linalg.norm(gb1)), 1e-300)
        worst["c38"] = max(worst["c38"], err38)
        for gb in (gb2, gb3):
            coef2, *_ = np.linalg.lstsq(D2, gb, rcond=None)
            worst["r2"] = max(worst["r2"], float(np.linalg.norm(D2 @ coef2 - gb)) / max(float(np.linalg.norm(gb)), 1e-300))
        alpha, _ = lin.alpha_beta(np.array([q1, q2]), np.array([qd1, qd2]))
        worst["lg"] = max(worst["lg"], abs(lies[0]))
        worst["lglf"] = max(worst["lglf"], abs(lies[1]))
        worst["alpha"] = max(worst["alpha"], abs(lies[2] - alpha) / abs(alpha))
    return InvolutivityReport(samples, worst["sv"], worst["r1"], worst["c38"], worst["r2"], worst["lg"],
                              worst["lglf"], worst["alpha"])
