"""Could a robot do this walk?  The feasibility verdict of every walk.

A walk that the simulation completes is not yet a walk a machine could do.  It is **feasible** when, at
every recorded sample (``simulation.sample_time`` apart, 1 ms by default; the first sample of each step is
its state at t = 0+, just after the impact) and at every impact:

``torque``
    the torque of each motor is within the robot's ``actuators.torque_limit`` (a saturation that
    clips at that limit never lets it out; the requested torque is reported beside it);
``friction``
    the stance foot's normal force is positive and :math:`|T| \\le \\mu N` (section 2.2, hypothesis H5),
    and the impact impulse of (2.36) pushes up, inside the cone, :math:`|F^T| \\le \\mu F^N` (H3, H5);
``liftoff``
    the trailing foot leaves the ground after the impact (H4: its normal velocity just after is >= 0);
``clearance``
    the swing foot stays at least ``min_clearance`` above the ground over the middle of the step
    (``clearance_window``, fractions of the step's duration);
``range``
    no joint leaves its range (``segments[].range``);
``rate``
    no motor turns faster than ``actuators.rate_limit``.

The motors are the actuated joints unless the table lists ``actuators.motors`` (RABBIT's hip motors sit
between the torso and each femur): their torques u follow from the generalized torques by virtual work,
:math:`\\tau = M_a^T u` (:func:`motor_torques`), their rates are :math:`M \\dot q`.

A swing leg without a knee cannot shorten, so its foot must pass through the ground at mid-step
(``docs/thesis-corrections.md`` item 12): for such a robot the clearance is not judged unless
``feasibility.clearance: judged``, and the verdict says "feasible (foot scuffing not judged)".

The ground forces come from Newton's law for the whole robot over all samples at once
(:mod:`walkctl.analysis.hypotheses`, the same arrays as the per-step hypothesis metrics).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal, cast

import numpy as np
from pydantic import Field, model_validator

from ..fields import Strict, quantity
from ..robots.base import Robot, over_samples
from ..robots.motors import actuator_limits, motor_map, motor_torques  # noqa: F401  (this module's API since 0.2)
from ..simulation.result import WalkResult, fall_phrase

#: the conditions, in the order a verdict lists them
CONDITIONS: tuple[str, ...] = ("torque", "friction", "liftoff", "clearance", "range", "rate")
Condition = Literal["torque", "friction", "liftoff", "clearance", "range", "rate"]

#: relative slack on a limit: a saturation clips exactly at it, and a sample at it is within it
LIMIT_SLACK = 1e-9
#: a joint within this of its range's end [rad] is within its range (as the hypothesis metric)
RANGE_SLACK = 1e-9


class FeasibilityConfig(Strict):
    """``feasibility:`` of an experiment: how its walks are judged (:mod:`walkctl.analysis.feasibility`)."""

    check: bool = Field(True, description="judge every walk; false: no verdict (the walk is reported as not judged)")
    clearance: Literal["auto", "judged", "not_judged"] = Field(
        "auto", description="auto: judge the swing foot's clearance only on a robot whose swing leg can shorten (a "
                            "knee); a straight swing leg must scuff at mid-step (docs/thesis-corrections.md item 12)")
    clearance_window: tuple[float, float] = quantity(
        (0.1, 0.9), "1", "project choice", "the part of each step, as fractions of its duration, in which the swing "
        "foot must stay above min_clearance (lift-off and touch-down are at the ground)")
    min_clearance: float = quantity(0.0, "m", "project choice", "lowest swing-foot height allowed inside the window",
                                    ge=-1, le=1)

    @model_validator(mode="after")
    def _window(self) -> "FeasibilityConfig":
        lo, hi = self.clearance_window
        if not 0 <= lo < hi <= 1:
            raise ValueError(f"clearance_window {list(self.clearance_window)} must be [start, end] with "
                             f"0 <= start < end <= 1")
        return self


@dataclass(frozen=True)
class Violation:
    """The first time a walk breaks one condition.

    ``joint`` names the joint (torque, range, rate) or the foot; ``value`` against ``limit`` in ``units``.
    """

    condition: str
    step: int
    time: float
    t_step: float
    value: float
    limit: float
    units: str
    joint: str = ""
    what: str = ""
    #: where it happened: the index of the sample, or of the impact (-1: not that kind)
    sample: int = -1
    impact: int = -1

    def sentence(self) -> str:
        who = f" {self.joint}" if self.joint else ""
        unit = f" {self.units}" if self.units else ""
        return (f"{self.condition}{who}: {self.what} {self.value:.4g}{unit} against {self.limit:.4g}{unit}, step "
                f"{self.step + 1} (t = {self.time:.4f} s, {self.t_step:.4f} s into the step)")

    def as_dict(self) -> dict[str, Any]:
        return {"condition": self.condition, "joint": self.joint, "step": self.step, "time": self.time,
                "t_step": self.t_step, "value": self.value, "limit": self.limit, "units": self.units,
                "what": self.what, "sample": self.sample, "impact": self.impact}


@dataclass(frozen=True)
class Feasibility:
    """The verdict of one walk: feasible, or its first violation (and the first of each condition).

    ``peaks`` holds the worst value of each quantity over the walk (requested and applied torque, rate, friction
    ratio, clearance...), ``limits`` the limits it was judged against.
    """

    judged: tuple[str, ...]
    violations: tuple[Violation, ...]
    clearance_judged: bool
    peaks: dict[str, float] = field(default_factory=dict)
    limits: dict[str, Any] = field(default_factory=dict)
    checked: bool = True

    @property
    def feasible(self) -> bool:
        return self.checked and not self.violations

    @property
    def first(self) -> Violation | None:
        # at an impact's time the impact comes before the next step's first sample (t = 0+), which shares it
        return min(self.violations, key=lambda v: (v.time, v.impact < 0, CONDITIONS.index(v.condition))) \
            if self.violations else None

    def verdict(self) -> str:
        """One line: ``feasible``, ``feasible (foot scuffing not judged)`` or ``infeasible: <first violation>``."""
        if not self.checked:
            return "feasibility not judged (feasibility.check: false)"
        first = self.first
        if first is None:
            return "feasible" + ("" if self.clearance_judged else " (foot scuffing not judged)")
        others = sorted({v.condition for v in self.violations} - {first.condition}, key=CONDITIONS.index)
        return "infeasible: " + first.sentence() + (f"; also {', '.join(others)}" if others else "")

    def as_dict(self) -> dict[str, Any]:
        return {"checked": self.checked, "feasible": self.feasible, "verdict": self.verdict(),
                "judged": list(self.judged), "clearance_judged": self.clearance_judged,
                "first": self.first.as_dict() if self.first else None,
                "violations": [v.as_dict() for v in self.violations],
                "peaks": {k: _json_float(v) for k, v in self.peaks.items()}, "limits": self.limits}


def from_dict(d: dict[str, Any]) -> Feasibility | None:
    """The verdict stored by :meth:`Feasibility.as_dict` (a result file's root attribute ``feasibility``); None
    for ``{}`` (a file written before walkctl 0.2)."""
    if not d:
        return None
    fields = set(Violation.__dataclass_fields__)
    violations = tuple(Violation(**{k: v for k, v in row.items() if k in fields}) for row in d.get("violations", []))
    peaks = {k: (math.nan if v is None else float(v)) for k, v in d.get("peaks", {}).items()}
    return Feasibility(tuple(d.get("judged", ())), violations, bool(d.get("clearance_judged", False)), peaks,
                       dict(d.get("limits", {})), bool(d.get("checked", True)))


def _json_float(v: float) -> float | None:
    return float(v) if math.isfinite(v) else None


def not_judged() -> Feasibility:
    """The verdict of a walk judged with ``feasibility.check: false``."""
    return Feasibility((), (), False, checked=False)


def swing_leg_shortens(robot: Robot) -> bool:
    """Whether the swing leg has a joint between the hip and the foot (a knee) that can lift the foot clear."""
    topo = getattr(robot, "topology", None)
    return topo is not None and len(topo.swing_path) > 1


def judge(robot: Robot, result: WalkResult, period: float, config: FeasibilityConfig | None = None,
          conditions: tuple[str, ...] = CONDITIONS, *, hypotheses: dict[str, np.ndarray] | None = None,
          forces: np.ndarray | None = None) -> Feasibility:
    """The feasibility verdict of ``result`` on ``robot`` (the plant that walked).

    Parameters
    ----------
    robot : Robot
        The simulated plant: its actuator limits, joint ranges, friction coefficient and ground forces.
    result : WalkResult
        The walk, samples and impacts.
    period : float
        The reference's step time T [s]: the clearance window of a step that ends without an impact.
    config : FeasibilityConfig, optional
        The experiment's ``feasibility:`` settings.
    conditions : tuple of str
        The conditions to judge (a subset of :data:`CONDITIONS`; ``simulation.stop_on`` judges only its own).
    hypotheses, forces : optional
        The :func:`~walkctl.analysis.hypotheses.hypothesis_report` and the
        :func:`~walkctl.analysis.hypotheses.ground_forces` of ``result``, when computed already (the analysis of
        a walk computes them once for both).

    Returns
    -------
    Feasibility
    """
    config = config or FeasibilityConfig()
    if not config.check:
        return not_judged()
    clearance_judged = config.clearance == "judged" or (config.clearance == "auto" and swing_leg_shortens(robot))
    judged = tuple(c for c in conditions if c != "clearance" or clearance_judged)
    torque_lim, rate_lim = actuator_limits(robot)
    names = tuple(getattr(robot, "joint_names", [f"q{j + 1}" for j in range(robot.n_dof)]))
    rows, motors = motor_map(robot)
    act = list(robot.actuated)
    found: list[Violation] = []
    peaks: dict[str, float] = {}
    t = np.asarray(result.t, dtype=float)
    step = np.asarray(result.step, dtype=int)
    t_step = np.asarray(result.t_step, dtype=float)
    q, qd = np.asarray(result.q, dtype=float), np.asarray(result.qd, dtype=float)
    tau = np.asarray(result.tau, dtype=float).reshape(len(t), -1)
    req = np.asarray(result.tau_requested, dtype=float).reshape(len(t), -1)
    u, u_req = motor_torques(robot, tau), motor_torques(robot, req)  # the motors' torques and rates
    omega = qd @ rows.T

    def first_sample(bad: np.ndarray) -> int | None:
        idx = np.flatnonzero(bad)
        return int(idx[0]) if idx.size else None

    def at(i: int, condition: str, value: float, limit: float, units: str, joint: str = "", what: str = "") -> None:
        found.append(Violation(condition, int(step[i]), float(t[i]), float(t_step[i]), float(value), float(limit),
                               units, joint, what, sample=i))

    if len(t):
        peaks["torque"] = float(np.max(np.abs(u))) if u.size else 0.0
        peaks["requested_torque"] = float(np.max(np.abs(u_req))) if u_req.size else 0.0
        peaks["rate"] = float(np.max(np.abs(omega))) if omega.size else 0.0
    if "torque" in judged and len(t):
        _first_over(np.abs(u), torque_lim, list(motors), "N m", "applied torque", first_sample, at, "torque")
    if "rate" in judged and len(t) and act:
        _first_over(np.abs(omega), rate_lim, list(motors), "rad/s", "motor rate", first_sample, at, "rate")
    if "range" in judged and len(t):
        ranges = list(getattr(getattr(robot, "topology", None), "ranges", [None] * robot.n_dof))
        for j, r in enumerate(ranges):
            if r is None:
                continue
            out = np.maximum(r[0] - q[:, j], q[:, j] - r[1])
            i = first_sample(out > RANGE_SLACK)
            if i is not None:
                end = r[0] if q[i, j] < r[0] else r[1]
                at(i, "range", q[i, j], end, "rad", names[j], "angle beyond its range's end")
    if "friction" in judged or "liftoff" in judged:
        _ground(robot, result, forces, hypotheses, judged, peaks, first_sample, at, found)
    if len(t):  # the lowest swing foot is reported whether or not it is judged
        _clearance(robot, result, period, config, "clearance" in judged, peaks, first_sample, at)
    limits = {"torque_limit": [_json_float(v) for v in torque_lim], "rate_limit": [_json_float(v) for v in rate_lim],
              "friction": float(robot.friction), "actuated": [names[j] for j in act], "motors": list(motors),
              "clearance_window": list(config.clearance_window), "min_clearance": config.min_clearance,
              "source": getattr(getattr(robot, "topology", None), "limits_source", "")}
    first_of: dict[str, Violation] = {}
    for v in sorted(found, key=lambda v: (v.time, v.impact < 0)):
        first_of.setdefault(v.condition, v)
    ordered = tuple(first_of[c] for c in CONDITIONS if c in first_of)
    return Feasibility(judged, ordered, clearance_judged, peaks, limits)


#: the index of the first True of a boolean row mask (None: none), as ``Feasibility`` judges a walk
FirstSample = Callable[[np.ndarray], "int | None"]
#: records one violation: (sample, condition, value, limit, units, joint, what)
Record = Callable[[int, str, float, float, str, str, str], None]


def _first_over(values: np.ndarray, limits: np.ndarray, joints: list[str], units: str, what: str, first_sample: FirstSample,
                at: Record, condition: str) -> None:
    """The earliest sample at which any column of ``values`` exceeds its limit (with :data:`LIMIT_SLACK`); of the
    columns over their limits there, the one furthest over it."""
    over = values > limits * (1 + LIMIT_SLACK)
    i = first_sample(cast(np.ndarray, over.any(axis=1)))  # a row mask: axis 1 of a 2-d array
    if i is not None:
        with np.errstate(divide="ignore", invalid="ignore"):
            j = int(np.argmax(np.where(over[i], values[i] / limits, -np.inf)))
        at(i, condition, values[i, j], limits[j], units, joints[j], what)


def _ground(robot: Robot, result: WalkResult, forces: np.ndarray | None, hypotheses: dict[str, np.ndarray] | None,
            judged: tuple[str, ...], peaks: dict[str, float], first_sample: FirstSample, at: Record,
            found: list[Violation]) -> None:
    """Stance-foot forces at the samples, and the impulse and lift-off at each impact (the hypothesis report's
    per-step values where given: step k ends with impact k)."""
    from .hypotheses import friction_ratio, ground_forces, ground_frame

    mu = float(robot.friction)
    if len(result.t):
        F = ground_forces(robot, result) if forces is None else forces
        ratio = friction_ratio(F)
        peaks["min_normal_force"] = float(np.min(F[:, 1]))
        peaks["friction_ratio"] = float(np.max(ratio))
        if "friction" in judged:
            i = first_sample(F[:, 1] <= 0)
            if i is not None:
                at(i, "friction", F[i, 1], 0.0, "N", "stance foot", "normal ground force")
            i = first_sample((F[:, 1] > 0) & (ratio > mu))
            if i is not None:
                at(i, "friction", ratio[i], mu, "", "stance foot", "friction ratio |T|/N")
    imp = result.impacts
    worst_ratio, worst_lift = 0.0, math.inf
    step = np.asarray(result.step, dtype=int)
    clock = np.full(len(imp), np.nan)  # the controller's clock at each impact: its step's last sample
    if len(imp) and len(step):
        done = step < len(imp)
        np.fmax.at(clock, step[done], np.asarray(result.t_step, dtype=float)[done])
    for k in range(len(imp)):
        if hypotheses is not None:  # its steps are 0, 1, ...: step k's entries are impact k's
            normal = float(hypotheses["impact_normal_impulse"][k])
            ratio_k = float(hypotheses["impact_friction_ratio"][k])
            lift = float(hypotheses["liftoff_velocity"][k])
        else:
            qde, impulse = robot.impact(imp.q_minus[k], imp.qd_minus[k])
            tangential, normal = ground_frame(robot, impulse)
            lift = ground_frame(robot, qde[robot.n_dof:])[1]
            ratio_k = abs(tangential) / normal if normal > 0 else math.inf
        worst_ratio, worst_lift = max(worst_ratio, ratio_k), min(worst_lift, lift)
        tk = float(imp.t[k])
        where = (k, tk, float(clock[k]))
        if "friction" in judged and normal <= 0:
            found.append(Violation("friction", *where, normal, 0.0, "N s", "landing foot", "normal impact impulse",
                                   impact=k))
        elif "friction" in judged and ratio_k > mu:
            found.append(Violation("friction", *where, ratio_k, mu, "", "landing foot", "impact impulse ratio",
                                   impact=k))
        if "liftoff" in judged and lift < 0:
            found.append(Violation("liftoff", *where, lift, 0.0, "m/s", "trailing foot",
                                   "normal velocity after the impact", impact=k))
    if len(imp):
        peaks["impact_friction_ratio"] = worst_ratio
        peaks["liftoff_velocity"] = worst_lift


def _clearance(robot: Robot, result: WalkResult, period: float, config: FeasibilityConfig, judge_it: bool,
               peaks: dict[str, float], first_sample: FirstSample, at: Record) -> None:
    """The swing foot's height inside each step's window."""
    step = np.asarray(result.step, dtype=int)
    t_step = np.asarray(result.t_step, dtype=float)
    # a step that ended in an impact lasts until its last sample (the state at the impact, on the controller's
    # clock); the last one, still under way, the reference's T
    n_imp = len(result.impacts)
    ends = np.full(int(step.max()) + 1, -np.inf)
    np.maximum.at(ends, step, t_step)
    ends[n_imp:] = period
    duration = ends[step]
    lo, hi = config.clearance_window
    inside = (t_step > lo * duration) & (t_step < hi * duration)
    if not inside.any():
        return
    heights = np.full(len(step), np.inf)
    heights[inside] = over_samples(robot, "swing_foot_height", np.asarray(result.q, dtype=float)[inside]).reshape(-1)
    peaks["min_clearance"] = float(np.min(heights[inside]))
    if judge_it:
        i = first_sample(heights < config.min_clearance)
        if i is not None:
            at(i, "clearance", heights[i], config.min_clearance, "m", "swing foot", "height above the ground")


def saturated_fraction(robot: Robot, result: WalkResult) -> np.ndarray:
    """Per step: the fraction of its samples at which some actuator's request exceeded the applied torque
    (the saturation clipped it) [1]."""
    steps, index = (np.unique(result.step, return_inverse=True) if len(result.t)
                    else (np.zeros(0, int), np.zeros(0, int)))
    if not len(steps):
        return np.zeros(0)
    tau = np.asarray(result.tau, dtype=float).reshape(len(result.t), -1)
    req = np.asarray(result.tau_requested, dtype=float).reshape(len(result.t), -1)
    clipped = (np.abs(req - tau) > LIMIT_SLACK * np.maximum(np.abs(req), 1.0)).any(axis=1)
    counts = np.bincount(index, minlength=len(steps))
    return np.bincount(index, weights=clipped.astype(float), minlength=len(steps)) / counts


def stopped(result: WalkResult, feasibility: Feasibility) -> WalkResult:
    """``result`` ended at its first violation (``simulation.stop_on``): status ``infeasible``.

    A sample's violation keeps the samples up to it; an impact's (its impulse, the trailing foot) keeps the step
    up to the impact and not the impact itself.  Without a violation, ``result`` unchanged.
    """
    first = feasibility.first
    if first is None:
        return result
    if first.impact >= 0:
        samples = int(np.searchsorted(np.asarray(result.step), first.impact, side="right"))
        impacts = first.impact
    else:
        samples = first.sample + 1
        impacts = int(np.asarray(result.step)[first.sample])
    return result.stopped_at(samples, impacts, "infeasible",
                             f"{fall_phrase(impacts)}: stopped (simulation.stop_on): {first.sentence()}")
