"""Figures of a walk (thesis Figs. 5.3b, 5.7, 5.8a and a summary page).

``report_walk(path)`` reads a result file written by ``walkctl simulate`` and
writes PNG and PDF figures next to it; the plotting helpers are in
:mod:`walkctl.report.figures`.
"""

from .walk import read_walk, report_walk

__all__ = ["read_walk", "report_walk"]
