"""The result-schema module: what every walkctl result file holds, written and read here only.

Result kinds, named by the root attribute ``kind`` (``docs/result-format.md``):

* ``walk`` -- ``walkctl simulate``: ``/reference``, ``/simulation`` (with
  ``/simulation/impacts``), ``/analysis`` and, with a torque limit,
  ``/unsaturated``;
* ``poincare`` -- ``walkctl poincare``: a walk plus ``/poincare`` (and
  ``/poincare/convergence``);
* ``reference`` -- ``walkctl tune-trajectory``: ``/reference`` only;
* ``sweep`` and ``saturation_study`` -- written by :mod:`walkctl.studies`
  through the writers here.

Every file carries the root attributes of :func:`walkctl.io.hdf5.provenance`
(among them ``machine``: the CPU, the numerical packages and the BLAS in use,
read back by :func:`machine_of`; files written before it have none and read
as before), ``kind``, ``schema_version`` (:data:`SCHEMA_VERSION`; files of walkctl 0.1.0
have none and read as version 1) and ``robot``: the joint names, actuated
joints, point names and segment lines, so that figures need no second copy of
the kinematics.  Joint positions are stored per sample (``points``).  Every
dataset has a ``units`` attribute, from :data:`UNITS` (a dataset without an
entry there is not written); readers do not need it, so older files read as
before.
"""

from __future__ import annotations

import io
import json
import math
from collections import Counter
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import h5py
import numpy as np
import yaml

from ..exceptions import ResultFileError
from . import yaml_input
from .hdf5 import atomic_h5, checked_dataset, provenance, write_group
from .units import description_unit, path_unit

#: version of the layout written now; 1 is walkctl 0.1.0's
SCHEMA_VERSION = 2
KINDS = ("walk", "poincare", "reference", "sweep", "saturation_study")
#: root attribute ``checksums``: every numeric dataset (not scalar, not empty) carries HDF5's Fletcher-32
#: checksum (:func:`walkctl.io.hdf5.checked_dataset`); in a file without the attribute (written before it), the
#: checksums that are there are verified
CHECKSUMS = "fletcher32"
#: the per-sample datasets whose every value must be finite, and the groups that hold them
FINITE = ("t", "q", "qd", "tau")
_SAMPLE_GROUPS = ("simulation", "unsaturated", "reference", "runs/trajectories/")


def file_kind(path: str | Path) -> str:
    """The root ``kind`` of a result file (``walk`` for a 0.1.0 file with ``/simulation``).

    Raises
    ------
    ResultFileError
        If the file is missing or not a walkctl HDF5 file.
    """
    path = Path(path)
    if not path.is_file():
        raise ResultFileError(f"{path}: no such result file")
    try:
        with h5py.File(path, "r") as f:
            kind = _plain(f.attrs.get("kind", ""))
            if kind is not None and not isinstance(kind, str):
                raise ResultFileError(f"{path}: the root attribute 'kind' is {type(kind).__name__} "
                                      f"{str(kind)[:60]}, not one of {', '.join(KINDS)}; the file is not "
                                      f"walkctl's or was changed.")
            if kind:
                return str(kind)
            if "poincare" in f:
                return "poincare"
            if "simulation" in f:
                return "walk"
            if "reference" in f:
                return "reference"
    except OSError as exc:
        if isinstance(exc, ResultFileError):
            raise
        raise ResultFileError(f"{path}: cannot read as HDF5 ({exc})") from None
    raise ResultFileError(f"{path}: not a walkctl result file (no kind attribute and no /simulation or /reference)")


def machine_of(attrs: h5py.AttributeManager | dict[str, Any]) -> dict[str, Any]:
    """The machine a file was written on: its root attribute ``machine``, decoded
    (:func:`walkctl.numerics.machine.machine`).

    Parameters
    ----------
    attrs
        A file's root attributes (as read, or the ``attrs`` of :class:`WalkData`, :class:`SweepData` or
        :func:`read_study`).

    Returns
    -------
    dict
        ``cpu_model``, ``versions``, ``blas``, ...; ``{}`` for a file written before walkctl recorded the
        machine (or whose attribute is not a JSON object).
    """
    record = _json_attr(attrs, "machine")
    return record if isinstance(record, dict) else {}


def root_attributes(path: str | Path, *names: str) -> dict[str, Any]:
    """The root attributes ``names`` of an existing file, as plain values; ``{}`` if it is not HDF5 (for the
    checks made before a file is replaced)."""
    try:
        with h5py.File(path, "r") as f:
            return {k: _plain(f.attrs[k]) for k in names if k in f.attrs}
    except (OSError, ValueError):
        return {}


def robot_geometry(robot: Any) -> dict[str, Any]:
    """What the report needs of a robot: joint, actuator and point names, segment lines, leg length."""
    return {"joints": list(robot.joint_names), "actuated": [robot.joint_names[j] for j in robot.actuated],
            "points": list(robot.point_names), "segments": [list(p) for p in robot.segment_lines],
            "swing_segments": [k in robot.topology.swing_path for k in range(robot.n_dof)],
            "leg_length": float(robot.leg_length), "slope": float(robot.slope)}


def points_of(robot: Any, q: np.ndarray) -> np.ndarray:
    """Joint positions of every sample, shape (N, n_points, 2)."""
    from ..robots.base import over_samples

    q = np.asarray(q, dtype=float).reshape(-1, robot.n_dof)
    return over_samples(robot, "joint_positions", q).reshape(len(q), len(robot.point_names), 2)


def _root(f: h5py.File, kind: str, config_yaml: str, overrides: list[str], specs: list[dict[str, Any]],
          robot: Any | None) -> None:
    f.attrs.update(provenance(config_yaml, overrides, specs))
    f.attrs["kind"] = kind
    f.attrs["schema_version"] = SCHEMA_VERSION
    f.attrs["checksums"] = CHECKSUMS  # a reader then refuses a numeric dataset without one (rewritten)
    if robot is not None:
        f.attrs["robot"] = json.dumps(robot_geometry(robot))


# --------------------------------------------------------------------------- units
# Every dataset carries a ``units`` attribute (docs/result-format.md, "Units"): an SI string ("s", "rad",
# "rad/s", "N m", "m"), "1" for a dimensionless number, a count or an index, "text" for strings (JSON
# included); an array whose columns differ names the units of each column, "<units> (<columns>), ...", e.g.
# "rad (q), rad/s (qd)".  The strings are written here only: UNITS is the table, and the few that depend on the
# file (joint names of a section, a swept field, a metric) are made by the functions below.

