"""The step every reference gait designs: its config and the generalized Acrobot it lives on.

A gait of any biped is designed on its generalized Acrobot (section 3.2): the
joints beyond the pivot and the hip follow constraints ``q_k = phi_k(q2)``
(:class:`~walkctl.linearization.joint_constraints.JointConstraint`) that match

* the joint's value at the start of the step (``start``, or ``absolute`` for
  its segment's angle from the vertical, e.g. a torso's lean) and at the end,
  which the relabeling fixes (``q(T) = relabel(q(0))``);
* the end slopes: zero for the printed family (4.3), or, for a cyclic gait,
  the slopes of (4.27)-(4.28) that keep every constrained joint on its
  constraint through the impact (:func:`constraint_end_slopes`);
* a mid-step ``bend`` (b_stance, b_swing of (4.3)).

End slopes of a cyclic gait, (4.27)-(4.28) derived again for m constrained
joints: with :math:`\\dot q_k(T) = f_k\\dot q_2(T)` the impact matrix :math:`\\Phi`
must give :math:`\\dot q_k(0) = b_k\\dot q_2(0)` for every :math:`(\\dot q_1, \\dot q_2)(T)`, so
:math:`b_k = \\Phi_{k1}/\\Phi_{21}` and

.. math:: \\sum_j (\\Phi_{kj} - b_k\\Phi_{2j}) f_j = b_k\\Phi_{22} - \\Phi_{k2},

which for the 4-link's two knees is (4.28) with both sides negated.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, cast

import numpy as np
from pydantic import Field, model_validator

from ..exceptions import ConfigError, TuningError
from ..fields import ASSUMED, Strict, quantity
from ..linearization.embedding import EmbeddedAcrobot
from ..linearization.joint_constraints import JointConstraint
from ..numerics import Array
from ..robots.postures import symmetric_posture

if TYPE_CHECKING:
    from ..robots.base import Robot
    from ..robots.planar_biped import PlanarBiped
    from .reference_step import ReferenceStep


class ConstraintConfig(Strict):
    """The constraint phi_k(q2) of one joint beyond the pivot and the hip."""

    start: float | None = quantity(None, "rad", ASSUMED, "the joint's angle at the start of the step (null: 0, "
                                   "straight, unless absolute is given)", ge=-3.2, le=3.2)
    absolute: float | None = quantity(None, "rad", ASSUMED, "instead of start: the absolute angle of the joint's "
                                      "segment from the vertical at the start (a torso's lean; positive leans "
                                      "forward)", ge=-3.2, le=3.2)
    bend: float = quantity(0.0, "rad", "b of (4.3)", "change at mid-step relative to the cubic through the end "
                           "values and slopes", ge=-1.5, le=1.5)

    @model_validator(mode="after")
    def _one_start(self) -> "ConstraintConfig":
        if self.start is not None and self.absolute is not None:
            raise ValueError("give either start or absolute, not both")
        return self


class StepDesignConfig(Strict):
    """A symmetric reference step of length D and time T, tuned to land at T (chapter 4)."""

    step_length: float = quantity(0.25, "m", ASSUMED, "step length D, the distance between the feet at impact",
                                  gt=0, le=5)
    step_time: float = quantity(0.7, "s", ASSUMED, "step time T", gt=0, le=10)
    constraints: dict[str, ConstraintConfig] = Field(
        default_factory=dict, description="constraint phi_k(q2) of every joint beyond the pivot and the hip, by joint "
                                          "name (none for a two-joint biped); section 3.2")
    constraint_poles: tuple[float, float] = quantity((-20.0, -20.0), "1/s", "project choice (section 3.2 leaves "
                                                     "the loop open)", "poles of the loop that holds each "
                                                     "constrained joint on its constraint")
    require_clearance: bool = Field(False, description="reject a step whose swing foot touches the ground before "
                                    "T (scuffing); off by default because a straight swing leg must pass through the "
                                    "ground at mid-step (docs/thesis-corrections.md item 12)")
    xi2_bracket: tuple[float, float] | None = quantity(
        None, "kg m^2/s", "section 4.1.1 (xi2(0) is tuned numerically)",
        "interval searched for xi2(0); null derives one from the step")
    root_tolerance: float = quantity(1e-13, "rad", "project choice", "tolerance on xi1(T) of the root finder",
                                     gt=0, le=1e-3)
    rtol: float = quantity(1e-12, "1", "project choice", "relative tolerance of the reference integration",
                           gt=0, le=1e-3)
    atol: float = quantity(1e-12, "1", "project choice", "absolute tolerance of the reference integration",
                           gt=0, le=1e-3)
    horizon: float = quantity(1.6, "1", "project choice",
                              "reference is defined on [0, horizon * T] so that late impacts still have one",
                              ge=1.0, le=5.0)
    samples: int = Field(2001, ge=101, le=200001, description="grid points of the stored reference on [0, horizon*T]")

    @model_validator(mode="after")
    def _stable_loop(self) -> "StepDesignConfig":
        if not all(p < 0 for p in self.constraint_poles):
            raise ValueError(f"constraint_poles {list(self.constraint_poles)} must be negative (a stable loop)")
        return self


def constraint_end_slopes(robot: Robot, q_end: Array) -> tuple[Array, Array]:
    """(b, f): start and end slopes of every constrained joint, (4.27)-(4.28) for m joints."""
    P = robot.impact_velocity_matrix(q_end)
    if abs(P[1, 0]) < 1e-12:
        raise TuningError("(4.27): the impact matrix entry Phi_21 vanishes at the end posture, so no start slopes "
                          "keep the constrained joints on their constraints through the impact")
    ks = range(2, robot.n_dof)
    b = np.array([P[k, 0] / P[1, 0] for k in ks])
    A = np.array([[P[k, j] - b[i] * P[1, j] for j in ks] for i, k in enumerate(ks)])
    rhs = np.array([b[i] * P[1, 1] - P[k, 1] for i, k in enumerate(ks)])
    return b, np.linalg.solve(A, rhs)


def embed_step(robot: Robot, step_length: float, constraints: Mapping[str, ConstraintConfig], *, cyclic: bool,
               constraint_poles: tuple[float, float] = (-20.0, -20.0), source: str = "trajectory") -> EmbeddedAcrobot:
    """The generalized Acrobot of one step of ``robot`` with the configured constraints.

    Raises
    ------
    ConfigError
        If the constraints do not name exactly the joints beyond the pivot and the hip, or the step does
        not fit the legs.
    """
    names = list(robot.joint_names[2:])
    cfgs = {k: (v if isinstance(v, ConstraintConfig) else ConstraintConfig(**v)) for k, v in constraints.items()}
    missing, extra = [n for n in names if n not in cfgs], sorted(set(cfgs) - set(names))
    if missing or extra:
        parts = ([f"needs a constraint for {', '.join(missing)}"] if missing else []) + (
            [f"has no joint {', '.join(extra)}"] if extra else [])
        raise ConfigError(f"{source}.constraints: the robot {' and '.join(parts)}; accepted joints: "
                          f"{', '.join(names) or 'none (a two-joint biped is its own generalized Acrobot)'}.")
    try:
        q0, qT = symmetric_posture(robot, step_length,
                                   start={k: c.start for k, c in cfgs.items() if c.start is not None},
                                   absolute={k: c.absolute for k, c in cfgs.items() if c.absolute is not None})
    except ValueError as exc:
        raise ConfigError(f"{source}.step_length: {exc}.") from None
    m = len(names)
    b, f = (np.zeros(m), np.zeros(m))
    if cyclic and m:
        b, f = constraint_end_slopes(robot, qT)
    phis = [JointConstraint.matching(q0[1], qT[1], start_value=q0[2 + i], end_value=qT[2 + i], start_slope=b[i],
                                     end_slope=f[i], bend=cfgs[name].bend) for i, name in enumerate(names)]
    return EmbeddedAcrobot(robot, phis, (q0, qT), step_length, constraint_poles=constraint_poles)


def clearance(reference: ReferenceStep, samples: int = 801) -> dict[str, float]:
    """Swing-leg clearance of a reference step [m].

    * ``foot_clearance``: swing-foot height as it passes the stance foot (the
      usual ground-clearance measure of a gait);
    * ``interior_min_foot`` (and its time): the lowest swing-foot height on the
      open step (0, T); a foot that touches the ground before T scuffs;
    * ``leg_clearance``: the lowest height of the swing leg's inner joints (the
      knee) over the step; NaN for a one-segment leg.
    """
    model = reference.robot
    t = np.linspace(0.0, reference.period, samples)
    q = reference.state(t)[:, :2]
    foot = np.array([model.swing_foot_height(x) for x in q])
    forward = np.array([model.swing_foot_forward(x) for x in q])
    robot = model.robot
    topology = cast("PlanarBiped", robot).topology  # a robot with a segment table
    inner = [topology.segments[k].joint for k in topology.swing_path[1:]]
    knee = np.array([min(model.point_height(x, name) for name in inner) for x in q]) if inner else np.full(1, np.nan)
    cross = np.flatnonzero((forward[:-1] < 0) & (forward[1:] >= 0))
    if len(cross):
        k = int(cross[0])
        w = -forward[k] / (forward[k + 1] - forward[k])
        passing = float(foot[k] + w * (foot[k + 1] - foot[k]))
    else:
        passing = float("nan")
    trim = max(1, samples // 200)  # the foot leaves and meets the ground at the ends
    i = int(np.argmin(foot[trim:-trim])) + trim
    return {"foot_clearance": passing, "interior_min_foot": float(foot[i]),
            "interior_min_foot_time": float(t[i]), "leg_clearance": float(np.min(knee))}
