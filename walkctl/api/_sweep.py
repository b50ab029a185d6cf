"""A grid or Monte Carlo study: :class:`Sweep` and :func:`sweep` (``walkctl sweep``), a sweep made from a sweep
file or mapping, or from an experiment and its axes."""

from __future__ import annotations

import dataclasses
import json
import os
import shutil
import tempfile
import warnings
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from ..exceptions import ConfigError
from ..io.experiment import LoadedExperiment
from ..io.files.sweep import SweepData, read_sweep, read_sweep_trajectories
from ._common import _count, _optional, _Result, _units_of
from ._experiment import ExperimentLike, load_experiment

if TYPE_CHECKING:
    import pandas
    import xarray
    from matplotlib.figure import Figure


class Sweep(_Result):
    """A sweep: what ``walkctl sweep`` writes.

    Attributes
    ----------
    data : SweepData
        The content of the sweep file; the figure functions of :mod:`walkctl.report.sweep` take it.
    path : Path or None
        The sweep file, if one was written or read.
    interrupted : str
        Why the sweep stopped early (empty if it ran to its end).
    """

    kind = "sweep"
    data: SweepData

    def __init__(self, data: SweepData, *, path: str | os.PathLike[str] | None = None, image: bytes | None = None,
                 trajectories: dict[int, dict[str, np.ndarray]] | None = None, interrupted: str = "") -> None:
        super().__init__(data, path=path, image=image)
        self._trajectories = trajectories
        self.interrupted = interrupted

    @property
    def n_runs(self) -> int:
        """Runs in the result (made or pending)."""
        return self.data.n_runs

    @property
    def counts(self) -> dict[str, int]:
        """Runs per status (``completed``, ``fell``, ``error``, ``pending``, ...)."""
        return dict(self.data.counts)

    @property
    def complete(self) -> bool:
        """Whether every run of the (possibly shortened) sweep was made."""
        return self.data.complete

    @property
    def axes(self) -> list[str]:
        """The swept config fields (dotted paths)."""
        return [a.path for a in self.data.axes]

    @property
    def metric_names(self) -> list[str]:
        """The metrics recorded per run (:data:`walkctl.analysis.metrics.METRICS`)."""
        return list(self.data.metric_names)

    @property
    def status(self) -> np.ndarray:
        """The status of each run."""
        return self.data.status

    @property
    def walked(self) -> np.ndarray:
        """Whether each run walked every step."""
        return self.data.walked

    def metric(self, name: str) -> np.ndarray:
        """The values of one metric, one per run."""
        return self.data.metric(name)

    @property
    def trajectories(self) -> dict[int, dict[str, np.ndarray]]:
        """The kept trajectories (``keep_trajectories``): run index -> ``{t, q, qd, tau, step}``."""
        if self._trajectories is None:
            self._trajectories = read_sweep_trajectories(self.path) if self.path is not None else {}
        return self._trajectories

    def _repr_figure_name(self) -> str:
        names = self._figure_functions()  # a picture of the runs, not the summary's text
        return next((n for n in ("heatmaps", "curves", "monte_carlo", "basin") if n in names), "")

    def _key_numbers(self) -> list[tuple[str, str]]:
        return [("runs", f"{self.n_runs} of {self.data.n_combinations}"),
                *((f"runs {k}", str(v)) for k, v in sorted(self.data.counts.items())),
                *((f"axis {a.path}", _count(len(a.values), "sample" if a.random else "value")) for a in self.data.axes)]

    def _summary(self) -> str:
        counts = ", ".join(f"{v} {k}" for k, v in sorted(self.data.counts.items()))
        axes = ", ".join(f"{a.path} ({_count(len(a.values), 'sample' if a.random else 'value')})"
                         for a in self.data.axes)
        total = self.data.n_combinations
        runs = f"{self.n_runs} of {total} runs" if total > self.n_runs else _count(self.n_runs, "run")
        return f"{runs} ({counts}); axes {axes}"

    def _figure_functions(self) -> dict[str, Callable[[Any], Figure]]:
        from ..report.sweep import FIGURES

        return {name: draw for name, (applies, draw) in FIGURES.items() if applies(self.data)}

    def _axis_values(self) -> dict[str, list[Any]]:
        d = self.data
        rows = [json.loads(p) if p else [] for p in d.params_json]
        out: dict[str, list[Any]] = {}
        for i, axis in enumerate(d.axes):
            if axis.numeric and d.params.shape[1] > i:
                out[axis.path] = d.params[:, i].tolist()
            else:
                values = [r[i] if i < len(r) else None for r in rows]
                out[axis.path] = [v if v is None or isinstance(v, (str, int, float)) else json.dumps(v)
                                  for v in values]
        return out

    def to_dataframe(self) -> pandas.DataFrame:
        """One row per run (index ``run``): the value of every axis (a column named by its path), every metric,
        ``status``, ``message`` and ``wall_time``; ``df.attrs["units"]`` gives the metrics' units.

        Returns
        -------
        pandas.DataFrame
        """
        pd = _optional("pandas", "to_dataframe()")
        d = self.data
        cols: dict[str, Any] = dict(self._axis_values())
        units: dict[str, str] = {}
        for j, name in enumerate(d.metric_names):
            cols[name] = d.metrics[:, j]
            desc = d.metric_descriptions[j] if j < len(d.metric_descriptions) else ""
            units[name] = _units_of(desc) or ("1" if name in ("steps_walked", "walked") else "")
        cols.update({"status": list(d.status), "message": list(d.message), "wall_time": d.wall_time})
        units["wall_time"] = "s"
        df = pd.DataFrame(cols, index=pd.RangeIndex(d.n_runs, name="run"))
        df.attrs["units"] = units
        df.attrs["name"] = self.name
        return df

    def to_xarray(self, grid: bool = False) -> xarray.Dataset:
        """The runs as an xarray Dataset.

        Parameters
        ----------
        grid : bool
            False: dimension ``run``, the axes as coordinates on it. True: one dimension per axis (named by its
            path), for a complete ``combine: product`` sweep of grid or list axes.

        Returns
        -------
        xarray.Dataset
            Metrics, ``status``, ``message``, ``wall_time``, each with a ``units`` attribute.

        Raises
        ------
        ValueError
            ``grid=True`` for a sweep that is no complete product of grid or list axes.
        """
        xr = _optional("xarray", "to_xarray()")
        df = self.to_dataframe()
        units = df.attrs["units"]
        descriptions = dict(zip(self.data.metric_names, self.data.metric_descriptions))
        ds = xr.Dataset.from_dataframe(df)
        ds = ds.set_coords(self.axes)
        for name in ds.data_vars:
            ds[name].attrs.update({"units": units.get(str(name), ""), "long_name": descriptions.get(str(name), "")})
        ds.attrs = {"name": self.name, "combine": self.data.combine, "complete": int(self.complete)}
        if grid:
            d = self.data
            if d.combine != "product" or any(a.random for a in d.axes) or not self.complete or \
                    d.n_runs != d.n_combinations:
                raise ValueError("grid=True needs a complete combine: product sweep of grid or list axes; this one is "
                                 f"{d.combine}, {d.n_runs} of {d.n_combinations} runs, axes "
                                 f"{', '.join(a.kind for a in d.axes)}.")
            if len(self.axes) == 1:
                ds = ds.swap_dims({"run": self.axes[0]}).drop_vars("run")
            else:
                ds = ds.drop_vars("run").set_index(run=self.axes).unstack("run")
        return ds


