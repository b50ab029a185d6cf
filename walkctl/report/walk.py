"""Report of one walk: read a result file, draw its figures, write PNG (and PDF with ``formats``).

::

    from walkctl.report import report_walk
    paths = report_walk("results/acrobot_pseudo_passive.h5")

writes ``acrobot_pseudo_passive_positions_velocities.png`` (and ``.pdf``),
``..._torque``, ``..._stick_figures`` and ``..._summary`` next to the result
file, and for a file written by ``walkctl poincare`` (with a ``/poincare``
group) also ``..._phase_planes`` and ``..._convergence``.  A file with the
functions mu of the error dynamics (``/reference/mu``, ...) also gets
``..._mu_polytopes`` (Fig. 5.1), ``..._mu`` (Figs. 5.6, 5.16-5.17) and
``..._mu_derivatives`` (Fig. 5.9); with an ``/unsaturated`` group (the same
walk without the torque limit) the positions/velocities and torque figures
overlay it.  Partial walks (status ``fell``, ``no_impact``, ...) are drawn
from the data that exist, including walks without any impact; their
diverging last samples do not set the axes (:func:`walkctl.report.figures.limit_axis`).
A passive walker follows no reference: its figures draw none, and it has no
figures of mu.  ``formats`` chooses PNG and/or PDF; ``style`` a journal preset,
a matplotlib style or a style file (:mod:`walkctl.report.style`).
"""

from __future__ import annotations

import math

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ..exceptions import ConfigError
from ..io.files.poincare import PoincareData
from ..io.files.reference import MuData
from ..io.files.walk import UnsaturatedWalk, WalkData, read_walk
from ..numerics.atomic import atomic_path
from . import figures as F
from .animation import fall_note
from .phase import find_poincare, phase_figure, walk_convergence
from . import mu_figures as MF
from . import poincare_figures as PF
from .formats import DEFAULT_FORMATS, FORMATS, normalize_formats
from .run_page import file_page, page_path, walk_page
from .style import fit_figure, png_dpi, style_context
from .titles import reference_title, walk_title

#: file formats written for every figure
#: resolution of the PNG files [dots per inch] (a style preset sets its own, see :mod:`walkctl.report.style`)
PNG_DPI = 120


# --------------------------------------------------------------------------- figures


def has_reference_law(data: WalkData) -> bool:
    """Whether the walk's controller follows the reference (every controller but ``passive``).

    A file without a controller (a tuned reference) counts as having one: the reference is all it holds.
    """
    return data.controller.get("kind") != "passive"


def _free_label(free: UnsaturatedWalk) -> str:
    """Legend label of the walk without saturation, with its status unless it completed."""
    return "without saturation" + ("" if free.status == "completed" else f" [{free.status}]")


def _overlay(data: WalkData, *names: str) -> dict[str, Any]:
    """Keyword arguments overlaying the walk without saturation (none if the file has no ``/unsaturated``)."""
    free = data.unsaturated
    if free is None:
        return {}
    return {"t_free": free.arrays["t"], **{f"{n}_free": free.arrays[n] for n in names},
            "main_label": F.saturation_label(data.saturation), "free_label": _free_label(free)}


def positions_velocities_figure(data: WalkData) -> Figure:
    """Fig. 5.7 of a walk: plant against the reference at the controller's clock.

    With an ``/unsaturated`` group the walk without saturation is overlaid
    (Figs. 5.2, 5.4, 5.10, 5.12, 5.14).
    """
    ref = data.reference
    t_step = data.t_step
    law = has_reference_law(data)
    what = "joint positions and velocities (solid: plant" + (", dotted: reference" if law else
                                                              "; a passive walker follows no reference")
    what += ", dashed: without saturation)" if data.unsaturated is not None else ")"
    return F.plot_positions_velocities(
        data.t, data.q, data.qd,
        F.reference_at(ref["t"], ref["q"], t_step), F.reference_at(ref["t"], ref["qd"], t_step),
        data.impacts["t"], F.reference_defined(ref["t"], t_step),
        title=walk_title(data, what), joint_names=data.joint_names, reference=law, **_overlay(data, "q", "qd"))


