"""The hybrid walk in cached numba functions: the compiled twin of :func:`walkctl.simulation.simulate_walk`.

It follows the reference engine step by step: each integration piece is a
fresh DOP853 solve (initial step selection included), cut at the sensors'
sample instants; after every accepted step the guards are evaluated, a sign
change is located by Brent's method on the dense output, and the earliest
terminal event ends the piece; a ground crossing behind the stance foot is
rejected and integrated past by 1e-7 s; samples are recorded on the grid
``t0 + i sample_time`` before the piece's end (a point within 1e-9 of a sample
time of the end left to it) plus the end, as the reference engine's
``engines.scipy._sample_times``, from the step whose interval holds them.  Status codes: :data:`STATUS`.  A step over its
evaluation budget ends the walk at the accepted state before it (the
reference engine's ``_EvaluationBudget``).

Everything here runs without numba's reference counting (``_nrt=False``):
the arrays are allocated by the caller (:func:`walk_buffers`), and
incrementing and decrementing the counts of the arrays passed around took
two thirds of the time.  When the sample buffers are full the walk stops with
status ``overflow`` and the driver runs it again with larger ones.  The walk
releases the GIL, so walks with their own buffers and scratch arrays run in
parallel threads.
"""

from __future__ import annotations

import math

import numpy as np

from ...numerics import (
    Array,
    IntArray,
    jit_cache,  # noqa: F401  (numba's cache keyed by every kernel source)
)
from ...numerics.jit import compiled, inlined, released
from . import dop853 as rk
from .loop import (
    D_OPTIONS,
    O_ATOL,
    O_MAX_DURATION,
    O_MAX_EVALUATIONS,
    O_MIN_FORWARD,
    O_RTOL,
    O_SAMPLE_PERIOD,
    O_SAMPLE_TIME,
    apply_impact,
    apply_push,
    guards,
    latch,
    rhs,
    sample_outputs,
)

STATUS = ("completed", "no_impact", "fell", "singular", "integration_failed", "section_missed", "overflow", "diverged")
S_COMPLETED, S_NO_IMPACT, S_SECTION_MISSED, S_OVERFLOW = 0, 1, 5, 6
# outcomes of a phase
PH_IMPACT, PH_LIMIT, PH_FELL, PH_SINGULAR, PH_FAILED, PH_DIVERGED = 0, 1, 2, 3, 4, 7
# outcomes of a piece
P_DONE, P_FIRED, P_FAILED, P_FULL = 0, 1, 2, 3
N_GUARDS = 4
#: the guards' directions (scipy's ``event.direction``): impact and hip falling, singular set either way, a joint
#: rate rising to its bound
DIRECTION = np.array([-1.0, -1.0, 0.0, -1.0])
REARM_TIME = 1e-7
BRENT_ITER = 100
# counters: samples, impacts, sections, the last step with a section state, evaluations, evaluations when the
# step began, and whether a step exceeded its evaluation budget
C_NS, C_NIMP, C_NSEC, C_FOUND, C_NFEV, C_STEP0, C_STIFF = range(7)


#: the sample buffers of :func:`walk_buffers`: t, x, tau, tau requested, q_hat, qd_hat, step, t_step
Records = tuple[Array, Array, Array, Array, Array, Array, IntArray, Array]
#: the impact rows, the section states and their steps
Events = tuple[Array, Array, IntArray]


def walk_buffers(capacity: int, steps: int, n: int, m: int, nz: int
                 ) -> tuple[Records, Events, tuple[Array, ...], tuple[IntArray]]:
    """The arrays :func:`walk_kernel` writes: samples (``capacity`` rows), impacts, sections, scratch, counters."""
    dim = 2 * n + nz
    rec = (np.empty(capacity), np.empty((capacity, dim)), np.empty((capacity, m)), np.empty((capacity, m)),
           np.empty((capacity, n)), np.empty((capacity, n)), np.empty(capacity, np.int64), np.empty(capacity))
    events = (np.empty((steps + 1, 1 + 4 * n)), np.empty((steps + 2, dim)), np.empty(steps + 2, np.int64))
    work = (np.empty((rk.N_EXTENDED, dim)), np.empty((rk.POWER, dim)), np.empty(dim), np.empty(dim), np.empty(dim),
            np.empty(dim), np.empty(dim), np.empty(dim), np.empty(N_GUARDS), np.empty(N_GUARDS), np.empty(m),
            np.empty(m), np.empty(n), np.empty(n))
    counters = np.zeros(7, np.int64)
    counters[C_FOUND] = -1  # the last step whose section state is recorded
    return rec, events, work, (counters,)


