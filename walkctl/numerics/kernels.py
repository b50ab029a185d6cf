"""numba twins of the tables of :mod:`walkctl.numerics`: the uniform cubic spline and the Hermite table of gamma.

Each table is a float array with a small header, so that a kernel reads any of
them from the data the engine passes it (``T[off:]``).
"""

from __future__ import annotations

import math

import numpy as np

from . import jit_cache  # noqa: F401  (numba's cache keyed by every kernel source: before any cache=True)
from .jit import compiled

#: header of a spline table: t0, t1, inv_h, h, last interval, columns
SPLINE_HEADER = 6


def spline_data(spline) -> np.ndarray:
    """The table of a :class:`~walkctl.numerics.interpolation.UniformCubic`: header, then c[i][j][m]."""
    c = np.asarray(spline._c, dtype=float)  # (intervals, columns, 4)
    head = [spline.t0, spline.t1, spline._inv_h, spline._h, float(spline._last), float(c.shape[1])]
    return np.concatenate((np.array(head), c.ravel()))


@compiled
def spline_scalar(T, off, t, j):
    """Column j at t, clamped to the grid: UniformCubic.scalar."""
    t0, t1, inv_h, h, last, ncols = T[off], T[off + 1], T[off + 2], T[off + 3], int(T[off + 4]), int(T[off + 5])
    if t <= t0:
        i = 0
        dt = 0.0
    elif t >= t1:
        i = last
        dt = h
    else:
        i = min(int((t - t0) * inv_h), last)
        dt = t - t0 - i * h
    b = off + SPLINE_HEADER + (i * ncols + j) * 4
    return ((T[b] * dt + T[b + 1]) * dt + T[b + 2]) * dt + T[b + 3]


def spline_size(T: np.ndarray, off: int = 0) -> int:
    """Number of floats of the spline table at T[off:]."""
    return SPLINE_HEADER + (int(T[off + 4]) + 1) * int(T[off + 5]) * 4


#: header of a gamma table: x0, h, last, period, increment, samples
GAMMA_HEADER = 6


@compiled
def gamma_eval(G, off, q2):
    """The cubic Hermite table of gamma (EmbeddedAcrobot.gamma), periodic when ``period`` > 0."""
    x0, h, last, period, increment, ns = G[off], G[off + 1], int(G[off + 2]), G[off + 3], G[off + 4], int(G[off + 5])
    shift = 0.0
    if period != 0.0:
        turns = math.floor((q2 - x0) / period)
        q2 -= turns * period
        shift = turns * increment
    u = (q2 - x0) / h
    i = min(max(int(math.floor(u)), 0), last)
    t = u - i
    v = off + GAMMA_HEADER
    s = v + ns
    v0, v1, s0, s1 = G[v + i], G[v + i + 1], G[s + i] * h, G[s + i + 1] * h
    t2 = t * t
    return (v0 * (2 * t2 * t - 3 * t2 + 1) + s0 * (t2 * t - 2 * t2 + t) + v1 * (3 * t2 - 2 * t2 * t)
            + s1 * (t2 * t - t2)) + shift


@compiled
def solve_dense(A, B):
    """Solve A X = B in place by Gaussian elimination with partial pivoting: B (n, k) becomes X, A is overwritten.

    The impact (2.36) and push kernels of every robot call it: one small cached function instead of numba's
    LAPACK binding compiled into each robot's module (``np.linalg.solve`` there took 12.7 of the 17.8 s of the
    Acrobot model's first compile, measured).  Returns False, with B set to NaN, when a pivot is 0.
    """
    n = A.shape[0]
    k = B.shape[1]
    for c in range(n):
        p = c
        best = abs(A[c, c])
        for r in range(c + 1, n):
            v = abs(A[r, c])
            if v > best:
                best = v
                p = r
        if best == 0.0:
            for r in range(n):
                for j in range(k):
                    B[r, j] = math.nan
            return False
        if p != c:
            for j in range(n):
                A[c, j], A[p, j] = A[p, j], A[c, j]
            for j in range(k):
                B[c, j], B[p, j] = B[p, j], B[c, j]
        for r in range(c + 1, n):
            f = A[r, c] / A[c, c]
            if f != 0.0:
                for j in range(c + 1, n):
                    A[r, j] -= f * A[c, j]
                for j in range(k):
                    B[r, j] -= f * B[c, j]
    for c in range(n - 1, -1, -1):
        for j in range(k):
            v = B[c, j]
            for r in range(c + 1, n):
                v -= A[c, r] * B[r, j]
            B[c, j] = v / A[c, c]
    return True
