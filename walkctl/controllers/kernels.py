"""numba kernels of the Chapter 5 designs and the passive walker, for the compiled engine.

Every kernel has the signature :data:`walkctl.numerics.kernel_types.CTRL`,
``ctrl(t, q, qd, g, C, R, K, out, work)``: ``g`` is the generalized
Acrobot's terms at (q, qd) (the model's ``ga`` kernel), ``C`` its
constraints, ``R`` the reference table (:mod:`walkctl.trajectories.kernels`) and ``K`` the design's
own data (:func:`data`).  It writes the input u of the generalized Acrobot,
``u = (w - beta)/alpha``, into ``out[0]`` (NaN where alpha = 0, which the
engine reports as the singular set).  Each mirrors the Python law line by
line, so the two engines agree to rounding.
"""

from __future__ import annotations

import math

import numpy as np
from numba import cfunc, njit

from ..linearization.kernels import xi_alpha_beta
from ..numerics import jit_cache  # noqa: F401  (numba's cache keyed by every kernel source)
from ..numerics.kernel_types import CTRL
from ..numerics.kernels import SPLINE_HEADER, spline_data, spline_scalar
from ..trajectories.kernels import reference_terms


@njit(cache=True, _nrt=False)
def _errors(t, q, qd, g, C, R):
    x1, x2, x3, x4, alpha, beta, _ = xi_alpha_beta(g, C, q[0], q[1], qd[0], qd[1])
    r1, r2, r3, r4, w_ref, mu3 = reference_terms(R, t)
    return x1 - r1, x2 - r2, x3 - r3, x4 - r4, w_ref, mu3, alpha, beta


@njit(cache=True, _nrt=False)
def _input(w, alpha, beta):
    return (w - beta) / alpha if alpha != 0.0 else math.nan


@cfunc(CTRL, cache=True, _nrt=False)
def analytical(t, q, qd, g, C, R, K, out, work):
    """Theorem 5.3.1: w = w_ref + c1 e1 + (c2 - c1 mu3) e2 + c3 e3 + c4 e4; K = (Theta^3 K~1, Theta^3 K~2,
    Theta^2 K~3, Theta K~4)."""
    e1, e2, e3, e4, w_ref, mu3, alpha, beta = _errors(t, q, qd, g, C, R)
    c1, c2, c3, c4 = K[0], K[1], K[2], K[3]
    w = w_ref + c1 * e1 + (c2 - c1 * mu3) * e2 + c3 * e3 + c4 * e4
    out[0] = _input(w, alpha, beta)


@cfunc(CTRL, cache=True, _nrt=False)
def lmi(t, q, qd, g, C, R, K, out, work):
    """Section 5.2: w = w_ref + K e with the LMI gain."""
    e1, e2, e3, e4, w_ref, _, alpha, beta = _errors(t, q, qd, g, C, R)
    w = w_ref + K[0] * e1 + K[1] * e2 + K[2] * e3 + K[3] * e4
    out[0] = _input(w, alpha, beta)


@cfunc(CTRL, cache=True, _nrt=False)
def extended_analytical(t, q, qd, g, C, R, K, out, work):
    """Theorem 5.4.1: w = w_ref + K^(t) e with the tabulated gain (K is its spline table)."""
    e1, e2, e3, e4, w_ref, _, alpha, beta = _errors(t, q, qd, g, C, R)
    w = (w_ref + spline_scalar(K, 0, t, 0) * e1 + spline_scalar(K, 0, t, 1) * e2 + spline_scalar(K, 0, t, 2) * e3
         + spline_scalar(K, 0, t, 3) * e4)
    out[0] = _input(w, alpha, beta)


@cfunc(CTRL, cache=True, _nrt=False)
def tilde_analytical(t, q, qd, g, C, R, K, out, work):
    """Theorem 5.6.1: w = w_ref + k1 (e1 - mu3 e2)/mu_bar2 + k2 e2 + k3 e3 + k4 e4; K = (k1..k4, table)."""
    e1, e2, e3, e4, w_ref, _, alpha, beta = _errors(t, q, qd, g, C, R)
    mu3 = spline_scalar(K, 4, t, 0)
    mubar2 = spline_scalar(K, 4, t, 1)
    w = w_ref + K[0] * (e1 - mu3 * e2) / mubar2 + K[1] * e2 + K[2] * e3 + K[3] * e4
    out[0] = _input(w, alpha, beta)


@cfunc(CTRL, cache=True, _nrt=False)
def passive(t, q, qd, g, C, R, K, out, work):
    """Zero torque at every actuator (K[0] of them)."""
    for j in range(int(K[0])):
        out[j] = 0.0


# ------------------------------------------------------------------------------- Theorem 5.5.1
@njit(cache=True, _nrt=False)
def _jmul(a, b, out):
    """Truncated product of two jets of the same length."""
    n = a.size
    for k in range(n):
        s = 0.0
        for j in range(k + 1):
            s += a[j] * b[k - j]
        out[k] = s


@njit(cache=True, _nrt=False)
def _jdiv(a, b, out):
    """Truncated quotient a / b (Jet.__truediv__)."""
    n = a.size
    for k in range(n):
        s = a[k]
        for j in range(k):
            s -= out[j] * b[k - j]
        out[k] = s / b[0]


