"""The ``/poincare`` group of a ``poincare`` file (``walkctl poincare``): the fixed point, its Jacobian and
eigenvalues, and the convergence of the long walk to it.  The rest of the file is a walk's
(:func:`walkctl.io.files.walk.poincare_layout`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .dataset_units import UNITS, _state_units
from .layout import GroupLayout, Groups
from .schema import _float_attr, _plain

if TYPE_CHECKING:
    from ...analysis.hybrid_stability import AnalyticStability
    from ...analysis.poincare import PoincareResult, PostImpactSection, TimeSection
    from ...experiment.build import Built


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


_POINCARE = {"fixed_point": (), "jacobian": (0,), "jacobian_small_step": (0,), "eigenvalues": (),
             "iterates": (0,), "residuals": ()}
_CONVERGENCE = {"k": (), "distance": (), "states": (4,)}


def read_poincare(groups: Groups) -> PoincareData | None:
    """The ``/poincare`` group, or ``None`` if the file has none."""
    if "poincare" not in groups:
        return None
    a = groups.attrs("poincare")
    arrays = groups.arrays("poincare", _POINCARE)
    conv = groups.arrays("poincare/convergence", _CONVERGENCE)
    return PoincareData(
        section=str(_plain(a.get("section", "?"))), phase=_float_attr(a, "phase"),
        spectral_radius=_float_attr(a, "spectral_radius"), stable=bool(a.get("stable", False)),
        converged=bool(a.get("converged", False)), message=str(_plain(a.get("message", ""))),
        jacobian_agreement=_float_attr(a, "jacobian_agreement"), fitted_rate=_float_attr(a, "fitted_rate"),
        **arrays, **conv)


def _poincare_units(built: Built, sec: TimeSection | PostImpactSection) -> tuple[list[str], dict[str, str], dict[str, str]]:
    """(section coordinates, units of ``/poincare``, units of ``/poincare/convergence``) of this robot."""
    from ...analysis.poincare import TimeSection, section_coordinates

    joints = list(built.plant.joint_names)
    nz = built.observer.n_states if isinstance(sec, TimeSection) else 0
    coordinates = section_coordinates(joints, sec, nz)
    section = _state_units(coordinates, built.observer)
    # a time section's long walk records the observer's state with the plant's, like the section
    states = _state_units(coordinates if nz else section_coordinates(joints, TimeSection(0.0)), built.observer)
    return (coordinates, {**UNITS["poincare"], "fixed_point": section, "iterates": section},
            {**UNITS["poincare/convergence"], "states": states})


def poincare_groups(built: Built, result: PoincareResult, sec: TimeSection | PostImpactSection, states: np.ndarray,
                    distances: np.ndarray, rate: float,
                    analytic: AnalyticStability | None = None) -> dict[str, GroupLayout]:
    """``/poincare`` and ``/poincare/convergence`` of a fixed-point search ``result`` on the section ``sec``."""
    coordinates, units, convergence_units = _poincare_units(built, sec)
    attrs = {"section": sec.name, "phase": float(getattr(sec, "phase", float("nan"))),
             "spectral_radius": result.spectral_radius, "stable": result.stable, "converged": result.converged,
             "message": result.message, "jacobian_agreement": result.jacobian_agreement, "fitted_rate": rate,
             "evaluations": result.evaluations, "steps": list(result.steps),
             "engine": result.extra.get("engine", "scipy"), "coordinates": coordinates}
    if analytic is not None:
        attrs["analytic_test"] = {"eigenvalues_79": [abs(e) for e in analytic.eigenvalues_79],
                                  "eigenvalues_saltation": [abs(e) for e in analytic.eigenvalues]}
    if "restricted_map" in result.extra:  # an HZD gait's one-dimensional test (walkctl.analysis.hzd_stability)
        attrs["restricted_map"] = result.extra["restricted_map"]
    return {"poincare": GroupLayout({
        "fixed_point": result.fixed_point, "jacobian": result.jacobian,
        "jacobian_small_step": result.jacobian_small_step, "eigenvalues": result.eigenvalues.astype(complex),
        "residual": result.residual, "iterates": result.iterates, "residuals": result.residuals}, units, attrs),
        "poincare/convergence": GroupLayout({"k": np.arange(len(distances)), "distance": distances,
                                             "states": states}, convergence_units)}
