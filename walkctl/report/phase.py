"""The limit cycle of every walk: the phase portrait of each joint, the post-impact states, and whether the walk
converges (the figure ``phase`` of a walk's report and of :meth:`walkctl.api.Walk.figure`).

Whether it converges comes, in this order, from

1. a Poincaré result of the same resolved configuration (``walkctl poincare``): the one given
   (``walkctl report --poincare FILE``), else the file's own ``/poincare`` group, else the experiment's default
   Poincaré output beside the walk (``<stem>_poincare.h5``) if its configuration is the walk's (the output
   options aside): stable when the fixed point's spectral radius is below 1;
2. else, for a walk of at least :data:`MIN_STEPS` steps, the per-step rate fitted to the distances between
   consecutive post-impact states, ||x_{k+1} - x_k|| ~ r^k: it converges when r < 1. (The distance to the last
   state would decrease for a diverging walk too, since the last state is then the farthest; consecutive
   distances shrink only when the walk converges.)
3. else "too short to judge convergence (N steps)".
"""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..io.files.poincare import PoincareData
from ..io.files.walk import WalkData
from ..simulation.result import count
from .poincare_figures import plot_phase_planes

#: the fewest completed steps from which a fitted rate is reported
MIN_STEPS = 20
#: consecutive post-impact distances below this [state norm] are numerical noise, not convergence to fit
NOISE = 1e-12


@dataclass(frozen=True)
class Convergence:
    """Whether a walk converges: ``converges`` (None: not judged), the ``rate`` (spectral radius or fitted
    per-step rate; NaN if none), where it comes from (``source``: ``poincare``, ``fit`` or ``none``) and the
    sentence of the page and the figure (``text``)."""

    converges: bool | None
    rate: float
    source: str
    text: str


def post_impact_states(data: WalkData) -> np.ndarray:
    """The states (q+, qd+) right after each impact, shape (K, 2n)."""
    qp, qdp = np.asarray(data.impacts.get("q_plus", [])), np.asarray(data.impacts.get("qd_plus", []))
    if qp.ndim != 2 or qp.shape != qdp.shape or not len(qp):
        return np.zeros((0, 2 * (data.q.shape[1] if data.q.ndim == 2 else 2)))
    return np.hstack((qp, qdp))


def fitted_rate(states: np.ndarray) -> float:
    """The per-step rate r of ||x_{k+1} - x_k|| ~ r^k, least squares on log scale over the steps after the first
    quarter (the transient) whose distances are above :data:`NOISE`; NaN with fewer than 3 of them."""
    d = np.linalg.norm(np.diff(np.asarray(states, dtype=float), axis=0), axis=1)
    k = np.arange(len(d))
    keep = (k >= len(d) // 4) & (d > NOISE) & np.isfinite(d)
    if keep.sum() < 3:
        return math.nan
    return float(math.exp(np.polyfit(k[keep], np.log(d[keep]), 1)[0]))


def same_configuration(a: WalkData, b: WalkData) -> bool:
    """Whether two result files come from the same resolved configuration, the output options aside."""
    strip = lambda c: {k: v for k, v in (c or {}).items() if k != "output"}  # noqa: E731
    return bool(a.config) and strip(a.config) == strip(b.config)


def find_poincare(data: WalkData, path: Path | None, given: Path | None = None) -> tuple[PoincareData, str] | None:
    """The Poincaré result that judges the walk of ``data`` (read from ``path``), and where it comes from: the
    ``given`` file, the walk's own ``/poincare`` group, or the default output ``<stem>_poincare.h5`` beside the
    walk when its configuration is the walk's (:func:`same_configuration`)."""
    from ..exceptions import ResultFileError
    from ..io.files.walk import read_walk

    if given is not None:
        other = read_walk(given)
        if other.poincare is None:
            raise ResultFileError(f"{given}: not a Poincaré result (no /poincare group); give a file written by "
                                  f"walkctl poincare.")
        return other.poincare, str(given)
    if data.poincare is not None:
        return data.poincare, "this file"
    if path is None:
        return None
    beside = path.with_name(path.stem + "_poincare" + path.suffix)
    if not beside.is_file():
        return None
    try:
        other = read_walk(beside)
    except ResultFileError:
        return None
    if other.poincare is None or not same_configuration(data, other):
        return None
    return other.poincare, beside.name


def walk_convergence(data: WalkData, poincare: tuple[PoincareData, str] | None = None) -> Convergence:
    """Whether the walk of ``data`` converges (see the module)."""
    if poincare is not None:
        p, where = poincare
        if not p.converged:
            return Convergence(None, p.spectral_radius, "poincare", f"no fixed point found ({where}): {p.message}")
        word = "converges" if p.stable else "does not converge"
        return Convergence(bool(p.stable), p.spectral_radius, "poincare",
                           f"{word}: the Poincaré map's fixed point has spectral radius {p.spectral_radius:.4g} "
                           f"({where})")
    n = len(data.impacts.get("t", []))
    if n < MIN_STEPS:
        return Convergence(None, math.nan, "none", f"too short to judge convergence ({count(n)})")
    rate = fitted_rate(post_impact_states(data))
    if not np.isfinite(rate):
        return Convergence(True, 0.0, "fit", f"converged to numerical precision within {count(n)} (the "
                           f"post-impact states repeat to {NOISE:g})")
    word = "converges" if rate < 1 else "does not converge"
    return Convergence(rate < 1, rate, "fit", f"{word}: fitted per-step rate {rate:.4g} of the distance between "
                       f"consecutive post-impact states over {count(n)} ({'below' if rate < 1 else 'not below'} 1)")


def phase_figure(data: WalkData, poincare: tuple[PoincareData, str] | None = None) -> Figure:
    """The phase portrait of each joint over the walk, the post-impact states marked, the fixed point of a
    Poincaré result if there is one, and the convergence sentence as the title."""
    from .poincare_figures import fixed_point_state

    n = data.q.shape[1] if data.q.ndim == 2 else 2
    fp = np.full(2 * n, np.nan)
    section = "time"
    if poincare is not None and poincare[0].converged:
        section = poincare[0].section
        fp = fixed_point_state(poincare[0].fixed_point, n, section)
    verdict = walk_convergence(data, poincare)
    return plot_phase_planes(data.q, data.qd, post_impact_states(data), fp, data.step,
                             section_label="post-impact states", section=section,
                             title="\n".join(textwrap.wrap(f"{data.name or 'walk'}: {verdict.text}", 110)),
                             joint_names=list(data.geometry.get("joints") or []) or None)