def torque_figure(data: WalkData) -> Figure:
    """Fig. 5.8a of a walk: requested and applied torque, and the torque of the walk without saturation."""
    what = "torques" + (" (green: without saturation)" if data.unsaturated is not None else "")
    return F.plot_torque(data.t, data.tau, data.tau_requested, data.impacts["t"],
                         F.saturation_limit(data.saturation, data.actuated_joints), title=walk_title(data, what),
                         actuator_names=data.actuated_joints, **_overlay(data, "tau"))


#: stick figures of longer walks (e.g. the long walk of ``walkctl poincare``) show this many steps, evenly chosen
STICK_MAX_STEPS = 8


def _step_list(steps: Sequence[int]) -> str:
    """``"1, 22, 44, ..., 150"`` of the step indices 0, 21, 43, ..., 149 (steps are shown from 1): at most 8
    numbers, the last always shown."""
    s = [str(k + 1) for k in steps]
    return ", ".join(s) if len(s) <= 8 else ", ".join(s[:6]) + ", ..., " + s[-1]


def stick_figures_figure(data: WalkData) -> Figure:
    """Fig. 5.3b of a walk: stick figures every 0.08 s, each step at its stance foot.

    A walk of more than :data:`STICK_MAX_STEPS` steps shows that many, evenly chosen from the first to the
    last (where a fall happens); the title lists them and the gaps of the steps left out are marked.
    """
    ref = data.reference
    geo = data.geometry
    t, pts, step = data.t, data.points, data.step
    if not has_positions(data):
        raise ValueError("the result file stores no joint positions (/simulation/points); re-run the walk with "
                         "walkctl 0.2 to draw its stick figures")
    what = f"stick figures every {F.STICK_INTERVAL:g} s"
    n_steps = int(step.max()) + 1 if step.size else 0
    chosen = None
    if n_steps > STICK_MAX_STEPS:
        chosen = [int(k) for k in F.chosen_steps(n_steps, STICK_MAX_STEPS)]
        what += f", {len(chosen)} of {n_steps} steps: {_step_list(chosen)}"
    names = list(geo["points"])
    law = has_reference_law(data)
    return F.plot_stick_figures(t, pts, step, geo["segments"], geo.get("swing_segments") or [False] * len(
        geo["segments"]), names.index("swing_foot"), names.index(geo["joints"][1]), t_ref=ref["t"] if law else None,
        ref_points=ref["points"] if law and ref["points"].ndim == 3 else None, slope=float(geo.get("slope", 0.0)),
        title=walk_title(data, what), steps=chosen)


def _fmt(value: object) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_fmt(v) for v in value) + "]"
    return str(value)


#: a section of the summary: its title ("" for the head) and its (label, value) rows
SummarySection = tuple[str, list[tuple[str, str]]]


def _theorem_rows(controller: dict[str, Any]) -> list[SummarySection]:
    """The conditions of Theorem 5.3.1, if the controller reports them."""
    cond = controller.get("theorem_5_3_1")
    if not isinstance(cond, dict):
        return []
    yn = lambda key: "holds" if cond.get(key) else "FAILS"  # noqa: E731
    rows = []
    if "hurwitz" in cond:
        rows.append(("gains Hurwitz", yn("hurwitz")))
    if "holds_519" in cond:
        rows.append(("(5.19)", f"M^1={_fmt(cond.get('M1_upper'))}, M_2={_fmt(cond.get('M2_lower'))}, "
                               f"M^2={_fmt(cond.get('M2_upper'))}: {yn('holds_519')}"))
    if "holds_520" in cond:
        rows.append(("(5.20) margin", f"{_fmt(cond.get('margin_520'))} (< 0 required): {yn('holds_520')}"))
    if "holds" in cond:
        rows.append(("all conditions", yn("holds")))
    return [("Theorem 5.3.1 conditions", rows)]


