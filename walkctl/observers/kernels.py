"""numba kernels of the observers of Chapter 6 and their sensors, for the compiled engine.

Observer data ``O``: ``[kind-specific header, then the sensors, then the relabeling of the model robot, then
the noise tables]``; the sensors' held samples live in the state ``S``.  Each kernel mirrors the Python
observer (:mod:`.reduced`, :mod:`.high_gain`) and sensor (:mod:`.sensors`) line by line.

Sensor rows (:data:`SENSOR_ROW` floats): kind (0 angle encoder, 1 rate sensor, 2 laser triangulation),
joint, bias, noise std, sample rate (0: continuous), leg length, mounting angle, offset and length of its
noise table (standard normals of samples 0, 1, ...).
"""

from __future__ import annotations

import math

import numpy as np
from numba import cfunc, njit

from ..linearization.kernels import xi_alpha_beta
from ..numerics import jit_cache  # noqa: F401  (numba's cache keyed by every kernel source)
from ..numerics.kernel_types import (
    OBS_DERIVATIVE,
    OBS_ESTIMATE,
    OBS_IMPACT,
    OBS_LATCH,
    call_accel,
    call_ga,
    call_impact,
)
from ..numerics.kernels import gamma_eval

SENSOR_ROW = 9
# header of O: [kind, n, n_sensors, sensors offset, relabel offset, gains (4), bounds offset (0: none), constrained,
# robot offset (0: none)]; at the robot offset: the number of its parameters, the parameters, the number of its
# actuated joints, their indices
H_KIND, H_N, H_NS, H_SENS, H_RELABEL, H_GAIN, H_BOUNDS, H_CONSTRAINED, H_ROBOT = 0, 1, 2, 3, 4, 5, 9, 10, 11
HEADER = 12
#: layout of an observer kernel's scratch: the ga output in work[:W_EST], then the estimate (2n), the mapped
#: state (2n), a copy of the estimate (2n) and the impact solution (n + 4)
W_EST = 64


@njit(cache=True, _nrt=False)
def _signal(O, r, x, n):
    kind = int(O[r])
    j = int(O[r + 1])
    if kind == 0:
        return x[j]
    if kind == 1:
        return x[n + j]
    l, a = O[r + 5], O[r + 6]
    qt = x[0] + math.pi / 2
    return l * math.sin(qt) / math.sin(qt - a)


@njit(cache=True, _nrt=False)
def _to_state(O, r, y):
    if int(O[r]) != 2:
        return y
    l, a = O[r + 5], O[r + 6]
    rr = math.sqrt(l * l + y * y - 2 * l * y * math.cos(a))
    base = math.asin(min(1.0, y * math.sin(a) / rr))
    return (base if y >= l / math.cos(a) else math.pi - base) - math.pi / 2


@njit(cache=True, _nrt=False)
def read(O, S, i, x, n):
    """Sensor i's output in state units: continuous, or the value held since its last sample."""
    r = int(O[H_SENS]) + SENSOR_ROW * i
    if O[r + 4] == 0.0:
        return _to_state(O, r, _signal(O, r, x, n) + O[r + 2])
    return _to_state(O, r, S[i])


@cfunc(OBS_LATCH, cache=True, _nrt=False)
def latch(t_global, x, S, O):
    """Sample every sampled sensor: signal + bias + the noise of sample floor(t rate + 1e-9)."""
    n = int(O[H_N])
    for i in range(int(O[H_NS])):
        r = int(O[H_SENS]) + SENSOR_ROW * i
        rate = O[r + 4]
        if rate == 0.0:
            continue
        k = int(math.floor(t_global * rate + 1e-9))
        noise = 0.0
        if O[r + 3] != 0.0:
            off, length = int(O[r + 7]), int(O[r + 8])
            noise = O[r + 3] * O[off + k] if k < length else math.nan
        S[i] = _signal(O, r, x, n) + O[r + 2] + noise


@njit(cache=True, _nrt=False)
def _solve2(a, b, c, d, u, v):
    det = a * d - b * c
    return (d * u - b * v) / det, (a * v - c * u) / det


