"""The tracking-error dynamics (5.4), (5.8) shared by the Chapter 5 designs.

.. math::
    \\dot e = A(\\mu(t)) e + B u,\\quad
    A(\\mu) = \\begin{pmatrix}\\mu_1&\\mu_2&\\mu_3&0\\\\0&0&1&0\\\\0&0&0&1\\\\0&0&0&0\\end{pmatrix},\\quad
    B = (0, 0, 0, 1)^\\top,\\quad u = w - w_{ref},

controllable iff :math:`\\mu_1\\mu_3 + \\mu_2 \\ne 0` (5.15).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..numerics import Description
from ..robots.base import Array

if TYPE_CHECKING:
    from ..linearization.acrobot_xi import AcrobotLinearization
    from ..trajectories.reference_step import ReferenceStep

B = np.array([[0.0], [0.0], [0.0], [1.0]])


def error_matrix(mu: Array) -> Array:
    """A(mu) of (5.8), shape (4, 4)."""
    A = np.zeros((4, 4))
    A[0, :3] = mu
    A[1, 2] = A[2, 3] = 1.0
    return A


def controllability_measure(mu: Array) -> Array:
    """mu1 mu3 + mu2 (5.15); zero where (A(mu), B) loses controllability."""
    mu = np.asarray(mu)
    return mu[..., 0] * mu[..., 2] + mu[..., 1]


@dataclass(frozen=True)
class MuSummary:
    """Bounds of mu over one step and the controllability margin (5.15)."""

    lower: Array
    upper: Array
    min_controllability: float
    samples: int

    def as_dict(self) -> Description:
        return {"mu_lower": self.lower.tolist(), "mu_upper": self.upper.tolist(),
                "min_controllability_515": self.min_controllability, "samples": self.samples}


def mu_summary(reference: ReferenceStep, samples: int = 801, t_end: float | None = None) -> MuSummary:
    """Bounds of mu and the margin of (5.15) on [0, ``t_end``] (default [0, T])."""
    t = np.linspace(0.0, reference.period if t_end is None else min(t_end, reference.t_max), samples)
    mu = reference.mu(t)
    return MuSummary(mu.min(axis=0), mu.max(axis=0), float(np.min(np.abs(controllability_measure(mu)))), samples)


def error_coordinates(lin: AcrobotLinearization, reference: ReferenceStep, t: float, q: Array, qd: Array
                      ) -> tuple[tuple[float, float, float, float], float, float, float]:
    """(e, w_ref, alpha, beta) at one instant, with e = xi(q, qd) - xi_ref(t).

    e is a tuple of floats: this runs in every right-hand-side evaluation.
    """
    x1, x2, x3, x4, alpha, beta, _ = lin._xi_alpha_beta(q[0], q[1], qd[0], qd[1])
    r1, r2, r3, r4, w_ref, _ = reference.controller_terms(t)
    return (x1 - r1, x2 - r2, x3 - r3, x4 - r4), w_ref, alpha, beta
