"""The walk claims of ``walkctl reproduce`` (``check: walk``): a walk and what the thesis's sentence asks of it.

A thesis figure usually shows one step, or two, so besides the walk's outcome and its feasibility verdict
(:mod:`walkctl.analysis.feasibility`, under the actuator limits of the robot table) every walk gives the
numbers of its first step: the RMS tracking error over it, the error of its impact time (its duration less
T), its torque range, and, with an observer, the decay of the estimate error (in xi) from t = 0 to t = T.
``first_failure`` is the first thing a robot could not do: the first violation of the feasibility verdict or
the fall, whichever comes first, as condition, step (from 1) and time into the step.

In the full run every walk runs under both ``simulation.reference_end`` settings (``hold``: the controller's
clock stops at ``hold_after`` T; ``continue``: it runs on along the reference's extension); the judged walk is
the experiment's own setting, the other's outcome is reported beside it (``--quick`` runs the experiment's
own setting only).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..numerics import IntArray

if TYPE_CHECKING:
    from ..analysis.feasibility import Feasibility
    from ..experiment.build import Built
    from ..io.experiment import LoadedExperiment
    from ..simulation.result import WalkResult

#: the quantities of :func:`walk_values`, with what they are
QUANTITIES = {
    "outcome": "'walks', 'walks infeasibly (condition)' or 'falls in step k (status)'",
    "first_failure": "the first violation or the fall: 'torque in step 1 at 0.000 s', or 'none'",
    "failure_step": "step (from 1) of first_failure; inf if none",
    "fall_t_step": "time into its step at which the walk fell [s] (NaN: it walked)",
    "step1_rms_error": "RMS of ||q - q_ref(t_step)|| over the first step [rad]",
    "step1_impact_time_error": "duration of the first step less T [s] (NaN without an impact)",
    "step1_torque_range": "max - min of the applied torque over the first step [N m]",
    "estimate_decay": "estimate error |xi(q_hat, qd_hat) - xi(q, qd)| at t = T of step 1 over its value at t = 0",
}


def _first_step(built: Built, res: WalkResult) -> dict[str, float]:
    ref = built.reference
    n = built.plant.n_dof
    first = res.step == 0
    q_ref = ref.full_state(np.minimum(res.t_step[first], ref.t_max))[:, :n]
    err = np.linalg.norm(res.q[first] - q_ref, axis=1)
    tau = res.tau[first]
    out = {"step1_rms_error": float(np.sqrt(np.mean(err ** 2))) if err.size else math.nan,
           "step1_impact_time_error": float(res.impacts.t[0] - ref.period) if len(res.impacts.t) else math.nan,
           "step1_torque_min": float(tau.min()) if tau.size else math.nan,
           "step1_torque_max": float(tau.max()) if tau.size else math.nan}
    out["step1_torque_range"] = out["step1_torque_max"] - out["step1_torque_min"]
    if res.qd_hat is not None and first.any():
        out.update(_estimate_decay(built, res, np.flatnonzero(first)))
    return out


def _estimate_decay(built: Built, res: WalkResult, first: IntArray) -> dict[str, float]:
    """|xi(estimate) - xi(state)| at t = 0 and at t = T of step 1 (its end if sooner), as the thesis's Figs.
    6.4a and 6.6a show the estimates, in the linearizing coordinates xi of the reference's (generalized) Acrobot."""
    from ..linearization.acrobot_xi import AcrobotLinearization
    from ..trajectories.reference_step import ReferenceStep

    reference = built.reference
    if not isinstance(reference, ReferenceStep):  # an HZD gait has no embedded Acrobot's xi
        return {}
    lin = AcrobotLinearization(reference.robot)
    q_hat = res.q if res.q_hat is None else res.q_hat
    qd_hat = res.qd if res.qd_hat is None else res.qd_hat  # called only with estimates
    end = first[min(int(np.searchsorted(res.t_step[first], built.reference.period)), len(first) - 1)]
    e0, e1 = (float(np.linalg.norm(lin.xi(q_hat[i], qd_hat[i]) - lin.xi(res.q[i], res.qd[i])))
              for i in (first[0], end))
    return {"estimate_error_start": e0, "estimate_error_at_T": e1,
            "estimate_decay": e1 / e0 if e0 > 0 else math.nan}