@compiled
def _rhs_once(t, x, out, fns, dat, iv):
    """:func:`.loop.rhs` out of line, for the calls outside the steps (inlining every call site of the
    closed loop multiplies the compile time; only the steps' stages need it inline)."""
    rhs(t, x, out, fns, dat, iv)


@compiled
def _guards_once(t, x, fns, dat, iv, g):
    """:func:`.loop.guards` out of line (once per accepted step)."""
    return guards(t, x, fns, dat, iv, g)


@compiled
def _rk_step(t, y, f, h, K, y_new, f_new, tmp, fns, dat, iv, rtol, atol):
    """One DOP853 step of size h from (t, y) with f = rhs(t, y): y_new, f_new, the stages in K; its error norm."""
    dim = y.size
    for i in range(dim):
        K[0, i] = f[i]
    for s in range(1, rk.N_STAGES + 1):  # the stages, then f at the solution: one call site of the inlined rhs
        if s < rk.N_STAGES:
            rk.stage_input(K, s, y, h, tmp)
            ts, src, dst = t + rk.C[s] * h, tmp, K[s]
        else:
            rk.solution(K, y, h, y_new)
            ts, src, dst = t + h, y_new, f_new
        rhs(ts, src, dst, fns, dat, iv)
    for i in range(dim):
        K[rk.N_STAGES, i] = f_new[i]
    return rk.error_norm(K, h, y, y_new, rtol, atol)


@compiled
def _dense(t, h, y_old, y_new, f_new, K, F, tmp, fns, dat, iv):
    """The three extra stages and the coefficients F of the dense output of the step just taken."""
    for s in range(rk.N_STAGES + 1, rk.N_EXTENDED):
        rk.stage_input(K, s, y_old, h, tmp)
        rhs(t + rk.C[s] * h, tmp, K[s], fns, dat, iv)
    rk.dense_coefficients(K, y_old, y_new, f_new, h, F)


@inlined
def _event_value(i, t, x, fns, dat, iv, g):
    _guards_once(t, x, fns, dat, iv, g)
    return g[i]


@compiled
def _brentq(i, F, t_old, h, y_old, a, b, fns, dat, iv, tmp, g):
    """scipy's brentq (xtol = rtol = 4 eps) on guard i along the dense output."""
    xtol = 4 * rk.EPS
    rtol = 4 * rk.EPS
    xpre, xcur = a, b
    rk.dense_eval(F, t_old, h, y_old, xpre, tmp)
    fpre = _event_value(i, xpre, tmp, fns, dat, iv, g)
    rk.dense_eval(F, t_old, h, y_old, xcur, tmp)
    fcur = _event_value(i, xcur, tmp, fns, dat, iv, g)
    if fpre == 0:
        return xpre
    if fcur == 0:
        return xcur
    xblk = 0.0
    fblk = 0.0
    spre = 0.0
    scur = 0.0
    for _ in range(BRENT_ITER):
        if fpre != 0 and fcur != 0 and (math.copysign(1.0, fpre) != math.copysign(1.0, fcur)):
            xblk = xpre
            fblk = fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre = xcur
            xcur = xblk
            xblk = xpre
            fpre = fcur
            fcur = fblk
            fblk = fpre
        delta = (xtol + rtol * abs(xcur)) / 2
        sbis = (xblk - xcur) / 2
        if fcur == 0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):
                spre = scur
                scur = stry
            else:
                spre = sbis
                scur = sbis
        else:
            spre = sbis
            scur = sbis
        xpre = xcur
        fpre = fcur
        if abs(scur) > delta:
            xcur += scur
        else:
            xcur += delta if sbis > 0 else -delta
        rk.dense_eval(F, t_old, h, y_old, xcur, tmp)
        fcur = _event_value(i, xcur, tmp, fns, dat, iv, g)
    return xcur


