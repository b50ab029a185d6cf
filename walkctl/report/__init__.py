"""Figures of walks (thesis Figs. 4.7-4.8, 5.3b, 5.7, 5.8a, 7.1-7.5 and a summary page) and of sweeps.

``report_walk(path)`` reads a result file written by ``walkctl simulate`` (or
``walkctl poincare``) and writes PNG and PDF figures next to it;
``report_sweep(path)`` does the same for a sweep file written by ``walkctl
sweep`` (heat maps, basin of attraction, Monte Carlo curves, failures);
``report_any(path)`` picks the report from the file's root attribute ``kind``
(walk, poincare, reference, sweep, saturation_study); ``report_comparison(paths, out)`` compares several walks in one
figure and a text table.  The plotting helpers are in
:mod:`walkctl.report.figures`, :mod:`walkctl.report.poincare_figures` and
:mod:`walkctl.report.sweep`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ..exceptions import ResultFileError
from ..io.results import file_kind
from .comparison import report_comparison
from .sweep import read_sweep, report_sweep
from .walk import FORMATS, read_walk, report_reference, report_study, report_walk


def is_sweep_file(path: str | Path) -> bool:
    """Whether ``path`` is a sweep file (root attribute ``kind = "sweep"``); False for a missing file."""
    try:
        return file_kind(path) == "sweep"
    except ResultFileError:
        return False


def report_any(path: str | Path, out_dir: Path | None = None, formats: Sequence[str] = FORMATS) -> list[Path]:
    """Draw the figures of a result file: :func:`report_sweep` for a sweep, else :func:`report_walk`.

    Parameters
    ----------
    path : str or Path
        A sweep file (root attribute ``kind = "sweep"``) or a walk written by
        ``walkctl simulate`` / ``walkctl poincare``.
    out_dir : Path, optional
        Directory for the figures; default: the result file's directory.
    formats : sequence of str
        ``png`` and/or ``pdf`` (default both).

    Returns
    -------
    list of Path
        The written files.

    Raises
    ------
    ResultFileError
        If the file is missing or unreadable.
    """
    kind = file_kind(path)
    if kind == "sweep":
        return report_sweep(path, out_dir, formats)
    if kind == "reference":
        return report_reference(path, out_dir, formats)
    if kind == "saturation_study":
        return report_study(path, out_dir, formats)
    return report_walk(path, out_dir, formats)


__all__ = ["is_sweep_file", "read_sweep", "read_walk", "report_any", "report_comparison", "report_sweep",
           "report_walk"]
