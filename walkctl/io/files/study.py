"""The ``saturation_study`` result kind (:mod:`walkctl.studies.saturation`): one dataset per column of the study's
table in ``/saturation_study``, and the thesis's limits it is compared with."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import h5py
import numpy as np

from ...exceptions import ResultFileError
from ..hdf5 import atomic_h5, write_group
from .dataset_units import UNITS
from .schema import _json_attr, _plain, _root, _strings_array, verify_file

if TYPE_CHECKING:
    from ..experiment import LoadedExperiment


def write_study_file(path: Path, loaded: LoadedExperiment, columns: dict[str, list[Any]],
                     thesis_limits: dict[str, float]) -> None:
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