#: the ``units`` of a dataset of strings
TEXT = "text"
#: xi of (3.29): p, the angular momentum sigma about the stance foot and its first two time derivatives
XI_UNITS = "rad (xi1 = p), kg m^2/s (xi2 = sigma), N m (xi3), N m/s (xi4)"
#: the coefficients of the error dynamics (5.4), e1' = mu1 e1 + mu2 e2 + mu3 e3, e in the units of xi: one per mu_i
MU_COMPONENT_UNITS = ("1/s", "1/(kg m^2)", "1/(N m s)")
MU_UNITS = ", ".join(f"{u} (mu{i + 1})" for i, u in enumerate(MU_COMPONENT_UNITS))
#: the units of an observer's state when the observer names none (its ``state_units``)
OBSERVER_UNITS = "the observer's coordinates (attribute observer of /simulation)"
#: section coordinates in general; a file names its own columns (:func:`_poincare_units`)
SECTION_UNITS = "rad (q), rad/s (qd), observer units (z): the section's coordinates (attribute coordinates)"
_RESIDUAL = "fixed_point units (the largest abs(P(x) - x) over the coordinates)"
_SAMPLES = {"t": "s", "q": "rad", "qd": "rad/s", "tau": "N m", "step": "1", "t_step": "s", "points": "m"}
_STATES = {"q_minus": "rad", "qd_minus": "rad/s", "q_plus": "rad", "qd_plus": "rad/s"}

#: group -> dataset -> ``units`` attribute; the entries in general terms are replaced by the file's own strings
UNITS: dict[str, dict[str, str]] = {
    "reference": {**_SAMPLES, "xi": XI_UNITS, "w": "N m/s^2", "mu": MU_UNITS},
    "simulation": {**_SAMPLES, "tau_requested": "N m", "q_hat": "rad", "qd_hat": "rad/s", "qd_error": "rad/s",
                   "observer_state": OBSERVER_UNITS, "estimation_error": OBSERVER_UNITS},
    "simulation/impacts": {"t": "s", **_STATES},
    # the hypotheses' metrics take the units of their descriptions (:func:`_analysis_units`)
    "analysis": {"xi_error_after_impact": XI_UNITS, "xi_error_before_impact": XI_UNITS, "step_durations": "s",
                 "swing_foot_clearance": "m", "saturated_fraction": "1"},
    "unsaturated": {**_SAMPLES, "impact_t": "s"},
    "poincare": {"fixed_point": SECTION_UNITS, "iterates": SECTION_UNITS,
                 "jacobian": "fixed_point units (row) / fixed_point units (column)",
                 "jacobian_small_step": "fixed_point units (row) / fixed_point units (column)",
                 "eigenvalues": "1", "residual": _RESIDUAL, "residuals": _RESIDUAL},
    "poincare/convergence": {"k": "1", "states": "rad (q), rad/s (qd), observer units (z)",
                             "distance": "fixed_point units (Euclidean norm over the section's coordinates)"},
    "axes": {"axis_<i>": "the swept config field's units (text for values that are not numbers)"},
    "runs": {"params": "the swept fields' units, per column (axis paths)", "params_json": TEXT,
             "metrics": "the metrics' units, per column (attribute names)", "status": TEXT, "message": TEXT,
             "wall_time": "s"},
    "runs/trajectories/<i>": {k: _SAMPLES[k] for k in ("t", "q", "qd", "tau", "step")},
    "saturation_study": {"controller": TEXT, "reference": TEXT, "lowest_limit": "N m", "walks_unsaturated": "1",
                         "peak_torque": "N m", "spectral_radius": "1", "spectral_radius_at_limit": "1",
                         "rms_tracking_error": "rad", "evaluations": "1", "message": TEXT},
}


def _per_column(parts: Iterable[tuple[str, list[str]]]) -> str:
    """``"rad (q_a, q_b), rad/s (qd_a, qd_b)"`` from (units, column names) pairs; pairs without columns drop."""
    return ", ".join(f"{units} ({', '.join(cols)})" for units, cols in parts if cols)


def _observer_units(observer: Any) -> str:
    return str(getattr(observer, "state_units", OBSERVER_UNITS))


def _simulation_units(observer: Any) -> dict[str, str]:
    return {**UNITS["simulation"], "observer_state": _observer_units(observer),
            "estimation_error": _observer_units(observer)}


def _analysis_units() -> dict[str, str]:
    """The units of ``/analysis``: the table's, and those of the hypotheses' metrics from their descriptions."""
    from ..analysis.hypotheses import HYPOTHESIS_METRICS

    return {**UNITS["analysis"], **{k: description_unit(d) or "1" for k, d in HYPOTHESIS_METRICS.items()}}


def _state_units(names: list[str], observer: Any) -> str:
    """Per-column units of states named ``q_<joint>``, ``qd_<joint>`` and ``z<i>`` (the observer's)."""
    text = _per_column([("rad", [n for n in names if n.startswith("q_")]),
                        ("rad/s", [n for n in names if n.startswith("qd_")])])
    return f"{text}, {_observer_units(observer)}" if any(n.startswith("z") for n in names) else text


def _axis_units(path: str, numeric: bool, base: dict[str, Any]) -> str:
    """The units of a swept config field from the schema (:func:`walkctl.io.units.path_unit`)."""
    return (path_unit(path, base) or "unknown") if numeric else TEXT


# --------------------------------------------------------------------------- writing
def reference_arrays(reference: Any, n: int = 701) -> dict[str, Any]:
    """The sampled reference over [0, T] as stored in ``/reference`` (constrained joints on their constraints)."""
    t = np.linspace(0.0, reference.period, n)
    full = reference.full_state(t)
    dof = full.shape[-1] // 2
    return {"t": t, "q": full[:, :dof], "qd": full[:, dof:], "xi": reference.xi(t), "w": reference.w(t),
            "tau": reference.tau(t), "mu": reference.mu(t), "points": points_of(reference.robot.robot, full[:, :dof])}


def write_reference(f: h5py.File, loaded: Any, reference: Any) -> h5py.Group:
    """``/reference``: the sampled step, its design and the experiment sections it was tuned for."""
    sections = {s: getattr(loaded.config, s).model_dump(mode="json") for s in ("robot", "trajectory")}
    return write_group(f, "reference", reference_arrays(reference), UNITS["reference"],
                       {"design": reference.describe(), "experiment_sections": sections})


def write_reference_file(path: Path, loaded: Any, reference: Any, specs: list[dict[str, Any]]) -> None:
    """A ``reference`` file (``walkctl tune-trajectory``)."""
    with atomic_h5(path) as f:
        _fill_reference_file(f, loaded, reference, specs)


def _fill_reference_file(f: h5py.File, loaded: Any, reference: Any, specs: list[dict[str, Any]]) -> None:
    _root(f, "reference", loaded.resolved_yaml(), list(loaded.overrides), specs, reference.robot.robot)
    f.attrs["status"] = "tuned"
    f.attrs["message"] = f"xi2(0) = {reference.meta.get('xi2_0')}"
    write_reference(f, loaded, reference)