# ------------------------------------------------------------------------------- reduced (6.1.1)
@njit(cache=True, _nrt=False)
def _reduced_estimate(ga, x, S, O, P, C, out, work):
    n = int(O[H_N])
    k2, k4 = O[H_GAIN], O[H_GAIN + 1]
    q1m, q2m = read(O, S, 0, x, n), read(O, S, 1, x, n)
    g = work[0:W_EST]
    call_ga(ga, P, C, q1m, q2m, 0.0, 0.0, g)
    x1 = q1m + gamma_eval(C, int(C[3]), q2m)
    x3 = g[6]
    xh2 = x[2 * n] + k2 * x1
    xh4 = x[2 * n + 1] + k4 * x3
    a, b = _solve2(g[0], g[1], g[7], g[8], xh2, xh4)
    out[0], out[1], out[n], out[n + 1] = q1m, q2m, a, b
    return x1, x3


@cfunc(OBS_ESTIMATE, cache=True, _nrt=False)
def reduced_estimate(ga, t, x, S, O, P, C, out, work):
    _reduced_estimate(ga, x, S, O, P, C, out, work)


@cfunc(OBS_DERIVATIVE, cache=True, _nrt=False)
def reduced_derivative(ga, accel, t, x, tau, S, O, P, C, out, work):
    n = int(O[H_N])
    est = work[W_EST:W_EST + 2 * n]
    _reduced_estimate(ga, x, S, O, P, C, est, work)
    g = work[0:W_EST]
    call_ga(ga, P, C, est[0], est[1], est[n], est[n + 1], g)
    x1, x2, x3, x4, alpha, beta, d11 = xi_alpha_beta(g, C, est[0], est[1], est[n], est[n + 1])
    k2, k4 = O[H_GAIN], O[H_GAIN + 1]
    z0, z1 = x[2 * n], x[2 * n + 1]
    out[0] = x3 - k2 * k2 * x1 / d11 - k2 * z0 / d11
    out[1] = alpha * tau[0] + beta - k4 * k4 * x3 - k4 * z1


@njit(cache=True, _nrt=False)
def _impact_scratch(est, work, n):
    """Views (q+, qd+, q_hat, qd_hat) in work, the estimate copied into the last two."""
    qp = work[W_EST + 2 * n:W_EST + 3 * n]
    qdp = work[W_EST + 3 * n:W_EST + 4 * n]
    qh = work[W_EST + 4 * n:W_EST + 5 * n]
    qdh = work[W_EST + 5 * n:W_EST + 6 * n]
    for i in range(n):
        qh[i] = est[i]
        qdh[i] = est[n + i]
    return qp, qdp, qh, qdh


@njit(cache=True, _nrt=False)
def _impact_model(imp, P, O, qh, qdh, out_q, out_qd, work):
    """The model robot's impact map (2.36) and relabeling at the estimated state."""
    n = int(O[H_N])
    sol = work[W_EST + 6 * n:W_EST + 7 * n + 4]
    call_impact(imp, P, qh, qdh, sol)
    r = int(O[H_RELABEL])
    for i in range(n):
        a = O[r + n * n + i]
        b = 0.0
        for j in range(n):
            a += O[r + i * n + j] * qh[j]
            b += O[r + i * n + j] * sol[j]
        out_q[i] = a
        out_qd[i] = b


@cfunc(OBS_IMPACT, cache=True, _nrt=False)
def reduced_impact(ga, imp, x, S, O, P, C, out, work):
    n = int(O[H_N])
    est = work[W_EST:W_EST + 2 * n]
    _reduced_estimate(ga, x, S, O, P, C, est, work)
    qp, qdp, qh, qdh = _impact_scratch(est, work, n)
    _impact_model(imp, P, O, qh, qdh, qp, qdp, work)
    g = work[0:W_EST]
    call_ga(ga, P, C, qp[0], qp[1], qdp[0], qdp[1], g)
    x1, x2, x3, x4, _, _, _ = xi_alpha_beta(g, C, qp[0], qp[1], qdp[0], qdp[1])
    out[0] = x2 - O[H_GAIN] * x1
    out[1] = x4 - O[H_GAIN + 1] * x3


# ------------------------------------------------------------------------------- high gain (6.1.2-6.1.3)
@njit(cache=True, _nrt=False)
def _q1_from_s(ga, P, C, s, q2, work):
    g = work[0:W_EST]
    call_ga(ga, P, C, 0.0, q2, 0.0, 0.0, g)
    b = g[6]
    call_ga(ga, P, C, 0.5 * math.pi, q2, 0.0, 0.0, g)
    a = g[6]
    r, phase = math.hypot(a, b), math.atan2(b, a)
    return math.asin(max(-1.0, min(1.0, s / r))) - phase


