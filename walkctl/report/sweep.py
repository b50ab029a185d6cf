"""Report of a sweep: heat maps, basin of attraction, Monte Carlo curves, failures and a summary.

::

    from walkctl.report import report_sweep
    paths = report_sweep("results/sweeps/torque_limit_vs_error.h5")

reads a sweep file written by ``walkctl sweep`` (layout in
:mod:`walkctl.studies.sweep_store`) and writes, next to it, whichever of these apply
(each as PNG, and PDF with ``formats``, named ``<stem>_<figure>``):

* ``heatmaps`` and ``basin`` -- a product of exactly two numeric grid or list
  axes: one heat map per metric, and the walked / fell map (the basin of
  attraction when the axes are initial perturbations),
* ``monte_carlo`` -- any axis with a ``distribution``: every metric against
  each sampled parameter, with a binned mean and its 95 % Student-t confidence band,
* ``curves`` -- a single grid or list axis: every metric against the parameter,
* ``failures`` (also ``<stem>_failures.txt``) and ``summary`` -- always: runs
  per status with their most frequent messages, and a text page on the sweep
  with statistics of every metric.

Axis labels carry the units of the swept fields (from the schema, :mod:`walkctl.io.units`) and of
the metrics (from their descriptions).

Runs without a result are drawn in light grey: ``pending`` runs of an
interrupted sweep, and the combinations a shortened sweep (``--limit``) never
wrote.  A metric that is NaN for a run that was made (e.g. every metric of a
run that raised an error) is drawn in a darker grey.

Reading the file and the numbers behind the failure table and the summary are
in :mod:`walkctl.report.sweep_data`; this module draws.
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.colors import BoundaryNorm, ListedColormap, LogNorm, Normalize
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..io.units import description_unit, path_unit, with_unit
from ..numerics.atomic import write_text_atomic
from .run_page import file_page, page_path
from .style import mark_page, style_context
from .sweep_data import (  # noqa: F401 - re-exported: the data helpers belong to the sweep report
    ANNOTATE_MAX_CELLS,
    COMPLETED,
    CONFIDENCE,
    FELL_COLOR,
    MC_BINS,
    MC_MIN_PER_BIN,
    MESSAGE_WIDTH,
    NAN_COLOR,
    PENDING,
    PENDING_COLOR,
    STATUS_COLORS,
    TEXT_WIDTH,
    TOP_MESSAGES,
    WALKED_COLOR,
    Z_95,
    BinnedMean,
    SweepAxis,
    SweepData,
    _count,
    _json,
    _num,
    _status_order,
    _strings,
    _truncate,
    _wrap,
    binned_mean,
    failure_lines,
    failure_rows,
    message_pattern,
    metric_statistics,
    read_sweep,
    summary_lines,
    t_quantile,
)
from .formats import DEFAULT_FORMATS, normalize_formats
from .walk import save_figure


def _cell_edges(values: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[str] | None]:
    """Cell centres, cell edges and tick labels of one heat-map axis.

    Strictly monotonic values are drawn at their value with edges half way
    between neighbours; otherwise at the positions ``0, 1, ...`` labelled with
    the values.
    """
    v = np.asarray(values, dtype=float)
    if v.size == 1:
        d = 0.1 * abs(v[0]) if v[0] != 0 else 0.5
        return v, np.array([v[0] - d, v[0] + d]), None
    dv = np.diff(v)
    if np.all(dv > 0) or np.all(dv < 0):
        mid = 0.5 * (v[1:] + v[:-1])
        return v, np.concatenate(([v[0] - 0.5 * dv[0]], mid, [v[-1] + 0.5 * dv[-1]])), None
    pos = np.arange(v.size, dtype=float)
    return pos, np.arange(v.size + 1) - 0.5, [f"{x:.4g}" for x in v]


#: heat-map axes with at most this many values get a tick at every value
LABEL_EVERY_VALUE = 8


def _set_cell_ticks(ax: Axes, which: str, centres: np.ndarray, labels: list[str] | None) -> None:
    if labels is None:
        if centres.size <= LABEL_EVERY_VALUE:
            getattr(ax, f"set_{which}ticks")(centres, [f"{c:.4g}" for c in centres])
        return
    getattr(ax, f"set_{which}ticks")(centres, labels)


#: integer-valued metrics with at most this many distinct levels get a discrete colour scale
DISCRETE_MAX_LEVELS = 25
#: positive metrics whose largest value exceeds the smallest this many times get a log colour scale
LOG_SCALE_RATIO = 1e3


def _color_scale(finite: np.ndarray, name: str = "") -> tuple[Normalize, np.ndarray | None]:
    """Colour normalisation and colour-bar ticks of one heat map.

    Integer-valued metrics (``steps_walked``, ``walked``) get one colour per
    integer; ``walked`` always spans 0 (fell) to 1 (walked); a constant metric
    gets a range around its value.
    """
    lo: float
    hi: float
    if name == "walked":
        lo, hi = 0, 1
    elif finite.size:
        lo, hi = float(finite.min()), float(finite.max())
    else:
        lo, hi = 0.0, 1.0
    integer = finite.size and np.all(finite == np.round(finite)) and hi - lo + 1 <= DISCRETE_MAX_LEVELS
    if name == "walked" or integer:
        levels = np.arange(int(round(lo)), int(round(hi)) + 1)
        if levels.size == 1:
            levels = np.array([levels[0] - 1, levels[0], levels[0] + 1])
        ticks = levels if levels.size <= 12 else levels[::math.ceil(levels.size / 10)]
        return BoundaryNorm(np.append(levels, levels[-1] + 1) - 0.5, 256), ticks
    if hi == lo:
        lo, hi = lo - 0.5 * max(abs(lo), 1.0), hi + 0.5 * max(abs(hi), 1.0)
    if lo > 0 and hi / lo > LOG_SCALE_RATIO:
        return LogNorm(lo, hi), None
    return Normalize(lo, hi), None


def _text_color(rgba: Sequence[float]) -> str:
    r, g, b = rgba[:3]
    return "k" if 0.299 * r + 0.587 * g + 0.114 * b > 0.5 else "w"


def _panel_title(ax: Axes, name: str, description: str, width: int = 46) -> None:
    desc = "\n".join(textwrap.wrap(description, width)[:2]) if description else ""
    ax.set_title(f"{name}\n{desc}" if desc else name, fontsize="medium")


def _constant_note(name: str, values: np.ndarray) -> str:
    """``name``, with ``(= v in every run)`` if its finite values are several and all equal."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size > 1 and np.ptp(v) <= 1e-12 * max(abs(float(v[0])), 1.0):
        return f"{name}  (= {v[0]:.4g} in every run)"
    return name