def read_reference_design(path: Path) -> tuple[dict[str, Any], dict[str, Any]]:
    """(design, experiment sections) of the tuned reference stored in ``path``."""
    if not Path(path).is_file():  # missing, a folder, or a FIFO that opening would block on
        raise ResultFileError(f"{path}: no such reference file (a regular file written by 'walkctl "
                              f"tune-trajectory').")
    try:
        with h5py.File(path, "r") as f:
            verify_file(f, path, keep=lambda name: False)  # a file given as an input is checked like any read
            design = json.loads(_plain(f["reference"].attrs["design"]))
            stored = json.loads(_plain(f["reference"].attrs["experiment_sections"]))
    except ResultFileError:
        raise
    except (OSError, KeyError, TypeError, ValueError) as exc:
        raise ResultFileError(f"{path}: no tuned reference found (/reference with 'design' and "
                              f"'experiment_sections' attributes): {type(exc).__name__}. Write one with "
                              f"'walkctl tune-trajectory'.") from None
    if not isinstance(design, dict) or not isinstance(stored, dict):
        raise ResultFileError(f"{path}: /reference attributes 'design' and 'experiment_sections' must be JSON "
                              f"objects.")
    return design, stored


def _observer_arrays(built: Any, result: Any) -> dict[str, np.ndarray]:
    """Estimates and estimation errors (estimated minus true, in the observer's coordinates) per sample."""
    if result.z is None:
        return {}
    obs = built.observer
    n = result.q.shape[1]
    # the recorded q_hat is the measurement each sample used (sampled sensors hold theirs between samples)
    err = np.array([obs.estimation_error(q, qd, z, qh) for q, qd, z, qh in zip(result.q, result.qd, result.z,
                                                                                result.q_hat)])
    return {"observer_state": result.z, "q_hat": result.q_hat, "qd_hat": result.qd_hat,
            "estimation_error": err.reshape(len(result.t), -1), "qd_error": (result.qd_hat - result.qd).reshape(-1, n)}


def _write_walk_groups(f: h5py.File, loaded: Any, built: Any, result: Any, analysis: dict[str, Any]) -> None:
    write_reference(f, loaded, built.reference)
    sim = write_group(f, "simulation", {
        "t": result.t, "q": result.q, "qd": result.qd, "tau": result.tau, "tau_requested": result.tau_requested,
        "step": result.step, "t_step": result.t_step, "points": points_of(built.plant, result.q),
        **_observer_arrays(built, result)}, _simulation_units(built.observer),
        {"nfev": result.nfev, "status": result.status, "message": result.message,
         "observer": built.observer.describe(), "engine": result.info.get("engine", "scipy"),
         # why engine auto chose it (simulation.compiled.auto_engine); empty for an engine asked for by name
         "engine_choice": result.info.get("engine_choice", "")})
    imp = result.impacts
    write_group(sim, "impacts", {"t": imp.t, "q_minus": imp.q_minus, "qd_minus": imp.qd_minus,
                                 "q_plus": imp.q_plus, "qd_plus": imp.qd_plus}, UNITS["simulation/impacts"])
    arrays = {k: v for k, v in analysis.items() if k != "feasibility"}
    write_group(f, "analysis", arrays, _analysis_units(), {"controller": built.controller.describe(),
                                                           "saturation": built.saturation.describe()})
    verdict = analysis.get("feasibility")
    if verdict is not None:  # the root's: could a robot do this walk (walkctl.analysis.feasibility)
        # yes / no: every step walked, and could a robot do it; "ended early": no violation before the walk ended
        f.attrs["feasible"] = ("not judged" if not verdict.checked else "no" if not verdict.feasible
                               else "yes" if result.status == "completed" else "ended early")
        f.attrs["feasibility"] = json.dumps(verdict.as_dict())


def write_walk_file(path: Path, loaded: Any, built: Any, result: Any, analysis: dict[str, Any],
                    specs: list[dict[str, Any]], unsaturated: Any = None) -> None:
    """A ``walk`` file (``walkctl simulate``)."""
    with atomic_h5(path) as f:
        _fill_walk_file(f, loaded, built, result, analysis, specs, unsaturated)


def _fill_walk_file(f: h5py.File, loaded: Any, built: Any, result: Any, analysis: dict[str, Any],
                    specs: list[dict[str, Any]], unsaturated: Any = None) -> None:
    _root(f, "walk", loaded.resolved_yaml(), list(loaded.overrides), specs, built.plant)
    f.attrs["status"] = result.status
    f.attrs["message"] = result.message
    f.attrs["steps_completed"] = result.steps_completed
    _write_walk_groups(f, loaded, built, result, analysis)
    if unsaturated is not None:
        write_group(f, "unsaturated", {"t": unsaturated.t, "q": unsaturated.q, "qd": unsaturated.qd,
                                       "tau": unsaturated.tau, "step": unsaturated.step,
                                       "t_step": unsaturated.t_step, "impact_t": unsaturated.impacts.t},
                    UNITS["unsaturated"], {"status": unsaturated.status, "message": unsaturated.message})


def file_image(fill: Callable[..., None], *args: Any) -> bytes:
    """The bytes of the HDF5 file that ``fill(f, *args)`` writes, made in memory (nothing touches the disk).

    Written to disk unchanged (:func:`write_image`), they are the file the matching ``write_*_file`` writes.
    """
    buffer = io.BytesIO()
    with h5py.File(buffer, "w") as f:
        fill(f, *args)
    return buffer.getvalue()


def walk_image(loaded: Any, built: Any, result: Any, analysis: dict[str, Any], specs: list[dict[str, Any]],
               unsaturated: Any = None) -> bytes:
    """The ``walk`` file of :func:`write_walk_file`, in memory (:func:`file_image`)."""
    return file_image(_fill_walk_file, loaded, built, result, analysis, specs, unsaturated)


def reference_image(loaded: Any, reference: Any, specs: list[dict[str, Any]]) -> bytes:
    """The ``reference`` file of :func:`write_reference_file`, in memory (:func:`file_image`)."""
    return file_image(_fill_reference_file, loaded, reference, specs)


def write_image(path: str | Path, image: bytes) -> Path:
    """Write the bytes of a result file atomically (:func:`walkctl.numerics.atomic.atomic_path`)."""
    from ..numerics.atomic import atomic_path

    path = Path(path)
    with atomic_path(path) as tmp:
        tmp.write_bytes(image)
    return path


def read_image(image: bytes, name: str = "<in memory>") -> WalkData:
    """Read a walk, Poincaré or reference file held in memory (e.g. from :func:`walk_image`) like a file on disk."""
    try:
        with h5py.File(io.BytesIO(image), "r") as f:
            return _walk_from(f, Path(name), require_simulation=False)
    except OSError as exc:
        if isinstance(exc, ResultFileError):
            raise
        raise ResultFileError(f"{name}: cannot read as HDF5 ({exc})") from exc


def write_poincare_file(path: Path, loaded: Any, built: Any, walk: Any, analysis: dict[str, Any],
                        specs: list[dict[str, Any]], result: Any, sec: Any, states: np.ndarray,
                        distances: np.ndarray, rate: float, analytic: Any = None) -> None:
    """A ``poincare`` file (``walkctl poincare``): the long walk plus ``/poincare``."""
    with atomic_h5(path) as f:
        _fill_poincare_file(f, loaded, built, walk, analysis, specs, result, sec, states, distances, rate, analytic)