def _axes_list(axes: Mapping[str, Any] | Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Axes as the sweep file writes them: ``{path: [values]}``, ``{path: {grid: ...}}`` or a list of axes."""

    def plain(value: Any) -> Any:
        if hasattr(value, "tolist"):  # numpy arrays and scalars
            return value.tolist()
        if isinstance(value, Mapping):
            return {str(k): plain(v) for k, v in value.items()}
        if isinstance(value, (list, tuple)):
            return [plain(v) for v in value]
        return value

    if isinstance(axes, Mapping):
        out = []
        for path, spec in axes.items():
            spec = plain(spec)
            out.append({"path": str(path), **spec} if isinstance(spec, dict) else {"path": str(path), "values": spec})
        return out
    if isinstance(axes, (str, bytes)) or not isinstance(axes, Sequence):
        raise ConfigError(f"axes: expected a mapping path -> values or a list of axes, got {type(axes).__name__}.")
    return [plain(dict(a)) for a in axes]


def sweep(study: ExperimentLike, axes: Mapping[str, Any] | Sequence[Mapping[str, Any]] | None = None, *,
          overrides: Sequence[str] = (), metrics: Sequence[str] | None = None,
          combine: Literal["product", "zip"] | None = None, seed: int | None = None, name: str | None = None,
          keep_trajectories: bool | None = None, limit: int | None = None, workers: int | None = None,
          scheduler: str | None = None, output: str | os.PathLike[str] | None = None, resume: bool = False,
          fresh: bool = False, overwrite: bool = False, progress: bool = False) -> Sweep:
    """Run a grid or Monte Carlo study: ``walkctl sweep``.

    Either a sweep (a sweep file, or a mapping like its content) with ``axes=None``, or an experiment and its
    ``axes``, from which the sweep is made.

    Parameters
    ----------
    study : str, Path, mapping or LoadedExperiment
        A sweep file or mapping (``base``, ``axes``, ...; a relative ``base`` of a mapping is relative to the
        working directory, and may also be an experiment mapping); or, with ``axes``, the base experiment
        (see :func:`load_experiment`).
    axes : mapping or sequence of mappings, optional
        ``{"controller.theta": [5, 10], "simulation.initial_error.velocity": {"grid": {"start": 0, "stop": 0.1,
        "num": 3}}}``, or a list of axes as in a sweep file (``{"path": ..., "values": [...]}``, ``grid``,
        ``distribution``).
    overrides : sequence of str
        Overrides of the base experiment, applied before the axes (after the sweep's own).
    metrics : sequence of str, optional
        Metrics per run (default: the sweep's, else steps_walked, walked, peak_torque, rms_tracking_error);
        see :data:`walkctl.analysis.metrics.METRICS`.
    combine : {"product", "zip"}, optional
        How the axes combine (default: the sweep's, else product).
    seed : int, optional
        Seed of the Monte Carlo axes (default: the sweep's, else 0).
    name : str, optional
        The sweep's name (default: the sweep's, else the experiment's name with ``_sweep``).
    keep_trajectories : bool, optional
        Keep every run's trajectory (:attr:`Sweep.trajectories`).
    limit : int, optional
        Only the first ``limit`` runs.
    workers : int, optional
        Worker processes (default: all cores; 1 runs in this process).
    scheduler : str, optional
        ``"local"`` for a Dask LocalCluster, or ``tcp://host:port``.
    output : str or Path, optional
        The sweep file (default: a private temporary file, removed before this returns; :meth:`Sweep.save`
        writes it later).
    resume, fresh, overwrite : bool
        As ``--resume``, ``--fresh`` and ``--overwrite`` of ``walkctl sweep`` (with ``output``).
    progress : bool
        Show a progress bar.

    Returns
    -------
    Sweep
        A run that falls or fails is a result (its status and message), not an error. An interrupted sweep
        (Ctrl-C) returns the runs that finished, with a warning and ``interrupted`` set.

    Raises
    ------
    ConfigError
        A bad sweep, axis path or value, before any run.

    Examples
    --------
    >>> s = walkctl.sweep("experiments/acrobot_multi_step.yaml", {"controller.theta": [5, 10]},
    ...                   overrides=["simulation.steps=3"], workers=2)
    >>> s.to_dataframe()[["controller.theta", "walked"]]
    """
    from ..io.yaml_input import read_yaml
    from ..studies.sweep import load_sweep, run_sweep

    chosen = {"name": name, "metrics": None if metrics is None else list(metrics), "combine": combine, "seed": seed,
              "keep_trajectories": keep_trajectories}
    tmp = Path(tempfile.mkdtemp(prefix="walkctl-sweep-"))
    try:
        spec: dict[str, Any] | None
        if axes is not None:
            if isinstance(study, (str, os.PathLike)):  # the experiment file itself is the base: its blocks resolve
                base_name = load_experiment(study, overrides).config.name
                spec = {"base": str(Path(study).resolve()), "overrides": list(overrides)}
            else:
                loaded = load_experiment(study, overrides)
                base_name = loaded.config.name
                spec = {"base": _write_base(tmp, loaded), "overrides": []}
            spec.update({"name": f"{base_name}_sweep", "axes": _axes_list(axes)})
        elif isinstance(study, Mapping):
            spec = {str(k): v for k, v in study.items()}
            spec = _sweep_base(tmp, spec, Path.cwd(), overrides)
        elif isinstance(study, (str, os.PathLike)):
            if not overrides and all(v is None for v in chosen.values()):
                spec = None  # the sweep file as it is (its fingerprint, so resume works as on the command line)
            else:
                data = read_yaml(Path(study), "the sweep file")
                if not isinstance(data, dict):
                    raise ConfigError(f"{study}: a sweep file is a mapping (base, axes, ...).")
                spec = _sweep_base(tmp, {str(k): v for k, v in data.items()}, Path(study).parent, overrides)
        else:
            raise ConfigError("sweep(): give a sweep (file or mapping), or an experiment and its axes, e.g. "
                              "sweep(exp, {'controller.theta': [5, 10]}).")
        if spec is None:
            sweep_file = Path(study)  # type: ignore[arg-type]  # a path: the branch above
        else:
            import yaml

            spec.update({k: v for k, v in chosen.items() if v is not None})
            sweep_file = tmp / "sweep.yaml"
            sweep_file.write_text(yaml.safe_dump(spec, sort_keys=False), encoding="utf-8")
        loaded_sweep = load_sweep(sweep_file)
        target = Path(output) if output is not None else tmp / f"{loaded_sweep.spec.name}.h5"
        outcome = run_sweep(loaded_sweep, output=target, resume=resume, fresh=fresh, scheduler=scheduler,
                            workers=workers, limit=limit, progress=progress, overwrite=overwrite or output is None)
        if outcome.interrupted:
            warnings.warn(f"the sweep stopped early: {outcome.interrupted}; the result holds the runs that finished",
                          RuntimeWarning, stacklevel=2)
        data = read_sweep(outcome.path)
        trajectories = read_sweep_trajectories(outcome.path) if loaded_sweep.spec.keep_trajectories else None
        image = outcome.path.read_bytes()
        if output is None:
            data = dataclasses.replace(data, path=Path(f"{data.name}.h5"))
        return Sweep(data, path=outcome.path if output is not None else None, image=image, trajectories=trajectories,
                     interrupted=outcome.interrupted)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _sweep_base(directory: Path, spec: dict[str, Any], relative_to: Path, overrides: Sequence[str]) -> dict[str, Any]:
    """A sweep mapping with its base as an absolute file (an experiment mapping is written into ``directory``) and
    ``overrides`` after its own."""
    base = spec.get("base")
    if isinstance(base, (Mapping, LoadedExperiment)):
        spec["base"] = _write_base(directory, base)
    elif isinstance(base, (str, os.PathLike)):
        spec["base"] = str((relative_to / base).resolve())
    else:
        raise ConfigError(f"sweep: field 'base': expected an experiment file or mapping, got {type(base).__name__}.")
    spec["overrides"] = [*spec.get("overrides", []), *overrides]
    return spec


def _write_base(directory: Path, experiment: Mapping[str, Any] | LoadedExperiment) -> str:
    """The resolved experiment as a file, the base of a sweep made from memory (blocks already expanded)."""
    loaded = load_experiment(experiment)
    path = directory / "base.yaml"  # the experiment's name is in the file
    path.write_text(loaded.resolved_yaml(), encoding="utf-8")
    return str(path)
