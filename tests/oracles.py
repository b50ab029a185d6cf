"""Reference paths that a fast path replaced, kept as oracles: the tests compare the fast path with them, and
``benchmarks/`` measures them as the baseline.  Nothing here imports the test configuration."""

from __future__ import annotations

import math

import numpy as np


def hypothesis_report_per_sample(robot, result):
    """The per-sample loop that ``hypothesis_report`` replaced (walkctl 0.2.0.dev0 before issue 21)."""
    from walkctl.analysis.hypotheses import HYPOTHESIS_METRICS, ground_frame, _ranges

    steps = np.unique(result.step) if len(result.t) else np.zeros(0, int)
    out = {k: np.full(len(steps), np.nan) for k in HYPOTHESIS_METRICS}
    ranges = _ranges(robot)
    lo = np.array([r[0] if r else -np.inf for r in ranges])
    hi = np.array([r[1] if r else np.inf for r in ranges])
    for i, k in enumerate(steps):
        mask = result.step == k
        forces = []
        for q, qd, tau in zip(result.q[mask], result.qd[mask], result.tau[mask]):
            qdd = robot.acceleration(q, qd, tau)
            forces.append(robot.stance_reaction(q, qd, qdd))
        F = np.array(forces).reshape(-1, 2)
        if len(F):
            out["min_normal_force"][i] = float(F[:, 1].min())
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = np.abs(F[:, 0]) / F[:, 1]
            out["max_friction_ratio"][i] = float(np.max(np.where(F[:, 1] > 0, ratio, np.inf)))
        excess = np.maximum(result.q[mask] - hi, lo - result.q[mask])
        out["max_range_violation"][i] = float(max(0.0, float(np.max(excess)) if excess.size else 0.0))
        if k < len(result.impacts):
            qde, impulse = robot.impact(result.impacts.q_minus[k], result.impacts.qd_minus[k])
            t_imp, n_imp = ground_frame(robot, impulse)
            out["impact_normal_impulse"][i] = n_imp
            out["impact_friction_ratio"][i] = abs(t_imp) / n_imp if n_imp > 0 else math.inf
            out["liftoff_velocity"][i] = ground_frame(robot, qde[robot.n_dof:])[1]
    return out