def _peak(values: np.ndarray) -> str:
    return f"{np.abs(values).max():.4g} N m" if np.asarray(values).size else "n/a"


def _poincare_rows(p: PoincareData | None) -> list[SummarySection]:
    """The Poincaré map, if the file has a ``/poincare`` group."""
    if p is None:
        return []
    moduli = np.sort(np.abs(p.eigenvalues))[::-1]
    yn = lambda flag: "yes" if flag else "NO"  # noqa: E731
    return [("Poincaré map (chapter 7)", [
        ("section", p.section_label),
        ("converged", f"{yn(p.converged)}, residual {p.residual:.3g}"),
        ("spectral rad.", f"{p.spectral_radius:.6g}  -> stable: {yn(p.stable)}"),
        ("|eigenvalues|", ", ".join(f"{m:.4g}" for m in moduli) if moduli.size else "n/a"),
        ("Jacobian agr.", f"{p.jacobian_agreement:.3g} (rel. difference, two FD steps)"),
        ("fitted rate", f"{p.fitted_rate:.4g}"),
    ])]


def gait_error_arrays(data: WalkData) -> tuple[np.ndarray, np.ndarray, str]:
    """(after impact, before impact, its symbol) of the walk's gait errors: xi - xi_ref of a reference step, or
    (y, dy/dt) of an HZD gait's outputs."""
    a = data.analysis
    after = np.asarray(a.get("output_error_after_impact", np.zeros((0, 0))), dtype=float)
    if after.size:
        return after, np.asarray(a["output_error_before_impact"], dtype=float), r"(y, \dot y)"
    return (np.asarray(a["xi_error_after_impact"], dtype=float), np.asarray(a["xi_error_before_impact"], dtype=float),
            r"\xi - \xi_{ref}")


def _step_rows(data: WalkData) -> list[tuple[str, str]]:
    durations = data.analysis["step_durations"]
    err, _, symbol = gait_error_arrays(data)
    if not durations.size:
        return [("impacts", "no impact")]
    rows = [("durations [s]", f"{durations.min():.4g} .. {durations.max():.4g} (last {durations[-1]:.4g})")]
    norms = np.linalg.norm(err.reshape(len(err), -1), axis=1) if err.size else np.zeros(0)
    if norms.size:
        label = "||(y, dy/dt)||" if "y" in symbol else "||xi err||"
        rows.append((f"{label} after impact", f"first {norms[0]:.3g}, last {norms[-1]:.3g}"))
    return rows


def summary_sections(data: WalkData) -> list[SummarySection]:
    """The summary of a walk as sections of (label, value) rows: the HTML page's tables
    (:mod:`walkctl.report.run_page`)."""
    a, d = data.attrs, data.design
    head = [
        ("experiment", data.name or "?"),
        ("status", data.status),
        ("message", str(a.get("message", ""))),
        *([("the long walk", f"{data.walk_status}: {data.simulation_attrs.get('message', '')}")]
          if data.walk_status != data.status else []),
        ("steps completed", str(a.get("steps_completed", len(data.impacts["t"])))
         + (f" ({fall_note(data)})" if fall_note(data) else "")),
        ("simulated time", f"{data.t[-1]:.4g} s" if data.t.size else "0 s"),
        ("saturation", F.saturation_label(data.saturation)),
        *([("without sat.", f"{data.unsaturated.status}: {data.unsaturated.message}")]
          if data.unsaturated is not None else []),
        ("controller", str(data.controller.get("kind", "?"))
         + (f", theta = {_fmt(data.controller['theta'])}" if "theta" in data.controller else "")),
    ]
    return [
        ("", head),
        ("reference design", [
            ("kind", str(d.get("kind", "?"))),
            ("D (step len.)", f"{_fmt(d.get('step_length', '?'))} m"),
            ("T (step time)", f"{_fmt(d.get('step_time', '?'))} s"),
            *([("delta^2", _fmt(d["delta2"])), ("zeta*", f"{_fmt(d.get('zeta_star', '?'))} (kg m^2/s)^2")]
              if "delta2" in d else [("xi2_0", _fmt(d.get("xi2_0", "?")))]),
        ]),
        ("torque", [("peak |tau| requested", _peak(data.tau_requested)),
                    ("peak |tau| applied", _peak(data.tau))]),
        *_feasibility_rows(data.feasibility),
        ("steps", _step_rows(data)),
        *_theorem_rows(data.controller),
        *_poincare_rows(data.poincare),
        ("provenance", [
            ("walkctl", str(a.get("walkctl_version", "?"))),
            ("git revision", str(a.get("git_revision", "?"))),
            ("created", str(a.get("created", "?"))),
            ("overrides", str(a.get("overrides", "[]"))),
        ]),
    ]


