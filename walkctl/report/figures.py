"""Plotting helpers of the walk report: pure functions from arrays to figures.

Every ``plot_*`` function takes plain NumPy arrays (and a few numbers or
strings) and returns a :class:`matplotlib.figure.Figure` built without
:mod:`matplotlib.pyplot`, so no global figure state is created and nothing has
to be closed.  The figures follow the thesis (Anderle 2015):

* :func:`plot_positions_velocities` -- Fig. 5.7, joint positions and velocities
  of the plant against the reference, optionally with the same walk without
  saturation (Figs. 5.2, 5.4, 5.10, 5.12, 5.14),
* :func:`plot_torque` -- Fig. 5.8a, requested and applied hip torque,
  optionally with the torque of the walk without saturation,
* :func:`plot_stick_figures` -- Fig. 5.3b, stick-figure sequence of the walk,
* :func:`plot_summary` -- one page of numbers and small per-step plots.

Coordinates of the Acrobot: the stance foot is at the origin of each step, the
stance leg points from the foot along ``(sin q1, cos q1)`` and the swing leg
from the hip along ``(sin(q1 + q2), cos(q1 + q2))``; both legs have length
``l``.
"""

from __future__ import annotations

import textwrap
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

#: sampling interval of the stick-figure sequence [s] (the thesis uses 0.08 s)
STICK_INTERVAL = 0.08

_PLANT_COLORS = ("tab:blue", "tab:red")
#: colours of the walk without saturation, overlaid thin and dashed
_FREE_COLORS = ("tab:cyan", "tab:purple")
_FREE_STYLE = {"linewidth": 0.9, "linestyle": "--", "zorder": 1}
_IMPACT_STYLE = {"color": "0.6", "linewidth": 0.6, "zorder": 0}


# --------------------------------------------------------------------------- labels


def saturation_label(saturation: Mapping[str, Any] | None) -> str:
    """Describe a saturation for a figure title.

    Parameters
    ----------
    saturation : mapping or None
        The saturation description stored in ``/analysis`` (e.g.
        ``{"kind": "clip", "tau_max": 20.0}``); ``None`` or ``{"kind": "none"}``
        means no saturation.

    Returns
    -------
    str
        E.g. ``"with saturation ±20 N m"`` or ``"without saturation"``.
    """
    if not saturation or saturation.get("kind", "none") == "none":
        return "without saturation"
    if saturation.get("kind") == "clip" and "tau_max" in saturation:
        return f"with saturation ±{float(saturation['tau_max']):g} N m"
    return f"with saturation {saturation.get('kind')}"


def saturation_limit(saturation: Mapping[str, Any] | None) -> float | None:
    """The symmetric torque limit of a ``clip`` saturation, else ``None``."""
    if saturation and saturation.get("kind") == "clip" and "tau_max" in saturation:
        return float(saturation["tau_max"])
    return None


# --------------------------------------------------------------------------- reference


def reference_at(t_ref: np.ndarray, y_ref: np.ndarray, t_query: np.ndarray) -> np.ndarray:
    """Interpolate a one-step reference at the controller's clock.

    Parameters
    ----------
    t_ref : ndarray, shape (N,)
        Increasing reference time over ``[0, T]``.
    y_ref : ndarray, shape (N,) or (N, n)
        Reference values.
    t_query : ndarray, shape (M,)
        Time since the last impact of each plant sample.

    Returns
    -------
    ndarray, shape (M, n)
        Linearly interpolated values; outside ``[0, T]`` the end values are
        held (see :func:`reference_defined` to mask them).
    """
    y = np.asarray(y_ref, dtype=float).reshape(len(t_ref), -1)
    tq = np.asarray(t_query, dtype=float)
    if len(t_ref) == 0:
        return np.full((tq.size, y.shape[1]), np.nan)
    return np.column_stack([np.interp(tq, t_ref, y[:, j]) for j in range(y.shape[1])])


