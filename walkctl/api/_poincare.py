"""A Poincaré analysis: :class:`Poincare` (a :class:`~walkctl.api.Walk`, the long walk, with the fixed point) and
:func:`poincare` (``walkctl poincare``)."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from ..exceptions import ConfigError, ResultFileError
from ..io.files.walk import WalkData, read_image
from ._common import _attrs, _count
from ._experiment import ExperimentLike, _output, load_experiment
from ._reference import Reference, _reference_file
from ._walk import Walk

if TYPE_CHECKING:
    import xarray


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

    _repr_figure = "convergence"

    def _key_numbers(self) -> list[tuple[str, str]]:
        p = self.poincare
        return [("fixed point", "found" if p.converged else f"not found: {p.message[:100]}"),
                ("spectral radius", f"{p.spectral_radius:.4g} ({'stable' if p.stable else 'unstable'})"),
                ("section", p.section_label), ("fitted rate of the long walk", f"{p.fitted_rate:.4g}"),
                *super()._key_numbers()[:3]]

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
    from ..experiment import run_poincare
    from ..experiment.run import check_steps

    if section is not None and section not in ("time", "post_impact"):
        raise ConfigError(f"section={section!r}: accepted values are 'time' and 'post_impact'.")
    extra = [] if analytic_test is None else [f"poincare.analytic_test={str(bool(analytic_test)).lower()}"]
    loaded = load_experiment(experiment, [*overrides, *extra])
    check_steps(loaded, steps, "poincare", "steps=")
    path = _output(loaded, output, "_poincare", overwrite)
    with tempfile.TemporaryDirectory(prefix="walkctl-") as tmp, _reference_file(reference) as reference_file:
        target = path if path is not None else Path(tmp) / "poincare.h5"
        run = run_poincare(loaded, section=section, workers=workers, steps=steps, reference_file=reference_file,
                           output=target, overwrite=overwrite or path is None)
        image = target.read_bytes()
    return Poincare(read_image(image, str(path or loaded.config.name)), path=path, image=image,
                    loaded=loaded, built=run.built, result=run.walk, analysis=run.result)
