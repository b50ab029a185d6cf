"""A walk: :class:`Walk` and :func:`simulate` (``walkctl simulate``), with the walk's tables (per step, per
sample) and its xarray Dataset."""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from ..analysis.feasibility import Feasibility, from_dict
from ..io.experiment import LoadedExperiment
from ..io.files import dataset_units
from ..io.files.layout import layout_image, write_layout_file
from ..io.files.walk import WalkData, walk_layout
from ..report.step_table import n_steps, reference_at_samples, step_columns
from ..report.step_table import pad as _pad
from ._common import _attrs, _count, _file_attrs, _optional, _Result, _units_of
from ._experiment import ExperimentLike, _output, load_experiment
from ._reference import Reference, _reference_file

if TYPE_CHECKING:
    import pandas
    import xarray
    from matplotlib.figure import Figure

    from ..experiment import Built
    from ..simulation import WalkResult


#: the components of xi (3.29) and their units
XI_COMPONENTS = ("p", "sigma", "sigma_dot", "sigma_ddot")
XI_UNITS = dataset_units.XI_UNITS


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

    def __init__(self, data: WalkData, *, path: str | os.PathLike[str] | None = None,
                 image: bytes | Callable[[], bytes] | None = None,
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
        t = self.data.t
        return float(t[-1] - t[0]) if t.size else 0.0

    @property
    def feasibility(self) -> Feasibility | None:
        """Could a robot do this walk: the verdict of :func:`walkctl.analysis.feasibility.judge` (``feasible``,
        ``first`` violation, ``verdict()`` in words); None for a file written before walkctl 0.2."""
        return from_dict(self.data.feasibility)

    @property
    def feasible(self) -> bool | None:
        """Whether every step was walked and a robot could do it (torque, friction, lift-off, clearance, joint
        ranges and rates within the robot's limits); None for a walk that was not judged (``feasibility.check:
        false``, or a file written before walkctl 0.2's verdict)."""
        verdict = self.feasibility
        if verdict is None or not verdict.checked:
            return None
        return self.success and verdict.feasible

    @property
    def peak_torque(self) -> float:
        """Largest applied |tau| over the walk [N m] (NaN without samples)."""
        tau = self.data.tau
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
        return self.data.t

    @property
    def q(self) -> np.ndarray:
        """Joint angles [rad], shape (N, n)."""
        return self.data.q

    @property
    def qd(self) -> np.ndarray:
        """Joint rates [rad/s], shape (N, n)."""
        return self.data.qd

    @property
    def tau(self) -> np.ndarray:
        """Applied torques [N m], shape (N, m)."""
        return self.data.tau

    def _summary(self) -> str:
        verdict = self.feasibility
        # the verdict of a walk that walked its steps (a fall is the status already)
        judged = "" if verdict is None or not verdict.checked or not self.success else \
            ", feasible" if verdict.feasible else f", infeasible ({verdict.first.condition if verdict.first else '?'})"
        return (f"{self.status}{judged}, {_count(self.steps, 'step')}, {self.duration:.1f} s, "
                f"peak |tau| {self.peak_torque:.3g} N m")

    _repr_figure = "phase"

    def _key_numbers(self) -> list[tuple[str, str]]:
        from ..report.phase import walk_convergence

        verdict = self.feasibility
        return [("status", self.status), ("message", self.message), ("steps", _count(self.steps, "step")),
                ("duration", f"{self.duration:.4g} s"), ("peak |tau|", f"{self.peak_torque:.4g} N m"),
                ("feasibility", "not judged" if verdict is None else verdict.verdict()),
                ("limit cycle", walk_convergence(self.data, None if self.data.poincare is None else
                                                 (self.data.poincare, "this result")).text)]

    def _figure_functions(self) -> dict[str, Callable[[Any], Figure]]:
        from ..report.observer_figures import observer_figures
        from ..report.walk import FIGURES, POINCARE_FIGURES, mu_figures

        return {**FIGURES, **(POINCARE_FIGURES if self.data.poincare is not None else {}), **mu_figures(self.data),
                **observer_figures(self.data)}

    # ----------------------------------------------------------------- tables
    def _n_steps(self) -> int:
        return n_steps(self.data)

    def _reference_at_samples(self) -> tuple[np.ndarray, np.ndarray]:
        """The reference's q and qd at each sample's controller clock ``t_step`` (the end values held past T)."""
        return reference_at_samples(self.data)

    def _step_columns(self) -> tuple[dict[str, np.ndarray], dict[str, str]]:
        """Per-step columns (each of length :meth:`_n_steps`) and their descriptions with units."""
        return step_columns(self.data)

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
            sim = self.data  # the samples
            data: dict[str, Any] = {"step": sim.step.astype(int), "t_step": sim.t_step}
            units = {"step": "1", "t_step": "s"}
            for j, name in enumerate(self.joint_names):
                data[f"q_{name}"], units[f"q_{name}"] = sim.q[:, j], "rad"
                data[f"qd_{name}"], units[f"qd_{name}"] = sim.qd[:, j], "rad/s"
            for j, name in enumerate(self.actuated_joints):
                data[f"tau_{name}"], units[f"tau_{name}"] = sim.tau[:, j], "N m"
                data[f"tau_requested_{name}"], units[f"tau_requested_{name}"] = sim.tau_requested[:, j], "N m"
            df = pd.DataFrame(data, index=pd.Index(sim.t, name="time"))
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
        d, imp = self.data, self.data.impacts
        n_steps = self._n_steps()
        q_ref, qd_ref = self._reference_at_samples()
        tv = ("time",)
        tj = ("time", "joint")
        ta = ("time", "actuator")
        data_vars: dict[str, Any] = {
            "q": (tj, d.q, _attrs("rad", "joint angles (q1 absolute from the vertical, the others relative)")),
            "qd": (tj, d.qd, _attrs("rad/s", "joint rates")),
            "q_reference": (tj, q_ref, _attrs("rad", "reference joint angles at the controller's clock t_step")),
            "qd_reference": (tj, qd_ref, _attrs("rad/s", "reference joint rates at the controller's clock t_step")),
            "tau": (ta, d.tau, _attrs("N m", "applied torques")),
            "tau_requested": (ta, d.tau_requested, _attrs("N m", "torques requested by the controller")),
            "step_index": (tv, d.step.astype(int), _attrs("1", "index of the step each sample belongs to")),
            "t_step": (tv, d.t_step, _attrs("s", "time since the last impact (the controller's clock)")),
        }
        n = len(d.t)
        for name, units in (("q_hat", "rad"), ("qd_hat", "rad/s")):
            estimate = getattr(d, name)
            if len(estimate) == n and n and estimate.shape[1:] == d.q.shape[1:]:
                data_vars[name] = (tj, estimate, _attrs(units, f"the observer's estimate of {name[:-4]}"))
        cols, described = self._step_columns()
        for key, values in cols.items():
            data_vars[key] = (("step",), values, _attrs(_units_of(described[key]), described[key]))
        for key, units, what in (("q_minus", "rad", "joint angles just before the step's impact"),
                                 ("qd_minus", "rad/s", "joint rates just before the step's impact"),
                                 ("q_plus", "rad", "joint angles after the impact and the relabeling"),
                                 ("qd_plus", "rad/s", "joint rates after the impact and the relabeling")):
            if imp[key].ndim == 2 and imp[key].shape[1] == d.q.shape[1]:
                data_vars[key] = (("step", "joint"), _pad(imp[key], n_steps), _attrs(units, what))
        for key in ("xi_error_after_impact", "xi_error_before_impact"):
            v = d.analysis.get(key)
            if v is not None and v.ndim == 2 and v.shape[1] == 4:
                data_vars[f"{key}_components"] = (("step", "xi"), _pad(v, n_steps),
                                                  _attrs(XI_UNITS, f"{described[key].split(',')[0]}, per component"))
        coords = {"time": ("time", d.t, _attrs("s", "time")),
                  "joint": ("joint", self.joint_names), "actuator": ("actuator", self.actuated_joints),
                  "step": ("step", np.arange(n_steps), _attrs("1", "step index (0-based)")),
                  "xi": ("xi", list(XI_COMPONENTS))}
        return xr.Dataset(data_vars, coords=coords, attrs=_file_attrs(self.data, self.name))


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
    from ..experiment import build, specs_used
    from ..experiment.run import check_steps, simulation_walks

    loaded = load_experiment(experiment, overrides)
    check_steps(loaded, steps, "simulation", "steps=")
    path = _output(loaded, output, "", overwrite)
    with _reference_file(reference) as reference_file:
        built = build(loaded, reference_file)
    result, free, analysis = simulation_walks(loaded, built, steps=steps, unsaturated=unsaturated)
    layout = walk_layout(loaded, built, result, analysis, specs_used(loaded), free)
    if path is not None:
        write_layout_file(path, layout)
    # the walk as its file reads, without writing and reading it back; the file's bytes made only if saved
    return Walk(WalkData.from_layout(layout, str(path or loaded.config.name)), path=path,
                image=None if path is not None else lambda: layout_image(layout), loaded=loaded, built=built,
                result=result)