def reference_defined(t_ref: np.ndarray, t_query: np.ndarray) -> np.ndarray:
    """Whether each ``t_query`` lies within the reference's time span ``[0, T]``."""
    tq = np.asarray(t_query, dtype=float)
    if len(t_ref) == 0:
        return np.zeros(tq.shape, dtype=bool)
    return (tq >= t_ref[0]) & (tq <= t_ref[-1] * (1 + 1e-12))


def _true_spans(t: np.ndarray, mask: np.ndarray) -> list[tuple[float, float]]:
    """Time intervals over which ``mask`` is true (consecutive samples)."""
    if t.size == 0 or not mask.any():
        return []
    edges = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return [(float(t[max(a - 1, 0)]), float(t[b])) for a, b in zip(starts, stops)]


# --------------------------------------------------------------------------- time plots


def _mark_impacts(ax: Axes, impact_times: np.ndarray) -> None:
    """Thin vertical lines at the impact times."""
    for ti in np.asarray(impact_times, dtype=float).ravel():
        ax.axvline(ti, **_IMPACT_STYLE)


def _shade(ax: Axes, spans: Sequence[tuple[float, float]]) -> None:
    for a, b in spans:
        ax.axvspan(a, b, color="0.92", zorder=-1, linewidth=0)


def _plot_tracked(ax: Axes, t: np.ndarray, y: np.ndarray, y_ref: np.ndarray, names: Sequence[str],
                  unit: str, main_label: str = "") -> None:
    """Plant (solid) against reference (dotted), one colour per coordinate."""
    suffix = f", {main_label}" if main_label else ""
    for j, name in enumerate(names):
        color = _PLANT_COLORS[j % len(_PLANT_COLORS)]
        ax.plot(t, y[:, j], color=color, linewidth=1.2, label=f"${name}${suffix}")
        ax.plot(t, y_ref[:, j], color=color, linewidth=1.2, linestyle=":", label=f"${name}$ reference")
    ax.set_ylabel(unit)
    ax.grid(True, alpha=0.3)


def _plot_free(ax: Axes, t: np.ndarray, y: np.ndarray, names: Sequence[str], label: str) -> None:
    """The walk without saturation: thin dashed, in its own colours."""
    y = np.asarray(y, dtype=float).reshape(len(t), -1)
    for j, name in enumerate(names[:y.shape[1]]):
        ax.plot(t, y[:, j], color=_FREE_COLORS[j % len(_FREE_COLORS)], **_FREE_STYLE, label=f"${name}$, {label}")


