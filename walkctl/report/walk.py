"""Report of one walk: read a result file, draw its figures, write PNG and PDF.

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
from the data that exist, including walks without any impact.
"""

from __future__ import annotations

import json
import math
import textwrap
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import h5py
import numpy as np
import yaml
from matplotlib.figure import Figure

from ..exceptions import ResultFileError
from . import figures as F
from . import mu_figures as MF
from . import poincare_figures as PF

#: file formats written for every figure
FORMATS = ("png", "pdf")
#: resolution of the PNG files [dots per inch]
PNG_DPI = 120


@dataclass
class PoincareData:
    """The ``/poincare`` group of a result file written by ``walkctl poincare``.

    Missing datasets read as empty arrays, missing numbers as NaN.
    """

    section: str
    phase: float
    spectral_radius: float
    stable: bool
    converged: bool
    message: str
    jacobian_agreement: float
    fitted_rate: float
    fixed_point: np.ndarray
    jacobian: np.ndarray
    jacobian_small_step: np.ndarray
    eigenvalues: np.ndarray
    iterates: np.ndarray
    residuals: np.ndarray
    k: np.ndarray
    distance: np.ndarray
    states: np.ndarray

    @property
    def residual(self) -> float:
        """Last residual of the fixed-point search (NaN if none)."""
        return float(self.residuals[-1]) if self.residuals.size else math.nan

    @property
    def section_label(self) -> str:
        """E.g. ``"post-impact section"`` or ``"time section t = 0.35 s"``."""
        if self.section == "time":
            return f"time section t = {self.phase:.4g} s" if math.isfinite(self.phase) else "time section"
        return "post-impact section" if self.section == "post_impact" else f"{self.section} section"


@dataclass
class MuData:
    """The functions mu of the error dynamics stored in ``/reference`` (Figs. 5.1, 5.6, 5.9).

    Missing datasets read as empty arrays.
    """

    t: np.ndarray
    mu: np.ndarray
    derivatives_t: np.ndarray
    derivatives: np.ndarray
    box: np.ndarray
    prism: np.ndarray
    simplices: np.ndarray
    summary: dict[str, Any] = field(default_factory=dict)

    @property
    def has_polytopes(self) -> bool:
        return bool(self.box.size and self.prism.size and self.simplices.size)

    @property
    def derivative_order(self) -> int:
        """Highest stored derivative order (-1 if none, or if the shapes do not fit ``derivatives_t``)."""
        d = self.derivatives
        if d.ndim != 3 or d.shape[0] != len(self.derivatives_t) or d.shape[0] < 2 or d.shape[1] != 3:
            return -1
        return d.shape[2] - 1


@dataclass
class UnsaturatedWalk:
    """The ``/unsaturated`` group: the same walk simulated without the torque limit."""

    status: str
    message: str
    arrays: dict[str, np.ndarray]


@dataclass
class WalkData:
    """Everything the report needs from a result file (arrays as NumPy)."""

    attrs: dict[str, Any]
    config: dict[str, Any]
    design: dict[str, Any]
    controller: dict[str, Any]
    saturation: dict[str, Any]
    reference: dict[str, np.ndarray]
    simulation: dict[str, np.ndarray]
    impacts: dict[str, np.ndarray]
    analysis: dict[str, np.ndarray] = field(default_factory=dict)
    poincare: PoincareData | None = None
    mu: MuData | None = None
    unsaturated: UnsaturatedWalk | None = None

    @property
    def name(self) -> str:
        """Experiment name from the config, else empty."""
        return str(self.config.get("name", ""))

    @property
    def status(self) -> str:
        return str(self.attrs.get("status", "unknown"))

    @property
    def leg_length(self) -> float | tuple[float, float, float, float]:
        """Leg length ``l`` [m] of the Acrobot (default 1.0), or the 4-link's segment lengths along the
        chain (stance shank, stance thigh, swing thigh, swing shank)."""
        robot = self.config.get("robot")
        if isinstance(robot, dict) and robot.get("kind") == "four_link":
            shank, thigh = float(robot.get("shank_length", 0.5)), float(robot.get("thigh_length", 0.5))
            return (shank, thigh, thigh, shank)
        if isinstance(robot, dict) and robot.get("leg_length") is not None:
            return float(robot["leg_length"])
        return 1.0

    @property
    def step_time(self) -> float | None:
        """Reference step time T [s]: the design's, else the end of the reference."""
        if self.design.get("step_time") is not None:
            return float(self.design["step_time"])
        t = self.reference["t"]
        return float(t[-1]) if t.size else None


# --------------------------------------------------------------------------- reading