def _feasibility_rows(stored: dict[str, Any]) -> list[SummarySection]:
    """The verdict of :mod:`walkctl.analysis.feasibility`: each quantity's worst value against its limit."""
    if not stored:
        return []
    peaks, limits = stored.get("peaks", {}), stored.get("limits", {})

    def worst(key: str, fmt: str, units: str) -> str:
        v = peaks.get(key)
        return "?" if v is None else f"{v:{fmt}}{units}"

    def bound(values: list[Any]) -> str:
        finite = sorted({float(v) for v in values if v is not None})
        return "unlimited" if not finite else " / ".join(f"{v:.4g}" for v in finite)

    first = stored.get("first") or {}
    clearance = worst("min_clearance", ".4g", " m") + ("" if stored.get("clearance_judged") else " (not judged)")
    rows = [("verdict", str(stored.get("verdict", "?"))),
            ("first violation", f"{first.get('condition')} {first.get('joint', '')}, step {int(first.get('step', -1)) + 1}, "
                                f"t = {first.get('time', math.nan):.4f} s" if first else "none"),
            ("peak motor torque / limit", f"{worst('torque', '.4g', '')} / {bound(limits.get('torque_limit', []))} "
                                          "N m"),
            ("peak motor rate / limit", f"{worst('rate', '.4g', '')} / {bound(limits.get('rate_limit', []))} rad/s"),
            ("friction |T|/N / mu", ("N <= 0 (the foot would be pulled down)" if peaks.get("friction_ratio") is None
                                     and (peaks.get("min_normal_force") or 1.0) <= 0
                                     else worst("friction_ratio", ".3g", "")) + f" / {limits.get('friction', '?')}"),
            ("impact |T|/N", worst("impact_friction_ratio", ".3g", "")),
            ("lowest normal force", worst("min_normal_force", ".4g", " N")),
            ("lift-off velocity", worst("liftoff_velocity", ".3g", " m/s")),
            ("lowest swing foot", clearance)]
    return [("feasibility", rows)]


def summary_figure(data: WalkData) -> Figure:
    """The walk step by step (:func:`~walkctl.report.figures.plot_summary`); its numbers are
    :func:`summary_sections`, the page's tables."""
    after, before, symbol = gait_error_arrays(data)
    return F.plot_summary(
        data.analysis["step_durations"], after, before, data.tau, data.tau_requested, data.step,
        step_time=data.step_time, tau_max=F.saturation_limit(data.saturation),
        title=walk_title(data, "summary"), error_symbol=symbol)


def phase_planes_figure(data: WalkData) -> Figure:
    """Figs. 7.1-7.5 of a walk with a ``/poincare`` group: phase planes, section states, fixed point."""
    p = data.poincare
    if p is None:
        raise ValueError("the walk has no /poincare group")
    return PF.plot_phase_planes(data.q, data.qd, p.states, p.fixed_point, step=data.step,
                                section_label=f"states on the {p.section_label}", section=p.section,
                                joint_names=data.joint_names,
                                title=walk_title(data, "phase planes and Poincaré fixed point"))