@njit(cache=True, _nrt=False)
def _eta(t, x1, x2, x3, x4, alpha, beta, tau, d11, d12, h1, h2, det, dd11, ddd11, qd2, K, R, work):
    """(eta5, eta6, eta7, eta8, mu) for the torque tau: ApproximateAnalyticalController.coordinates."""
    r1, xi2, xi3, xi4, w, _ = reference_terms(R, t)
    b = R[6]
    off = 4
    # reference jets of order 3: psi1, psi2, psi3, psi3' from the table rows (derivatives / k!)
    fact = (1.0, 1.0, 2.0, 6.0)
    p1 = work[100:104]
    p2 = work[104:108]
    p3 = work[108:112]
    p3d = work[112:116]
    for k in range(4):
        inv = 1.0 / fact[k]
        p1[k] = spline_scalar(K, off, t, k) * inv
        p2[k] = spline_scalar(K, off, t, 4 + k) * inv
        p3[k] = spline_scalar(K, off, t, 8 + k) * inv
        p3d[k] = spline_scalar(K, off, t, 9 + k) * inv
    xi2r = work[116:120]
    xi2r[0], xi2r[1], xi2r[2], xi2r[3] = xi2, xi3, xi4 / 2, w / 6
    xi3r = work[120:124]
    xi3r[0], xi3r[1], xi3r[2], xi3r[3] = xi3, xi4, w / 2, b / 6
    # d11 along q2(t) = q2 + qd2 t + (qdd2/2) t^2, to order 2 (1/psi2 of the jets of the Python law)
    qdd2 = (d11 * (tau - h2) - d12 * (-h1)) / det
    dj = work[124:127]
    dj[0] = d11
    dj[1] = dd11 * qd2
    dj[2] = dd11 * (qdd2 / 2) + 0.5 * ddd11 * qd2 * qd2
    one3 = work[127:130]
    one3[0], one3[1], one3[2] = 1.0, 0.0, 0.0
    psi2 = work[130:133]
    _jdiv(one3, dj, psi2)
    d11j = work[133:136]
    _jdiv(one3, psi2, d11j)
    xi2j = work[136:140]
    xi2j[0], xi2j[1], xi2j[2], xi2j[3] = x2, x3, x4 / 2, (alpha * tau + beta) / 6
    # e1' = xi2/d11 - xi2r psi2 (order 2), e1 its primitive with e1(t) = x1 - r1
    qa = work[140:143]
    _jdiv(xi2j[:3], d11j, qa)
    qb = work[143:146]
    _jmul(xi2r[:3], p2[:3], qb)
    e1 = work[146:150]
    e1[0] = x1 - r1
    for k in range(3):
        e1[k + 1] = (qa[k] - qb[k]) / (k + 1)
    e2 = work[150:154]
    s = work[154:158]
    for k in range(4):
        e2[k] = xi2j[k] - xi2r[k]
        s[k] = xi2r[k] + e2[k]
    t1 = work[158:162]
    t2 = work[162:166]
    half = work[166:170]
    _jmul(s, s, t1)
    _jmul(xi2r, xi2r, t2)
    for k in range(4):
        half[k] = (t1[k] - t2[k]) * 0.5
    eta6 = work[170:174]
    a = work[174:178]
    c = work[178:182]
    _jmul(p1, s, a)
    _jmul(a, e1, c)  # p1 s e1
    for k in range(4):
        eta6[k] = c[k]
    _jmul(p2, e2, a)
    for k in range(4):
        eta6[k] += a[k]
    _jmul(p3, e2, a)
    _jmul(a, xi3r, c)
    for k in range(4):
        eta6[k] -= c[k]
    _jmul(p3d, half, a)
    for k in range(4):
        eta6[k] -= a[k]
    eta5 = e1[0] - p3[0] * half[0]
    return eta5, eta6[0], eta6[1], 2 * eta6[2], 6 * eta6[3]


@cfunc(CTRL, cache=True, _nrt=False)
def approximate_analytical(t, q, qd, g, C, R, K, out, work):
    """Theorem 5.5.1: mu = k . eta with mu affine in tau; K = (k1..k4, the psi table)."""
    x1, x2, x3, x4, alpha, beta, d11 = xi_alpha_beta(g, C, q[0], q[1], qd[0], qd[1])
    d12, d22, h1, h2, dd11 = g[1], g[2], g[4], g[5], g[3]
    m = int(C[0])
    ddd11 = g[10 + 3 * m]
    det = d11 * d22 - d12 * d12
    e5, e6, e7, e8, mu0 = _eta(t, x1, x2, x3, x4, alpha, beta, 0.0, d11, d12, h1, h2, det, dd11, ddd11, qd[1], K, R,
                               work)
    _, _, _, _, mu1 = _eta(t, x1, x2, x3, x4, alpha, beta, 1.0, d11, d12, h1, h2, det, dd11, ddd11, qd[1], K, R, work)
    b = mu1 - mu0
    if b == 0.0 or not math.isfinite(b):
        out[0] = math.nan
        return
    out[0] = ((K[0] * e5 + K[1] * e6 + K[2] * e7 + K[3] * e8) - mu0) / b


def data(parts: list[np.ndarray | list[float]]) -> np.ndarray:
    """Concatenate gains and tables into one K array."""
    return np.concatenate([np.asarray(p, dtype=float).ravel() for p in parts]) if parts else np.zeros(1)


__all__ = ["SPLINE_HEADER", "analytical", "approximate_analytical", "data", "extended_analytical", "lmi", "passive",
           "spline_data", "tilde_analytical"]
