"""Report figures of a walk with an observer in the loop (Figs. 6.3-6.6).

* ``estimates``: estimated against true angles and rates (Figs. 6.3 and 6.5);
* ``estimation_errors``: |estimated - true| of the observer's coordinates on a
  log scale, impacts marked (Figs. 6.4a and 6.6a).

Drawn when the result file has ``/simulation/q_hat`` (any observer but ``none``).
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np
from matplotlib.figure import Figure

#: the observers' error coordinates, for the legend
ERROR_LABELS = {"reduced": ("xi2 (6.11)", "xi4 (6.16)"), "high_gain": ("eta1", "eta2", "eta3", "eta4")}


def _observer_kind(data: Any) -> str:
    sim_obs = data.config.get("observer", {})
    return sim_obs.get("kind", "") if isinstance(sim_obs, dict) else str(sim_obs)


def plot_estimates(data: Any) -> Figure:
    """True (solid) and estimated (dashed) joint angles and rates over the walk."""
    from .walk import _title

    sim = data.simulation
    t, n = sim["t"], sim["q"].shape[1]
    fig = Figure(figsize=(11.0, 6.5), layout="constrained")
    ax_q, ax_qd = fig.subplots(2, 1, sharex=True)
    colors = ["C0", "C1", "C2", "C3"]
    for i in range(n):
        ax_q.plot(t, sim["q"][:, i], color=colors[i], lw=1.2, label=f"q{i + 1}")
        ax_q.plot(t, sim["q_hat"][:, i], color=colors[i], lw=1.0, ls="--", label=f"q{i + 1} estimated")
        ax_qd.plot(t, sim["qd"][:, i], color=colors[i], lw=1.2, label=f"qd{i + 1}")
        ax_qd.plot(t, sim["qd_hat"][:, i], color=colors[i], lw=1.0, ls="--", label=f"qd{i + 1} estimated")
    for ax in (ax_q, ax_qd):
        for ti in data.impacts["t"]:
            ax.axvline(ti, color="0.8", lw=0.6, zorder=0)
        ax.legend(fontsize="x-small", ncol=4, loc="upper right")
        ax.grid(alpha=0.3)
    ax_q.set_ylabel("angle [rad]")
    ax_qd.set_ylabel("rate [rad/s]")
    ax_qd.set_xlabel("t [s]")
    fig.suptitle(_title(data, f"true (solid) and estimated (dashed) state, {_observer_kind(data)} observer"))
    return fig


def plot_estimation_errors(data: Any) -> Figure:
    """|e_i(t)| on a log scale, with the impacts marked."""
    from .walk import _title

    sim = data.simulation
    t, err = sim["t"], np.atleast_2d(sim["estimation_error"])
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
    fig.suptitle(_title(data, "estimation errors (impacts: grey lines)"))
    return fig


def observer_figures(data: Any) -> dict[str, Callable[[Any], Figure]]:
    """The observer figures a result file supports."""
    if data.simulation.get("q_hat") is None or not np.size(data.simulation["q_hat"]):
        return {}
    return {"estimates": plot_estimates, "estimation_errors": plot_estimation_errors}
