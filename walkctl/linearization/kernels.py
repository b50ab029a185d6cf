"""numba twins of the joint constraints (:class:`~.joint_constraints.JointConstraint`) for the compiled engine.

The model data ``C`` is ``[m, kp, kd, gamma offset, singularity scale, then per constrained joint q2_start,
q2_end, c0, c1, c2, c3, c4, then gamma's table]``: the quartic in s = (q2 - q2_start)/(q2_end - q2_start),
continued by its end tangent outside the step, the gains of the loop that holds the joints on it, and the
table of gamma (:func:`walkctl.numerics.kernels.gamma_eval`).
"""

from __future__ import annotations

import numpy as np

from ..numerics import Array
from ..numerics.jit import compiled
from ..numerics.kernels import gamma_eval
from .joint_constraints import END_BAND

HEADER = 5
PER = 7


@compiled
def _quartic(c0, c1, c2, c3, c4, s, inv):
    value = (((c4 * s + c3) * s + c2) * s + c1) * s + c0
    slope = (((4.0 * c4 * s + 3.0 * c3) * s + 2.0 * c2) * s + c1) * inv
    curvature = ((12.0 * c4 * s + 6.0 * c3) * s + 2.0 * c2) * (inv * inv)
    return value, slope, curvature


@compiled
def constraint_values(C, q2, out):
    """(phi_k, phi_k', phi_k'') at q2 for every constraint into out (3 m,), as JointConstraint.evaluate."""
    m = int(C[0])
    for k in range(m):
        b = HEADER + PER * k
        q2s, q2e = C[b], C[b + 1]
        c0, c1, c2, c3, c4 = C[b + 2], C[b + 3], C[b + 4], C[b + 5], C[b + 6]
        inv = 1.0 / (q2e - q2s)
        s = (q2 - q2s) * inv
        if -END_BAND <= s <= 1.0 + END_BAND:
            v, d, dd = _quartic(c0, c1, c2, c3, c4, s, inv)
        else:
            end = 1.0 + END_BAND if s > 1.0 else -END_BAND
            v0, d0, _ = _quartic(c0, c1, c2, c3, c4, end, inv)
            v, d, dd = v0 + d0 * (s - end) / inv, d0 + 0.0 * s, 0.0 * s
        out[3 * k] = v
        out[3 * k + 1] = d
        out[3 * k + 2] = dd


def constraint_data(model) -> Array:
    """``C`` of a generalized Acrobot (:class:`~.embedding.EmbeddedAcrobot`)."""
    p1, p2 = model.constraint_poles
    m = len(model.constraints)
    rows = [float(m), p1 * p2, -(p1 + p2), float(HEADER + PER * m), model.singularity_scale]
    for c in model.constraints:
        rows += [c.q2_start, c.q2_end, *c.coefficients]
    n_g = len(model._g_v)
    rows += [model._g_x0, model._g_h, float(model._g_last), model._g_period, model._g_increment, float(n_g)]
    rows += list(model._g_v) + list(model._g_s)
    return np.array(rows, dtype=float)


@compiled
def xi_alpha_beta(ga, C, q1, q2, qd1, qd2):
    """(xi1, xi2, xi3, xi4, alpha, beta, d11) from the ga kernel's output: reduced_terms_to_xi and gamma."""
    d11, d12, d22, h1, h2, s, ds1, ds2, hess = ga[0], ga[1], ga[2], ga[4], ga[5], ga[6], ga[7], ga[8], ga[9]
    det = d11 * d22 - d12 * d12
    a1 = (-d22 * h1 + d12 * h2) / det
    a2 = (-d11 * h2 + d12 * h1) / det
    alpha = (ds2 * d11 - ds1 * d12) / det
    beta = hess + ds1 * a1 + ds2 * a2
    x1 = q1 + gamma_eval(C, int(C[3]), q2)
    return x1, d11 * qd1 + d12 * qd2, s, ds1 * qd1 + ds2 * qd2, alpha, beta, d11