def convergence_figure(data: WalkData) -> Figure:
    """Distance to the fixed point per step on the Poincaré section, against ``rho^k``."""
    p = data.poincare
    if p is None:
        raise ValueError("the walk has no /poincare group")
    return PF.plot_convergence(p.k, p.distance, p.spectral_radius, p.fitted_rate, stable=p.stable,
                               converged=p.converged,
                               title=walk_title(data, f"convergence to the fixed point, {p.section_label}"))


def _mu_data(data: WalkData) -> MuData:
    if data.mu is None:
        raise ValueError("the walk has no /reference/mu")
    complete_mu(data)
    return data.mu


def mu_polytopes_figure(data: WalkData) -> Figure:
    """Fig. 5.1 of a walk: the curve mu(t) in its box and in its prism polytope."""
    m = _mu_data(data)
    return MF.plot_mu_polytopes(m.mu, m.box, m.prism, m.simplices,
                                title=reference_title(data, r"polytopes around $\mu(t)$ over one reference step"))


def mu_figure(data: WalkData) -> Figure:
    """Figs. 5.6, 5.16-5.17 of a walk: mu1, mu2, mu3, mu_bar2 with M_2, M^2, and (5.15).

    The bounds ``M^1``, ``M_2``, ``M^2`` are the controller's (Theorem 5.3.1)
    if it reports them, else those of the drawn curves.
    """
    m = _mu_data(data)
    cond = data.controller.get("theorem_5_3_1")
    cond = cond if isinstance(cond, dict) else {}
    bounds = (float(cond["M2_lower"]), float(cond["M2_upper"])) if {"M2_lower", "M2_upper"} <= cond.keys() else None
    m1 = float(cond["M1_upper"]) if "M1_upper" in cond else None
    has_d = m.derivative_order >= 1
    return MF.plot_mu(m.t, m.mu, m.derivatives_t if has_d else None, m.derivatives if has_d else None,
                      m1_upper=m1, m2_bounds=bounds if has_d else None,
                      title=reference_title(data, r"the functions $\mu_1, \mu_2, \mu_3$ of the error dynamics "
                                                   r"over one reference step"))


def mu_derivatives_figure(data: WalkData) -> Figure:
    """Fig. 5.9 of a walk: first to fourth time derivatives of mu."""
    m = _mu_data(data)
    return MF.plot_mu_derivatives(m.derivatives_t, m.derivatives,
                                  title=reference_title(data, r"time derivatives of $\mu_1, \mu_2, \mu_3$ "
                                                         r"(exact) over one reference step"))


def complete_mu(data: WalkData) -> None:
    """Fill in what only the report needs (Figs. 5.1, 5.9): the box and prism polytopes from the stored samples
    of mu, and the exact derivatives of mu to order 4 from the reference rebuilt from the stored experiment
    (its tuned xi2(0), so no tuning).  Left empty when the experiment cannot be rebuilt."""
    m = data.mu
    if m is None:
        return
    if not m.summary and len(m.mu):
        from ..controllers.error_dynamics import controllability_measure

        m.summary = {"mu_lower": m.mu.min(axis=0).tolist(), "mu_upper": m.mu.max(axis=0).tolist(),
                     "min_controllability_515": float(np.min(np.abs(controllability_measure(m.mu)))),
                     "samples": len(m.mu)}
    if not m.has_polytopes and len(m.mu) >= 4:
        from scipy.spatial import ConvexHull

        from ..controllers.lmi import polytope_from_samples

        m.box = polytope_from_samples(m.mu, "box")
        m.prism = polytope_from_samples(m.mu, "prism")
        m.simplices = ConvexHull(m.prism).simplices
    if m.derivative_order < 4 and data.config and data.design.get("xi2_0") is not None:
        from .. import registry
        from ..exceptions import WalkctlError
        from ..experiment import build_robot
        from ..io.experiment import load_experiment
        from ..trajectories.reference_step import ReferenceStep

        try:
            loaded = load_experiment(data.config, source=data.attrs.get("source", "result file"))
            cfg = loaded.config.trajectory
            reference = registry.make_from_config("trajectory", cfg, robot=build_robot(loaded),
                                                  xi2_0=float(data.design["xi2_0"]))
        except (WalkctlError, ValueError, ArithmeticError):
            return
        if not isinstance(reference, ReferenceStep):  # an HZD gait has no mu
            return
        t_d = np.linspace(0.0, reference.period, 141)
        m.derivatives_t, m.derivatives = t_d, reference.mu_derivatives(t_d, 4)


