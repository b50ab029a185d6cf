"""The ``walk`` result kind (``walkctl simulate``) and the walk a ``poincare`` file holds (``walkctl poincare``):
``/reference``, ``/simulation`` (with ``/simulation/impacts``), ``/analysis`` and, with a torque limit,
``/unsaturated``; :class:`WalkData` is what the report and the API draw.

A walk's file is first made as a :class:`~.layout.Layout` (:func:`walk_layout`, :func:`poincare_layout`), which is
written (:func:`write_walk_file`) or read as it is (:meth:`WalkData.from_layout`): a walk computed in this process
is drawn from the arrays that would be written, with no HDF5 round trip, and reads as its file would.
"""

from __future__ import annotations

import io
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import h5py
import numpy as np

from ...exceptions import ResultFileError
from .dataset_units import UNITS, _analysis_units, _simulation_units
from .layout import FileGroups, GroupLayout, Groups, Layout, LayoutGroups, layout_image, write_layout_file
from .poincare import PoincareData, poincare_groups, read_poincare
from .reference import MuData, read_mu, read_reference_arrays, reference_group
from .schema import _check_lengths, _json_attr, _parse_config, machine_of, points_of, root_attrs, verify_file

if TYPE_CHECKING:
    from ...analysis.hybrid_stability import AnalyticStability
    from ...analysis.poincare import PoincareResult, PostImpactSection, TimeSection
    from ...experiment.build import Built
    from ...simulation.result import WalkResult
    from ..experiment import LoadedExperiment

#: dataset name -> trailing shape used when the dataset is missing
_SIMULATION = {"t": (), "q": (2,), "qd": (2,), "tau": (1,), "tau_requested": (1,), "step": (), "t_step": (),
               "q_hat": (2,), "qd_hat": (2,), "estimation_error": (2,), "points": (0, 2)}
_IMPACTS = {"t": (), "q_minus": (2,), "qd_minus": (2,), "q_plus": (2,), "qd_plus": (2,)}
_ANALYSIS = {"xi_error_after_impact": (4,), "xi_error_before_impact": (4,), "step_durations": (),
             "output_error_after_impact": (0,), "output_error_before_impact": (0,),
             "swing_foot_clearance": (), "saturated_fraction": (),
             **{k: () for k in ("min_normal_force", "max_friction_ratio", "impact_normal_impulse",
                                "impact_friction_ratio", "liftoff_velocity", "max_range_violation")}}
_UNSATURATED = {"t": (), "q": (2,), "qd": (2,), "tau": (1,), "step": (), "t_step": (), "impact_t": ()}


# --------------------------------------------------------------------------- writing
def _observer_arrays(built: Built, result: WalkResult) -> dict[str, np.ndarray]:
    """Estimates and estimation errors (estimated minus true, in the observer's coordinates) per sample."""
    if result.z is None:
        return {}
    assert result.q_hat is not None and result.qd_hat is not None  # recorded with the observer's state
    obs = built.observer
    n = result.q.shape[1]
    # the recorded q_hat is the measurement each sample used (sampled sensors hold theirs between samples)
    err = np.array([obs.estimation_error(q, qd, z, qh) for q, qd, z, qh in zip(result.q, result.qd, result.z,
                                                                                result.q_hat)])
    return {"observer_state": result.z, "q_hat": result.q_hat, "qd_hat": result.qd_hat,
            "estimation_error": err.reshape(len(result.t), -1), "qd_error": (result.qd_hat - result.qd).reshape(-1, n)}
