"""Plotting helpers of the Poincaré report: pure functions from arrays to figures.

Like :mod:`walkctl.report.figures`, every ``plot_*`` function takes NumPy
arrays and returns a :class:`matplotlib.figure.Figure` built without
:mod:`matplotlib.pyplot`.  The figures follow chapter 7 of the thesis
(Anderle 2015):

* :func:`plot_phase_planes` -- Figs. 7.1-7.5, the phase planes ``q1``-``qd1``
  and ``q2``-``qd2`` of a long walk with its states on the Poincaré section
  and the fixed point of the return map,
* :func:`plot_convergence` -- distance of the section states to the fixed
  point per step on a log scale, against the rate predicted by the spectral
  radius of the Jacobian.

Fixed points come in two sizes: ``d = 4`` for the time section, the full state
``(q1, q2, qd1, qd2)``, and ``d = 3`` for the reduced post-impact section,
``(q1, qd1, qd2)`` (``q2`` follows from the ground constraint and is not
stored); see :func:`fixed_point_state`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from matplotlib import colormaps
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.colors import ListedColormap, Normalize
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator

#: colours of the steps: viridis without its pale yellow end, so late steps stay visible on white
_CMAP = ListedColormap(colormaps["viridis"](np.linspace(0.0, 0.82, 256)), name="viridis_dark")
_JUMP_STYLE: dict[str, Any] = {"color": "0.55", "linewidth": 0.5, "linestyle": ":", "zorder": 1}
_SECTION_STYLE: dict[str, Any] = {"s": 7, "color": "tab:red", "edgecolors": "none", "zorder": 7}  # above the star
_FIXED_STYLE: dict[str, Any] = {"marker": "*", "markersize": 17, "color": "gold", "markeredgecolor": "k",
                                 "markeredgewidth": 0.9, "linestyle": "none", "zorder": 6}
_INITIAL_STYLE: dict[str, Any] = {"marker": "o", "markersize": 8, "color": "none", "markeredgecolor": "k",
                                   "markeredgewidth": 1.6, "linestyle": "none", "zorder": 5}


def fixed_point_state(fixed_point: np.ndarray, n: int = 2, section: str = "time") -> np.ndarray:
    """The fixed point as a plant state ``(q, qd)`` of an ``n``-joint robot.

    Parameters
    ----------
    fixed_point : ndarray
        Section coordinates: the full state ``(q, qd)``, possibly followed by the
        observer's state (time section, at least 2n entries), or ``q`` without
        the hip angle q2, then ``qd`` (reduced post-impact section, 2n - 1 entries).
    n : int
        Joints of the robot.
    section : str
        ``"time"`` or ``"post_impact"``.

    Returns
    -------
    ndarray, shape (2n,)
        ``(q, qd)``; ``q2`` is NaN for a reduced fixed point, and everything
        is NaN when the size does not fit.
    """
    z = np.asarray(fixed_point, dtype=float).ravel()
    if section != "post_impact" and z.size >= 2 * n:
        return z[:2 * n].copy()
    if z.size == 2 * n - 1:
        return np.concatenate(([z[0], np.nan], z[1:]))
    return np.full(2 * n, np.nan)


def _step_pieces(x: np.ndarray, y: np.ndarray, step: np.ndarray | None) -> tuple[list[np.ndarray], np.ndarray,
                                                                                   np.ndarray]:
    """The trajectory split at step changes: one polyline per step, its step, and the impact jumps.

    Returns
    -------
    pieces : list of ndarray, shape (n_i, 2)
    piece_steps : ndarray, shape (len(pieces),)
    jumps : ndarray, shape (J, 2, 2)
        Segments from the last sample of a step to the first of the next.
    """
    pts = np.column_stack((x, y))
    if step is None or len(step) != len(x):
        return [pts], np.zeros(1), np.zeros((0, 2, 2))
    step = np.asarray(step)
    cuts = np.flatnonzero(step[1:] != step[:-1]) + 1
    pieces = np.split(pts, cuts)
    starts = np.concatenate(([0], cuts))
    jumps = np.stack((pts[cuts - 1], pts[cuts]), axis=1) if cuts.size else np.zeros((0, 2, 2))
    return pieces, step[starts].astype(float), jumps


def _phase_plane(ax: Axes, x: np.ndarray, y: np.ndarray, step: np.ndarray | None, norm: Normalize) -> None:
    """The trajectory as a thin line coloured by step, impact jumps dotted grey."""
    if x.size < 2:
        return
    pieces, piece_steps, jumps = _step_pieces(x, y, step)
    ax.add_collection(LineCollection(pieces, array=piece_steps, cmap=_CMAP, norm=norm, linewidths=0.6, zorder=2))
    if len(jumps):
        ax.add_collection(LineCollection(list(jumps), **_JUMP_STYLE))
    ax.update_datalim(np.column_stack((x, y)))
    ax.autoscale_view()


def plot_phase_planes(q: np.ndarray, qd: np.ndarray, section_states: np.ndarray, fixed_point: np.ndarray,
                      step: np.ndarray | None = None, section_label: str = "section states",
                      title: str = "", section: str = "time", joint_names: list[str] | None = None) -> Figure:
    """Phase planes ``q1``-``qd1`` and ``q2``-``qd2`` of a walk (Figs. 7.1-7.5).

    Parameters
    ----------
    q, qd : ndarray, shape (M, 2)
        Joint positions [rad] and velocities [rad/s] of the whole walk.
    section_states : ndarray, shape (K, 4)
        States ``(q1, q2, qd1, qd2)`` on the Poincaré section, drawn as small
        dots.
    fixed_point : ndarray, shape (4,) or (3,)
        Fixed point of the return map in section coordinates (see
        :func:`fixed_point_state`), drawn as a star; for a reduced fixed point
        its ``qd2`` is drawn as a dashed horizontal line in the ``q2`` plane.
        Non-finite components are not drawn.
    step : ndarray of int, shape (M,), optional
        Step index of each sample; if given, the line is coloured by step and
        the impact jumps between steps are drawn dotted grey.
    section_label : str
        Legend label of the section states.
    title : str
        Figure title.

    Returns
    -------
    Figure
    """
    n = np.asarray(q).shape[1] if np.ndim(q) == 2 else 2
    q = np.asarray(q, dtype=float).reshape(-1, n)
    qd = np.asarray(qd, dtype=float).reshape(-1, n)
    raw = np.asarray(section_states, dtype=float)
    states = raw.reshape(len(raw), -1)[:, :2 * n] if raw.size else np.zeros((0, 2 * n))
    fp = fixed_point_state(fixed_point, n, section)
    # steps as the texts count them, from 1 (the stored indices are 0-based)
    steps = None if step is None else np.asarray(step) + 1
    n_steps = int(steps.max()) if steps is not None and steps.size else 0
    norm = Normalize(1, max(n_steps, 2))
    names = joint_names or [f"q{j + 1}" for j in range(n)]

    cols = min(n, 3)
    rows = -(-n // cols)
    fig = Figure(figsize=(5.5 * cols, 4.6 * rows + 0.8), layout="constrained")
    axes = np.asarray(fig.subplots(rows, cols, squeeze=False)).ravel()
    for ax in axes[n:]:
        ax.set_visible(False)
    for j, ax in enumerate(axes[:n]):
        _phase_plane(ax, q[:, j], qd[:, j], steps, norm)
        if len(states) and states.shape[1] == 2 * n:
            ax.scatter(states[:, j], states[:, n + j], **_SECTION_STYLE)
        if len(q):
            ax.plot(q[0, j], qd[0, j], **_INITIAL_STYLE)
        if np.isfinite(fp[j]) and np.isfinite(fp[n + j]):
            ax.plot(fp[j], fp[n + j], **_FIXED_STYLE)
        elif np.isfinite(fp[n + j]):
            ax.axhline(fp[n + j], color="darkgoldenrod", linestyle="--", linewidth=1.0, zorder=3)
        ax.set_xlabel(f"$q_{{{j + 1}}}$ ({names[j].replace('_', ' ')}) [rad]")
        ax.set_ylabel(rf"$\dot q_{{{j + 1}}}$ [rad/s]")
        ax.grid(True, alpha=0.3)
        ax.set_title(rf"$q_{{{j + 1}}}$ against $\dot q_{{{j + 1}}}$", fontsize="medium")

    handles = [Line2D([], [], color=_CMAP(0.5), linewidth=0.8, label="walk (colour: step)"),
               Line2D([], [], **{k: v for k, v in _JUMP_STYLE.items() if k != "zorder"}, label="impact jump"),
               Line2D([], [], **_INITIAL_STYLE, label="initial state"),
               Line2D([], [], marker="o", markersize=3.5, color="tab:red", linestyle="none",
                      label=f"{section_label} ({len(states)})")]
    if np.isfinite(fp[[0, n]]).all():
        handles.append(Line2D([], [], **_FIXED_STYLE, label="fixed point"))
    if not np.isfinite(fp[1]) and np.isfinite(fp[n + 1]):
        handles.append(Line2D([], [], color="darkgoldenrod", linestyle="--", linewidth=1.0,
                              label=r"fixed point $\dot q_2$ ($q_2$ not a section coordinate)"))
    fig.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 3), fontsize="small",
               frameon=False)
    if steps is not None and n_steps > 0:
        cbar = fig.colorbar(axes[0].collections[0], ax=list(axes[:n]), shrink=0.9, pad=0.01, label="step")
        cbar.locator = MaxNLocator(integer=True)
        cbar.update_ticks()
    fig.suptitle(title)
    return fig


def positive(values: np.ndarray) -> np.ndarray:
    """``values`` as floats with non-positive and non-finite entries set to NaN (for log axes)."""
    v = np.asarray(values, dtype=float).copy()
    v[~(np.isfinite(v) & (v > 0))] = np.nan
    return v


def stability_verdict(spectral_radius: float, stable: bool | None, converged: bool | None = None) -> str:
    """One line on the stability of the fixed point, for a title.

    Parameters
    ----------
    spectral_radius : float
        Largest eigenvalue modulus of the Jacobian of the return map (NaN if unknown).
    stable : bool or None
        The stored verdict; ``None`` derives it from ``spectral_radius``.
    converged : bool or None
        Whether the fixed-point search converged; ``False`` is reported first.

    Returns
    -------
    str
    """
    rho = float(spectral_radius)
    if converged is False:
        return "no fixed point found (search did not converge)"
    if not math.isfinite(rho):
        return "stability unknown (no Jacobian)"
    if stable is None:
        stable = rho < 1.0
    return (f"stable: spectral radius {rho:.4g} < 1" if stable
            else f"NOT stable: spectral radius {rho:.4g}" + (" >= 1" if rho >= 1 else ""))


def plot_convergence(k: np.ndarray, distance: np.ndarray, spectral_radius: float,
                     fitted_rate: float = math.nan, stable: bool | None = None, converged: bool | None = None,
                     title: str = "") -> Figure:
    """Distance of the section states to the fixed point per step, log scale.

    Parameters
    ----------
    k : ndarray of int, shape (K,)
        Step index of each section state.
    distance : ndarray, shape (K,)
        ``||x_k - x*||``; non-positive and non-finite values are not drawn.
    spectral_radius : float
        ``rho`` of the Jacobian; the prediction ``distance[k0] rho^(k - k0)``
        from the first step ``k0`` (the first drawable one) is drawn dashed.
    fitted_rate : float
        Geometric rate fitted from the distances (NaN if none), shown in the legend.
    stable, converged : bool or None
        Stored verdicts, for the title (see :func:`stability_verdict`).
    title : str
        First title line; the verdict is added below it.

    Returns
    -------
    Figure
    """
    k = np.asarray(k, dtype=float).ravel()
    d = positive(distance).ravel()
    rho = float(spectral_radius)
    fig = Figure(figsize=(9, 5), layout="constrained")
    ax = fig.subplots()
    valid = np.isfinite(d)
    verdict = stability_verdict(rho, stable, converged)
    fig.suptitle(f"{title}\n{verdict}" if title else verdict)
    if not valid.any():
        ax.text(0.5, 0.5, "no positive distances to draw", ha="center", va="center", transform=ax.transAxes,
                color="0.4")
        ax.set_xticks([])
        ax.set_yticks([])
        return fig
    ax.semilogy(k, d, "o-", color="tab:blue", markersize=3, linewidth=1.0,
                label=r"$\|x_k - x^*\|$ on the section")
    if math.isfinite(rho) and rho > 0:
        i0 = int(np.flatnonzero(valid)[0])
        pred = d[i0] * rho ** (k[i0:] - k[i0])
        ax.semilogy(k[i0:], positive(pred), "--", color="k", linewidth=1.0,
                    label=rf"$\|x_{{k_0}} - x^*\|\,\rho^{{k-k_0}}$, $\rho$ = {rho:.4g} (spectral radius)")
    rate = float(fitted_rate)
    ax.plot([], [], " ", label=f"fitted rate {rate:.4g}" if math.isfinite(rate) else "fitted rate: n/a")
    lo, hi = np.nanmin(d[valid]), np.nanmax(d[valid])
    ax.set_ylim(lo / 5, hi * 5)
    if len(k) > 1:
        ax.set_xlim(k[0] - 0.5, k[-1] + 0.5)
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("step k")
    ax.set_ylabel(r"$\|x_k - x^*\|$")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small", loc="upper right")
    return fig
