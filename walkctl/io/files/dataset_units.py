"""The ``units`` attribute of every dataset of a result file (``docs/result-format.md``, "Units").

An SI string ("s", "rad", "rad/s", "N m", "m"), "1" for a dimensionless number, a count or an index, "text" for
strings (JSON included); an array whose columns differ names the units of each column, "<units> (<columns>), ...",
e.g. "rad (q), rad/s (qd)".  The strings are written here only: :data:`UNITS` is the table, and the few that
depend on the file (joint names of a section, a swept field, a metric) are made by the functions below.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

from ..units import description_unit, path_unit

if TYPE_CHECKING:
    from ...observers.base import Observer

#: the ``units`` of a dataset of strings
TEXT = "text"
#: xi of (3.29): p, the angular momentum sigma about the stance foot and its first two time derivatives
XI_UNITS = "rad (xi1 = p), kg m^2/s (xi2 = sigma), N m (xi3), N m/s (xi4)"
#: an HZD gait's outputs y = H0 q - h_d(s) (p columns), then their rates (p columns)
OUTPUT_UNITS = "rad (y), rad/s (dy/dt)"
#: the coefficients of the error dynamics (5.4), e1' = mu1 e1 + mu2 e2 + mu3 e3, e in the units of xi: one per mu_i
MU_COMPONENT_UNITS = ("1/s", "1/(kg m^2)", "1/(N m s)")
MU_UNITS = ", ".join(f"{u} (mu{i + 1})" for i, u in enumerate(MU_COMPONENT_UNITS))
#: the units of an observer's state when the observer names none (its ``state_units``)
OBSERVER_UNITS = "the observer's coordinates (attribute observer of /simulation)"
#: section coordinates in general; a file names its own columns (:func:`walkctl.io.files.poincare._poincare_units`)
SECTION_UNITS = "rad (q), rad/s (qd), observer units (z): the section's coordinates (attribute coordinates)"
_RESIDUAL = "fixed_point units (the largest abs(P(x) - x) over the coordinates)"
_SAMPLES = {"t": "s", "q": "rad", "qd": "rad/s", "tau": "N m", "step": "1", "t_step": "s", "points": "m"}
_STATES = {"q_minus": "rad", "qd_minus": "rad/s", "q_plus": "rad", "qd_plus": "rad/s"}

#: group -> dataset -> ``units`` attribute; the entries in general terms are replaced by the file's own strings
UNITS: dict[str, dict[str, str]] = {
    "reference": {**_SAMPLES, "xi": XI_UNITS, "w": "N m/s^2", "mu": MU_UNITS, "theta": "rad"},
    "simulation": {**_SAMPLES, "tau_requested": "N m", "q_hat": "rad", "qd_hat": "rad/s", "qd_error": "rad/s",
                   "observer_state": OBSERVER_UNITS, "estimation_error": OBSERVER_UNITS},
    "simulation/impacts": {"t": "s", **_STATES},
    # the hypotheses' metrics take the units of their descriptions (:func:`_analysis_units`)
    "analysis": {"xi_error_after_impact": XI_UNITS, "xi_error_before_impact": XI_UNITS, "step_durations": "s",
                 "output_error_after_impact": OUTPUT_UNITS, "output_error_before_impact": OUTPUT_UNITS,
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
                         "rms_tracking_error": "rad", "evaluations": "1", "message": TEXT, "walk_limit": "N m"},
}


def _per_column(parts: Iterable[tuple[str, list[str]]]) -> str:
    """``"rad (q_a, q_b), rad/s (qd_a, qd_b)"`` from (units, column names) pairs; pairs without columns drop."""
    return ", ".join(f"{units} ({', '.join(cols)})" for units, cols in parts if cols)


def _observer_units(observer: Observer) -> str:
    return str(getattr(observer, "state_units", OBSERVER_UNITS))


def _simulation_units(observer: Observer) -> dict[str, str]:
    return {**UNITS["simulation"], "observer_state": _observer_units(observer),
            "estimation_error": _observer_units(observer)}


def _analysis_units() -> dict[str, str]:
    """The units of ``/analysis``: the table's, and those of the hypotheses' metrics from their descriptions."""
    from ...analysis.hypotheses import HYPOTHESIS_METRICS

    return {**UNITS["analysis"], **{k: description_unit(d) or "1" for k, d in HYPOTHESIS_METRICS.items()}}


def _state_units(names: list[str], observer: Observer) -> str:
    """Per-column units of states named ``q_<joint>``, ``qd_<joint>`` and ``z<i>`` (the observer's)."""
    text = _per_column([("rad", [n for n in names if n.startswith("q_")]),
                        ("rad/s", [n for n in names if n.startswith("qd_")])])
    return f"{text}, {_observer_units(observer)}" if any(n.startswith("z") for n in names) else text


def _axis_units(path: str, numeric: bool, base: dict[str, Any]) -> str:
    """The units of a swept config field from the schema (:func:`walkctl.io.units.path_unit`)."""
    return (path_unit(path, base) or "unknown") if numeric else TEXT

