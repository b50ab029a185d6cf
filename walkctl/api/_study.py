"""A saturation study: :class:`SaturationStudy`, the table ``walkctl saturation-study`` writes (read by
:func:`~walkctl.api.load`)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ._common import _optional

if TYPE_CHECKING:
    import pandas


class SaturationStudy:
    """A saturation study: what ``walkctl saturation-study`` writes (a table; see :func:`load`).

    Attributes
    ----------
    columns : dict
        Column name -> values, one per (controller, reference) pair.
    thesis_limits : dict
        The thesis's torque limits, for comparison.
    path : Path or None
    """

    kind = "saturation_study"

    def __init__(self, columns: dict[str, list[Any]], thesis_limits: dict[str, Any], *,
                 path: str | os.PathLike[str] | None = None) -> None:
        self.columns = columns
        self.thesis_limits = thesis_limits
        self.path = None if path is None else Path(path)

    def __repr__(self) -> str:
        n = len(next(iter(self.columns.values()), []))
        return f"<SaturationStudy {self.path.stem if self.path else ''}: {n} (controller, reference) pairs>"

    def to_dataframe(self) -> pandas.DataFrame:
        """The study's table, one row per (controller, reference) pair."""
        pd = _optional("pandas", "to_dataframe()")
        return pd.DataFrame(self.columns)
