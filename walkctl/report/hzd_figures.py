"""Report figure of a walk on an HZD gait: its zero-dynamics phase portrait.

* ``zero_dynamics``: the phase theta = c q against its rate over the walk, the gait's periodic orbit (the
  zero dynamics at the restricted map's fixed point, ``/reference``), the post-impact states of every step, and
  the orbit's ends (theta+ just after the impact, theta- at it).  On the surface sigma = I(theta) theta', so this
  is the (theta, sigma) portrait in the phase's own units; a walk converging to the gait's fixed point lands on the
  orbit's start step after step.

Drawn when the result file's ``/reference`` holds an orbit's ``theta`` (an experiment with ``trajectory: {kind:
hzd}``); the phase row c is the gait's, read from the stored experiment.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable

import numpy as np
from matplotlib.figure import Figure

if TYPE_CHECKING:
    from ..io.files.walk import WalkData


def phase_row(data: WalkData) -> np.ndarray | None:
    """The gait's phase row c from the stored experiment, or None (not an HZD walk, or a file without it)."""
    trajectory = data.config.get("trajectory", {})
    gait = trajectory.get("gait") if isinstance(trajectory, dict) else None
    row = gait.get("phase") if isinstance(gait, dict) else None
    if row is None or len(row) != data.q.shape[1] or not np.asarray(data.reference.get("theta", [])).size:
        return None
    return np.asarray(row, dtype=float)


def zero_dynamics_figure(data: WalkData) -> Figure:
    """theta' against theta: the walk (grey), the orbit (black), post-impact states coloured by step."""
    from .titles import walk_title

    c = phase_row(data)
    assert c is not None  # drawn only for an HZD walk (hzd_figures)
    fig = Figure(figsize=(7.0, 4.6))
    ax = fig.subplots()
    ref = data.reference
    theta, rate = data.q @ c, data.qd @ c
    breaks = np.flatnonzero(np.diff(data.step) != 0) + 1  # no line across an impact's jump
    ax.plot(np.insert(theta, breaks, np.nan), np.insert(rate, breaks, np.nan), color="0.6", linewidth=0.7,
            label="walk")
    ax.plot(ref["theta"], ref["qd"] @ c, color="k", linewidth=1.6, label="gait's periodic orbit")
    q_plus = np.asarray(data.impacts.get("q_plus", np.zeros((0, len(c)))), dtype=float).reshape(-1, len(c))
    qd_plus = np.asarray(data.impacts.get("qd_plus", np.zeros((0, len(c)))), dtype=float).reshape(-1, len(c))
    if len(q_plus):
        dots = ax.scatter(q_plus @ c, qd_plus @ c, c=np.arange(1, len(q_plus) + 1), cmap="viridis", s=18, zorder=3,
                          label="after each impact")
        fig.colorbar(dots, ax=ax, label="step")
    theta_o, rate_o = np.asarray(ref["theta"]), np.asarray(ref["qd"]) @ c
    ax.plot([theta_o[0]], [rate_o[0]], "r*", markersize=12, zorder=4, label="fixed point (theta+)")
    ax.plot([theta_o[-1]], [rate_o[-1]], "rs", markersize=7, zorder=4, label="impact (theta-)")
    ax.set_xlabel(r"phase $\theta = c\,q$ [rad]")
    ax.set_ylabel(r"$\dot\theta$ [rad/s]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="x-small", loc="best")
    ax.set_title(walk_title(data, "zero dynamics"), fontsize="medium")
    return fig


def hzd_figures(data: WalkData) -> dict[str, Callable[[WalkData], Figure]]:
    """``{"zero_dynamics": ...}`` for an HZD walk, else nothing."""
    return {"zero_dynamics": zero_dynamics_figure} if phase_row(data) is not None else {}