def plot_positions_velocities(t: np.ndarray, q: np.ndarray, qd: np.ndarray, q_ref: np.ndarray,
                              qd_ref: np.ndarray, impact_times: np.ndarray,
                              ref_defined: np.ndarray | None = None, title: str = "",
                              t_free: np.ndarray | None = None, q_free: np.ndarray | None = None,
                              qd_free: np.ndarray | None = None, main_label: str = "",
                              free_label: str = "without saturation") -> Figure:
    """Joint positions and velocities of the plant against the reference (Fig. 5.7).

    Parameters
    ----------
    t : ndarray, shape (M,)
        Global time [s].
    q, qd : ndarray, shape (M, 2)
        Plant joint positions [rad] and velocities [rad/s].
    q_ref, qd_ref : ndarray, shape (M, 2)
        The reference at each sample's time since the last impact.
    impact_times : ndarray, shape (K,)
        Marked by thin vertical lines.
    ref_defined : ndarray of bool, shape (M,), optional
        Where the reference is defined; elsewhere it is not drawn and the
        background is shaded.
    title : str
        Figure title.
    t_free, q_free, qd_free : ndarray, optional
        Time (M',), positions and velocities (M', 2) of the same walk without
        saturation, overlaid thin and dashed (Figs. 5.2, 5.4, 5.10, 5.12, 5.14).
    main_label : str
        Appended to the legend entries of the plant, e.g. ``"with saturation
        ±20 N m"``.
    free_label : str
        Appended to the legend entries of the walk without saturation.

    Returns
    -------
    Figure
    """
    fig = Figure(figsize=(10, 7), layout="constrained")
    ax_q, ax_qd = fig.subplots(2, 1, sharex=True)
    defined = np.ones(len(t), dtype=bool) if ref_defined is None else np.asarray(ref_defined, dtype=bool)
    q_ref = np.where(defined[:, None], q_ref, np.nan)
    qd_ref = np.where(defined[:, None], qd_ref, np.nan)
    spans = _true_spans(np.asarray(t), ~defined)
    for ax, y, y_ref, y_free, names, unit in (
            (ax_q, q, q_ref, q_free, ("q_1", "q_2"), "position [rad]"),
            (ax_qd, qd, qd_ref, qd_free, (r"\dot q_1", r"\dot q_2"), "velocity [rad/s]")):
        _shade(ax, spans)
        _mark_impacts(ax, impact_times)
        _plot_tracked(ax, t, y, y_ref, names, unit, main_label)
        if t_free is not None and y_free is not None and len(t_free):
            _plot_free(ax, np.asarray(t_free), y_free, names, free_label)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", frameon=False)
    ax_q.set_title("joint positions")
    ax_qd.set_title("joint velocities")
    ax_qd.set_xlabel("time [s]")
    if spans:
        ax_qd.text(1.01, 0.0, "grey: time since impact\n> T, reference\nundefined", transform=ax_qd.transAxes,
                   fontsize="x-small", va="bottom", color="0.35")
    if len(t):
        ax_qd.set_xlim(t[0], t[-1])
    fig.suptitle(title)
    return fig


#: the torque axis is clamped when the requested peak exceeds this many times the applied scale
TORQUE_OFF_SCALE = 12.0


def _clamp_torque_axis(ax: Axes, tau: np.ndarray, tau_requested: np.ndarray, tau_max: float | None) -> None:
    """Keep the applied torque readable when the requested torque is orders of magnitude larger."""
    if tau.size == 0:
        return
    scale = max(float(np.nanmax(np.abs(tau))), tau_max or 0.0)
    peak = float(np.nanmax(np.abs(tau_requested))) if tau_requested.size else 0.0
    if scale > 0 and peak > TORQUE_OFF_SCALE * scale:
        ax.set_ylim(-6 * scale, 6 * scale)
        ax.text(0.01, 0.02, f"requested torque off scale (peak |tau| = {peak:.3g} N m)",
                transform=ax.transAxes, fontsize="small", color="tab:orange", va="bottom")