@compiled
def _record(rec, work, cnt, t_local, t_offset, x, k, fns, dat, iv):
    """One sample: time, state, torques and estimates at controller time t_local of step k."""
    ts, xs, reqs, taus, qhs, qdhs, stp, tst = rec
    req, tau, qh, qdh = work[10], work[11], work[12], work[13]
    i = cnt[C_NS]
    ts[i] = t_offset + t_local
    tst[i] = t_local
    stp[i] = k
    for j in range(x.size):
        xs[i, j] = x[j]
    sample_outputs(t_local, x, fns, dat, iv, req, tau, qh, qdh)
    for j in range(req.size):
        reqs[i, j] = req[j]
        taus[i, j] = tau[j]
    for j in range(qh.size):
        qhs[i, j] = qh[j]
        qdhs[i, j] = qdh[j]
    cnt[C_NS] = i + 1


@compiled
def _piece(t0, t_seg, y, events, k, t_offset, section_time, rec, evs, work, cnt, fns, dat, iv):
    """A fresh DOP853 solve from (t0, y) to t_seg, as one ``solve_ivp`` call of the reference engine.

    Records its samples, and the section state of step k if it falls inside; stops at the first guard that
    fires when ``events``.  y becomes the final state.  Returns (outcome, t, guard that fired).
    """
    K, F, y_new, f, f_new, tmp, tmp2, y_old, g, g_new = work[:10]
    sections, section_steps = evs[1], evs[2]
    o = dat[D_OPTIONS]
    rtol, atol, dt = o[O_RTOL], o[O_ATOL], o[O_SAMPLE_TIME]
    dim = y.size
    room = rec[0].shape[0]
    if cnt[C_NS] + int((t_seg - t0) / dt) + 4 > room:
        return P_FULL, t0, -1
    _rhs_once(t0, y, f, fns, dat, iv)
    cnt[C_NFEV] += 1
    t = t0
    h_abs = rk.first_trial_step(t, y, f, t_seg, rtol, atol)
    if h_abs > 0.0:
        for i in range(dim):
            tmp[i] = y[i] + h_abs * f[i]
        _rhs_once(t + h_abs, tmp, f_new, fns, dat, iv)
        cnt[C_NFEV] += 1
        h_abs = rk.initial_step(t, y, f, f_new, h_abs, t_seg, rtol, atol)
    if events:
        _guards_once(t, y, fns, dat, iv, g)
    first = cnt[C_NS]
    _record(rec, work, cnt, t0, t_offset, y, k, fns, dat, iv)  # the grid's first point, t0 itself
    delta = (t0 + dt) - t0  # numpy.arange's step
    grid_i = 1
    outcome, fired = P_DONE, -1
    t_old, h = t0, 0.0
    while t != t_seg:  # t == t_seg at once: an empty interval, finished without a step
        # ---- one step (scipy's RungeKutta._step_impl)
        ms = rk.min_step(t)
        if h_abs < ms:
            h_abs = ms
        rejected = False
        accepted = False
        while h_abs >= ms:
            t_new = t + h_abs
            if t_new - t_seg > 0:
                t_new = t_seg
            h = t_new - t
            h_abs = abs(h)
            err = _rk_step(t, y, f, h, K, y_new, f_new, tmp, fns, dat, iv, rtol, atol)
            cnt[C_NFEV] += rk.N_STAGES
            h_abs *= rk.step_factor(err, rejected)
            if err < 1.0:
                accepted = True
                break
            rejected = True
        if not accepted:
            outcome = P_FAILED
            break
        for i in range(dim):
            y_old[i] = y[i]
        _dense(t, h, y_old, y_new, f_new, K, F, tmp, fns, dat, iv)
        cnt[C_NFEV] += 3
        # too stiff to integrate: end the walk at the step's start, y, where the reference engine's budget event
        # has its root (it counts this step's evaluations, the dense output's included, as here)
        if cnt[C_NFEV] - cnt[C_STEP0] > o[O_MAX_EVALUATIONS]:
            cnt[C_STIFF] = 1
            outcome = P_FAILED
            break
        t_old = t
        t = t_new
        for i in range(dim):
            y[i] = y_new[i]
            f[i] = f_new[i]
        # ---- events on the accepted step (scipy's find_active_events, then the earliest root)
        root = np.inf
        if events:
            _guards_once(t, y, fns, dat, iv, g_new)
            # every guard's crossing is decided on the step's end values before any root is sought: _brentq
            # evaluates the guards into g, which would hide a later guard's crossing found earlier in time
            active = 0
            for e in range(N_GUARDS):
                up = g[e] <= 0 and g_new[e] >= 0
                down = g[e] >= 0 and g_new[e] <= 0
                d = DIRECTION[e]
                if (up and d > 0) or (down and d < 0) or ((up or down) and d == 0):
                    active |= 1 << e
            for e in range(N_GUARDS):
                if (active >> e) & 1:
                    r = _brentq(e, F, t_old, h, y_old, t_old, t, fns, dat, iv, tmp2, g)
                    if r < root:
                        root = r
                        fired = e
            for e in range(N_GUARDS):
                g[e] = g_new[e]
        t_stop = t if fired < 0 else root
        # ---- samples on the grid inside (t_old, t_stop], from this step's interpolant
        while True:
            ti = t0 + grid_i * delta
            if not ti <= t_stop:
                break
            rk.dense_eval(F, t_old, h, y_old, ti, tmp)
            _record(rec, work, cnt, ti, t_offset, tmp, k, fns, dat, iv)
            grid_i += 1
        if section_time == section_time and cnt[C_FOUND] < k and t_old <= section_time <= t_stop:
            rk.dense_eval(F, t_old, h, y_old, section_time, tmp)
            for i in range(dim):
                sections[cnt[C_NSEC], i] = tmp[i]
            section_steps[cnt[C_NSEC]] = k
            cnt[C_NSEC] += 1
            cnt[C_FOUND] = k
        if fired >= 0:
            rk.dense_eval(F, t_old, h, y_old, root, y)
            t = root
            outcome = P_FIRED
            break
    # the reference engine's grid (engines.scipy._sample_times) has ceil((t - t0) / dt - 1e-9) points, a point within
    # 1e-9 dt of the end left to the end: drop those past it, then add the end
    n_grid = max(0, int(math.ceil((t - t0) / dt - 1e-9)))
    cnt[C_NS] = first + min(n_grid, cnt[C_NS] - first)
    if cnt[C_NS] == first or rec[0][cnt[C_NS] - 1] - t_offset < t:
        if t > t0 and outcome != P_FAILED:  # as scipy's OdeSolution at its end: the last step's interpolant
            rk.dense_eval(F, t_old, h, y_old, t, tmp2)
        else:  # nothing integrated, or a failed step: h is the rejected step's, so the end is y itself
            for i in range(dim):
                tmp2[i] = y[i]
        _record(rec, work, cnt, t, t_offset, tmp2, k, fns, dat, iv)
    return outcome, t, fired