def poincare_image(loaded: Any, built: Any, walk: Any, analysis: dict[str, Any], specs: list[dict[str, Any]],
                   result: Any, sec: Any, states: np.ndarray, distances: np.ndarray, rate: float,
                   analytic: Any = None) -> bytes:
    """The ``poincare`` file of :func:`write_poincare_file`, in memory (:func:`file_image`)."""
    return file_image(_fill_poincare_file, loaded, built, walk, analysis, specs, result, sec, states, distances, rate,
                      analytic)


def _poincare_units(built: Any, sec: Any) -> tuple[list[str], dict[str, str], dict[str, str]]:
    """(section coordinates, units of ``/poincare``, units of ``/poincare/convergence``) of this robot."""
    from ..analysis.poincare import TimeSection, section_coordinates

    joints = list(built.plant.joint_names)
    nz = built.observer.n_states if isinstance(sec, TimeSection) else 0
    coordinates = section_coordinates(joints, sec, nz)
    section = _state_units(coordinates, built.observer)
    # a time section's long walk records the observer's state with the plant's, like the section
    states = _state_units(coordinates if nz else section_coordinates(joints, TimeSection(0.0)), built.observer)
    return (coordinates, {**UNITS["poincare"], "fixed_point": section, "iterates": section},
            {**UNITS["poincare/convergence"], "states": states})


def _fill_poincare_file(f: h5py.File, loaded: Any, built: Any, walk: Any, analysis: dict[str, Any],
                        specs: list[dict[str, Any]], result: Any, sec: Any, states: np.ndarray,
                        distances: np.ndarray, rate: float, analytic: Any = None) -> None:
    coordinates, units, convergence_units = _poincare_units(built, sec)
    _root(f, "poincare", loaded.resolved_yaml(), list(loaded.overrides), specs, built.plant)
    f.attrs["status"] = ("stable" if result.stable else "unstable") if result.converged else "not_converged"
    f.attrs["message"] = result.message
    f.attrs["steps_completed"] = walk.steps_completed
    _write_walk_groups(f, loaded, built, walk, analysis)
    attrs = {"section": sec.name, "phase": float(getattr(sec, "phase", float("nan"))),
             "spectral_radius": result.spectral_radius, "stable": result.stable, "converged": result.converged,
             "message": result.message, "jacobian_agreement": result.jacobian_agreement, "fitted_rate": rate,
             "evaluations": result.evaluations, "steps": list(result.steps),
             "engine": result.extra.get("engine", "scipy"), "coordinates": coordinates}
    if analytic is not None:
        attrs["analytic_test"] = {"eigenvalues_79": [abs(e) for e in analytic.eigenvalues_79],
                                  "eigenvalues_saltation": [abs(e) for e in analytic.eigenvalues]}
    g = write_group(f, "poincare", {
        "fixed_point": result.fixed_point, "jacobian": result.jacobian,
        "jacobian_small_step": result.jacobian_small_step, "eigenvalues": result.eigenvalues.astype(complex),
        "residual": result.residual, "iterates": result.iterates, "residuals": result.residuals}, units, attrs)
    write_group(g, "convergence", {"k": np.arange(len(distances)), "distance": distances, "states": states},
                convergence_units)


# --------------------------------------------------------------------------- reading
@dataclass
class PoincareData:
    """The ``/poincare`` group of a result file written by ``walkctl poincare``.

    Missing datasets read as empty arrays, missing numbers as NaN.
    """

    section: str
    phase: float
    spectral_radius: float
    stable: bool
    converged: bool
    message: str
    jacobian_agreement: float
    fitted_rate: float
    fixed_point: np.ndarray
    jacobian: np.ndarray
    jacobian_small_step: np.ndarray
    eigenvalues: np.ndarray
    iterates: np.ndarray
    residuals: np.ndarray
    k: np.ndarray
    distance: np.ndarray
    states: np.ndarray

    @property
    def residual(self) -> float:
        """Last residual of the fixed-point search (NaN if none)."""
        return float(self.residuals[-1]) if self.residuals.size else math.nan

    @property
    def section_label(self) -> str:
        """E.g. ``"post-impact section"`` or ``"time section t = 0.35 s"``."""
        if self.section == "time":
            return f"time section t = {self.phase:.4g} s" if math.isfinite(self.phase) else "time section"
        return "post-impact section" if self.section == "post_impact" else f"{self.section} section"


@dataclass
class MuData:
    """The functions mu of the error dynamics stored in ``/reference`` (Figs. 5.1, 5.6, 5.9).

    Missing datasets read as empty arrays.
    """

    t: np.ndarray
    mu: np.ndarray
    derivatives_t: np.ndarray
    derivatives: np.ndarray
    box: np.ndarray
    prism: np.ndarray
    simplices: np.ndarray
    summary: dict[str, Any] = field(default_factory=dict)

    @property
    def has_polytopes(self) -> bool:
        return bool(self.box.size and self.prism.size and self.simplices.size)

    @property
    def derivative_order(self) -> int:
        """Highest stored derivative order (-1 if none, or if the shapes do not fit ``derivatives_t``)."""
        d = self.derivatives
        if d.ndim != 3 or d.shape[0] != len(self.derivatives_t) or d.shape[0] < 2 or d.shape[1] != 3:
            return -1
        return d.shape[2] - 1


@dataclass
class UnsaturatedWalk:
    """The ``/unsaturated`` group: the same walk simulated without the torque limit."""

    status: str
    message: str
    arrays: dict[str, np.ndarray]


@dataclass
class WalkData:
    """Everything the report needs from a result file (arrays as NumPy)."""

    attrs: dict[str, Any]
    config: dict[str, Any]
    design: dict[str, Any]
    controller: dict[str, Any]
    saturation: dict[str, Any]
    reference: dict[str, np.ndarray]
    simulation: dict[str, np.ndarray]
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
        n = self.simulation["q"].shape[1] if self.simulation["q"].ndim == 2 else 0
        return list(self.geometry.get("joints") or [f"q{i + 1}" for i in range(n)])

    @property
    def actuated_joints(self) -> list[str]:
        m = self.simulation["tau"].shape[1] if self.simulation["tau"].ndim == 2 else 0
        return list(self.geometry.get("actuated") or [f"tau{i + 1}" for i in range(m)])

    @property
    def step_time(self) -> float | None:
        """Reference step time T [s]: the design's, else the end of the reference."""
        if self.design.get("step_time") is not None:
            return float(self.design["step_time"])
        t = self.reference["t"]
        return float(t[-1]) if t.size else None


# --------------------------------------------------------------------------- reading

