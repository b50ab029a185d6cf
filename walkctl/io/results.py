"""The result files, by their former single home: every public name of :mod:`walkctl.io.files`, re-exported so
that ``walkctl.io.results`` keeps working for the docs, the tests and the examples.

Each result kind is written and read by one module: walks (and the walk of a Poincaré file) in
:mod:`walkctl.io.files.walk`, ``/poincare`` in :mod:`walkctl.io.files.poincare`, references in
:mod:`walkctl.io.files.reference`, sweeps in :mod:`walkctl.io.files.sweep` and saturation studies in
:mod:`walkctl.io.files.study`, over the shared root attributes and checks (:mod:`walkctl.io.files.schema`), a file
before it is written (:mod:`walkctl.io.files.layout`) and the ``units`` table
(:mod:`walkctl.io.files.dataset_units`).  New code imports from there.
"""

from __future__ import annotations

from .files.dataset_units import (
    MU_COMPONENT_UNITS,
    MU_UNITS,
    OBSERVER_UNITS,
    SECTION_UNITS,
    TEXT,
    UNITS,
    XI_UNITS,
)
from .files.layout import file_image, write_image
from .files.poincare import PoincareData
from .files.reference import (
    MuData,
    read_reference_design,
    reference_arrays,
    reference_image,
    write_reference,
    write_reference_file,
)
from .files.schema import (
    CHECKSUMS,
    FINITE,
    KINDS,
    SCHEMA_VERSION,
    _plain,
    file_kind,
    machine_of,
    points_of,
    robot_geometry,
    root_attributes,
    verify_file,
)
from .files.study import read_study, write_study_file
from .files.sweep import (
    COMPLETED,
    PENDING,
    SweepAxis,
    SweepData,
    read_sweep,
    read_sweep_trajectories,
    write_sweep_file,
)
from .files.walk import (
    UnsaturatedWalk,
    WalkData,
    poincare_image,
    read_image,
    read_reference,
    read_walk,
    walk_image,
    write_poincare_file,
    write_walk_file,
)

__all__ = [
    "CHECKSUMS", "COMPLETED", "FINITE", "KINDS", "MU_COMPONENT_UNITS", "MU_UNITS", "OBSERVER_UNITS", "PENDING",
    "SCHEMA_VERSION", "SECTION_UNITS", "TEXT", "UNITS", "XI_UNITS", "MuData", "PoincareData", "SweepAxis",
    "SweepData", "UnsaturatedWalk", "WalkData", "file_image", "file_kind", "machine_of", "points_of",
    "poincare_image", "read_image", "read_reference", "read_reference_design", "read_study", "read_sweep",
    "read_sweep_trajectories", "read_walk", "reference_arrays", "reference_image", "robot_geometry",
    "root_attributes", "verify_file", "walk_image", "write_image", "write_poincare_file", "write_reference",
    "write_reference_file", "write_study_file", "write_sweep_file", "write_walk_file",
    "_plain",  # the tests' decoding of attributes
]