@inlined  # small: inlined, so that numba does not re-optimize
def _solve(t0, t1, y, events, k, t_offset, section_time, rec, evs, work, cnt, fns, dat, iv):
    """Pieces from t0 to t1 cut at the sensors' sample instants, latching the sensors between them
    (the reference engine's ``_Recorder._solve``).  Returns (outcome, t, guard that fired)."""
    period = dat[D_OPTIONS][O_SAMPLE_PERIOD]
    t = t0
    while True:
        t_seg = t1
        if period > 0.0:
            nxt = (math.floor((t_offset + t) / period + 1e-9) + 1.0) * period - t_offset
            t_seg = min(t1, nxt)
        outcome, t, fired = _piece(t, t_seg, y, events, k, t_offset, section_time, rec, evs, work, cnt, fns, dat,
                                   iv)
        if outcome != P_DONE or t_seg >= t1:
            return outcome, t, fired
        latch(t_offset + t, y, fns, dat, iv)


@inlined  # the whole linked module once more per call level
def _phase(t0, t_limit, y, k, t_offset, section_time, rec, evs, work, cnt, fns, dat, iv):
    """Integrate to the first accepted guard or t_limit (the reference engine's ``_Recorder.phase``).

    Returns (phase outcome or -1 when the buffers are full, t)."""
    min_fwd = dat[D_OPTIONS][O_MIN_FORWARD]
    g = work[8]
    t = t0
    while True:
        outcome, t, fired = _solve(t, t_limit, y, True, k, t_offset, section_time, rec, evs, work, cnt, fns, dat,
                                   iv)
        if outcome == P_FULL:
            return -1, t
        if outcome == P_FAILED:
            return PH_FAILED, t
        if outcome == P_DONE:
            return PH_LIMIT, t
        if fired == 1:
            return PH_FELL, t
        if fired == 2:
            return PH_SINGULAR, t
        if fired == 3:
            return PH_DIVERGED, t
        if _guards_once(t, y, fns, dat, iv, g) > min_fwd:
            return PH_IMPACT, t
        # a crossing behind the stance foot: integrate past it without events, then again with them
        outcome, t, _ = _solve(t, t + REARM_TIME, y, False, k, t_offset, section_time, rec, evs, work, cnt, fns,
                               dat, iv)
        if outcome == P_FULL:
            return -1, t
        if outcome == P_FAILED:
            return PH_FAILED, t


