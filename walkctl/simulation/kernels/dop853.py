"""DOP853 in numba, with scipy's coefficients and step control, as pieces that do not call the right-hand side.

A port of :class:`scipy.integrate.DOP853` (scipy 1.11-1.17), so that the
compiled engine takes the same steps as the reference engine:
``select_initial_step`` (Hairer, Norsett & Wanner, II.4), the stages of
``rk_step``, the error norm that blends the 5th and 3rd order estimates,
the step-size factor ``min(10, 0.9 err^(-1/8))`` (at least 0.2 after a
rejection), the 7th-order dense output with three extra stages, and
``brentq`` for event location as :func:`scipy.optimize.brentq` (xtol = rtol
= 4 eps).  The caller evaluates the right-hand side between the pieces:

    f = rhs(t, y)
    for s in 1..11:  stage_input(K, s, y, h, tmp); K[s] = rhs(t + C[s] h, tmp)
    y_new = solution(K, y, h); K[12] = rhs(t + h, y_new)
    err = error_norm(K, h, y, y_new, rtol, atol)
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate._ivp import dop853_coefficients as _c

from ...numerics import (
    Array,
    jit_cache,  # noqa: F401  (numba's cache keyed by every kernel source)
)
from ...numerics.jit import compiled

N_STAGES = _c.N_STAGES  # 12
N_EXTENDED = _c.N_STAGES_EXTENDED  # 16
POWER = _c.INTERPOLATOR_POWER  # 7
A = np.ascontiguousarray(_c.A, dtype=np.float64)  # (16, 16), rows 13.. are the extra stages
B = np.ascontiguousarray(_c.B, dtype=np.float64)
C = np.ascontiguousarray(_c.C, dtype=np.float64)
E3 = np.ascontiguousarray(_c.E3, dtype=np.float64)
E5 = np.ascontiguousarray(_c.E5, dtype=np.float64)
D = np.ascontiguousarray(_c.D, dtype=np.float64)
SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0
ERROR_EXPONENT = -1.0 / (7 + 1)
EPS = float(np.finfo(float).eps)


@compiled
def rms_norm(x: Array) -> float:
    """scipy's ``norm``: ||x|| / sqrt(size)."""
    s = 0.0
    for v in x:
        s += v * v
    return math.sqrt(s) / math.sqrt(x.size)


@compiled
def initial_step(t0: float, y0: Array, f0: Array, f1: Array, h0: float, t_bound: float,
                 rtol: float, atol: float) -> float:
    """The second half of scipy's ``select_initial_step``, given f1 = rhs(t0 + h0, y0 + h0 f0)."""
    interval = abs(t_bound - t0)
    n = y0.size
    d1 = 0.0
    d2 = 0.0
    for i in range(n):
        sc = atol + abs(y0[i]) * rtol
        d1 += (f0[i] / sc) ** 2
        d2 += ((f1[i] - f0[i]) / sc) ** 2
    d1 = math.sqrt(d1) / math.sqrt(n)
    d2 = math.sqrt(d2) / math.sqrt(n) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / (7 + 1))
    return min(100 * h0, h1, interval)


@compiled
def first_trial_step(t0: float, y0: Array, f0: Array, t_bound: float, rtol: float, atol: float) -> float:
    """h0 of scipy's ``select_initial_step`` (before its trial evaluation); 0 for an empty interval."""
    interval = abs(t_bound - t0)
    if interval == 0.0:
        return 0.0
    n = y0.size
    d0 = 0.0
    d1 = 0.0
    for i in range(n):
        sc = atol + abs(y0[i]) * rtol
        d0 += (y0[i] / sc) ** 2
        d1 += (f0[i] / sc) ** 2
    d0 = math.sqrt(d0) / math.sqrt(n)
    d1 = math.sqrt(d1) / math.sqrt(n)
    if d0 < 1e-5 or d1 < 1e-5:
        h0 = 1e-6
    else:
        h0 = 0.01 * d0 / d1
    return min(h0, interval)


