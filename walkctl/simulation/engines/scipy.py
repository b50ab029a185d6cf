"""The scipy engine: swing phases by solve_ivp, impacts by the map (the independent check of the compiled one).

:func:`walk` runs a walk for :func:`walkctl.simulation.driver.simulate_walk`, which chooses the engine,
writes the message of how the walk ended and completes the result.

Each step integrates (2.7) in closed loop from the post-impact state with the
controller's clock reset to zero.  The step ends at the first accepted
:class:`SwingFootImpact`; ground crossings that the guard rejects (the
straight leg passing the stance foot) restart the integration just past the
crossing.  A fall ends the walk and keeps every sample up to that point.

The fall event is where the walk's last sample and ``x_final`` are taken:

* a guard's root (``fell``, ``singular``, ``diverged``, ``contact_lost``,
  ``joint_limit``): the state on the guard, found by the event location;
* ``no_impact``/``controller_singular``: the state at the step's time limit;
* ``integration_failed``: the last accepted integration step, where the
  integrator gave up (its step size fell below the spacing of the floats)
  or where the step's evaluation budget ran out (checked after every
  accepted step, as the compiled engine does).  A law that is undefined at a
  trial point of a step (``SingularityError`` from the controller) counts as
  a rejected step, as the compiled kernels' NaN does.

``diverged`` (:class:`~..guards.RateBound`) is what keeps a blow-up readable:
an unsaturated law near its singular set drives the joint rates from tens
to 1e6 rad/s within a millisecond, and the walk now ends where a rate
reaches ``max_joint_rate`` instead of at the next root inside the blow-up.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ...exceptions import SingularityError
from ...linearization.acrobot_xi import SINGULAR_MARGIN
from ...robots.base import Array, Robot
from ..guards import Guard, HipTooLow, NearSingular, RateBound, SwingFootImpact
from ..options import TOO_STIFF, PushEvent, SimulationOptions
from ..result import EngineWalk, Impacts, WalkResult

if TYPE_CHECKING:
    from scipy.integrate import OdeSolution
    from scipy.integrate._ivp.ivp import OdeResult

    from ...controllers.base import Controller, Saturation
    from ...linearization.acrobot_xi import AcrobotLinearization
    from ...observers.base import Observer

#: integration time past a rejected ground crossing before guards are re-armed [s]
_REARM_TIME = 1e-7


#: consecutive undefined (NaN) evaluations after which a solve is abandoned: scipy's solver rejects a NaN step and
#: retries smaller (about 200 evaluations down to the float spacing), but a NaN at a solve's first evaluation
#: gives it a NaN step size, which it retries for ever
_UNDEFINED_RUN = 2000


class _TooStiff(Exception):
    """Raised by the right-hand side when a step cannot go on: twice over its evaluation budget (the budget itself
    ends the walk at an accepted step, :class:`_EvaluationBudget`), or undefined :data:`_UNDEFINED_RUN` times in a
    row."""


class ClosedLoop:
    """Right-hand side of the plant with observer, controller and saturation.

    The state is ``x = (q, qd, z)``: the plant's, then the observer's own state
    (empty without an observer).  The controller sees the observer's estimate.
    """

    def __init__(self, robot: Robot, controller: Controller, saturation: Saturation, observer: Observer | None = None,
                 clock_end: float = math.inf):
        from ...observers.none import NoObserver

        self.robot = robot
        self.controller = controller
        self.saturation = saturation
        self.observer = observer if observer is not None else NoObserver()
        self.n = robot.n_dof
        self._plain = self.observer.n_states == 0
        self.clock_end = clock_end  # the controller's clock stops there (SimulationOptions.controller_clock_end)
        self.evaluations = 0
        self.budget = 0  # no limit
        #: the last controller time at which the step was within its budget (:class:`_EvaluationBudget`)
        self.t_within = -math.inf
        #: why the law was last undefined (a SingularityError's message), and how many evaluations in a row
        self.undefined = ""
        self.undefined_run = 0

    def start_step(self, budget: int) -> None:
        """Count the right-hand sides of a new step against ``budget``."""
        self.evaluations, self.budget, self.t_within = 0, budget, -math.inf

    def torques(self, t: float, x: Array) -> tuple[Array, Array]:
        n = self.n
        tc = min(t, self.clock_end)
        if self._plain:
            requested = self.controller.torque(tc, x[:n], x[n:])
        else:
            qh, qdh = self.observer.estimate(t, x[:n], x[n:2 * n], x[2 * n:])
            requested = self.controller.torque(tc, qh, qdh)
        return requested, self.saturation.apply(requested)

    def __call__(self, t: float, x: Array) -> Array:
        self.evaluations += 1
        if self.budget and self.evaluations > 2 * self.budget:
            raise _TooStiff()
        try:
            if not np.isfinite(x).all():  # a trial point past an undefined one: the solver is rejecting the step
                raise SingularityError(self.undefined or "a non-finite state")
            _, tau = self.torques(t, x)
        except SingularityError as exc:
            # undefined at this trial point: NaN makes the solver reject the step, as the kernels' NaN does
            self.undefined, self.undefined_run = str(exc), self.undefined_run + 1
            if self.undefined_run > _UNDEFINED_RUN:
                raise _TooStiff() from exc
            return np.full(x.shape, np.nan)
        self.undefined_run = 0
        n = self.n
        qdd = self.robot.acceleration(x[:n], x[n:2 * n], tau)
        if self._plain:
            return np.concatenate((x[n:], qdd))
        zd = self.observer.derivative(t, x[:n], x[n:2 * n], x[2 * n:], tau)
        return np.concatenate((x[n:2 * n], qdd, zd))

    def latch(self, t_global: float, x: Array) -> None:
        """Sample the observer's sensors at the global time ``t_global``."""
        self.observer.latch(t_global, x[: self.n], x[self.n:2 * self.n])


