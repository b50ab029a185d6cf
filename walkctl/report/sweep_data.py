"""Reading a sweep result file and the numbers its report shows (failures, statistics, summary).

The figures are drawn by :mod:`walkctl.report.sweep`.
"""

from __future__ import annotations

import math
import re
import textwrap
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..io.files.sweep import COMPLETED, PENDING, SweepAxis, SweepData, _count, _json, _strings, read_sweep  # noqa: F401,E501  (re-exported)

#: colours of the run outcomes
WALKED_COLOR = "#1f77b4"
FELL_COLOR = "#d62728"
#: a cell without a run (pending, or not written by a shortened sweep)
PENDING_COLOR = "0.88"
#: a run that was made but whose metric is NaN (or that raised an error)
NAN_COLOR = "0.55"
#: colour of each status in the failure table
STATUS_COLORS = {COMPLETED: WALKED_COLOR, PENDING: "0.45", "error": "#7f3b08"}

#: binned mean of the Monte Carlo curves: number of quantile bins and fewest finite values per bin
MC_BINS = 10
MC_MIN_PER_BIN = 2
#: confidence level of the band of a bin mean
CONFIDENCE = 0.95
#: the normal quantile of a 95 % band, kept for reference: the band uses Student's t (:func:`t_quantile`), which
#: for the small bins of a short Monte Carlo study (2 runs: t = 12.7) is much wider than 1.96
Z_95 = 1.96
#: messages of the failure table: groups listed per status, and characters per message
TOP_MESSAGES = 3
MESSAGE_WIDTH = 110
#: heat-map cells are labelled with their value up to this many cells per panel
ANNOTATE_MAX_CELLS = 64
#: width of the text pages [characters]
TEXT_WIDTH = 92


# --------------------------------------------------------------------------- reading




def _num(value: object) -> str:
    return f"{value:.6g}" if isinstance(value, float) else str(value)


# --------------------------------------------------------------------------- analysis


def message_pattern(message: str) -> str:
    """A run's message with its numbers replaced by ``#``, to group messages that differ only in numbers.

    Only the first line is kept and directories of absolute paths are dropped,
    so ``"step 3: hip below 0.5 m at t = 0.97 s"`` and ``"step 4: hip below
    0.5 m at t = 1.2 s"`` both give ``"step #: hip below # m at t = # s"``.
    """
    first = (message or "").strip().splitlines()[0] if (message or "").strip() else ""
    first = re.sub(r"(?<![\w.])/(?:[^\s/]+/)+", "", first)
    first = re.sub(r"(?<![A-Za-z_])[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?", "#", first)
    return re.sub(r"\s+", " ", first)


def _truncate(text: str, width: int = MESSAGE_WIDTH) -> str:
    return text if len(text) <= width else text[:width - 1] + "…"


def _status_order(counts: dict[str, int]) -> list[str]:
    """``completed`` first, ``pending`` last, the failures in between by decreasing count."""
    middle = sorted((s for s in counts if s not in (COMPLETED, PENDING)), key=lambda s: (-counts[s], s))
    return [s for s in (COMPLETED,) if s in counts] + middle + [s for s in (PENDING,) if s in counts]


def failure_lines(status: Sequence[str], message: Sequence[str], n_combinations: int | None = None,
                  top: int = TOP_MESSAGES) -> list[str]:
    """The failure table: runs per status and the most frequent messages of each status.

    Parameters
    ----------
    status, message : sequence of str
        Status and message of each run.
    n_combinations : int, optional
        Runs of the whole sweep, if more than were written (a shortened sweep).
    top : int
        Message groups listed per status (see :func:`message_pattern`).

    Returns
    -------
    list of str
    """
    counts = _count(status)
    n = len(status)
    head = f"runs per status ({n} runs"
    if n_combinations is not None and n_combinations > n:
        head += f" written of {n_combinations} combinations; the others were never run"
    lines = [head + ")", ""]
    for s in _status_order(counts):
        lines.append(f"  {s:<20s} {counts[s]:6d}   {100 * counts[s] / max(n, 1):5.1f} %")
    if not counts:
        lines.append("  (no runs)")
    lines += ["", "most frequent messages per status (numbers replaced by #)"]
    for s in _status_order(counts):
        if s == PENDING:
            continue
        groups = Counter(message_pattern(m) for st, m in zip(status, message) if st == s)
        lines += ["", f"{s} ({counts[s]} run{'s' if counts[s] != 1 else ''})"]
        for pattern, k in groups.most_common(top):
            lines.append(f"  {k:5d}  {_truncate(pattern or '(no message)')}")
        rest = groups.most_common()[top:]
        if rest:
            lines.append(f"         ... and {len(rest)} other message(s) in {sum(k for _, k in rest)} run(s)")
    return lines