@njit(cache=True, _nrt=False)
def _high_gain_estimate(ga, x, S, O, P, C, out, work):
    """q_hat, qd_hat: the sensors' angles and rates, q1 from eta3 = s(q1, q2) (and qd2 from Phi_2 without
    constraints)."""
    n = int(O[H_N])
    constrained = O[H_CONSTRAINED] != 0.0
    nz = 2 * n
    q2 = read(O, S, 0, x, n)
    if constrained:
        rates0 = n - 1  # angles: hip and the constrained joints; then the rates of every joint
        qd1 = read(O, S, rates0, x, n)
    else:
        qd1 = read(O, S, 1, x, n)
    eta2, eta3, eta4 = x[nz + 1], x[nz + 2], x[nz + 3]
    off = int(O[H_BOUNDS])
    if off > 0:  # the estimates the model terms see, clipped (HighGainObserver.clipped)
        eta2 = min(max(eta2, O[off]), O[off + 1])
        eta3 = min(max(eta3, O[off + 2]), O[off + 3])
        eta4 = min(max(eta4, O[off + 4]), O[off + 5])
    q1 = _q1_from_s(ga, P, C, eta3, q2, work)
    if constrained:
        out[0] = q1
        for i in range(n - 1):
            out[1 + i] = read(O, S, i, x, n)
        for i in range(n):
            out[n + i] = read(O, S, n - 1 + i, x, n)
        return
    g = work[0:W_EST]
    call_ga(ga, P, C, q1, q2, 0.0, 0.0, g)
    _, b = _solve2(g[0], g[1], g[7], g[8], eta2, eta4)
    out[0], out[1], out[n], out[n + 1] = q1, q2, qd1, b


@cfunc(OBS_ESTIMATE, cache=True, _nrt=False)
def high_gain_estimate(ga, t, x, S, O, P, C, out, work):
    _high_gain_estimate(ga, x, S, O, P, C, out, work)


@cfunc(OBS_DERIVATIVE, cache=True, _nrt=False)
def high_gain_derivative(ga, accel, t, x, tau, S, O, P, C, out, work):
    n = int(O[H_N])
    est = work[W_EST:W_EST + 2 * n]
    _high_gain_estimate(ga, x, S, O, P, C, est, work)
    q2m, qd1m = est[1], est[n]
    g = work[0:W_EST]
    call_ga(ga, P, C, est[0], q2m, est[n], est[n + 1], g)
    _, _, _, _, alpha, beta, d11 = xi_alpha_beta(g, C, est[0], q2m, est[n], est[n + 1])
    u = tau[0]
    m = int(C[0])
    if O[H_CONSTRAINED] != 0.0:
        for k in range(m):
            u += g[11 + 3 * k] * tau[1 + k]
    z = x[2 * n:]
    r = gamma_eval(C, int(C[3]), q2m) - z[0]
    L0, L1, L2, L3 = O[H_GAIN], O[H_GAIN + 1], O[H_GAIN + 2], O[H_GAIN + 3]
    out[0] = -L0 * r + z[1] / d11 - qd1m
    out[1] = -L1 * r + z[2]
    out[2] = -L2 * r + z[3]
    out[3] = -L3 * r + beta + alpha * u
    off = int(O[H_ROBOT])
    if off > 0:  # dynamics: robot (HighGainObserver.off_constraint_terms): + Phi_2 (qdd_robot - qdd_embedded)
        d12, d22, h1, h2, ds1, ds2 = g[1], g[2], g[4], g[5], g[7], g[8]
        det = d11 * d22 - d12 * d12
        m1 = (-d22 * h1 - d12 * (u - h2)) / det
        m2 = (d11 * (u - h2) + d12 * h1) / det
        n_par = int(O[off])
        act = off + 1 + n_par
        xs = work[W_EST + 2 * n:W_EST + 4 * n]
        f = work[W_EST + 4 * n:W_EST + 5 * n]
        qdd = work[W_EST + 5 * n:W_EST + 6 * n]
        for i in range(2 * n):
            xs[i] = est[i]
        for i in range(n):
            f[i] = 0.0
        for j in range(int(O[act])):
            f[int(O[act + 1 + j])] = tau[j]
        call_accel(accel, O[off + 1:act], xs, f, qdd)
        a1, a2 = qdd[0] - m1, qdd[1] - m2
        out[1] += d11 * a1 + d12 * a2
        out[3] += ds1 * a1 + ds2 * a2


