"""Named layouts of the packed float64 arrays a kernel reads: declared once, offsets by name.

A compiled kernel sees its data as one flat array (a controller's ``K``, an observer's ``O``).  A plugin
declares the array's layout once, as a :class:`Layout` of :class:`Slot` s; the layout packs the array
(:meth:`Layout.pack`, which checks every slot's size), names every offset (:attr:`Layout.at`, a
namedtuple of ints that numba reads as compile-time constants, so ``K[AT.c1]`` costs what ``K[0]`` does)
and writes the docstring block of the kernel's arguments (:func:`signature_block`), which a test checks
against the kernel's own parameters.

Example
-------
>>> PD = Layout("K", (Slot("kp", 1, "N m/rad", "stiffness"), Slot("kd", 1, "N m s/rad", "damping")))
>>> PD.at.kd
1
>>> PD.pack(kp=200.0, kd=20.0)
array([200.,  20.])
"""

from __future__ import annotations

from collections import namedtuple
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

#: a kernel's Python function (before ``numba.cfunc`` wraps it)
F = TypeVar("F", bound=Callable[..., object])


@dataclass(frozen=True)
class Slot:
    """One named part of a packed array.

    Attributes
    ----------
    name : str
        A Python identifier: the offset's name in :attr:`Layout.at`.
    size : int or None
        Number of floats; None for a variable-length tail (a spline table), allowed only as the last slot.
    units : str
        Units of the values ("1" for numbers, "-" for integer codes or table headers).
    doc : str
        What the values are (cite the equation).
    """

    name: str
    size: int | None
    units: str
    doc: str


class Layout:
    """The declared layout of a packed array ``array`` (its name in the kernel's signature).

    Parameters
    ----------
    array : str
        The kernel argument that holds the data (``"K"``, ``"O"``).
    slots : sequence of Slot
        In order; the offset of each is the sum of the sizes before it.
    """

    def __init__(self, array: str, slots: Sequence[Slot]):
        names = [s.name for s in slots]
        if len(set(names)) != len(names) or not all(n.isidentifier() for n in names):
            raise ValueError(f"layout {array}: slot names must be distinct identifiers, got {names}")
        if any(s.size is None for s in slots[:-1]):
            raise ValueError(f"layout {array}: only the last slot may have a variable size")
        if any(s.size is not None and s.size < 1 for s in slots):
            raise ValueError(f"layout {array}: every fixed slot holds at least one float")
        self.array = array
        self.slots = tuple(slots)
        offsets, k = [], 0
        for s in self.slots:
            offsets.append(k)
            k += s.size or 0
        #: floats of the fixed part (a variable tail starts there)
        self.fixed_size = k
        self.offsets = dict(zip(names, offsets))
        #: the offsets as a namedtuple of ints (numba folds a global namedtuple's fields into constants)
        self.at: Any = namedtuple(f"{array}_offsets", names)(*offsets)  # type: ignore[arg-type]  # run-time field names

    @property
    def variable(self) -> bool:
        """Whether the last slot has a variable length."""
        return bool(self.slots) and self.slots[-1].size is None

    def pack(self, **values: float | Sequence[float] | np.ndarray) -> np.ndarray:
        """The array from one value per slot (scalars, sequences or arrays, flattened), sizes checked.

        Raises
        ------
        ValueError
            For a missing or unknown slot, or a value of the wrong size.
        """
        missing = [s.name for s in self.slots if s.name not in values]
        unknown = sorted(set(values) - set(self.offsets))
        if missing or unknown:
            raise ValueError(f"layout {self.array}: missing slots {missing}, unknown slots {unknown}")
        parts = []
        for s in self.slots:
            v = np.asarray(values[s.name], dtype=float).ravel()
            if s.size is not None and v.size != s.size:
                raise ValueError(f"layout {self.array}: slot {s.name!r} holds {s.size} floats, got {v.size}")
            parts.append(v)
        out = np.concatenate(parts) if parts else np.zeros(0)
        return out if out.size else np.zeros(1)  # numba needs a non-empty array

    def unpack(self, data: np.ndarray) -> dict[str, np.ndarray]:
        """The slots of ``data`` by name (the inverse of :meth:`pack`)."""
        data = np.asarray(data, dtype=float)
        if data.size < self.fixed_size:
            raise ValueError(f"layout {self.array}: {data.size} floats, the fixed part needs {self.fixed_size}")
        return {s.name: data[o:(o + s.size) if s.size is not None else None] for s, o in
                zip(self.slots, self.offsets.values())}

    def rows(self) -> list[tuple[str, str, str, str, str]]:
        """(argument, offset, shape, units, description) of every slot, for :func:`signature_block`."""
        out = []
        for s, o in zip(self.slots, self.offsets.values()):
            shape = "(table,)" if s.size is None else f"({s.size},)"
            out.append((f"{self.array}.{s.name}", str(o), shape, s.units, s.doc))
        return out


@dataclass(frozen=True)
class Argument:
    """One argument of a kernel signature, for its docstring block."""

    name: str
    shape: str
    units: str
    doc: str


def signature_block(arguments: Sequence[Argument], layouts: Mapping[str, Layout] | None = None) -> str:
    """The numpydoc ``Parameters`` block of a kernel: every argument, then every slot of its declared layouts.

    Parameters
    ----------
    arguments : sequence of Argument
        The signature's arguments in order (:mod:`walkctl.numerics.kernel_types`).
    layouts : mapping
        Argument name -> its :class:`Layout`; its slots are listed under it with their offsets.
    """
    lines = ["Parameters", "----------"]
    for a in arguments:
        lines.append(f"{a.name} : {a.shape}, {a.units}")
        lines.append(f"    {a.doc}")
        layout = layouts.get(a.name) if layouts else None
        if layout is not None:
            for name, offset, shape, units, doc in layout.rows():
                lines.append(f"    - ``{name}`` at {offset}, {shape} [{units}]: {doc}")
    return "\n".join(lines)


def document(function: F, arguments: Sequence[Argument], layouts: Mapping[str, Layout] | None = None) -> F:
    """``function`` with :func:`signature_block` appended to its docstring (before ``numba.cfunc`` wraps it)."""
    import inspect

    head = inspect.cleandoc(function.__doc__ or "")
    function.__doc__ = f"{head}\n\n{signature_block(arguments, layouts or {})}"
    return function


def documented_arguments(doc: str | None) -> list[str]:
    """The argument names of the :func:`signature_block` in ``doc`` (for the test against the kernel)."""
    text = doc or ""
    if "\nParameters\n----------\n" not in text:
        return []
    body = text.split("\nParameters\n----------\n", 1)[1].splitlines()
    return [line.split(" : ")[0] for line in body if line and not line[0].isspace() and " : " in line]


def documented(arguments: Sequence[Argument], **layouts: Layout) -> Callable[[F], F]:
    """Decorator form of :func:`document`: ``@documented(CTRL_ARGUMENTS, K=LAYOUT)`` under ``@cfunc(...)``."""
    def wrap(function: F) -> F:
        return document(function, arguments, layouts)

    return wrap


def kernel_doc(kernel: object) -> str:
    """The docstring of a kernel, dedented: a cfunc's Python function's (numba keeps it there)."""
    import inspect

    return inspect.cleandoc(str(getattr(getattr(kernel, "_pyfunc", kernel), "__doc__", "") or ""))
