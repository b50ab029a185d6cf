"""A result file before it is written, and the groups of a file as its readers see them.

A walk or reference file is first made as a :class:`Layout` (its groups' arrays and attributes), which is either
written (:func:`write_layout`, :func:`write_layout_file`) or read in memory as the reader reads a file
(:class:`LayoutGroups`; :class:`FileGroups` is a file's), so that a walk computed in this process needs no HDF5
round trip to be drawn, and reads as its file would.
"""

from __future__ import annotations

import io
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import h5py
import numpy as np

from ...exceptions import ResultFileError
from ..hdf5 import attribute_value, write_group
from .schema import _check_samples, _damaged, _is_sample, _plain


def file_image(fill: Callable[..., None], *args: object) -> bytes:
    """The bytes of the HDF5 file that ``fill(f, *args)`` writes, made in memory (nothing touches the disk).

    Written to disk unchanged (:func:`write_image`), they are the file the matching ``write_*_file`` writes.
    """
    buffer = io.BytesIO()
    with h5py.File(buffer, "w") as f:
        fill(f, *args)
    return buffer.getvalue()


def write_image(path: str | Path, image: bytes) -> Path:
    """Write the bytes of a result file atomically (:func:`walkctl.numerics.atomic.atomic_path`)."""
    from ...numerics.atomic import atomic_path

    path = Path(path)
    with atomic_path(path) as tmp:
        tmp.write_bytes(image)
    return path



def _arrays(f: h5py.File, group: str, spec: dict[str, tuple[int, ...]],
            verified: dict[str, np.ndarray] | None = None) -> dict[str, np.ndarray]:
    """Datasets of ``group`` of an open file (:meth:`FileGroups.arrays`)."""
    return FileGroups(f, f.filename, verified).arrays(group, spec)


def _pick(path: Path | str, group: str, spec: dict[str, tuple[int, ...]],
          values: Callable[[str], np.ndarray | None]) -> dict[str, np.ndarray]:
    """The datasets ``spec`` names (their trailing shape, 0 for any length) as the readers see them: ``values``
    gives each one's value (None when missing, which reads as an empty array of the schema's shape).

    Raises
    ------
    ResultFileError
        A dataset whose number of dimensions differs from the schema's, or that holds no numbers.
    """
    out = {}
    for name, tail in spec.items():
        value = values(name)
        if value is None:
            out[name] = np.zeros((0, *tail))
            continue
        if value.ndim != 1 + len(tail) or value.dtype.kind not in "biufc":
            raise ResultFileError(f"{path}: /{group}/{name} has shape {value.shape} and type {value.dtype}; "
                                  f"walkctl writes {1 + len(tail)}-dimensional numbers there. The file is not "
                                  f"walkctl's or was changed.")
        out[name] = value
    return out



# --------------------------------------------------------------------------- a file before it is written
@dataclass
class GroupLayout:
    """One group of a :class:`Layout`: its datasets (with the ``units`` of each, by name) and attributes."""

    arrays: dict[str, Any]
    units: Mapping[str, str]
    attrs: dict[str, Any] = field(default_factory=dict)


@dataclass
class Layout:
    """A result file before it is written: its root attributes and its groups (by path, parents first, in the
    order they are written)."""

    attrs: dict[str, Any]
    groups: dict[str, GroupLayout]


def write_layout(f: h5py.File, layout: Layout) -> None:
    """Write ``layout`` into the open file ``f`` (every dataset checked and with its units,
    :func:`walkctl.io.hdf5.write_group`)."""
    f.attrs.update(layout.attrs)
    for path, g in layout.groups.items():
        parent, _, name = path.rpartition("/")
        write_group(f[parent] if parent else f, name, g.arrays, g.units, g.attrs)


def write_layout_file(path: str | os.PathLike[str], layout: Layout) -> None:
    """Write ``layout`` as the file ``path``, atomically (:func:`walkctl.io.hdf5.atomic_h5`)."""
    from ..hdf5 import atomic_h5

    with atomic_h5(path) as f:
        write_layout(f, layout)


