"""The robot before the walk: a table's geometry, masses, joints and limits, drawn at a posture and tabulated.

::

    from walkctl.io.experiment import load_robot_section
    from walkctl.report.robot_sheet import robot_sheet, robot_figure
    sheet = robot_sheet(load_robot_section("three_link_torso"))
    robot_figure(sheet).savefig("robot.png")

:func:`robot_sheet` collects, for one planar biped and one posture ``q``: each segment's name, joint, parent,
length, mass, centre of mass and inertia; each joint's angle at ``q``, its sign convention and its range; each
motor's peak torque and rate ("not stated" where the table gives none); the total mass, the whole robot's
centre of mass at ``q``, and the swing leg's rotational inertia about the hip (straight, as the table's
segments lie end to end). :func:`robot_figure` draws the robot at ``q`` with those names and numbers;
:func:`sheet_tables` gives the tables of the HTML pages (``walkctl show-robot``, the page of every walk).

Conventions of every table (:mod:`walkctl.robots.biped_table`): a segment at absolute angle ``a`` points along
``(sin a, cos a)`` from its proximal joint, so angles are measured from the vertical, clockwise positive
(forward, in the walking direction +x, is positive for a segment pointing up); a joint's angle is its segment's
absolute angle minus its parent's; q1 is the stance segment's absolute angle (an upright stance leg: 0).
"""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from matplotlib.figure import Figure

from ..numerics import Array
from ..robots.postures import symmetric_posture

if TYPE_CHECKING:
    from ..io.files.walk import WalkData
    from ..robots.planar_biped import PlanarBiped
    from .page import Page

#: the posture drawn when none is given: the start of a symmetric step this many leg lengths long
DEFAULT_STEP = 0.4
#: what a table that gives no value reads as
NOT_STATED = "not stated"


@dataclass(frozen=True)
class RobotSheet:
    """One robot at one posture, as :func:`robot_sheet` collects it (see the module).

    Attributes
    ----------
    name : str
        The robot's name (its block, file or experiment).
    robot : PlanarBiped
    q : ndarray, shape (n,)
        The posture [rad], in the robot's coordinates.
    posture : str
        Where ``q`` comes from (the experiment's initial state, a step's start, given).
    segments : list of dict
        Per segment in table order: ``name``, ``joint``, ``parent`` (or None), ``length`` [m], ``mass`` [kg],
        ``com`` [m from the proximal joint], ``inertia`` [kg m^2 about its centre of mass], ``absolute`` [rad].
    joints : list of dict
        Per coordinate: ``symbol`` (q1, q2, ...), ``name``, ``angle`` [rad], ``convention`` (text), ``range``
        ([lower, upper] rad or None), ``actuated``.
    motors : list of dict
        ``name``, ``drives`` (text), ``torque_limit`` [N m] and ``rate_limit`` [rad/s] (None: not stated).
    total_mass : float
        [kg], the segments and the point masses.
    com : ndarray, shape (2,)
        The whole robot's centre of mass at ``q``, relative to the stance foot [m].
    leg_inertia : float
        The swing leg's rotational inertia about the hip, straight [kg m^2].
    point_masses : list of (str, float)
        (point name, mass [kg]).
    friction : float
    limits_source, source : str
    """

    name: str
    robot: PlanarBiped
    q: Array
    posture: str
    segments: list[dict[str, Any]]
    joints: list[dict[str, Any]]
    motors: list[dict[str, Any]]
    total_mass: float
    com: Array
    leg_inertia: float
    point_masses: list[tuple[str, float]]
    friction: float
    limits_source: str
    source: str


def default_posture(robot: PlanarBiped) -> tuple[Array, str]:
    """The start of a symmetric step of :data:`DEFAULT_STEP` leg lengths, every other joint at 0."""
    length = DEFAULT_STEP * robot.leg_length
    q0, _ = symmetric_posture(robot, length)
    return q0, f"the start of a symmetric step of {length:.3g} m (other joints at 0)"


