"""The reference step in compiled code: :meth:`~.reference_step.ReferenceStep.controller_terms` for the kernels.

The reference data ``R`` (:data:`LAYOUT`) holds the step's period and horizon, xi2..xi4 at t = 0 and the
coefficients of w_ref = a + b t, then the spline table of the step (:func:`walkctl.numerics.kernels.spline_data`)
with the columns :data:`COLUMN` (``spline_scalar(R, AT.table, t, COLUMN.q2)`` is q2 of the reference at t).
"""

from __future__ import annotations

from collections import namedtuple

from ..numerics import Array
from ..numerics.jit import compiled
from ..numerics.kernel_data import Layout, Slot
from ..numerics.kernels import spline_data, spline_scalar

#: the reference data R a controller kernel receives
LAYOUT = Layout("R", (
    Slot("period", 1, "s", "the step time T"),
    Slot("t_max", 1, "s", "the end of the tabulated horizon"),
    Slot("xi0", 3, "kg m^2/s, N m, N m/s", "xi2, xi3, xi4 at t = 0 (the chain integrates w_ref from them)"),
    Slot("w", 2, "N m/s^2, N m/s^3", "a and b of w_ref = a + b t"),
    Slot("table", None, "-", "the spline table of the columns COLUMN over [0, t_max]"),
))
AT = LAYOUT.at
#: the columns of the table: xi1 [rad], mu1, mu3, q1, q2 [rad], qd1, qd2 [rad/s], tau [N m], mu2
COLUMN = namedtuple("COLUMN", "xi1 mu1 mu3 q1 q2 qd1 qd2 tau mu2")(*range(9))
#: the offset of the table (the 0.1.0 name of ``AT.table``)
R_TABLE = AT.table


def reference_data(reference) -> Array:
    """R of ``reference`` (a :class:`~.reference_step.ReferenceStep`), in :data:`LAYOUT`."""
    _, x2, x3, x4 = (float(v) for v in reference.xi0)
    return LAYOUT.pack(period=reference.period, t_max=reference.t_max, xi0=(x2, x3, x4), w=reference.w_coeffs,
                       table=spline_data(reference._table))


@compiled
def reference_terms(R, t):
    """(xi1, xi2, xi3, xi4, w, mu3) of the reference at t: the polynomials of w_ref = a + b t and the table."""
    x0, w = AT.xi0, AT.w
    x2, x3, x4, a, b = R[x0], R[x0 + 1], R[x0 + 2], R[w], R[w + 1]
    tt = t * t
    xi4 = x4 + a * t + b * tt / 2
    xi3 = x3 + x4 * t + a * tt / 2 + b * tt * t / 6
    xi2 = x2 + x3 * t + x4 * tt / 2 + a * tt * t / 6 + b * tt * tt / 24
    return spline_scalar(R, AT.table, t, COLUMN.xi1), xi2, xi3, xi4, a + b * t, spline_scalar(R, AT.table, t, COLUMN.mu3)