def _grid_shape(n: int, max_cols: int = 3) -> tuple[int, int]:
    cols = 1 if n <= 1 else 2 if n <= 4 else max_cols
    return max(1, math.ceil(n / cols)), cols


def _hide_unused(axes: np.ndarray, used: int) -> None:
    for ax in axes.ravel()[used:]:
        ax.set_visible(False)


def _no_data(ax: Axes, text: str) -> None:
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, color="0.35",
            fontsize="medium", bbox={"facecolor": "white", "edgecolor": "0.7", "boxstyle": "round"})


# --------------------------------------------------------------------------- plots


def plot_heatmaps(x: np.ndarray, y: np.ndarray, values: np.ndarray, not_run: np.ndarray, names: Sequence[str],
                  descriptions: Sequence[str] = (), xlabel: str = "", ylabel: str = "", title: str = "") -> Figure:
    """One heat map per metric over a two-axis grid.

    Parameters
    ----------
    x : ndarray, shape (nx,)
        Values of the first axis (horizontal).
    y : ndarray, shape (ny,)
        Values of the second axis (vertical).
    values : ndarray, shape (n_metrics, ny, nx)
        Metric values; NaN cells of runs that were made are drawn in dark grey.
    not_run : ndarray of bool, shape (ny, nx)
        Cells without a run (pending or never written), drawn in light grey.
    names, descriptions : sequence of str
        Metric names (panel titles) and one-line descriptions.
    xlabel, ylabel : str
        Axis labels (the swept config fields).
    title : str
        Figure title.

    Returns
    -------
    Figure
    """
    values = np.asarray(values, dtype=float)
    not_run = np.asarray(not_run, dtype=bool)
    n = max(values.shape[0], 1)
    rows, cols = _grid_shape(n)
    fig = Figure(figsize=(5.6 * cols, 4.6 * rows + 0.9), layout="constrained")
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False))
    cx, ex, lx = _cell_edges(x)
    cy, ey, ly = _cell_edges(y)
    annotate = values.shape[1] * values.shape[2] <= ANNOTATE_MAX_CELLS
    cmap = colormaps["viridis"].with_extremes(bad=NAN_COLOR)
    grey = ListedColormap([PENDING_COLOR])
    for j in range(values.shape[0]):
        ax = axes.ravel()[j]
        v = np.where(not_run, np.nan, values[j])
        finite = v[np.isfinite(v)]
        norm, ticks = _color_scale(finite, names[j] if j < len(names) else "")
        mesh = ax.pcolormesh(ex, ey, np.ma.masked_invalid(v), cmap=cmap, norm=norm, shading="flat")
        if not_run.any():
            ax.pcolormesh(ex, ey, np.ma.masked_where(~not_run, np.zeros_like(v)), cmap=grey, shading="flat")
        fig.colorbar(mesh, ax=ax, shrink=0.9, ticks=ticks)
        if annotate:
            for iy in range(v.shape[0]):
                for ix in range(v.shape[1]):
                    if np.isfinite(v[iy, ix]):
                        ax.text(cx[ix], cy[iy], f"{v[iy, ix]:.3g}", ha="center", va="center", fontsize="small",
                                color=_text_color(cmap(mesh.norm(v[iy, ix]))))
        if not finite.size:
            _no_data(ax, "no finite value")
        _panel_title(ax, _constant_note(names[j] if j < len(names) else f"metric {j}", finite),
                     descriptions[j] if j < len(descriptions) else "")
        _set_cell_ticks(ax, "x", cx, lx)
        _set_cell_ticks(ax, "y", cy, ly)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
    if values.shape[0] == 0:
        _no_data(axes.ravel()[0], "no metrics recorded")
    _hide_unused(axes, values.shape[0] or 1)
    handles = []
    if (np.isnan(values) & ~not_run[None]).any():
        handles.append(Patch(facecolor=NAN_COLOR, label="NaN (run made, metric undefined)"))
    if not_run.any():
        handles.append(Patch(facecolor=PENDING_COLOR, edgecolor="0.6", label="not run (pending)"))
    if handles:
        fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), fontsize="small",
                   frameon=False)
    fig.suptitle(title)
    return fig