@dataclass
class _EvaluationBudget:
    """The step's evaluation budget as an event: it fires after the first accepted step that takes the count past
    ``loop.budget``, with its root at that step's start, the last state the step reached within the budget.

    solve_ivp evaluates events after each accepted step and locates a sign change on the step's dense output;
    the value is +1 while the budget lasts and ``loop.t_within - t`` once it is spent, so brentq finds the root at
    once, exactly at the start of the step that spent it, where the compiled engine stops too.
    """

    loop: ClosedLoop
    terminal: bool = True
    direction: float = -1.0
    status: str = "integration_failed"

    def __call__(self, t: float, x: Array) -> float:
        loop = self.loop
        if not loop.budget or loop.evaluations <= loop.budget:
            loop.t_within = max(loop.t_within, t)
            return 1.0
        return loop.t_within - t


@dataclass
class _Phase:
    """Outcome of integrating one swing phase until a guard or a time limit."""

    kind: str  # "impact", "limit", or a guard's fall status
    x: Array
    t_end: float
    message: str = ""


@dataclass
class _Recorder:
    loop: ClosedLoop
    options: SimulationOptions
    guards: list[Guard]
    impact: SwingFootImpact
    #: (t_local, dense output, step, t_offset, latch) per integrated piece; ``latch`` = (t_global, x) of
    #: the sensor sample in force when the piece starts, so the estimates can be replayed exactly
    chunks: list[tuple[Array, OdeSolution, int, float, tuple[float, Array]]] = field(default_factory=list)
    nfev: int = 0
    latched: tuple[float, Array] = (0.0, np.zeros(0))
    #: (controller time, state) at the start of the current solve_ivp call, the last accepted state when it fails
    #: before its first step
    start: tuple[float, Array] = (0.0, np.zeros(0))

    def latch(self, t_global: float, x: Array) -> None:
        self.loop.latch(t_global, x)
        self.latched = (t_global, x.copy())

    def _solve(self, t0: float, t1: float, x: Array, k: int, t_offset: float, events: bool) -> OdeResult:
        """solve_ivp from t0 to t1, cut at the sensors' sample instants (sample-and-hold)."""
        from scipy.integrate import solve_ivp  # here: a walk on the compiled engine does not import scipy.integrate

        o = self.options
        period = self.loop.observer.sample_period
        while True:
            t_seg = t1
            if period is not None:
                nxt = (np.floor((t_offset + t0) / period + 1e-9) + 1.0) * period - t_offset
                t_seg = min(t1, float(nxt))
            self.start, self.loop.undefined = (t0, x), ""
            sol = solve_ivp(self.loop, (t0, t_seg), x, method=o.method, rtol=o.rtol, atol=o.atol,
                            dense_output=True, events=self.guards if events else None)
            self.nfev += sol.nfev
            t_end = float(sol.t[-1])
            self.chunks.append((_sample_times(t0, t_end, o.sample_time), sol.sol, k, t_offset, self.latched))
            fired = events and any(len(te) for te in sol.t_events)
            if sol.status != 0 or fired or t_seg >= t1:
                return sol
            t0, x = t_end, sol.y[:, -1]
            self.latch(t_offset + t0, x)

    def phase(self, x: Array, t0: float, t_limit: float, k: int, t_offset: float) -> _Phase:
        """Integrate from controller time ``t0`` to the first accepted guard or ``t_limit``."""
        while True:
            try:
                sol = self._solve(t0, t_limit, x, k, t_offset, events=True)
            except SingularityError as exc:  # from the law, evaluated by a guard at an accepted state
                return _Phase("singular", self.start[1], self.start[0], str(exc))
            except _TooStiff:
                return self._stuck()
            t_end = float(sol.t[-1])
            x = sol.y[:, -1]
            if sol.status == -1:
                why = self.loop.undefined
                return _Phase("integration_failed", x, t_end, sol.message + (f" (the law is undefined there: {why})"
                                                                             if why else ""))
            fired = [i for i, te in enumerate(sol.t_events) if len(te)]
            if not fired:
                return _Phase("limit", x, t_end)
            guard = self.guards[fired[0]]
            if isinstance(guard, _EvaluationBudget):
                return _Phase("integration_failed", x, t_end, TOO_STIFF.format(limit=self.options.max_evaluations))
            if guard is not self.impact:
                return _Phase(guard.status, x, t_end)
            if self.impact.accepts(x):
                return _Phase("impact", x, t_end)
            # the foot crossed the ground behind or at the stance foot: not an impact
            try:
                nudge = self._solve(t_end, t_end + _REARM_TIME, x, k, t_offset, events=False)
            except _TooStiff:
                return self._stuck()
            t0, x = float(nudge.t[-1]), nudge.y[:, -1]

    def _stuck(self) -> _Phase:
        """A solve abandoned before its first accepted step (:class:`_TooStiff`): the walk ends at its start."""
        why = self.loop.undefined or TOO_STIFF.format(limit=self.options.max_evaluations)
        return _Phase("integration_failed", self.start[1], self.start[0], why)


