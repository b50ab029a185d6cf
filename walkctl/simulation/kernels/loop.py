"""The closed loop in numba: observer, controller, constrained-joint loop, saturation and plant, composed through
the plugins' kernel addresses (:mod:`walkctl.numerics.kernel_types`).

The system is passed around as three values:

* ``fns``: int64 addresses of the kernels, in the order of the ``F_*`` indices;
* ``dat``: float64 arrays, in the order of the ``D_*`` indices: the plant's and the model's parameters, the
  model's constraints ``C`` (:mod:`walkctl.linearization.kernels`), the reference ``R``, the controller's ``K``,
  the observer's ``O`` and sensor state ``S``, the torque limits, the plant's relabeling (``R`` row-major, then
  ``c``), the walk's numbers (``O_*``), then scratch arrays, one per use, so that no hot path slices an array;
* ``iv``: int64 ``[n, m, nz, wrap, constraints, needs ga, then the coordinate each actuator drives]``; ``wrap``
  is one of ``WRAP_NONE``, ``WRAP_CONSTRAINED``, ``WRAP_DYNAMICS``.
"""

from __future__ import annotations

import math

from ...controllers.embedded import constrained_joint_torques
from ...controllers.saturation import motor_clip
from ...numerics import jit_cache  # noqa: F401  (numba's cache keyed by every kernel source)
from ...numerics.jit import compiled, inlined
from ...numerics.kernel_types import (
    call_accel,
    call_ctrl,
    call_derivative,
    call_dyn,
    call_estimate,
    call_ga,
    call_guard,
    call_impact,
    call_latch,
    call_obs_impact,
    call_push,
)
from ..guards import CONTACT_RESOLUTION

# indices into fns
F_ACCEL, F_GUARD, F_IMPACT, F_PUSH, F_DYN, F_GA, F_CTRL, F_EST, F_DER, F_OIMP, F_LATCH, F_OACCEL = range(12)
# indices into dat: data, then scratch
(D_PLANT, D_MODEL, D_CONS, D_REF, D_K, D_O, D_S, D_LIMITS, D_RELABEL, D_OPTIONS,
 D_G, D_GG, D_CW, D_OW, D_U, D_EST, D_REQ, D_TAU, D_F, D_QDD, D_ACC, D_DYN, D_PTS, D_SOL) = range(24)
N_DATA = D_G
# indices into options
(O_RTOL, O_ATOL, O_MAX_DURATION, O_MIN_HIP, O_MIN_FORWARD, O_SAMPLE_TIME, O_SAMPLE_PERIOD, O_SING_MARGIN,
 O_SING_SCALE, O_SIN_SLOPE, O_COS_SLOPE, O_GUARD_SINGULAR, O_MAX_EVALUATIONS, O_CLOCK_END, O_MAX_RATE) = range(15)
OPT = 15
# indices into iv
I_N, I_M, I_NZ, I_WRAP, I_CONSTRAINTS, I_NEEDS_GA, I_ACTUATED = range(7)
# iv[I_WRAP]: the controller's out is every torque (reading the model's ga); its u goes through the
# constrained-joint loop; or every torque, reading the model robot's dyn (D, h) in g
WRAP_NONE, WRAP_CONSTRAINED, WRAP_DYNAMICS = 0, 1, 2


