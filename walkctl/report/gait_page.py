"""An HZD gait before any walk: its joint curves, torques against the limits and zero dynamics, on one page.

::

    from walkctl.io.experiment import load_gait
    from walkctl.report.gait_page import gait_page, gait_sheet
    sheet = gait_sheet(load_gait("rabbit_075"))
    gait_page(sheet).write("rabbit_075_gait.html")

Everything here is the gait's periodic orbit at the restricted map's fixed point (:mod:`walkctl.trajectories.hzd_orbit`:
closed form along the phase, no simulation), judged by walkctl's own numbers
(:func:`~walkctl.trajectories.hzd_orbit.orbit_numbers`), never by an optimizer's:

* ``joints``: every joint angle over the step, and each output :math:`H_0 q` against the normalized phase s with
  its Bézier control polygon (the coefficients :math:`\\alpha_k` at s = k/M; :math:`\\alpha_0, \\alpha_1` are the
  impact-invariant ones);
* ``limits``: the motors' torques and rates against the table's limits, the friction ratio against the friction
  coefficient with the normal force, and the swing foot's height;
* ``zero_dynamics``: :math:`V_{zd}(\\theta)` with the level :math:`\\delta^2\\zeta^*` that must stay above its
  maximum (the momentum never vanishes), the :math:`(\\theta, \\sigma)` portrait (level curves
  :math:`\\sigma^2/2 + V_{zd} = \\text{const}`, the orbit, the impact's jump :math:`\\sigma^+ = \\delta\\sigma^-`),
  and the restricted Poincaré map :math:`\\zeta^-_{k+1} = \\delta^2\\zeta^-_k - V_{zd}(\\theta^-)` against the identity
  (Westervelt et al. 2007, section 5.5: its slope :math:`\\delta^2 < 1` is the gait's stability on the surface);
* ``stick``: the robot's postures over the step.

:func:`gait_page` puts them on an HTML page with the gait's numbers and, when given, the confirming walks of
``walkctl optimize-gait`` (one per engine: the verdict, and the walk's torques and zero dynamics over the orbit's).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.figure import Figure

from ..io.files.schema import points_of, robot_geometry
from ..robots.motors import actuator_limits, motor_map, motor_torques
from ..trajectories.bezier import bezier
from ..trajectories.hzd_orbit import range_margins
from . import figures as F
from .page import Page, figure_png

if TYPE_CHECKING:
    from ..io.experiment import LoadedExperiment
    from ..robots.base import Robot
    from ..studies.gait_design import ConfirmingWalk
    from ..trajectories.hzd_gait import GaitBlock, HZDGait

#: postures drawn over the step
STICK_POSTURES = 9
#: level curves of the (theta, sigma) portrait, as multiples of the fixed point's delta^2 zeta*
LEVELS = (0.6, 0.8, 1.2, 1.4)


@dataclass(frozen=True)
class GaitSheet:
    """A gait on its model robot, with walkctl's numbers of its orbit.

    Attributes
    ----------
    name : str
        The gait's name (its block).
    robot : Robot
        The model robot.
    gait : HZDGait
        Constraints, restricted map and periodic orbit.
    block : GaitBlock
        The gait as written (its design record).
    numbers : dict
        :func:`~walkctl.trajectories.hzd_orbit.orbit_numbers` of the orbit.
    walks : tuple of ConfirmingWalk
        The confirming walks of ``walkctl optimize-gait`` (:class:`walkctl.studies.gait_design.ConfirmingWalk`), if
        any.
    """

    name: str
    robot: Robot
    gait: HZDGait
    block: GaitBlock
    numbers: dict[str, float]
    walks: tuple[ConfirmingWalk, ...] = field(default=())


def gait_sheet(loaded: LoadedExperiment, walks: Sequence[ConfirmingWalk] = ()) -> GaitSheet:
    """The gait of an experiment of ``trajectory: {kind: hzd}`` (:func:`walkctl.io.experiment.load_gait`) on its
    model robot (``robot:``, not ``plant:``)."""
    from .. import registry
    from ..trajectories.hzd_gait import HZDGait, HZDGaitConfig
    from ..trajectories.hzd_orbit import orbit_numbers

    config = loaded.config.trajectory
    if not isinstance(config, HZDGaitConfig):
        raise TypeError(f"gait_sheet needs an experiment of trajectory: {{kind: hzd}}, not {type(config).__name__}")
    robot = registry.make_from_config("robot", loaded.config.robot)
    gait = registry.make_from_config("trajectory", config, robot=robot)
    assert isinstance(gait, HZDGait)  # the hzd plugin's tune() returns one
    # the optimizer's verification's sampling (orbit_numbers' default, 401 phases), not the gait's 201-sample orbit:
    # the page shows the numbers the design record holds
    numbers = orbit_numbers(robot, gait.constraints, restricted=gait.rmap)
    name = gait.name or loaded.config.name
    return GaitSheet(name, robot, gait, config.gait, numbers, tuple(walks))


def _motors(sheet: GaitSheet) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """(torques (N, m), rates (N, m), motor names) of the orbit's samples."""
    o = sheet.gait.orbit
    rows, names = motor_map(sheet.robot)
    return motor_torques(sheet.robot, o.tau), o.qd @ rows.T, names


