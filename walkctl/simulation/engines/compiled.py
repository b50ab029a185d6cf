"""The compiled engine: gather the plugins' kernels, run :func:`..kernels.walk.walk_kernel`, build the result.

:func:`compiled_system` asks each plugin in the loop for its kernel (a
``kernel()`` method, :mod:`walkctl.numerics.kernel_types`); it returns the
reason instead when one has none (a plugin from another package, an
integrator method other than DOP853, the optional hypothesis guards), and
``engine: auto`` then runs the scipy engine.  :func:`walk` takes the arguments
of :func:`walkctl.simulation.driver.simulate_walk_compiled` and returns the
same :class:`~..result.EngineWalk` as the scipy engine's :func:`.scipy.walk`,
for the driver to write its message.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import numpy as np

from ...linearization.acrobot_xi import SINGULAR_MARGIN
from ...numerics import IntArray
from ...numerics.kernel_types import WalkCall
from ...robots.base import Array, KernelRobot, Robot
from ..options import TOO_STIFF, PushEvent, SimulationOptions
from ..result import EngineWalk, Impacts, WalkResult

if TYPE_CHECKING:
    from ...controllers.base import Controller, KernelController, KernelSaturation, Saturation
    from ...linearization.acrobot_xi import AcrobotLinearization
    from ...linearization.embedding import EmbeddedAcrobot
    from ...observers.base import KernelObserverProtocol, Observer

#: integrator methods with a compiled kernel
COMPILED_METHODS = ("DOP853",)


@dataclass
class CompiledSystem:
    """The kernel addresses, data arrays and flags of one closed loop (:mod:`..kernels.loop`).

    ``keep`` holds the kernels' cfunc objects, whose code the addresses point into.
    """

    fns: IntArray
    dat: tuple[Array, ...]
    iv: IntArray
    n: int
    m: int
    nz: int
    keep: tuple[object, ...]

    def fresh_data(self) -> tuple[Array, ...]:
        """``dat`` with its own copy of everything a walk writes (the sensors' state, the scratch arrays), so
        that walks of one system can run in parallel threads."""
        from ..kernels.loop import D_G, D_S

        return tuple(a.copy() if i == D_S or i >= D_G else a for i, a in enumerate(self.dat))


def compiled_system(robot: Robot, controller: Controller, saturation: Saturation, observer: Observer | None,
                    linearization: AcrobotLinearization | None, options: SimulationOptions) -> CompiledSystem | str:
    """The compiled loop, or why there is none (then ``engine: auto`` uses the scipy engine)."""
    from ...numerics import kernel_types as kt
    from ...observers.none import NoObserver
    from ..kernels import loop

    if options.method not in COMPILED_METHODS:
        return f"the integrator {options.method} has no compiled kernel (only {', '.join(COMPILED_METHODS)})"
    observer = observer if observer is not None else NoObserver()
    for name, plugin in (("robot", robot), ("controller", controller), ("saturation", saturation),
                         ("observer", observer)):
        if not callable(getattr(plugin, "kernel", None)):
            return f"the {name} {type(plugin).__name__} has no kernel"
    rk = cast(KernelRobot, robot).kernel()  # checked just above
    ck = cast("KernelController", controller).kernel()  # kernel() checked just above
    if ck is None:
        return f"the controller {type(controller).__name__} has no kernel"
    horizon = (options.steps + 2) * options.max_step_duration
    ok = cast("KernelObserverProtocol", observer).kernel(horizon)
    if ok is None:
        return f"the observer {type(observer).__name__} has no kernel"
    n, m, nz = robot.n_dof, robot.n_inputs, ok.n_states
    # the compiled models are embedded Acrobots (their constraints and the robot's kernel: the model's data)
    model = cast("EmbeddedAcrobot | None", ck.model if ck.model is not None else getattr(observer, "model", None))
    if model is None and linearization is not None:
        model = cast("EmbeddedAcrobot", linearization.robot)
    if ck.dynamics is not None:  # a law of the whole robot: the model's data are the model robot's D and h
        if model is not None:
            return (f"the controller {type(controller).__name__} reads the whole robot's dynamics, and the observer "
                    f"{type(observer).__name__} a generalized Acrobot's: the compiled loop holds one model")
        mk = ck.dynamics.kernel()
        C, P_model, ga, n_constraints = np.zeros(16), mk.params, rk.ga, 0
    elif model is not None:
        from ...linearization.kernels import constraint_data

        C = constraint_data(model)
        mk = cast(KernelRobot, model.robot).kernel()
        P_model, ga, n_constraints = mk.params, mk.ga, len(model.constraints)
    else:  # a law without linearization and no observer: the model's data are never read
        C = np.zeros(16)
        P_model, ga, n_constraints = rk.params, rk.ga, 0
    R = np.zeros(16)
    if ck.reference is not None:
        from ...trajectories.kernels import reference_data

        R = reference_data(ck.reference)
    limits = np.asarray(cast("KernelSaturation", saturation).kernel(m), dtype=float)
    period = observer.sample_period or 0.0
    sing = linearization is not None
    scale = float(cast("AcrobotLinearization", linearization).robot.singularity_scale) if sing else 1.0
    opts = np.array([options.rtol, options.atol, options.step_limit, options.min_hip_height,
                     options.min_step_forward, options.sample_time, period, SINGULAR_MARGIN, scale,
                     math.sin(robot.slope), math.cos(robot.slope), 1.0 if sing else 0.0,
                     float(options.max_evaluations), float(options.controller_clock_end),
                     float(options.max_joint_rate)])
    assert opts.size == loop.OPT
    kernels = ((rk.accel, kt.ACCEL, "the robot's accel"), (rk.guard, kt.GUARD, "the robot's guard"),
               (rk.impact, kt.IMPACT, "the robot's impact"), (rk.push, kt.PUSH, "the robot's push"),
               (mk.dyn if model is not None or ck.dynamics is not None else rk.dyn, kt.DYN, "the model's dyn"),
               (ga, kt.GA, "the model's ga"),
               (ck.function, kt.CTRL, f"the controller {type(controller).__name__}"),
               (ok.estimate, kt.OBS_ESTIMATE, "the observer's estimate"),
               (ok.derivative, kt.OBS_DERIVATIVE, "the observer's derivative"),
               (ok.impact, kt.OBS_IMPACT, "the observer's impact"), (ok.latch, kt.OBS_LATCH, "the observer's latch"),
               (ok.robot_accel or rk.accel, kt.ACCEL, "the observer's robot accel"))
    fns = np.array([kt.address(f, sig, what) for f, sig, what in kernels], dtype=np.int64)
    data = (rk.params, P_model, C, R, ck.data, ok.data, ok.state.copy(), limits, rk.relabel, opts)
    ga_size = kt.GA_BASE + 3 * n_constraints + 1
    scratch = tuple(np.zeros(size) for size in loop.scratch_sizes(n, m, nz, ga_size, kt.WORK))
    dat = tuple(np.ascontiguousarray(a, dtype=float) for a in data) + scratch
    assert len(dat) == loop.D_SOL + 1
    wrap = loop.WRAP_DYNAMICS if ck.dynamics is not None else loop.WRAP_CONSTRAINED if ck.wrap else loop.WRAP_NONE
    iv = np.array([n, m, nz, wrap, n_constraints, 1 if model is not None else 0, *robot.actuated], dtype=np.int64)
    return CompiledSystem(fns, dat, iv, n, m, nz, tuple(k for k, _, _ in kernels))


def walk(system: CompiledSystem, robot: Robot, q0: Array, qd0: Array, z0: Array, options: SimulationOptions, *,
         t_start: float = 0.0, end_at: float | None = None, section_time: float | None = None,
         pushes: tuple[PushEvent, ...] = (), on_step: Callable[[int], None] | None = None
         ) -> EngineWalk:
    """The walk of :func:`walkctl.simulation.driver.simulate_walk` in compiled code, for the driver to finish
    (``on_step``: see :func:`_run_kernel`)."""
    from ..kernels.loop import D_OPTIONS, O_SAMPLE_PERIOD
    from ..kernels.walk import C_NFEV, C_NIMP, C_NS, C_NSEC, C_STIFF, STATUS, walk_buffers, walk_kernel

    n, m, nz = system.n, system.m, system.nz
    x0 = np.concatenate((np.asarray(q0, dtype=float), np.asarray(qd0, dtype=float), np.asarray(z0, dtype=float)))
    rows = sorted(([p.step, p.time, p.impulse[0], p.impulse[1]] for p in pushes), key=lambda r: r[1])
    push_arr = np.array(rows, dtype=float).reshape(-1, 4)
    # samples: the grid of about one step time per step, two per sensor sample (a piece's start and end), spare
    span = (options.steps + 1) * options.max_step_duration / 2
    capacity = int(span / options.sample_time) + 8 * (options.steps + 1) + 256
    sample_period = float(system.dat[D_OPTIONS][O_SAMPLE_PERIOD])
    if sample_period > 0:
        capacity += int(2 * span / sample_period)
    while True:
        rec, evs, work, (cnt,) = walk_buffers(capacity, options.steps, n, m, nz)
        dat = system.fresh_data()
        y = x0.copy()
        args = (system.fns, dat, system.iv, y, float(t_start), int(options.steps), push_arr,
                float("nan") if end_at is None else float(end_at),
                float("nan") if section_time is None else float(section_time), rec, evs, work, cnt)
        code, k_end, t_end = _run_kernel(walk_kernel, args, cnt, on_step)
        if STATUS[code] != "overflow":
            break
        capacity *= 4
    ns, nimp, nsec = int(cnt[C_NS]), int(cnt[C_NIMP]), int(cnt[C_NSEC])
    status = STATUS[code]
    if status == "no_impact":  # the kernel ends a step at opts' limit, options.step_limit
        status = options.limit_status()
    detail = ""
    if status == "integration_failed":
        detail = (TOO_STIFF.format(limit=options.max_evaluations) if cnt[C_STIFF]
                  else "Required step size is less than spacing between numbers.")
    # WalkResult takes the step numbers (int64 here) as an Array, as the scipy engine's floats
    ts, xs, reqs, taus, qhs, qdhs, stp, tst = cast("Iterator[Array]", (a[:ns].copy() for a in rec))
    imps = evs[0][:nimp]
    impacts = Impacts.empty(n) if nimp == 0 else Impacts(
        t=imps[:, 0].copy(), q_minus=imps[:, 1:1 + n].copy(), qd_minus=imps[:, 1 + n:1 + 2 * n].copy(),
        q_plus=imps[:, 1 + 2 * n:1 + 3 * n].copy(), qd_plus=imps[:, 1 + 3 * n:1 + 4 * n].copy())
    result = WalkResult(t=ts, q=xs[:, :n].copy(), qd=xs[:, n:2 * n].copy(), tau=taus, tau_requested=reqs, step=stp,
                        t_step=tst, impacts=impacts, status=status, message="", nfev=int(cnt[C_NFEV]))
    result.x_final = y
    result.info["engine"] = "compiled"
    if nz:
        result.z, result.q_hat, result.qd_hat = xs[:, 2 * n:].copy(), qhs, qdhs
    if section_time is not None:
        result.section_steps = evs[2][:nsec].astype(int).copy()
        result.section_states = evs[1][:nsec].copy()
    return EngineWalk(result, int(k_end), float(t_end), detail)


def _run_kernel(kernel: WalkCall, args: tuple[object, ...], cnt: IntArray,
                on_step: Callable[[int], None] | None) -> tuple[int, int, float]:
    """Run the walk kernel; with ``on_step``, in a worker thread while this one reports each new impact.

    The kernel is compiled ``nogil`` and counts its impacts in ``cnt[C_NIMP]``, a buffer both threads see, so
    polling it every 50 ms shows the walk step by step without slowing the kernel (the thread's start and its
    last poll add about 5 ms to a 90 ms walk of 150 steps): ``on_step`` gets the count at
    each poll that found it changed (several impacts between two polls are one call) and at the end. A retry
    with larger buffers counts from 0 again. The thread is a daemon: an interrupted command (Ctrl-C) exits
    without waiting for it (a library caller's interrupted walk runs on to its end in the background).
    """
    if on_step is None:
        return kernel(*args)
    import threading

    from ..kernels.walk import C_NIMP

    out: list[tuple[int, int, float] | BaseException] = []

    def target() -> None:
        try:
            out.append(kernel(*args))
        except BaseException as exc:  # noqa: BLE001 - handed to the calling thread
            out.append(exc)

    worker = threading.Thread(target=target, name="walkctl-walk", daemon=True)
    worker.start()
    seen = 0
    while worker.is_alive():
        worker.join(0.05)
        done = int(cnt[C_NIMP])
        if done != seen:
            seen = done
            on_step(done)
    if int(cnt[C_NIMP]) != seen:  # a walk over before the first poll
        on_step(int(cnt[C_NIMP]))
    if isinstance(out[0], BaseException):
        raise out[0]
    return out[0]


def compile_engine() -> None:
    """Compile (or load from the cache) :func:`..kernels.walk.walk_kernel` for the one signature every walk uses.

    The walk kernel does not depend on the plugins (it calls their kernels by address), so its argument types
    are those of :func:`walk`'s call whatever the robot: 1-D float arrays for the data and
    scratch, the buffers of :func:`..kernels.walk.walk_buffers`.  Used by ``walkctl precompile``.
    """
    from numba import typeof

    from ..kernels import loop
    from ..kernels.walk import walk_buffers, walk_kernel

    rec, evs, work, cnt = walk_buffers(1, 1, 2, 1, 0)
    dat = tuple(np.zeros(1) for _ in range(loop.D_SOL + 1))
    args = (np.zeros(11, np.int64), dat, np.zeros(8, np.int64), np.zeros(4), 0.0, 1, np.zeros((0, 4)), math.nan,
            math.nan, rec, evs, work, cnt[0])
    walk_kernel.compile(tuple(typeof(a) for a in args))


def engine_is_cached() -> bool:
    """Whether the walk kernel is in the disk cache (False: the first compiled walk compiles it, see
    :data:`walkctl.simulation.driver.COMPILE_SECONDS`).

    Reads numba's cache index (numba internals; True when it cannot tell).
    """
    try:
        from ...numerics.jit_cache import index_is_intact
        from ..kernels.walk import walk_kernel

        return bool(walk_kernel.signatures) or index_is_intact(walk_kernel._cache)  # type: ignore[attr-defined]  # numba internal
    except Exception:  # noqa: BLE001  (a numba without these internals: say nothing)
        return True