def leg_inertia_about_hip(robot: PlanarBiped) -> float:
    """The swing leg's rotational inertia about the hip, its segments end to end [kg m^2]:
    sum of I_c + m d^2 over the segments from the hip to the swing foot, and m d^2 of the point masses on them
    (d measured from the hip)."""
    topo = robot.topology
    offset, start = 0.0, {}
    for k in topo.swing_path:
        start[k] = offset
        offset += topo.segments[k].length
    total = sum(topo.segments[k].inertia + topo.segments[k].mass * (start[k] + topo.segments[k].com) ** 2
                for k in topo.swing_path)
    for point, mass in topo.point_masses:
        _, seg, at_tip = topo.points[point]
        if seg in start:
            total += mass * (start[seg] + (topo.segments[seg].length if at_tip else 0.0)) ** 2
    return float(total)


def _convention(robot: PlanarBiped, j: int) -> str:
    seg = next(s for s in robot.topology.segments if s.coordinate == j)
    if seg.parent < 0:
        return f"{seg.name} from the vertical, clockwise positive (0: upright)"
    parent = robot.topology.segments[seg.parent].name
    return f"{seg.name} relative to {parent}, clockwise positive (0: in line with it)"


def robot_sheet(robot: PlanarBiped, q: Array | None = None, *, name: str = "", posture: str = "") -> RobotSheet:
    """Collect the sheet of ``robot`` at ``q`` (default :func:`default_posture`).

    Parameters
    ----------
    robot : PlanarBiped
        A built robot table (:func:`walkctl.io.experiment.load_robot_section`).
    q : array_like, shape (n,), optional
        Joint angles [rad].
    name, posture : str
        The robot's name and where ``q`` comes from, for the titles.

    Returns
    -------
    RobotSheet
    """
    topo = robot.topology
    if q is None:
        q, posture = default_posture(robot)
    q = np.asarray(q, dtype=float)
    absolute = topo.angle_map @ q
    segments = [{"name": s.name, "joint": s.joint, "parent": topo.segments[s.parent].name if s.parent >= 0 else None,
                 "length": s.length, "mass": s.mass, "com": s.com, "inertia": s.inertia,
                 "absolute": float(absolute[k])} for k, s in enumerate(topo.segments)]
    ranges = {s.coordinate: s.range for s in topo.segments}
    joints = [{"symbol": f"q{j + 1}", "name": robot.joint_names[j], "angle": float(q[j]),
               "convention": _convention(robot, j), "range": list(r) if (r := ranges.get(j)) else None,
               "actuated": j in robot.actuated} for j in range(robot.n_dof)]
    motors = []
    for m, motor in enumerate(robot.motor_names):
        row = np.asarray(robot.motor_map[m])
        drives = _combination(row, robot.joint_names)
        tl, rl = float(robot.torque_limit[m]), float(robot.rate_limit[m])
        motors.append({"name": motor, "drives": drives or motor,
                       "torque_limit": tl if math.isfinite(tl) else None,
                       "rate_limit": rl if math.isfinite(rl) else None})
    pms = [(topo.points[i][0], float(mass)) for i, mass in topo.point_masses if mass]
    return RobotSheet(name or "robot", robot, q, posture or "given", segments, joints, motors,
                      float(robot.total_mass), np.asarray(robot.center_of_mass(q), dtype=float),
                      leg_inertia_about_hip(robot), pms, float(robot.friction), topo.limits_source, topo.source)


def _combination(row: Array, names: tuple[str, ...]) -> str:
    """A motor's angle as a combination of joint angles: "hip - torso"."""
    out = ""
    for j, c in enumerate(row):
        if c == 0:
            continue
        size = "" if abs(c) == 1 else f"{abs(c):g} "
        sign = ("-" if c < 0 else "") if not out else (" - " if c < 0 else " + ")
        out += f"{sign}{size}{names[j]}"
    return out


def _limit(value: float | None, unit: str) -> str:
    return NOT_STATED if value is None else f"{value:g} {unit}"