def _output_joints(sheet: GaitSheet) -> list[int | None]:
    """The joint index of each output row of H0 where the row is one joint's angle, else None."""
    out: list[int | None] = []
    for row in np.asarray(sheet.gait.constraints.H0, dtype=float):
        hot = np.flatnonzero(row)
        out.append(int(hot[0]) if len(hot) == 1 and row[hot[0]] == 1.0 else None)
    return out


def _output_names(sheet: GaitSheet) -> list[str]:
    """Each output row of H0 named after its joint where it is one, else 'y_i'."""
    names = list(sheet.robot.joint_names)
    return [names[j] if j is not None else f"y{i + 1}" for i, j in enumerate(_output_joints(sheet))]


def _ranges(sheet: GaitSheet) -> list[tuple[float, float] | None]:
    """Each joint's range [rad] (None: unlimited), as the table gives it."""
    ranges = getattr(getattr(sheet.robot, "topology", None), "ranges", None)
    return list(ranges) if ranges is not None else [None] * sheet.robot.n_dof


def nearest_range(sheet: GaitSheet) -> tuple[str, float] | None:
    """(joint, margin [rad]) of the joint whose range the orbit comes nearest to (None: no joint has a range);
    the margins of :func:`~walkctl.trajectories.hzd_orbit.range_margins`, as ``orbit_numbers`` takes them."""
    margins = range_margins(sheet.robot, sheet.gait.orbit.q)
    if not margins:
        return None
    j = min(margins, key=lambda k: margins[k])
    return sheet.robot.joint_names[j], margins[j]


def design_settings(sheet: GaitSheet) -> dict[str, object]:
    """The optimizer's settings the gait records (``design.settings``), or {} for a gait made otherwise."""
    settings = sheet.block.design.get("settings")
    return settings if isinstance(settings, dict) else {}


