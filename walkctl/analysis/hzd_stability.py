"""The one-dimensional stability test of an HZD gait beside the full-order Poincaré map.

On the zero-dynamics surface the restricted Poincaré map is :math:`\\zeta^-_{k+1} = \\delta^2\\zeta^-_k -
V_{zd}(\\theta^-)` (:mod:`walkctl.trajectories.zero_dynamics`; Westervelt, Grizzle and Koditschek 2003,
Theorem 2): its fixed point :math:`\\zeta^*` and its slope :math:`\\delta^2` decide the gait's stability when the
outputs converge fast enough.  The full-order map of the closed loop (:mod:`.poincare`) must agree: at its fixed
point the state lies on the surface with the momentum about the stance foot
:math:`\\sigma = (D\\dot q)_1` of the restricted orbit, and one of its eigenvalues tends to :math:`\\delta^2` as the
outputs' time scale epsilon shrinks (the others, of the outputs' decay over a step, tend to 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..numerics import Array, Description
from ..trajectories.hzd_gait import HZDGait


@dataclass(frozen=True)
class RestrictedCheck:
    """The restricted map's verdict and its agreement with the full-order map's fixed point and eigenvalues.

    Attributes
    ----------
    delta2, zeta_star : float
        The restricted map's slope [1] and fixed point [(kg m^2/s)^2].
    stable : bool
        The restricted map's verdict: a fixed point with momentum over the whole step and 0 < delta^2 < 1.
    sigma_restricted, sigma_full : float
        The momentum about the stance foot at the full map's fixed point, from the restricted orbit at that state's
        phase and from the state itself [kg m^2/s].
    output_norm : float
        max(|y|, |dy/dt|) at the full map's fixed point: its distance from the surface [rad, rad/s].
    nearest, dominant : complex
        The full map's eigenvalue nearest delta^2, and the one of largest modulus.
    """

    delta2: float
    zeta_star: float
    stable: bool
    sigma_restricted: float
    sigma_full: float
    output_norm: float
    nearest: complex
    dominant: complex

    @property
    def sigma_relative(self) -> float:
        """|sigma_full - sigma_restricted| / |sigma_restricted|."""
        return abs(self.sigma_full - self.sigma_restricted) / abs(self.sigma_restricted)

    @property
    def eigenvalue_gap(self) -> float:
        """|lambda_nearest - delta^2|."""
        return abs(self.nearest - self.delta2)

    def summary(self) -> str:
        return (f"restricted map: delta^2 = {self.delta2:.6g}, zeta* = {self.zeta_star:.6g} (kg m^2/s)^2 -> "
                f"{'STABLE' if self.stable else 'UNSTABLE'}; at the full map's fixed point sigma = "
                f"{self.sigma_full:.8g} kg m^2/s against {self.sigma_restricted:.8g} on the restricted orbit "
                f"({self.sigma_relative:.2e} relative, max(|y|, |dy/dt|) = {self.output_norm:.2e}); the full map's "
                f"eigenvalue nearest delta^2 is {_fmt(self.nearest)} ({self.eigenvalue_gap:.3g} from it), its dominant "
                f"{_fmt(self.dominant)}")

    def as_dict(self) -> Description:
        return {"delta2": self.delta2, "zeta_star": self.zeta_star, "stable": self.stable,
                "sigma_restricted": self.sigma_restricted, "sigma_full": self.sigma_full,
                "sigma_relative": self.sigma_relative, "output_norm": self.output_norm,
                "nearest_eigenvalue": [self.nearest.real, self.nearest.imag],
                "dominant_eigenvalue": [self.dominant.real, self.dominant.imag],
                "eigenvalue_gap": self.eigenvalue_gap}


def _fmt(z: complex) -> str:
    return f"{z.real:.6g}" if abs(z.imag) < 1e-12 else f"{z.real:.6g}{z.imag:+.6g}j"


def restricted_check(gait: HZDGait, state: Array, eigenvalues: Array) -> RestrictedCheck:
    """Compare the gait's restricted map with the full map's fixed point ``state`` (q, qd) (2 n,) and its
    ``eigenvalues``.

    The restricted momentum at the state's phase theta = c q is :math:`\\sigma(\\theta)` of the orbit from
    :math:`\\sigma^+ = \\delta\\sqrt{2\\zeta^*}` (:meth:`~walkctl.trajectories.zero_dynamics.ZeroDynamics.sigma`).
    """
    robot, vc, rmap = gait.robot, gait.constraints, gait.rmap
    n = robot.n_dof
    q, qd = np.asarray(state[:n], dtype=float), np.asarray(state[n:2 * n], dtype=float)
    zd = gait.zero_dynamics
    sigma_plus = zd.fixed_point_sigma_plus(rmap)
    theta = min(max(vc.phase(q), min(vc.theta_plus, vc.theta_minus)), max(vc.theta_plus, vc.theta_minus))
    sigma_r = zd.sigma(theta, sigma_plus)
    sigma_f = float(np.asarray(robot.mass_matrix(q), dtype=float)[0] @ qd)
    y, y_dot = vc.outputs(q, qd)
    eig = np.asarray(eigenvalues, dtype=complex)
    nearest = complex(eig[np.argmin(np.abs(eig - rmap.delta2))]) if eig.size else complex(math.nan)
    dominant = complex(eig[np.argmax(np.abs(eig))]) if eig.size else complex(math.nan)
    return RestrictedCheck(rmap.delta2, rmap.zeta_star, rmap.stable, float(sigma_r), sigma_f,
                           float(max(np.abs(y).max(), np.abs(y_dot).max())), nearest, dominant)
