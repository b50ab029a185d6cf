"""Cubic spline on a uniform grid with a cheap scalar evaluation.

``scipy.interpolate.CubicSpline`` builds the coefficients; evaluation at one
time skips the bisection because the grid is uniform, which matters in the
closed-loop right-hand side.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline

from . import Array


class UniformCubic:
    """Vector-valued cubic spline through ``(t[i], y[i])`` on a uniform grid.

    Parameters
    ----------
    t : ndarray, shape (N,)
        Uniform, increasing grid.
    y : ndarray, shape (N, k)
        Values on the grid.
    """

    def __init__(self, t: Array, y: Array):
        t = np.asarray(t, dtype=float)
        self._spline = CubicSpline(t, y, axis=0)
        self.t0 = float(t[0])
        self.t1 = float(t[-1])
        self._inv_h = (len(t) - 1) / (self.t1 - self.t0)
        self._h = 1.0 / self._inv_h
        self._last = len(t) - 2
        # c[m, i, j]: coefficient of (t - t_i)^(3-m), as nested lists for scalar speed
        self._c = self._spline.c.transpose(1, 2, 0).tolist()  # [i][j][m]

    def __call__(self, t: float | Array, nu: int = 0) -> Array:
        """Values (or the ``nu``-th derivative) at ``t``, shape ``t.shape + (k,)``."""
        return self._spline(np.clip(t, self.t0, self.t1), nu)

    def scalar(self, t: float, j: int) -> float:
        """Component ``j`` at one time, clamped to the grid."""
        if t <= self.t0:
            i, dt = 0, 0.0
        elif t >= self.t1:
            i, dt = self._last, self._h
        else:
            i = min(int((t - self.t0) * self._inv_h), self._last)
            dt = t - self.t0 - i * self._h
        c = self._c[i][j]
        return ((c[0] * dt + c[1]) * dt + c[2]) * dt + c[3]