#: categories of the basin map
BASIN_NOT_RUN, BASIN_FELL, BASIN_WALKED, BASIN_ERROR = 0, 1, 2, 3
_BASIN_STYLE = {BASIN_NOT_RUN: (PENDING_COLOR, "not run (pending)"), BASIN_FELL: (FELL_COLOR, "fell"),
                BASIN_WALKED: (WALKED_COLOR, "walked all steps"), BASIN_ERROR: (NAN_COLOR, "error (run failed)")}


def plot_basin(x: np.ndarray, y: np.ndarray, outcome: np.ndarray, xlabel: str = "", ylabel: str = "",
               title: str = "") -> Figure:
    """Walked / fell map over a two-axis grid (the basin of attraction for initial perturbations).

    Parameters
    ----------
    x : ndarray, shape (nx,)
        Values of the first axis (horizontal).
    y : ndarray, shape (ny,)
        Values of the second axis (vertical).
    outcome : ndarray of int, shape (ny, nx)
        :data:`BASIN_WALKED`, :data:`BASIN_FELL`, :data:`BASIN_NOT_RUN` or
        :data:`BASIN_ERROR` (a run that raised instead of walking).
    xlabel, ylabel : str
        Axis labels (the swept config fields).
    title : str
        Figure title.

    Returns
    -------
    Figure
    """
    outcome = np.asarray(outcome, dtype=int)
    fig = Figure(figsize=(8.0, 7.0), layout="constrained")
    ax = fig.subplots()
    cx, ex, lx = _cell_edges(x)
    cy, ey, ly = _cell_edges(y)
    colors = [_BASIN_STYLE[k][0] for k in sorted(_BASIN_STYLE)]
    cmap = ListedColormap(colors)
    ax.pcolormesh(ex, ey, outcome, cmap=cmap, norm=BoundaryNorm(np.arange(len(colors) + 1) - 0.5, len(colors)),
                  shading="flat", edgecolors="white" if outcome.size <= 400 else "face", linewidth=0.4)
    _set_cell_ticks(ax, "x", cx, lx)
    _set_cell_ticks(ax, "y", cy, ly)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    present = [k for k in (BASIN_WALKED, BASIN_FELL, BASIN_ERROR, BASIN_NOT_RUN) if (outcome == k).any()]
    shown = sorted({BASIN_WALKED, BASIN_FELL} | set(present), key=[BASIN_WALKED, BASIN_FELL, BASIN_ERROR,
                                                                   BASIN_NOT_RUN].index)
    total = outcome.size
    handles = [Patch(facecolor=_BASIN_STYLE[k][0], edgecolor="0.6",
                     label=f"{_BASIN_STYLE[k][1]} ({int((outcome == k).sum())} of {total})") for k in shown]
    fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), fontsize="small", frameon=False)
    fig.suptitle(title)
    return fig


