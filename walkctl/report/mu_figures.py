"""Plotting helpers for the functions mu(t) of the error dynamics: pure functions from arrays to figures.

Like :mod:`walkctl.report.figures`, every ``plot_*`` function takes NumPy
arrays and returns a :class:`matplotlib.figure.Figure` built without
:mod:`matplotlib.pyplot`.  ``mu = (mu1, mu2, mu3)`` are the functions
(5.5)-(5.7) of the thesis (Anderle 2015) over one reference step ``[0, T]``:

* :func:`plot_mu_polytopes` -- Fig. 5.1, the curve mu(t) in 3-D inside its
  bounding box (a) and inside the convex hull of its samples, the prism (b),
* :func:`plot_mu` -- Figs. 5.6 and 5.16-5.17, mu1, mu2, mu3 against time, and
  ``mu_bar2 = mu2 + mu1 mu3 - mu3'`` with its bounds ``M_2``, ``M^2`` of
  (5.19) together with the controllability measure ``mu1 mu3 + mu2`` of (5.15),
* :func:`plot_mu_derivatives` -- Fig. 5.9, the first to fourth time
  derivatives of mu.

Derivatives come as an array of shape ``(M, 3, K + 1)`` with
``derivatives[:, i, k] = d^k mu_{i+1} / dt^k`` on its own time grid.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator
from mpl_toolkits.mplot3d import Axes3D
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection
from scipy.interpolate import CubicHermiteSpline

#: one colour per function mu1, mu2, mu3
MU_COLORS = ("tab:blue", "tab:orange", "tab:green")
_MU_NAMES = (r"\mu_1", r"\mu_2", r"\mu_3")
_BOUND_STYLE: dict[str, Any] = {"color": "k", "linestyle": "--", "linewidth": 0.9}


# --------------------------------------------------------------------------- helpers


def box_edges(vertices: np.ndarray) -> np.ndarray:
    """The edges of an axis-aligned box given by its vertices.

    Parameters
    ----------
    vertices : ndarray, shape (8, 3)
        The corners of the box, in any order.

    Returns
    -------
    ndarray, shape (E, 2, 3)
        Segments between the vertices that differ in exactly one coordinate
        (``E = 12`` for a box of positive extent in every direction).
    """
    v = np.asarray(vertices, dtype=float).reshape(-1, 3)
    scale = np.maximum(np.ptp(v, axis=0), 1e-300) if len(v) else np.ones(3)
    edges = []
    for a in range(len(v)):
        for b in range(a + 1, len(v)):
            differ = ~np.isclose(v[a] / scale, v[b] / scale, rtol=0.0, atol=1e-9)
            if differ.sum() == 1:
                edges.append((v[a], v[b]))
    return np.asarray(edges, dtype=float).reshape(-1, 2, 3)


def derivative_at(t_d: np.ndarray, derivatives: np.ndarray, t: np.ndarray, i: int, k: int) -> np.ndarray:
    """``d^k mu_{i+1} / dt^k`` at ``t`` from samples of the derivatives.

    Parameters
    ----------
    t_d : ndarray, shape (M,)
        Increasing time grid of ``derivatives``.
    derivatives : ndarray, shape (M, 3, K + 1)
        ``derivatives[:, i, k] = d^k mu_{i+1} / dt^k``.
    t : ndarray, shape (N,)
        Where to evaluate.
    i, k : int
        Function index (0 for mu1) and order of the derivative.

    Returns
    -------
    ndarray, shape (N,)
        Cubic Hermite interpolation when the derivative of order ``k + 1`` is
        available, else linear; NaN if ``derivatives`` is empty.
    """
    d = np.asarray(derivatives, dtype=float)
    t = np.asarray(t, dtype=float)
    if d.size == 0 or len(t_d) < 2:
        return np.full(t.shape, np.nan)
    if k + 1 < d.shape[2]:
        return CubicHermiteSpline(t_d, d[:, i, k], d[:, i, k + 1], extrapolate=True)(t)
    return np.interp(t, t_d, d[:, i, k])


def mu_bar2(mu: np.ndarray, mu3_dot: np.ndarray) -> np.ndarray:
    """``mu2 + mu1 mu3 - mu3'``, bounded by ``M_2`` and ``M^2`` in (5.19).

    Parameters
    ----------
    mu : ndarray, shape (N, 3)
    mu3_dot : ndarray, shape (N,)
        Time derivative of mu3 at the same times.

    Returns
    -------
    ndarray, shape (N,)
    """
    mu = np.asarray(mu, dtype=float).reshape(-1, 3)
    return mu[:, 1] + mu[:, 0] * mu[:, 2] - np.asarray(mu3_dot, dtype=float)


def controllability_measure(mu: np.ndarray) -> np.ndarray:
    """``mu1 mu3 + mu2`` of (5.15); the pair (A(mu), B) loses controllability where it is zero."""
    mu = np.asarray(mu, dtype=float).reshape(-1, 3)
    return mu[:, 0] * mu[:, 2] + mu[:, 1]


def _padded_limits(points: np.ndarray, pad: float = 0.06) -> list[tuple[float, float]]:
    lo, hi = points.min(axis=0), points.max(axis=0)
    span = np.where(hi > lo, hi - lo, np.maximum(np.abs(hi), 1.0) * 0.1)
    return [(float(a - pad * s), float(b + pad * s)) for a, b, s in zip(lo, hi, span)]


# --------------------------------------------------------------------------- Fig. 5.1


def _mu_curve_3d(ax: Axes3D, mu: np.ndarray) -> None:
    ax.plot(mu[:, 0], mu[:, 1], mu[:, 2], color="tab:red", linewidth=1.8, label=r"$\mu(t)$, $0 \leq t \leq T$",
            zorder=5)
    ax.scatter(*mu[0], color="k", marker="o", s=22, depthshade=False, label="$t = 0$", zorder=6)
    ax.scatter(*mu[-1], color="k", marker="s", s=22, depthshade=False, label="$t = T$", zorder=6)


def _axes_3d(ax: Axes3D, points: np.ndarray, title: str) -> None:
    xlim, ylim, zlim = _padded_limits(points)
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_zlim(*zlim)
    for axis, name in zip((ax.xaxis, ax.yaxis, ax.zaxis), _MU_NAMES):
        axis.set_major_locator(MaxNLocator(4))
        axis.set_label_text(f"${name}$", fontsize="large")
    ax.tick_params(labelsize="small")
    ax.view_init(elev=22, azim=-55)
    ax.computed_zorder = False  # the curve on top of the translucent hull, not depth-sorted behind it
    ax.set_box_aspect(None, zoom=1.08)
    ax.set_title(title, fontsize="medium")


def plot_mu_polytopes(mu: np.ndarray, box: np.ndarray, prism: np.ndarray, simplices: np.ndarray,
                      title: str = "") -> Figure:
    """The curve mu(t) inside the box and inside the prism polytope (Fig. 5.1a/b).

    Parameters
    ----------
    mu : ndarray, shape (N, 3)
        ``(mu1, mu2, mu3)`` over one step.
    box : ndarray, shape (8, 3)
        Vertices of the bounding box of mu; drawn as its 12 edges.
    prism : ndarray, shape (m, 3)
        Vertices of the convex hull of samples of mu.
    simplices : ndarray of int, shape (s, 3)
        Triangles of the hull surface, indices into ``prism``; drawn translucent.
    title : str
        Figure title.

    Returns
    -------
    Figure
    """
    mu = np.asarray(mu, dtype=float).reshape(-1, 3)
    box = np.asarray(box, dtype=float).reshape(-1, 3)
    prism = np.asarray(prism, dtype=float).reshape(-1, 3)
    tri = np.asarray(simplices, dtype=int).reshape(-1, 3)
    fig = Figure(figsize=(13, 6.0), layout="constrained")
    ax_box = fig.add_subplot(1, 2, 1, projection="3d")
    ax_prism = fig.add_subplot(1, 2, 2, projection="3d")
    everything = np.vstack([a for a in (mu, box, prism) if len(a)] or [np.zeros((1, 3))])

    ax_box.add_collection3d(Line3DCollection(box_edges(box), colors="tab:blue", linewidths=1.1,
                                             label="box (12 edges)", zorder=1))
    ax_box.scatter(*box.T, color="tab:blue", s=10, depthshade=False, zorder=2)
    _mu_curve_3d(ax_box, mu)
    _axes_3d(ax_box, everything, f"(a) box: {len(box)} vertices")

    if len(tri) and len(prism):
        ax_prism.add_collection3d(Poly3DCollection(prism[tri], facecolors=(0.09, 0.75, 0.81, 0.16),
                                                   edgecolors=(0.12, 0.47, 0.71, 0.3), linewidths=0.3,
                                                   label="prism (convex hull)", zorder=1))
    ax_prism.scatter(*prism.T, color="tab:blue", s=3, depthshade=False, zorder=2)
    _mu_curve_3d(ax_prism, mu)
    _axes_3d(ax_prism, everything, f"(b) prism: convex hull of {len(prism)} vertices, {len(tri)} triangles")

    handles = [Line2D([], [], color="tab:red", linewidth=1.8, label=r"$\mu(t) = (\mu_1, \mu_2, \mu_3)$, "
                                                                       r"$0 \leq t \leq T$"),
               Line2D([], [], color="k", marker="o", linestyle="none", markersize=5, label="$t = 0$"),
               Line2D([], [], color="k", marker="s", linestyle="none", markersize=5, label="$t = T$"),
               Line2D([], [], color="tab:blue", linewidth=1.1, marker=".", label="polytope vertices / edges")]
    fig.legend(handles=handles, loc="outside lower center", ncols=4, fontsize="small", frameon=False)
    fig.suptitle(title)
    return fig


# --------------------------------------------------------------------------- Figs. 5.6, 5.16-5.17


def plot_mu(t: np.ndarray, mu: np.ndarray, t_d: np.ndarray | None = None,
            derivatives: np.ndarray | None = None, m1_upper: float | None = None,
            m2_bounds: tuple[float, float] | None = None, title: str = "") -> Figure:
    """mu1, mu2, mu3 against time, and ``mu_bar2`` and ``mu1 mu3 + mu2`` (Figs. 5.6, 5.16-5.17).

    Parameters
    ----------
    t : ndarray, shape (N,)
        Time over one step [s].
    mu : ndarray, shape (N, 3)
        ``(mu1, mu2, mu3)`` at ``t``.
    t_d, derivatives : ndarray, optional
        Time grid (M,) and derivatives (M, 3, K + 1) of mu; ``mu3'`` is
        interpolated from them to ``t`` for ``mu_bar2``.  Without them only the
        controllability measure is drawn in the lower panel.
    m1_upper : float, optional
        ``M^1``, the bound on ``|mu1|`` in (5.19); default ``max |mu1|``.
    m2_bounds : (float, float), optional
        ``(M_2, M^2)``, the bounds of ``mu_bar2`` in (5.19) (e.g. from the
        controller's check of Theorem 5.3.1); default: min and max of the
        drawn ``mu_bar2``.
    title : str
        Figure title.

    Returns
    -------
    Figure
    """
    t = np.asarray(t, dtype=float)
    mu = np.asarray(mu, dtype=float).reshape(-1, 3)
    fig = Figure(figsize=(12, 7.5), layout="constrained")
    top, bottom = fig.subfigures(2, 1, squeeze=False, height_ratios=(1.0, 1.15))[:, 0]
    axes = top.subplots(1, 3, sharex=True)
    for i, ax in enumerate(axes):
        ax.plot(t, mu[:, i], color=MU_COLORS[i], linewidth=1.5)
        ax.set_title(f"${_MU_NAMES[i]}(t)$", fontsize="medium")
        ax.set_xlabel("time since impact [s]")
        ax.grid(True, alpha=0.3)
    if len(mu):
        m1 = float(np.max(np.abs(mu[:, 0]))) if m1_upper is None else float(m1_upper)
        for sign in (1, -1):
            axes[0].axhline(sign * m1, **_BOUND_STYLE, label=rf"$\pm M^1 = \pm${m1:.4g}" if sign > 0 else None)
        axes[0].legend(fontsize="x-small", loc="center left")
    if len(t):
        axes[0].set_xlim(t[0], t[-1])

    ax = bottom.subplots()
    ctrl = controllability_measure(mu)
    ax.plot(t, ctrl, color="tab:purple", linewidth=1.3, label=r"$\mu_1\mu_3 + \mu_2$ (5.15)")
    if ctrl.size:
        c_min = float(np.min(np.abs(ctrl)))
        ax.axhline(c_min, color="tab:purple", linestyle=":", linewidth=0.9,
                   label=rf"$\min|\mu_1\mu_3 + \mu_2|$ = {c_min:.4g}")
    have_bar = derivatives is not None and t_d is not None and np.asarray(derivatives).size > 0
    if have_bar and len(t):
        bar = mu_bar2(mu, derivative_at(np.asarray(t_d), np.asarray(derivatives), t, 2, 1))
        lo, hi = m2_bounds if m2_bounds is not None else (float(np.min(bar)), float(np.max(bar)))
        ax.plot(t, bar, color="tab:brown", linewidth=1.6,
                label=r"$\bar\mu_2 = \mu_2 + \mu_1\mu_3 - \dot\mu_3$")
        ax.axhline(lo, **_BOUND_STYLE, label=f"$M_2$ = {lo:.4g}")
        ax.axhline(hi, color="k", linestyle="-.", linewidth=0.9, label=f"$M^2$ = {hi:.4g}")
        ax.set_title(r"$\bar\mu_2$ with its bounds $M_2 \leq \bar\mu_2 \leq M^2$ (5.19), "
                     "and the controllability measure (5.15)", fontsize="medium")
    else:
        ax.set_title("controllability measure (5.15)", fontsize="medium")
    ax.set_xlabel("time since impact [s]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", frameon=False)
    if len(t):
        ax.set_xlim(t[0], t[-1])
    fig.suptitle(title)
    return fig


# --------------------------------------------------------------------------- Fig. 5.9


_ORDER_NAMES = {1: r"\dot\mu_{i}", 2: r"\ddot\mu_{i}", 3: r"\mu_{i}^{(3)}", 4: r"\mu_{i}^{(4)}"}


def _derivative_name(k: int, i: int) -> str:
    return "$" + _ORDER_NAMES.get(k, rf"\mu_{{i}}^{{({k})}}").replace("{i}", str(i + 1)) + "$"


def _derivative_panel(ax: Axes, t_d: np.ndarray, d: np.ndarray, k: int, dashed: Sequence[int]) -> None:
    """mu2, mu3 on ``ax``, mu1 (much larger) on a twin axis at the right."""
    twin = ax.twinx()
    for i, target in ((1, ax), (2, ax), (0, twin)):
        style = "--" if i in dashed else "-"
        width = 1.0 if i in dashed else 1.5
        target.plot(t_d, d[:, i, k], color=MU_COLORS[i], linestyle=style, linewidth=width,
                    label=_derivative_name(k, i))
    ax.set_ylabel(rf"{_derivative_name(k, 1)}, {_derivative_name(k, 2)}")
    twin.set_ylabel(_derivative_name(k, 0) + " (right)", color=MU_COLORS[0])
    twin.tick_params(axis="y", colors=MU_COLORS[0], labelsize="small")
    ax.tick_params(axis="y", labelsize="small")
    for a in (ax, twin):
        a.yaxis.set_major_locator(MaxNLocator(6, symmetric=True))
        lim = max(np.abs(a.get_ylim()))
        a.set_ylim(-lim, lim)  # zero at the same height on both axes
    ax.axhline(0.0, color="0.6", linewidth=0.6, zorder=0)
    ax.grid(True, alpha=0.3)


def plot_mu_derivatives(t_d: np.ndarray, derivatives: np.ndarray, title: str = "") -> Figure:
    """First to fourth time derivatives of mu1, mu2, mu3 (Fig. 5.9).

    Parameters
    ----------
    t_d : ndarray, shape (M,)
        Time over one step [s].
    derivatives : ndarray, shape (M, 3, K + 1), K >= 4
        ``derivatives[:, i, k] = d^k mu_{i+1} / dt^k``.
    title : str
        Figure title.

    Returns
    -------
    Figure
        Four panels: the first, second and third derivatives of all three
        functions, and the fourth derivative of mu2 (mu1 and mu3 dashed).  The
        derivatives of mu1 are one to two orders of magnitude larger and use
        the right-hand axis of each panel.
    """
    t_d = np.asarray(t_d, dtype=float)
    d = np.asarray(derivatives, dtype=float).reshape(len(t_d), 3, -1)
    if d.shape[2] < 5:
        raise ValueError(f"derivatives up to order 4 needed, got {d.shape[2] - 1}")
    fig = Figure(figsize=(12, 8), layout="constrained")
    axes = fig.subplots(2, 2, sharex=True).ravel()
    for k, ax in zip((1, 2, 3, 4), axes):
        _derivative_panel(ax, t_d, d, k, dashed=(0, 2) if k == 4 else ())
        what = ("fourth derivative of $\\mu_2$ ($\\mu_1$, $\\mu_3$ dashed)" if k == 4
                else f"{('first', 'second', 'third')[k - 1]} derivatives")
        ax.set_title(what, fontsize="medium")
    for ax in axes[2:]:
        ax.set_xlabel("time since impact [s]")
    handles = [Line2D([], [], color=MU_COLORS[0], linewidth=1.5, label=r"$\mu_1$ (right-hand axis)"),
               Line2D([], [], color=MU_COLORS[1], linewidth=1.5, label=r"$\mu_2$"),
               Line2D([], [], color=MU_COLORS[2], linewidth=1.5, label=r"$\mu_3$")]
    fig.legend(handles=handles, loc="outside lower center", ncols=3, fontsize="small", frameon=False)
    if len(t_d):
        axes[0].set_xlim(t_d[0], t_d[-1])
    fig.suptitle(title)
    return fig
