"""The simulation driver: the engine that runs a walk, the message of how it ended, its :class:`~.result.WalkResult`.

As scipy's ``solve_ivp`` over its ``OdeSolver`` classes: :func:`simulate_walk` takes the walk and its
options (:class:`~.options.SimulationOptions`), chooses the engine (``engine: auto`` by :func:`auto_engine`, or the scipy
engine when a plugin in the loop has no kernel, the reason recorded in ``result.info["engine_choice"]``),
runs it (:mod:`.engines.scipy`, :mod:`.engines.compiled`) and writes the message of how the walk ended, the
same words on both engines.  Neither engine imports this module.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from ..exceptions import EngineError
from ..observers.none import NoObserver
from ..robots.base import Array, Robot
from .engines import compiled as compiled_engine
from .engines import scipy as scipy_engine
from .options import PushEvent, SimulationOptions
from .result import WalkResult, count, fall_phrase

if TYPE_CHECKING:
    from ..controllers.base import Controller, Saturation
    from ..linearization.acrobot_xi import AcrobotLinearization
    from ..observers.base import Observer


def simulate_walk(robot: Robot, controller: Controller, saturation: Saturation, q0: Array, qd0: Array,
                  options: SimulationOptions, linearization: AcrobotLinearization | None = None, *,
                  t_start: float = 0.0, end_at: float | None = None, section_time: float | None = None,
                  pushes: tuple[PushEvent, ...] = (), observer: Observer | None = None, z0: Array | None = None,
                  on_step: Callable[[int], None] | None = None) -> WalkResult:
    """Walk ``options.steps`` steps from ``(q0, qd0)``.

    Parameters
    ----------
    robot : Robot
    controller : Controller
        Indexed by the time since the last impact.
    saturation : Saturation
    q0, qd0 : ndarray, shape (n,)
        Initial state.
    options : SimulationOptions
    linearization : optional
        If given, a :class:`NearSingular` guard stops the walk before the
        linearizing feedback becomes undefined.
    t_start : float
        Controller time of the initial state (0 is just after an impact).
    end_at : float, optional
        After the last impact, integrate on to this controller time and stop
        there (the time section of the Poincaré map).  An impact before it ends
        the walk with status ``section_missed``.
    section_time : float, optional
        Record the exact state at this controller time in every step that
        reaches it (``result.section_states``, ``result.section_steps``).
    pushes : tuple of PushEvent
        Impulsive disturbances; a push scheduled after its step's impact is skipped.
    observer : Observer, optional
        The controller then sees its estimate; its state z is integrated with
        the plant and mapped at each impact by :meth:`Observer.impact`.
    z0 : ndarray, optional
        Initial observer state; default ``observer.initial_state`` (with its
        configured initial estimation error).
    on_step : callable, optional
        Called with the number of impacts so far (a progress display): after each impact on the scipy engine;
        on the compiled engine the walk then runs in a worker thread that this thread polls every 50 ms, and
        the count comes at each poll that finds it changed and at the end.

    Returns
    -------
    WalkResult
        ``status`` is ``completed`` or tells why the walk ended early; the
        state at the end is ``result.x_final``.
    """
    if z0 is None:
        obs = observer if observer is not None else NoObserver()
        z0 = obs.initial_state(t_start, np.asarray(q0, dtype=float), np.asarray(qd0, dtype=float))
    choice, deferred = "", False  # deferred: auto chose scipy because compiling would take longer
    if options.engine == "auto":
        def first_step() -> WalkResult:
            return simulate_walk(robot, controller, saturation, q0, qd0, replace(options, engine="scipy", steps=1),
                                 linearization, t_start=t_start, section_time=section_time, pushes=pushes,
                                 observer=observer, z0=z0)

        def warm() -> None:
            """Compile the laws the scipy engine calls (each compiles on its first call), so that the first
            step's time is the walk's and not the compiler's."""
            loop = scipy_engine.ClosedLoop(robot, controller, saturation, observer, options.controller_clock_end)
            try:
                with np.errstate(all="ignore"):
                    loop(t_start, np.concatenate((np.asarray(q0, dtype=float), np.asarray(qd0, dtype=float),
                                                  np.asarray(z0, dtype=float))))
            except Exception:  # noqa: BLE001 - a law undefined at the first state: the walk itself reports it
                pass

        engine, choice, probe = auto_engine(options, first_step, warm)
        if engine == "scipy":
            options, deferred = replace(options, engine="scipy"), True
            if probe is not None and end_at is None and (not probe.success or options.steps == 1):
                probe.info["engine_choice"] = choice  # the walk ended in its first step: it is the whole walk
                probe.info["compile_deferred"] = True
                return probe
    if options.engine != "scipy":
        system = compiled_engine.compiled_system(robot, controller, saturation, observer, linearization, options)
        if not isinstance(system, str):
            result = simulate_walk_compiled(system, robot, q0, qd0, z0, options, t_start=t_start, end_at=end_at,
                                            section_time=section_time, pushes=pushes, on_step=on_step)
            if choice:
                result.info["engine_choice"] = choice
            return result
        if options.engine == "compiled":
            raise EngineError(f"simulation.engine is compiled, but {system}; use engine auto or scipy")
        choice = f"auto: scipy, because {system}"
    result, k, t, detail = scipy_engine.walk(robot, controller, saturation, q0, qd0, z0, options, linearization,
                                             t_start=t_start, end_at=end_at, section_time=section_time,
                                             pushes=pushes, observer=observer, on_step=on_step)
    _finish(result, k, t, detail, options, robot, end_at)
    if choice:
        result.info["engine_choice"] = choice
        result.info["compile_deferred"] = deferred  # not when scipy ran for want of a kernel
    return result