def scratch_sizes(n: int, m: int, nz: int, ga_size: int, work: int) -> tuple[int, ...]:
    """Sizes of the scratch arrays D_G ... D_SOL."""
    return (ga_size, ga_size, work, work, max(m, 1) + 8, 2 * n, m, m, n, n, n, n * (n + 1) // 2 + n, 4, 2 * n + 4)


@inlined
def estimate(t, x, fns, dat, iv, qh, qdh):
    """(q_hat, qd_hat) into qh, qdh: the observer's estimate, or the true state without an observer."""
    n, nz = iv[I_N], iv[I_NZ]
    if nz == 0:
        for i in range(n):
            qh[i] = x[i]
            qdh[i] = x[n + i]
        return
    est = dat[D_EST]
    call_estimate(fns[F_EST], fns[F_GA], t, x, dat[D_S], dat[D_O], dat[D_MODEL], dat[D_CONS], est, dat[D_OW])
    for i in range(n):
        qh[i] = est[i]
        qdh[i] = est[n + i]


@inlined
def requested_torque(t, qh, qdh, fns, dat, iv, tau):
    """The controller's torques into tau (m,): its u through the constrained-joint loop
    (:func:`walkctl.controllers.embedded.constrained_joint_torques`) when ``wrap``."""
    n, m, wrap = iv[I_N], iv[I_M], iv[I_WRAP]
    g = dat[D_G]
    if wrap == WRAP_DYNAMICS:  # a law of the whole robot reads the model robot's D and h
        g = dat[D_DYN]
        call_dyn(fns[F_DYN], dat[D_MODEL], qh, qdh, g)
    elif iv[I_NEEDS_GA] != 0:
        call_ga(fns[F_GA], dat[D_MODEL], dat[D_CONS], qh[0], qh[1], qdh[0], qdh[1], g)
    u = dat[D_U]
    tc = min(t, dat[D_OPTIONS][O_CLOCK_END])  # the controller's clock stops at hold_after T (reference_end: hold)
    call_ctrl(fns[F_CTRL], tc, qh, qdh, g, dat[D_CONS], dat[D_REF], dat[D_K], u, dat[D_CW])
    if wrap != WRAP_CONSTRAINED:
        for j in range(m):
            tau[j] = u[j]
        return
    dyn = dat[D_DYN]
    call_dyn(fns[F_DYN], dat[D_MODEL], qh, qdh, dyn)
    constrained_joint_torques(u[0], qh, qdh, g, dat[D_CONS], dyn, n, iv[I_CONSTRAINTS], dat[D_ACC], tau)


@inlined
def saturate(tau_req, dat, tau):
    """The applied torques: the saturation's law (:func:`walkctl.controllers.saturation.motor_clip`)."""
    motor_clip(tau_req, dat[D_LIMITS], tau, dat[D_U])


@inlined
def rhs(t, x, out, fns, dat, iv):
    """x' of the closed loop: plant (q, qd) then the observer's state."""
    n, m, nz = iv[I_N], iv[I_M], iv[I_NZ]
    est = dat[D_EST]
    qh = est[:n]
    qdh = est[n:]
    if nz == 0:
        for i in range(n):
            qh[i] = x[i]
            qdh[i] = x[n + i]
    else:
        call_estimate(fns[F_EST], fns[F_GA], t, x, dat[D_S], dat[D_O], dat[D_MODEL], dat[D_CONS], est, dat[D_OW])
    req = dat[D_REQ]
    tau = dat[D_TAU]
    requested_torque(t, qh, qdh, fns, dat, iv, req)
    saturate(req, dat, tau)
    f = dat[D_F]
    for i in range(n):
        f[i] = 0.0
    for j in range(m):
        f[iv[I_ACTUATED + j]] = tau[j]
    qdd = dat[D_QDD]
    call_accel(fns[F_ACCEL], dat[D_PLANT], x, f, qdd)
    for i in range(n):
        out[i] = x[n + i]
        out[n + i] = qdd[i]
    if nz > 0:
        zd = dat[D_SOL]
        call_derivative(fns[F_DER], fns[F_GA], fns[F_OACCEL], t, x, tau, dat[D_S], dat[D_O], dat[D_MODEL], dat[D_CONS], zd,
                        dat[D_OW])
        for i in range(nz):
            out[2 * n + i] = zd[i]


@inlined
def sample_outputs(t, x, fns, dat, iv, req, tau, qh, qdh):
    """What the recorder stores at a sample: requested and applied torques and the estimates."""
    estimate(t, x, fns, dat, iv, qh, qdh)
    requested_torque(t, qh, qdh, fns, dat, iv, req)
    saturate(req, dat, tau)


@inlined
def guards(t, x, fns, dat, iv, g):
    """Guard values: g[0] swing-foot height (impact), g[1] hip height above its minimum, g[2] the relative
    det(Phi_2) above its margin (the singular set of the linearization), g[3] the rate bound above the largest
    |qd_j| (:class:`walkctl.simulation.guards.RateBound`); returns the swing foot's forward distance, which
    decides whether a crossing is an impact."""
    o = dat[D_OPTIONS]
    pts = dat[D_PTS]
    call_guard(fns[F_GUARD], dat[D_PLANT], x, pts)
    s, c = o[O_SIN_SLOPE], o[O_COS_SLOPE]
    g[0] = pts[0] * s + pts[1] * c
    if abs(g[0]) < CONTACT_RESOLUTION:
        g[0] = 0.0
    g[1] = pts[2] * s + pts[3] * c - o[O_MIN_HIP]
    if o[O_GUARD_SINGULAR] != 0.0:
        gg = dat[D_GG]
        call_ga(fns[F_GA], dat[D_MODEL], dat[D_CONS], x[0], x[1], 0.0, 0.0, gg)
        det = gg[0] * gg[8] - gg[1] * gg[7]
        g[2] = abs(det / o[O_SING_SCALE]) - o[O_SING_MARGIN]
    else:
        g[2] = 1.0
    n = iv[I_N]
    rate = 0.0
    for i in range(n):
        rate = max(rate, abs(x[n + i]))
    g[3] = o[O_MAX_RATE] - rate
    return pts[0] * c - pts[1] * s


@compiled
def apply_impact(x, fns, dat, iv, out):
    """Rigid impact (2.36) and relabeling of the plant; the observer's state through its own impact map."""
    n, nz = iv[I_N], iv[I_NZ]
    sol = dat[D_SOL]
    call_impact(fns[F_IMPACT], dat[D_PLANT], x[:n], x[n:2 * n], sol)
    rl = dat[D_RELABEL]
    for i in range(n):
        a = rl[n * n + i]
        b = 0.0
        for j in range(n):
            a += rl[i * n + j] * x[j]
            b += rl[i * n + j] * sol[j]
        out[i] = a
        out[n + i] = b
    if nz > 0:
        call_obs_impact(fns[F_OIMP], fns[F_GA], fns[F_IMPACT], x, dat[D_S], dat[D_O], dat[D_MODEL], dat[D_CONS],
                        out[2 * n:], dat[D_OW])


@compiled
def apply_push(x, fns, dat, iv, px, py):
    """qd += D^-1 J_hip^T P: an impulse (px, py) [N s] at the hip; the observer's state does not jump."""
    n = iv[I_N]
    basis = dat[D_SOL]
    call_push(fns[F_PUSH], dat[D_PLANT], x[:n], basis)
    for i in range(n):
        x[n + i] += basis[2 * i] * px + basis[2 * i + 1] * py


@compiled
def latch(t_global, x, fns, dat, iv):
    """Sample the observer's sensors at the global time t_global."""
    if iv[I_NZ] > 0:
        call_latch(fns[F_LATCH], t_global, x, dat[D_S], dat[D_O])


@compiled
def finite(v):
    for a in v:
        if not math.isfinite(a):
            return False
    return True