def sheet_tables(sheet: RobotSheet) -> list[tuple[str, list[str], list[list[str]]]]:
    """The sheet as tables: (caption, headers, rows) of the segments, the joints, the motors and the whole robot."""
    seg = [[s["name"], s["joint"], s["parent"] or "ground (stance foot)", f"{s['length']:.4g}", f"{s['mass']:.4g}",
            f"{s['com']:.4g}", f"{s['inertia']:.4g}", f"{s['absolute']:+.4f}"] for s in sheet.segments]
    joints = [[j["symbol"], j["name"], f"{j['angle']:+.4f}", j["convention"],
               NOT_STATED if j["range"] is None else f"[{j['range'][0]:g}, {j['range'][1]:g}]",
               "yes" if j["actuated"] else "no (unactuated)"] for j in sheet.joints]
    motors = [[m["name"], m["drives"], _limit(m["torque_limit"], "N m"), _limit(m["rate_limit"], "rad/s")]
              for m in sheet.motors]
    whole = [["total mass", f"{sheet.total_mass:.4g} kg"],
             ["centre of mass at this posture", f"x = {sheet.com[0]:+.4f} m, y = {sheet.com[1]:.4f} m "
                                                "from the stance foot"],
             ["leg inertia about the hip (straight)", f"{sheet.leg_inertia:.4g} kg m^2"],
             ["point masses", ", ".join(f"{m:g} kg at {p}" for p, m in sheet.point_masses) or "none"],
             ["leg length", f"{sheet.robot.leg_length:.4g} m"],
             ["friction coefficient", f"{sheet.friction:g}"],
             ["posture", sheet.posture],
             ["source of the table", sheet.source or NOT_STATED],
             ["source of the limits", sheet.limits_source or NOT_STATED]]
    return [("segments", ["segment", "joint", "parent", "length [m]", "mass [kg]", "centre of mass [m from joint]",
                          "inertia [kg m^2]", "angle from vertical [rad]"], seg),
            ("joints", ["q", "joint", "angle [rad]", "sign convention", "range [rad]", "actuated"], joints),
            ("actuators", ["motor", "drives", "peak torque", "rate limit"], motors),
            ("the whole robot", [], whole)]


def robot_figure(sheet: RobotSheet, height: float = 6.0) -> Figure:
    """The robot at the sheet's posture: every segment named with its length and mass, each segment's centre of
    mass (a disc, its area by the mass), each joint with its angle, the whole robot's centre of mass, the ground,
    and a scale bar; ``height`` [in] (the width follows the robot's shape)."""
    from .animation import scale_bar_length

    robot = sheet.robot
    pts = np.asarray(robot.joint_positions(sheet.q), dtype=float)
    span = np.ptp(pts, axis=0) + 1.2 * robot.leg_length
    fig = Figure(figsize=(float(np.clip(height * span[0] / span[1] + 1.5, 7.0, 12.0)), height))
    ax = fig.add_subplot(1, 1, 1)
    lines = robot.segment_lines
    heaviest = max(s["mass"] for s in sheet.segments) or 1.0
    swing = set(robot.topology.swing_path)
    for k, (a, b) in enumerate(lines):
        s = sheet.segments[k]
        p, r = pts[a], pts[b]
        color = "tab:red" if k in swing else "tab:blue" if k in robot.topology.stance_path else "0.3"
        ax.plot([p[0], r[0]], [p[1], r[1]], color=color, linewidth=3, solid_capstyle="round", zorder=3)
        c = p + (r - p) * (s["com"] / s["length"] if s["length"] else 0.0)
        ax.scatter([c[0]], [c[1]], s=30 + 170 * s["mass"] / heaviest, facecolor="white", edgecolor=color,
                   linewidth=1.5, zorder=4)
        mid = 0.5 * (p + r)
        normal = np.array([r[1] - p[1], p[0] - r[0]])
        normal = normal / (np.linalg.norm(normal) or 1.0) * 0.05 * robot.leg_length
        if (normal[0] >= 0) != (mid[0] >= float(np.mean(pts[:, 0]))):  # on the outer side of the figure
            normal = -normal
        ax.annotate(f"{s['name']}\n{s['length']:.3g} m, {s['mass']:.3g} kg", mid + normal, fontsize=8, color=color,
                    ha="left" if normal[0] >= 0 else "right", va="center", zorder=6)
    names = list(robot.point_names)
    at: dict[tuple[float, float], list[str]] = {}  # joints at one point (a hip and a torso) share one label
    for j in sheet.joints:
        if j["name"] in names:
            p = pts[names.index(j["name"])]
            at.setdefault((round(float(p[0]), 9), round(float(p[1]), 9)), []).append(
                f"{j['symbol']} = {j['angle']:+.3f}")
    centre = float(np.mean(pts[:, 0]))
    for (x, y), labels in at.items():
        ax.plot([x], [y], "ko", markersize=4, zorder=5)
        right = x > centre
        ax.annotate("\n".join(labels), (x, y), xytext=(8 if right else -8, 0), textcoords="offset points",
                    fontsize=8, ha="left" if right else "right", va="center", zorder=6,
                    bbox={"boxstyle": "round,pad=0.15", "facecolor": "white", "edgecolor": "none", "alpha": 0.8})
    for point, mass in sheet.point_masses:
        p = pts[names.index(point)]
        ax.plot([p[0]], [p[1]], "s", markersize=7, color="0.2", zorder=5)
        ax.annotate(f"{mass:g} kg", (p[0], p[1]), xytext=(0, 9), textcoords="offset points", fontsize=8,
                    ha="center", va="bottom", zorder=6)
    com = sheet.com
    ax.plot([com[0]], [com[1]], marker="P", markersize=11, color="tab:green", linestyle="none", zorder=6,
            label=f"centre of mass ({sheet.total_mass:.3g} kg)")
    x0, x1 = float(pts[:, 0].min()), float(pts[:, 0].max())
    y0, y1 = min(0.0, float(pts[:, 1].min())), float(pts[:, 1].max())
    pad = 0.35 * robot.leg_length
    gx = np.array([x0 - 2 * pad, x1 + 2 * pad])
    ax.plot(gx, -math.tan(robot.slope) * gx, color="0.3", linewidth=1.2, zorder=1)
    ax.set_xlim(x0 - 1.5 * pad, x1 + 1.5 * pad)
    ax.set_ylim(y0 - 0.4 * pad, y1 + 0.6 * pad)
    ax.set_aspect("equal", adjustable="box")
    width = x1 - x0 + 3 * pad
    bar = scale_bar_length(width)
    bx, by = x0 - 1.3 * pad, y0 - 0.25 * pad
    ax.plot([bx, bx + bar], [by, by], color="k", linewidth=3, solid_capstyle="butt")
    ax.text(bx + bar / 2, by + 0.02 * robot.leg_length, f"{bar:g} m", ha="center", va="bottom", fontsize=8)
    ax.set_xlabel("x [m] (walking direction)")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.25)
    ax.legend(loc="upper right", fontsize=8, frameon=False)
    title = (f"{sheet.name}: {sheet.posture}. Angles [rad] from the vertical (q1) or the parent segment, "
             f"clockwise positive; discs: centres of mass (area by mass); squares: point masses")
    ax.set_title("\n".join(textwrap.wrap(title, 75)), fontsize=9)
    fig.tight_layout()
    return fig