#: dataset name -> trailing shape used when the dataset is missing
_REFERENCE = {"t": (), "q": (2,), "qd": (2,), "tau": (1,)}
_SIMULATION = {"t": (), "q": (2,), "qd": (2,), "tau": (1,), "tau_requested": (1,), "step": (), "t_step": (),
               "q_hat": (2,), "qd_hat": (2,), "estimation_error": (2,)}
_IMPACTS = {"t": (), "q_minus": (2,), "qd_minus": (2,), "q_plus": (2,), "qd_plus": (2,)}
_ANALYSIS = {"xi_error_after_impact": (4,), "xi_error_before_impact": (4,), "step_durations": ()}
_MU = {"mu": (3,), "mu_derivatives_t": (), "mu_derivatives": (3, 5), "polytope_box": (3,),
       "polytope_prism": (3,), "polytope_prism_simplices": (3,)}
_UNSATURATED = {"t": (), "q": (2,), "qd": (2,), "tau": (1,), "step": (), "t_step": (), "impact_t": ()}


def _json_attr(attrs: h5py.AttributeManager | dict[str, Any], key: str) -> Any:
    """A JSON-encoded attribute, decoded; ``{}`` if missing or not valid JSON."""
    raw = attrs.get(key)
    if raw is None:
        return {}
    if isinstance(raw, bytes):
        raw = raw.decode()
    try:
        return json.loads(raw)
    except (TypeError, ValueError):
        return {}


def _plain(value: Any) -> Any:
    """HDF5 attribute value as a plain Python object."""
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.generic):
        return value.item()
    return value


def _arrays(f: h5py.File, group: str, spec: dict[str, tuple[int, ...]]) -> dict[str, np.ndarray]:
    """Datasets of ``group``; a missing group or dataset reads as an empty array."""
    g = f.get(group)
    out = {}
    for name, tail in spec.items():
        ds = g.get(name) if isinstance(g, h5py.Group) else None
        out[name] = np.asarray(ds[()]) if isinstance(ds, h5py.Dataset) else np.zeros((0, *tail))
    return out


_POINCARE = {"fixed_point": (), "jacobian": (0,), "jacobian_small_step": (0,), "eigenvalues": (),
             "iterates": (0,), "residuals": ()}
_CONVERGENCE = {"k": (), "distance": (), "states": (4,)}


def _float_attr(attrs: h5py.AttributeManager, key: str) -> float:
    try:
        return float(attrs[key])
    except (KeyError, TypeError, ValueError):
        return math.nan


def _read_poincare(f: h5py.File) -> PoincareData | None:
    """The ``/poincare`` group, or ``None`` if the file has none."""
    g = f.get("poincare")
    if not isinstance(g, h5py.Group):
        return None
    a = g.attrs
    arrays = _arrays(f, "poincare", _POINCARE)
    conv = _arrays(f, "poincare/convergence", _CONVERGENCE)
    return PoincareData(
        section=str(_plain(a.get("section", "?"))), phase=_float_attr(a, "phase"),
        spectral_radius=_float_attr(a, "spectral_radius"), stable=bool(a.get("stable", False)),
        converged=bool(a.get("converged", False)), message=str(_plain(a.get("message", ""))),
        jacobian_agreement=_float_attr(a, "jacobian_agreement"), fitted_rate=_float_attr(a, "fitted_rate"),
        **arrays, **conv)


def _read_mu(f: h5py.File) -> MuData | None:
    """The functions mu in ``/reference``, or ``None`` if the file has no ``/reference/mu`` on ``/reference/t``."""
    a = _arrays(f, "reference", {"t": (), **_MU})
    if a["mu"].size == 0 or a["mu"].shape != (len(a["t"]), 3):
        return None
    return MuData(t=a["t"], mu=a["mu"], derivatives_t=a["mu_derivatives_t"], derivatives=a["mu_derivatives"],
                  box=a["polytope_box"], prism=a["polytope_prism"],
                  simplices=a["polytope_prism_simplices"].astype(int),
                  summary=_json_attr(f["reference"].attrs, "mu_summary"))


def _read_unsaturated(f: h5py.File) -> UnsaturatedWalk | None:
    """The ``/unsaturated`` group, or ``None`` if the file has none (or it has no samples)."""
    g = f.get("unsaturated")
    if not isinstance(g, h5py.Group):
        return None
    arrays = _arrays(f, "unsaturated", _UNSATURATED)
    if arrays["t"].size == 0:
        return None
    return UnsaturatedWalk(status=str(_plain(g.attrs.get("status", "unknown"))),
                           message=str(_plain(g.attrs.get("message", ""))), arrays=arrays)


