"""Report figures of a walk with an observer in the loop (Figs. 6.3-6.6).

* ``estimates``: estimated against true angles and rates (Figs. 6.3 and 6.5);
* ``estimation_errors``: |estimated - true| of the observer's coordinates on a
  log scale, impacts marked (Figs. 6.4a and 6.6a);
* ``laser_triangulation``: the measurement of q1 by the laser beam on the stance leg at the beginning and
  the end of a step of the walk (Figs. 6.1-6.2), when a sensor is a ``laser_triangulation``.

Drawn when the result file has ``/simulation/q_hat`` (any observer but ``none``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable

import numpy as np
from matplotlib.figure import Figure

if TYPE_CHECKING:
    from ..io.files.walk import WalkData

#: the observers' error coordinates, for the legend
ERROR_LABELS = {"reduced": ("xi2 (6.11)", "xi4 (6.16)"), "high_gain": ("eta1", "eta2", "eta3", "eta4")}


def _observer_kind(data: WalkData) -> str:
    sim_obs = data.config.get("observer", {})
    return sim_obs.get("kind", "") if isinstance(sim_obs, dict) else str(sim_obs)


def plot_estimates(data: WalkData) -> Figure:
    """True (solid) and estimated (dashed) joint angles and rates over the walk, one row per joint.

    Every joint has its own axes (angle left, rate right), so a small angle is not flattened by a large one.
    """
    from . import figures as F
    from .titles import walk_title

    t, n = data.t, data.q.shape[1]
    names = list(data.joint_names) + [f"q{i + 1}" for i in range(len(data.joint_names), n)]
    fig = Figure(figsize=(11.0, 1.9 * n + 1.4), layout="constrained")
    axes = np.asarray(fig.subplots(n, 2, sharex=True, squeeze=False))
    clipped = 0
    for i in range(n):
        joint = names[i].replace("_", " ")
        for col, (true, est, sym, unit) in enumerate(((data.q, data.q_hat, f"q_{{{i + 1}}}", "rad"),
                                                      (data.qd, data.qd_hat, rf"\dot q_{{{i + 1}}}", "rad/s"))):
            ax = axes[i, col]
            ax.plot(t, true[:, i], color="C0", lw=1.2, label=f"${sym}$")
            ax.plot(t, est[:, i], color="C1", lw=1.0, ls="--", label=f"${sym}$ estimated")
            for ti in data.impacts["t"]:
                ax.axvline(ti, color="0.8", lw=0.6, zorder=0)
            clipped += F.limit_axis(ax, [(t, true[:, i], "C0"), (t, est[:, i], "C1")], unit=unit)
            ax.legend(fontsize="x-small", ncol=3, loc="upper right", frameon=False)
            ax.grid(alpha=0.3)
            ax.set_ylabel(f"{joint} [{unit}]")
    axes[0, 0].set_title("joint angles")
    axes[0, 1].set_title("joint rates")
    for col in range(2):
        axes[-1, col].set_xlabel("t [s]")
    what = f"true (solid) and estimated (dashed) state, {_observer_kind(data)} observer"
    fig.suptitle(walk_title(data, what) + (f"\n({F.CLIPPED_NOTE})" if clipped else ""))
    return fig


def plot_estimation_errors(data: WalkData) -> Figure:
    """|e_i(t)| on a log scale, with the impacts marked."""
    from .titles import walk_title

    t, err = data.t, np.atleast_2d(data.estimation_error)
    labels = ERROR_LABELS.get(_observer_kind(data), tuple(f"e{i + 1}" for i in range(err.shape[1])))
    fig = Figure(figsize=(11.0, 4.8), layout="constrained")
    ax = fig.subplots()
    for i in range(err.shape[1]):
        e = np.abs(err[:, i])
        if np.any(e > 0):
            ax.semilogy(t, np.where(e > 0, e, np.nan), lw=1.0, label=labels[i] if i < len(labels) else f"e{i + 1}")
    for ti in data.impacts["t"]:
        ax.axvline(ti, color="0.8", lw=0.6, zorder=0)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|estimated - true|")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize="small")
    fig.suptitle(walk_title(data, "estimation errors (impacts: grey lines)"))
    return fig


def _laser(data: WalkData) -> dict[str, Any] | None:
    """The description of the run's laser_triangulation sensor, if it has one."""
    sensors = data.observer.get("sensors", {}) if isinstance(data.observer, dict) else {}
    return next((d for d in sensors.values() if isinstance(d, dict) and d.get("kind") == "laser_triangulation"),
                None)


