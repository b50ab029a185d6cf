"""Hybrid simulation: swing phases with solve_ivp, impacts with the impact map."""

from .guards import HipTooLow, NearSingular, RateBound, SwingFootImpact
from .hybrid import ClosedLoop, PushEvent, SimulationOptions, simulate_walk
from .result import FALL_STATUSES, Impacts, WalkResult

__all__ = ["ClosedLoop", "FALL_STATUSES", "HipTooLow", "Impacts", "NearSingular", "PushEvent", "RateBound", "SimulationOptions",
           "SwingFootImpact", "WalkResult", "simulate_walk"]