#: legend entries of the scatter plots
_OUTCOME_HANDLES = {
    "walked": Line2D([], [], marker="o", linestyle="none", color=WALKED_COLOR, label="run walked all steps"),
    "fell": Line2D([], [], marker="x", linestyle="none", color=FELL_COLOR, label="run fell or failed"),
    "nan": Line2D([], [], marker="|", markersize=10, linestyle="none", color=NAN_COLOR,
                  label="run made, metric NaN (e.g. error)"),
}


def _scatter_outcomes(ax: Axes, x: np.ndarray, y: np.ndarray, walked: np.ndarray) -> set[str]:
    """Scatter ``y`` against ``x`` by outcome; runs with a NaN ``y`` are marked along the bottom.

    Returns the outcomes drawn (keys of :data:`_OUTCOME_HANDLES`).
    """
    ok_x = np.isfinite(x)
    w = walked & ok_x & np.isfinite(y)
    f = ~walked & ok_x & np.isfinite(y)
    nan = ok_x & ~np.isfinite(y)
    ax.scatter(x[w], y[w], s=20, color=WALKED_COLOR, alpha=0.7, edgecolors="none", zorder=5)
    ax.scatter(x[f], y[f], s=28, color=FELL_COLOR, marker="x", linewidths=1.2, alpha=0.85, zorder=5)
    if nan.any():
        ax.plot(x[nan], np.full(int(nan.sum()), 0.03), "|", markersize=14, markeredgewidth=1.5, color=NAN_COLOR,
                transform=ax.get_xaxis_transform(), zorder=5)
    finite = y[w | f]
    if finite.size and finite.min() > 0 and finite.max() / finite.min() > LOG_SCALE_RATIO:
        ax.set_yscale("log")
    if ok_x.any() and not (w | f).any():
        lo, hi = float(np.min(x[ok_x])), float(np.max(x[ok_x]))
        pad = 0.05 * (hi - lo) if hi > lo else 0.5 * max(abs(lo), 1.0)
        ax.set_xlim(lo - pad, hi + pad)
        ax.set_yticks([])
    return {k for k, m in (("walked", w), ("fell", f), ("nan", nan)) if m.any()}


