"""Hybrid simulation of a walker: swing phases by solve_ivp, impacts by the map.

Each step integrates (2.7) in closed loop from the post-impact state with the
controller's clock reset to zero.  The step ends at the first accepted
:class:`SwingFootImpact`; ground crossings that the guard rejects (the
straight leg passing the stance foot) restart the integration just past the
crossing.  A fall ends the walk and keeps every sample up to that point.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from ..exceptions import SingularityError
from ..robots.base import Array, Robot
from .guards import HipTooLow, NearSingular, SwingFootImpact
from .result import Impacts, WalkResult

#: integration time past a rejected ground crossing before guards are re-armed [s]
_REARM_TIME = 1e-7


@dataclass(frozen=True)
class SimulationOptions:
    """Integrator and fall-detection settings of :func:`simulate_walk`.

    ``max_step_duration`` [s] ends a step without impact as ``no_impact``;
    ``min_hip_height`` and ``min_step_forward`` are in metres.
    """

    steps: int
    method: str = "DOP853"
    rtol: float = 1e-9
    atol: float = 1e-10
    max_step_duration: float = 2.0
    min_hip_height: float = 0.5
    min_step_forward: float = 0.02
    sample_time: float = 0.002


class ClosedLoop:
    """Right-hand side of the plant with controller and saturation."""

    def __init__(self, robot: Robot, controller: Any, saturation: Any):
        self.robot = robot
        self.controller = controller
        self.saturation = saturation
        self.n = robot.n_dof

    def torques(self, t: float, x: Array) -> tuple[Array, Array]:
        requested = self.controller.torque(t, x[: self.n], x[self.n:])
        return requested, self.saturation.apply(requested)

    def __call__(self, t: float, x: Array) -> Array:
        _, tau = self.torques(t, x)
        return np.concatenate((x[self.n:], self.robot.acceleration(x[: self.n], x[self.n:], tau)))


def simulate_walk(robot: Robot, controller: Any, saturation: Any, q0: Array, qd0: Array, options: SimulationOptions,
                  linearization: Any = None) -> WalkResult:
    """Walk ``options.steps`` steps from ``(q0, qd0)``.

    Parameters
    ----------
    robot : Robot
    controller : Controller
        Indexed by the time since the last impact.
    saturation : Saturation
    q0, qd0 : ndarray, shape (n,)
        Initial state of the first step.
    options : SimulationOptions
    linearization : optional
        If given, a :class:`NearSingular` guard stops the walk before the
        linearizing feedback becomes undefined.

    Returns
    -------
    WalkResult
        ``status`` is ``completed`` or tells why the walk ended early.
    """
    loop = ClosedLoop(robot, controller, saturation)
    n = robot.n_dof
    impact = SwingFootImpact(robot, options.min_step_forward)
    guards: list[Any] = [impact, HipTooLow(robot, options.min_hip_height)]
    if linearization is not None:
        guards.append(NearSingular(linearization))

    chunks: list[tuple[Array, Array, int, float]] = []  # (t_local, states, step, t_offset)
    imp_rows: list[tuple[float, Array, Array, Array, Array]] = []
    x = np.concatenate((q0, qd0)).astype(float)
    t_global = 0.0
    nfev = 0
    status, message = "completed", f"walked {options.steps} steps"

    for k in range(options.steps):
        t_local = 0.0
        outcome = None
        while outcome is None:
            try:
                sol = solve_ivp(loop, (t_local, options.max_step_duration), x, method=options.method,
                                rtol=options.rtol, atol=options.atol, dense_output=True, events=guards)
            except SingularityError as exc:
                status, message = "singular", f"step {k}: {exc}"
                outcome = "stop"
                break
            nfev += sol.nfev
            fired = [i for i, te in enumerate(sol.t_events) if len(te)]
            t_end = sol.t[-1]
            chunks.append((_sample_times(t_local, t_end, options.sample_time), sol.sol, k, t_global))
            x = sol.y[:, -1]
            if sol.status == -1:
                status, message, outcome = "integration_failed", f"step {k}: {sol.message}", "stop"
            elif not fired:
                status = "no_impact"
                message = (f"step {k}: no impact within {options.max_step_duration:.3g} s "
                           f"(swing-foot height {robot.swing_foot_height(x[:n]):.3g} m)")
                outcome = "stop"
            else:
                guard = guards[fired[0]]
                if guard is impact and not impact.accepts(x):
                    # the foot crossed the ground behind or at the stance foot: not an impact
                    nudge = solve_ivp(loop, (t_end, t_end + _REARM_TIME), x, method=options.method,
                                      rtol=options.rtol, atol=options.atol)
                    nfev += nudge.nfev
                    t_local, x = float(nudge.t[-1]), nudge.y[:, -1]
                    continue
                if guard is impact:
                    q_plus, qd_plus = robot.impact_map(x[:n], x[n:])
                    imp_rows.append((t_global + t_end, x[:n].copy(), x[n:].copy(), q_plus, qd_plus))
                    x = np.concatenate((q_plus, qd_plus))
                    t_global += t_end
                    outcome = "impact"
                else:
                    status = guard.status
                    message = (f"step {k}: {'hip below ' + format(options.min_hip_height, '.3g') + ' m' if status == 'fell' else 'state reached the singular set of the linearization'}"
                               f" at t = {t_end:.4g} s after the last impact")
                    outcome = "stop"
        if outcome == "stop":
            break

    result = _assemble(loop, chunks, imp_rows, n, status, message, nfev)
    return result


def _sample_times(t0: float, t1: float, dt: float) -> Array:
    ts = np.arange(t0, t1, dt)
    return np.append(ts, t1) if (len(ts) == 0 or ts[-1] < t1) else ts


def _assemble(loop: ClosedLoop, chunks: list, imp_rows: list, n: int, status: str, message: str,
              nfev: int) -> WalkResult:
    ts, qs, qds, taus, reqs, steps, tsteps = [], [], [], [], [], [], []
    for t_local, dense, k, offset in chunks:
        states = dense(t_local).T
        req_app = [loop.torques(t, s) for t, s in zip(t_local, states)]
        ts.append(offset + t_local)
        tsteps.append(t_local)
        qs.append(states[:, :n])
        qds.append(states[:, n:])
        reqs.append(np.array([r for r, _ in req_app]).reshape(len(t_local), -1))
        taus.append(np.array([a for _, a in req_app]).reshape(len(t_local), -1))
        steps.append(np.full(len(t_local), k))
    m = loop.robot.n_inputs
    cat = lambda parts, w: np.concatenate(parts) if parts else np.zeros((0, w))  # noqa: E731
    impacts = Impacts.empty(n) if not imp_rows else Impacts(
        t=np.array([r[0] for r in imp_rows]),
        q_minus=np.array([r[1] for r in imp_rows]), qd_minus=np.array([r[2] for r in imp_rows]),
        q_plus=np.array([r[3] for r in imp_rows]), qd_plus=np.array([r[4] for r in imp_rows]))
    return WalkResult(
        t=np.concatenate(ts) if ts else np.zeros(0), q=cat(qs, n), qd=cat(qds, n), tau=cat(taus, m),
        tau_requested=cat(reqs, m), step=np.concatenate(steps) if steps else np.zeros(0, int),
        t_step=np.concatenate(tsteps) if tsteps else np.zeros(0), impacts=impacts,
        status=status, message=message, nfev=nfev)