def plot_torque(t: np.ndarray, tau: np.ndarray, tau_requested: np.ndarray, impact_times: np.ndarray,
                tau_max: float | None = None, title: str = "", t_free: np.ndarray | None = None,
                tau_free: np.ndarray | None = None, main_label: str = "",
                free_label: str = "without saturation") -> Figure:
    """Requested and applied hip torque (Fig. 5.8a), optionally with the walk without saturation.

    Parameters
    ----------
    t : ndarray, shape (M,)
        Global time [s].
    tau, tau_requested : ndarray, shape (M,) or (M, 1)
        Applied (after saturation) and requested torque [N m].
    impact_times : ndarray, shape (K,)
        Marked by thin vertical lines.
    tau_max : float, optional
        Symmetric saturation limit, drawn as dashed lines.
    title : str
        Figure title.
    t_free, tau_free : ndarray, optional
        Time (M',) and torque (M',) or (M', 1) of the same walk without
        saturation, overlaid thin and dashed.
    main_label : str
        Appended to the legend entries of the requested and applied torque, e.g. ``"with
        saturation ±20 N m"``.
    free_label : str
        Legend entry of the walk without saturation.

    Returns
    -------
    Figure
    """
    fig = Figure(figsize=(10, 4.5), layout="constrained")
    ax = fig.subplots()
    tau = np.asarray(tau, dtype=float).reshape(len(t), -1)
    tau_requested = np.asarray(tau_requested, dtype=float).reshape(len(t), -1)
    _mark_impacts(ax, impact_times)
    for j in range(tau.shape[1]):
        sub = f"_{j + 1}" if tau.shape[1] > 1 else ""
        ax.plot(t, tau_requested[:, j], color="tab:orange", linewidth=1.0,
                label=rf"requested $\tau{sub}$" + (f", {main_label}" if main_label else ""))
        ax.plot(t, tau[:, j], color="tab:blue", linewidth=1.4,
                label=rf"applied $\tau{sub}$" + (f", {main_label}" if main_label else ""))
    if t_free is not None and tau_free is not None and len(t_free):
        free = np.asarray(tau_free, dtype=float).reshape(len(t_free), -1)
        for j in range(free.shape[1]):
            sub = f"_{j + 1}" if free.shape[1] > 1 else ""
            ax.plot(t_free, free[:, j], color="tab:green", **_FREE_STYLE, label=rf"$\tau{sub}$, {free_label}")
    if tau_max is not None:
        for sign in (1, -1):
            ax.axhline(sign * tau_max, color="k", linestyle="--", linewidth=0.9,
                       label=rf"limit $\pm${tau_max:g} N m" if sign > 0 else None)
    _clamp_torque_axis(ax, tau, tau_requested, tau_max)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("torque [N m]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", frameon=False)
    if len(t):
        ax.set_xlim(t[0], t[-1])
    ax.set_title(title)
    return fig


# --------------------------------------------------------------------------- stick figures


def chain_points(q: np.ndarray, leg_length: float | Sequence[float] = 1.0) -> np.ndarray:
    """Joint positions of the Acrobot or the 4-link, relative to the stance foot.

    Parameters
    ----------
    q : ndarray, shape (M, n)
        Joint angles, n = 2 (q1, q2) or n = 4 (q1, q2, q3, q4 in the order of (2.26)).
    leg_length : float or sequence of n floats
        A leg length ``l`` (Acrobot) or the segment lengths along the chain
        (stance shank, stance thigh, swing thigh, swing shank) [m].

    Returns
    -------
    ndarray, shape (M, n + 1, 2)
        Stance foot, (stance knee,) hip, (swing knee,) swing foot.
    """
    q = np.asarray(q, dtype=float)
    n = q.shape[-1] if q.ndim > 1 else 2
    q = q.reshape(-1, n)
    lengths = np.broadcast_to(np.asarray(leg_length, dtype=float), (n,))
    if n == 2:
        angles = np.column_stack((q[:, 0], q[:, 0] + q[:, 1]))
    elif n == 4:
        a1, a2 = q[:, 0], q[:, 0] + q[:, 2]
        angles = np.column_stack((a1, a2, a2 + q[:, 1], a2 + q[:, 1] + q[:, 3]))
    else:
        raise ValueError(f"stick figures need 2 or 4 joint angles, got {n}")
    steps = lengths * np.stack((np.sin(angles), np.cos(angles)), axis=-1).transpose(2, 0, 1)
    steps = steps.transpose(1, 2, 0)  # (M, n, 2)
    return np.concatenate((np.zeros((len(q), 1, 2)), np.cumsum(steps, axis=1)), axis=1)


