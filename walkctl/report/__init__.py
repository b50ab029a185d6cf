"""Figures of walks (thesis Figs. 4.7-4.8, 5.3b, 5.7, 5.8a, 7.1-7.5 and a summary page).

``report_walk(path)`` reads a result file written by ``walkctl simulate`` (or
``walkctl poincare``) and writes PNG and PDF figures next to it;
``report_comparison(paths, out)`` compares several walks in one figure and a
text table.  The plotting helpers are in :mod:`walkctl.report.figures` and
:mod:`walkctl.report.poincare_figures`.
"""

from .comparison import report_comparison
from .walk import read_walk, report_walk

__all__ = ["read_walk", "report_comparison", "report_walk"]
