"""The names of the scipy engine's old home, where benchmarks and other packages import them from.

The driver is :mod:`.driver`, the scipy engine :mod:`.engines.scipy`, the options :mod:`.options`.
"""

from .driver import simulate_walk
from .engines.scipy import ClosedLoop
from .options import TOO_STIFF, PushEvent, SimulationOptions

__all__ = ["TOO_STIFF", "ClosedLoop", "PushEvent", "SimulationOptions", "simulate_walk"]
