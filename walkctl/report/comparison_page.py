"""The page of a comparison (``walkctl report A B ...``): ``<out>.html`` beside the comparison's figures.

The verdicts of the walks side by side (status, how and where each ended, feasibility, peak torque, whether it
converges), the comparison figure and the overlays of q(t) and tau(t) embedded, and the tracking error right
after each impact as an HTML table; self-contained like every walkctl page (:mod:`walkctl.report.page`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..analysis.feasibility import from_dict
from ..simulation.result import count
from .animation import fall_note
from .page import Page
from .phase import walk_convergence

#: captions of the comparison's figures, by their suffix after ``<out>`` ("" : the comparison itself)
CAPTIONS = {"": "Tracking error ||xi - xi_ref|| right after each impact, and the steps each walk completed "
                 "(Figs. 4.7-4.8)",
            "_positions": "Every joint angle of every walk (Figs. 4.7-4.8)",
            "_torques": "The applied torque of every walk, per actuator (Figs. 4.7-4.8)"}


def comparison_page(walks: Sequence[Any], out: Path, written: Sequence[Path],
                    error_table: tuple[Sequence[str], Sequence[Sequence[str]]]) -> Page:
    """The page of the comparison of ``walks`` (:class:`walkctl.report.comparison.WalkSummary`) whose figures
    are ``written`` (the PNGs are embedded), for the output path ``out`` (no suffix); ``error_table``: (headers,
    rows) of :func:`walkctl.report.comparison.comparison_rows`."""
    page = Page(f"Comparison of {len(walks)} walks")
    rows = []
    for w in walks:
        data = w.data
        feas = from_dict(data.feasibility) if data is not None else None
        ended = fall_note(data) if data is not None else ""
        peak = f"{float(abs(data.tau).max()):.4g} N m" if data is not None and data.tau.size else "-"
        rows.append([w.label, w.status, ended or f"walked {count(w.steps_completed)}",
                     "not judged" if feas is None else feas.verdict(), peak,
                     walk_convergence(data).text if data is not None else "-", w.path.name])
    page.heading("The walks side by side")
    page.table(["walk", "status", "how it ended", "feasibility", "peak |tau|", "limit cycle", "file"], rows)
    page.heading("Figures")
    for p in written:
        if p.suffix == ".png":
            suffix = p.stem[len(out.name):] if p.stem.startswith(out.name) else p.stem
            page.figure(p.read_bytes(), CAPTIONS.get(suffix, suffix.strip("_").replace("_", " ")))
    headers, error_rows = error_table
    page.heading("Tracking error right after each impact")
    page.table(headers, error_rows)
    return page