def plot_monte_carlo(x: Sequence[np.ndarray], values: np.ndarray, walked: np.ndarray, names: Sequence[str],
                     xlabels: Sequence[str], descriptions: Sequence[str] = (), title: str = "",
                     ylabels: Sequence[str] | None = None) -> Figure:
    """Every metric against each sampled parameter, with a binned mean and its 95 % confidence band.

    The band of a bin of ``n`` runs is ``mean ± t_{0.975, n-1} s / sqrt(n)`` (Student's t, right for the
    small bins of a short study; :func:`~walkctl.report.sweep_data.binned_mean`).

    Parameters
    ----------
    x : sequence of ndarray, shape (N,)
        The sampled values of each Monte Carlo axis, one entry per axis.
    values : ndarray, shape (N, n_metrics)
        Metric values of the runs that were made.
    walked : ndarray of bool, shape (N,)
        Whether each run walked every step (drawn as blue dots, else red crosses).
    names, descriptions : sequence of str
        Metric names and one-line descriptions.
    xlabels : sequence of str
        The sampled config fields (with their units).
    title : str
        Figure title.
    ylabels : sequence of str, optional
        Metric labels with their units (default: the names).

    Returns
    -------
    Figure
        One panel per metric and axis: rows are metrics when there are several
        axes, else the metrics fill a grid.
    """
    values = np.asarray(values, dtype=float).reshape(len(walked), -1)
    n_axes, n_metrics = len(x), values.shape[1]
    panels = [(j, i) for j in range(n_metrics) for i in range(n_axes)]
    if n_axes > 1:
        rows, cols = max(n_metrics, 1), n_axes
    else:
        rows, cols = _grid_shape(max(len(panels), 1))
    fig = Figure(figsize=(5.2 * cols, 3.9 * rows + 0.8), layout="constrained")
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False))
    walked = np.asarray(walked, dtype=bool)
    drawn: set[str] = set()
    binned = False
    for ax, (j, i) in zip(axes.ravel(), panels):
        xi, yj = np.asarray(x[i], dtype=float), values[:, j]
        drawn |= _scatter_outcomes(ax, xi, yj, walked)
        b = binned_mean(xi, yj)
        if b.x.size:
            binned = True
            ax.fill_between(b.x, b.mean - b.half_width, b.mean + b.half_width, color="0.2", alpha=0.18,
                            linewidth=0, zorder=1)
            ax.plot(b.x, b.mean, "-", color="k", linewidth=1.4, marker="o", markersize=3, zorder=4)
        if not np.isfinite(yj).any():
            _no_data(ax, "no finite value")
        _panel_title(ax, _constant_note(names[j] if j < len(names) else f"metric {j}", yj),
                     descriptions[j] if j < len(descriptions) else "", width=52)
        ax.set_xlabel(xlabels[i])
        ax.set_ylabel(ylabels[j] if ylabels is not None and j < len(ylabels) else names[j] if j < len(names)
                      else "")
        ax.grid(True, alpha=0.3)
    if not panels:
        _no_data(axes.ravel()[0], "no metrics recorded")
    _hide_unused(axes, len(panels) or 1)
    handles: list[Artist] = [h for k, h in _OUTCOME_HANDLES.items() if k in drawn]
    if binned:
        handles += [Line2D([], [], color="k", marker="o", markersize=3, label=f"mean in ~{MC_BINS} quantile bins"),
                    Patch(facecolor="0.2", alpha=0.18,
                          label=rf"{100 * CONFIDENCE:g} % confidence band of the bin mean, Student t "
                                r"(mean $\pm$ $t_{0.975,\,n-1}\,s/\sqrt{n}$)")]
    if handles:
        fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), fontsize="small",
                   frameon=False)
    fig.suptitle(title)
    return fig