def walk_groups(loaded: LoadedExperiment, built: Built, result: WalkResult,
                analysis: dict[str, Any]) -> tuple[dict[str, Any], dict[str, GroupLayout]]:
    """(root attributes of the verdict, groups) of a walk: ``/reference``, ``/simulation``,
    ``/simulation/impacts`` and ``/analysis``."""
    imp = result.impacts
    groups = {
        "reference": reference_group(loaded, built.reference),
        "simulation": GroupLayout({
            "t": result.t, "q": result.q, "qd": result.qd, "tau": result.tau, "tau_requested": result.tau_requested,
            "step": result.step, "t_step": result.t_step, "points": points_of(built.plant, result.q),
            **_observer_arrays(built, result)}, _simulation_units(built.observer),
            {"nfev": result.nfev, "status": result.status, "message": result.message,
             "observer": built.observer.describe(), "engine": result.info.get("engine", "scipy"),
             # why engine auto chose it (simulation.compiled.auto_engine); empty for an engine asked for by name
             "engine_choice": result.info.get("engine_choice", "")}),
        "simulation/impacts": GroupLayout({"t": imp.t, "q_minus": imp.q_minus, "qd_minus": imp.qd_minus,
                                           "q_plus": imp.q_plus, "qd_plus": imp.qd_plus}, UNITS["simulation/impacts"]),
        "analysis": GroupLayout({k: v for k, v in analysis.items() if k != "feasibility"}, _analysis_units(),
                                {"controller": built.controller.describe(),
                                 "saturation": built.saturation.describe()}),
    }
    verdict = analysis.get("feasibility")
    attrs = {}
    if verdict is not None:  # the root's: could a robot do this walk (walkctl.analysis.feasibility)
        # yes / no: every step walked, and could a robot do it; "ended early": no violation before the walk ended
        attrs["feasible"] = ("not judged" if not verdict.checked else "no" if not verdict.feasible
                             else "yes" if result.status == "completed" else "ended early")
        attrs["feasibility"] = json.dumps(verdict.as_dict())
    return attrs, groups


def walk_layout(loaded: LoadedExperiment, built: Built, result: WalkResult, analysis: dict[str, Any],
                specs: list[dict[str, Any]], unsaturated: WalkResult | None = None) -> Layout:
    """The ``walk`` file of ``result`` (and, with a torque limit, of the same walk without it), not yet written."""
    attrs = root_attrs("walk", loaded.resolved_yaml(), list(loaded.overrides), specs, built.plant)
    attrs.update({"status": result.status, "message": result.message, "steps_completed": result.steps_completed,
                  "expect_steps": loaded.expect_steps()})
    verdict, groups = walk_groups(loaded, built, result, analysis)
    attrs.update(verdict)
    if unsaturated is not None:
        groups["unsaturated"] = GroupLayout(
            {"t": unsaturated.t, "q": unsaturated.q, "qd": unsaturated.qd, "tau": unsaturated.tau,
             "step": unsaturated.step, "t_step": unsaturated.t_step, "impact_t": unsaturated.impacts.t},
            UNITS["unsaturated"], {"status": unsaturated.status, "message": unsaturated.message})
    return Layout(attrs, groups)


def write_walk_file(path: Path, loaded: LoadedExperiment, built: Built, result: WalkResult, analysis: dict[str, Any],
                    specs: list[dict[str, Any]], unsaturated: WalkResult | None = None) -> None:
    """A ``walk`` file (``walkctl simulate``)."""
    write_layout_file(path, walk_layout(loaded, built, result, analysis, specs, unsaturated))


def walk_image(loaded: LoadedExperiment, built: Built, result: WalkResult, analysis: dict[str, Any],
               specs: list[dict[str, Any]], unsaturated: WalkResult | None = None) -> bytes:
    """The ``walk`` file of :func:`write_walk_file`, in memory (:func:`~.layout.layout_image`)."""
    return layout_image(walk_layout(loaded, built, result, analysis, specs, unsaturated))


def poincare_layout(loaded: LoadedExperiment, built: Built, walk: WalkResult, analysis: dict[str, Any],
                    specs: list[dict[str, Any]], result: PoincareResult, sec: TimeSection | PostImpactSection,
                    states: np.ndarray, distances: np.ndarray,
                    rate: float, analytic: AnalyticStability | None = None) -> Layout:
    """The ``poincare`` file: the long walk ``walk`` plus ``/poincare`` (:func:`~.poincare.poincare_groups`)."""
    attrs = root_attrs("poincare", loaded.resolved_yaml(), list(loaded.overrides), specs, built.plant)
    attrs["status"] = ("stable" if result.stable else "unstable") if result.converged else "not_converged"
    attrs["message"] = result.message
    attrs["steps_completed"] = walk.steps_completed
    verdict, groups = walk_groups(loaded, built, walk, analysis)
    attrs.update(verdict)
    groups.update(poincare_groups(built, result, sec, states, distances, rate, analytic))
    return Layout(attrs, groups)