#: dataset name -> trailing shape used when the dataset is missing
_REFERENCE = {"t": (), "q": (2,), "qd": (2,), "tau": (1,), "points": (0, 2)}
_SIMULATION = {"t": (), "q": (2,), "qd": (2,), "tau": (1,), "tau_requested": (1,), "step": (), "t_step": (),
               "q_hat": (2,), "qd_hat": (2,), "estimation_error": (2,), "points": (0, 2)}
_IMPACTS = {"t": (), "q_minus": (2,), "qd_minus": (2,), "q_plus": (2,), "qd_plus": (2,)}
_ANALYSIS = {"xi_error_after_impact": (4,), "xi_error_before_impact": (4,), "step_durations": (),
             "swing_foot_clearance": (), "saturated_fraction": (),
             **{k: () for k in ("min_normal_force", "max_friction_ratio",
                                                            "impact_normal_impulse", "impact_friction_ratio",
                                                            "liftoff_velocity", "max_range_violation")}}
_MU = {"mu": (3,), "mu_derivatives_t": (), "mu_derivatives": (3, 5), "polytope_box": (3,),
       "polytope_prism": (3,), "polytope_prism_simplices": (3,)}
_UNSATURATED = {"t": (), "q": (2,), "qd": (2,), "tau": (1,), "step": (), "t_step": (), "impact_t": ()}


def _json_attr(attrs: h5py.AttributeManager | dict[str, Any], key: str) -> Any:
    """A JSON-encoded attribute, decoded; ``{}`` if missing or not valid JSON."""
    raw = attrs.get(key)
    if raw is None:
        return {}
    if isinstance(raw, bytes):
        raw = raw.decode()
    try:
        return json.loads(raw)
    except (TypeError, ValueError):
        return {}


def _plain(value: Any) -> Any:
    """HDF5 attribute value as a plain Python object."""
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.generic):
        return value.item()
    return value


def _damaged(path: Any, what: str) -> ResultFileError:
    return ResultFileError(f"{path}: {what}. The file was changed or damaged after walkctl wrote it; write it "
                           f"again (the command that made it).")


def _check_samples(path: Any, name: str, value: np.ndarray) -> None:
    """A per-sample dataset (:data:`FINITE`) of a sample group: finite, and a time that never runs backwards."""
    if value.dtype.kind not in "biufc":
        return
    bad = ~np.isfinite(value)
    if bad.any():
        first = int(np.argwhere(bad)[0][0])
        raise _damaged(path, f"/{name} holds {int(bad.sum())} values that are not finite (NaN or inf; the first "
                             f"in row {first}); walkctl writes finite samples there")
    if name.rsplit("/", 1)[-1] == "t" and value.ndim == 1 and value.size > 1:
        back = np.flatnonzero(np.diff(value) < 0)
        if back.size:
            i = int(back[0])
            raise _damaged(path, f"/{name} runs backwards (row {i + 1}: {value[i + 1]:.6g} s after {value[i]:.6g} "
                                 f"s); time never decreases in a walkctl file")


def _is_sample(name: str) -> bool:
    group, _, leaf = name.rpartition("/")
    return leaf in FINITE and (group in _SAMPLE_GROUPS or group.startswith("runs/trajectories/"))


def verify_file(f: h5py.File, path: Any = None, keep: Callable[[str], bool] = lambda name: True
                ) -> dict[str, np.ndarray]:
    """Read every dataset of an open result file once, so that each checksum is verified, and check the samples.

    Parameters
    ----------
    f
        The open file.
    path
        Names the file in messages (default: its file name).
    keep
        Which datasets' values to return (by name, without the leading ``/``); the others are read, checked
        and dropped (a sweep's trajectories, when only its table is wanted).

    Returns
    -------
    dict of str to ndarray
        The values read, by name, for the readers to use instead of reading again.

    Raises
    ------
    ResultFileError
        A dataset whose checksum fails (Fletcher-32 reads as an OSError), a numeric dataset without one in a
        file that says every one has one (root attribute ``checksums``), a per-sample dataset (t, q, qd, tau of
        a walk, a reference or a kept trajectory) with NaN or inf, or a time that runs backwards.
    """
    path = path if path is not None else f.filename
    required = _plain(f.attrs.get("checksums", "")) == CHECKSUMS
    found: list[tuple[str, h5py.Dataset]] = []  # the objects as visited: a lookup by path costs as much again
    f.visititems(lambda name, obj: found.append((name, obj)) if isinstance(obj, h5py.Dataset) else None)
    out: dict[str, np.ndarray] = {}
    for name, ds in found:
        numeric = ds.dtype.kind in "biufc" and ds.ndim >= 1 and ds.size > 0
        if numeric and required and not ds.fletcher32:
            raise _damaged(path, f"/{name} has no checksum, though walkctl writes one on every numeric dataset "
                                 f"(root attribute checksums = {CHECKSUMS})")
        if not numeric or not ds.fletcher32:
            continue  # strings and scalars carry no checksum: they are read and checked where they are used
        try:
            value = np.asarray(ds[()])
        except (OSError, ValueError, TypeError) as exc:  # a Fletcher-32 mismatch reads as OSError
            raise _damaged(path, f"/{name} cannot be read: its data fail their checksum or are damaged "
                                 f"({type(exc).__name__}: {str(exc)[:120]})") from None
        if _is_sample(name):
            _check_samples(path, name, value)
        if keep(name):
            out[name] = value
    return out


def _arrays(f: h5py.File, group: str, spec: dict[str, tuple[int, ...]],
            verified: dict[str, np.ndarray] | None = None) -> dict[str, np.ndarray]:
    """Datasets of ``group``; a missing group or dataset reads as an empty array; ``verified``: the values
    :func:`verify_file` read (taken from there instead of read again).

    Raises
    ------
    ResultFileError
        A dataset that fails its checksum or cannot be read, or whose number of dimensions differs from the
        schema's (``spec``: the trailing shape, 0 for any length).
    """
    g = f.get(group)
    out = {}
    for name, tail in spec.items():
        ds = g.get(name) if isinstance(g, h5py.Group) else None
        if not isinstance(ds, h5py.Dataset):
            out[name] = np.zeros((0, *tail))
            continue
        key = f"{group}/{name}"
        if verified is not None and key in verified:
            value = verified[key]
        else:
            try:
                value = np.asarray(ds[()])
            except (OSError, ValueError, TypeError) as exc:  # a Fletcher-32 mismatch reads as OSError
                raise _damaged(f.filename, f"/{group}/{name} cannot be read: its data fail their checksum or are "
                                           f"damaged ({type(exc).__name__}: {str(exc)[:120]})") from None
            if _is_sample(key):
                _check_samples(f.filename, key, value)
        if value.ndim != 1 + len(tail) or value.dtype.kind not in "biufc":
            raise ResultFileError(f"{f.filename}: /{group}/{name} has shape {value.shape} and type {value.dtype}; "
                                  f"walkctl writes {1 + len(tail)}-dimensional numbers there. The file is not "
                                  f"walkctl's or was changed.")
        out[name] = value
    return out


