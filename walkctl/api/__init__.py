"""The Python API: experiments in, typed results out, nothing written unless asked.

For notebooks and scripts; the command line (:mod:`walkctl.cli`) does the same from files::

    import walkctl

    exp = walkctl.load_experiment({"robot": "acrobot", "trajectory": "multi_step", "controller": "analytical"},
                                  ["simulation.steps=5"])
    walk = walkctl.simulate(exp)           # <Walk experiment: completed, 5 steps, 3.5 s, peak |tau| 91.1 N m>
    walk.to_dataframe()                    # one row per step (pandas)
    walk.to_xarray()                       # dimensions time, joint, actuator, step (xarray)
    walk.figure("torque")                  # a matplotlib Figure (the report's Fig. 5.8a)
    walk.save("walk.h5")                   # the file `walkctl simulate` writes
    walkctl.load("walk.h5")                # the same kind of object back

:func:`simulate`, :func:`poincare`, :func:`tune` and :func:`sweep` return a :class:`Walk`, :class:`Poincare`,
:class:`Reference` or :class:`Sweep`; :func:`load` reads any result file into the same objects. Every result holds
the data of its result file (``.data``: :class:`~walkctl.io.files.walk.WalkData` or
:class:`~walkctl.io.files.sweep.SweepData`, which every figure function of :mod:`walkctl.report` takes) and, when it
was computed in this process, the live objects (``.loaded``, ``.built``, ``.result``). ``output=None`` (the
default) writes nothing: the result file is made in memory by the same writer as the command line's, so
``.save(path)`` later writes exactly that file. :func:`poincare` and :func:`sweep` compute through the command
line's runners, which write a file; without ``output`` it goes to a private temporary directory that is removed
before they return.

``to_xarray()`` and ``to_dataframe()`` need the extra ``pip install "walkctl[api]"`` (xarray and pandas).
The reference is in ``docs/api.md``.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Union

from ..io.files.schema import file_kind
from ..io.files.study import read_study
from ..io.files.sweep import read_sweep
from ..io.files.walk import read_reference, read_walk
from ._experiment import ExperimentLike, load_experiment
from ._gait import GaitView, show_gait
from ._poincare import Poincare, poincare
from ._reference import Reference, tune
from ._robot import RobotLike, RobotView, show_robot
from ._study import SaturationStudy
from ._sweep import Sweep, sweep
from ._walk import XI_COMPONENTS as XI_COMPONENTS  # walkctl.api's constants too, as before (not in __all__)
from ._walk import XI_UNITS as XI_UNITS
from ._walk import Walk, simulate

# One private module per concept, each a result class and the function that makes it (their names are
# walkctl.api's): _experiment (ExperimentLike, load_experiment), _walk (Walk, simulate), _poincare (Poincare,
# poincare), _reference (Reference, tune), _robot (RobotView, show_robot), _gait (GaitView, show_gait), _sweep
# (Sweep, sweep), _study (SaturationStudy) and _common (the results' base class, the tables' helpers). This module
# re-exports them and reads any result file back (load).
__all__ = ["ExperimentLike", "GaitView", "Poincare", "Reference", "RobotLike", "RobotView", "SaturationStudy", "Sweep",
           "Walk", "load", "load_experiment", "poincare", "show_gait", "show_robot", "simulate", "sweep", "tune"]


Result = Union[Walk, Poincare, Reference, Sweep, SaturationStudy]


def load(path: str | os.PathLike[str]) -> Result:
    """Read any walkctl result file into its object.

    Parameters
    ----------
    path : str or Path
        A file of ``simulate`` (:class:`Walk`), ``poincare`` (:class:`Poincare`), ``tune-trajectory``
        (:class:`Reference`), ``sweep`` (:class:`Sweep`) or ``saturation-study`` (:class:`SaturationStudy`).

    Returns
    -------
    Walk, Poincare, Reference, Sweep or SaturationStudy

    Raises
    ------
    ResultFileError
        The file is missing, not walkctl's, damaged (a checksum fails) or incomplete.

    Examples
    --------
    >>> walkctl.load("results/acrobot_multi_step.h5")
    <Walk acrobot_multi_step: completed, 20 steps, 14.0 s, peak |tau| 91.1 N m>
    """
    path = Path(path)
    kind = file_kind(path)
    if kind == "sweep":
        return Sweep(read_sweep(path), path=path)
    if kind == "saturation_study":
        study = read_study(path)
        return SaturationStudy(study["columns"], study["thesis_limits"], path=path)
    if kind == "reference":
        return Reference(read_reference(path), path=path)
    data = read_walk(path)
    if data.poincare is not None:
        return Poincare(data, path=path)
    return Walk(data, path=path)