def _first_failure(res: WalkResult, feasibility: Feasibility) -> tuple[str, float]:
    """The first violation or the fall (whichever is earlier), as a phrase and its step from 1."""
    v = feasibility.first if feasibility.checked else None
    fall = None if res.success else (res.steps_completed + 1, float(res.t[-1]) if len(res.t) else math.nan)
    if v is not None and (fall is None or v.time <= fall[1]):
        return f"{v.condition} in step {v.step + 1} at {v.t_step:.3f} s into it", float(v.step + 1)
    if fall is not None:
        into = float(res.t_step[-1]) if len(res.t_step) else math.nan
        return f"fall ({res.status}) in step {fall[0]} at {into:.3f} s into it", float(fall[0])
    return "none", math.inf


def walk_values(loaded: LoadedExperiment, steps: int | None, out: Path) -> tuple[dict[str, Any], str, str]:
    """One walk of ``loaded``: its values (:data:`QUANTITIES` and the expectation's ``as_expected``), its text
    and its result file."""
    from ..experiment import run_simulation

    run = run_simulation(loaded, output=out, steps=steps, unsaturated=False, overwrite=True)
    res, verdict = run.result, run.analysis["feasibility"]
    full = loaded.config.simulation.steps
    n_steps = steps or full
    values: dict[str, Any] = {"status": res.status, "steps_completed": res.steps_completed,
                              "peak_torque": float(np.max(np.abs(res.tau))) if res.tau.size else 0.0,
                              "walked": float(res.success), "feasible": float(verdict.feasible)}
    first = verdict.first
    values["outcome"] = (("walks" + ("" if first is None else f" infeasibly ({first.condition})")) if res.success
                         else f"falls in step {res.steps_completed + 1} ({res.status})")
    values["fall_t_step"] = math.nan if res.success or not len(res.t_step) else float(res.t_step[-1])
    values["first_failure"], values["failure_step"] = _first_failure(res, verdict)
    values.update(_first_step(run.built, res))
    errors = run.analysis.get("xi_error_after_impact")
    if errors is not None and len(errors):
        values["first_impact_error"] = float(np.linalg.norm(errors[0]))
        values["last_impact_error"] = float(np.linalg.norm(errors[-1]))
    fell = "" if res.success else f" at {values['fall_t_step']:.3f} s into it"
    text = (f"{values['outcome']}{fell}, {n_steps} steps run, peak |tau| {values['peak_torque']:.3g} N m; first "
            f"failure: {values['first_failure']}; step 1: RMS error {values['step1_rms_error']:.3g} rad, impact "
            f"time error {values['step1_impact_time_error']:+.3g} s, tau in [{values['step1_torque_min']:.3g}, "
            f"{values['step1_torque_max']:.3g}] N m")
    if "estimate_decay" in values:
        text += (f", xi estimate error {values['estimate_error_start']:.3g} -> {values['estimate_error_at_T']:.3g} "
                 f"at T (ratio {values['estimate_decay']:.3g})")
    text += f"; {verdict.verdict()}"
    expect = loaded.config.expect
    if expect is not None:
        ok, sentence = expect.verdict(res.status, res.steps_completed, n_steps, full, verdict)
        values["as_expected"] = ok
        text += f"; {sentence}"
    return values, text, str(run.path)


def other_reference_end(experiment: Path, overrides: list[str], setting: str, steps: int | None,
                        out: Path) -> tuple[str, str]:
    """The walk under the other ``simulation.reference_end``: (that setting, its outcome and first failure)."""
    from ..io.experiment import load_experiment

    other = "continue" if setting == "hold" else "hold"
    loaded = load_experiment(experiment, [*overrides, f"simulation.reference_end={other}"])
    values, _, _ = walk_values(loaded, steps, out)
    return other, f"{values['outcome']}, first failure: {values['first_failure']}"