def _parse_config(text: Any) -> dict[str, Any]:
    """The resolved experiment YAML, or ``{}`` if it cannot be parsed."""
    try:
        data = yaml.safe_load(_plain(text) or "")
    except yaml.YAMLError:
        return {}
    return data if isinstance(data, dict) else {}


def read_walk(path: str | Path) -> WalkData:
    """Read a result file written by ``walkctl simulate``.

    Parameters
    ----------
    path : str or Path
        The HDF5 result file.

    Returns
    -------
    WalkData

    Raises
    ------
    ResultFileError
        If the file does not exist, is not HDF5 or has no ``/simulation`` group.
    """
    path = Path(path)
    if not path.is_file():
        raise ResultFileError(f"{path}: no such result file")
    try:
        with h5py.File(path, "r") as f:
            if "simulation" not in f:
                raise ResultFileError(f"{path}: no /simulation group (is this a tuned reference only?)")
            attrs = {k: _plain(v) for k, v in f.attrs.items()}
            analysis_attrs = f["analysis"].attrs if "analysis" in f else {}
            reference_attrs = f["reference"].attrs if "reference" in f else {}
            return WalkData(
                attrs=attrs,
                config=_parse_config(attrs.get("config")),
                design=_json_attr(reference_attrs, "design"),
                controller=_json_attr(analysis_attrs, "controller"),
                saturation=_json_attr(analysis_attrs, "saturation"),
                reference=_arrays(f, "reference", _REFERENCE),
                simulation=_arrays(f, "simulation", _SIMULATION),
                impacts=_arrays(f, "simulation/impacts", _IMPACTS),
                analysis=_arrays(f, "analysis", _ANALYSIS),
                poincare=_read_poincare(f),
                mu=_read_mu(f),
                unsaturated=_read_unsaturated(f),
            )
    except OSError as exc:
        if isinstance(exc, ResultFileError):
            raise
        raise ResultFileError(f"{path}: cannot read as HDF5 ({exc})") from exc


# --------------------------------------------------------------------------- figures


def _title(data: WalkData, what: str) -> str:
    name = f"{data.name}: " if data.name else ""
    status = "" if data.status == "completed" else f" [{data.status}]"
    return f"{name}{what}\n{F.saturation_label(data.saturation)}{status}"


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
    sim, ref = data.simulation, data.reference
    t_step = sim["t_step"]
    what = "joint positions and velocities (solid: plant, dotted: reference"
    what += ", dashed: without saturation)" if data.unsaturated is not None else ")"
    return F.plot_positions_velocities(
        sim["t"], sim["q"], sim["qd"],
        F.reference_at(ref["t"], ref["q"], t_step), F.reference_at(ref["t"], ref["qd"], t_step),
        data.impacts["t"], F.reference_defined(ref["t"], t_step),
        title=_title(data, what), **_overlay(data, "q", "qd"))


def torque_figure(data: WalkData) -> Figure:
    """Fig. 5.8a of a walk: requested and applied torque, and the torque of the walk without saturation."""
    sim = data.simulation
    what = "hip torque" + (" (dashed: without saturation)" if data.unsaturated is not None else "")
    return F.plot_torque(sim["t"], sim["tau"], sim["tau_requested"], data.impacts["t"],
                         F.saturation_limit(data.saturation), title=_title(data, what), **_overlay(data, "tau"))


#: stick figures of longer walks (e.g. the long walk of ``walkctl poincare``) show only the first steps
STICK_MAX_STEPS = 12


def stick_figures_figure(data: WalkData) -> Figure:
    """Fig. 5.3b of a walk: stick figures every 0.08 s, each step at its stance foot.

    Only the first :data:`STICK_MAX_STEPS` steps of a longer walk are drawn.
    """
    sim, ref = data.simulation, data.reference
    t, q, step, q_minus = sim["t"], sim["q"], sim["step"], data.impacts["q_minus"]
    what = f"stick figures every {F.STICK_INTERVAL:g} s"
    n_steps = int(step.max()) + 1 if step.size else 0
    if n_steps > STICK_MAX_STEPS:
        keep = step < STICK_MAX_STEPS
        t, q, step, q_minus = t[keep], q[keep], step[keep], q_minus[:STICK_MAX_STEPS]
        what += f", first {STICK_MAX_STEPS} of {n_steps} steps"
    return F.plot_stick_figures(t, q, step, q_minus, data.leg_length, t_ref=ref["t"], q_ref=ref["q"],
                                title=_title(data, what))


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_fmt(v) for v in value) + "]"
    return str(value)


#: width of the text block of the summary page [characters]
SUMMARY_WIDTH = 64


