"""Generic numerics at the bottom of walkctl's layers: array type, Taylor jets,
uniform splines, the user cache directory, fingerprints and thread limits.

Nothing here knows about robots, gaits or controllers.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

#: the array type of every state, matrix and table in walkctl
Array = NDArray[np.float64]

__all__ = ["Array"]