def plot_curves(x: np.ndarray, values: np.ndarray, walked: np.ndarray, ran: np.ndarray, names: Sequence[str],
                xlabel: str, descriptions: Sequence[str] = (), labels: Sequence[str] | None = None,
                title: str = "", ylabels: Sequence[str] | None = None) -> Figure:
    """Every metric against the parameter of a one-axis sweep.

    Parameters
    ----------
    x : ndarray, shape (N,)
        Parameter of each run (ignored if ``labels`` is given).
    values : ndarray, shape (N, n_metrics)
        Metric values.
    walked, ran : ndarray of bool, shape (N,)
        Whether each run walked every step (blue dot, else red cross), and
        whether it was made at all (pending runs are not drawn).
    names, descriptions : sequence of str
        Metric names and one-line descriptions.
    xlabel : str
        The swept config field.
    labels : sequence of str, optional
        Non-numeric parameter values: the runs are drawn at ``0, 1, ...`` with
        these tick labels.
    title : str
        Figure title.
    ylabels : sequence of str, optional
        Metric labels with their units (default: the names).

    Returns
    -------
    Figure
    """
    ran = np.asarray(ran, dtype=bool)
    walked = np.asarray(walked, dtype=bool)
    values = np.asarray(values, dtype=float).reshape(len(ran), -1)
    xs = np.arange(len(ran), dtype=float) if labels is not None else np.asarray(x, dtype=float)
    order = np.argsort(xs, kind="stable")
    n = values.shape[1]
    rows, cols = _grid_shape(max(n, 1))
    fig = Figure(figsize=(5.2 * cols, 3.9 * rows + 0.8), layout="constrained")
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False))
    drawn: set[str] = set()
    for j in range(n):
        ax = axes.ravel()[j]
        y = np.where(ran, values[:, j], np.nan)
        keep = order[np.isfinite(y[order]) & np.isfinite(xs[order])]
        if labels is None:  # no line between unordered categories
            ax.plot(xs[keep], y[keep], "-", color="0.35", linewidth=1.2, zorder=2)
        drawn |= _scatter_outcomes(ax, np.where(ran, xs, np.nan), y, walked)  # pending runs are not drawn
        if not keep.size:
            _no_data(ax, "no finite value")
        _panel_title(ax, _constant_note(names[j] if j < len(names) else f"metric {j}", y),
                     descriptions[j] if j < len(descriptions) else "", width=52)
        if labels is not None:
            ax.set_xticks(xs, [_truncate(str(s), 14) for s in labels], rotation=30 if len(labels) > 4 else 0)
            ax.set_xlim(-0.5, len(labels) - 0.5)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabels[j] if ylabels is not None and j < len(ylabels) else names[j] if j < len(names)
                      else "")
        ax.grid(True, alpha=0.3)
    if n == 0:
        _no_data(axes.ravel()[0], "no metrics recorded")
    _hide_unused(axes, n or 1)
    handles = [h for k, h in _OUTCOME_HANDLES.items() if k in drawn]
    if not ran.all():
        handles.append(Line2D([], [], linestyle="none", label=f"{int((~ran).sum())} pending run(s) not drawn"))
    if handles:
        fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), fontsize="small",
                   frameon=False)
    fig.suptitle(title)
    return fig


def plot_text_page(lines: Sequence[str], title: str = "",
                   colors: Sequence[str | None] | None = None) -> Figure:
    """A page of monospace text, one line per entry.

    Parameters
    ----------
    lines : sequence of str
    title : str
        Figure title.
    colors : sequence of str or None, optional
        Colour of each line (``None``: black); coloured lines are bold.

    Returns
    -------
    Figure
        Its height grows with the number of lines.
    """
    n = max(len(lines), 1)
    line_h, margin, min_height = 0.19, 1.0, 3.0  # [in]
    height = max(min_height, margin + line_h * n)
    fig = Figure(figsize=(11.0, height), layout="constrained")
    ax = fig.subplots()
    ax.axis("off")
    ax.set_ylim(max(n, (height - margin) / line_h), 0)  # fixed line spacing, text from the top
    ax.set_xlim(0, 1)
    for k, line in enumerate(lines):
        color = colors[k] if colors is not None and k < len(colors) else None
        ax.text(0.0, k + 0.5, line, ha="left", va="center", family="monospace", fontsize=9.5,
                color=color or "k", fontweight="bold" if color else "normal")
    fig.suptitle(title)
    return mark_page(fig)


# --------------------------------------------------------------------------- figures of a sweep


def _title(data: SweepData, what: str) -> str:
    made, n_pending = int(data.ran.sum()), data.counts.get(PENDING, 0)
    note = ""
    if n_pending or data.n_combinations > data.n_runs:
        note = f"\n[incomplete: {made} of {data.n_combinations} runs made]"
    return f"{data.name}: {what}{note}"


def _base_config(data: SweepData) -> dict:
    """The resolved base experiment of the sweep (root attribute ``base_config``), ``{}`` if unreadable."""
    from ..io import yaml_input

    try:
        base = yaml_input.loads(str(data.attrs.get("base_config", "")) or "")
    except Exception:  # noqa: BLE001 - only for units: a label without them is better than no figure
        return {}
    return base if isinstance(base, dict) else {}