def layout_image(layout: Layout) -> bytes:
    """The bytes of the file :func:`write_layout_file` writes, made in memory (:func:`file_image`)."""
    return file_image(write_layout, layout)


class Groups(Protocol):
    """A result file's groups as its reader sees them: an open file (:class:`FileGroups`) or a :class:`Layout`
    not written (:class:`LayoutGroups`), so that one reader serves both."""

    #: names the file in messages
    path: Path | str

    def __contains__(self, group: str) -> bool: ...

    def attrs(self, group: str) -> dict[str, Any]:
        """The attributes of ``group`` (``""``: the root) as plain values (:func:`_plain`); ``{}`` if missing."""
        ...

    def arrays(self, group: str, spec: dict[str, tuple[int, ...]]) -> dict[str, np.ndarray]:
        """The datasets of ``group`` that ``spec`` names (:func:`_pick`)."""
        ...


class FileGroups:
    """The groups of an open result file; ``verified``: the values :func:`verify_file` read (taken from there
    instead of read again)."""

    def __init__(self, f: h5py.File, path: Path | str, verified: dict[str, np.ndarray] | None = None) -> None:
        self.f, self.path, self.verified = f, path, verified

    def __contains__(self, group: str) -> bool:
        return group in self.f

    def attrs(self, group: str) -> dict[str, Any]:
        g = self.f if not group else self.f.get(group)
        return {k: _plain(v) for k, v in g.attrs.items()} if isinstance(g, (h5py.Group, h5py.File)) else {}

    def arrays(self, group: str, spec: dict[str, tuple[int, ...]]) -> dict[str, np.ndarray]:
        """As :func:`_pick`; a dataset :func:`verify_file` did not read (no checksum) is read and checked here.

        Raises
        ------
        ResultFileError
            Also for a dataset that fails its checksum or cannot be read.
        """
        g = self.f.get(group)

        def value(name: str) -> np.ndarray | None:
            ds = g.get(name) if isinstance(g, h5py.Group) else None
            if not isinstance(ds, h5py.Dataset):
                return None
            key = f"{group}/{name}"
            if self.verified is not None and key in self.verified:
                return self.verified[key]
            try:
                out = np.asarray(ds[()])
            except (OSError, ValueError, TypeError) as exc:  # a Fletcher-32 mismatch reads as OSError
                raise _damaged(self.f.filename, f"/{group}/{name} cannot be read: its data fail their checksum or "
                                                f"are damaged ({type(exc).__name__}: {str(exc)[:120]})") from None
            if _is_sample(key):
                _check_samples(self.f.filename, key, out)
            return out

        return _pick(self.f.filename, group, spec, value)


class LayoutGroups:
    """The groups of a :class:`Layout` as a reader of the written file would see them: each dataset a copy of its
    array (as HDF5 stores it), each attribute as stored (:func:`walkctl.io.hdf5.attribute_value`) and read back.

    The per-sample datasets are checked as :func:`verify_file` checks them in a file (finite, time never
    decreasing), so that a walk read in memory is refused where its file would be.
    """

    def __init__(self, layout: Layout, path: Path | str) -> None:
        self.layout, self.path = layout, path

    def __contains__(self, group: str) -> bool:
        return group in self.layout.groups

    def attrs(self, group: str) -> dict[str, Any]:
        if not group:
            raw = self.layout.attrs
        elif group in self.layout.groups:
            raw = {k: attribute_value(v) for k, v in self.layout.groups[group].attrs.items()}
        else:
            return {}
        return {k: _plain(v) for k, v in raw.items()}

    def arrays(self, group: str, spec: dict[str, tuple[int, ...]]) -> dict[str, np.ndarray]:
        g = self.layout.groups.get(group)

        def value(name: str) -> np.ndarray | None:
            if g is None or name not in g.arrays:
                return None
            out = np.array(g.arrays[name])  # a copy, as a file's read is: the walk's arrays stay its own
            if _is_sample(f"{group}/{name}"):
                _check_samples(self.path, f"{group}/{name}", out)
            return out

        return _pick(self.path, group, spec, value)
