"""What a gait costs and how it behaves once settled: the figures of merit of a walk's last steps.

A walk starts from an error and settles on its periodic orbit; what a robot must do on that orbit differs
from the transient's peak.  :func:`orbit_metrics` splits the two: over the last ``last`` steps (the orbit)
and over the steps before (the transient), the peak applied torque at t = 0+ (the first sample of each step,
just after the impact) and over the step, the friction ratio of the stance foot, the post-impact
constraint error of the constrained joints (:meth:`walkctl.linearization.embedding.EmbeddedAcrobot.
constraint_error`: :math:`e_k = \\dot q_k^+ - \\varphi_k'(q_2^+)\\,\\dot q_2^+`), the average speed, step
length and period, and the mechanical cost of transport (positive actuator work over weight and distance).
``tools/gait_table.py`` prints them as the table of ``docs/four-link.md``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..robots.base import Robot
from ..simulation.result import WalkResult
from .feasibility import motor_torques
from .hypotheses import friction_ratio, ground_forces

if TYPE_CHECKING:
    from ..robots.base import GeneralizedAcrobot


def _steps_mask(result: WalkResult, first: int, stop: int) -> np.ndarray:
    step = np.asarray(result.step, dtype=int)
    return (step >= first) & (step < stop)


def orbit_metrics(plant: Robot, model: GeneralizedAcrobot, result: WalkResult, last: int = 10) -> dict[str, float]:
    """Figures of merit of the last ``last`` completed steps of ``result`` and of the transient before them.

    Parameters
    ----------
    plant : Robot
        The simulated robot (forces, kinematics, mass).
    model : object
        The controller's model: an embedded Acrobot with ``constraint_error`` for a robot with constrained
        joints, else anything (the constraint error is then NaN).
    result : WalkResult
        A walk of more than ``last`` steps.
    last : int
        Steps counted as the orbit.

    Returns
    -------
    dict
        ``orbit_peak_torque_0`` and ``transient_peak_torque_0`` [N m] (at t = 0+; the motors' torques,
        :func:`~walkctl.analysis.feasibility.motor_torques`), ``orbit_peak_torque``,
        ``transient_peak_torque`` [N m] (over the step), ``orbit_friction_ratio`` [1],
        ``orbit_constraint_error`` [rad/s] (largest |e_k| after the orbit's impacts), ``speed`` [m/s],
        ``step_length`` [m], ``period`` [s], ``cost_of_transport`` [1], all of the orbit; NaN where the walk
        has too few steps.
    """
    n_imp = len(result.impacts)
    out = {k: math.nan for k in ("orbit_peak_torque_0", "transient_peak_torque_0", "orbit_peak_torque",
                                 "transient_peak_torque", "orbit_friction_ratio", "orbit_constraint_error",
                                 "speed", "step_length", "period", "cost_of_transport")}
    if n_imp <= last:
        return out
    first = n_imp - last  # the orbit: steps first .. n_imp - 1, each ended by its impact
    tau = np.abs(motor_torques(plant, np.asarray(result.tau, dtype=float).reshape(len(result.t), -1)))  # motors
    step = np.asarray(result.step, dtype=int)
    starts = np.r_[True, np.diff(step) != 0]  # the first sample of each step: t = 0+ after its impact
    orbit, transient = _steps_mask(result, first, n_imp), _steps_mask(result, 0, first)
    for name, mask in (("orbit", orbit), ("transient", transient)):
        if mask.any():
            out[f"{name}_peak_torque"] = float(tau[mask].max())
            out[f"{name}_peak_torque_0"] = float(tau[mask & starts].max())
    F = ground_forces(plant, result)
    out["orbit_friction_ratio"] = float(friction_ratio(F)[orbit].max())
    error = getattr(model, "constraint_error", None)
    if callable(error) and plant.n_dof > 2:
        k = plant.n_dof - 2
        # step j starts from impact j - 1: the orbit's steps from impacts first - 1 .. n_imp - 2
        after = slice(first - 1, n_imp - 1)
        errors = [np.abs(error(qp, qdp)[k:]).max()
                  for qp, qdp in zip(result.impacts.q_plus[after], result.impacts.qd_plus[after])]
        out["orbit_constraint_error"] = float(max(errors))
    t_imp = np.asarray(result.impacts.t, dtype=float)
    duration = float(t_imp[n_imp - 1] - t_imp[first - 1])
    distance = float(sum(plant.swing_foot_forward(q) for q in result.impacts.q_minus[first:n_imp]))
    out["period"] = duration / last
    out["step_length"] = distance / last
    out["speed"] = distance / duration
    dt = np.diff(np.asarray(result.t, dtype=float), prepend=float(result.t[0]))
    rates = np.asarray(result.qd, dtype=float)[:, list(plant.actuated)]
    power = np.clip(np.sum(np.asarray(result.tau, dtype=float) * rates, axis=1), 0, None)
    out["cost_of_transport"] = float(np.sum((power * dt)[orbit])) / (plant.total_mass * plant.gravity * distance)
    return out