def _wrapped(head: str, text: str) -> list[str]:
    """``head + text`` wrapped to :data:`SUMMARY_WIDTH`, continuation lines indented under the text."""
    return textwrap.wrap(text, SUMMARY_WIDTH, initial_indent=head, subsequent_indent=" " * len(head),
                         break_long_words=True) or [head.rstrip()]


def _theorem_lines(controller: dict[str, Any]) -> list[str]:
    """Text lines on the conditions of Theorem 5.3.1, if the controller reports them."""
    cond = controller.get("theorem_5_3_1")
    if not isinstance(cond, dict):
        return []
    yn = lambda key: "holds" if cond.get(key) else "FAILS"  # noqa: E731
    lines = ["", "Theorem 5.3.1 conditions"]
    if "hurwitz" in cond:
        lines.append(f"  gains Hurwitz        {yn('hurwitz')}")
    if "holds_519" in cond:
        lines.append(f"  (5.19) M^1={_fmt(cond.get('M1_upper'))}, M_2={_fmt(cond.get('M2_lower'))},")
        lines.append(f"         M^2={_fmt(cond.get('M2_upper'))}  {yn('holds_519')}")
    if "holds_520" in cond:
        lines.append(f"  (5.20) margin {_fmt(cond.get('margin_520'))} (< 0 required)  {yn('holds_520')}")
    if "holds" in cond:
        lines.append(f"  all conditions       {yn('holds')}")
    return lines


def _peak(values: np.ndarray) -> str:
    return f"{np.abs(values).max():.4g} N m" if np.asarray(values).size else "n/a"


def _poincare_lines(p: PoincareData | None) -> list[str]:
    """Text lines on the Poincaré map, if the file has a ``/poincare`` group."""
    if p is None:
        return []
    moduli = np.sort(np.abs(p.eigenvalues))[::-1]
    yn = lambda flag: "yes" if flag else "NO"  # noqa: E731
    return [
        "",
        "Poincaré map (chapter 7)",
        f"  section        {p.section_label}",
        f"  converged      {yn(p.converged)}, residual {p.residual:.3g}",
        f"  spectral rad.  {p.spectral_radius:.6g}  -> stable: {yn(p.stable)}",
        "  |eigenvalues|  " + (", ".join(f"{m:.4g}" for m in moduli) if moduli.size else "n/a"),
        f"  Jacobian agr.  {p.jacobian_agreement:.3g} (rel. difference, two FD steps)",
        f"  fitted rate    {p.fitted_rate:.4g}",
    ]


def summary_lines(data: WalkData) -> list[str]:
    """The text block of the summary page."""
    a, d, sim = data.attrs, data.design, data.simulation
    durations = data.analysis["step_durations"]
    err = data.analysis["xi_error_after_impact"]
    lines = [
        f"experiment       {data.name or '?'}",
        f"status           {data.status}",
        *_wrapped("message          ", str(a.get("message", ""))),
        f"steps completed  {a.get('steps_completed', len(data.impacts['t']))}",
        f"simulated time   {sim['t'][-1]:.4g} s" if sim["t"].size else "simulated time   0 s",
        f"saturation       {F.saturation_label(data.saturation)}",
        *(_wrapped("without sat.     ", f"{data.unsaturated.status}: {data.unsaturated.message}")
          if data.unsaturated is not None else []),
        f"controller       {data.controller.get('kind', '?')}"
        + (f", theta = {_fmt(data.controller['theta'])}" if "theta" in data.controller else ""),
        "",
        "reference design",
        f"  kind           {d.get('kind', '?')}",
        f"  D (step len.)  {_fmt(d.get('step_length', '?'))} m",
        f"  T (step time)  {_fmt(d.get('step_time', '?'))} s",
        f"  xi2_0          {_fmt(d.get('xi2_0', '?'))}",
        "",
        "torque",
        f"  peak |tau| requested  {_peak(sim['tau_requested'])}",
        f"  peak |tau| applied    {_peak(sim['tau'])}",
        "",
        "steps",
    ]
    if durations.size:
        lines.append(f"  durations [s]  {durations.min():.4g} .. {durations.max():.4g} "
                     f"(last {durations[-1]:.4g})")
        norms = np.linalg.norm(err.reshape(len(err), -1), axis=1) if err.size else np.zeros(0)
        if norms.size:
            lines.append(f"  ||xi err|| after impact  first {norms[0]:.3g}, last {norms[-1]:.3g}")
    else:
        lines.append("  no impact")
    lines += _theorem_lines(data.controller)
    lines += _poincare_lines(data.poincare)
    lines += [
        "",
        "provenance",
        f"  walkctl        {a.get('walkctl_version', '?')}",
        f"  git revision   {a.get('git_revision', '?')}",
        f"  created        {a.get('created', '?')}",
        f"  overrides      {a.get('overrides', '[]')}",
    ]
    return lines


