"""Figures of merit of one walk, as used by ``walkctl sweep``."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..simulation import WalkResult

if TYPE_CHECKING:
    from ..experiment.build import Built
    from .feasibility import Feasibility

#: metric name -> one-line description with units in its last [...] (none: a count, flag or ratio, "1" in sweep files)
METRICS: dict[str, str] = {
    "steps_walked": "impacts before the walk ended (up to simulation.steps)",
    "walked": "1 if every step was walked, else 0",
    "spectral_radius": "largest |eigenvalue| of the Poincare map at its fixed point (time section t = T/2)",
    "feasible": "1 if every step was walked as a robot could (walkctl.analysis.feasibility), else 0",
    "peak_torque": "largest |applied torque| [N m]",
    "peak_requested_torque": "largest |torque the controller asked for| [N m]",
    "rms_torque": "RMS applied torque over the walk [N m]",
    "rms_tracking_error": "RMS of ||q - q_ref(t_step)|| over the walk [rad]",
    "min_clearance": "lowest swing-foot height away from lift-off and touch-down [m]",
    "estimation_error": "RMS norm of the observer's joint-rate error qd_hat - qd over the second half of the walk "
                        "(after the initial transient) [rad/s]; NaN without an observer",
    "cost_of_transport": "positive mechanical work / (total weight x distance walked) [1]",
}


def _rms(a: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(a)))) if a.size else math.nan


def _steady_estimation_error(result: WalkResult) -> float:
    if result.qd_hat is None or not len(result.t):
        return math.nan
    late = result.t >= 0.5 * (result.t[0] + result.t[-1])
    return _rms(np.linalg.norm(result.qd_hat[late] - result.qd[late], axis=1))


def walk_metrics(built: Built, result: WalkResult, clearance: np.ndarray,
                 feasibility: Feasibility | None = None) -> dict[str, float]:
    """Every metric of :data:`METRICS` except ``spectral_radius`` (``feasible`` from ``feasibility``, the walk's
    :class:`~walkctl.analysis.feasibility.Feasibility`: NaN without one)."""
    ref = built.reference
    plant = built.plant
    tau = result.tau
    n = plant.n_dof
    q_ref = ref.full_state(np.minimum(result.t_step, ref.t_max))[:, :n] if len(result.t) else np.zeros((0, n))
    dt = np.diff(result.t, prepend=result.t[:1]) if len(result.t) else np.zeros(0)
    actuated = result.qd[:, list(plant.actuated)] if result.qd.size else np.zeros((0, plant.n_inputs))
    work = float(np.sum(np.clip(np.sum(tau * actuated, axis=1), 0, None) * dt)) if tau.size else 0.0
    distance = float(sum(plant.swing_foot_forward(q) for q in result.impacts.q_minus))
    weight = plant.total_mass * plant.gravity
    return {
        "steps_walked": float(result.steps_completed),
        "walked": float(result.success),
        "feasible": math.nan if feasibility is None or not feasibility.checked
        else float(result.success and feasibility.feasible),
        "peak_torque": float(np.max(np.abs(tau))) if tau.size else math.nan,
        "peak_requested_torque": float(np.max(np.abs(result.tau_requested))) if result.tau_requested.size
        else math.nan,
        "rms_torque": _rms(tau),
        "rms_tracking_error": _rms(np.linalg.norm(result.q - q_ref, axis=1)) if len(result.t) else math.nan,
        "min_clearance": float(np.nanmin(clearance)) if np.isfinite(clearance).any() else math.nan,
        "estimation_error": _steady_estimation_error(result),
        "cost_of_transport": work / (weight * distance) if distance > 0 else math.nan,
    }

