"""The robot before the walk: :func:`show_robot` and its :class:`RobotView` (``walkctl show-robot``)."""

from __future__ import annotations

import base64
import html
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Union, cast

import numpy as np

from ..exceptions import ConfigError
from ..io.experiment import LoadedExperiment
from ..report.robot_sheet import RobotSheet, robot_figure, robot_page, robot_sheet, sheet_tables
from ._common import checked_suffix

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..robots.base import Robot
    from ..robots.planar_biped import PlanarBiped

#: a robot: a block name (``"three_link_torso"``), a robot or experiment YAML file, a robot table or an
#: experiment as a mapping, or a loaded experiment
RobotLike = Union[str, "os.PathLike[str]", Mapping[str, Any], LoadedExperiment]
#: the suffixes :meth:`RobotView.save` writes
SAVE_SUFFIXES = (".png", ".pdf", ".svg", ".html")


class RobotView:
    """One robot at one posture: its tables, its figure and its page (see :mod:`walkctl.report.robot_sheet`).

    Attributes
    ----------
    sheet : RobotSheet
        Everything shown: segments, joints (angle, sign convention, range), motors (limits), total mass, centre
        of mass, the leg's inertia about the hip.
    robot : PlanarBiped
    q : ndarray
        The posture [rad].
    """

    def __init__(self, sheet: RobotSheet):
        self.sheet = sheet
        self.robot = sheet.robot
        self.q = sheet.q

    def __repr__(self) -> str:
        return (f"RobotView({self.sheet.name}: {len(self.sheet.segments)} segments, {self.sheet.total_mass:.4g} kg, "
                f"q = {np.array2string(self.q, precision=4)})")

    def tables(self) -> list[tuple[str, list[str], list[list[str]]]]:
        """(caption, headers, rows) of the segments, the joints, the actuators and the whole robot."""
        return sheet_tables(self.sheet)

    def figure(self) -> Figure:
        """The robot drawn at :attr:`q` with names, lengths, masses, centres of mass and joint angles."""
        return robot_figure(self.sheet)

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the figure (``.png``, ``.pdf``, ``.svg``) or the page (``.html``: the tables and the figure).

        Raises
        ------
        ConfigError
            For another suffix.
        """
        path = _check_suffix(path)
        if path.suffix.lower() == ".html":
            return robot_page(self.sheet).write(path)
        from ..numerics.atomic import atomic_path

        fig = self.figure()
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format=path.suffix[1:].lower(), dpi=110)
        return path

    def _repr_html_(self) -> str:
        from ..report.page import figure_png

        parts = [f"<p><b>{html.escape(self.sheet.name)}</b>: {html.escape(self.sheet.posture)}</p>"]
        for caption, headers, rows in self.tables():
            head = "".join(f"<th>{html.escape(h)}</th>" for h in headers)
            body = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>" for r in rows)
            parts.append(f"<table><caption>{html.escape(caption)}</caption>"
                         f"{'<tr>' + head + '</tr>' if head else ''}{body}</table>")
        png = base64.b64encode(figure_png(self.figure(), dpi=60)).decode("ascii")
        parts.append(f'<img alt="{html.escape(self.sheet.name, quote=True)}" src="data:image/png;base64,{png}">')
        return "".join(parts)


def _check_suffix(path: str | os.PathLike[str]) -> Path:
    return checked_suffix(path, SAVE_SUFFIXES, f"show-robot writes {', '.join(SAVE_SUFFIXES)} (the figure, or with "
                                               f".html the page of tables and the figure)")


def _posture(robot: Robot, q: Sequence[float] | None, what: str) -> np.ndarray | None:
    if q is None:
        return None
    arr = np.asarray(q, dtype=float).ravel()
    if arr.size != robot.n_dof or not np.isfinite(arr).all():
        raise ConfigError(f"{what}: q must be {robot.n_dof} finite joint angles [rad] in the order "
                          f"{', '.join(robot.joint_names)}; got {np.asarray(q).tolist()!r}.")
    return arr


def _is_experiment(data: object) -> bool:
    return isinstance(data, Mapping) and "robot" in data


def show_robot(robot: RobotLike, q: Sequence[float] | None = None, *, overrides: Sequence[str] = (),
               output: str | os.PathLike[str] | None = None) -> RobotView:
    """The robot of a table or an experiment at its initial posture (or at ``q``), before any walk.

    Parameters
    ----------
    robot : str, Path, mapping or LoadedExperiment
        A robot block name (``configs/robots/<name>.yaml``: ``"three_link_torso"``), a robot YAML file, an
        experiment file, a robot table or an experiment as a mapping, or a loaded experiment.
    q : sequence of float, optional
        Joint angles [rad] in the robot's order (``RobotView.robot.joint_names``). Default: an experiment's
        initial state (its reference at the start, with its initial errors; the reference is tuned, no controller
        designed), or for a table alone the start of a symmetric step of 0.4 leg lengths.
    overrides : sequence of str
        ``section.field=value`` for an experiment, as ``--set``.
    output : str or Path, optional
        Also write the figure or the page there (:meth:`RobotView.save`).

    Returns
    -------
    RobotView

    Raises
    ------
    ConfigError
        For an unknown block, an invalid table, a q of the wrong length, or an output suffix not written.
    TuningError
        If an experiment's reference cannot be tuned (give ``q`` to see its robot anyway).

    Examples
    --------
    >>> view = walkctl.show_robot("three_link_torso")
    >>> view.sheet.total_mass
    35.0
    """
    from .. import registry
    from ..experiment import initial_posture
    from ..io.experiment import load_robot_section
    from ..io.yaml_input import read_yaml
    from ._experiment import load_experiment

    if output is not None:
        _check_suffix(output)  # before anything is built
    if isinstance(robot, (str, os.PathLike)):
        path = Path(robot)
        data = read_yaml(path, "the robot or experiment file") if path.suffix in (".yaml", ".yml") and \
            path.is_file() else None
        name = path.stem
    else:
        data, name = robot, ""
    if isinstance(data, LoadedExperiment) or _is_experiment(data):
        loaded = load_experiment(robot if data is robot else path, overrides)
        name = name or loaded.config.name
        if q is None:
            built, q0 = initial_posture(loaded)
            sheet = robot_sheet(cast("PlanarBiped", built), q0, name=name, posture="the experiment's initial state")
            return _view(sheet, output)
        built = registry.make_from_config("robot", loaded.config.robot)
        given = "given posture"
    elif isinstance(data, Mapping):
        table = dict(data)
        kind = table.pop("kind", None)
        if kind is None:
            raise ConfigError("show_robot: a robot table needs kind: (e.g. planar_biped), or give an experiment "
                              "mapping with a robot: section.")
        built, name, given = registry.make("robot", str(kind), **table), str(data.get("name", "robot")), "given posture"
    else:
        built, given = load_robot_section(str(robot)), "given posture"
    arr = _posture(built, q, f"show_robot({name!r})")
    return _view(robot_sheet(cast("PlanarBiped", built), arr, name=name, posture=given if arr is not None else ""), output)


def _view(sheet: RobotSheet, output: str | os.PathLike[str] | None) -> RobotView:
    view = RobotView(sheet)
    if output is not None:
        view.save(output)
    return view