def joints_figure(sheet: GaitSheet) -> Figure:
    """The joint angles over the step, and each output with its Bézier control polygon against s."""
    o, vc = sheet.gait.orbit, sheet.gait.constraints
    fig = Figure(figsize=(11.0, 4.2), layout="constrained")
    left, right = fig.subplots(1, 2)
    ranges = _ranges(sheet)
    for j, name in enumerate(sheet.robot.joint_names):
        left.plot(o.t, o.q[:, j], color=f"C{j}", label=name)
        r = ranges[j]
        for bound in r or ():
            if np.min(np.abs(o.q[:, j] - bound)) < 0.25:  # a bound near the curve: the ones a design rides
                left.axhline(bound, color=f"C{j}", linestyle=":", linewidth=0.9)
    left.set_xlabel("time since the impact [s]")
    left.set_ylabel("joint angle [rad]")
    left.set_title(f"{sheet.name}: the joints over one step ({o.period:.3f} s); a range near a curve dotted",
                   fontsize="medium")
    s = np.linspace(0.0, 1.0, 201)
    h = bezier(np.asarray(vc.alpha, dtype=float), s, 0)[0]
    knots = np.linspace(0.0, 1.0, vc.degree + 1)
    for i, (name, joint) in enumerate(zip(_output_names(sheet), _output_joints(sheet))):
        colour = f"C{joint}" if joint is not None else f"C{sheet.robot.n_dof + i}"  # a joint's colour in both panels
        right.plot(s, h[i], color=colour, label=name)
        right.plot(knots, vc.alpha[i], "o--", color=colour, markersize=4, linewidth=0.6, alpha=0.7)
    right.set_xlabel(r"normalized phase $s = (\theta - \theta^+)/(\theta^- - \theta^+)$")
    right.set_ylabel(r"output $H_0 q$ [rad]")
    right.set_title(f"outputs: Bézier polynomials of degree {vc.degree} (control points dashed)", fontsize="medium")
    for ax in (left, right):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="x-small", ncol=2)
    return fig


def limits_figure(sheet: GaitSheet) -> Figure:
    """Motor torques and rates against the limits; friction ratio against mu; the swing foot's height."""
    o = sheet.gait.orbit
    u, rates, names = _motors(sheet)
    torque_limit, rate_limit = actuator_limits(sheet.robot)
    fig = Figure(figsize=(11.0, 7.4), layout="constrained")
    axes = fig.subplots(2, 2)
    for ax, values, limits, units, what in ((axes[0, 0], u, torque_limit, "N m", "motor torques"),
                                            (axes[0, 1], rates, rate_limit, "rad/s", "motor rates")):
        for i, name in enumerate(names):
            line, = ax.plot(o.t, values[:, i], label=name)
            if np.isfinite(limits[i]) and (i == 0 or limits[i] != limits[i - 1]):
                ax.axhline(limits[i], color="k" if np.all(limits == limits[0]) else line.get_color(), linestyle=":")
                ax.axhline(-limits[i], color="k" if np.all(limits == limits[0]) else line.get_color(), linestyle=":")
        peak = float(np.max(np.abs(values)))
        finite = limits[np.isfinite(limits)]
        bound = f" (limit {float(np.min(finite)):g} {units}, dotted)" if finite.size else " (no limit stated)"
        ax.set_title(f"{what}: peak {peak:.3g} {units}{bound}", fontsize="medium")
        ax.set_ylabel(f"[{units}]")
        if finite.size:  # room above the limit for the legend, which then covers neither curve nor limit
            top = max(float(np.max(finite)), peak)
            ax.set_ylim(-1.1 * top, 1.55 * top)
        ax.legend(fontsize="x-small", ncol=len(names), loc="upper center")
    ratio = np.abs(o.force[:, 0]) / np.where(o.force[:, 1] > 0.0, o.force[:, 1], np.nan)
    ax = axes[1, 0]
    ax.plot(o.t, ratio, color="C0", label="|F_T| / F_N")
    mu = float(getattr(sheet.robot, "friction", np.nan))
    if np.isfinite(mu):
        ax.axhline(mu, color="k", linestyle=":", label=f"friction coefficient {mu:g}")
    designed = design_settings(sheet).get("friction")
    if isinstance(designed, (int, float)) and designed != mu:
        ax.axhline(float(designed), color="0.4", linestyle="--", linewidth=0.8, label=f"the design's {designed:g}")
    ax.set_ylabel("friction ratio [1]")
    ax.set_title(f"friction ratio: peak {sheet.numbers['friction_ratio']:.3g}; least normal force "
                 f"{sheet.numbers['min_normal_force']:.4g} N", fontsize="medium")
    twin = ax.twinx()
    twin.plot(o.t, o.force[:, 1], color="C3", linewidth=0.8, label="F_N")
    twin.set_ylabel("normal force F_N [N]", color="C3")
    ax.set_ylim(0.0, 1.45 * max(float(np.nanmax(ratio)), mu if np.isfinite(mu) else 0.0))
    ax.legend(fontsize="x-small", loc="upper left", ncol=3)
    ax = axes[1, 1]
    ax.plot(o.t, 100.0 * o.clearance, color="C2")
    ax.axhline(0.0, color="k", linewidth=0.8)
    phase = (o.theta - o.theta[0]) / (o.theta[-1] - o.theta[0])
    ax.axvline(float(np.interp(0.5, phase, o.t)), color="0.6", linewidth=0.6)
    ax.set_ylabel("swing-foot height [cm]")
    ax.set_title(f"swing foot: {100.0 * sheet.numbers['clearance']:.3g} cm at s = 1/2 (grey), least "
                 f"{100.0 * sheet.numbers['min_height_inside']:.3g} cm inside", fontsize="medium")
    for a in axes.ravel():
        a.set_xlabel("time since the impact [s]")
        a.grid(True, alpha=0.3)
    return fig