def simulate_walk_compiled(system: compiled_engine.CompiledSystem, robot: Robot, q0: Array, qd0: Array, z0: Array,
                           options: SimulationOptions, *, t_start: float = 0.0, end_at: float | None = None,
                           section_time: float | None = None, pushes: tuple[PushEvent, ...] = (),
                           on_step: Callable[[int], None] | None = None) -> WalkResult:
    """The walk of :func:`simulate_walk` on the compiled engine, for a ``system`` built beforehand
    (:func:`.engines.compiled.compiled_system`: a Poincaré map builds it once for all its walks)."""
    result, k, t, detail = compiled_engine.walk(system, robot, q0, qd0, z0, options, t_start=t_start, end_at=end_at,
                                                section_time=section_time, pushes=pushes, on_step=on_step)
    return _finish(result, k, t, detail, options, robot, end_at)


def _finish(result: WalkResult, k: int, t: float, detail: str, options: SimulationOptions, robot: Robot,
            end_at: float | None) -> WalkResult:
    """``result`` with the message of how the walk ended: in step ``k`` at controller time ``t`` (``detail``: the
    engine's words on a failed integration or a singular law)."""
    status = result.status
    if status == "completed":
        result.message = f"walked {count(options.steps)}" + ("" if end_at is None else
                                                              f", then on to t = {end_at:.4g} s")
    elif status == "section_missed":
        result.message = f"in step {k + 1}: impact at t = {t:.4g} s before the section t = {end_at:.4g} s"
    else:
        assert result.x_final is not None  # both engines set it
        result.message = _fall_message(status, k, t, options, robot, result.x_final, detail)
    return result


def _fall_message(kind: str, k: int, t: float, options: SimulationOptions, robot: Robot, x: Array, detail: str) -> str:
    """The message of a walk that ended early as ``kind`` after ``k`` impacts (in step k + 1, counted from 1, as
    :func:`walkctl.simulation.result.fall_phrase` says) at controller time ``t``, in state ``x``."""
    return f"{fall_phrase(k)}: {_fall_reason(kind, t, options, robot, x, detail)}"


def _fall_reason(kind: str, t: float, options: SimulationOptions, robot: Robot, x: Array, detail: str) -> str:
    if kind == "fell":
        return f"hip below {options.min_hip_height:.3g} m at t = {t:.4g} s after the last impact"
    if kind == "singular":
        return (f"the state reached the singular set of the linearization at t = {t:.4g} s after the last "
                f"impact{': ' + detail if detail else ''}")
    if kind == "contact_lost":
        return (f"the stance foot lifts off or slips at t = {t:.4g} s after the last impact (ground force "
                f"leaves the friction cone, mu = {robot.friction:g}; section 2.2)")
    if kind == "diverged":
        return (f"a joint rate reached {options.max_joint_rate:.4g} rad/s at t = {t:.4g} s after the last "
                f"impact: the closed loop diverges (simulation.max_joint_rate)")
    if kind == "joint_limit":
        return f"a joint reaches the end of its range at t = {t:.4g} s after the last impact"
    if kind == "controller_singular":
        return (f"no impact by t = {t:.4g} s after the last impact, where the control law becomes undefined: "
                f"the reference's continuation has mu_bar2 = mu2 + mu1 mu3 - mu3' = 0 there, the divisor of the "
                f"extended (5.24) and tilde (5.57) designs (simulation.reference_end: continue; hold stops the "
                f"controller's clock before it)")
    if kind == "no_impact":
        return (f"no impact within {options.max_step_duration:.3g} s "
                f"(swing-foot height {robot.swing_foot_height(x[:robot.n_dof]):.3g} m)")
    return f"integration failed at t = {t:.4g} s: {detail}"