_POINCARE = {"fixed_point": (), "jacobian": (0,), "jacobian_small_step": (0,), "eigenvalues": (),
             "iterates": (0,), "residuals": ()}
_CONVERGENCE = {"k": (), "distance": (), "states": (4,)}


def _float_attr(attrs: h5py.AttributeManager, key: str) -> float:
    try:
        return float(attrs[key])
    except (KeyError, TypeError, ValueError):
        return math.nan


def _read_poincare(f: h5py.File, verified: dict[str, np.ndarray] | None = None) -> PoincareData | None:
    """The ``/poincare`` group, or ``None`` if the file has none."""
    g = f.get("poincare")
    if not isinstance(g, h5py.Group):
        return None
    a = g.attrs
    arrays = _arrays(f, "poincare", _POINCARE, verified)
    conv = _arrays(f, "poincare/convergence", _CONVERGENCE, verified)
    return PoincareData(
        section=str(_plain(a.get("section", "?"))), phase=_float_attr(a, "phase"),
        spectral_radius=_float_attr(a, "spectral_radius"), stable=bool(a.get("stable", False)),
        converged=bool(a.get("converged", False)), message=str(_plain(a.get("message", ""))),
        jacobian_agreement=_float_attr(a, "jacobian_agreement"), fitted_rate=_float_attr(a, "fitted_rate"),
        **arrays, **conv)


def _read_mu(f: h5py.File, verified: dict[str, np.ndarray] | None = None) -> MuData | None:
    """The functions mu in ``/reference``, or ``None`` if the file has no ``/reference/mu`` on ``/reference/t``."""
    a = _arrays(f, "reference", {"t": (), **_MU}, verified)
    if a["mu"].size == 0 or a["mu"].shape != (len(a["t"]), 3):
        return None
    return MuData(t=a["t"], mu=a["mu"], derivatives_t=a["mu_derivatives_t"], derivatives=a["mu_derivatives"],
                  box=a["polytope_box"], prism=a["polytope_prism"],
                  simplices=a["polytope_prism_simplices"].astype(int),
                  summary=_json_attr(f["reference"].attrs, "mu_summary"))


def _read_unsaturated(f: h5py.File, verified: dict[str, np.ndarray] | None = None) -> UnsaturatedWalk | None:
    """The ``/unsaturated`` group, or ``None`` if the file has none (or it has no samples)."""
    g = f.get("unsaturated")
    if not isinstance(g, h5py.Group):
        return None
    arrays = _arrays(f, "unsaturated", _UNSATURATED, verified)
    if arrays["t"].size == 0:
        return None
    return UnsaturatedWalk(status=str(_plain(g.attrs.get("status", "unknown"))),
                           message=str(_plain(g.attrs.get("message", ""))), arrays=arrays)


def _parse_config(text: Any) -> dict[str, Any]:
    """The resolved experiment YAML, or ``{}`` if it cannot be parsed."""
    try:
        data = yaml_input.loads(_plain(text) or "")
    except yaml.YAMLError:
        return {}
    return data if isinstance(data, dict) else {}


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


def _check_lengths(path: Path, group: str, arrays: dict[str, np.ndarray]) -> None:
    """Every per-sample dataset of ``group`` has as many rows as its ``t``."""
    n = len(arrays.get("t", ()))
    bad = [f"{k} {len(v)}" for k, v in arrays.items() if k != "t" and len(v) and len(v) != n]
    if bad:
        raise ResultFileError(f"{path}: /{group} has {n} times but {', '.join(bad[:4])} rows; the file is not "
                              f"walkctl's or was changed.")


def _walk_from(f: h5py.File, path: Path, require_simulation: bool) -> WalkData:
    """The :class:`WalkData` of an open result file (``path`` names it in messages)."""
    if require_simulation and "simulation" not in f:
        raise ResultFileError(f"{path}: no /simulation group (is this a tuned reference only?)")
    if "reference" not in f and not require_simulation:
        raise ResultFileError(f"{path}: no /reference group")
    verified = verify_file(f, path)  # every dataset, those this reader does not use included
    attrs = {k: _plain(v) for k, v in f.attrs.items()}
    analysis_attrs = f["analysis"].attrs if "analysis" in f else {}
    reference_attrs = f["reference"].attrs if "reference" in f else {}
    data = WalkData(
        attrs=attrs,
        config=_parse_config(attrs.get("config")),
        design=_json_attr(reference_attrs, "design"),
        controller=_json_attr(analysis_attrs, "controller"),
        saturation=_json_attr(analysis_attrs, "saturation"),
        reference=_arrays(f, "reference", _REFERENCE, verified),
        simulation=_arrays(f, "simulation", _SIMULATION, verified),
        impacts=_arrays(f, "simulation/impacts", _IMPACTS, verified),
        analysis=_arrays(f, "analysis", _ANALYSIS, verified),
        poincare=_read_poincare(f, verified),
        mu=_read_mu(f, verified),
        unsaturated=_read_unsaturated(f, verified),
        observer=_json_attr(dict(f["simulation"].attrs), "observer") if "simulation" in f else {},
        simulation_attrs={k: _plain(v) for k, v in f["simulation"].attrs.items() if k != "observer"}
        if "simulation" in f else {},
    )
    _check_lengths(path, "simulation", data.simulation)
    _check_lengths(path, "reference", data.reference)
    if require_simulation and data.simulation["t"].size == 0:
        raise ResultFileError(f"{path}: /simulation holds no samples (an empty /simulation/t); a walkctl walk "
                              f"has at least its initial state. The file is not walkctl's or was changed.")
    _check_geometry(path, data)
    return data


def _check_geometry(path: Path, data: WalkData) -> None:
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
    q, tau = data.simulation["q"], data.simulation["tau"]  # (a reference may be the generalized Acrobot's)
    if q.size and q.ndim == 2 and q.shape[1] != len(joints):
        raise bad(f"names {len(joints)} joints ({', '.join(joints[:8])}) but /simulation/q has {q.shape[1]} columns")
    if tau.size and tau.ndim == 2 and tau.shape[1] != len(actuated):
        raise bad(f"names {len(actuated)} actuated joints but /simulation/tau has {tau.shape[1]} columns")
    segments = geo.get("segments", [])
    if not isinstance(segments, list) or not all(
            isinstance(seg, list) and len(seg) == 2 and all(isinstance(i, int) and 0 <= i < len(points) for i in seg)
            for seg in segments):
        raise bad(f"has 'segments' {str(segments)[:80]}, not pairs of indices of its {len(points)} points")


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