def laser_spot(q1: float, l: float, alpha: float) -> tuple[float, float]:
    r"""(x of the beam's spot on the ground, beam length l1) for the stance angle q1, foot at the origin.

    With :math:`\tilde q_1 = q_1 + \pi/2` (the leg's angle with the ground) the sensor sits at
    :math:`l(\cos\tilde q_1, \sin\tilde q_1)`; in the triangle foot-sensor-spot the angles are
    :math:`\pi - \tilde q_1` at the foot and :math:`\alpha` at the sensor, so by the sine rule the spot is
    :math:`l\sin\alpha/\sin(\tilde q_1 - \alpha)` behind the foot and
    :math:`l_1 = l\sin\tilde q_1/\sin(\tilde q_1 - \alpha)` (:class:`~walkctl.observers.sensors.LaserTriangulation`).
    """
    qt = q1 + np.pi / 2
    return -l * np.sin(alpha) / np.sin(qt - alpha), l * np.sin(qt) / np.sin(qt - alpha)


def plot_laser_triangulation(data: WalkData) -> Figure:
    """Figs. 6.1-6.2: the beam from the sensor on the stance leg to the ground, at a step's start and end."""
    from ..observers.sensors import LaserTriangulation
    from .titles import walk_title

    laser = _laser(data) or {}
    l, alpha = float(laser.get("leg_length", 1.0)), float(laser.get("mounting_angle", np.pi / 3))
    imp, q = data.impacts, data.q
    if len(imp["t"]) >= 2:  # the first whole step: from the first impact to the second
        ends, which = (float(imp["q_plus"][0][0]), float(imp["q_minus"][1][0])), "step 2"
    else:
        ends, which = (float(q[0, 0]), float(q[-1, 0])), "the walk"
    fig = Figure(figsize=(11.0, 4.8), layout="constrained")
    sensor = LaserTriangulation(l, alpha, bias=0.0, noise_std=0.0, sample_rate=None, seed=0)
    for ax, q1, when in zip(fig.subplots(1, 2), ends, ("beginning", "end")):
        qt = q1 + np.pi / 2
        x_spot, l1 = laser_spot(q1, l, alpha)
        hx, hy = l * np.cos(qt), l * np.sin(qt)
        ax.axhline(0.0, color="0.4", lw=1.0)
        ax.plot([0, hx], [0, hy], color="C0", lw=3, label="stance leg (length l)")
        ax.plot([hx, x_spot], [hy, 0], color="C3", lw=1.4, ls="--", label="laser beam (length l1)")
        ax.plot([hx], [hy], "s", color="C3", ms=7)
        arc = np.linspace(qt, np.pi, 30)  # the angle between the leg and the ground on the beam's side
        ax.plot(0.12 * l * np.cos(arc), 0.12 * l * np.sin(arc), color="C2", lw=1)
        ax.text(-0.2 * l, 0.05 * l, "pi - q~1", color="C2", fontsize="small")
        ax.set_aspect("equal")
        ax.set_ylim(-0.1 * l, 1.25 * l)
        ax.set_xlabel("x [m] (foot of the stance leg at 0)")
        recovered = sensor.to_state(sensor.beam_length(q1))
        ax.set_title(f"{when} of {which}: q1 = {q1:.4f} rad, q~1 = q1 + pi/2 = {qt:.4f} rad\n"
                     f"l1 = {l1:.4f} m; (6.5) gives back q1 = {recovered:.4f} rad", fontsize="small")
        ax.grid(alpha=0.3)
    fig.axes[0].set_ylabel("height [m]")
    fig.axes[0].legend(fontsize="small", loc="upper left")
    fig.suptitle(walk_title(data, f"laser triangulation of q1 (Figs. 6.1-6.2): alpha = {alpha:.4g} rad, l = {l:.4g} m"))
    return fig


def observer_figures(data: WalkData) -> dict[str, Callable[[Any], Figure]]:
    """The observer figures a result file supports."""
    if not np.size(data.q_hat):
        return {}
    figures: dict[str, Callable[[Any], Figure]] = {"estimates": plot_estimates,
                                                   "estimation_errors": plot_estimation_errors}
    if _laser(data) is not None:
        figures["laser_triangulation"] = plot_laser_triangulation
    return figures
