"""Figures of walks (thesis Figs. 4.7-4.8, 5.3b, 5.7, 5.8a, 7.1-7.5 and a summary page) and of sweeps.

``report_walk(path)`` reads a result file written by ``walkctl simulate`` (or
``walkctl poincare``) and writes PNG and PDF figures next to it;
``report_sweep(path)`` does the same for a sweep file written by ``walkctl
sweep`` (heat maps, basin of attraction, Monte Carlo curves, failures);
``report_any(path)`` picks one of the two from the file's root attribute
``kind``; ``report_comparison(paths, out)`` compares several walks in one
figure and a text table.  The plotting helpers are in
:mod:`walkctl.report.figures`, :mod:`walkctl.report.poincare_figures` and
:mod:`walkctl.report.sweep`.
"""

from __future__ import annotations

from pathlib import Path

import h5py

from .comparison import report_comparison
from .sweep import read_sweep, report_sweep
from .walk import read_walk, report_walk


def is_sweep_file(path: str | Path) -> bool:
    """Whether ``path`` is an HDF5 file with the root attribute ``kind = "sweep"``.

    A missing or unreadable file is not a sweep file (its report then fails
    with the walk report's error).
    """
    try:
        with h5py.File(path, "r") as f:
            kind = f.attrs.get("kind")
    except OSError:
        return False
    return (kind.decode() if isinstance(kind, bytes) else kind) == "sweep"


def report_any(path: str | Path, out_dir: Path | None = None) -> list[Path]:
    """Draw the figures of a result file: :func:`report_sweep` for a sweep, else :func:`report_walk`.

    Parameters
    ----------
    path : str or Path
        A sweep file (root attribute ``kind = "sweep"``) or a walk written by
        ``walkctl simulate`` / ``walkctl poincare``.
    out_dir : Path, optional
        Directory for the figures; default: the result file's directory.

    Returns
    -------
    list of Path
        The written files.

    Raises
    ------
    ResultFileError
        If the file is missing or unreadable.
    """
    if is_sweep_file(path):
        return report_sweep(path, out_dir)
    return report_walk(path, out_dir)


__all__ = ["is_sweep_file", "read_sweep", "read_walk", "report_any", "report_comparison", "report_sweep",
           "report_walk"]
