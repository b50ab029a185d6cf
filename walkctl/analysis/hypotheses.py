"""What the model of section 2.2 assumes, checked on a walk, step by step.

The swing phase (2.7) pins the stance foot, and the impact model (2.30)-(2.36)
rests on the hypotheses H1-H7.  The physics behind them, checked here:

* the stance foot stays on the ground and does not slip: the normal ground
  force N stays positive and the tangential one within the friction cone,
  :math:`|T| \\le \\mu N`, with the force from Newton's law for the whole robot
  (:meth:`~walkctl.robots.planar_biped.PlanarBiped.stance_reaction`);
* the impact impulse F_2 of (2.36) is one the ground can give (H3, H5): it
  pushes up, :math:`F^N > 0`, within the cone, :math:`|F^T| \\le \\mu F^N`;
* the trailing foot lifts off after the impact (H4): the old stance foot's
  velocity just after the impact, from the free-base solution of (2.36), points
  away from the ground;
* every joint stays within its range (knee hyperextension is a joint limit).

Each is a per-step metric of every walk; the feasibility verdict
(:mod:`walkctl.analysis.feasibility`) judges them sample by sample, and ``simulation.stop_on`` ends the walk
where one fails.
"""

from __future__ import annotations

import math

import numpy as np

from ..robots.base import Robot, over_samples
from ..simulation import WalkResult

#: metric -> description with units, per step
HYPOTHESIS_METRICS: dict[str, str] = {
    "min_normal_force": "lowest normal ground force on the stance foot over the step [N]; must stay > 0",
    "max_friction_ratio": "largest |tangential| / normal ground force on the stance foot over the step [1]; must "
                          "stay <= the friction coefficient",
    "impact_normal_impulse": "normal impulse of the ground on the landing foot at the step's impact [N s]; must be > 0",
    "impact_friction_ratio": "|tangential| / normal impulse at the impact [1]; must be <= the friction coefficient",
    "liftoff_velocity": "normal velocity of the trailing foot just after the impact [m/s]; must be >= 0 (it lifts off)",
    "max_range_violation": "largest excursion of a joint beyond its range over the step [rad]; 0 when within",
}


def _ranges(robot: Robot) -> list[tuple[float, float] | None]:
    topo = getattr(robot, "topology", None)
    return list(topo.ranges) if topo is not None else [None] * robot.n_dof


def ground_forces(robot: Robot, result: WalkResult) -> np.ndarray:
    """The stance foot's ground force (tangential, normal) [N] at every sample, shape (N, 2): the acceleration of
    (2.7) under the applied torques, then Newton's law for the whole robot, on all samples at once."""
    if not len(result.t):
        return np.zeros((0, 2))
    q, qd = np.asarray(result.q, dtype=float), np.asarray(result.qd, dtype=float)
    qdd = over_samples(robot, "acceleration", q, qd, np.asarray(result.tau, dtype=float)).reshape(q.shape)
    return np.asarray(over_samples(robot, "stance_reaction", q, qd, qdd), dtype=float).reshape(-1, 2)


def friction_ratio(forces: np.ndarray) -> np.ndarray:
    """|T| / N of :func:`ground_forces` (shape (N, 2)), per sample; inf where N <= 0 (no cone holds the foot)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(forces[:, 1] > 0, np.abs(forces[:, 0]) / forces[:, 1], np.inf)


def hypothesis_report(robot: Robot, result: WalkResult, forces: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Per-step arrays of :data:`HYPOTHESIS_METRICS` (NaN where a step has no impact); ``forces``: the
    :func:`ground_forces` of ``result``, when computed already.

    The ground force of every sample comes from (2.7) and Newton's law for the whole robot, evaluated on all
    samples at once (:func:`~walkctl.robots.base.over_samples`: a :class:`~walkctl.robots.planar_biped.PlanarBiped`
    runs its generated model on arrays), then reduced per step; the impacts (2.36) are solved one by one.
    ``tests/test_analysis.py`` checks the result against the per-sample loop.
    """
    steps, index = (np.unique(result.step, return_inverse=True) if len(result.t)
                    else (np.zeros(0, int), np.zeros(0, int)))
    out = {k: np.full(len(steps), np.nan) for k in HYPOTHESIS_METRICS}
    if len(steps):
        q = np.asarray(result.q, dtype=float)
        F = ground_forces(robot, result) if forces is None else forces
        ratio = friction_ratio(F)
        out["min_normal_force"] = _per_step(np.minimum, F[:, 1], index, len(steps), np.inf)
        out["max_friction_ratio"] = _per_step(np.maximum, ratio, index, len(steps), -np.inf)
        ranges = _ranges(robot)
        lo = np.array([r[0] if r else -np.inf for r in ranges])
        hi = np.array([r[1] if r else np.inf for r in ranges])
        excess = np.max(np.maximum(q - hi, lo - q), axis=1)
        # fmax: 0 where a step's excess is NaN, as max(0.0, nan) of the per-step definition
        out["max_range_violation"] = np.fmax(_per_step(np.maximum, excess, index, len(steps), -np.inf), 0.0)
    for i, k in enumerate(steps):
        if k < len(result.impacts):
            qm, qdm = result.impacts.q_minus[k], result.impacts.qd_minus[k]
            qde, impulse = robot.impact(qm, qdm)
            t_imp, n_imp = ground_frame(robot, impulse)
            out["impact_normal_impulse"][i] = n_imp
            out["impact_friction_ratio"][i] = abs(t_imp) / n_imp if n_imp > 0 else math.inf
            out["liftoff_velocity"][i] = ground_frame(robot, qde[robot.n_dof:])[1]
    return out


def _per_step(reduce: np.ufunc, values: np.ndarray, index: np.ndarray, count: int, start: float) -> np.ndarray:
    """``reduce`` (np.minimum or np.maximum) of ``values`` over the samples of each step (``index``: the step's
    position of every sample)."""
    acc = np.full(count, start)
    reduce.at(acc, index, values)
    return acc


def ground_frame(robot: Robot, v: np.ndarray) -> tuple[float, float]:
    """(tangential, normal) components of a planar vector in the frame of the sloped ground."""
    s, c = math.sin(robot.slope), math.cos(robot.slope)
    return float(v[0] * c - v[1] * s), float(v[0] * s + v[1] * c)


def violations(robot: Robot, report: dict[str, np.ndarray]) -> list[str]:
    """One line per step and hypothesis that fails, in plain words."""
    mu = robot.friction
    lines = []
    checks = (("min_normal_force", lambda v: v <= 0, "the stance foot lifts off (normal force {v:.3g} N)"),
              ("max_friction_ratio", lambda v: v > mu, f"the stance foot slips (|T|/N = {{v:.3g}} > mu = {mu:g})"),
              ("impact_normal_impulse", lambda v: v <= 0, "the impact impulse pulls the foot down ({v:.3g} N s)"),
              ("impact_friction_ratio", lambda v: v > mu, f"the landing foot slips (|T|/N = {{v:.3g}} > mu = {mu:g})"),
              ("liftoff_velocity", lambda v: v < 0, "the trailing foot does not lift off ({v:.3g} m/s)"),
              ("max_range_violation", lambda v: v > 1e-9, "a joint leaves its range by {v:.3g} rad"))
    for key, bad, text in checks:
        for k, v in enumerate(report.get(key, [])):
            if np.isfinite(v) and bad(v) or (key == "max_friction_ratio" and v == np.inf):
                lines.append(f"step {k + 1}: " + text.format(v=v))
    return lines