def write_poincare_file(path: Path, loaded: LoadedExperiment, built: Built, walk: WalkResult, analysis: dict[str, Any],
                        specs: list[dict[str, Any]], result: PoincareResult, sec: TimeSection | PostImpactSection,
                        states: np.ndarray,
                        distances: np.ndarray, rate: float, analytic: AnalyticStability | None = None) -> None:
    """A ``poincare`` file (``walkctl poincare``): the long walk plus ``/poincare``."""
    write_layout_file(path, poincare_layout(loaded, built, walk, analysis, specs, result, sec, states, distances,
                                            rate, analytic))


def poincare_image(loaded: LoadedExperiment, built: Built, walk: WalkResult, analysis: dict[str, Any],
                   specs: list[dict[str, Any]], result: PoincareResult, sec: TimeSection | PostImpactSection,
                   states: np.ndarray, distances: np.ndarray,
                   rate: float, analytic: AnalyticStability | None = None) -> bytes:
    """The ``poincare`` file of :func:`write_poincare_file`, in memory (:func:`~.layout.layout_image`)."""
    return layout_image(poincare_layout(loaded, built, walk, analysis, specs, result, sec, states, distances, rate,
                                        analytic))


# --------------------------------------------------------------------------- reading
@dataclass
class UnsaturatedWalk:
    """The ``/unsaturated`` group: the same walk simulated without the torque limit."""

    status: str
    message: str
    arrays: dict[str, np.ndarray]


@dataclass(kw_only=True)
class WalkData:
    """Everything the report needs from a result file (arrays as NumPy).

    The samples of ``/simulation`` are fields (``t``, ``q``, ...); a file without a dataset (a reference file,
    a walk without an observer) holds an empty array there.  Read from a file (:func:`read_walk`), or made from a
    walk computed in this process (:meth:`from_result`, :meth:`from_layout`), with no file.

    Attributes
    ----------
    t, q, qd, tau, tau_requested, step, t_step : ndarray
        The walk's samples, as in :class:`walkctl.simulation.WalkResult` (N rows).
    q_hat, qd_hat : ndarray, shape (N, n)
        With an observer: the estimates the controller saw (else empty).
    estimation_error : ndarray, shape (N, n_z)
        With an observer: estimated minus true state, in the observer's coordinates (else empty).
    points : ndarray, shape (N, p, 2)
        The named points' positions [m].
    """

    attrs: dict[str, Any]
    config: dict[str, Any]
    design: dict[str, Any]
    controller: dict[str, Any]
    saturation: dict[str, Any]
    reference: dict[str, np.ndarray]
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    tau: np.ndarray
    tau_requested: np.ndarray
    step: np.ndarray
    t_step: np.ndarray
    q_hat: np.ndarray
    qd_hat: np.ndarray
    estimation_error: np.ndarray
    points: np.ndarray
    impacts: dict[str, np.ndarray]
    analysis: dict[str, np.ndarray] = field(default_factory=dict)
    poincare: PoincareData | None = None
    mu: MuData | None = None
    unsaturated: UnsaturatedWalk | None = None
    #: the observer's description (gains, sensors): the attribute ``observer`` of ``/simulation``
    observer: dict[str, Any] = field(default_factory=dict)
    #: the attributes of ``/simulation`` (``status``, ``message`` of the walk itself: of a Poincaré file's
    #: long walk, whose root ``status`` is the map's verdict; ``engine``, ``nfev``)
    simulation_attrs: dict[str, Any] = field(default_factory=dict)

    @property
    def simulation(self) -> Mapping[str, np.ndarray]:
        """The samples of ``/simulation`` by dataset name, read-only (the fields ``t``, ``q``, ... as a mapping,
        for code written when they were a dict)."""
        return MappingProxyType({name: getattr(self, name) for name in _SIMULATION})

    @classmethod
    def from_layout(cls, layout: Layout, name: str = "<in memory>") -> WalkData:
        """The walk of a file not written, as :func:`read_walk` would read the file (checked as it is).

        Parameters
        ----------
        layout
            From :func:`walk_layout`, :func:`poincare_layout` or :func:`walkctl.io.files.reference.
            reference_layout`.
        name
            Names the walk in messages.

        Raises
        ------
        ResultFileError
            Where reading the written file would (samples that are not finite, a time that runs backwards,
            shapes that disagree).
        """
        return _walk_data(LayoutGroups(layout, Path(name)), require_simulation=False)

    @classmethod
    def from_result(cls, loaded: LoadedExperiment, built: Built, result: WalkResult, analysis: dict[str, Any],
                    specs: list[dict[str, Any]], unsaturated: WalkResult | None = None) -> WalkData:
        """The walk ``result`` of the experiment ``loaded`` (built as ``built``), as its ``walk`` file would read
        (:func:`walk_layout`, :meth:`from_layout`)."""
        return cls.from_layout(walk_layout(loaded, built, result, analysis, specs, unsaturated),
                               str(loaded.config.name))

    @property
    def walk_status(self) -> str:
        """How the walk itself ended (``completed``, a fall status): ``/simulation``'s ``status``, else the root's."""
        return str(self.simulation_attrs.get("status", self.status))

    @property
    def name(self) -> str:
        """Experiment name from the config, else empty."""
        return str(self.config.get("name", ""))

    @property
    def status(self) -> str:
        return str(self.attrs.get("status", "unknown"))

    @property
    def feasibility(self) -> dict[str, Any]:
        """The walk's feasibility verdict (root attribute ``feasibility``, :meth:`walkctl.analysis.feasibility.
        Feasibility.as_dict`); ``{}`` for a file written before walkctl 0.2."""
        return _json_attr(self.attrs, "feasibility")

    @property
    def machine(self) -> dict[str, Any]:
        """The machine the file was written on (:func:`machine_of`; ``{}`` for older files)."""
        return machine_of(self.attrs)

    @property
    def geometry(self) -> dict[str, Any]:
        """The robot's joint and point names and segment lines (root attribute ``robot``)."""
        return _json_attr(self.attrs, "robot")

    @property
    def joint_names(self) -> list[str]:
        n = self.q.shape[1] if self.q.ndim == 2 else 0
        return list(self.geometry.get("joints") or [f"q{i + 1}" for i in range(n)])

    @property
    def actuated_joints(self) -> list[str]:
        m = self.tau.shape[1] if self.tau.ndim == 2 else 0
        return list(self.geometry.get("actuated") or [f"tau{i + 1}" for i in range(m)])

    @property
    def step_time(self) -> float | None:
        """Reference step time T [s]: the design's, else the end of the reference."""
        if self.design.get("step_time") is not None:
            return float(self.design["step_time"])
        t = self.reference["t"]
        return float(t[-1]) if t.size else None