#: seconds the first compiled walk of an environment spends compiling: the walk kernel and the kernels of the
#: built-in plugins and of the Acrobot's generated model, measured with ``walkctl precompile --jobs 1
#: experiments/acrobot_multi_step.yaml`` on a 2-core Intel Xeon (2.60 GHz) machine (issue 21): 54 s of CPU
#: time, which is the wall time of a quiet machine (the compilation is single-threaded; at load 4.2 the parts
#: took 55.5 + 12.1 + 17.4 = 85 s of wall time).  ``engine: auto`` weighs it against the scipy engine's time
#: (:func:`auto_engine`)
COMPILE_SECONDS = 54.0


def auto_engine(options: SimulationOptions, first_step: Callable[[], WalkResult],
                warm: Callable[[], None] | None = None) -> tuple[str, str, WalkResult | None]:
    r"""Which engine ``engine: auto`` runs a walk on, why (a sentence for the result file), and the probe walk.

    The cost model: once compiled, the engine is in the disk cache and a walk costs it next to nothing, so
    with the engine cached (:func:`.engines.compiled.engine_is_cached`) the answer is ``compiled``.  Before that, the first
    compiled walk costs :data:`COMPILE_SECONDS` more, and the scipy engine costs about
    :math:`t_1 \cdot S` for :math:`S` planned steps (``options.planned_steps``, else ``options.steps``),
    with :math:`t_1` the measured time of the walk's first step on the scipy engine (``first_step()``, the
    probe; it adapts the estimate to the robot, the controller's and the observer's cost per evaluation and
    to how stiff the loop is: 0.15-0.2 s for the Acrobot, 2 s for the 4-link or an observer).  The scipy
    engine runs when :math:`t_1 S < ` :data:`COMPILE_SECONDS`; else the engine is compiled.  A study of many
    walks (``planned_steps = inf``) compiles without a probe.  ``warm()``, called before the probe is timed,
    compiles the plugins' laws, which the scipy engine runs compiled too (their first call compiles them): the
    probe then times the steps, not the compiler.

    Returns
    -------
    engine : str
        ``compiled`` or ``scipy`` (``compiled`` may still fall back on scipy when a plugin has no kernel).
    reason : str
        Why, with the estimate.
    probe : WalkResult or None
        The first step on the scipy engine, when it was walked (None otherwise).
    """
    import time

    if compiled_engine.engine_is_cached():
        return "compiled", "auto: compiled, found in this environment's cache", None
    planned = float(options.planned_steps or options.steps)
    from ..numerics.cache import persistent

    # the truth about the cost: an untrusted or unwritable cache keeps nothing, so it is paid on every run
    once = "once for this environment" if persistent() else "for this run only (the cache is not kept)"
    if math.isinf(planned):
        return "compiled", (f"auto: compiled, about {COMPILE_SECONDS:.0f} s {once}, for a study "
                            f"of many walks"), None
    if warm is not None:  # the plugins' kernels compile on their first call: not a cost of the steps
        warm()
    start = time.perf_counter()
    probe = first_step()
    per_step = time.perf_counter() - start
    estimate = per_step * planned
    if estimate < COMPILE_SECONDS:
        return "scipy", (f"auto: scipy, as the compiled engine is not compiled in this environment yet: "
                         f"{planned:.0f} steps take about {estimate:.1f} s on the scipy engine (the first took "
                         f"{per_step:.2f} s), compiling about {COMPILE_SECONDS:.0f} s (`walkctl precompile` "
                         f"does it once)"), probe
    return "compiled", (f"auto: compiled, about {COMPILE_SECONDS:.0f} s {once}, since "
                        f"{planned:.0f} steps would take about {estimate:.0f} s on the scipy engine (the first "
                        f"took {per_step:.2f} s)"), probe