def zero_dynamics_figure(sheet: GaitSheet) -> Figure:
    """V_zd(theta); the (theta, sigma) portrait with the orbit and the impact; the restricted map."""
    g = sheet.gait
    vc, r, o = g.constraints, g.rmap, g.orbit
    zd = g.zero_dynamics
    theta = np.linspace(vc.theta_plus, vc.theta_minus, 241)
    V = np.asarray(zd.potential_batch(theta), dtype=float)
    top = r.delta2 * r.zeta_star
    fig = Figure(figsize=(12.5, 4.2), layout="constrained")
    a, b, c = fig.subplots(1, 3)
    a.plot(theta, V, color="k")
    a.axhline(top, color="C1", linestyle="--", label=r"$\delta^2\zeta^*$ (the momentum's budget after the impact)")
    a.axhline(r.v_max, color="0.5", linestyle=":", label=r"max $V_{zd}$")
    a.set_xlabel(r"$\theta$ [rad]")
    a.set_ylabel(r"$V_{zd}(\theta)$ [(kg m$^2$/s)$^2$]")
    a.set_title(r"$V_{zd}$: a fixed point needs $\delta^2\zeta^* > \max V_{zd}$", fontsize="medium")
    a.legend(fontsize="x-small")
    sign = float(np.sign(o.sigma[0]))
    for level in LEVELS:
        z = level * top - V
        b.plot(theta, np.where(z > 0.0, sign * np.sqrt(np.maximum(2.0 * z, 0.0)), np.nan), color="0.7",
               linewidth=0.7)
    b.plot(o.theta, o.sigma, color="k", linewidth=1.8, label="the gait's orbit")
    sigma_minus = sign * r.sigma_minus
    b.plot([o.theta[-1], o.theta[0]], [sigma_minus, o.sigma[0]], "r--", linewidth=1.0,
           label=r"impact: $\theta^- \to \theta^+$, $\sigma^+ = \delta\sigma^-$")
    b.plot([o.theta[0]], [o.sigma[0]], "r*", markersize=11, label="fixed point (after the impact)")
    b.set_xlabel(r"$\theta$ [rad]")
    b.set_ylabel(r"$\sigma$, momentum about the stance foot [kg m$^2$/s]")
    b.set_title(r"zero dynamics: level curves of $\sigma^2/2 + V_{zd}$ (grey)", fontsize="medium")
    b.legend(fontsize="x-small")
    low = max(r.v_max / r.delta2 if r.delta2 > 0 else 0.0, 0.0)
    zeta = np.linspace(low, 2.0 * r.zeta_star, 100)
    c.plot(zeta, r.delta2 * zeta - r.v_minus, color="k", label=r"$\rho(\zeta^-) = \delta^2\zeta^- - V_{zd}(\theta^-)$")
    c.plot(zeta, zeta, color="0.5", linestyle=":", label="identity")
    c.plot([r.zeta_star], [r.zeta_star], "r*", markersize=11, label=rf"$\zeta^*$ = {r.zeta_star:.4g}")
    c.set_xlabel(r"$\zeta^-_k$ [(kg m$^2$/s)$^2$]")
    c.set_ylabel(r"$\zeta^-_{k+1}$")
    c.set_title(rf"restricted Poincaré map: slope $\delta^2$ = {r.delta2:.4g}", fontsize="medium")
    c.legend(fontsize="x-small")
    for ax in (a, b, c):
        ax.grid(True, alpha=0.3)
    return fig


