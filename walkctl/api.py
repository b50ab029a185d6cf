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
the data of its result file (``.data``: :class:`~walkctl.io.results.WalkData` or
:class:`~walkctl.io.results.SweepData`, which every figure function of :mod:`walkctl.report` takes) and, when it
was computed in this process, the live objects (``.loaded``, ``.built``, ``.result``). ``output=None`` (the
default) writes nothing: the result file is made in memory by the same writer as the command line's, so
``.save(path)`` later writes exactly that file. :func:`poincare` and :func:`sweep` compute through the command
line's runners, which write a file; without ``output`` it goes to a private temporary directory that is removed
before they return.

``to_xarray()`` and ``to_dataframe()`` need the extra ``pip install "walkctl[api]"`` (xarray and pandas).
The reference is in ``docs/api.md``.
"""

from __future__ import annotations

import dataclasses
import importlib
import json
import math
import os
import re
import shutil
import tempfile
import warnings
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, Union

import numpy as np

from .exceptions import ConfigError, ResultFileError
from .io import results
from .io.experiment import LoadedExperiment
from .io.experiment import load_experiment as _load_experiment
from .io.results import SweepData, WalkData

if TYPE_CHECKING:
    import pandas
    import xarray
    from matplotlib.figure import Figure

    from .experiment import Built
    from .simulation import WalkResult
    from .trajectories.reference_step import ReferenceStep

#: an experiment: a YAML file, a mapping like a file's content (block names allowed), or a loaded one
ExperimentLike = Union[str, "os.PathLike[str]", Mapping[str, Any], LoadedExperiment]

__all__ = ["ExperimentLike", "Poincare", "Reference", "SaturationStudy", "Sweep", "Walk", "load", "load_experiment",
           "poincare", "simulate", "sweep", "tune"]

#: the components of xi (3.29) and their units
XI_COMPONENTS = ("p", "sigma", "sigma_dot", "sigma_ddot")
XI_UNITS = "rad, kg m^2/s, N m, N m/s (p, sigma, sigma', sigma'')"


# --------------------------------------------------------------------------- helpers
def _optional(module: str, what: str) -> Any:
    """Import an optional dependency of the API, or say how to install it."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise ImportError(f"{what} needs {module}, which is not installed. Install the API extra: "
                          f"pip install \"walkctl[api]\" (or: pip install {module}).") from exc


def _units_of(description: str) -> str:
    """The units in the last ``[...]`` of a description (``"peak torque [N m]"`` -> ``"N m"``), else ``""``."""
    found = re.findall(r"\[([^\[\]]+)\]", description)
    return found[-1] if found else ""


def _count(n: int, word: str) -> str:
    """``"1 step"``, ``"3 steps"``."""
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def _attrs(units: str, description: str) -> dict[str, str]:
    return {"units": units, "long_name": description}


def _pad(values: np.ndarray, n: int) -> np.ndarray:
    """``values`` (rows first) as float, cut or padded with NaN rows to ``n`` rows."""
    v = np.asarray(values, dtype=float)
    if len(v) >= n:
        return v[:n]
    out = np.full((n, *v.shape[1:]), np.nan)
    out[:len(v)] = v
    return out


def _output(loaded: LoadedExperiment, output: str | os.PathLike[str] | bool | None, suffix: str,
            overwrite: bool) -> Path | None:
    """Where a run writes: nothing (None, False), the experiment's ``output.path`` (True) or ``output``; checked
    before any compute like the command line's ``-o``."""
    from .experiment import output_path

    if output is None or output is False:
        return None
    return output_path(loaded, None if output is True else Path(output), suffix, overwrite=overwrite)


@contextmanager
def _reference_file(reference: str | os.PathLike[str] | Reference | None) -> Iterator[Path | None]:
    """A file holding ``reference`` for :func:`walkctl.experiment.build` (a temporary one for an in-memory
    :class:`Reference`, removed afterwards)."""
    if reference is None:
        yield None
    elif isinstance(reference, Reference):
        if reference.path is not None and reference.path.is_file():
            yield reference.path
        else:
            with tempfile.TemporaryDirectory(prefix="walkctl-") as tmp:
                yield results.write_image(Path(tmp) / "reference.h5", reference.image())
    else:
        yield Path(reference)