# --------------------------------------------------------------------------- studies
def write_study_file(path: Path, loaded: Any, columns: dict[str, list[Any]], thesis_limits: dict[str, float]) -> None:
    """A ``saturation_study`` file: ``/saturation_study`` with one dataset per column of the table."""
    with atomic_h5(path) as f:
        _root(f, "saturation_study", loaded.resolved_yaml(), list(loaded.overrides), [], None)
        f.attrs["status"] = "complete"
        n = len(next(iter(columns.values()), []))
        f.attrs["message"] = f"{n} (controller, reference) pairs"
        arrays = {name: _strings_array(values) if values and isinstance(values[0], str)
                  else np.array(values, dtype=float) for name, values in columns.items()}
        write_group(f, "saturation_study", arrays, UNITS["saturation_study"], {"thesis_limits": thesis_limits})


def read_study(path: str | Path) -> dict[str, Any]:
    """The columns of a ``saturation_study`` file, its thesis limits and its root attributes (``attrs``)."""
    path = Path(path)
    try:
        with h5py.File(path, "r") as f:
            verify_file(f, path, keep=lambda name: False)
            g = f["saturation_study"]
            cols: dict[str, Any] = {}
            for k in g:
                data = g[k][()]
                cols[k] = [v.decode() if isinstance(v, bytes) else v for v in data.tolist()]
            return {"columns": cols, "thesis_limits": _json_attr(g.attrs, "thesis_limits"),
                    "attrs": {k: _plain(v) for k, v in f.attrs.items()}}
    except ResultFileError:
        raise
    except (OSError, KeyError) as exc:
        raise ResultFileError(f"{path}: not a saturation-study file (/saturation_study): {exc}") from None


# --------------------------------------------------------------------------- sweeps
PENDING = "pending"
COMPLETED = "completed"


def _num(value: Any) -> str:
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def write_sweep_file(path: Path, attrs: dict[str, Any], config_yaml: str, overrides: list[str],
                     axes: list[tuple[str, list[Any]]], params: list[tuple[Any, ...]], metric_names: list[str],
                     metric_descriptions: list[str], records: dict[int, Any],
                     trajectories: dict[int, dict[str, Any]]) -> dict[str, int]:
    """A ``sweep`` file from its run records (``index -> record`` with status, message, metrics, wall_time).

    Returns the count of runs per status (``pending`` for runs without a record).
    """
    n = len(params)
    status = [records[i].status if i in records else PENDING for i in range(n)]
    counts: dict[str, int] = {}
    for s in status:
        counts[s] = counts.get(s, 0) + 1
    base = _parse_config(config_yaml)
    with atomic_h5(path) as f:
        _root(f, "sweep", config_yaml, overrides, [], None)
        f.attrs.update(attrs)
        f.attrs.update({"complete": PENDING not in counts, "counts": json.dumps(counts),
                        "status": "complete" if PENDING not in counts else "incomplete",
                        "message": ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))})
        axis_units = _write_axes(f, axes, base)
        # a column of a non-numeric axis is NaN in params: its values are in params_json
        params_units = _per_column([(u if u != TEXT else "NaN: text in params_json", [p]) for u, (p, _) in
                                    zip(axis_units, axes)])
        metric_units = _per_column([(description_unit(d) or "1", [k]) for k, d in
                                    zip(metric_names, metric_descriptions)])
        m = np.array([[records[i].metrics.get(k, math.nan) if i in records else math.nan for k in metric_names]
                      for i in range(n)]).reshape(n, len(metric_names))
        g = write_group(f, "runs", {
            "params": np.array([[_numeric(v) for v in p] for p in params]).reshape(n, -1),
            "params_json": _strings_array([json.dumps(list(p)) for p in params]),
            "metrics": m, "status": _strings_array(status),
            "message": _strings_array([records[i].message if i in records else "" for i in range(n)]),
            "wall_time": np.array([records[i].wall_time if i in records else math.nan for i in range(n)])},
            {**UNITS["runs"], "params": params_units or "1", "metrics": metric_units or "1"})
        g["metrics"].attrs["names"] = json.dumps(metric_names)
        g["metrics"].attrs["descriptions"] = json.dumps(metric_descriptions)
        for i, traj in sorted(trajectories.items()):
            write_group(g, f"trajectories/{i}", traj, UNITS["runs/trajectories/<i>"])
    return counts


def _write_axes(f: h5py.File, axes: list[tuple[str, list[Any]]], base: dict[str, Any]) -> list[str]:
    """``/axes/axis_<i>``: each axis's values (numbers, else their JSON text) and config path; returns their units."""
    ax = f.create_group("axes")
    units = []
    for i, (axis_path, values) in enumerate(axes):
        nums = [_numeric(v) for v in values]
        numeric = not any(math.isnan(x) for x in nums)
        data = np.array(nums) if numeric else _strings_array([json.dumps(v) for v in values])
        units.append(_axis_units(axis_path, numeric, base))
        checked_dataset(ax, f"axis_{i}", data, units[-1]).attrs["path"] = axis_path
    return units


def _strings_array(values: list[str]) -> np.ndarray:
    """Strings as HDF5 variable-length UTF-8."""
    return np.array(values, dtype=h5py.string_dtype())


def _numeric(v: Any) -> float:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else math.nan


@dataclass
class SweepAxis:
    """One axis of a sweep.

    Attributes
    ----------
    path : str
        Config field swept, e.g. ``"saturation.tau_max"``.
    spec : dict
        The axis as written in the sweep file (``grid``, ``values`` or
        ``distribution`` with its parameters).
    values : ndarray
        The axis values: float if numeric, else the JSON text of each value.
    """

    path: str
    spec: dict[str, Any]
    values: np.ndarray

    @property
    def kind(self) -> str:
        """``"grid"``, ``"values"`` or ``"random"``."""
        return "grid" if "grid" in self.spec else "values" if "values" in self.spec else "random"

    @property
    def numeric(self) -> bool:
        return self.values.dtype.kind in "fiu"

    @property
    def random(self) -> bool:
        return self.kind == "random"

    def describe(self) -> str:
        """E.g. ``"grid 2 .. 24, 12 values"`` or ``"uniform in [4.5, 5.5], 200 samples"``."""
        s = self.spec
        if self.kind == "grid":
            g = s["grid"]
            return f"grid {_num(g.get('start'))} .. {_num(g.get('stop'))}, {g.get('num')} values"
        if self.kind == "values":
            vals = s.get("values", [])
            text = ", ".join(json.dumps(v) for v in vals)
            return f"values [{text}]" if len(text) < 60 else f"{len(vals)} values [{text[:50]}...]"
        dist = s.get("distribution", "?")
        if dist == "normal":
            law = f"normal, mean {_num(s.get('mean'))}, std {_num(s.get('std'))}"
        else:
            law = f"{dist} in [{_num(s.get('low'))}, {_num(s.get('high'))}]"
        return f"{law}, {s.get('samples', len(self.values))} samples"


