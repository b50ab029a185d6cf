"""Experiments in: :func:`load_experiment`, which turns every form of experiment the API's functions take into a
loaded one, and where a run writes its result file."""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Union

from ..exceptions import ConfigError
from ..io.experiment import LoadedExperiment
from ..io.experiment import load_experiment as _load_experiment

#: an experiment: a YAML file, a mapping like a file's content (block names allowed), or a loaded one
ExperimentLike = Union[str, "os.PathLike[str]", Mapping[str, Any], LoadedExperiment]


def load_experiment(experiment: ExperimentLike, overrides: Sequence[str] = (), *,
                    source: str | os.PathLike[str] | None = None) -> LoadedExperiment:
    """Read, resolve and validate an experiment.

    Parameters
    ----------
    experiment : str, Path, mapping or LoadedExperiment
        A YAML file; or a mapping like a file's content, with block names (``{"robot": "acrobot",
        "trajectory": "multi_step", "controller": "analytical"}``); or an experiment loaded before (the
        ``overrides`` then apply on top of its own).
    overrides : sequence of str
        ``section.field=value`` like ``--set`` (``"controller.theta=15"``, ``"robot=compass_gait"``).
    source : str or Path, optional
        For a mapping: where its block names are looked up from (default: the working directory; the blocks
        shipped with walkctl are always found last).

    Returns
    -------
    LoadedExperiment
        ``.config`` (the validated model), ``.resolved_yaml()``, ``.source``, ``.overrides``.

    Raises
    ------
    ConfigError
        On a YAML error, an unknown block or plugin, an unknown or missing field, or a value out of bounds.

    Examples
    --------
    >>> exp = walkctl.load_experiment("experiments/acrobot_multi_step.yaml", ["simulation.steps=5"])
    >>> exp.config.simulation.steps
    5
    """
    if isinstance(overrides, str):
        raise ConfigError(f"overrides={overrides!r}: give a list of section.field=value strings, e.g. [{overrides!r}].")
    if isinstance(experiment, LoadedExperiment):
        if not overrides:
            return experiment
        # the overrides so far are assignments already applied: applied again they change nothing
        again = _load_experiment(experiment.config.model_dump(mode="json"), [*experiment.overrides, *overrides],
                                 source=experiment.source)
        return dataclasses.replace(again, file_steps=experiment.file_steps)  # the file's steps, not the dump's
    if isinstance(experiment, Mapping):
        return _load_experiment(dict(experiment), list(overrides), source=source)
    if isinstance(experiment, (str, os.PathLike)):
        return _load_experiment(experiment, list(overrides))
    raise ConfigError(f"experiment: expected a YAML file, a mapping or a loaded experiment, got "
                      f"{type(experiment).__name__}.")


def _output(loaded: LoadedExperiment, output: str | os.PathLike[str] | bool | None, suffix: str,
            overwrite: bool) -> Path | None:
    """Where a run writes: nothing (None, False), the experiment's ``output.path`` (True) or ``output``; checked
    before any compute like the command line's ``-o``."""
    from ..experiment import output_path

    if output is None or output is False:
        return None
    return output_path(loaded, None if output is True else Path(output), suffix, overwrite=overwrite)