def add_robot_section(page: Page, sheet: RobotSheet, heading: str = "The robot") -> None:
    """The sheet on a :class:`walkctl.report.page.Page`: the figure and every table."""
    from .page import figure_png

    page.heading(heading)
    page.figure(figure_png(robot_figure(sheet), dpi=90), f"{sheet.name} at {sheet.posture}")
    page.markup('<div class="grid">')
    for caption, headers, rows in sheet_tables(sheet):
        page.table(headers, rows, caption=caption, cell_classes=("label", "") if not headers else ())
    page.markup("</div>")


def robot_page(sheet: RobotSheet) -> Page:
    """The page of ``walkctl show-robot``: the robot's figure and tables (a :class:`walkctl.report.page.Page`)."""
    from .page import Page

    page = Page(f"{sheet.name}: the robot")
    page.text(f"{len(sheet.segments)} segments, {len(sheet.joints)} joints ({len(sheet.motors)} actuated), "
              f"{sheet.total_mass:.4g} kg; drawn at {sheet.posture}.", "verdict")
    add_robot_section(page, sheet, "Geometry, masses, joints and limits")
    return page


def walk_robot_sheet(data: WalkData) -> RobotSheet | None:
    """The sheet of the robot a result file walked (its simulated plant), at the walk's first sample; None for a
    file whose configuration does not build (an older walkctl's, a plugin not installed here)."""
    from ..exceptions import WalkctlError
    from ..experiment import build_plant, build_robot
    from ..io.experiment import load_experiment

    if not data.config or not np.size(data.q):
        return None
    try:
        loaded = load_experiment(data.config, source=data.attrs.get("source", "result file"))
        plant = build_plant(loaded, build_robot(loaded))
        q = np.asarray(data.q[0], dtype=float)
        if q.shape != (plant.n_dof,):
            return None
        return robot_sheet(cast("PlanarBiped", plant), q, name=f"{data.name or 'the walk'}: the robot",
                           posture="the walk's first sample")
    except (WalkctlError, ValueError, ArithmeticError, AttributeError):
        return None