def axis_label(data: SweepData, i: int) -> str:
    """The config path of axis ``i`` with its unit from the schema, e.g. ``"saturation.tau_max [N m]"``."""
    path = data.axes[i].path
    return with_unit(path, path_unit(path, _base_config(data)))


def metric_labels(data: SweepData) -> list[str]:
    """Every metric name with the unit of its description, e.g. ``"peak_torque [N m]"``."""
    descriptions = list(data.metric_descriptions) + [""] * len(data.metric_names)
    return [with_unit(n, description_unit(d)) for n, d in zip(data.metric_names, descriptions)]


def grid_cells(data: SweepData, column: np.ndarray) -> np.ndarray:
    """Per-run values of a two-axis product sweep as a grid, shape (len(axis 1), len(axis 0)).

    Run ``i`` sits at axis-0 index ``i // n1`` and axis-1 index ``i % n1``;
    cells of runs that are not in the file are NaN.
    """
    n0, n1 = len(data.axes[0].values), len(data.axes[1].values)
    out = np.full(n0 * n1, np.nan, dtype=float)
    k = min(len(column), n0 * n1)
    out[:k] = np.asarray(column, dtype=float)[:k]
    return out.reshape(n0, n1).T


def _grid_not_run(data: SweepData) -> np.ndarray:
    return grid_cells(data, data.ran.astype(float)) != 1.0


def heatmaps_figure(data: SweepData) -> Figure:
    """One heat map per metric over the two axes of a grid sweep."""
    values = np.array([grid_cells(data, data.metrics[:, j]) for j in range(len(data.metric_names))])
    x, y = data.axes[0].values, data.axes[1].values
    values = values.reshape(len(data.metric_names), len(y), len(x))
    return plot_heatmaps(x, y, values, _grid_not_run(data), data.metric_names, data.metric_descriptions,
                         xlabel=axis_label(data, 0), ylabel=axis_label(data, 1), title=_title(data, "metrics"))


def basin_figure(data: SweepData) -> Figure:
    """Walked / fell map over the two axes of a grid sweep."""
    outcome = np.where(data.walked, BASIN_WALKED, np.where(data.status == "error", BASIN_ERROR, BASIN_FELL))
    outcome = np.where(data.ran, outcome, BASIN_NOT_RUN)
    cells = grid_cells(data, outcome.astype(float))
    cells = np.where(np.isfinite(cells), cells, BASIN_NOT_RUN).astype(int)
    source = "walked metric" if "walked" in data.metric_names else "status completed"
    return plot_basin(data.axes[0].values, data.axes[1].values, cells, xlabel=axis_label(data, 0),
                      ylabel=axis_label(data, 1), title=_title(data, f"walked all steps or fell ({source})"))


def monte_carlo_figure(data: SweepData) -> Figure:
    """Every metric against each Monte Carlo parameter (runs made only)."""
    ran = data.ran
    idx = data.random_axes
    return plot_monte_carlo([data.params[ran, i] for i in idx], data.metrics[ran], data.walked[ran],
                            data.metric_names, [axis_label(data, i) for i in idx], data.metric_descriptions,
                            title=_title(data, f"Monte Carlo, {int(ran.sum())} runs"), ylabels=metric_labels(data))


def curves_figure(data: SweepData) -> Figure:
    """Every metric against the parameter of a one-axis sweep."""
    ax = data.axes[0]
    labels = None
    if not ax.numeric:
        labels = [data.params_json[i][1:-1] if data.params_json[i].startswith("[") else data.params_json[i]
                  for i in range(data.n_runs)]
    return plot_curves(data.params[:, 0], data.metrics, data.walked, data.ran, data.metric_names,
                       axis_label(data, 0), data.metric_descriptions, labels=labels, title=_title(data, "metrics"),
                       ylabels=metric_labels(data))