def mu_figures(data: WalkData) -> dict[str, Callable[[WalkData], Figure]]:
    """The figures of mu that the data of ``data`` allow: none for a passive walker (its controller uses no
    reference, :func:`has_reference_law`) or an old file without ``/reference/mu``."""
    if data.mu is None or not has_reference_law(data):
        return {}
    complete_mu(data)
    out: dict[str, Callable[[WalkData], Figure]] = {}
    if data.mu.has_polytopes:
        out["mu_polytopes"] = mu_polytopes_figure
    out["mu"] = mu_figure
    if data.mu.derivative_order >= 4:
        out["mu_derivatives"] = mu_derivatives_figure
    return out


#: figure suffix -> function drawing it
FIGURES: dict[str, Callable[[WalkData], Figure]] = {
    "positions_velocities": positions_velocities_figure,
    "torque": torque_figure,
    "stick_figures": stick_figures_figure,
    "summary": summary_figure,
    "phase": lambda data: phase_figure(data, find_poincare(data, None)),
}
#: figures drawn in addition when the result file has a ``/poincare`` group
POINCARE_FIGURES: dict[str, Callable[[WalkData], Figure]] = {
    "phase_planes": phase_planes_figure,
    "convergence": convergence_figure,
}


# --------------------------------------------------------------------------- writing


def save_figure(fig: Figure, stem: Path, formats: str | Sequence[str] = DEFAULT_FORMATS) -> list[Path]:
    """Write ``fig`` as ``stem.png`` (or in the given ``formats``, e.g. also ``stem.pdf``), then clear it.

    Inside :func:`walkctl.report.style.style_context` the figure is first fitted to the style's width
    (:func:`~walkctl.report.style.fit_figure`) and PNG files take the style's resolution.

    Parameters
    ----------
    fig : Figure
    stem : Path
        Output path without suffix.
    formats : str or sequence of str
        File formats, a subset of :data:`~.formats.FORMATS`, default :data:`~.formats.DEFAULT_FORMATS` (PNG;
        each format takes about as long); see :func:`~.formats.normalize_formats`.

    Returns
    -------
    list of Path
        The written files.

    Raises
    ------
    ConfigError
        For a format other than png and pdf.
    """
    chosen = normalize_formats(formats)
    fit_figure(fig)
    paths = []
    for fmt in chosen:
        out = stem.with_name(f"{stem.name}.{fmt}")
        with atomic_path(out) as tmp:  # never half-written, never through a link planted at ``out``
            fig.savefig(tmp, format=fmt, dpi=png_dpi(PNG_DPI) if fmt == "png" else None)
        paths.append(out)
    fig.clear()
    return paths


