"""Approximate analytical design, Theorem 5.5.1 (section 5.5), registered as ``approximate_analytical``.

With :math:`\\psi_{1,2,3}(q^r)` of (5.46) (so that mu_i = psi_i along the reference, up to the
factor xi2), the coordinates are

.. math::
    \\eta_5 = e_1 - \\psi_3\\,\\frac{(\\xi_2^r + e_2)^2 - (\\xi_2^r)^2}{2}\\quad (5.48),\\qquad
    \\eta_6 = \\psi_1(\\xi_2^r + e_2)e_1 + \\psi_2 e_2 - \\psi_3 e_2\\dot\\xi_2^r
              - \\dot\\psi_3\\,\\frac{(\\xi_2^r + e_2)^2 - (\\xi_2^r)^2}{2}\\quad (5.51),

and :math:`\\eta_7 = \\dot\\eta_6`, :math:`\\eta_8 = \\dot\\eta_7`, :math:`\\mu = \\dot\\eta_8`, the derivatives
taken along the full nonlinear error dynamics (5.3), in which
:math:`\\dot e_1 = \\xi_2/d_{11}(q_2) - \\xi_2^r/d_{11}(q_2^r)` exactly.  The thesis leaves eta7, eta8
and mu out "for shortness" (``docs/thesis-corrections.md``, (5.55)-(5.56)); here they are computed exactly, not
truncated, by Taylor-mode differentiation: eta6 is evaluated on the jets of the
plant and the reference at the current time, and its Taylor coefficients are eta7,
eta8/2 and mu/6.  mu is affine in the torque, :math:`\\mu = a + b\\tau`, so the law
(5.42) :math:`\\mu = k_1\\eta_5 + k_2\\eta_6 + k_3\\eta_7 + k_4\\eta_8` gives
:math:`\\tau = (k\\cdot\\eta - a)/b`.  The reference's psi_i and their derivatives are
tabulated on a grid (exact, through the reference model) and interpolated.
Then (5.41): :math:`\\dot\\eta_5 = \\eta_6 + o(e)`, :math:`\\dot\\eta_6 = \\eta_7`, :math:`\\dot\\eta_7 = \\eta_8`,
:math:`\\dot\\eta_8 = \\mu`.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from pydantic import Field

from ..exceptions import SingularityError
from ..fields import Strict
from ..linearization.acrobot_xi import AcrobotLinearization
from ..numerics.interpolation import UniformCubic
from ..numerics.jets import Jet, cos, sin
from ..robots.base import Array
from ..trajectories.derivatives import state_jets
from .error_dynamics import mu_summary
from .tilde_analytical import chain_gains

_FACT = [1.0, 1.0, 2.0, 6.0, 24.0]


class ApproximateAnalyticalConfig(Strict):
    """Theorem 5.5.1 (section 5.5): eta5..eta8 and mu, the chain (5.41) stabilized by (5.42)."""

    kind: Literal["approximate_analytical"] = "approximate_analytical"
    poles: tuple[float, float, float, float] = Field(
        (-8.0, -9.0, -10.0, -11.0), description="poles of the chain (5.43) [1/s]. Source: project choice, like "
        "extended_analytical", json_schema_extra={"units": "1/s", "source": "project choice"})
    samples: int = Field(201, ge=21, le=100001, description="grid points of the tabulated reference functions")


def reference_psi_table(reference: Any, samples: int) -> tuple[Array, Array]:
    """Grid and columns psi1^(0..3), psi2^(0..3), psi3^(0..4) along the reference."""
    robot = reference.robot
    t = np.linspace(0.0, reference.t_max, samples)
    rows = []
    for ti in t:
        q1, q2, _, _ = state_jets(reference, float(ti), 4)
        p1, p2, p3 = robot.mu_factor_terms(q1, q2, sin, cos)
        rows.append(np.concatenate((p1.derivatives()[:4], p2.derivatives()[:4], p3.derivatives()[:5])))
    return t, np.array(rows)


class ApproximateAnalyticalController:
    """Theorem 5.5.1 tracking law (registered as ``approximate_analytical``).

    Parameters
    ----------
    poles : sequence of 4 floats
        Poles of the chain (5.43) [1/s]; k = (k1..k4) by ``control.acker``.
    samples : int
        Grid points of the tabulated reference functions.
    """

    @classmethod
    def from_config(cls, config: ApproximateAnalyticalConfig, *, robot: Any, reference: Any, **_: Any) -> "ApproximateAnalyticalController":
        """The registry's entry point: the design on the generalized Acrobot ``robot`` for ``reference``."""
        return cls(robot, reference, config.poles, config.samples)

    def __init__(self, robot: Any, reference: Any, poles: tuple[float, float, float, float], samples: int):
        self.robot = robot
        self.reference = reference
        self.lin = AcrobotLinearization(robot)
        self.poles = np.asarray(poles, dtype=float)
        self.k = chain_gains(self.poles)
        t, table = reference_psi_table(reference, samples)
        self._psi = UniformCubic(t, table)
        self.mu = mu_summary(reference)

    # --------------------------------------------------------------- jets
    def _reference_jets(self, t: float) -> tuple[Any, ...]:
        """psi1, psi2, psi3 (order 3), psi3' (order 3), xi2r, xi3r (order 3) and xi1r at t."""
        row = self._psi(t)
        inv = 1.0 / np.array(_FACT)
        p1 = Jet(row[0:4] * inv[:4])
        p2 = Jet(row[4:8] * inv[:4])
        p3 = Jet(row[8:12] * inv[:4])
        p3d = Jet(row[9:13] * inv[:4])
        xi1, xi2, xi3, xi4, w, _ = self.reference.controller_terms(t)
        b = self.reference.w_coeffs[1]
        xi2r = Jet([xi2, xi3, xi4 / 2, w / 6])
        xi3r = Jet([xi3, xi4, w / 2, b / 6])
        return p1, p2, p3, p3d, xi2r, xi3r, xi1

    def coordinates(self, t: float, q: Array, qd: Array, tau: float,
                    reference_jets: tuple[Any, ...] | None = None) -> tuple[Array, float]:
        """(eta5, eta6, eta7, eta8) and mu at one instant, for a torque tau.

        ``reference_jets`` (from :meth:`_reference_jets`) saves their evaluation when the
        same instant is evaluated for several torques.
        """
        p1, p2, p3, p3d, xi2r, xi3r, r1 = reference_jets or self._reference_jets(t)
        x1, x2, x3, x4, alpha, beta, _ = self.lin._xi_alpha_beta(q[0], q[1], qd[0], qd[1])
        qdd1, qdd2 = self.robot.reduced_acceleration(q[0], q[1], qd[0], qd[1], tau)
        q2 = Jet([q[1], qd[1], qdd2 / 2])
        d11 = 1.0 / self.robot.mu_factor_terms(q[0], q2, sin, cos)[1]
        xi2 = Jet([x2, x3, x4 / 2, (alpha * tau + beta) / 6])
        # d11 of the reference along q2r(t): 1/d11 = psi2
        e1_dot = xi2.truncate(2) / d11 - xi2r.truncate(2) * p2.truncate(2)
        e1 = e1_dot.integral(x1 - r1)
        e2 = xi2 - xi2r
        s = xi2r + e2
        half = (s * s - xi2r * xi2r) * 0.5
        eta6 = p1 * s * e1 + p2 * e2 - p3 * e2 * xi3r - p3d * half
        eta5 = e1.c[0] - p3.c[0] * half.c[0]
        c = eta6.c
        return np.array([eta5, c[0], c[1], 2 * c[2]]), 6 * c[3]

    def torque(self, t: float, q: Array, qd: Array) -> Array:
        ref = self._reference_jets(t)
        eta0, mu0 = self.coordinates(t, q, qd, 0.0, ref)
        _, mu1 = self.coordinates(t, q, qd, 1.0, ref)
        b = mu1 - mu0
        if b == 0.0 or not math.isfinite(b):
            raise SingularityError(f"Theorem 5.5.1: d mu/d tau = {b} at t = {t:.4g}; the law is undefined")
        return np.array([(float(self.k @ eta0) - mu0) / b])

    def kernel(self) -> Any:
        from ..numerics.kernel_types import ControllerKernel
        from ..numerics.kernels import spline_data
        from . import kernels

        return ControllerKernel(kernels.approximate_analytical, kernels.data([self.k, spline_data(self._psi)]),
                                reference=self.reference, model=self.robot)

    def describe(self) -> dict[str, Any]:
        return {"kind": "approximate_analytical", "poles": self.poles.tolist(), "gains": self.k.tolist(),
                **self.mu.as_dict()}