def _read_unsaturated(groups: Groups) -> UnsaturatedWalk | None:
    """The ``/unsaturated`` group, or ``None`` if the file has none (or it has no samples)."""
    if "unsaturated" not in groups:
        return None
    arrays = groups.arrays("unsaturated", _UNSATURATED)
    if arrays["t"].size == 0:
        return None
    a = groups.attrs("unsaturated")
    return UnsaturatedWalk(status=str(a.get("status", "unknown")), message=str(a.get("message", "")), arrays=arrays)


def read_walk(path: str | Path) -> WalkData:
    """Read a result file written by ``walkctl simulate``.

    Parameters
    ----------
    path : str or Path
        The HDF5 result file.

    Returns
    -------
    WalkData

    Raises
    ------
    ResultFileError
        If the file does not exist, is not HDF5 or has no ``/simulation`` group.
    """
    return _read_walk(path, require_simulation=True)


def read_reference(path: str | Path) -> WalkData:
    """Read a ``reference`` file written by ``walkctl tune-trajectory`` (its walk parts are empty)."""
    return _read_walk(path, require_simulation=False)


def read_image(image: bytes, name: str = "<in memory>") -> WalkData:
    """Read a walk, Poincaré or reference file held in memory (e.g. from :func:`walk_image`) like a file on disk."""
    try:
        with h5py.File(io.BytesIO(image), "r") as f:
            return _walk_from(f, Path(name), require_simulation=False)
    except OSError as exc:
        if isinstance(exc, ResultFileError):
            raise
        raise ResultFileError(f"{name}: cannot read as HDF5 ({exc})") from exc


def _read_walk(path: str | Path, require_simulation: bool) -> WalkData:
    path = Path(path)
    if not path.is_file():
        raise ResultFileError(f"{path}: no such result file")
    try:
        with h5py.File(path, "r") as f:
            return _walk_from(f, path, require_simulation)
    except OSError as exc:
        if isinstance(exc, ResultFileError):
            raise
        raise ResultFileError(f"{path}: cannot read as HDF5 ({exc})") from exc


