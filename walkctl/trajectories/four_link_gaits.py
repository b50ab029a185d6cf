"""Reference gaits of the 4-link through the embedded Acrobot (sections 4.1.2 and 4.2.2).

Registered as ``four_link_pseudo_passive`` and ``four_link_multi_step``.  Each
builds the knee constraints for the step, embeds the generalized Acrobot
(:class:`~walkctl.linearization.embedding.EmbeddedAcrobot`) and runs the
Acrobot design of :mod:`.pseudo_passive` or :mod:`.multi_step` on it; the
returned :class:`~.reference_step.ReferenceStep` lives on the embedded model,
and :meth:`~.reference_step.ReferenceStep.full_state` gives the 4-link state.

Step posture (derived here; the thesis only draws it).  With the knee bent by
c at both ends (stance ``q3 = -c``, swing ``q4 = c``), foot to hip is a straight
virtual leg of length :math:`L = \\sqrt{l_s^2 + l_t^2 + 2 l_s l_t\\cos c}`, turned by
:math:`\\delta = \\operatorname{atan2}(l_t\\sin c,\\ l_s + l_t\\cos c)` from the shank.  For a
step of length D with :math:`\\theta_0 = \\arcsin(D/2L)`:

.. math::
    q(0) = (s - \\theta_0 + \\delta,\\ \\pi + 2\\theta_0,\\ -c,\\ c),\\qquad
    q(T) = (s + \\theta_0 + \\delta,\\ \\pi - 2\\theta_0,\\ -c,\\ c),

and the relabeling maps q(T) onto q(0) (the angles at the foot and at the hip add
up to c).

End slopes of the multi-step constraints, (4.27)-(4.28) derived again: with
:math:`\\dot q_{3,4}(T) = f_{3,4}\\dot q_2(T)` the impact matrix :math:`\\Phi` must give
:math:`\\dot q_{3,4}(0) = b_{3,4}\\dot q_2(0)` for every :math:`(\\dot q_1, \\dot q_2)(T)`, so
:math:`b_k = \\Phi_{k1}/\\Phi_{21}` and

.. math:: \\sum_{j=3,4} (\\Phi_{kj} - b_k\\Phi_{2j}) f_j = b_k\\Phi_{22} - \\Phi_{k2},\\quad k = 3, 4,

which is (4.28) with both sides negated.  (Indices are the thesis's: rows and
columns in the order q1, q2, q3, q4.)
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np

from ..exceptions import TuningError
from ..linearization.embedding import EmbeddedAcrobot
from ..robots.base import Array
from .knee_constraints import KneeConstraint
from .multi_step import MultiStepReference
from .pseudo_passive import PseudoPassiveReference
from .reference_step import ReferenceStep
from .tuning import StepGeometry, tune_step


def step_postures(robot: Any, step_length: float, knee_bend: float, end_knee_bend: float | None = None
                  ) -> tuple[Array, Array]:
    """Full start and end postures of a 4-link step; see the module docstring.

    ``knee_bend`` is the stance-knee bend at the start (and the swing knee's at
    the end); ``end_knee_bend`` (default: the same) is the swing knee's at the
    start (and the stance knee's at the end).  Both feet are on the ground, D
    apart, and the relabeling maps the end posture onto the start posture.
    """
    p = robot.params
    ls, lt = p.l_shank, p.l_thigh
    if not robot.symmetric_legs:
        raise ValueError("a symmetric step needs identical legs")
    c1 = float(knee_bend)
    c2 = c1 if end_knee_bend is None else float(end_knee_bend)
    L1 = math.sqrt(ls * ls + lt * lt + 2 * ls * lt * math.cos(c1))  # stance virtual leg at the start
    L2 = math.sqrt(ls * ls + lt * lt + 2 * ls * lt * math.cos(c2))  # swing virtual leg at the start
    D = float(step_length)
    if not (0 < D < L1 + L2 and abs(L1 - L2) < D):
        raise ValueError(f"step length {D} m does not fit virtual legs of {L1:.4g} and {L2:.4g} m "
                         f"(knee bends {c1}, {c2} rad)")
    # hip in the ground frame (along, normal), stance foot at 0 and swing foot D behind
    hu = (L2 * L2 - L1 * L1 - D * D) / (2 * D)
    hv = math.sqrt(L1 * L1 - hu * hu)
    s = p.slope
    along, normal = np.array([math.cos(s), -math.sin(s)]), np.array([math.sin(s), math.cos(s)])
    hip = hu * along + hv * normal
    to_foot = -D * along - hip
    delta1 = math.atan2(lt * math.sin(c1), ls + lt * math.cos(c1))  # shank to virtual stance leg
    delta2 = math.atan2(ls * math.sin(c2), lt + ls * math.cos(c2))  # thigh to virtual swing leg
    q1 = math.atan2(hip[0], hip[1]) + delta1
    thigh = math.atan2(to_foot[0], to_foot[1]) - delta2
    q2 = (thigh - q1 + c1) % (2 * math.pi)
    q0 = np.array([q1, q2, -c1, c2])
    qT, _ = robot.relabel(q0, np.zeros(4))  # the relabeling is an involution
    return q0, qT


def knee_end_slopes(robot: Any, q_end: Array) -> tuple[float, float, float, float]:
    """(b3, b4, f3, f4) of (4.27)-(4.28) from the impact matrix at the end posture."""
    P = robot.impact_velocity_matrix(q_end)
    if abs(P[1, 0]) < 1e-12:
        raise TuningError("(4.27): the impact matrix entry Phi_21 vanishes at the end posture, so no start "
                          "slopes b3, b4 keep the knees on their constraints through the impact")
    b3, b4 = P[2, 0] / P[1, 0], P[3, 0] / P[1, 0]
    A = np.array([[P[2, 2] - b3 * P[1, 2], P[2, 3] - b3 * P[1, 3]],
                  [P[3, 2] - b4 * P[1, 2], P[3, 3] - b4 * P[1, 3]]])
    f3, f4 = np.linalg.solve(A, np.array([b3 * P[1, 1] - P[2, 1], b4 * P[1, 1] - P[3, 1]]))
    return float(b3), float(b4), float(f3), float(f4)


def embed(robot: Any, step_length: float, *, knee_bend: float, stance_bend: float, swing_bend: float,
          cyclic: bool, knee_poles: tuple[float, float], end_knee_bend: float | None = None) -> EmbeddedAcrobot:
    """The embedded Acrobot of one step: (4.3) when not ``cyclic``, else the slopes of (4.27)-(4.28)."""
    q0, qT = step_postures(robot, step_length, knee_bend, end_knee_bend)
    b3 = b4 = f3 = f4 = 0.0
    if cyclic:
        b3, b4, f3, f4 = knee_end_slopes(robot, qT)
    phi3 = KneeConstraint.matching(q0[1], qT[1], start_value=q0[2], end_value=qT[2], start_slope=b3,
                                   end_slope=f3, bend=stance_bend)
    phi4 = KneeConstraint.matching(q0[1], qT[1], start_value=q0[3], end_value=qT[3], start_slope=b4,
                                   end_slope=f4, bend=swing_bend)
    return EmbeddedAcrobot(robot, phi3, phi4, (q0, qT), step_length, knee_poles=knee_poles)


def clearance(reference: ReferenceStep, samples: int = 801) -> dict[str, float]:
    """Swing-foot and swing-knee clearance of a reference step [m].

    * ``foot_clearance``: swing-foot height as it passes the stance foot (the
      usual ground-clearance measure of a walking gait);
    * ``interior_min_foot`` (and its time): the lowest swing-foot height on the
      open step (0, T), which must be positive: a foot that touches the ground
      before T scuffs;
    * ``knee_clearance``: the lowest swing-knee height over the step.
    """
    model = reference.robot
    t = np.linspace(0.0, reference.period, samples)
    q = reference.state(t)[:, :2]
    foot = np.array([model.swing_foot_height(x) for x in q])
    forward = np.array([model.swing_foot_forward(x) for x in q])
    knee = np.array([model.swing_knee_height(x) for x in q])
    cross = np.flatnonzero((forward[:-1] < 0) & (forward[1:] >= 0))
    if len(cross):
        k = int(cross[0])
        w = -forward[k] / (forward[k + 1] - forward[k])
        passing = float(foot[k] + w * (foot[k + 1] - foot[k]))
    else:
        passing = math.nan
    trim = max(1, samples // 200)  # the foot leaves and meets the ground at the ends
    i = int(np.argmin(foot[trim:-trim])) + trim
    return {"foot_clearance": passing, "interior_min_foot": float(foot[i]),
            "interior_min_foot_time": float(t[i]), "knee_clearance": float(knee.min())}


def _tune(design_cls: Any, kind: str, cyclic: bool, robot: Any, step_length: float, step_time: float, *,
          knee_bend: float = 0.0, stance_bend: float = 0.0, swing_bend: float = 0.5,
          knee_poles: tuple[float, float] = (-20.0, -20.0), xi2_bracket: tuple[float, float] | None = None,
          root_tolerance: float = 1e-13, rtol: float = 1e-12, atol: float = 1e-12, horizon: float = 1.6,
          samples: int = 2001, xi2_0: float | None = None) -> ReferenceStep:
    """Embed the Acrobot for the step, tune xi2(0) with ``design_cls`` so that the swing foot lands at T,
    and reject scuffing gaits."""
    model = embed(robot, step_length, knee_bend=knee_bend, stance_bend=stance_bend, swing_bend=swing_bend,
                  cyclic=cyclic, knee_poles=knee_poles)
    geometry = StepGeometry(model, step_length, step_time)
    ref = tune_step(geometry, design_cls.design(geometry), kind=kind, xi2_bracket=xi2_bracket,
                    root_tolerance=root_tolerance, rtol=rtol, atol=atol, horizon=horizon, samples=samples,
                    xi2_0=xi2_0)
    c = clearance(ref)
    if not c["interior_min_foot"] > 0:
        raise TuningError(
            f"{kind} (D = {step_length} m, T = {step_time} s): the swing foot scuffs, reaching "
            f"{c['interior_min_foot'] * 100:.3g} cm at t = {c['interior_min_foot_time']:.3g} s before touch-down. "
            f"Bend the swing knee more (trajectory.swing_bend, now {swing_bend} rad) or shorten the step.")
    ref.meta.update({"knee_bend": knee_bend, "stance_bend": stance_bend, "swing_bend": swing_bend,
                     "embedding": model.describe(), **c})
    return ref


class FourLinkPseudoPassive:
    """Pseudo-passive 4-link step of section 4.1.2: knees on (4.3), w_ref = 0; :meth:`tune` as :func:`_tune`."""

    tune = staticmethod(functools.partial(_tune, PseudoPassiveReference, "four_link_pseudo_passive", False))


class FourLinkMultiStep:
    """Cyclic 4-link step of section 4.2.2: constraint end slopes from (4.27)-(4.28), a, b from (4.29)-(4.32).

    Not registered: with our parameters every such step meets the singular set (docs/four-link.md).
    """

    tune = staticmethod(functools.partial(_tune, MultiStepReference, "four_link_multi_step", True))
