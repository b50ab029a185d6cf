"""Hybrid simulation: swing phases on the scipy or the compiled engine, impacts with the impact map (:mod:`.driver`).

The names below are imported on first use (PEP 562): :mod:`.result` (what a walk returns, read by the analysis
and the input checks) stays light, while :mod:`.driver` and the engines bring numba and the compiled kernels,
which ``walkctl list`` and ``--help`` do not need (``tests/test_layering.py`` checks that they do not import
numba; loading an experiment builds its plugins' config models, some of which do).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..numerics.lazy import lazy_getattr

if TYPE_CHECKING:
    from .driver import simulate_walk
    from .engines.scipy import ClosedLoop
    from .guards import HipTooLow, NearSingular, RateBound, SwingFootImpact
    from .options import PushEvent, SimulationOptions
    from .result import FALL_STATUSES, Impacts, WalkResult

#: name -> the submodule that defines it
_LAZY = {"simulate_walk": ".driver", "ClosedLoop": ".engines.scipy", "HipTooLow": ".guards",
         "NearSingular": ".guards", "RateBound": ".guards", "SwingFootImpact": ".guards", "PushEvent": ".options",
         "SimulationOptions": ".options", "FALL_STATUSES": ".result", "Impacts": ".result", "WalkResult": ".result"}
__getattr__ = lazy_getattr(__name__, _LAZY, globals())


__all__ = ["ClosedLoop", "FALL_STATUSES", "HipTooLow", "Impacts", "NearSingular", "PushEvent", "RateBound",
           "SimulationOptions", "SwingFootImpact", "WalkResult", "simulate_walk"]