@released
def walk_kernel(fns, dat, iv, y, t_start, steps, pushes, end_at, section_time, rec, evs, work, cnt):
    """Walk ``steps`` steps from y (the state, replaced by the final one) at controller time t_start.

    ``pushes`` rows are (step, time, impulse x, impulse y), sorted by time; ``end_at`` (NaN: none) continues
    after the last impact to that controller time; ``section_time`` (NaN: none) records the state there in
    every step.  The buffers are :func:`walk_buffers`'.  Returns (status code, last step, its time).
    """
    n = iv[0]
    o = dat[D_OPTIONS]
    max_dur = o[O_MAX_DURATION]
    impacts = evs[0]
    tmp = work[5]
    t_offset = -t_start
    latch(0.0, y, fns, dat, iv)
    n_push = pushes.shape[0]
    total_steps = steps + (1 if end_at == end_at else 0)
    t0 = t_start
    for k in range(total_steps):
        final = k == steps  # the extra partial step up to the section time end_at
        t0 = t_start if k == 0 else 0.0
        t_limit_step = end_at if final else max_dur
        push_i = 0
        cnt[C_STEP0] = cnt[C_NFEV]
        while True:
            p_time = np.inf  # the next push of this step at or after t0
            while push_i < n_push and not final:
                if int(pushes[push_i, 0]) == k and pushes[push_i, 1] >= t0:
                    p_time = pushes[push_i, 1]
                    break
                push_i += 1
            outcome, t0 = _phase(t0, min(p_time, t_limit_step), y, k, t_offset, section_time, rec, evs, work, cnt,
                                 fns, dat, iv)
            if outcome == -1:
                return S_OVERFLOW, k, t0
            if outcome == PH_LIMIT and p_time < t_limit_step:
                apply_push(y, fns, dat, iv, pushes[push_i, 2], pushes[push_i, 3])
                t0 = p_time
                push_i += 1
                continue
            break
        if final:  # an impact before the section time misses it
            return (S_SECTION_MISSED if outcome == PH_IMPACT else (S_COMPLETED if outcome == PH_LIMIT else outcome)), \
                k, t0
        if outcome != PH_IMPACT:
            return (S_NO_IMPACT if outcome == PH_LIMIT else outcome), k, t0
        # the impact: record it, map and relabel, let the sensors read the new configuration
        j = cnt[C_NIMP]
        impacts[j, 0] = t_offset + t0
        for i in range(n):
            impacts[j, 1 + i] = y[i]
            impacts[j, 1 + n + i] = y[n + i]
        apply_impact(y, fns, dat, iv, tmp)
        for i in range(n):
            impacts[j, 1 + 2 * n + i] = tmp[i]
            impacts[j, 1 + 3 * n + i] = tmp[n + i]
        cnt[C_NIMP] = j + 1
        for i in range(y.size):
            y[i] = tmp[i]
        t_offset += t0
        latch(t_offset, y, fns, dat, iv)
    return S_COMPLETED, steps, t0
