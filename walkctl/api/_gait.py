"""An HZD gait before any walk: :func:`show_gait` and its :class:`GaitView` (``walkctl show-gait``)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

from ..exceptions import ConfigError
from ..report.gait_page import FIGURES, GaitSheet, gait_page, gait_sheet, number_rows
from ._common import checked_suffix

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: the suffixes :meth:`GaitView.save` writes
SAVE_SUFFIXES = (".html", ".png", ".pdf", ".svg")
FIGURE_NAMES = tuple(name for name, _, _ in FIGURES)


class GaitView:
    """A gait on its model robot: walkctl's numbers of its periodic orbit, its figures and its page.

    Attributes
    ----------
    sheet : GaitSheet
        The gait (:class:`~walkctl.trajectories.hzd_gait.HZDGait`), its block, its robot and
        :func:`~walkctl.trajectories.hzd_orbit.orbit_numbers`.
    numbers : dict
        ``sheet.numbers``: step length, time and speed, delta^2, zeta*, the peak motor torque and rate, the friction
        ratio, the least normal force, the clearance, the joint ranges' margin and both objectives.
    """

    def __init__(self, sheet: GaitSheet):
        self.sheet = sheet
        self.numbers = sheet.numbers

    def __repr__(self) -> str:
        v = self.numbers
        return (f"GaitView({self.sheet.name} on {self.sheet.block.robot}: {v['speed']:.3g} m/s, step "
                f"{v['step_length']:.3g} m in {v['step_time']:.3g} s, delta^2 {v['delta2']:.4g}, peak torque "
                f"{v['peak_torque']:.4g} N m)")

    def rows(self) -> list[list[str]]:
        """(quantity, value, limit) of the orbit, as the page's table."""
        return number_rows(self.sheet)

    def figure(self, name: str = "limits") -> Figure:
        """One of the page's figures: ``joints``, ``limits``, ``zero_dynamics`` or ``stick``."""
        for key, draw, _ in FIGURES:
            if key == name:
                return draw(self.sheet)
        raise ConfigError(f"figure {name!r}: a gait has the figures {', '.join(FIGURE_NAMES)}.")

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the page (``.html``: the numbers, the design record and every figure) or the ``limits`` figure
        (``.png``, ``.pdf``, ``.svg``)."""
        path = check_suffix(path)
        if path.suffix.lower() == ".html":
            return gait_page(self.sheet).write(path)
        from ..numerics.atomic import atomic_path

        with atomic_path(path) as tmp:
            self.figure("limits").savefig(tmp, format=path.suffix[1:].lower(), dpi=110)
        return path


def check_suffix(path: str | os.PathLike[str]) -> Path:
    """``path`` if show-gait writes its suffix, else a ConfigError naming the accepted ones."""
    return checked_suffix(path, SAVE_SUFFIXES, f"show-gait writes {', '.join(SAVE_SUFFIXES)} (the page with .html, "
                                               f"else the torques-against-limits figure)")


def show_gait(gait: str | os.PathLike[str], *, robot: str | None = None,
              output: str | os.PathLike[str] | None = None) -> GaitView:
    """An HZD gait on its model robot, from walkctl's own zero dynamics (no walk, no optimizer's number).

    Parameters
    ----------
    gait : str or Path
        A gait block name (``configs/gaits/<name>.yaml``: ``"rabbit_075"``), a gait file, or an experiment whose
        trajectory is an HZD gait.
    robot : str, optional
        The model robot (block name, robot file or experiment); default: the experiment's, or the block the gait
        names.
    output : str or Path, optional
        Also write the page or the figure there (:meth:`GaitView.save`).

    Returns
    -------
    GaitView

    Raises
    ------
    ConfigError
        An unknown gait or robot, a gait of another robot or not impact invariant, an output suffix not written.
    TuningError
        The gait has no periodic orbit on the robot.

    Examples
    --------
    >>> view = walkctl.show_gait("rabbit_075")
    >>> round(view.numbers["speed"], 3)
    0.75
    """
    from ..io.experiment import load_gait

    if output is not None:
        check_suffix(output)  # before anything is computed
    view = GaitView(gait_sheet(load_gait(str(gait), robot)))
    if output is not None:
        view.save(output)
    return view
