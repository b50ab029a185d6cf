"""numba twin of :meth:`~.reference_step.ReferenceStep.controller_terms` for the compiled engine.

The reference data ``R`` is ``[period, t_max, xi2(0), xi3(0), xi4(0), a, b, then the table of the step]``
(columns xi1, mu1, mu3, q1, q2, qd1, qd2, tau, mu2; :func:`walkctl.numerics.kernels.spline_data`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..numerics import jit_cache  # noqa: F401  (numba's cache keyed by every kernel source)
from ..numerics.kernels import spline_data, spline_scalar

R_TABLE = 7


def reference_data(reference) -> np.ndarray:
    _, x2, x3, x4 = (float(v) for v in reference.xi0)
    a, b = reference.w_coeffs
    head = np.array([reference.period, reference.t_max, x2, x3, x4, a, b])
    return np.concatenate((head, spline_data(reference._table)))


@njit(cache=True, _nrt=False)
def reference_terms(R, t):
    """(xi1, xi2, xi3, xi4, w, mu3) of the reference at t: the polynomials of w_ref = a + b t and the table."""
    x2, x3, x4, a, b = R[2], R[3], R[4], R[5], R[6]
    tt = t * t
    xi4 = x4 + a * t + b * tt / 2
    xi3 = x3 + x4 * t + a * tt / 2 + b * tt * t / 6
    xi2 = x2 + x3 * t + x4 * tt / 2 + a * tt * t / 6 + b * tt * tt / 24
    return spline_scalar(R, R_TABLE, t, 0), xi2, xi3, xi4, a + b * t, spline_scalar(R, R_TABLE, t, 2)