def stick_figure(sheet: GaitSheet) -> Figure:
    """The robot's postures over the step, :data:`STICK_POSTURES` evenly in time."""
    o = sheet.gait.orbit
    geo = robot_geometry(sheet.robot)
    names = list(geo["points"])
    return F.plot_stick_figures(o.t, points_of(sheet.robot, o.q), np.zeros(len(o.t), dtype=int), geo["segments"],
                                geo["swing_segments"], names.index("swing_foot"), names.index(geo["joints"][1]),
                                interval=o.period / (STICK_POSTURES - 1) * (1.0 - 1e-9), slope=float(geo.get("slope", 0.0)),
                                title=f"{sheet.name}: one step, a posture every {o.period / (STICK_POSTURES - 1):.3f} s")


def walk_figure(sheet: GaitSheet, walk: ConfirmingWalk) -> Figure:
    """A confirming walk: its motor torques against the limits, and its zero dynamics over the orbit's."""
    res = walk.result
    c = np.asarray(sheet.gait.constraints.phase.c, dtype=float)
    rows, names = motor_map(sheet.robot)
    torque_limit, _ = actuator_limits(sheet.robot)
    u = motor_torques(sheet.robot, res.tau)
    fig = Figure(figsize=(11.0, 4.2), layout="constrained")
    left, right = fig.subplots(1, 2)
    for i, name in enumerate(names):
        left.plot(res.t, u[:, i], linewidth=0.7, label=name)
    finite = torque_limit[np.isfinite(torque_limit)]
    if finite.size:
        for sign in (1.0, -1.0):
            left.axhline(sign * float(np.min(finite)), color="k", linestyle=":")
    left.set_xlabel("time [s]")
    left.set_ylabel("motor torque [N m]")
    left.set_title(f"{walk.engine} engine: {res.status}, {len(res.impacts.t)} impacts", fontsize="medium")
    left.legend(fontsize="x-small", ncol=2)
    theta, rate = res.q @ c, res.qd @ c
    breaks = np.flatnonzero(np.diff(res.step) != 0) + 1
    right.plot(np.insert(theta, breaks, np.nan), np.insert(rate, breaks, np.nan), color="0.6", linewidth=0.6,
               label="the walk")
    o = sheet.gait.orbit
    right.plot(o.theta, o.qd @ c, color="k", linewidth=1.6, label="the gait's orbit")
    right.set_xlabel(r"$\theta = c\,q$ [rad]")
    right.set_ylabel(r"$\dot\theta$ [rad/s]")
    right.set_title("the walk's zero dynamics against the orbit's", fontsize="medium")
    right.legend(fontsize="x-small")
    for ax in (left, right):
        ax.grid(True, alpha=0.3)
    return fig