def walk(robot: Robot, controller: Controller, saturation: Saturation, q0: Array, qd0: Array, z0: Array,
         options: SimulationOptions, linearization: AcrobotLinearization | None = None, *, t_start: float = 0.0,
         end_at: float | None = None, section_time: float | None = None, pushes: tuple[PushEvent, ...] = (),
         observer: Observer | None = None, on_step: Callable[[int], None] | None = None) -> EngineWalk:
    """The walk of :func:`walkctl.simulation.driver.simulate_walk` (its arguments) on this engine, for the
    driver to finish."""
    loop = ClosedLoop(robot, controller, saturation, observer, options.controller_clock_end)
    n = robot.n_dof
    obs = loop.observer
    impact = SwingFootImpact(robot, options.min_step_forward)
    guards: list[Guard] = [impact, HipTooLow(robot, options.min_hip_height)]
    if linearization is not None:
        guards.append(NearSingular(linearization, SINGULAR_MARGIN))
    guards += [RateBound(n, options.max_joint_rate), _EvaluationBudget(loop)]
    rec = _Recorder(loop, options, guards, impact)
    imp_rows: list[tuple[float, Array, Array, Array, Array]] = []
    x = np.concatenate((q0, qd0, z0)).astype(float)
    t_offset = -t_start  # global time = t_offset + controller time
    rec.latch(0.0, x)
    status, ending = "completed", (options.steps, 0.0, "")

    for k in range(options.steps):
        t0 = t_start if k == 0 else 0.0
        loop.start_step(options.max_evaluations)
        ph = None
        for push in sorted((p for p in pushes if p.step == k and p.time >= t0), key=lambda p: p.time):
            ph = rec.phase(x, t0, min(push.time, options.step_limit), k, t_offset)
            if ph.kind != "limit" or push.time >= options.step_limit:
                break
            x, t0 = push.apply(robot, ph.x), push.time
            ph = None
        if ph is None:
            ph = rec.phase(x, t0, options.step_limit, k, t_offset)
        x = ph.x
        if ph.kind != "impact":
            status = options.limit_status() if ph.kind == "limit" else ph.kind
            ending = (k, ph.t_end, ph.message)
            break
        q_plus, qd_plus = robot.impact_map(x[:n], x[n:2 * n])
        z_plus = obs.impact(x[:n], x[n:2 * n], x[2 * n:])  # the estimate goes through the impact map itself
        imp_rows.append((t_offset + ph.t_end, x[:n].copy(), x[n:2 * n].copy(), q_plus, qd_plus))
        x = np.concatenate((q_plus, qd_plus, z_plus))
        t_offset += ph.t_end
        rec.latch(t_offset, x)  # the sensors re-read the relabeled robot
        if on_step is not None:
            on_step(k + 1)
    else:
        if end_at is not None:
            k = options.steps
            loop.start_step(options.max_evaluations)
            ph = rec.phase(x, 0.0, end_at, k, t_offset)
            x = ph.x
            if ph.kind == "impact":
                status = "section_missed"
            elif ph.kind != "limit":
                status = ph.kind
            ending = (k, ph.t_end, ph.message)

    result = _assemble(loop, rec.chunks, imp_rows, n, status, "", rec.nfev)
    result.x_final = x
    result.info["engine"] = "scipy"
    if section_time is not None:
        found: dict[int, Array] = {}
        for t_local, dense, k, _, _ in rec.chunks:
            if k not in found and t_local[0] <= section_time <= t_local[-1]:
                found[k] = dense(section_time)
        hits = sorted(found.items())
        result.section_steps = np.array([k for k, _ in hits], dtype=int)
        result.section_states = np.array([xs for _, xs in hits]).reshape(-1, 2 * n + obs.n_states)
    return EngineWalk(result, *ending)


