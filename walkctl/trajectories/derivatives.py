"""Exact time derivatives of mu1, mu2, mu3 (5.5)-(5.7) along a reference step.

Taylor-mode automatic differentiation through the reference model: at a time
t0 the reference state (q, qd)(t0) is expanded by the Taylor method on
:math:`\\ddot q = f(q, \\dot q, \\tau_{ref})`, :math:`\\tau_{ref} = (w_{ref}(t) - \\beta)/\\alpha`,
with the same formulas as the simulation (written once for floats and jets).
Then :math:`\\mu_1 = \\xi_2\\psi_1(q)`, :math:`\\mu_2 = \\psi_2(q)`, :math:`\\mu_3 = \\xi_2\\psi_3(q)`
are evaluated on the jets.  Section 5.4 needs mu1, mu3 to order 3 and mu2 to
order 4 (Fig. 5.9).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..numerics import Array
from ..numerics.jets import Jet, cos, ode_jet, sin

if TYPE_CHECKING:
    from .reference_step import ReferenceStep


def state_jets(reference: ReferenceStep, t0: float | Array, order: int) -> list[Jet]:
    """Jets of (q1, q2, qd1, qd2) of the reference at t0 (a time or an array of times), up to ``order``."""
    robot = reference.robot
    a, b = reference.w_coeffs

    def rhs(t: Jet, x: list[Jet]) -> list[Jet]:
        q1, q2, qd1, qd2 = x
        _, _, _, alpha, beta, _ = robot.xi_alpha_beta_terms(q1, q2, qd1, qd2, sin, cos)
        tau = (a + b * t - beta) / alpha
        qdd1, qdd2 = robot.reduced_acceleration(q1, q2, qd1, qd2, tau, sin, cos)
        return [qd1, qd2, qdd1, qdd2]

    return ode_jet(rhs, t0, list(np.moveaxis(np.asarray(reference.state(t0)), -1, 0)), order)


def mu_jets(reference: ReferenceStep, t0: float | Array, order: int = 4) -> tuple[Jet, Jet, Jet]:
    """Jets of mu1, mu2, mu3 at t0 (``order`` derivatives); at every time of an array t0 at once."""
    robot = reference.robot
    q1, q2, qd1, qd2 = state_jets(reference, t0, order)
    xi2, *_ = robot.xi_alpha_beta_terms(q1, q2, qd1, qd2, sin, cos)
    psi1, psi2, psi3 = robot.mu_factor_terms(q1, q2, sin, cos)
    return xi2 * psi1, psi2, xi2 * psi3


def mu_derivatives(reference: ReferenceStep, t: float | Array, order: int = 4) -> Array:
    """d^k mu_i / dt^k, shape ``t.shape + (3, order + 1)``: the jets of the whole grid in one pass."""
    ts = np.atleast_1d(np.asarray(t, dtype=float)).ravel()
    jets = mu_jets(reference, ts, order)
    out = np.stack([np.broadcast_to(j.derivatives(), (order + 1, ts.size)) for j in jets])  # (3, K, N)
    return np.moveaxis(out, -1, 0).reshape(np.shape(t) + (3, order + 1))


def mu_bar2(d: Array) -> Array:
    r""":math:`\bar\mu_2 = \mu_2 + \mu_1\mu_3 - \dot\mu_3` from :func:`mu_derivatives` of order >= 1, shape
    ``d.shape[:-2]``."""
    return d[..., 1, 0] + d[..., 0, 0] * d[..., 2, 0] - d[..., 2, 1]


def continuation_singularity(reference: ReferenceStep, t_end: float, samples: int = 201) -> float | None:
    r"""The first time in (T, ``t_end``] where :math:`\bar\mu_2 = \mu_2 + \mu_1\mu_3 - \dot\mu_3` changes
    sign along the reference's continuation, or None.

    :math:`\bar\mu_2` is the divisor of the extended (5.24) and tilde (5.57) designs, and where it vanishes
    :math:`\mu_1` grows without bound (65-91 on the Acrobot's references by 1.15 T against 1.24 on [0, T]), so
    no design tracks the continuation past it.  Each design checks its own conditions on [0, T].
    ``t_end`` beyond the reference's table is limited to it.
    """
    T = reference.period
    t = np.linspace(T, min(t_end, reference.t_max), samples)
    d = reference.mu_derivatives(t, 1)  # memoised per grid: a sweep's builds share the reference
    mubar2 = mu_bar2(d)
    flips = np.flatnonzero(np.sign(mubar2[1:]) != np.sign(mubar2[:-1]))
    return float(t[flips[0] + 1]) if flips.size else None


def mu_bar2_zero(reference: ReferenceStep, t_end: float) -> float | None:
    r"""The first zero of :math:`\bar\mu_2` in (T, ``t_end``], to 1e-12 s (Brent's method), or None.

    Where a design divides by :math:`\bar\mu_2` (the extended (5.24) and tilde (5.57) laws), the law is
    undefined from there on: a walk on the continuation (``simulation.reference_end: continue``) ends its
    step there as ``controller_singular`` instead of integrating a torque that grows without bound.
    """
    from scipy.optimize import brentq

    t_hi = continuation_singularity(reference, t_end)
    if t_hi is None:
        return None
    T = reference.period
    t_lo = t_hi - (min(t_end, reference.t_max) - T) / 200

    def at(t: float) -> float:
        return float(mu_bar2(reference.mu_derivatives(np.array([t]), 1))[0])

    return float(brentq(at, max(T, t_lo), t_hi, xtol=1e-12))
