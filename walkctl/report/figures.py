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
* :func:`plot_summary` -- the walk step by step: durations, errors at the impacts, peak torques.

The stick figures draw the points stored in the result file (``points``,
relative to each step's stance foot), so they need no kinematics of their own
and draw every segment of any robot; a long walk shows a few evenly chosen
steps, moved together along the ground with the gaps marked.

Every joint has its own axes.  A panel whose last samples diverge (the end of a
fall, up to 1e7 rad/s) is limited to the bulk of its samples
(:func:`robust_limits`, :func:`limit_axis`): the samples beyond are drawn as
triangles at the edge, counted in the legend, and the title says so.  The
stored data are never changed.
"""

from __future__ import annotations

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
_FREE_STYLE: dict[str, Any] = {"linewidth": 0.9, "linestyle": "--", "zorder": 1}
_IMPACT_STYLE: dict[str, Any] = {"color": "0.6", "linewidth": 0.6, "zorder": 0}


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
    if saturation.get("kind") in ("clip", "actuator") and "tau_max" in saturation:  # actuator: the robot's own
        limit = saturation["tau_max"]
        if isinstance(limit, Mapping):  # per actuator: "±20 N m hip, ±40 N m stance_knee"
            limits = {k: v for k, v in limit.items() if v is not None}  # None: unlimited
            if not limits:
                return "without saturation (the robot states no limit)"
            if len(set(limits.values())) == 1 and len(limits) == len(limit):
                return f"with saturation ±{float(next(iter(limits.values()))):g} N m"
            return "with saturation " + ", ".join(f"±{float(v):g} N m {k}" for k, v in limits.items())
        return f"with saturation ±{float(limit):g} N m"
    return f"with saturation {saturation.get('kind')}"


def saturation_limit(saturation: Mapping[str, Any] | None,
                     actuators: Sequence[str] | None = None) -> float | list[float] | None:
    """The symmetric torque limit of a ``clip`` saturation (a list in actuator order for per-joint limits),
    else ``None``."""
    if saturation and saturation.get("kind") in ("clip", "actuator") and "tau_max" in saturation:
        if "motor_map" in saturation:  # the limits hold for motors that are not the joints: no line per joint
            return None
        limit = saturation["tau_max"]
        if isinstance(limit, dict):
            values = [limit.get(a) for a in (actuators or list(limit))]
            if all(v is None for v in values):  # the robot states no limit
                return None
            return [float("inf") if v is None else float(v) for v in values]
        return float(limit)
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
    return [(float(t[max(int(a) - 1, 0)]), float(t[b])) for a, b in zip(starts, stops)]


# --------------------------------------------------------------------------- time plots


def _mark_impacts(ax: Axes, impact_times: np.ndarray) -> None:
    """Thin vertical lines at the impact times."""
    for ti in np.asarray(impact_times, dtype=float).ravel():
        ax.axvline(ti, **_IMPACT_STYLE)


def _shade(ax: Axes, spans: Sequence[tuple[float, float]]) -> None:
    for a, b in spans:
        ax.axvspan(a, b, color="0.92", zorder=-1, linewidth=0)


# --------------------------------------------------------------------------- robust y-range

#: percentiles of the drawn samples that span the robust y-range of a panel
ROBUST_PERCENTILES = (1.0, 99.0)
#: a panel is limited only when a sample lies farther than this many robust spans beyond the percentiles
ROBUST_CLIP_SPANS = 3.0
#: margin added beyond the percentiles on a limited side [fraction of the robust span]
ROBUST_MARGIN = 0.2
#: marker of the samples beyond a limited axis (drawn at the edge they cross)
_CLIP_STYLE: dict[str, Any] = {"linestyle": "none", "markersize": 3.5, "clip_on": False, "zorder": 6}


def robust_limits(values: Sequence[np.ndarray], extras: Sequence[float] = ()) -> tuple[float, float] | None:
    """A y-range that keeps a panel readable when a few samples diverge (the end of a fall).

    Parameters
    ----------
    values : sequence of ndarray
        Every series drawn on the panel (non-finite values are ignored).
    extras : sequence of float
        Values that must stay visible (e.g. the saturation limits).

    Returns
    -------
    (float, float) or None
        ``None`` when every sample lies within :data:`ROBUST_CLIP_SPANS` robust spans of the
        :data:`ROBUST_PERCENTILES` (matplotlib's own limits are kept); else limits that reach the data on a
        side that does not diverge and stop :data:`ROBUST_MARGIN` spans beyond the percentile on a side that
        does.  The stored data are never changed.
    """
    parts = [np.asarray(v, dtype=float).ravel() for v in values]
    v = np.concatenate(parts) if parts else np.zeros(0)
    v = v[np.isfinite(v)]
    if v.size < 10:
        return None
    lo, hi = (float(x) for x in np.percentile(v, ROBUST_PERCENTILES))
    span = max(hi - lo, 1e-3 * max(abs(lo), abs(hi)), 1e-9)
    vmin, vmax = float(v.min()), float(v.max())
    clip_lo, clip_hi = vmin < lo - ROBUST_CLIP_SPANS * span, vmax > hi + ROBUST_CLIP_SPANS * span
    if not (clip_lo or clip_hi):
        return None
    bottom = lo - ROBUST_MARGIN * span if clip_lo else vmin
    top = hi + ROBUST_MARGIN * span if clip_hi else vmax
    for e in extras:
        if np.isfinite(e) and abs(e) <= ROBUST_CLIP_SPANS * max(abs(bottom), abs(top), span):
            bottom, top = min(bottom, float(e)), max(top, float(e))
    pad = 0.05 * (top - bottom)
    return bottom - (0.0 if clip_lo else pad), top + (0.0 if clip_hi else pad)


def mark_clipped(ax: Axes, series: Sequence[tuple[np.ndarray, np.ndarray, Any]], limits: tuple[float, float],
                 unit: str = "", x_range: tuple[float, float] | None = None) -> int:
    """Draw the samples beyond ``limits`` as triangles at the edge they cross; returns how many there are.

    ``series`` holds ``(t, y, colour)`` of every line on the panel; only samples within ``x_range`` (the
    panel's time axis, default: every sample) count.  The triangles of the first clipped series carry the
    legend label ``"beyond the axis: N samples, |y| up to <peak> <unit>"``.
    """
    bottom, top = limits
    total, peak = 0, 0.0
    drawn = []
    for t, y, color in series:
        t, y = np.asarray(t, dtype=float).ravel(), np.asarray(y, dtype=float).ravel()
        inside = np.ones(t.shape, dtype=bool) if x_range is None else (t >= x_range[0]) & (t <= x_range[1])
        for mask, edge, marker in ((inside & (y > top), top, "^"), (inside & (y < bottom), bottom, "v")):
            k = int(mask.sum())
            if k:
                total += k
                peak = max(peak, float(np.max(np.abs(y[mask]))))
                drawn.append(ax.plot(t[mask], np.full(k, edge), marker=marker, color=color, **_CLIP_STYLE)[0])
    if drawn:
        drawn[0].set_label(f"beyond the axis: {total} sample{'s' if total != 1 else ''}, |y| up to "
                           f"{peak:.3g}{' ' + unit if unit else ''}")
    ax.set_ylim(bottom, top)
    return total


def limit_axis(ax: Axes, series: Sequence[tuple[np.ndarray, np.ndarray, Any]], extras: Sequence[float] = (),
               unit: str = "", x_range: tuple[float, float] | None = None) -> int:
    """Limit a panel to :func:`robust_limits` of its ``(t, y, colour)`` series and mark the samples beyond it.

    Only the samples within ``x_range`` (the panel's time axis; default: all) are considered.  Returns the
    number of samples beyond the axis (0 when the panel keeps matplotlib's limits).
    """
    ys = []
    for t, y, _ in series:
        t, y = np.asarray(t, dtype=float).ravel(), np.asarray(y, dtype=float).ravel()
        ys.append(y if x_range is None else y[(t >= x_range[0]) & (t <= x_range[1])])
    limits = robust_limits(ys, extras)
    if limits is None:
        return 0
    return mark_clipped(ax, series, limits, unit, x_range)


#: appended to the title of a figure with a limited panel
CLIPPED_NOTE = "y-range limited to the bulk of the samples; triangles mark samples beyond it"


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
                              free_label: str = "without saturation",
                              joint_names: Sequence[str] | None = None, reference: bool = True) -> Figure:
    """Joint positions and velocities of the plant against the reference (Fig. 5.7), one row per joint.

    Every joint has its own row (positions left, velocities right).  A panel whose samples diverge at the end
    of a fall is limited to the bulk of its samples (:func:`limit_axis`); the samples beyond are marked and the
    title says so.

    Parameters
    ----------
    t : ndarray, shape (M,)
        Global time [s].
    q, qd : ndarray, shape (M, n)
        Plant joint positions [rad] and velocities [rad/s].
    q_ref, qd_ref : ndarray, shape (M, n)
        The reference at each sample's time since the last impact.
    impact_times : ndarray, shape (K,)
        Marked by thin vertical lines.
    ref_defined : ndarray of bool, shape (M,), optional
        Where the reference is defined; elsewhere it is not drawn and the
        background is shaded.
    title : str
        Figure title.
    t_free, q_free, qd_free : ndarray, optional
        Time (M',), positions and velocities (M', n) of the same walk without
        saturation, overlaid thin and dashed (Figs. 5.2, 5.4, 5.10, 5.12, 5.14).
    main_label, free_label : str
        Appended to the legend entries of the plant and of the walk without saturation.
    joint_names : sequence of str, optional
        Row labels (default q1, q2, ...).
    reference : bool
        Draw the reference (``False`` for a walker without a reference law, e.g. the passive one).

    Returns
    -------
    Figure
    """
    q = np.asarray(q, dtype=float).reshape(len(t), -1)
    qd = np.asarray(qd, dtype=float).reshape(len(t), -1)
    n = q.shape[1]
    names = list(joint_names or [f"q{j + 1}" for j in range(n)])
    fig = Figure(figsize=(12, 1.9 * n + 1.2), layout="constrained")
    axes = np.asarray(fig.subplots(n, 2, sharex=True, squeeze=False))
    defined = np.ones(len(t), dtype=bool) if ref_defined is None else np.asarray(ref_defined, dtype=bool)
    q_ref = np.where(defined[:, None], np.asarray(q_ref, dtype=float).reshape(len(t), -1), np.nan)
    qd_ref = np.where(defined[:, None], np.asarray(qd_ref, dtype=float).reshape(len(t), -1), np.nan)
    spans = _true_spans(np.asarray(t), ~defined) if reference else []
    x_range = (float(t[0]), float(t[-1])) if len(t) else None
    clipped = 0
    for j in range(n):
        label = names[j].replace("_", " ")
        for col, (y, y_ref, y_free, sym, unit) in enumerate((
                (q, q_ref, q_free, f"q_{{{j + 1}}}", "rad"), (qd, qd_ref, qd_free, rf"\dot q_{{{j + 1}}}", "rad/s"))):
            ax = axes[j, col]
            _shade(ax, spans)
            _mark_impacts(ax, impact_times)
            color = _PLANT_COLORS[0]
            series = [(t, y[:, j], color)]
            if reference:
                _plot_tracked(ax, t, y[:, j:j + 1], y_ref[:, j:j + 1], [sym], f"{label} [{unit}]", main_label)
                series.append((t, y_ref[:, j], color))
            else:
                suffix = f", {main_label}" if main_label else ""
                ax.plot(t, y[:, j], color=color, linewidth=1.2, label=f"${sym}${suffix}")
                ax.set_ylabel(f"{label} [{unit}]")
                ax.grid(True, alpha=0.3)
            if t_free is not None and y_free is not None and len(t_free):
                free = np.asarray(y_free, dtype=float).reshape(len(t_free), -1)
                _plot_free(ax, np.asarray(t_free), free[:, j:j + 1], [sym], free_label)
                series.append((np.asarray(t_free), free[:, j], _FREE_COLORS[0]))
            k = limit_axis(ax, series, unit=unit, x_range=x_range)
            clipped += k
            if j == 0:
                ax.legend(loc="upper right", fontsize="x-small", frameon=False)
            elif k:
                ax.legend(handles=[h for h in ax.lines if h.get_label().startswith("beyond the axis")],
                          loc="upper right", fontsize="x-small", frameon=False)
    axes[0, 0].set_title("joint positions")
    axes[0, 1].set_title("joint velocities")
    for col in range(2):
        axes[-1, col].set_xlabel("time [s]")
        if len(t):
            axes[-1, col].set_xlim(t[0], t[-1])
    if spans:
        axes[-1, 1].text(0.99, 0.02, "grey: time since impact > T, reference undefined",
                         transform=axes[-1, 1].transAxes, fontsize="x-small", ha="right", va="bottom", color="0.35")
    fig.suptitle(f"{title}\n({CLIPPED_NOTE})" if clipped and title else title)
    return fig


#: the torque axis is clamped when the requested peak exceeds this many times the applied scale
TORQUE_OFF_SCALE = 12.0


def _clamp_torque_axis(ax: Axes, tau: np.ndarray, tau_requested: np.ndarray, tau_max: float | None
                       ) -> tuple[float, float] | None:
    """Keep the applied torque readable when the requested torque is orders of magnitude larger.

    Returns the limits it chose (``None``: the requested torque is on the scale of the applied one).
    """
    finite = tau[np.isfinite(tau)]
    if finite.size == 0:
        return None
    bulk = robust_limits([finite])  # a fall's last samples do not set the scale
    scale = max(float(np.max(np.abs(bulk))) if bulk is not None else float(np.max(np.abs(finite))), tau_max or 0.0)
    req = tau_requested[np.isfinite(tau_requested)]
    peak = float(np.max(np.abs(req))) if req.size else 0.0
    if scale > 0 and peak > TORQUE_OFF_SCALE * scale:
        ax.text(0.01, 0.02, f"requested torque off scale (peak |tau| = {peak:.3g} N m)",
                transform=ax.transAxes, fontsize="small", color="tab:orange", va="bottom")
        return -6 * scale, 6 * scale
    return None


def plot_torque(t: np.ndarray, tau: np.ndarray, tau_requested: np.ndarray, impact_times: np.ndarray,
                tau_max: float | Sequence[float] | None = None, title: str = "", t_free: np.ndarray | None = None,
                tau_free: np.ndarray | None = None, main_label: str = "",
                free_label: str = "without saturation", actuator_names: Sequence[str] | None = None) -> Figure:
    """Requested and applied torque (Fig. 5.8a), one panel per actuator, optionally with the walk without saturation.

    Parameters
    ----------
    t : ndarray, shape (M,)
        Global time [s].
    tau, tau_requested : ndarray, shape (M,) or (M, m)
        Applied (after saturation) and requested torque [N m].
    impact_times : ndarray, shape (K,)
        Marked by thin vertical lines.
    tau_max : float or sequence of m floats, optional
        Symmetric saturation limit(s), drawn as dashed lines.
    title : str
        Figure title.
    t_free, tau_free : ndarray, optional
        Time (M',) and torque (M', m) of the same walk without saturation, overlaid thin and dashed.
    main_label, free_label : str
        Appended to the legend entries.
    actuator_names : sequence of str, optional
        The joint each actuator drives (panel labels).

    Returns
    -------
    Figure
    """
    tau = np.asarray(tau, dtype=float).reshape(len(t), -1)
    tau_requested = np.asarray(tau_requested, dtype=float).reshape(len(t), -1)
    m = max(tau.shape[1], 1)
    names = list(actuator_names or ([f"actuator {j + 1}" for j in range(m)] if m > 1 else ["hip"]))
    limits = (list(np.broadcast_to(np.asarray(tau_max, dtype=float), (m,))) if tau_max is not None else [None] * m)
    fig = Figure(figsize=(10, 2.6 * m + 1.4), layout="constrained")
    axes = np.asarray(fig.subplots(m, 1, sharex=True, squeeze=False))[:, 0]
    free = (np.asarray(tau_free, dtype=float).reshape(len(t_free), -1)
            if t_free is not None and tau_free is not None and len(t_free) else None)
    suffix = f", {main_label}" if main_label else ""
    x_range = (float(t[0]), float(t[-1])) if len(t) else None
    clipped = 0
    for j, ax in enumerate(axes):
        _mark_impacts(ax, impact_times)
        series: list[tuple[np.ndarray, np.ndarray, Any]] = []
        if j < tau.shape[1]:
            # the requested torque dashed, drawn over the applied one, so that neither hides the other
            ax.plot(t, tau[:, j], color="tab:blue", linewidth=1.4, zorder=2, label="applied" + suffix)
            ax.plot(t, tau_requested[:, j], color="tab:orange", linewidth=1.1, linestyle=(0, (4, 2)), zorder=3,
                    label="requested" + suffix)
            series += [(t, tau_requested[:, j], "tab:orange"), (t, tau[:, j], "tab:blue")]
        if free is not None and j < free.shape[1]:
            ax.plot(t_free, free[:, j], color="tab:green", **_FREE_STYLE, label=free_label)
            series.append((np.asarray(t_free), free[:, j], "tab:green"))
        lim = limits[j]
        finite_lim = float(lim) if lim is not None and np.isfinite(lim) else None
        if finite_lim is not None:
            for sign in (1, -1):
                ax.axhline(sign * finite_lim, color="k", linestyle="--", linewidth=0.9,
                           label=rf"limit $\pm${finite_lim:g} N m" if sign > 0 else None)
        window = None
        if j < tau.shape[1]:
            window = _clamp_torque_axis(ax, tau[:, j], tau_requested[:, j], finite_lim)
        if window is not None:
            clipped += mark_clipped(ax, series, window, "N m", x_range)
        else:
            clipped += limit_axis(ax, series, () if finite_lim is None else (-finite_lim, finite_lim), "N m", x_range)
        ax.set_ylabel(f"{names[j].replace('_', ' ')} [N m]")
        ax.grid(True, alpha=0.3)
    # one legend above the panels, in rows of three (the plots keep the width; every panel has the same lines)
    entries: dict[str, Any] = {}  # every panel's entries once (a panel's own: its samples beyond the axis)
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            entries.setdefault(label, handle)
    handles, labels = list(entries.values()), list(entries)
    if handles:
        fig.legend(handles, labels, loc="outside upper center", ncols=min(len(handles), 3), fontsize="small",
                   frameon=False)
    axes[-1].set_xlabel("time [s]")
    if len(t):
        axes[-1].set_xlim(t[0], t[-1])
    if clipped and title:
        axes[0].set_title(f"{title}\n({CLIPPED_NOTE})")
        w, h = fig.get_size_inches()
        fig.set_size_inches(w, h + 0.3)  # room for the third title line
    else:
        axes[0].set_title(title)
    return fig


# --------------------------------------------------------------------------- stick figures


def step_origins(points_at_impacts: np.ndarray, swing_foot: int) -> np.ndarray:
    """World position of the stance foot of each step.

    Parameters
    ----------
    points_at_impacts : ndarray, shape (K, P, 2)
        The robot's points just before each impact, relative to that step's stance foot.
    swing_foot : int
        Index of the swing foot among the points.

    Returns
    -------
    ndarray, shape (K + 1, 2)
        Row ``k`` is the stance-foot position during step ``k``: the sum of the
        swing-foot positions at the impacts before it (row 0 is the origin).
    """
    swing = np.asarray(points_at_impacts, dtype=float).reshape(-1, np.shape(points_at_impacts)[-2] if
                                                                 np.size(points_at_impacts) else 1, 2)
    feet = swing[:, swing_foot] if swing.size else np.zeros((0, 2))
    return np.vstack((np.zeros((1, 2)), np.cumsum(feet, axis=0)))


def stick_sample_indices(t: np.ndarray, interval: float = STICK_INTERVAL) -> np.ndarray:
    """Indices of the samples closest after every ``interval`` seconds of ``t``."""
    t = np.asarray(t, dtype=float)
    if t.size == 0:
        return np.zeros(0, dtype=int)
    grid = np.arange(t[0], t[-1] + 0.5 * interval, interval)
    return np.unique(np.clip(np.searchsorted(t, grid), 0, t.size - 1))


def _stick_figsize(width: float, height: float, axes_height: float = 4.0,
                   max_axes_width: float = 16.0) -> tuple[float, float]:
    """Figure size [in] for an equal-aspect axes of ``width`` x ``height`` metres."""
    ax_w = axes_height * width / height
    if ax_w > max_axes_width:
        ax_w, axes_height = max_axes_width, max_axes_width * height / width
    return max(ax_w, 5.0) + 1.2, max(axes_height, 1.5) + 1.4


def world_points(points: np.ndarray, step: np.ndarray, swing_foot: int) -> tuple[np.ndarray, np.ndarray]:
    """The stored points of every sample in world coordinates, and the stance-foot position of every step.

    Parameters
    ----------
    points : ndarray, shape (M, P, 2)
        The robot's points per sample, relative to that step's stance foot.
    step : ndarray of int, shape (M,)
        Step index of each sample.
    swing_foot : int
        Index of the swing foot among the points.

    Returns
    -------
    world : ndarray, shape (M, P, 2)
    origins : ndarray, shape (max(step) + 1, 2)
        See :func:`step_origins`.
    """
    pts = np.asarray(points, dtype=float)
    step = np.asarray(step, dtype=int)
    n_steps = int(step.max()) + 1 if step.size else 1
    last = [int(np.flatnonzero(step == k)[-1]) for k in range(n_steps - 1) if np.any(step == k)]
    origins = step_origins(pts[last] if last else np.zeros((0,) + pts.shape[1:]), swing_foot)
    if len(origins) < n_steps:  # a step without samples: it starts where the last one did
        origins = np.vstack((origins, np.repeat(origins[-1:], n_steps - len(origins), axis=0)))
    k = np.clip(step, 0, len(origins) - 1)
    return (pts + origins[k][:, None, :] if step.size else pts.reshape((0,) + pts.shape[1:])), origins


def chosen_steps(n_steps: int, at_most: int) -> np.ndarray:
    """``at_most`` step indices evenly spread over ``0 .. n_steps - 1``, the first and the last included."""
    if n_steps <= at_most:
        return np.arange(n_steps)
    return np.unique(np.round(np.linspace(0, n_steps - 1, max(at_most, 2))).astype(int))


def _compacted_shift(x_lo: np.ndarray, x_hi: np.ndarray, drawn: np.ndarray, gap: float, slope: float
                     ) -> tuple[np.ndarray, list[tuple[float, int]]]:
    """Shift of every drawn step that closes the ground left by the steps not drawn, and the gap markers.

    ``x_lo``, ``x_hi`` are the horizontal extent of the drawn postures of each step (world coordinates).  A
    step that does not follow the previous drawn one is moved back along the slope until its postures start
    ``gap`` metres after those of the previous drawn step.  Returns the shift per step and, per gap, the
    ``x`` of its marker (shifted) and the number of steps left out.
    """
    shift = np.zeros((len(x_lo), 2))
    gaps: list[tuple[float, int]] = []
    dx = 0.0
    prev = None
    for s in drawn:
        if prev is not None and s != prev + 1:
            end = x_hi[prev] + dx
            dx = end + gap - x_lo[s]
            gaps.append((end + 0.5 * gap, int(s - prev - 1)))
        shift[s] = (dx, -np.tan(slope) * dx)
        prev = s
    return shift, gaps


def plot_stick_figures(t: np.ndarray, points: np.ndarray, step: np.ndarray, segments: Sequence[Sequence[int]],
                       swing_segments: Sequence[bool], swing_foot: int, hip: int, interval: float = STICK_INTERVAL,
                       t_ref: np.ndarray | None = None, ref_points: np.ndarray | None = None,
                       slope: float = 0.0, title: str = "", steps: Sequence[int] | None = None,
                       gap: float = 0.3) -> Figure:
    """Stick-figure sequence of the walk (Fig. 5.3b), every segment of any robot.

    Parameters
    ----------
    t : ndarray, shape (M,)
        Global time [s].
    points : ndarray, shape (M, P, 2)
        The robot's named points per sample, relative to the step's stance foot (stored in the result file).
    step : ndarray of int, shape (M,)
        Step index of each sample (number of impacts before it).
    segments : sequence of (int, int)
        Each segment as (proximal point, distal point).
    swing_segments : sequence of bool
        Which segments belong to the swing leg (drawn light).
    swing_foot, hip : int
        Point indices of the swing foot and the hip.
    interval : float
        Time between drawn postures [s].
    t_ref, ref_points : ndarray, optional
        The one-step reference; its postures are drawn dashed in grey at the first stance foot.
    slope : float
        Ground slope [rad], positive downhill.
    title : str
        Figure title.
    steps : sequence of int, optional
        Only these steps (default: every step).  Steps that are not drawn are left out of the ground: the
        drawn ones are moved together along the slope, ``gap`` metres apart, the gap marked with the number
        of steps left out, and every group of drawn steps is labelled with its first step.
    gap : float
        Ground left between drawn steps that do not follow each other [m].

    Returns
    -------
    Figure
    """
    pts = np.asarray(points, dtype=float)
    step = np.asarray(step, dtype=int)
    world_all, origins = world_points(pts, step, swing_foot)
    n_steps = len(origins)
    drawn = np.arange(n_steps) if steps is None else np.unique(np.clip(np.asarray(steps, dtype=int), 0,
                                                                      n_steps - 1))
    idx = stick_sample_indices(t, interval)
    idx = idx[np.isin(step[idx], drawn)] if idx.size else idx
    k = np.clip(step[idx], 0, n_steps - 1) if idx.size else np.zeros(0, dtype=int)
    x_lo, x_hi = origins[:, 0].copy(), origins[:, 0].copy()
    for s in drawn:
        xs = world_all[idx[k == s]][..., 0]
        if xs.size:
            x_lo[s], x_hi[s] = xs.min(), xs.max()
    shift, gaps = _compacted_shift(x_lo, x_hi, drawn, gap, slope)
    world = world_all[idx] + shift[k][:, None, :] if idx.size else np.zeros((0,) + pts.shape[1:])
    feet = origins[drawn] + shift[drawn]
    seg = np.asarray(segments, dtype=int).reshape(-1, 2)
    swing_mask = np.asarray(swing_segments, dtype=bool)
    lines_st = [world[i][seg[s]] for i in range(len(idx)) for s in range(len(seg)) if not swing_mask[s]]
    lines_sw = [world[i][seg[s]] for i in range(len(idx)) for s in range(len(seg)) if swing_mask[s]]
    per = int((~swing_mask).sum())
    cols = np.where((k % 2 == 0)[:, None], np.array([[0.12, 0.47, 0.71]]), np.array([[0.84, 0.15, 0.16]]))

    allp = world.reshape(-1, 2) if world.size else np.zeros((1, 2))
    xmin, xmax = min(allp[:, 0].min(), 0.0) - 0.15, allp[:, 0].max() + 0.15
    width = max(xmax - xmin, 0.5)
    ymin = min(allp[:, 1].min(), feet[:, 1].min()) - 0.1
    height = allp[:, 1].max() + 0.2 + (0.12 if len(drawn) < n_steps else 0.0)
    fig = Figure(figsize=_stick_figsize(width, height - ymin), layout="constrained")
    ax = fig.subplots()
    gx = np.array([xmin, xmax])
    ax.plot(gx, -np.tan(slope) * gx, color="0.3", linewidth=1.5, zorder=0)
    ax.fill_between(gx, -np.tan(slope) * gx, ymin, color="0.9", zorder=-1, linewidth=0)
    if t_ref is not None and ref_points is not None and len(t_ref) and 0 in drawn:
        ridx = stick_sample_indices(t_ref, interval)
        rp = np.asarray(ref_points, dtype=float)[ridx]
        ax.add_collection(LineCollection([r[seg[s]] for r in rp for s in range(len(seg))], colors="0.45",
                                         linestyles="--", linewidths=0.8, zorder=1, label="reference, first step"))
    if idx.size:
        ax.add_collection(LineCollection(lines_st, colors=np.repeat(cols, per, axis=0), linewidths=1.2, zorder=2))
        ax.add_collection(LineCollection(lines_sw, colors=np.repeat(cols, len(seg) - per, axis=0), linewidths=1.2,
                                         alpha=0.45, zorder=2))
        ax.scatter(world[:, hip, 0], world[:, hip, 1], s=6, c=cols, zorder=3)
    ax.plot(feet[:, 0], feet[:, 1], "k^", markersize=5, zorder=4, label="stance foot at each step")
    if gaps:
        top = allp[:, 1].max() + 0.08
        for x_gap, left_out in gaps:
            y_gap = -np.tan(slope) * x_gap
            ax.plot(x_gap, y_gap, marker="$\\approx$", color="0.2", markersize=11, linestyle="none", zorder=5)
            ax.text(x_gap, y_gap - 0.035, f"{left_out}\nsteps", ha="center", va="top", fontsize="x-small",
                    color="0.25")
        firsts = [s for i, s in enumerate(drawn) if i == 0 or s != drawn[i - 1] + 1]
        for s in firsts:
            ax.text(origins[s, 0] + shift[s, 0], top, f"step {s + 1}", ha="left", va="bottom", fontsize="x-small",
                    color="0.2")
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, height)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]" + (" (the steps not drawn are left out)" if gaps else ""))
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


def step_numbers(n: int) -> np.ndarray:
    """The steps 1 .. n: steps are counted from 1 in every text and on every axis (stored indices stay 0-based)."""
    return np.arange(1, n + 1)


def _step_axis(ax: Axes, n: int) -> None:
    """Integer ticks for a per-step x axis of steps 1 .. n (at least one tick, the last step among them)."""
    ax.xaxis.set_major_locator(MaxNLocator(integer=True, min_n_ticks=1))
    ax.set_xlim(0.4, max(n, 1) + 0.6)
    if n <= 12:
        ax.set_xticks(step_numbers(max(n, 1)))
    ax.set_xlabel("step")


def _plot_step_durations(ax: Axes, durations: np.ndarray, step_time: float | None) -> None:
    ax.set_title("step durations", fontsize="medium")
    if _bar_or_note(ax, durations):
        ax.bar(step_numbers(len(durations)), durations, color="tab:blue")
        if step_time is not None:
            ax.axhline(step_time, color="k", linestyle="--", linewidth=0.9, label=f"reference T = {step_time:g} s")
            ax.legend(fontsize="x-small", loc="lower right")
        ax.set_ylabel("[s]")
        _step_axis(ax, len(durations))


def _plot_error_norms(ax: Axes, after: np.ndarray, before: np.ndarray, symbol: str = r"\xi - \xi_{ref}") -> None:
    ax.set_title(rf"tracking error $\|{symbol}\|$ per step", fontsize="medium")
    if _bar_or_note(ax, after):
        n_after = np.linalg.norm(np.asarray(after).reshape(len(after), -1), axis=1)
        ax.semilogy(step_numbers(len(n_after)), n_after, "o-", color="tab:red", label="after impact")
        if np.asarray(before).size:
            n_before = np.linalg.norm(np.asarray(before).reshape(len(before), -1), axis=1)
            ax.semilogy(step_numbers(len(n_before)), n_before, "s--", color="tab:green", label="before impact")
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
                      tau_max: float | Sequence[float] | None) -> None:
    ax.set_title(r"peak $|\tau|$ per step", fontsize="medium")
    if _bar_or_note(ax, np.asarray(step), "no samples"):
        req, app = peak_per_step(tau_requested, step), peak_per_step(tau, step)
        if not (req.any() or app.any()):
            _bar_or_note(ax, np.zeros(0), "zero torque throughout")
            return
        x = step_numbers(len(req))
        ax.bar(x - 0.2, req, width=0.4, color="tab:orange", label="requested")
        ax.bar(x + 0.2, app, width=0.4, color="tab:blue", label="applied")
        # one line per distinct limit (per-joint limits; an actuator left out of them is unlimited)
        for limit in np.unique(np.asarray(tau_max if tau_max is not None else [], dtype=float)):
            if np.isfinite(limit):
                ax.axhline(float(limit), color="k", linestyle="--", linewidth=0.9)
        if req.max() > 0 and req.max() > 20 * max(app.min(), 1e-12):
            ax.set_yscale("log")
        ax.set_ylabel("[N m]")
        _step_axis(ax, len(req))
        ax.legend(fontsize="x-small")


def plot_summary(step_durations: np.ndarray, xi_error_after: np.ndarray, xi_error_before: np.ndarray,
                 tau: np.ndarray, tau_requested: np.ndarray, step: np.ndarray, step_time: float | None = None,
                 tau_max: float | Sequence[float] | None = None, title: str = "",
                 error_symbol: str = r"\xi - \xi_{ref}") -> Figure:
    """The walk step by step: each step's duration, its errors after and before the impact, and its peak torques,
    side by side (the numbers themselves are the page's tables, not an image of text).

    Parameters
    ----------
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
    tau_max : float or sequence of floats, optional
        Saturation limit (or per-actuator limits), drawn over the peak torques.
    title : str
        Figure title.

    Returns
    -------
    Figure
    """
    fig = Figure(figsize=(13.0, 3.9), layout="constrained")
    ax_d, ax_e, ax_t = fig.subplots(1, 3)
    _plot_step_durations(ax_d, np.asarray(step_durations), step_time)
    _plot_error_norms(ax_e, np.asarray(xi_error_after), np.asarray(xi_error_before), error_symbol)
    _plot_peak_torque(ax_t, tau, tau_requested, step, tau_max)
    fig.suptitle(title)
    return fig
