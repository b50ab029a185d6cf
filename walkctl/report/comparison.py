"""Comparison of several walks (thesis Figs. 4.7-4.8).

::

    from walkctl.report import report_comparison
    files = report_comparison(["results/a.h5", "results/b.h5"], Path("results/comparison"))
    print("\\n".join(files.table))

writes ``results/comparison.png``, ``.pdf`` and ``.txt``: the norm of the
tracking error ``xi - xi_ref`` right after each impact, one line per file, and
the steps completed and status of each file; the ``.txt`` file (also
``files.table``) lists the error norms per step and file.  The overlays of the
thesis's Figs. 4.7-4.8 follow: ``comparison_positions`` (every joint angle
q_j(t) of every walk, one panel per joint) and ``comparison_torques`` (the
applied torque of every walk, one panel per actuator).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from ..numerics.atomic import write_text_atomic
from ..simulation.result import count
from . import figures as F
from .poincare_figures import positive
from .style import style_context
from .formats import DEFAULT_FORMATS, normalize_formats
from .walk import WalkData, read_walk, save_figure

#: colour of the status text of a walk that did not complete
_FAILED_COLOR = "tab:red"


@dataclass(frozen=True)
class WalkSummary:
    """What the comparison needs of one result file."""

    label: str
    path: Path
    status: str
    steps_completed: int
    error_norms: np.ndarray
    #: the walk's data (for the overlays of q(t) and tau(t)); ``None`` in a summary made by hand
    data: WalkData | None = None


class ComparisonFiles(list):
    """The files written by :func:`report_comparison` (a ``list`` of ``Path``), with the text table.

    Attributes
    ----------
    table : list of str
        The lines written to ``<out>.txt``.
    walks : list of WalkSummary
        The compared walks, for a table of one's own (:func:`comparison_rows`).
    """

    table: list[str]

    def __init__(self, paths: Sequence[Path], table: Sequence[str], walks: Sequence["WalkSummary"] = ()):
        super().__init__(paths)
        self.table = list(table)
        self.walks = list(walks)


def error_norms(data: WalkData) -> np.ndarray:
    """``||xi - xi_ref||`` right after each impact, shape (K,)."""
    err = np.asarray(data.analysis["xi_error_after_impact"], dtype=float)
    return np.linalg.norm(err.reshape(len(err), -1), axis=1) if err.size else np.zeros(0)


def walk_label(data: WalkData) -> str:
    """``"<experiment name> (<trajectory kind>)"``, with what is known."""
    name = data.name or "?"
    kind = data.design.get("kind")
    return f"{name} ({kind})" if kind else name


def summarize(paths: Sequence[str | Path]) -> list[WalkSummary]:
    """Read the result files; equal labels are told apart by the file name.

    Parameters
    ----------
    paths : sequence of str or Path
        Result files written by ``walkctl simulate`` (or ``walkctl poincare``).

    Returns
    -------
    list of WalkSummary

    Raises
    ------
    ResultFileError
        If a file is missing or unreadable.
    """
    walks = [(Path(p), read_walk(p)) for p in paths]
    labels = [walk_label(d) for _, d in walks]
    out = []
    for (path, data), label in zip(walks, labels):
        if labels.count(label) > 1:
            label = f"{label} [{path.stem}]"
        steps = int(data.attrs.get("steps_completed", len(data.impacts["t"])))
        out.append(WalkSummary(label, path, data.status, steps, error_norms(data), data))
    return out


def comparison_rows(walks: Sequence[WalkSummary]) -> tuple[list[str], list[list[str]]]:
    """The error norms right after each impact as (headers, rows): one row per impact k, one column per walk
    (its label), ``-`` where a walk has no such impact."""
    headers = ["impact k"] + [w.label for w in walks]
    n = max((len(w.error_norms) for w in walks), default=0)
    rows = [[str(k + 1)] + [f"{w.error_norms[k]:.4e}" if k < len(w.error_norms) else "-" for w in walks]
            for k in range(n)]
    return headers, rows


def comparison_table(walks: Sequence[WalkSummary]) -> list[str]:
    """Plain-text table of the error norms right after each impact, one column per file.

    Parameters
    ----------
    walks : sequence of WalkSummary

    Returns
    -------
    list of str
        A legend ``[i] label: status, steps, file`` and then one row per step
        ``k`` (the error right after the k-th impact); ``-`` where a walk has
        no such impact.
    """
    lines = ["tracking error ||xi - xi_ref|| right after impact k", ""]
    for i, w in enumerate(walks, 1):
        lines.append(f"[{i}] {w.label}: {w.status}, {count(w.steps_completed)}, {w.path}")
    lines.append("")
    width = 11
    lines.append("     k" + "".join(f"[{i}]".rjust(width) for i in range(1, len(walks) + 1)))
    n = max((len(w.error_norms) for w in walks), default=0)
    for k in range(n):
        cells = [f"{w.error_norms[k]:.4e}" if k < len(w.error_norms) else "-" for w in walks]
        lines.append(f"{k + 1:6d}" + "".join(c.rjust(width) for c in cells))
    if n == 0:
        lines.append("  (no impacts)")
    return lines


def plot_comparison(labels: Sequence[str], error_norms: Sequence[np.ndarray], steps_completed: Sequence[int],
                    statuses: Sequence[str], title: str = "") -> Figure:
    """Tracking error after each impact of several walks, and their steps completed (Figs. 4.7-4.8).

    Parameters
    ----------
    labels : sequence of str
        One label per walk.
    error_norms : sequence of ndarray, shape (K_i,)
        ``||xi - xi_ref||`` right after each impact of each walk; drawn on a
        log scale against the impact number ``1..K_i`` (non-positive values
        are not drawn).
    steps_completed : sequence of int
        Steps completed by each walk, drawn as horizontal bars.
    statuses : sequence of str
        Status of each walk, written next to its bar; bars of walks that did
        not complete are hatched, their status is written in red.
    title : str
        Figure title.

    Returns
    -------
    Figure
    """
    n = len(labels)
    colors = [colormaps["tab10"](i % 10) for i in range(n)]
    fig = Figure(figsize=(12, 5.5 + 0.22 * n), layout="constrained")
    ax_e, ax_s = fig.subplots(1, 2, width_ratios=(2.4, 1.0))

    drawn = False
    for i, (label, norms, color) in enumerate(zip(labels, error_norms, colors)):
        v = positive(norms)
        drawn |= bool(np.isfinite(v).any())
        suffix = "" if len(v) else " (no impact)"
        ax_e.semilogy(np.arange(1, len(v) + 1), v, "o-", color=color, markersize=3.5, linewidth=1.2,
                      label=f"[{i + 1}] {label}{suffix}")
    if not drawn:
        ax_e.text(0.5, 0.5, "no impacts", ha="center", va="center", transform=ax_e.transAxes, color="0.4")
    ax_e.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax_e.set_xlabel("impact k")
    ax_e.set_ylabel(r"$\|\xi - \xi_{ref}\|$ right after impact k")
    ax_e.set_title("tracking error after each impact", fontsize="medium")
    ax_e.grid(True, which="both", alpha=0.3)
    fig.legend(*ax_e.get_legend_handles_labels(), loc="outside lower center", fontsize="small", frameon=False,
               ncols=1 if n < 4 else 2)

    y = np.arange(n)
    failed = [s != "completed" for s in statuses]
    ax_s.barh(y, steps_completed, color=colors, height=0.6, hatch=["//" if f else "" for f in failed],
              edgecolor="white", linewidth=0)
    top = max(max(steps_completed, default=0), 1)
    for yi, steps, status, bad in zip(y, steps_completed, statuses, failed):
        ax_s.text(steps + 0.02 * top, yi, f"{steps} ({status})", va="center", fontsize="small",
                  color=_FAILED_COLOR if bad else "k", fontweight="bold" if bad else "normal")
    ax_s.set_yticks(y, [f"[{i + 1}]" for i in range(n)])
    for tick, color in zip(ax_s.get_yticklabels(), colors):
        tick.set_color(color)
        tick.set_fontweight("bold")
    ax_s.set_ylim(n - 0.5, -0.5)
    ax_s.set_xlim(0, top * 1.6)
    ax_s.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax_s.set_xlabel("steps completed")
    ax_s.set_title("steps completed (status)", fontsize="medium")
    ax_s.grid(True, axis="x", alpha=0.3)
    fig.suptitle(title or "comparison of walks")
    return fig


#: one walk of an overlay: label, time, values (M, n), coordinate names, impact times, status
_Row = tuple[str, np.ndarray, np.ndarray, Sequence[str], np.ndarray, str]


def _overlay_rows(walks: Sequence[_Row], ylabel: str, unit: str, title: str, what: str) -> Figure:
    """One panel per coordinate (row), every walk overlaid in its colour; the impacts as ticks on the top.

    ``walks`` holds ``(label, t, values (M, n), coordinate names, impact times, status)`` per walk.
    """
    n = max((np.asarray(v).reshape(len(t), -1).shape[1] for _, t, v, _, _, _ in walks if len(t)), default=1)
    colors = [colormaps["tab10"](i % 10) for i in range(len(walks))]
    fig = Figure(figsize=(12, 2.3 * n + 1.6), layout="constrained")
    axes = np.asarray(fig.subplots(n, 1, sharex=True, squeeze=False))[:, 0]
    clipped = 0
    t_end = 0.0
    for j, ax in enumerate(axes):
        series = []
        names: list[str] = []
        for i, ((label, t, values, coords, impacts, status), color) in enumerate(zip(walks, colors)):
            v = np.asarray(values, dtype=float).reshape(len(t), -1)
            if j >= v.shape[1] or not len(t):
                continue
            tag = "" if status == "completed" else f" [{status}]"
            ax.plot(t, v[:, j], color=color, linewidth=1.2, label=f"[{i + 1}] {label}{tag}")
            imp = np.asarray(impacts, dtype=float).ravel()
            if imp.size:  # (an empty unclipped line would collapse the layout)
                ax.plot(imp, np.ones_like(imp), "|", color=color, markersize=6, transform=ax.get_xaxis_transform(),
                        clip_on=False)
            series.append((t, v[:, j], color))
            t_end = max(t_end, float(t[-1]))
            if j < len(coords) and coords[j] not in names:
                names.append(str(coords[j]))
        clipped += F.limit_axis(ax, series, unit=unit)
        joint = " / ".join(x.replace("_", " ") for x in names) or f"{j + 1}"
        ax.set_ylabel(f"{ylabel}{j + 1} ({joint}) [{unit}]" if ylabel else f"{joint} [{unit}]")
        ax.grid(True, alpha=0.3)
        clip = [h for h in ax.lines if h.get_label().startswith("beyond the axis")]
        if clip:
            ax.legend(handles=clip, loc="lower left", fontsize="x-small", frameon=False)
    axes[-1].set_xlabel("time [s]")
    if t_end > 0:
        axes[-1].set_xlim(0.0, t_end)
    handles, labels = [], []
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels and not lab.startswith("beyond the axis"):
                handles.append(h)
                labels.append(lab)
    fig.legend(handles, labels, loc="outside lower center", fontsize="small", frameon=False,
               ncols=1 if len(walks) < 4 else 2)
    note = f"\n({F.CLIPPED_NOTE})" if clipped else ""
    fig.suptitle(f"{title or 'comparison of walks'}: {what} (ticks on top: impacts){note}")
    return fig


def _walk_arrays(w: WalkSummary) -> WalkData:
    if w.data is None:
        raise ValueError(f"{w.path}: the comparison overlays need the walk's data (use summarize())")
    return w.data


def plot_positions_overlay(walks: Sequence[WalkSummary], title: str = "") -> Figure:
    """Fig. 4.7 of the thesis for any walks: every joint angle q_j(t) of every walk, one panel per joint."""
    rows: list[_Row] = []
    for w in walks:
        d = _walk_arrays(w)
        rows.append((w.label, d.t, d.q, d.joint_names, d.impacts["t"], w.status))
    return _overlay_rows(rows, "q", "rad", title, "joint angles")


def plot_torques_overlay(walks: Sequence[WalkSummary], title: str = "") -> Figure:
    """Fig. 4.8 of the thesis for any walks: the applied torque of every walk, one panel per actuator."""
    rows: list[_Row] = []
    for w in walks:
        d = _walk_arrays(w)
        rows.append((w.label, d.t, d.tau, d.actuated_joints, d.impacts["t"], w.status))
    return _overlay_rows(rows, "", "N m", title, "applied torques (after saturation)")


#: figure suffix (after ``<out>_``) -> function drawing it from the walks, written after ``<out>.png``
OVERLAYS = {"positions": plot_positions_overlay, "torques": plot_torques_overlay}


def report_comparison(paths: Sequence[str | Path], out: str | Path, formats: str | Sequence[str] = DEFAULT_FORMATS,
                      style: str | Path | None = None) -> ComparisonFiles:
    """Compare several walks in one figure and a text table.

    Parameters
    ----------
    paths : sequence of str or Path
        Result files written by ``walkctl simulate`` (or ``walkctl poincare``).
    out : str or Path
        Output path without suffix, e.g. ``results/comparison``; writes
        ``<out>.png``, ``<out>.pdf`` (error norms and steps), ``<out>_positions``
        and ``<out>_torques`` (:data:`OVERLAYS`, as PNG, and PDF with ``formats``) and
        ``<out>.txt`` (its directory is created) and
        ``<out>.html``, the comparison's page (:mod:`walkctl.report.comparison_page`).
    formats : str or sequence of str
        ``png`` and/or ``pdf`` (default ``png``), or ``both``.
    style : str or Path, optional
        A preset, matplotlib style or style file (:mod:`walkctl.report.style`).

    Returns
    -------
    ComparisonFiles
        The written files (a list of Path: the figures in the order above,
        PNG before PDF, then the TXT, then the page) with the text table as its ``table``
        attribute.

    Raises
    ------
    ValueError
        If ``paths`` is empty.
    ResultFileError
        If a result file is missing or unreadable.
    """
    if not paths:
        raise ValueError("report_comparison needs at least one result file")
    chosen = normalize_formats(formats)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with style_context(style):
        walks = summarize(paths)
        fig = plot_comparison([w.label for w in walks], [w.error_norms for w in walks],
                              [w.steps_completed for w in walks], [w.status for w in walks])
        written = save_figure(fig, out, chosen)
        for suffix, draw in OVERLAYS.items():
            written += save_figure(draw(walks), out.with_name(f"{out.name}_{suffix}"), chosen)
    table = comparison_table(walks)
    txt = out.with_name(f"{out.name}.txt")
    write_text_atomic(txt, "\n".join(table) + "\n")
    from .comparison_page import comparison_page

    page = comparison_page(walks, out, written, comparison_rows(walks)).write(out.with_name(f"{out.name}.html"))
    return ComparisonFiles([*written, txt, page], table, walks)