def joint_positions(q: np.ndarray, leg_length: float | Sequence[float] = 1.0
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stance foot, hip and swing foot relative to the stance foot, each shape (M, 2).

    See :func:`chain_points` for the arguments.
    """
    pts = chain_points(q, leg_length)
    n = pts.shape[1] - 1
    return pts[:, 0], pts[:, n // 2], pts[:, n]


def step_origins(q_minus: np.ndarray, leg_length: float = 1.0) -> np.ndarray:
    """World position of the stance foot of each step.

    Parameters
    ----------
    q_minus : ndarray, shape (K, 2)
        Joint angles just before each impact.
    leg_length : float
        Leg length ``l`` [m].

    Returns
    -------
    ndarray, shape (K + 1, 2)
        Row ``k`` is the stance-foot position during step ``k``: the sum of the
        swing-foot positions at the impacts before it (row 0 is the origin).
    """
    _, _, swing = joint_positions(q_minus, leg_length)
    return np.vstack((np.zeros((1, 2)), np.cumsum(swing, axis=0)))


def stick_sample_indices(t: np.ndarray, interval: float = STICK_INTERVAL) -> np.ndarray:
    """Indices of the samples closest after every ``interval`` seconds of ``t``."""
    t = np.asarray(t, dtype=float)
    if t.size == 0:
        return np.zeros(0, dtype=int)
    grid = np.arange(t[0], t[-1] + 0.5 * interval, interval)
    return np.unique(np.clip(np.searchsorted(t, grid), 0, t.size - 1))


def _segments(q: np.ndarray, origins: np.ndarray, leg_length: float | Sequence[float]
              ) -> tuple[np.ndarray, np.ndarray]:
    """Stance-leg and swing-leg polylines in world coordinates, shape (M, n/2 + 1, 2) each (knees included)."""
    pts = chain_points(q, leg_length) + np.asarray(origins, dtype=float).reshape(-1, 1, 2)
    half = (pts.shape[1] - 1) // 2
    return pts[:, : half + 1], pts[:, half:]


def _stick_figsize(width: float, height: float, axes_height: float = 4.0,
                   max_axes_width: float = 16.0) -> tuple[float, float]:
    """Figure size [in] for an equal-aspect axes of ``width`` x ``height`` metres."""
    ax_w = axes_height * width / height
    if ax_w > max_axes_width:
        ax_w, axes_height = max_axes_width, max_axes_width * height / width
    return max(ax_w, 5.0) + 1.2, max(axes_height, 1.5) + 1.4


def plot_stick_figures(t: np.ndarray, q: np.ndarray, step: np.ndarray, q_minus: np.ndarray,
                       leg_length: float = 1.0, interval: float = STICK_INTERVAL,
                       t_ref: np.ndarray | None = None, q_ref: np.ndarray | None = None,
                       title: str = "") -> Figure:
    """Stick-figure sequence of the walk (Fig. 5.3b).

    Parameters
    ----------
    t : ndarray, shape (M,)
        Global time [s].
    q : ndarray, shape (M, 2)
        Joint angles [rad].
    step : ndarray of int, shape (M,)
        Step index of each sample (number of impacts before it).
    q_minus : ndarray, shape (K, 2)
        Joint angles just before each impact; they place each step's stance foot.
    leg_length : float
        Leg length ``l`` [m].
    interval : float
        Time between drawn postures [s].
    t_ref, q_ref : ndarray, optional
        The one-step reference; if given its postures over ``[0, T]`` are drawn
        dashed in grey at the first stance foot.
    title : str
        Figure title.

    Returns
    -------
    Figure
    """
    origins = step_origins(q_minus, leg_length)
    idx = stick_sample_indices(t, interval)
    k = np.clip(np.asarray(step, dtype=int)[idx], 0, len(origins) - 1)
    stance, swing = _segments(np.asarray(q)[idx], origins[k], leg_length)

    points = np.vstack([stance.reshape(-1, 2), swing.reshape(-1, 2)]) if idx.size else np.zeros((1, 2))
    xmin, xmax = min(points[:, 0].min(), 0.0) - 0.15, points[:, 0].max() + 0.15
    width = max(xmax - xmin, 0.5)
    ymin = min(points[:, 1].min(), origins[:, 1].min()) - 0.1
    height = max(points[:, 1].max(), float(np.sum(leg_length)) / (1 if np.ndim(leg_length) == 0 else 2)) + 0.2
    fig = Figure(figsize=_stick_figsize(width, height - ymin), layout="constrained")
    ax = fig.subplots()

    ground_x = np.concatenate(([xmin], origins[:, 0], [xmax]))
    ground_y = np.concatenate((origins[:1, 1], origins[:, 1], origins[-1:, 1]))
    ax.plot(ground_x, ground_y, color="0.3", linewidth=1.5, zorder=0)
    ax.fill_between(ground_x, ground_y, ymin, color="0.9", zorder=-1, linewidth=0)

    if t_ref is not None and q_ref is not None and len(t_ref):
        ridx = stick_sample_indices(t_ref, interval)
        r_stance, r_swing = _segments(np.asarray(q_ref)[ridx], np.zeros(2), leg_length)
        ax.add_collection(LineCollection(list(r_stance) + list(r_swing), colors="0.45",
                                         linestyles="--", linewidths=0.8, zorder=1,
                                         label="reference, first step"))

    colors = np.where((k % 2 == 0)[:, None], np.array([[0.12, 0.47, 0.71]]), np.array([[0.84, 0.15, 0.16]]))
    ax.add_collection(LineCollection(list(stance), colors=colors, linewidths=1.2, zorder=2))
    ax.add_collection(LineCollection(list(swing), colors=colors, linewidths=1.2, alpha=0.45, zorder=2))
    if idx.size:
        hips = stance[:, -1, :]
        ax.scatter(hips[:, 0], hips[:, 1], s=6, c=colors, zorder=3)
    ax.plot(origins[:, 0], origins[:, 1], "k^", markersize=5, zorder=4, label="stance foot at each step")

    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, height)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="upper right", fontsize="small")
    ax.set_title(title or f"stick figures every {interval:g} s (stance leg solid, swing leg light; "
                          "colour alternates per step)")
    return fig


# --------------------------------------------------------------------------- summary


def _bar_or_note(ax: Axes, values: np.ndarray, note: str = "no impacts") -> bool:
    """Draw nothing and write ``note`` if ``values`` is empty; return whether data exist."""
    if np.asarray(values).size == 0:
        ax.text(0.5, 0.5, note, ha="center", va="center", transform=ax.transAxes, color="0.4")
        ax.set_xticks([])
        ax.set_yticks([])
        return False
    return True


def _step_axis(ax: Axes, n: int) -> None:
    """Integer ticks for a per-step x axis of ``n`` steps."""
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlim(-0.6, max(n, 1) - 0.4)
    ax.set_xlabel("step")


def _plot_step_durations(ax: Axes, durations: np.ndarray, step_time: float | None) -> None:
    ax.set_title("step durations", fontsize="medium")
    if _bar_or_note(ax, durations):
        ax.bar(np.arange(len(durations)), durations, color="tab:blue")
        if step_time is not None:
            ax.axhline(step_time, color="k", linestyle="--", linewidth=0.9, label=f"reference T = {step_time:g} s")
            ax.legend(fontsize="x-small", loc="lower right")
        ax.set_ylabel("[s]")
        _step_axis(ax, len(durations))


def _plot_error_norms(ax: Axes, after: np.ndarray, before: np.ndarray) -> None:
    ax.set_title(r"tracking error $\|\xi - \xi_{ref}\|$ per step", fontsize="medium")
    if _bar_or_note(ax, after):
        n_after = np.linalg.norm(np.asarray(after).reshape(len(after), -1), axis=1)
        ax.semilogy(np.arange(len(n_after)), n_after, "o-", color="tab:red", label="after impact")
        if np.asarray(before).size:
            n_before = np.linalg.norm(np.asarray(before).reshape(len(before), -1), axis=1)
            ax.semilogy(np.arange(len(n_before)), n_before, "s--", color="tab:green", label="before impact")
        ax.legend(fontsize="x-small")
        _step_axis(ax, len(n_after))
        ax.grid(True, which="both", alpha=0.3)


def peak_per_step(values: np.ndarray, step: np.ndarray) -> np.ndarray:
    """Largest absolute value over the samples of each step.

    Parameters
    ----------
    values : ndarray, shape (M,) or (M, n)
    step : ndarray of int, shape (M,)

    Returns
    -------
    ndarray, shape (max(step) + 1,)
        Zero for a step without samples; empty if there are no samples.
    """
    step = np.asarray(step, dtype=int)
    if step.size == 0:
        return np.zeros(0)
    v = np.abs(np.asarray(values, dtype=float)).reshape(step.size, -1).max(axis=1)
    out = np.zeros(step.max() + 1)
    np.maximum.at(out, step, v)
    return out


def _plot_peak_torque(ax: Axes, tau: np.ndarray, tau_requested: np.ndarray, step: np.ndarray,
                      tau_max: float | None) -> None:
    ax.set_title(r"peak $|\tau|$ per step", fontsize="medium")
    if _bar_or_note(ax, np.asarray(step), "no samples"):
        req, app = peak_per_step(tau_requested, step), peak_per_step(tau, step)
        if not (req.any() or app.any()):
            _bar_or_note(ax, np.zeros(0), "zero torque throughout")
            return
        x = np.arange(len(req))
        ax.bar(x - 0.2, req, width=0.4, color="tab:orange", label="requested")
        ax.bar(x + 0.2, app, width=0.4, color="tab:blue", label="applied")
        if tau_max is not None:
            ax.axhline(tau_max, color="k", linestyle="--", linewidth=0.9)
        if req.max() > 0 and req.max() > 20 * max(app.min(), 1e-12):
            ax.set_yscale("log")
        ax.set_ylabel("[N m]")
        _step_axis(ax, len(req))
        ax.legend(fontsize="x-small")


def plot_summary(lines: Sequence[str], step_durations: np.ndarray, xi_error_after: np.ndarray,
                 xi_error_before: np.ndarray, tau: np.ndarray, tau_requested: np.ndarray, step: np.ndarray,
                 step_time: float | None = None, tau_max: float | None = None, title: str = "") -> Figure:
    """One-page summary: a text block and three small per-step plots.

    Parameters
    ----------
    lines : sequence of str
        Text lines (status, design numbers, provenance, ...), drawn in a
        monospace font on the left.
    step_durations : ndarray, shape (K,)
        Duration of each completed step [s].
    xi_error_after, xi_error_before : ndarray, shape (K, 4)
        ``xi - xi_ref`` right after and right before each impact.
    tau, tau_requested : ndarray, shape (M,) or (M, 1)
        Applied and requested torque [N m].
    step : ndarray of int, shape (M,)
        Step index of each sample.
    step_time : float, optional
        Reference step time T, drawn over the step durations.
    tau_max : float, optional
        Saturation limit, drawn over the peak torques.
    title : str
        Figure title.

    Returns
    -------
    Figure
    """
    fig = Figure(figsize=(11.7, 8.3), layout="constrained")
    left, right = fig.subfigures(1, 2, width_ratios=(1.1, 1.0))
    ax_text = left.subplots()
    ax_text.axis("off")
    # long lines (an installed package's provenance) would squeeze the plots to nothing
    wrapped = [w for line in lines for w in (textwrap.wrap(line, 78, subsequent_indent=" " * 17) or [""])]
    ax_text.text(0.0, 1.0, "\n".join(wrapped), ha="left", va="top", family="monospace", fontsize=9.5,
                 transform=ax_text.transAxes)
    ax_d, ax_e, ax_t = right.subplots(3, 1)
    _plot_step_durations(ax_d, np.asarray(step_durations), step_time)
    _plot_error_norms(ax_e, np.asarray(xi_error_after), np.asarray(xi_error_before))
    _plot_peak_torque(ax_t, tau, tau_requested, step, tau_max)
    fig.suptitle(title)
    return fig