def _walk_from(f: h5py.File, path: Path, require_simulation: bool) -> WalkData:
    """The :class:`WalkData` of an open result file (``path`` names it in messages), every dataset verified."""
    if require_simulation and "simulation" not in f:
        raise ResultFileError(f"{path}: no /simulation group (is this a tuned reference only?)")
    if "reference" not in f and not require_simulation:
        raise ResultFileError(f"{path}: no /reference group")
    verified = verify_file(f, path)  # every dataset, those this reader does not use included
    return _walk_data(FileGroups(f, path, verified), require_simulation)


def _walk_data(groups: Groups, require_simulation: bool) -> WalkData:
    """The :class:`WalkData` of a file's groups (read or not yet written): the one reader of the walk schema."""
    path = groups.path
    attrs = groups.attrs("")
    simulation_attrs = groups.attrs("simulation")
    sim = groups.arrays("simulation", _SIMULATION)
    data = WalkData(
        attrs=attrs,
        config=_parse_config(attrs.get("config")),
        design=_json_attr(groups.attrs("reference"), "design"),
        controller=_json_attr(groups.attrs("analysis"), "controller"),
        saturation=_json_attr(groups.attrs("analysis"), "saturation"),
        reference=read_reference_arrays(groups),
        t=sim["t"], q=sim["q"], qd=sim["qd"], tau=sim["tau"], tau_requested=sim["tau_requested"], step=sim["step"],
        t_step=sim["t_step"], q_hat=sim["q_hat"], qd_hat=sim["qd_hat"], estimation_error=sim["estimation_error"],
        points=sim["points"],
        impacts=groups.arrays("simulation/impacts", _IMPACTS),
        analysis=groups.arrays("analysis", _ANALYSIS),
        poincare=read_poincare(groups),
        mu=read_mu(groups),
        unsaturated=_read_unsaturated(groups),
        observer=_json_attr(simulation_attrs, "observer"),
        simulation_attrs={k: v for k, v in simulation_attrs.items() if k != "observer"},
    )
    _check_lengths(path, "simulation", sim)
    _check_lengths(path, "reference", data.reference)
    if require_simulation and data.t.size == 0:
        raise ResultFileError(f"{path}: /simulation holds no samples (an empty /simulation/t); a walkctl walk "
                              f"has at least its initial state. The file is not walkctl's or was changed.")
    _check_geometry(path, data)
    return data


def _check_geometry(path: Path | str, data: WalkData) -> None:
    """The root attribute ``robot`` (:func:`robot_geometry`) agrees with the samples: one joint name per column
    of q, the actuated joints among them and one per column of tau, segments between named points."""
    if "robot" not in data.attrs:
        return  # a file of walkctl 0.1.0: joint names are made up (q1, q2, ...)
    geo = _json_attr(data.attrs, "robot")

    def bad(what: str) -> ResultFileError:
        return ResultFileError(f"{path}: the root attribute 'robot' {what}; it describes the robot whose joints "
                               f"the datasets hold. The file is not walkctl's or was changed.")

    if not isinstance(geo, dict):
        raise bad("is not a JSON object")
    joints, actuated, points = geo.get("joints"), geo.get("actuated"), geo.get("points")
    for key, names in (("joints", joints), ("actuated", actuated), ("points", points)):
        if not isinstance(names, list) or not all(isinstance(n, str) and n for n in names) \
                or len(set(names)) != len(names):
            raise bad(f"has '{key}' {str(names)[:80]}, not a list of distinct names")
    assert isinstance(joints, list) and isinstance(actuated, list) and isinstance(points, list)
    missing = [a for a in actuated if a not in joints]
    if missing:
        raise bad(f"names the actuated joints {', '.join(missing[:4])}, which are not among its joints "
                  f"{', '.join(joints[:8])}")
    q, tau = data.q, data.tau  # (a reference may be the generalized Acrobot's)
    if q.size and q.ndim == 2 and q.shape[1] != len(joints):
        raise bad(f"names {len(joints)} joints ({', '.join(joints[:8])}) but /simulation/q has {q.shape[1]} columns")
    if tau.size and tau.ndim == 2 and tau.shape[1] != len(actuated):
        raise bad(f"names {len(actuated)} actuated joints but /simulation/tau has {tau.shape[1]} columns")
    segments = geo.get("segments", [])
    if not isinstance(segments, list) or not all(
            isinstance(seg, list) and len(seg) == 2 and all(isinstance(i, int) and 0 <= i < len(points) for i in seg)
            for seg in segments):
        raise bad(f"has 'segments' {str(segments)[:80]}, not pairs of indices of its {len(points)} points")