@dataclass
class SweepData:
    """Everything the report needs from a sweep file (arrays as NumPy).

    ``params``, ``metrics``, ``status``, ``message`` and ``wall_time`` have one
    row per run written to the file, ordered as the sweep's runs
    (``itertools.product`` over the axes, last axis fastest, for
    ``combine: product``).
    """

    path: Path
    attrs: dict[str, Any]
    spec: dict[str, Any]
    axes: list[SweepAxis]
    metric_names: list[str]
    metric_descriptions: list[str]
    params: np.ndarray
    params_json: list[str]
    metrics: np.ndarray
    status: np.ndarray
    message: list[str]
    wall_time: np.ndarray
    counts: dict[str, int] = field(default_factory=dict)

    @property
    def name(self) -> str:
        """The sweep's name (from its sweep file), else the file stem."""
        return str(self.spec.get("name") or self.path.stem)

    @property
    def description(self) -> str:
        return str(self.spec.get("description") or "")

    @property
    def combine(self) -> str:
        return str(self.attrs.get("combine", self.spec.get("combine", "product")))

    @property
    def n_runs(self) -> int:
        """Runs written to the file (made or pending)."""
        return len(self.status)

    @property
    def n_combinations(self) -> int:
        """Runs of the whole sweep: the product (or, for zip, the common length) of the axis lengths."""
        lengths = [len(a.values) for a in self.axes]
        if not lengths:
            return self.n_runs
        return int(np.prod(lengths)) if self.combine == "product" else min(lengths)

    @property
    def complete(self) -> bool:
        return bool(self.attrs.get("complete", PENDING not in self.counts))

    @property
    def ran(self) -> np.ndarray:
        """Whether each run was made (its status is not ``pending``), shape (N,)."""
        return self.status != PENDING

    @property
    def walked(self) -> np.ndarray:
        """Whether each run walked every step: the ``walked`` metric if recorded, else the status."""
        if "walked" in self.metric_names:
            w = self.metrics[:, self.metric_names.index("walked")]
            return np.isfinite(w) & (w > 0.5) & self.ran
        return self.status == COMPLETED

    def metric(self, name: str) -> np.ndarray:
        """The values of one metric, shape (N,)."""
        return self.metrics[:, self.metric_names.index(name)]

    @property
    def random_axes(self) -> list[int]:
        """Indices of the Monte Carlo axes."""
        return [i for i, a in enumerate(self.axes) if a.random]

    @property
    def is_2d_grid(self) -> bool:
        """A product of exactly two numeric grid or list axes."""
        return (self.combine == "product" and len(self.axes) == 2
                and all(a.numeric and not a.random for a in self.axes))

    @property
    def is_1d_grid(self) -> bool:
        """A single grid or list axis."""
        return len(self.axes) == 1 and not self.axes[0].random


def _strings(ds: h5py.Dataset) -> list[str]:
    return [str(s) for s in ds.asstr()[()]] if ds.shape else []


def _json(value: Any, default: Any) -> Any:
    try:
        out = json.loads(_plain(value))
    except (TypeError, ValueError):
        return default
    return out if isinstance(out, type(default)) else default


def _count(status: Iterable[object]) -> dict[str, int]:
    return dict(Counter(str(s) for s in status))


def read_sweep(path: str | Path) -> SweepData:
    """Read a sweep file written by ``walkctl sweep``.

    Parameters
    ----------
    path : str or Path
        The HDF5 sweep file.

    Returns
    -------
    SweepData

    Raises
    ------
    ResultFileError
        If the file does not exist, is not HDF5, is not a sweep file or has no
        ``/runs`` group.
    """
    path = Path(path)
    if not path.is_file():
        raise ResultFileError(f"{path}: no such sweep file")
    try:
        with h5py.File(path, "r") as f:
            attrs = {k: _plain(v) for k, v in f.attrs.items()}
            if attrs.get("kind") != "sweep":
                raise ResultFileError(f"{path}: not a sweep file (root attribute kind = {attrs.get('kind')!r})")
            if "runs" not in f:
                raise ResultFileError(f"{path}: no /runs group")
            # every dataset's checksum, the kept trajectories' too (read, checked, dropped: the table is wanted)
            verify_file(f, path, keep=lambda name: False)
            try:
                spec = yaml_input.loads(str(attrs.get("sweep", "")) or "") or {}
            except yaml.YAMLError:
                spec = {}
            axis_specs = _json(attrs.get("axes"), [])
            axes = []
            for i in range(len(f["axes"]) if "axes" in f else 0):
                ds = f[f"axes/axis_{i}"]
                values = np.asarray(ds[()], dtype=float) if ds.dtype.kind in "fiu" else np.array(_strings(ds))
                a_spec = axis_specs[i] if i < len(axis_specs) and isinstance(axis_specs[i], dict) else {}
                axes.append(SweepAxis(str(_plain(ds.attrs.get("path", a_spec.get("path", f"axis {i}")))),
                                      a_spec, values))
            runs = f["runs"]
            status = np.array(_strings(runs["status"]), dtype=object)
            n = len(status)
            m = runs["metrics"]
            names = _json(m.attrs.get("names"), _json(attrs.get("metrics"), []))
            descriptions = _json(m.attrs.get("descriptions"), [])
            descriptions += [""] * (len(names) - len(descriptions))
            return SweepData(
                path=path, attrs=attrs, spec=spec if isinstance(spec, dict) else {}, axes=axes,
                metric_names=[str(x) for x in names], metric_descriptions=[str(x) for x in descriptions],
                params=np.asarray(runs["params"][()], dtype=float).reshape(n, -1),
                params_json=_strings(runs["params_json"]) if "params_json" in runs else [""] * n,
                metrics=np.asarray(m[()], dtype=float).reshape(n, len(names)),
                status=status,
                message=_strings(runs["message"]) if "message" in runs else [""] * n,
                wall_time=np.asarray(runs["wall_time"][()], dtype=float) if "wall_time" in runs
                else np.full(n, math.nan),
                counts=_count(status))
    except OSError as exc:
        if isinstance(exc, ResultFileError):
            raise
        raise ResultFileError(f"{path}: cannot read as HDF5 ({exc})") from exc
    except KeyError as exc:
        raise ResultFileError(f"{path}: incomplete sweep file ({exc})") from exc




def read_sweep_trajectories(path: str | Path) -> dict[int, dict[str, np.ndarray]]:
    """The trajectories a sweep kept (``keep_trajectories``): run index -> ``{t, q, qd, tau, step}``; ``{}`` if none.

    Raises
    ------
    ResultFileError
        If the file cannot be read or a trajectory fails its checksum.
    """
    path = Path(path)
    try:
        with h5py.File(path, "r") as f:
            group = f.get("runs/trajectories")
            if not isinstance(group, h5py.Group):
                return {}
            verified = verify_file(f, path)
            spec = {"t": (), "q": (0,), "qd": (0,), "tau": (0,), "step": ()}
            return {int(k): {name: v for name, v in _arrays(f, f"runs/trajectories/{k}", spec, verified).items()}
                    for k in sorted(group, key=lambda k: int(k)) if k.isdigit()}
    except OSError as exc:
        if isinstance(exc, ResultFileError):
            raise
        raise ResultFileError(f"{path}: cannot read as HDF5 ({exc})") from exc