def failure_rows(status: Sequence[str], message: Sequence[str], top: int = TOP_MESSAGES
                 ) -> tuple[list[list[str]], list[list[str]]]:
    """The failure table of :func:`failure_lines` as table rows, for the sweep's page: (status, runs, share) per
    status, and (status, runs, message pattern) for the most frequent messages of each status."""
    counts = _count(status)
    n = max(len(status), 1)
    per_status = [[s, str(counts[s]), f"{100 * counts[s] / n:.1f} %"] for s in _status_order(counts)]
    messages = []
    for s in _status_order(counts):
        if s == PENDING:
            continue
        groups = Counter(message_pattern(m) for st, m in zip(status, message) if st == s)
        messages += [[s, str(k), pattern or "(no message)"] for pattern, k in groups.most_common(top)]
        rest = groups.most_common()[top:]
        if rest:
            messages.append([s, str(sum(k for _, k in rest)), f"... and {len(rest)} other message(s)"])
    return per_status, messages


def t_quantile(n: int, confidence: float = CONFIDENCE) -> float:
    """Student-t quantile of a two-sided ``confidence`` interval of the mean of ``n`` values (``n - 1`` dof).

    ``t_quantile(2) = 12.706``, ``t_quantile(10) = 2.262``; NaN for ``n < 2``.
    """
    from scipy.stats import t as student_t

    if n < 2:
        return math.nan
    return float(student_t.ppf(0.5 + 0.5 * confidence, n - 1))


@dataclass(frozen=True)
class BinnedMean:
    """Mean of ``y`` in quantile bins of ``x`` with a 95 % Student-t confidence half-width per bin."""

    x: np.ndarray
    mean: np.ndarray
    half_width: np.ndarray
    count: np.ndarray