def _failure_colors(lines: Sequence[str], statuses: Sequence[str]) -> list[str | None]:
    """Colour the header line of each status's messages."""
    out: list[str | None] = []
    for line in lines:
        head = line.split(" (", 1)[0]
        out.append(STATUS_COLORS.get(head, FELL_COLOR) if head in statuses and not line.startswith(" ") else None)
    return out


def failure_table(data: SweepData) -> list[str]:
    """The lines of ``<stem>_failures.txt`` (see :func:`failure_lines`)."""
    return failure_lines(list(data.status), data.message,
                         data.n_combinations if data.n_combinations > data.n_runs else None)


def failures_figure(data: SweepData) -> Figure:
    """The failure table as a text page."""
    lines = failure_table(data)
    return plot_text_page(lines, _title(data, "runs per status and most frequent messages"),
                          _failure_colors(lines, list(data.counts)))


def summary_figure(data: SweepData) -> Figure:
    """One-page summary of a sweep."""
    return plot_text_page(summary_lines(data), _title(data, "summary"))


#: figure suffix -> (applies to the sweep?, function drawing it), in drawing order
FIGURES: dict[str, tuple[Callable[[SweepData], bool], Callable[[SweepData], Figure]]] = {
    "heatmaps": (lambda d: d.is_2d_grid, heatmaps_figure),
    "basin": (lambda d: d.is_2d_grid, basin_figure),
    "monte_carlo": (lambda d: bool(d.random_axes), monte_carlo_figure),
    "curves": (lambda d: d.is_1d_grid, curves_figure),
    "failures": (lambda d: True, failures_figure),
    "summary": (lambda d: True, summary_figure),
}


def report_sweep(path: str | Path, out_dir: Path | None = None, formats: str | Sequence[str] = DEFAULT_FORMATS,
                 style: str | Path | None = None, page: bool = True) -> list[Path]:
    """Draw the figures of a sweep and write each as PNG (and PDF: ``formats``), the failure table as text, and the sweep's
    HTML page (``page``, :mod:`walkctl.report.run_page`).

    Parameters
    ----------
    path : str or Path
        Sweep file written by ``walkctl sweep``.
    out_dir : Path, optional
        Directory for the figures; default: the sweep file's directory.  Files
        are named ``<stem>_<figure>.png`` / ``.pdf``: ``heatmaps`` and
        ``basin`` for a product of two numeric grid or list axes,
        ``monte_carlo`` if an axis has a distribution, ``curves`` for a single
        grid or list axis, and always ``failures`` (with
        ``<stem>_failures.txt``) and ``summary``.
    formats : str or sequence of str
        ``png`` and/or ``pdf`` (default ``png``), or ``both``.
    style : str or Path, optional
        A preset, matplotlib style or style file (:mod:`walkctl.report.style`).
    page : bool
        Also write ``<stem>.html`` (figures embedded, the summary, the configuration).

    Returns
    -------
    list of Path
        The written files in drawing order, PNG before PDF for each figure, the page last.

    Raises
    ------
    ResultFileError
        If the file is missing, unreadable or not a sweep file.
    """
    path = Path(path)
    chosen = normalize_formats(formats)
    with style_context(style):
        data = read_sweep(path)
        out_dir = Path(out_dir) if out_dir is not None else path.parent
        out_dir.mkdir(parents=True, exist_ok=True)
        written: list[Path] = []
        for suffix, (applies, draw) in FIGURES.items():
            if not applies(data):
                continue
            stem = out_dir / f"{path.stem}_{suffix}"
            written += save_figure(draw(data), stem, chosen)
            if suffix == "failures":
                txt = stem.with_name(f"{stem.name}.txt")
                write_text_atomic(txt, "\n".join(failure_table(data)) + "\n")
                written.append(txt)
    if page:
        title = f"{data.name}: sweep, {data.n_runs} runs"
        per_status, messages = failure_rows(list(data.status), list(data.message))
        tables = [("runs per status", ["status", "runs", "share"], per_status),
                  ("most frequent messages per status (numbers replaced by #)", ["status", "runs", "message"],
                   messages)]
        written.append(file_page(path, title, data.attrs, summary_lines(data), written, tables,
                                 text_figures=("failures", "summary")).write(page_path(out_dir, path)))
    return written
