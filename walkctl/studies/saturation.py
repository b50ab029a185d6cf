"""Saturation study (Chapter 5): the lowest torque limit with which each design still walks.

For every controller and reference, bisection on tau_max finds the smallest
limit with which the robot, started from the experiment's initial error, walks
``steps`` steps *and* has a stable Poincaré fixed point with that limit.  Each
case is a pure function of its overrides, so the cases run in parallel
processes.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from concurrent.futures import as_completed
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from ..numerics.atomic import atomic_path

if TYPE_CHECKING:
    from ..io.experiment import LoadedExperiment

#: the Chapter 5 designs compared by default: (label, controller section)
DEFAULT_CONTROLLERS: tuple[tuple[str, dict[str, Any]], ...] = (
    ("lmi_box", {"kind": "lmi", "polytope": "box"}),
    ("lmi_prism6", {"kind": "lmi", "polytope": "prism6"}),
    ("lmi_hull", {"kind": "lmi", "polytope": "hull"}),
    ("analytical", {"use": "analytical"}),
    ("extended_analytical", {"kind": "extended_analytical"}),
    ("approximate_analytical", {"kind": "approximate_analytical"}),
    ("tilde_analytical", {"kind": "tilde_analytical"}),
)
DEFAULT_REFERENCES: tuple[str, ...] = ("pseudo_passive", "multi_step")
#: torque limits ranked by the thesis (section 5.2-5.6) [N m]
#: (the thesis's prism is the 6-vertex one; the convex hull, 0.1.0's "prism", is not in the thesis)
THESIS_LIMITS = {"lmi_box": 25.0, "lmi_prism6": 10.0, "analytical": 10.0, "extended_analytical": 15.0,
                 "approximate_analytical": 10.0, "tilde_analytical": 15.0}


@dataclass
class StudyRow:
    controller: str
    reference: str
    lowest_limit: float
    walks_unsaturated: bool
    peak_torque: float
    spectral_radius: float
    spectral_radius_at_limit: float
    rms_tracking_error: float
    evaluations: int
    message: str = ""
    #: the lowest limit [N m] with which it walks the steps, stable fixed point or not (NaN: not found)
    walk_limit: float = math.nan

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def _case_overrides(controller: dict[str, Any], reference: str) -> list[str]:
    import json

    return [f"controller={json.dumps(controller)}", f"trajectory.kind={reference}"]


#: a base experiment as the study's processes receive it: the resolved config and its file (for messages)
Base = tuple[dict[str, Any], str]


def _verdict(base: Base, overrides: list[str], tau_max: float | None, steps: int,
             poincare: bool = False) -> tuple[bool, dict[str, float]]:
    """Walk ``steps`` steps with the limit tau_max (None: unsaturated); optionally the Poincaré verdict too."""
    from ..analysis.feasibility import judge
    from ..analysis.metrics import walk_metrics
    from ..analysis.tracking import swing_foot_clearance
    from ..experiment import build, poincare_analysis, walk
    from ..experiment.run import study_stop_on
    from ..io.experiment import load_experiment

    sat = "saturation={kind: none}" if tau_max is None else f"saturation={{kind: clip, tau_max: {tau_max!r}}}"
    loaded = load_experiment(base[0], overrides + [sat, f"simulation.steps={steps}"], source=base[1])
    built = build(loaded)
    # a bisection of many walks: engine auto compiles. Every condition of the feasibility verdict but the torque
    # ends a walk: the torque limit is what the study varies (the clip keeps the torque within it), and its
    # unsaturated walk is the baseline the thesis compares with (the robot's own limit is reported beside it)
    res = walk(loaded, built, planned_steps=math.inf, stop_on=study_stop_on(loaded, exclude=("torque",)))
    verdict = judge(built.plant, res, built.reference.period, loaded.config.feasibility,
                    tuple(c for c in study_stop_on(loaded, exclude=("torque",))))
    m = walk_metrics(built, res, swing_foot_clearance(built.plant, res, built.reference.period), verdict)
    rho = math.nan
    if res.success and poincare:
        pr = poincare_analysis(loaded, built, workers=1)[0]
        rho = pr.spectral_radius if pr.converged else math.nan
    m["spectral_radius"] = rho
    return bool(res.success and (rho < 1 or not poincare)), m


def study_case(base: Base, label: str, controller: dict[str, Any], reference: str, steps: int, lo: float, hi: float,
               tol: float) -> StudyRow:
    """Bisection for one (controller, reference) pair; a failing design becomes a row with its message."""
    from ..exceptions import WalkctlError

    overrides = _case_overrides(controller, reference)
    try:
        ok_free, free = _verdict(base, overrides, None, steps, poincare=True)
        count = 1
        if not ok_free:
            return StudyRow(label, reference, math.nan, False, free["peak_torque"], free["spectral_radius"], math.nan,
                            free["rms_tracking_error"], count, "does not walk even without saturation")
        ok_hi, at = _verdict(base, overrides, hi, steps)
        count += 1
        if not ok_hi:
            return StudyRow(label, reference, math.nan, True, free["peak_torque"], free["spectral_radius"], math.nan,
                            free["rms_tracking_error"], count, f"does not walk with tau_max = {hi:g} N m")
        top = hi
        while hi - lo > tol:  # walking the steps is necessary: bisect on it first (cheap)
            mid = 0.5 * (lo + hi)
            ok, m = _verdict(base, overrides, mid, steps)
            count += 1
            if ok:
                hi, at = mid, m
            else:
                lo = mid
        walk_only = hi
        stable, at = _verdict(base, overrides, hi, steps, poincare=True)
        count += 1
        note = ""
        if not stable:
            # walking but no stable fixed point at that limit: bisect above it on the full criterion
            lo, hi = hi, top
            stable_top, at_top = _verdict(base, overrides, hi, steps, poincare=True)
            count += 1
            if not stable_top:
                return StudyRow(label, reference, math.nan, True, free["peak_torque"], free["spectral_radius"],
                                at_top["spectral_radius"], free["rms_tracking_error"], count,
                                f"walks from {walk_only:.2f} N m, but no limit up to {top:g} N m gives a stable fixed point")
            at = at_top
            while hi - lo > tol:
                mid = 0.5 * (lo + hi)
                ok, m = _verdict(base, overrides, mid, steps, poincare=True)
                count += 1
                if ok:
                    hi, at = mid, m
                else:
                    lo = mid
            note = f"walks {steps} steps from {walk_only:.2f} N m; stable fixed point from {hi:.2f} N m"
        return StudyRow(label, reference, hi, True, free["peak_torque"], free["spectral_radius"],
                        at["spectral_radius"], free["rms_tracking_error"], count, note, walk_only)
    except (WalkctlError, ValueError, ArithmeticError) as exc:
        return StudyRow(label, reference, math.nan, False, math.nan, math.nan, math.nan, math.nan, 0,
                        f"{type(exc).__name__}: {exc}")


def saturation_study(loaded: LoadedExperiment, *, controllers: Sequence[tuple[str, dict[str, Any]]] = DEFAULT_CONTROLLERS,
                     references: Sequence[str] = DEFAULT_REFERENCES, steps: int = 20, lo: float = 0.5,
                     hi: float = 100.0, tol: float = 0.25, workers: int = 2,
                     progress: Callable[[StudyRow], None] | None = None) -> list[StudyRow]:
    """All (controller, reference) pairs for the loaded base experiment, in ``workers`` processes.

    ``controllers`` are (label, controller section) pairs; a section may name a config block
    (``{"use": "analytical"}``) or a plugin (``{"kind": ...}``), as in an experiment. ``progress`` is called
    with each row as its case finishes (in any order); the rows are returned in the order of the cases.
    """
    base: Base = (loaded.config.model_dump(mode="json"), str(loaded.source))
    cases = [(base, label, ctrl, ref, steps, lo, hi, tol) for label, ctrl in controllers for ref in references]
    report = progress or (lambda row: None)
    if workers <= 1:
        rows = []
        for c in cases:
            rows.append(study_case(*c))
            report(rows[-1])
        return rows
    from ..numerics.processes import running_pool

    # its workers die with the command, even under kill -9; Ctrl-C or a failed case stops the remaining ones
    with running_pool(workers) as pool:
        futures = [pool.submit(study_case, *c) for c in cases]
        for done in as_completed(futures):
            report(done.result())
        return [f.result() for f in futures]


def study_rows(rows: Sequence[StudyRow]) -> tuple[list[str], list[list[str]]]:
    """The study as (headers, rows of cells), for a printed table (:func:`study_table` is the text file's)."""
    headers = ["controller", "reference", "lowest limit [N m]", "thesis [N m]", "peak |tau| [N m]", "rho",
               "rho at limit", "RMS err [rad]", "note"]
    cells = [[r.controller, r.reference, f"{r.lowest_limit:.2f}", f"{THESIS_LIMITS.get(r.controller, math.nan):.0f}",
              f"{r.peak_torque:.1f}", f"{r.spectral_radius:.3f}", f"{r.spectral_radius_at_limit:.3f}",
              f"{r.rms_tracking_error:.4f}", r.message[:60]] for r in rows]
    return headers, cells


def study_table(rows: Sequence[StudyRow]) -> list[str]:
    """Plain-text table, with the thesis's limits for comparison."""
    head = (f"{'controller':<24}{'reference':<16}{'lowest limit':>13}{'thesis':>8}{'peak |tau|':>12}"
            f"{'rho':>8}{'rho@limit':>10}{'RMS err':>10}  note")
    lines = [head, "-" * len(head)]
    for r in rows:
        thesis = THESIS_LIMITS.get(r.controller, math.nan)
        lines.append(f"{r.controller:<24}{r.reference:<16}{r.lowest_limit:>11.2f} N{thesis:>6.0f} N{r.peak_torque:>10.1f} N"
                     f"{r.spectral_radius:>8.3f}{r.spectral_radius_at_limit:>10.3f}{r.rms_tracking_error:>10.4f}  "
                     f"{r.message[:60]}")
    return lines


def ties(ranked: Sequence[tuple[str, float]], tol: float) -> list[tuple[str, str]]:
    """The pairs of a ranking whose limits are closer than ``tol`` (the bisection's step): the study cannot
    order them."""
    return [(a, b) for i, (a, la) in enumerate(ranked) for b, lb in ranked[i + 1:] if abs(la - lb) < tol]


def ranking(rows: Sequence[StudyRow], reference: str) -> list[tuple[str, float]]:
    """Controllers sorted by their lowest walking limit on one reference (NaN last)."""
    sel = [(r.controller, r.lowest_limit) for r in rows if r.reference == reference]
    return sorted(sel, key=lambda x: (math.isnan(x[1]), x[1]))


def plot_study(rows: Sequence[StudyRow], path: Path, formats: Sequence[str] = ("png",)) -> list[Path]:
    """Bar charts of lowest limit, peak torque, spectral radius and RMS error per design (PNG; ``formats`` adds PDF)."""
    from matplotlib.figure import Figure

    labels = sorted({r.controller for r in rows}, key=[c for c, _ in DEFAULT_CONTROLLERS].index
                    if all(r.controller in dict(DEFAULT_CONTROLLERS) for r in rows) else None)
    refs = sorted({r.reference for r in rows})
    fig = Figure(figsize=(12, 8), constrained_layout=True)
    axes = fig.subplots(2, 2)
    fields = [("lowest_limit", "lowest walking limit [N m]"), ("peak_torque", "peak |tau| without saturation [N m]"),
              ("spectral_radius", "Poincaré spectral radius"), ("rms_tracking_error", "RMS tracking error [rad]")]
    x = np.arange(len(labels))
    width = 0.8 / max(len(refs), 1)
    for ax, (field, title) in zip(axes.flat, fields):
        for j, ref in enumerate(refs):
            vals = [next((getattr(r, field) for r in rows if r.controller == c and r.reference == ref), math.nan)
                    for c in labels]
            ax.bar(x + j * width - 0.4 + width / 2, vals, width, label=ref)
        if field == "lowest_limit":
            ax.scatter(x, [THESIS_LIMITS.get(c, math.nan) for c in labels], marker="_", s=400, color="k",
                       label="thesis", zorder=3)
        ax.set_title(title)
        ax.set_xticks(x)
        ax.set_xticklabels(labels, rotation=25, ha="right", fontsize=8)
        if field in ("peak_torque",):
            ax.set_yscale("log")
        ax.legend(fontsize=8)
    fig.suptitle("Saturation study: lowest torque limit that still walks (20 steps and a stable Poincaré fixed point)")
    out = []
    for ext in formats:
        p = path.with_suffix(f".{ext}")
        with atomic_path(p) as tmp:
            fig.savefig(tmp, format=ext, dpi=120)
        out.append(p)
    return out


def write_study(path: Path, rows: Sequence[StudyRow], loaded: LoadedExperiment) -> None:
    """HDF5 ``/saturation_study`` with one dataset per column (:func:`walkctl.io.files.study.write_study_file`)."""
    from ..io.files.study import write_study_file

    columns = {name: [getattr(r, name) for r in rows] for name in StudyRow.__dataclass_fields__}
    write_study_file(path, loaded, columns, THESIS_LIMITS)