def _sample_times(t0: float, t1: float, dt: float) -> Array:
    """The grid t0 + i dt before t1, and t1 (the piece's end).

    A grid point within 1e-9 dt of t1 is left to t1: where a sensor's period equals the sample time, every
    piece ends on the grid to rounding, and whether ``arange`` kept that point as well depended on the last
    bit of t1, which the engines compute differently (1 ms samples with a 1 kHz encoder: 3282 samples on this
    engine, 3150 on the compiled one, for the same walk).  The compiled engine counts the grid the same way.
    """
    n = max(0, math.ceil((t1 - t0) / dt - 1e-9))
    ts: Array = t0 + dt * np.arange(n, dtype=float)
    return np.append(ts, t1) if (n == 0 or ts[-1] < t1) else ts


def _assemble(loop: ClosedLoop, chunks: list, imp_rows: list, n: int, status: str, message: str,
              nfev: int) -> WalkResult:
    nz = loop.observer.n_states
    ts, qs, qds, zs, qhs, qdhs, taus, reqs, steps, tsteps = [], [], [], [], [], [], [], [], [], []
    for t_local, dense, k, offset, (t_latch, x_latch) in chunks:
        states = dense(t_local).T
        if nz:
            loop.latch(t_latch, x_latch)  # the sensor sample in force for this piece
            est = [loop.observer.estimate(t, s[:n], s[n:2 * n], s[2 * n:]) for t, s in zip(t_local, states)]
            qhs.append(np.array([e[0] for e in est]).reshape(len(t_local), n))
            qdhs.append(np.array([e[1] for e in est]).reshape(len(t_local), n))
        req_app = [loop.torques(t, s) for t, s in zip(t_local, states)]
        ts.append(offset + t_local)
        tsteps.append(t_local)
        qs.append(states[:, :n])
        qds.append(states[:, n:2 * n])
        zs.append(states[:, 2 * n:])
        reqs.append(np.array([r for r, _ in req_app]).reshape(len(t_local), -1))
        taus.append(np.array([a for _, a in req_app]).reshape(len(t_local), -1))
        steps.append(np.full(len(t_local), k))
    m = loop.robot.n_inputs
    cat = lambda parts, w: np.concatenate(parts) if parts else np.zeros((0, w))  # noqa: E731
    impacts = Impacts.empty(n) if not imp_rows else Impacts(
        t=np.array([r[0] for r in imp_rows]),
        q_minus=np.array([r[1] for r in imp_rows]), qd_minus=np.array([r[2] for r in imp_rows]),
        q_plus=np.array([r[3] for r in imp_rows]), qd_plus=np.array([r[4] for r in imp_rows]))
    result = WalkResult(
        t=np.concatenate(ts) if ts else np.zeros(0), q=cat(qs, n), qd=cat(qds, n), tau=cat(taus, m),
        tau_requested=cat(reqs, m), step=np.concatenate(steps) if steps else np.zeros(0, int),
        t_step=np.concatenate(tsteps) if tsteps else np.zeros(0), impacts=impacts,
        status=status, message=message, nfev=nfev)
    if nz:
        result.z, result.q_hat, result.qd_hat = cat(zs, nz), cat(qhs, n), cat(qdhs, n)
    return result