@cfunc(OBS_IMPACT, cache=True, _nrt=False)
def high_gain_impact(ga, imp, x, S, O, P, C, out, work):
    n = int(O[H_N])
    est = work[W_EST:W_EST + 2 * n]
    _high_gain_estimate(ga, x, S, O, P, C, est, work)
    qp, qdp, qh, qdh = _impact_scratch(est, work, n)
    _impact_model(imp, P, O, qh, qdh, qp, qdp, work)
    g = work[0:W_EST]
    call_ga(ga, P, C, qp[0], qp[1], qdp[0], qdp[1], g)
    _, x2, x3, x4, _, _, _ = xi_alpha_beta(g, C, qp[0], qp[1], qdp[0], qdp[1])
    out[0] = gamma_eval(C, int(C[3]), qp[1])
    out[1], out[2], out[3] = x2, x3, x4


# ------------------------------------------------------------------------------- no observer
@cfunc(OBS_ESTIMATE, cache=True, _nrt=False)
def none_estimate(ga, t, x, S, O, P, C, out, work):
    pass


@cfunc(OBS_DERIVATIVE, cache=True, _nrt=False)
def none_derivative(ga, accel, t, x, tau, S, O, P, C, out, work):
    pass


@cfunc(OBS_IMPACT, cache=True, _nrt=False)
def none_impact(ga, imp, x, S, O, P, C, out, work):
    pass


@cfunc(OBS_LATCH, cache=True, _nrt=False)
def none_latch(t_global, x, S, O):
    pass


# ------------------------------------------------------------------------------- data
def sensor_rows(sensors: list, noise_samples: int) -> tuple[list[float], list[np.ndarray]]:
    """Rows of the sensors (in the order the kernel reads them) and their noise tables."""
    from .sensors import Encoder, LaserTriangulation, RateSensor

    rows: list[float] = []
    tables: list[np.ndarray] = []
    for s in sensors:
        kind = 2 if isinstance(s, LaserTriangulation) else (1 if isinstance(s, RateSensor) else 0)
        assert isinstance(s, (Encoder, LaserTriangulation))
        table = (np.array([s.noise(k) / s.noise_std for k in range(noise_samples)])
                 if s.noise_std > 0 and s.sample_rate else np.zeros(0))
        rows += [float(kind), float(getattr(s, "joint", 0)), s.bias, s.noise_std, s.sample_rate or 0.0,
                 float(getattr(s, "l", 0.0)), float(getattr(s, "alpha", 0.0)), -1.0, float(len(table))]
        tables.append(table)
    return rows, tables


def observer_data(kind: int, n: int, gains: list[float], constrained: bool, sensors: list, relabel: np.ndarray,
                  noise_samples: int, bounds: np.ndarray | None = None,
                  robot: tuple[np.ndarray, tuple[int, ...]] | None = None) -> np.ndarray:
    """The array O of an observer; the noise-table offsets are filled in here.  ``bounds`` (3, 2), the
    high-gain observer's clipping of eta2..eta4, go after the noise tables, at the offset O[H_BOUNDS] (0: none);
    ``robot`` (its parameter vector and actuated joints), whose accel the derivative calls, last, at O[H_ROBOT]."""
    rows, tables = sensor_rows(sensors, noise_samples)
    head = [float(kind), float(n), float(len(sensors)), float(HEADER), 0.0] + list(gains) + [0.0] * (4 - len(gains))
    head += [0.0, 1.0 if constrained else 0.0, 0.0]
    head = head[:HEADER]
    sens_off = HEADER
    relabel_off = sens_off + len(rows)
    head[H_RELABEL] = float(relabel_off)
    noise_off = relabel_off + relabel.size
    for i, t in enumerate(tables):
        r = SENSOR_ROW * i
        rows[r + 7] = float(noise_off)
        noise_off += len(t)
    if bounds is not None:
        head[H_BOUNDS] = float(noise_off)
    tail = [np.asarray(bounds, dtype=float).ravel()] if bounds is not None else []
    if robot is not None:
        params, actuated = robot
        head[H_ROBOT] = float(noise_off + sum(t.size for t in tail))
        tail.append(np.concatenate(([float(params.size)], np.asarray(params, dtype=float), [float(len(actuated))],
                                    np.asarray(actuated, dtype=float))))
    return np.concatenate((np.array(head), np.array(rows), relabel, *tables, *tail))