def save_figures(data: WalkData, figures: dict[str, Callable[[WalkData], Figure]], stem: Path,
                 formats: Sequence[str]) -> list[Path]:
    """Draw every figure of ``figures`` and save it as ``<stem>_<suffix>.<format>``; the files in that order.

    With more than one core and ``os.fork`` (Linux, macOS), a forked child draws every other figure while
    this process draws the rest: drawing and writing a figure is single-threaded Python (text layout and
    PNG encoding take most of it), 0.3-1.2 s each, and a fork shares every imported module and the data
    without copying.  If the child fails, this process draws its figures too (and raises what fails).
    """
    import os

    names = list(figures)

    def draw(subset: list[str]) -> None:
        for suffix in subset:
            save_figure(figures[suffix](data), stem.with_name(f"{stem.name}_{suffix}"), formats)

    mine, theirs = names[::2], names[1::2]
    child = 0
    if theirs and (os.cpu_count() or 1) > 1 and hasattr(os, "fork"):
        child = os.fork()
        if child == 0:  # pragma: no cover (the child's coverage is not collected)
            code = 1
            try:
                draw(theirs)
                code = 0
            finally:
                os._exit(code)
    try:
        draw(mine)
    except BaseException:  # Ctrl-C or a failure here: the child does not outlive this call
        if child:
            import signal

            os.kill(child, signal.SIGKILL)
            os.waitpid(child, 0)
        raise
    if child:
        _, status = os.waitpid(child, 0)
        if os.waitstatus_to_exitcode(status) != 0:
            draw(theirs)
    else:
        draw(theirs)
    return [stem.with_name(f"{stem.name}_{suffix}.{fmt}") for suffix in names for fmt in normalize_formats(formats)]


def walk_figures(data: WalkData) -> dict[str, Callable[[WalkData], Figure]]:
    """Figure suffix -> function drawing it, for every figure the data of a walk allow."""
    from .hzd_figures import hzd_figures
    from .observer_figures import observer_figures

    base = {k: v for k, v in FIGURES.items() if (k != "stick_figures" or has_positions(data))
            and (k != "phase" or data.poincare is None)}  # a Poincaré file draws its phase_planes instead
    return {**base, **(POINCARE_FIGURES if data.poincare is not None else {}), **mu_figures(data),
            **observer_figures(data), **hzd_figures(data)}


def has_positions(data: WalkData) -> bool:
    """Whether the file stores the robot's points per sample and its geometry (not files of walkctl 0.1.0),
    which the stick figures and the animations draw."""
    return data.points.ndim == 3 and bool(data.geometry.get("segments"))


def report_walk(path: str | Path, out_dir: Path | None = None, formats: str | Sequence[str] = DEFAULT_FORMATS,
                style: str | Path | None = None, page: bool = True, poincare: str | Path | None = None
                ) -> list[Path]:
    """Draw the figures of a walk, write each as PNG (and PDF: ``formats``), and the run's HTML page.

    Parameters
    ----------
    path : str or Path
        Result file written by ``walkctl simulate``.
    out_dir : Path, optional
        Directory for the figures; default: the result file's directory.
        Files are named ``<stem>_<figure>.png`` / ``.pdf`` with the figures
        ``positions_velocities``, ``torque``, ``stick_figures`` and ``summary``,
        ``phase_planes`` and ``convergence`` if the file has a ``/poincare``
        group, and ``mu_polytopes``, ``mu``, ``mu_derivatives`` if it has the
        functions mu, their polytopes and derivatives (see :func:`mu_figures`);
        ``phase`` (:mod:`walkctl.report.phase`) for a walk without ``/poincare``.
    formats : str or sequence of str
        ``png`` and/or ``pdf`` (default ``png``), or ``both``.
    style : str or Path, optional
        A preset (``journal-column``, ``journal-page``), a matplotlib style or a style file
        (:mod:`walkctl.report.style`).
    page : bool
        Also write ``<stem>.html``, the self-contained page of the run (:mod:`walkctl.report.run_page`).
    poincare : str or Path, optional
        A ``walkctl poincare`` result that judges the walk's convergence (default: the file's own, or the
        experiment's default Poincaré output beside it if its configuration is the walk's:
        :func:`walkctl.report.phase.find_poincare`).

    Returns
    -------
    list of Path
        The written files, PNG before PDF for each figure, the page last.

    Raises
    ------
    ResultFileError
        If the result file is missing or unreadable.
    ConfigError
        For an unknown format or style.
    """
    path = Path(path)
    chosen = normalize_formats(formats)
    with style_context(style):
        data = read_walk(path)
        judge = find_poincare(data, path, None if poincare is None else Path(poincare))
        out_dir = Path(out_dir) if out_dir is not None else path.parent
        out_dir.mkdir(parents=True, exist_ok=True)
        figures = walk_figures(data)
        if "phase" in figures:
            figures["phase"] = lambda d: phase_figure(d, judge)
        written = save_figures(data, figures, out_dir / path.stem, chosen)
    if page:
        written.append(walk_page(data, summary_sections(data), written, path, has_positions(data),
                                 walk_convergence(data, judge)).write(page_path(out_dir, path)))
    return written