@compiled
def stage_input(K: Array, s: int, y: Array, h: float, out: Array) -> None:
    """out = y + h sum_{j<s} A[s, j] K[j] (the argument of stage s; rows 13..15 are the dense-output stages)."""
    n = y.size
    for i in range(n):
        acc = 0.0
        for j in range(s):
            acc += K[j, i] * A[s, j]
        out[i] = y[i] + acc * h


@compiled
def solution(K: Array, y: Array, h: float, out: Array) -> None:
    """out = y + h sum_{j<12} B[j] K[j]."""
    n = y.size
    for i in range(n):
        acc = 0.0
        for j in range(N_STAGES):
            acc += K[j, i] * B[j]
        out[i] = y[i] + h * acc


@compiled
def error_norm(K: Array, h: float, y: Array, y_new: Array, rtol: float, atol: float) -> float:
    """scipy's ``DOP853._estimate_error_norm`` with scale = atol + max(|y|, |y_new|) rtol."""
    n = y.size
    e5 = 0.0
    e3 = 0.0
    for i in range(n):
        sc = atol + max(abs(y[i]), abs(y_new[i])) * rtol
        a5 = 0.0
        a3 = 0.0
        for j in range(N_STAGES + 1):
            a5 += K[j, i] * E5[j]
            a3 += K[j, i] * E3[j]
        e5 += (a5 / sc) ** 2
        e3 += (a3 / sc) ** 2
    e5 = math.sqrt(e5) ** 2  # as scipy's np.linalg.norm(err5) ** 2
    e3 = math.sqrt(e3) ** 2
    if e5 == 0.0 and e3 == 0.0:
        return 0.0
    return abs(h) * e5 / math.sqrt((e5 + 0.01 * e3) * n)


@compiled
def step_factor(err: float, rejected: bool) -> float:
    """The factor on |h| after a step with error norm ``err`` (accepted when err < 1)."""
    if err < 1.0:
        if err == 0.0:
            factor = MAX_FACTOR
        else:
            v = SAFETY * err ** ERROR_EXPONENT
            factor = v if v < MAX_FACTOR else MAX_FACTOR  # Python's min(MAX_FACTOR, v)
        if rejected:
            factor = factor if factor < 1.0 else 1.0
        return factor
    v = SAFETY * err ** ERROR_EXPONENT
    return v if v > MIN_FACTOR else MIN_FACTOR  # Python's max(MIN_FACTOR, v): NaN gives MIN_FACTOR


@compiled
def dense_coefficients(K: Array, y_old: Array, y: Array, f_new: Array, h: float,
                       F: Array) -> None:
    """F (7, n) of the dense output, from the 16 stages in K (the three extra ones included)."""
    n = y.size
    for i in range(n):
        dy = y[i] - y_old[i]
        F[0, i] = dy
        F[1, i] = h * K[0, i] - dy
        F[2, i] = 2 * dy - h * (f_new[i] + K[0, i])
        for r in range(4):
            acc = 0.0
            for j in range(N_EXTENDED):
                acc += D[r, j] * K[j, i]
            F[3 + r, i] = h * acc


@compiled
def dense_eval(F: Array, t_old: float, h: float, y_old: Array, t: float, out: Array) -> None:
    """The dense output at t: scipy's ``Dop853DenseOutput._call_impl``."""
    x = (t - t_old) / h
    n = y_old.size
    for i in range(n):
        out[i] = 0.0
    for k in range(POWER):
        row = POWER - 1 - k
        for i in range(n):
            out[i] += F[row, i]
            if k % 2 == 0:
                out[i] *= x
            else:
                out[i] *= 1 - x
    for i in range(n):
        out[i] += y_old[i]


@compiled
def min_step(t: float) -> float:
    """scipy's smallest step at t: 10 |nextafter(t, inf) - t|."""
    return 10 * abs(np.nextafter(t, np.inf) - t)
