"""The saturation study as ``walkctl reproduce`` judges it (``check: saturation_study``).

The study (:mod:`walkctl.studies.saturation`) finds, per design and reference, the lowest torque limit with
which the walk goes ``steps`` steps (20) *and* has a stable Poincaré fixed point, by bisection to 0.25 N m.
Two limits closer than that step are tied: the study cannot order them, and the ordering says so (``a = b``).
Beside each limit is the lowest with which the design merely walks the steps.

What the thesis states as a minimum is only the box's: "Experimentally, the saturation limit could not be
further lowered without losing the stable tracking" (section 5.2, 25 N m), while every other design is shown
walking at 10 or 15 N m. Its claim, as a relative one, is that the box needs more torque than every other
design of sections 5.2-5.6: ``box_needs_most`` is ``yes``, ``tied with ...`` or ``no: ... need more``. The
limits themselves, in N m on a robot the thesis does not give, are not compared.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ..io.experiment import LoadedExperiment

#: the bisection's step of the study [N m]
TOL = 0.25


def ordering(ranked: list[tuple[str, float]], tol: float = TOL) -> str:
    """'a = b < c': neighbours closer than ``tol`` joined by '='."""
    out = ""
    for i, (c, lim) in enumerate(ranked):
        if i:
            out += " = " if abs(lim - ranked[i - 1][1]) < tol else " < "
        out += c
    return out


def box_needs_most(limits: dict[str, float], tol: float = TOL) -> str:
    """The thesis's claim on one reference: the box's limit above every other design's (of the thesis's)."""
    box = limits["lmi_box"]
    others = {c: v for c, v in limits.items() if c != "lmi_box"}
    if math.isnan(box):
        return "no: the box has no limit"
    above = sorted(c for c, v in others.items() if math.isnan(v) or v >= box + tol)
    tied = sorted(c for c, v in others.items() if abs(v - box) < tol)
    if above:
        return f"no: {', '.join(above)} need more"
    return f"tied with {', '.join(tied)}" if tied else "yes"


def judge_study(loaded: LoadedExperiment, steps: int) -> tuple[dict[str, Any], str, None]:
    """Run the study on ``loaded`` and judge it: its values and its text."""
    from .saturation import THESIS_LIMITS, ranking, saturation_study, ties

    rows = saturation_study(loaded, steps=steps, workers=1, tol=TOL)
    walk = {(r.controller, r.reference): r.walk_limit for r in rows}
    values: dict[str, Any] = {}
    parts = []
    for ref in sorted({r.reference for r in rows}):
        ranked = ranking(rows, ref)
        values.update({f"{c}@{ref}": lim for c, lim in ranked})
        values[f"ordering_{ref}"] = ordering(ranked)
        thesis = {c: lim for c, lim in ranked if c in THESIS_LIMITS}
        values[f"box_needs_most_{ref}"] = box_needs_most(thesis)
        pairs = ties(ranked, TOL)
        parts.append(f"{ref}: " + ", ".join(f"{c} {lim:.2f} (walks from {walk[(c, ref)]:.2f})" for c, lim in ranked)
                     + f"; ordering {values[f'ordering_{ref}']}; tied (closer than {TOL:g} N m): "
                     + (", ".join(f"{a} = {b}" for a, b in pairs) or "none")
                     + f"; the box needs the most: {values[f'box_needs_most_{ref}']}")
    text = (f"lowest limit with which it walks {steps} steps and has a stable fixed point, bisection to {TOL:g} N m "
            f"(in brackets: the lowest with which it merely walks {steps} steps), N m. " + "; ".join(parts))
    return values, text, None