def binned_mean(x: np.ndarray, y: np.ndarray, n_bins: int = MC_BINS,
                min_count: int = MC_MIN_PER_BIN) -> BinnedMean:
    """Mean of ``y`` in about ``n_bins`` quantile bins of ``x``, with ``mean ± t std / sqrt(n)``.

    ``t`` is the Student-t quantile with ``n - 1`` degrees of freedom (:func:`t_quantile`), so the band is
    right for the small bins of a short study (the normal 1.96 would be 6.5 times too narrow for 2 runs).

    Parameters
    ----------
    x, y : ndarray, shape (N,)
        Pairs with a non-finite member are dropped.
    n_bins : int
        Wanted number of bins; fewer if there are fewer than ``min_count``
        values per bin, or if quantiles coincide.
    min_count : int
        Bins with fewer finite values are skipped.

    Returns
    -------
    BinnedMean
        Per kept bin: mean ``x``, mean ``y``, the half-width ``t_{0.975, n-1} s / sqrt(n)``
        of its 95 % confidence band (sample standard deviation ``s``) and ``n``.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    empty = np.zeros(0)
    if x.size < max(min_count, 1):
        return BinnedMean(empty, empty, empty, np.zeros(0, dtype=int))
    nb = max(1, min(n_bins, x.size // max(min_count, 1)))
    edges = np.unique(np.quantile(x, np.linspace(0.0, 1.0, nb + 1)))
    if edges.size < 2:
        edges = np.array([x.min(), x.max()])
    idx = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, edges.size - 2)
    rows = []
    for b in range(edges.size - 1):
        sel = idx == b
        k = int(sel.sum())
        if k < min_count:
            continue
        std = float(np.std(y[sel], ddof=1)) if k > 1 else 0.0
        half = t_quantile(k) * std / math.sqrt(k) if k > 1 else 0.0
        rows.append((float(x[sel].mean()), float(y[sel].mean()), half, k))
    if not rows:
        return BinnedMean(empty, empty, empty, np.zeros(0, dtype=int))
    cx, cm, hw, cn = (np.array(c) for c in zip(*rows))
    return BinnedMean(cx, cm, hw, cn.astype(int))


def metric_statistics(data: SweepData) -> list[str]:
    """Text lines: mean, std, min and max of every metric over the runs made, and the fraction walked."""
    ran = data.ran
    n_ran = int(ran.sum())
    n_walked = int(data.walked.sum())
    lines = [f"metric statistics over the {n_ran} run(s) made (finite values only)"]
    frac = f"{n_walked} of {n_ran} = {100 * n_walked / n_ran:.1f} %" if n_ran else "n/a (no run made)"
    lines.append(f"  fraction walked  {frac}")
    lines.append(f"  {'metric':<20s} {'n':>5s} {'mean':>11s} {'std':>11s} {'min':>11s} {'max':>11s}")
    for j, name in enumerate(data.metric_names):
        v = data.metrics[ran, j]
        v = v[np.isfinite(v)]
        if v.size:
            std = float(np.std(v, ddof=1)) if v.size > 1 else 0.0
            cells = [f"{x:11.4g}" for x in (v.mean(), std, v.min(), v.max())]
        else:
            cells = [f"{'-':>11s}"] * 4
        lines.append(f"  {name:<20s} {v.size:5d} " + " ".join(cells))
    if not data.metric_names:
        lines.append("  (no metrics recorded)")
    return lines


def _wrap(head: str, text: str, width: int = TEXT_WIDTH) -> list[str]:
    return textwrap.wrap(text, width, initial_indent=head, subsequent_indent=" " * len(head),
                         break_long_words=True) or [head.rstrip()]


def summary_lines(data: SweepData) -> list[str]:
    """The text block of the summary page."""
    a, s = data.attrs, data.spec
    counts = ", ".join(f"{data.counts[k]} {k}" for k in _status_order(data.counts)) or "none"
    runs = f"{data.n_runs}"
    if data.n_combinations > data.n_runs:
        runs += f" written of {data.n_combinations} combinations (a shortened sweep, e.g. --limit)"
    n_pending = data.counts.get(PENDING, 0)
    wall = data.wall_time[np.isfinite(data.wall_time)]
    width = max((len(ax.path) for ax in data.axes), default=0)
    complete = "yes" if data.complete else "NO"
    if data.n_combinations > data.n_runs:
        complete += f", of the {data.n_runs} runs written"
    lines = [
        f"sweep            {data.name}",
        *_wrap("description      ", data.description or "-"),
        *_wrap("base experiment  ", str(s.get("base", "?"))),
        *_wrap("overrides        ", ", ".join(map(str, s.get("overrides", []))) or "none"),
        f"combine          {data.combine}",
        f"seed             {a.get('seed', s.get('seed', '?'))}",
        "",
        "axes",
        *[line for i, ax in enumerate(data.axes)
          for line in _wrap(f"  [{i}] {ax.path:<{width}s}  ", ax.describe())],
        *_wrap("metrics          ", ", ".join(data.metric_names) or "none"),
        "",
        f"runs             {runs}",
        f"  made           {int(data.ran.sum())}" + (f", pending {n_pending}" if n_pending else ""),
        *_wrap("  per status     ", counts),
        f"complete         {complete} (file status: {a.get('status', '?')})",
        (f"wall time        {wall.sum():.4g} s in total, {wall.mean():.3g} s per run" if wall.size
         else "wall time        n/a"),
        "",
        *metric_statistics(data),
        "",
        "provenance",
        f"  walkctl        {a.get('walkctl_version', '?')}",
        f"  git revision   {a.get('git_revision', '?')}",
        f"  created        {a.get('created', '?')}",
        f"  file           {data.path.name}",
    ]
    return lines


# --------------------------------------------------------------------------- plotting helpers