def number_rows(sheet: GaitSheet) -> list[list[str]]:
    """(quantity, value, limit) rows of the gait's orbit (:func:`~walkctl.trajectories.hzd_orbit.orbit_numbers`)."""
    v = sheet.numbers
    torque_limit, rate_limit = actuator_limits(sheet.robot)
    mu = float(getattr(sheet.robot, "friction", np.nan))

    def limit(values: np.ndarray, units: str) -> str:
        finite = values[np.isfinite(values)]
        return f"{float(np.min(finite)):g} {units}" if finite.size else "not stated"

    settings = design_settings(sheet)

    def designed(key: str, fmt: str) -> str:
        value = settings.get(key)
        return f"; designed to {format(value, fmt)}" if isinstance(value, (int, float)) else ""

    clearance = settings.get("clearance")
    nearest = nearest_range(sheet)
    return [["step length", f"{v['step_length']:.4g} m", ""],
            ["step time", f"{v['step_time']:.4g} s", ""],
            ["average speed", f"{v['speed']:.4g} m/s", ""],
            ["delta^2 (the restricted map's slope)", f"{v['delta2']:.6g}", "< 1: stable on the surface"],
            ["zeta* (pre-impact sigma^2/2 at the fixed point)", f"{v['zeta_star']:.6g} (kg m^2/s)^2", ""],
            ["peak motor torque", f"{v['peak_torque']:.4g} N m", limit(torque_limit, "N m")],
            ["peak motor rate", f"{v['peak_rate']:.4g} rad/s", limit(rate_limit, "rad/s")],
            ["friction ratio |F_T|/F_N", f"{v['friction_ratio']:.4g}",
             (f"{mu:g}" if np.isfinite(mu) else "") + designed("friction", ".4g")],
            ["least normal force", f"{v['min_normal_force']:.4g} N", "> 0"],
            ["swing-foot height at mid-step", f"{100.0 * v['clearance']:.3g} cm",
             f">= {100.0 * clearance:.3g} cm (the design's)" if isinstance(clearance, (int, float)) else ""],
            ["least swing-foot height, s in (0.05, 0.95)", f"{100.0 * v['min_height_inside']:.3g} cm", ""],
            ["least margin to a joint range" + (f" ({nearest[0]})" if nearest else ""), f"{v['range_margin']:.3g} rad",
             "> 0" + designed("range_margin", ".3g")],
            ["integral of |u|^2 per distance", f"{v['objective_torque_squared']:.4g} N^2 m s", ""],
            ["cost of transport (motors' |u w|)", f"{v['objective_cost_of_transport']:.4g}", ""]]


#: the figures of a gait's page, in order, with their captions
FIGURES = (("joints", joints_figure, "the joints over one step, and the outputs' Bézier polynomials"),
           ("limits", limits_figure, "torques and rates against the motors' limits, friction and clearance"),
           ("zero_dynamics", zero_dynamics_figure, "the zero dynamics and the restricted Poincaré map"),
           ("stick", stick_figure, "the robot over one step"))


def gait_page(sheet: GaitSheet) -> Page:
    """The gait's HTML page: its numbers, design record, figures and (when given) the confirming walks."""
    page = Page(f"gait {sheet.name} on {sheet.block.robot}")
    page.text(sheet.block.description or "(no description)")
    page.text(f"The periodic orbit at the restricted map's fixed point, computed by walkctl's own zero dynamics "
              f"from the gait file{' ' + sheet.block.source if sheet.block.source else ''}; model robot: "
              f"{sheet.block.robot} (fingerprint {sheet.block.fingerprint}).", "small")
    page.table(["quantity", "the orbit", "limit"], number_rows(sheet), caption="the gait, by walkctl's numbers")
    design = sheet.block.design
    if design:
        import yaml

        page.preformatted(yaml.safe_dump(design, sort_keys=False, width=110), "how the gait was made (design:)")
    for _, draw, caption in FIGURES:
        page.figure(figure_png(draw(sheet)), caption)
    if sheet.walks:
        page.heading("the confirming walks")
        rows = [[w.engine, w.result.status, str(len(w.result.impacts.t)), w.feasibility.verdict()]
                for w in sheet.walks]
        page.table(["engine", "status", "impacts", "feasibility"], rows)
        for w in sheet.walks:
            page.figure(figure_png(walk_figure(sheet, w)), f"the confirming walk on the {w.engine} engine")
    return page


__all__ = ["FIGURES", "GaitSheet", "gait_page", "gait_sheet", "joints_figure", "limits_figure",
           "number_rows", "stick_figure", "walk_figure", "zero_dynamics_figure"]
