"""Hybrid simulation: swing phases on the scipy or the compiled engine, impacts with the impact map (:mod:`.driver`)."""

from .driver import simulate_walk
from .engines.scipy import ClosedLoop
from .guards import HipTooLow, NearSingular, RateBound, SwingFootImpact
from .options import PushEvent, SimulationOptions
from .result import FALL_STATUSES, Impacts, WalkResult

__all__ = ["ClosedLoop", "FALL_STATUSES", "HipTooLow", "Impacts", "NearSingular", "PushEvent", "RateBound",
           "SimulationOptions", "SwingFootImpact", "WalkResult", "simulate_walk"]