def summary_figure(data: WalkData) -> Figure:
    """One-page summary of a walk."""
    sim = data.simulation
    return F.plot_summary(
        summary_lines(data), data.analysis["step_durations"], data.analysis["xi_error_after_impact"],
        data.analysis["xi_error_before_impact"], sim["tau"], sim["tau_requested"], sim["step"],
        step_time=data.step_time, tau_max=F.saturation_limit(data.saturation),
        title=_title(data, "summary"))


def phase_planes_figure(data: WalkData) -> Figure:
    """Figs. 7.1-7.5 of a walk with a ``/poincare`` group: phase planes, section states, fixed point."""
    p = data.poincare
    if p is None:
        raise ValueError("the walk has no /poincare group")
    sim = data.simulation
    return PF.plot_phase_planes(sim["q"], sim["qd"], p.states, p.fixed_point, step=sim["step"],
                                section_label=f"states on the {p.section_label}",
                                title=_title(data, "phase planes and Poincaré fixed point"))


def convergence_figure(data: WalkData) -> Figure:
    """Distance to the fixed point per step on the Poincaré section, against ``rho^k``."""
    p = data.poincare
    if p is None:
        raise ValueError("the walk has no /poincare group")
    return PF.plot_convergence(p.k, p.distance, p.spectral_radius, p.fitted_rate, stable=p.stable,
                               converged=p.converged,
                               title=_title(data, f"convergence to the fixed point, {p.section_label}"))


def _mu_data(data: WalkData) -> MuData:
    if data.mu is None:
        raise ValueError("the walk has no /reference/mu")
    return data.mu


def mu_polytopes_figure(data: WalkData) -> Figure:
    """Fig. 5.1 of a walk: the curve mu(t) in its box and in its prism polytope."""
    m = _mu_data(data)
    return MF.plot_mu_polytopes(m.mu, m.box, m.prism, m.simplices,
                                title=_title(data, r"polytopes around $\mu(t)$ over one reference step"))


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
                      title=_title(data, r"the functions $\mu_1, \mu_2, \mu_3$ of the error dynamics over one step"))


def mu_derivatives_figure(data: WalkData) -> Figure:
    """Fig. 5.9 of a walk: first to fourth time derivatives of mu."""
    m = _mu_data(data)
    return MF.plot_mu_derivatives(m.derivatives_t, m.derivatives,
                                  title=_title(data, r"time derivatives of $\mu_1, \mu_2, \mu_3$ (exact)"))


def mu_figures(data: WalkData) -> dict[str, Callable[[WalkData], Figure]]:
    """The figures of mu that the data of ``data`` allow (none for an old file without ``/reference/mu``)."""
    if data.mu is None:
        return {}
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
}
#: figures drawn in addition when the result file has a ``/poincare`` group
POINCARE_FIGURES: dict[str, Callable[[WalkData], Figure]] = {
    "phase_planes": phase_planes_figure,
    "convergence": convergence_figure,
}


# --------------------------------------------------------------------------- writing


def save_figure(fig: Figure, stem: Path) -> list[Path]:
    """Write ``fig`` as ``stem.png`` and ``stem.pdf``, then clear it.

    Parameters
    ----------
    fig : Figure
    stem : Path
        Output path without suffix.

    Returns
    -------
    list of Path
        The written files.
    """
    paths = []
    for fmt in FORMATS:
        out = stem.with_name(f"{stem.name}.{fmt}")
        fig.savefig(out, dpi=PNG_DPI if fmt == "png" else None)
        paths.append(out)
    fig.clear()
    return paths


def report_walk(path: str | Path, out_dir: Path | None = None) -> list[Path]:
    """Draw the figures of a walk and write each as PNG and PDF.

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
        functions mu, their polytopes and derivatives (see :func:`mu_figures`).

    Returns
    -------
    list of Path
        The written files, PNG before PDF for each figure.

    Raises
    ------
    ResultFileError
        If the result file is missing or unreadable.
    """
    path = Path(path)
    data = read_walk(path)
    out_dir = Path(out_dir) if out_dir is not None else path.parent
    out_dir.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    from .observer_figures import observer_figures

    figures = {**FIGURES, **(POINCARE_FIGURES if data.poincare is not None else {}), **mu_figures(data),
               **observer_figures(data)}
    for suffix, draw in figures.items():
        written += save_figure(draw(data), out_dir / f"{path.stem}_{suffix}")
    return written
