"""The ``reference`` result kind (``walkctl tune-trajectory``) and the ``/reference`` group every walk file also
holds: the sampled reference step, its design, and the functions mu of the error dynamics read back from it.

A reference file reads as a :class:`walkctl.io.files.walk.WalkData` whose walk parts are empty
(:func:`walkctl.io.files.walk.read_reference`).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import h5py
import numpy as np

from ...exceptions import ResultFileError
from ..hdf5 import write_group
from .dataset_units import UNITS
from .layout import GroupLayout, Groups, Layout, layout_image, write_layout_file
from .schema import _json_attr, _plain, points_of, root_attrs, verify_file

if TYPE_CHECKING:
    from ...trajectories.hzd_gait import HZDGait
    from ...trajectories.reference_step import ReferenceStep
    from ..experiment import LoadedExperiment

#: dataset name -> trailing shape used when the dataset is missing
_REFERENCE = {"t": (), "q": (2,), "qd": (2,), "tau": (1,), "points": (0, 2), "theta": ()}
_MU = {"mu": (3,), "mu_derivatives_t": (), "mu_derivatives": (3, 5), "polytope_box": (3,),
       "polytope_prism": (3,), "polytope_prism_simplices": (3,)}


# --------------------------------------------------------------------------- writing
def reference_arrays(reference: ReferenceStep | HZDGait, n: int = 701) -> dict[str, Any]:
    """The sampled reference over [0, T] as stored in ``/reference`` (constrained joints on their constraints);
    for an HZD gait, its periodic orbit: t, the phase theta, q, qd, the law's torques on it and the points."""
    from ...trajectories.hzd_gait import HZDGait

    if isinstance(reference, HZDGait):
        o = reference.orbit
        return {"t": o.t, "theta": o.theta, "q": o.q, "qd": o.qd, "tau": o.tau,
                "points": points_of(reference.robot, o.q)}
    t = np.linspace(0.0, reference.period, n)
    full = reference.full_state(t)
    dof = full.shape[-1] // 2
    return {"t": t, "q": full[:, :dof], "qd": full[:, dof:], "xi": reference.xi(t), "w": reference.w(t),
            "tau": reference.tau(t), "mu": reference.mu(t), "points": points_of(reference.robot.robot, full[:, :dof])}


def reference_group(loaded: LoadedExperiment, reference: ReferenceStep | HZDGait) -> GroupLayout:
    """``/reference``: the sampled step, its design and the experiment sections it was tuned for."""
    sections = {s: getattr(loaded.config, s).model_dump(mode="json") for s in ("robot", "trajectory")}
    return GroupLayout(reference_arrays(reference), UNITS["reference"],
                       {"design": reference.describe(), "experiment_sections": sections})


def write_reference(f: h5py.File, loaded: LoadedExperiment, reference: ReferenceStep) -> h5py.Group:
    """Write ``/reference`` (:func:`reference_group`) into the open file ``f``."""
    g = reference_group(loaded, reference)
    return write_group(f, "reference", g.arrays, g.units, g.attrs)


def reference_layout(loaded: LoadedExperiment, reference: ReferenceStep, specs: list[dict[str, Any]]) -> Layout:
    """The ``reference`` file of ``reference``, not yet written."""
    attrs = root_attrs("reference", loaded.resolved_yaml(), list(loaded.overrides), specs, reference.robot.robot)
    attrs["status"] = "tuned"
    attrs["message"] = f"xi2(0) = {reference.meta.get('xi2_0')}"
    return Layout(attrs, {"reference": reference_group(loaded, reference)})


def write_reference_file(path: Path, loaded: LoadedExperiment, reference: ReferenceStep,
                         specs: list[dict[str, Any]]) -> None:
    """A ``reference`` file (``walkctl tune-trajectory``)."""
    write_layout_file(path, reference_layout(loaded, reference, specs))


def reference_image(loaded: LoadedExperiment, reference: ReferenceStep, specs: list[dict[str, Any]]) -> bytes:
    """The ``reference`` file of :func:`write_reference_file`, in memory (:func:`~.layout.layout_image`)."""
    return layout_image(reference_layout(loaded, reference, specs))


# --------------------------------------------------------------------------- reading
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


def read_reference_arrays(groups: Groups) -> dict[str, np.ndarray]:
    """The sampled reference of ``/reference`` (empty arrays without one)."""
    return groups.arrays("reference", _REFERENCE)


def read_mu(groups: Groups) -> MuData | None:
    """The functions mu in ``/reference``, or ``None`` if the file has no ``/reference/mu`` on ``/reference/t``."""
    a = groups.arrays("reference", {"t": (), **_MU})
    if a["mu"].size == 0 or a["mu"].shape != (len(a["t"]), 3):
        return None
    return MuData(t=a["t"], mu=a["mu"], derivatives_t=a["mu_derivatives_t"], derivatives=a["mu_derivatives"],
                  box=a["polytope_box"], prism=a["polytope_prism"],
                  simplices=a["polytope_prism_simplices"].astype(int),
                  summary=_json_attr(groups.attrs("reference"), "mu_summary"))
