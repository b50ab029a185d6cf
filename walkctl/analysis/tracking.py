"""Per-step tracking errors and swing-foot clearance of a walk, each gait in its own coordinates.

A reference step (chapters 4-5) is tracked in xi of (3.29) against xi_ref(t); an HZD gait in its outputs
(y, dy/dt), which are zero on its surface whatever the time (:func:`gait_errors` dispatches on the gait).
"""

from __future__ import annotations

from functools import singledispatch

import numpy as np

from ..linearization.acrobot_xi import AcrobotLinearization
from ..robots.base import Robot, over_samples
from ..simulation import WalkResult
from ..trajectories.hzd_gait import HZDGait
from ..trajectories.reference_step import ReferenceStep


@singledispatch
def gait_errors(reference: object, plant: Robot, result: WalkResult) -> dict[str, np.ndarray]:
    """The walk's errors from its gait, step durations and clearance (:func:`tracking_errors` for a reference
    step, :func:`output_errors` for an HZD gait)."""
    raise TypeError(f"no tracking errors are defined for a gait of type {type(reference).__name__}")


@gait_errors.register
def _(reference: ReferenceStep, plant: Robot, result: WalkResult) -> dict[str, np.ndarray]:
    return tracking_errors(reference, plant, result)


@gait_errors.register
def _(reference: HZDGait, plant: Robot, result: WalkResult) -> dict[str, np.ndarray]:
    return output_errors(reference, plant, result)


def output_errors(gait: HZDGait, plant: Robot, result: WalkResult) -> dict[str, np.ndarray]:
    """(y, dy/dt) right after each impact and just before it, step durations and clearance.

    y = H0 q - h_d(s) of the gait's virtual constraints at the plant's state; impact invariance makes the
    post-impact value zero on the orbit whatever the pre-impact speed, so a nonzero one measures how far the walk
    is from the gait's surface when the step starts.
    """
    vc = gait.constraints
    p = np.asarray(vc.H0).shape[0]

    def errors(qs: np.ndarray, qds: np.ndarray) -> np.ndarray:
        return np.array([np.concatenate(vc.outputs(q, qd)) for q, qd in zip(qs, qds)]).reshape(-1, 2 * p)

    imp = result.impacts
    return {"output_error_after_impact": errors(imp.q_plus, imp.qd_plus),
            "output_error_before_impact": errors(imp.q_minus, imp.qd_minus),
            "step_durations": np.diff(np.concatenate(([0.0], imp.t))),
            "swing_foot_clearance": swing_foot_clearance(plant, result, gait.period)}


def tracking_errors(reference: ReferenceStep, plant: Robot, result: WalkResult) -> dict[str, np.ndarray]:
    """xi - xi_ref right after each impact and at the end of each step, step durations and clearance.

    xi is evaluated on the reference's generalized Acrobot at the plant's (q1, q2, qd1, qd2).
    """
    lin = AcrobotLinearization(reference.robot)
    post, pre = [], []
    for qp, qdp in zip(result.impacts.q_plus, result.impacts.qd_plus):
        post.append(lin.xi(qp, qdp) - reference.xi(0.0))
    for k, (qm, qdm) in enumerate(zip(result.impacts.q_minus, result.impacts.qd_minus)):
        tk = float(result.t_step[result.step == k].max())  # controller time at the impact
        pre.append(lin.xi(qm, qdm) - reference.xi(min(tk, reference.t_max)))
    return {"xi_error_after_impact": np.array(post).reshape(-1, 4),
            "xi_error_before_impact": np.array(pre).reshape(-1, 4),
            "step_durations": np.diff(np.concatenate(([0.0], result.impacts.t))),
            "swing_foot_clearance": swing_foot_clearance(plant, result, reference.period)}


def swing_foot_clearance(robot: Robot, result: WalkResult, period: float, margin: float = 0.1) -> np.ndarray:
    """Lowest swing-foot height [m] of each step, away from lift-off and touch-down.

    Samples with ``margin * T < t_step < (1 - margin) * T`` count.  A negative
    value means the foot passed through the ground, which a straight-legged
    Acrobot must do at mid-step (``docs/thesis-corrections.md`` item 12).
    """
    steps, index = np.unique(result.step, return_inverse=True)
    out = np.full(len(steps), np.inf)
    keep = (result.t_step > margin * period) & (result.t_step < (1 - margin) * period)
    if keep.any():
        heights = over_samples(robot, "swing_foot_height", np.asarray(result.q, dtype=float)[keep]).reshape(-1)
        np.minimum.at(out, index.reshape(-1)[keep], heights)
    out[np.isinf(out)] = np.nan  # a step without a sample away from lift-off and touch-down
    return out