# --------------------------------------------------------------------------- results
class _Result:
    """What every result has: its data, its file (in memory or on disk) and its figures."""

    kind = "result"
    data: Any

    def __init__(self, data: Any, *, path: str | os.PathLike[str] | None = None, image: bytes | None = None) -> None:
        self.data = data
        self.path = None if path is None else Path(path)
        self._image = image

    @property
    def name(self) -> str:
        """The experiment's (or sweep's) name."""
        return str(getattr(self.data, "name", "") or (self.path.stem if self.path is not None else ""))

    def _summary(self) -> str:
        return ""

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name}: {self._summary()}>"

    # ----------------------------------------------------------------- files
    def image(self) -> bytes:
        """The bytes of the result file (the file :meth:`save` writes)."""
        if self._image is None:
            if self.path is None:
                raise ResultFileError(f"{self!r} holds no result file to save.")
            self._image = self.path.read_bytes()
        return self._image

    def save(self, path: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
        """Write the result file (HDF5, atomically): the file the command line writes for this run.

        Parameters
        ----------
        path : str or Path
            The file to write (``.h5``).
        overwrite : bool
            Replace an existing file.

        Returns
        -------
        Path
            ``path``; :func:`load` reads it back.

        Raises
        ------
        ConfigError
            If ``path`` is a directory, or exists and ``overwrite`` is false.
        """
        target = Path(path)
        if target.is_dir():
            raise ConfigError(f"{target}: a directory; give a file name (.h5).")
        if target.exists() and not overwrite:
            raise ConfigError(f"{target} exists; pass overwrite=True to replace it.")
        return results.write_image(target, self.image())

    # ----------------------------------------------------------------- figures
    def _figure_functions(self) -> dict[str, Callable[[Any], Figure]]:
        return {}

    @property
    def figure_names(self) -> list[str]:
        """The figures :meth:`figure` can draw for this result (those ``walkctl report`` draws for its file)."""
        return list(self._figure_functions())

    def figure(self, name: str) -> Figure:
        """Draw one report figure.

        Parameters
        ----------
        name : str
            One of :attr:`figure_names`, e.g. ``"positions_velocities"``, ``"torque"``, ``"stick_figures"`` or
            ``"summary"`` for a walk, ``"heatmaps"`` or ``"curves"`` for a sweep.

        Returns
        -------
        matplotlib.figure.Figure

        Raises
        ------
        ValueError
            For a figure this result has not.
        """
        functions = self._figure_functions()
        if name not in functions:
            raise ValueError(f"no figure {name!r} for this {self.kind}; available: {', '.join(functions)}")
        return functions[name](self.data)

    def figures(self, names: Sequence[str] | None = None) -> dict[str, Figure]:
        """Draw report figures (all of :attr:`figure_names`, or ``names``).

        Returns
        -------
        dict
            Figure name -> matplotlib Figure.
        """
        return {name: self.figure(name) for name in (names if names is not None else self.figure_names)}

    def save_figures(self, directory: str | os.PathLike[str], *, names: Sequence[str] | None = None,
                     formats: Sequence[str] = ("png",), stem: str | None = None) -> list[Path]:
        """Draw figures and write them as ``<directory>/<stem>_<figure>.<format>``.

        Parameters
        ----------
        directory : str or Path
            Created if missing.
        names : sequence of str, optional
            Figures to draw (default: all of :attr:`figure_names`).
        formats : sequence of str
            ``png`` and/or ``pdf``.
        stem : str, optional
            File name prefix (default: the result file's stem, else the name).

        Returns
        -------
        list of Path
            The written files.
        """
        from .report.walk import save_figure

        bad = [f for f in formats if f not in ("png", "pdf")]
        if bad:
            raise ValueError(f"formats: {bad[0]!r}; accepted are png and pdf.")
        out = Path(directory)
        out.mkdir(parents=True, exist_ok=True)
        prefix = stem or (self.path.stem if self.path is not None else self.name or self.kind)
        written: list[Path] = []
        for name in (names if names is not None else self.figure_names):
            written += save_figure(self.figure(name), out / f"{prefix}_{name}", formats)
        return written


def _file_attrs(data: WalkData, name: str) -> dict[str, Any]:
    """The root attributes of a result file worth carrying into an xarray Dataset."""
    keep = ("kind", "status", "message", "steps_completed", "walkctl_version", "schema_version", "created", "config",
            "overrides")
    return {"name": name, **{k: data.attrs[k] for k in keep
                             if k in data.attrs and isinstance(data.attrs[k], (str, int, float))}}


class Walk(_Result):
    """A walk: what ``walkctl simulate`` writes, in memory.

    Attributes
    ----------
    data : WalkData
        The content of the result file; every figure function of :mod:`walkctl.report.walk` takes it.
    path : Path or None
        The result file, if one was written or read.
    loaded : LoadedExperiment or None
        The experiment, when the walk was computed in this process.
    built : Built or None
        Its robot, reference, controller, observer and saturation (:func:`walkctl.experiment.build`).
    result : WalkResult or None
        The simulation's own result object (:class:`walkctl.simulation.WalkResult`).
    """

    kind = "walk"
    data: WalkData

    def __init__(self, data: WalkData, *, path: str | os.PathLike[str] | None = None, image: bytes | None = None,
                 loaded: LoadedExperiment | None = None, built: Built | None = None,
                 result: WalkResult | None = None) -> None:
        super().__init__(data, path=path, image=image)
        self.loaded = loaded
        self.built = built
        self.result = result

    @property
    def status(self) -> str:
        """``completed``, or why the walk ended (``fell``, ``no_impact``, ...)."""
        return self.data.status

    @property
    def message(self) -> str:
        """Why the walk ended, in words."""
        return str(self.data.attrs.get("message", ""))

    @property
    def success(self) -> bool:
        """Whether every step was walked."""
        return self.status == "completed"

    @property
    def steps(self) -> int:
        """Steps walked (impacts)."""
        return int(self.data.attrs.get("steps_completed", len(self.data.impacts["t"])))

    @property
    def duration(self) -> float:
        """Simulated time [s]."""
        t = self.data.simulation["t"]
        return float(t[-1] - t[0]) if t.size else 0.0

    @property
    def peak_torque(self) -> float:
        """Largest applied |tau| over the walk [N m] (NaN without samples)."""
        tau = self.data.simulation["tau"]
        return float(np.max(np.abs(tau))) if tau.size else math.nan

    @property
    def config(self) -> dict[str, Any]:
        """The resolved experiment (blocks expanded, overrides applied, defaults filled)."""
        return self.data.config

    @property
    def joint_names(self) -> list[str]:
        """The joints, in coordinate order (q1 the stance ankle, q2 the hip, ...)."""
        return self.data.joint_names

    @property
    def actuated_joints(self) -> list[str]:
        """The joints driven by a motor, in the order of the columns of ``tau``."""
        return self.data.actuated_joints

    @property
    def t(self) -> np.ndarray:
        """Sample times [s], shape (N,)."""
        return self.data.simulation["t"]

    @property
    def q(self) -> np.ndarray:
        """Joint angles [rad], shape (N, n)."""
        return self.data.simulation["q"]

    @property
    def qd(self) -> np.ndarray:
        """Joint rates [rad/s], shape (N, n)."""
        return self.data.simulation["qd"]

    @property
    def tau(self) -> np.ndarray:
        """Applied torques [N m], shape (N, m)."""
        return self.data.simulation["tau"]

    def _summary(self) -> str:
        return (f"{self.status}, {_count(self.steps, 'step')}, {self.duration:.1f} s, "
                f"peak |tau| {self.peak_torque:.3g} N m")

    def _figure_functions(self) -> dict[str, Callable[[Any], Figure]]:
        from .report.observer_figures import observer_figures
        from .report.walk import FIGURES, POINCARE_FIGURES, mu_figures

        return {**FIGURES, **(POINCARE_FIGURES if self.data.poincare is not None else {}), **mu_figures(self.data),
                **observer_figures(self.data)}

    # ----------------------------------------------------------------- tables
    def _n_steps(self) -> int:
        sim, d = self.data.simulation, self.data
        n = int(sim["step"].max()) + 1 if sim["step"].size else 0
        return max([n, len(d.impacts["t"])] + [len(v) for v in d.analysis.values()])

    def _reference_at_samples(self) -> tuple[np.ndarray, np.ndarray]:
        """The reference's q and qd at each sample's controller clock ``t_step`` (the end values held past T)."""
        ref, sim = self.data.reference, self.data.simulation
        n = sim["q"].shape[1] if sim["q"].ndim == 2 else 0
        if not ref["t"].size or ref["q"].shape[-1] != n:
            return np.full(sim["q"].shape, np.nan), np.full(sim["q"].shape, np.nan)
        tq = sim["t_step"]
        q = np.column_stack([np.interp(tq, ref["t"], ref["q"][:, j]) for j in range(n)]).reshape(-1, n)
        qd = np.column_stack([np.interp(tq, ref["t"], ref["qd"][:, j]) for j in range(n)]).reshape(-1, n)
        return q, qd

    def _step_columns(self) -> tuple[dict[str, np.ndarray], dict[str, str]]:
        """Per-step columns (each of length :meth:`_n_steps`) and their descriptions with units."""
        from .analysis.hypotheses import HYPOTHESIS_METRICS

        d, sim = self.data, self.data.simulation
        n = self._n_steps()
        steps = sim["step"].astype(int) if sim["step"].size else np.zeros(0, int)
        q_ref, _ = self._reference_at_samples()
        err = np.linalg.norm(sim["q"] - q_ref, axis=1) if sim["q"].size else np.zeros(0)
        tau = np.abs(sim["tau"]).reshape(len(sim["t"]), -1) if sim["tau"].size else np.zeros((len(sim["t"]), 0))
        rms = np.full(n, np.nan)
        peak = np.full(n, np.nan)
        for k in range(n):
            mask = steps == k
            if mask.any():
                rms[k] = float(np.sqrt(np.mean(err[mask] ** 2)))
                if tau.shape[1]:
                    peak[k] = float(tau[mask].max())
        a = d.analysis

        def norms(name: str) -> np.ndarray:
            v = np.asarray(a.get(name, np.zeros((0, 4))), dtype=float)
            return np.linalg.norm(v.reshape(len(v), -1), axis=1) if v.size else np.zeros(0)

        cols = {
            "impact_time": _pad(d.impacts["t"], n),
            "duration": _pad(a.get("step_durations", np.zeros(0)), n),
            "rms_tracking_error": rms,
            "peak_torque": peak,
            "xi_error_after_impact": _pad(norms("xi_error_after_impact"), n),
            "xi_error_before_impact": _pad(norms("xi_error_before_impact"), n),
            "swing_foot_clearance": _pad(a.get("swing_foot_clearance", np.zeros(0)), n),
            **{k: _pad(a.get(k, np.zeros(0)), n) for k in HYPOTHESIS_METRICS},
        }
        described = {
            "impact_time": "time of the step's impact [s]",
            "duration": "time from the previous impact (or the start) to the step's impact [s]",
            "rms_tracking_error": "RMS over the step of ||q - q_ref(t_step)|| [rad]",
            "peak_torque": "largest |applied torque| in the step [N m]",
            "xi_error_after_impact": "||xi - xi_ref(0)|| right after the step's impact, xi of (3.29) in mixed units [1]",
            "xi_error_before_impact": "||xi - xi_ref(t)|| just before the step's impact, xi of (3.29) in mixed units "
                                      "[1]",
            "swing_foot_clearance": "lowest swing-foot height away from lift-off and touch-down [m]",
            **HYPOTHESIS_METRICS,
        }
        return cols, described

    def to_dataframe(self, what: Literal["steps", "samples"] = "steps") -> pandas.DataFrame:
        """The walk as a pandas table.

        Parameters
        ----------
        what : {"steps", "samples"}
            ``steps``: one row per step (index ``step``): ``impact_time``, ``duration``, ``rms_tracking_error``,
            ``peak_torque``, the norms of the xi errors after and before each impact, ``swing_foot_clearance`` and
            the hypotheses of section 2.2 (NaN where a step has no value, e.g. the unfinished last step of a fall).
            ``samples``: one row per sample (index ``time``): ``step``, ``t_step``, ``q_<joint>``, ``qd_<joint>``,
            ``tau_<actuator>``, ``tau_requested_<actuator>``.

        Returns
        -------
        pandas.DataFrame
            ``df.attrs["units"]`` maps each column to its units.
        """
        pd = _optional("pandas", "to_dataframe()")
        if what == "steps":
            cols, described = self._step_columns()
            df = pd.DataFrame(cols, index=pd.RangeIndex(self._n_steps(), name="step"))
            df.attrs["units"] = {k: _units_of(described[k]) for k in cols}
            df.attrs["descriptions"] = {k: described[k] for k in cols}
        elif what == "samples":
            sim = self.data.simulation
            data: dict[str, Any] = {"step": sim["step"].astype(int), "t_step": sim["t_step"]}
            units = {"step": "1", "t_step": "s"}
            for j, name in enumerate(self.joint_names):
                data[f"q_{name}"], units[f"q_{name}"] = sim["q"][:, j], "rad"
                data[f"qd_{name}"], units[f"qd_{name}"] = sim["qd"][:, j], "rad/s"
            for j, name in enumerate(self.actuated_joints):
                data[f"tau_{name}"], units[f"tau_{name}"] = sim["tau"][:, j], "N m"
                data[f"tau_requested_{name}"], units[f"tau_requested_{name}"] = sim["tau_requested"][:, j], "N m"
            df = pd.DataFrame(data, index=pd.Index(sim["t"], name="time"))
            df.attrs["units"] = units
        else:
            raise ValueError(f"what={what!r}: accepted are 'steps' and 'samples'.")
        df.attrs["name"] = self.name
        return df

    def to_xarray(self) -> xarray.Dataset:
        """The walk as an xarray Dataset with named dimensions and ``units`` attributes.

        Dimensions: ``time`` (samples), ``joint``, ``actuator`` (the actuated joints), ``step`` (one per step) and
        ``xi`` (the components p, sigma, sigma', sigma'' of (3.29)). Variables on ``time``: ``q``, ``qd``,
        ``q_reference``, ``qd_reference`` (the reference at the controller's clock, its end values held past T),
        ``tau``, ``tau_requested``, ``step_index``, ``t_step`` (and with an observer ``q_hat``, ``qd_hat``);
        on ``step``: the columns of :meth:`to_dataframe` and ``q_minus``, ``qd_minus``, ``q_plus``,
        ``qd_plus`` (the state at each impact) and the xi errors per component.

        Returns
        -------
        xarray.Dataset
        """
        xr = _optional("xarray", "to_xarray()")
        d, sim, imp = self.data, self.data.simulation, self.data.impacts
        n_steps = self._n_steps()
        q_ref, qd_ref = self._reference_at_samples()
        tv = ("time",)
        tj = ("time", "joint")
        ta = ("time", "actuator")
        data_vars: dict[str, Any] = {
            "q": (tj, sim["q"], _attrs("rad", "joint angles (q1 absolute from the vertical, the others relative)")),
            "qd": (tj, sim["qd"], _attrs("rad/s", "joint rates")),
            "q_reference": (tj, q_ref, _attrs("rad", "reference joint angles at the controller's clock t_step")),
            "qd_reference": (tj, qd_ref, _attrs("rad/s", "reference joint rates at the controller's clock t_step")),
            "tau": (ta, sim["tau"], _attrs("N m", "applied torques")),
            "tau_requested": (ta, sim["tau_requested"], _attrs("N m", "torques requested by the controller")),
            "step_index": (tv, sim["step"].astype(int), _attrs("1", "index of the step each sample belongs to")),
            "t_step": (tv, sim["t_step"], _attrs("s", "time since the last impact (the controller's clock)")),
        }
        n = len(sim["t"])
        for name, units in (("q_hat", "rad"), ("qd_hat", "rad/s")):
            if len(sim[name]) == n and n and sim[name].shape[1:] == sim["q"].shape[1:]:
                data_vars[name] = (tj, sim[name], _attrs(units, f"the observer's estimate of {name[:-4]}"))
        cols, described = self._step_columns()
        for key, values in cols.items():
            data_vars[key] = (("step",), values, _attrs(_units_of(described[key]), described[key]))
        for key, units, what in (("q_minus", "rad", "joint angles just before the step's impact"),
                                 ("qd_minus", "rad/s", "joint rates just before the step's impact"),
                                 ("q_plus", "rad", "joint angles after the impact and the relabeling"),
                                 ("qd_plus", "rad/s", "joint rates after the impact and the relabeling")):
            if imp[key].ndim == 2 and imp[key].shape[1] == sim["q"].shape[1]:
                data_vars[key] = (("step", "joint"), _pad(imp[key], n_steps), _attrs(units, what))
        for key in ("xi_error_after_impact", "xi_error_before_impact"):
            v = d.analysis.get(key)
            if v is not None and v.ndim == 2 and v.shape[1] == 4:
                data_vars[f"{key}_components"] = (("step", "xi"), _pad(v, n_steps),
                                                  _attrs(XI_UNITS, f"{described[key].split(',')[0]}, per component"))
        coords = {"time": ("time", sim["t"], _attrs("s", "time")),
                  "joint": ("joint", self.joint_names), "actuator": ("actuator", self.actuated_joints),
                  "step": ("step", np.arange(n_steps), _attrs("1", "step index (0-based)")),
                  "xi": ("xi", list(XI_COMPONENTS))}
        return xr.Dataset(data_vars, coords=coords, attrs=_file_attrs(self.data, self.name))


class Poincare(Walk):
    """A Poincaré analysis: what ``walkctl poincare`` writes; the walk is its long walk.

    Attributes
    ----------
    analysis : PoincareResult or None
        The fixed-point search's own result (:class:`walkctl.analysis.poincare.PoincareResult`), when computed in
        this process.
    """

    kind = "poincare"

    def __init__(self, data: WalkData, *, analysis: Any = None, **kwargs: Any) -> None:
        super().__init__(data, **kwargs)
        if data.poincare is None:
            raise ResultFileError(f"{self.path or 'the result'}: no /poincare group (not a Poincaré result).")
        self.poincare = data.poincare
        self.analysis = analysis

    @property
    def converged(self) -> bool:
        """Whether Newton's method found the fixed point."""
        return self.poincare.converged

    @property
    def stable(self) -> bool:
        """Whether the fixed point is stable (spectral radius below 1)."""
        return self.poincare.stable

    @property
    def spectral_radius(self) -> float:
        """Largest |eigenvalue| of the Jacobian at the fixed point (NaN without one)."""
        return self.poincare.spectral_radius

    @property
    def fixed_point(self) -> np.ndarray:
        """The fixed point in section coordinates."""
        return self.poincare.fixed_point

    @property
    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of the return map's Jacobian at the fixed point (complex)."""
        return self.poincare.eigenvalues

    @property
    def jacobian(self) -> np.ndarray:
        """Jacobian of the return map at the fixed point (central differences), shape (d, d)."""
        return self.poincare.jacobian

    @property
    def fitted_rate(self) -> float:
        """Fitted rate of the long walk's distance to the fixed point per step."""
        return self.poincare.fitted_rate

    def _summary(self) -> str:
        p = self.poincare
        if not p.converged:
            return f"no fixed point ({p.message[:80]}), long walk {_count(self.steps, 'step')}"
        verdict = "stable" if p.stable else "unstable"
        return (f"{verdict}, spectral radius {p.spectral_radius:.4g} ({p.section_label}), "
                f"long walk {_count(self.steps, 'step')}")

    def to_xarray(self) -> xarray.Dataset:
        """The long walk (:meth:`Walk.to_xarray`) plus the analysis.

        Adds the dimensions ``coordinate`` (of the section), ``coordinate_from`` (the Jacobian's columns),
        ``eigenvalue`` and ``return`` (the long walk's returns to the section), with ``fixed_point``,
        ``jacobian``, ``eigenvalue_real``, ``eigenvalue_imag``, ``eigenvalue_modulus``, ``distance`` (to the
        fixed point) and the attributes ``spectral_radius``, ``stable``, ``converged``, ``section``.

        Returns
        -------
        xarray.Dataset
        """
        ds = super().to_xarray()
        p = self.poincare
        ev = np.asarray(p.eigenvalues, dtype=complex)
        d = len(p.fixed_point)
        if p.fixed_point.size:
            ds["fixed_point"] = (("coordinate",), p.fixed_point, _attrs("rad, rad/s", "fixed point on the section"))
            if p.jacobian.shape == (d, d):
                ds["jacobian"] = (("coordinate", "coordinate_from"), p.jacobian,
                                  _attrs("1", "Jacobian of the return map at the fixed point"))
        if ev.size:
            ds["eigenvalue_real"] = (("eigenvalue",), ev.real, _attrs("1", "eigenvalues of the Jacobian, real part"))
            ds["eigenvalue_imag"] = (("eigenvalue",), ev.imag, _attrs("1", "eigenvalues of the Jacobian, imaginary "
                                                                           "part"))
            ds["eigenvalue_modulus"] = (("eigenvalue",), np.abs(ev), _attrs("1", "|eigenvalue|"))
        if p.distance.size:
            ds["distance"] = (("return",), p.distance, _attrs("1", "distance of the long walk to the fixed point at "
                                                                  "each return to the section (section coordinates)"))
        ds.attrs.update({"spectral_radius": float(p.spectral_radius), "stable": int(p.stable),
                         "converged": int(p.converged), "section": p.section_label,
                         "fitted_rate": float(p.fitted_rate)})
        return ds


class Reference(_Result):
    """A tuned reference step: what ``walkctl tune-trajectory`` writes.

    Attributes
    ----------
    step : ReferenceStep or None
        The reference itself (q, qd, xi, w, tau_ref, mu as functions of time), when tuned in this process.
    """

    kind = "reference"
    data: WalkData

    def __init__(self, data: WalkData, *, path: str | os.PathLike[str] | None = None, image: bytes | None = None,
                 loaded: LoadedExperiment | None = None, step: ReferenceStep | None = None) -> None:
        super().__init__(data, path=path, image=image)
        self.loaded = loaded
        self.step = step

    @property
    def period(self) -> float:
        """The step time T [s]."""
        return float(self.data.step_time or math.nan)

    @property
    def step_length(self) -> float:
        """The step length D [m]."""
        return float(self.data.design.get("step_length", math.nan))

    @property
    def xi2_0(self) -> float:
        """The tuned xi2(0) = sigma(0)."""
        return float(self.data.design.get("xi2_0", math.nan))

    @property
    def t(self) -> np.ndarray:
        """Reference times over [0, T] [s]."""
        return self.data.reference["t"]

    @property
    def q(self) -> np.ndarray:
        """Reference joint angles [rad], shape (N, n) (constrained joints on their constraints)."""
        return self.data.reference["q"]

    @property
    def qd(self) -> np.ndarray:
        """Reference joint rates [rad/s], shape (N, n)."""
        return self.data.reference["qd"]

    @property
    def tau(self) -> np.ndarray:
        """The reference input u of the generalized Acrobot [N m]."""
        return self.data.reference["tau"]

    def _summary(self) -> str:
        tau = self.tau
        span = f", tau_ref in [{tau.min():.3g}, {tau.max():.3g}] N m" if tau.size else ""
        kind = self.data.design.get("kind", "?")
        return f"{kind}, step {self.step_length:.3g} m in {self.period:.3g} s, xi2(0) = {self.xi2_0:.6g}{span}"

    def _figure_functions(self) -> dict[str, Callable[[Any], Figure]]:
        from .report import figures as F
        from .report.walk import mu_figures

        def title(what: str) -> str:
            return f"{self.name}: {what}" if self.name else what

        def positions(data: WalkData) -> Figure:
            ref = data.reference
            return F.plot_positions_velocities(ref["t"], ref["q"], ref["qd"], ref["q"], ref["qd"], np.zeros(0),
                                               title=title("reference step"), joint_names=self.reference_joints)

        def torque(data: WalkData) -> Figure:
            ref = data.reference
            return F.plot_torque(ref["t"], ref["tau"], ref["tau"], np.zeros(0),
                                 title=title("reference input u of the generalized Acrobot"))

        return {"reference": positions, "reference_torque": torque, **mu_figures(self.data)}

    @property
    def reference_joints(self) -> list[str]:
        """The joints of the reference's robot, in coordinate order."""
        n = self.q.shape[1] if self.q.ndim == 2 else 0
        return list(self.data.geometry.get("joints") or [f"q{j + 1}" for j in range(n)])

    def to_dataframe(self) -> pandas.DataFrame:
        """The reference sampled over [0, T], one row per sample (index ``time``): ``q_<joint>``, ``qd_<joint>``,
        the input ``u_<i>`` and ``mu1`` .. ``mu3``; ``df.attrs["units"]`` gives the units.

        Returns
        -------
        pandas.DataFrame
        """
        pd = _optional("pandas", "to_dataframe()")
        ref = self.data.reference
        data: dict[str, Any] = {}
        units: dict[str, str] = {}
        for j, name in enumerate(self.reference_joints):
            data[f"q_{name}"], units[f"q_{name}"] = ref["q"][:, j], "rad"
            data[f"qd_{name}"], units[f"qd_{name}"] = ref["qd"][:, j], "rad/s"
        for j in range(ref["tau"].shape[1] if ref["tau"].ndim == 2 else 0):
            data[f"u_{j + 1}"], units[f"u_{j + 1}"] = ref["tau"][:, j], "N m"
        mu = self.data.mu
        if mu is not None and mu.mu.shape == (len(ref["t"]), 3):
            for i in range(3):
                data[f"mu{i + 1}"], units[f"mu{i + 1}"] = mu.mu[:, i], "1"
        df = pd.DataFrame(data, index=pd.Index(ref["t"], name="time"))
        df.attrs["units"] = units
        df.attrs["name"] = self.name
        return df

    def to_xarray(self) -> xarray.Dataset:
        """The reference as an xarray Dataset: dimensions ``time`` (over [0, T]), ``joint``, ``input``,
        ``mu_component``;
        variables ``q``, ``qd``, ``u`` and ``mu`` with ``units`` attributes, the design in the attributes.

        Returns
        -------
        xarray.Dataset
        """
        xr = _optional("xarray", "to_xarray()")
        ref = self.data.reference
        data_vars: dict[str, Any] = {
            "q": (("time", "joint"), ref["q"], _attrs("rad", "reference joint angles")),
            "qd": (("time", "joint"), ref["qd"], _attrs("rad/s", "reference joint rates")),
            "u": (("time", "input"), ref["tau"].reshape(len(ref["t"]), -1),
                  _attrs("N m", "reference input u of the generalized Acrobot")),
        }
        mu = self.data.mu
        if mu is not None and mu.mu.shape == (len(ref["t"]), 3):
            data_vars["mu"] = (("time", "mu_component"), mu.mu, _attrs("1", "the functions mu1, mu2, mu3 of (5.5)-(5.7)"))
        attrs = _file_attrs(self.data, self.name)
        attrs.update({k: v for k, v in self.data.design.items() if isinstance(v, (str, int, float))})
        coords = {"time": ("time", ref["t"], _attrs("s", "time within the step")),
                  "joint": ("joint", self.reference_joints),
                  "mu_component": ("mu_component", ["mu1", "mu2", "mu3"])}
        return xr.Dataset(data_vars, coords=coords, attrs=attrs)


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
            self._trajectories = results.read_sweep_trajectories(self.path) if self.path is not None else {}
        return self._trajectories

    def _summary(self) -> str:
        counts = ", ".join(f"{v} {k}" for k, v in sorted(self.data.counts.items()))
        axes = ", ".join(f"{a.path} ({_count(len(a.values), 'sample' if a.random else 'value')})"
                         for a in self.data.axes)
        total = self.data.n_combinations
        runs = f"{self.n_runs} of {total} runs" if total > self.n_runs else _count(self.n_runs, "run")
        return f"{runs} ({counts}); axes {axes}"

    def _figure_functions(self) -> dict[str, Callable[[Any], Figure]]:
        from .report.sweep import FIGURES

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


class SaturationStudy:
    """A saturation study: what ``walkctl saturation-study`` writes (a table; see :func:`load`).

    Attributes
    ----------
    columns : dict
        Column name -> values, one per (controller, reference) pair.
    thesis_limits : dict
        The thesis's torque limits, for comparison.
    path : Path or None
    """

    kind = "saturation_study"

    def __init__(self, columns: dict[str, list[Any]], thesis_limits: dict[str, Any], *,
                 path: str | os.PathLike[str] | None = None) -> None:
        self.columns = columns
        self.thesis_limits = thesis_limits
        self.path = None if path is None else Path(path)

    def __repr__(self) -> str:
        n = len(next(iter(self.columns.values()), []))
        return f"<SaturationStudy {self.path.stem if self.path else ''}: {n} (controller, reference) pairs>"

    def to_dataframe(self) -> pandas.DataFrame:
        """The study's table, one row per (controller, reference) pair."""
        pd = _optional("pandas", "to_dataframe()")
        return pd.DataFrame(self.columns)


Result = Union[Walk, Poincare, Reference, Sweep, SaturationStudy]


# --------------------------------------------------------------------------- functions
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
        return _load_experiment(experiment.config.model_dump(mode="json"), [*experiment.overrides, *overrides],
                                source=experiment.source)
    if isinstance(experiment, Mapping):
        return _load_experiment(dict(experiment), list(overrides), source=source)
    if isinstance(experiment, (str, os.PathLike)):
        return _load_experiment(experiment, list(overrides))
    raise ConfigError(f"experiment: expected a YAML file, a mapping or a loaded experiment, got "
                      f"{type(experiment).__name__}.")


def simulate(experiment: ExperimentLike, *, steps: int | None = None, overrides: Sequence[str] = (),
             output: str | os.PathLike[str] | bool | None = None, reference: str | os.PathLike[str] | Reference |
             None = None, unsaturated: bool = True, overwrite: bool = False) -> Walk:
    """Walk the robot: ``walkctl simulate`` without the files.

    Parameters
    ----------
    experiment : str, Path, mapping or LoadedExperiment
        See :func:`load_experiment`.
    steps : int, optional
        Steps to walk (default: ``simulation.steps``).
    overrides : sequence of str
        ``section.field=value`` overrides.
    output : str, Path or bool, optional
        None (default): write nothing. A path: write the result file there. True: the experiment's
        ``output.path``, as the command line does.
    reference : str, Path or Reference, optional
        Reuse a tuned reference (a file of ``tune-trajectory``, or a :class:`Reference` of :func:`tune`).
    unsaturated : bool
        With a torque limit, also walk without it (stored for the figures' comparison, as the command line does).
    overwrite : bool
        Replace an existing output that holds another result.

    Returns
    -------
    Walk
        Its ``status`` says whether the robot walked every step; a fall is a result, not an error.

    Raises
    ------
    ConfigError
        A bad experiment, override, ``steps`` or output (before any compute).
    TuningError, DesignError
        The reference cannot be tuned, the controller cannot be designed.

    Examples
    --------
    >>> walk = walkctl.simulate("experiments/acrobot_multi_step.yaml", steps=5)
    >>> walk.status, walk.steps
    ('completed', 5)
    """
    from .experiment import build, specs_used
    from .experiment.run import check_steps, simulation_walks

    loaded = load_experiment(experiment, overrides)
    check_steps(loaded, steps, "simulation", "steps=")
    path = _output(loaded, output, "", overwrite)
    with _reference_file(reference) as reference_file:
        built = build(loaded, reference_file)
    result, free, analysis = simulation_walks(loaded, built, steps=steps, unsaturated=unsaturated)
    image = results.walk_image(loaded, built, result, analysis, specs_used(loaded), free)
    if path is not None:
        results.write_image(path, image)
    return Walk(results.read_image(image, str(path or loaded.config.name)), path=path, image=image, loaded=loaded,
                built=built, result=result)


def poincare(experiment: ExperimentLike, *, section: Literal["time", "post_impact"] | None = None,
             steps: int | None = None, workers: int | None = None, overrides: Sequence[str] = (),
             analytic_test: bool | None = None, reference: str | os.PathLike[str] | Reference | None = None,
             output: str | os.PathLike[str] | bool | None = None, overwrite: bool = False) -> Poincare:
    """Fixed point, Jacobian and eigenvalues of the return map, and a long walk: ``walkctl poincare``.

    Parameters
    ----------
    experiment : str, Path, mapping or LoadedExperiment
        See :func:`load_experiment`.
    section : {"time", "post_impact"}, optional
        The Poincaré section (default: ``poincare.section``).
    steps : int, optional
        Steps of the long walk (default: ``poincare.steps``, 150).
    workers : int, optional
        Evaluations of the return map in parallel (default: ``poincare.workers``).
    overrides : sequence of str
        ``section.field=value`` overrides.
    analytic_test : bool, optional
        Also the analytic test (7.5)-(7.10) (default: ``poincare.analytic_test``).
    reference : str, Path or Reference, optional
        Reuse a tuned reference.
    output : str, Path or bool, optional
        None: write nothing (the command line's runner writes to a private temporary directory, removed before
        this returns). A path, or True for ``output.path`` with ``_poincare``.
    overwrite : bool
        Replace an existing output that holds another result.

    Returns
    -------
    Poincare
        ``converged``, ``stable``, ``spectral_radius``, ``eigenvalues``, ``fixed_point``; the long walk as a
        :class:`Walk`.

    Examples
    --------
    >>> p = walkctl.poincare("experiments/acrobot_multi_step.yaml", steps=10)
    >>> p.stable, round(p.spectral_radius, 3)
    (True, 0.282)
    """
    from .experiment import run_poincare

    if section is not None and section not in ("time", "post_impact"):
        raise ConfigError(f"section={section!r}: accepted values are 'time' and 'post_impact'.")
    extra = [] if analytic_test is None else [f"poincare.analytic_test={str(bool(analytic_test)).lower()}"]
    loaded = load_experiment(experiment, [*overrides, *extra])
    from .experiment.run import check_steps

    check_steps(loaded, steps, "poincare", "steps=")
    path = _output(loaded, output, "_poincare", overwrite)
    with tempfile.TemporaryDirectory(prefix="walkctl-") as tmp, _reference_file(reference) as reference_file:
        target = path if path is not None else Path(tmp) / "poincare.h5"
        run = run_poincare(loaded, section=section, workers=workers, steps=steps, reference_file=reference_file,
                           output=target, overwrite=overwrite or path is None)
        image = target.read_bytes()
    return Poincare(results.read_image(image, str(path or loaded.config.name)), path=path, image=image,
                    loaded=loaded, built=run.built, result=run.walk, analysis=run.result)


def tune(experiment: ExperimentLike, *, overrides: Sequence[str] = (),
         output: str | os.PathLike[str] | bool | None = None, overwrite: bool = False) -> Reference:
    """Tune the experiment's reference step: ``walkctl tune-trajectory``.

    Parameters
    ----------
    experiment : str, Path, mapping or LoadedExperiment
        See :func:`load_experiment`.
    overrides : sequence of str
        ``section.field=value`` overrides.
    output : str, Path or bool, optional
        None: write nothing; a path, or True for ``output.path`` with ``_reference``.
    overwrite : bool
        Replace an existing output that holds another result.

    Returns
    -------
    Reference
        ``period``, ``step_length``, ``xi2_0``, the sampled step, and ``.step`` (the
        :class:`~walkctl.trajectories.reference_step.ReferenceStep`); :func:`simulate` takes it as ``reference=``.

    Raises
    ------
    TuningError
        No reference step lands at t = T.

    Examples
    --------
    >>> ref = walkctl.tune("experiments/acrobot_multi_step.yaml")
    >>> walkctl.simulate("experiments/acrobot_multi_step.yaml", reference=ref, steps=3).status
    'completed'
    """
    from .experiment import build_reference, build_robot, specs_used

    loaded = load_experiment(experiment, overrides)
    path = _output(loaded, output, "_reference", overwrite)
    reference = build_reference(loaded, build_robot(loaded))
    image = results.reference_image(loaded, reference, specs_used(loaded)[:2])
    if path is not None:
        results.write_image(path, image)
    return Reference(results.read_image(image, str(path or loaded.config.name)), path=path, image=image,
                     loaded=loaded, step=reference)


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
    from .io.yaml_input import read_yaml
    from .studies.sweep import load_sweep, run_sweep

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
        data = results.read_sweep(outcome.path)
        trajectories = results.read_sweep_trajectories(outcome.path) if loaded_sweep.spec.keep_trajectories else None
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
    kind = results.file_kind(path)
    if kind == "sweep":
        return Sweep(results.read_sweep(path), path=path)
    if kind == "saturation_study":
        study = results.read_study(path)
        return SaturationStudy(study["columns"], study["thesis_limits"], path=path)
    if kind == "reference":
        return Reference(results.read_reference(path), path=path)
    data = results.read_walk(path)
    if data.poincare is not None:
        return Poincare(data, path=path)
    return Walk(data, path=path)
