"""Figures of walks (thesis Figs. 4.7-4.8, 5.3b, 5.7, 5.8a, 7.1-7.5 and a summary page) and of sweeps.

``report_walk(path)`` reads a result file written by ``walkctl simulate`` (or
``walkctl poincare``) and writes PNG figures (PDF too with ``formats="both"``) next to it;
``report_sweep(path)`` does the same for a sweep file written by ``walkctl
sweep`` (heat maps, basin of attraction, Monte Carlo curves, failures);
``report_any(path)`` picks the report from the file's root attribute ``kind``
(walk, poincare, reference, sweep, saturation_study); ``report_comparison(paths, out)`` compares several walks in
figures (error norms, q(t) and tau(t) overlaid) and a text table; ``animate_walk(data, path)`` writes
the walk as a GIF or MP4.  Every report takes ``formats`` (png, pdf; default png) and ``style`` (a journal preset, a
matplotlib style or a style file).  The plotting helpers are in
:mod:`walkctl.report.figures`, :mod:`walkctl.report.poincare_figures` and
:mod:`walkctl.report.sweep`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from ..exceptions import ResultFileError
from ..io.files.schema import file_kind
from ..numerics.lazy import lazy_getattr
from .formats import DEFAULT_FORMATS, FORMATS, normalize_formats

if TYPE_CHECKING:
    from .animation import animate_walk
    from .comparison import report_comparison
    from .style import PRESETS, check_style, style_context
    from .sweep import read_sweep, report_sweep
    from .walk import read_walk, report_reference, report_study, report_walk

#: name -> the submodule that defines it: imported on first use (PEP 562), so that importing
#: :mod:`walkctl.report` (or :mod:`walkctl.report.formats`) does not import matplotlib
_LAZY = {"animate_walk": "animation", "report_comparison": "comparison", "PRESETS": "style",
         "check_style": "style", "style_context": "style", "read_sweep": "sweep", "report_sweep": "sweep",
         "read_walk": "walk", "report_reference": "walk", "report_study": "walk", "report_walk": "walk"}


__getattr__ = lazy_getattr(__name__, {k: f".{v}" for k, v in _LAZY.items()}, globals())


def is_sweep_file(path: str | Path) -> bool:
    """Whether ``path`` is a sweep file (root attribute ``kind = "sweep"``); False for a missing file."""
    try:
        return file_kind(path) == "sweep"
    except ResultFileError:
        return False


def report_any(path: str | Path, out_dir: Path | None = None, formats: str | Sequence[str] = DEFAULT_FORMATS,
               style: str | Path | None = None, poincare: str | Path | None = None) -> list[Path]:
    """Draw the figures of a result file: :func:`report_sweep` for a sweep, else :func:`report_walk`.

    Parameters
    ----------
    path : str or Path
        A sweep file (root attribute ``kind = "sweep"``) or a walk written by
        ``walkctl simulate`` / ``walkctl poincare``.
    out_dir : Path, optional
        Directory for the figures; default: the result file's directory.
    formats : str or sequence of str
        ``png`` and/or ``pdf`` (default ``png``), or ``both``; every report writes only these.
    style : str or Path, optional
        A preset (``journal-column``: 3.5 in wide, ``journal-page``: 7 in), a matplotlib style or a style
        file, applied to every figure (:mod:`walkctl.report.style`).

    Returns
    -------
    list of Path
        The written files.

    Raises
    ------
    ResultFileError
        If the file is missing or unreadable.
    ConfigError
        For an unknown format or style (checked before anything is drawn).
    """
    from .style import check_style
    from .sweep import report_sweep
    from .walk import report_reference, report_study, report_walk

    chosen = normalize_formats(formats)
    check_style(style)
    kind = file_kind(path)
    if kind == "sweep":
        return report_sweep(path, out_dir, chosen, style)
    if kind == "reference":
        return report_reference(path, out_dir, chosen, style)
    if kind == "saturation_study":
        return report_study(path, out_dir, chosen, style)
    return report_walk(path, out_dir, chosen, style, poincare=poincare)


__all__ = ["DEFAULT_FORMATS", "FORMATS", "PRESETS", "animate_walk", "check_style", "is_sweep_file", "normalize_formats",
           "read_sweep", "read_walk", "report_any", "report_comparison", "report_reference", "report_study",
           "report_sweep", "report_walk", "style_context"]