def report_reference(path: str | Path, out_dir: Path | None = None, formats: str | Sequence[str] = DEFAULT_FORMATS,
                     style: str | Path | None = None, page: bool = True) -> list[Path]:
    """Figures of a tuned reference (``walkctl tune-trajectory``): its joint positions, velocities and torque over
    one step, its stick figures, and the functions mu; and its HTML page (``page``)."""
    from ..io.files.walk import read_reference

    path = Path(path)
    chosen = normalize_formats(formats)
    with style_context(style):
        data = read_reference(path)
        out_dir = Path(out_dir) if out_dir is not None else path.parent
        out_dir.mkdir(parents=True, exist_ok=True)
        ref = data.reference
        n = ref["q"].shape[1] if ref["q"].ndim == 2 else 2
        names = list(data.geometry.get("joints") or [f"q{j + 1}" for j in range(n)])
        fig = F.plot_positions_velocities(ref["t"], ref["q"], ref["qd"], ref["q"], ref["qd"], np.zeros(0),
                                          title=reference_title(data, "reference step"), joint_names=names)
        written = save_figure(fig, out_dir / f"{path.stem}_reference", chosen)
        written += save_figure(F.plot_torque(ref["t"], ref["tau"], ref["tau"], np.zeros(0),
                                             title=reference_title(data, "reference input u of the generalized "
                                                                          "Acrobot")),
                               out_dir / f"{path.stem}_reference_torque", chosen)
        for suffix, draw in mu_figures(data).items():
            written += save_figure(draw(data), out_dir / f"{path.stem}_{suffix}", chosen)
    if page:
        lines = [f"{key:>14}: {_fmt(value)}" for key, value in data.design.items()]
        written.append(file_page(path, f"{data.name or path.stem}: tuned reference", data.attrs, lines, written)
                       .write(page_path(out_dir, path)))
    return written


def report_study(path: str | Path, out_dir: Path | None = None, formats: str | Sequence[str] = DEFAULT_FORMATS,
                 style: str | Path | None = None, page: bool = True) -> list[Path]:
    """Figure of a saturation-study file: the bar charts of :func:`walkctl.studies.saturation.plot_study`, and
    its HTML page (``page``) with the study's table."""
    from ..io.files.study import read_study
    from ..studies.saturation import StudyRow, plot_study, study_table

    path = Path(path)
    chosen = normalize_formats(formats)
    cols = read_study(path)["columns"]
    # a file of an older study has no walk_limit: the row's default
    rows = [StudyRow(**{k: cols[k][i] for k in StudyRow.__dataclass_fields__ if k in cols})
            for i in range(len(cols["controller"]))]
    out_dir = Path(out_dir) if out_dir is not None else path.parent
    with style_context(style):
        written = plot_study(rows, out_dir / f"{path.stem}_plot", chosen)
    if page:
        attrs = read_study(path)["attrs"]
        written.append(file_page(path, f"{path.stem}: saturation study", attrs, study_table(rows), written)
                       .write(page_path(out_dir, path)))
    return written
