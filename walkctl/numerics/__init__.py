"""Generic numerics at the bottom of walkctl's layers: array type, Taylor jets,
uniform splines, the user cache directory, fingerprints and thread limits.

Nothing here knows about robots, gaits or controllers.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

#: the array type of every state, matrix and table in walkctl
Array = NDArray[np.float64]
#: integer arrays: kernel addresses, counters, indices
IntArray = NDArray[np.int64]

#: a plugin's description (``describe()``) and the attributes the result files write from it: names to
#: JSON-like values (numbers, strings, lists, nested tables).  Its shape is each plugin's own, so it is the one
#: named loose table of walkctl: readers check what they take.
Description = dict[str, Any]

__all__ = ["Array", "Description", "IntArray"]
