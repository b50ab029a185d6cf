"""The lowest torque limit with which a walk still completes, by bisection."""

from __future__ import annotations

from dataclasses import dataclass

from ..controllers.saturation import ClipSaturation
from ..experiment import build, walk
from ..io.experiment import LoadedExperiment


@dataclass(frozen=True)
class LimitSearch:
    """Result of :func:`lowest_walking_limit`; ``walks`` is the verdict at ``upper``."""

    lower: float
    upper: float
    steps: int
    walks: bool
    evaluations: int


def lowest_walking_limit(loaded: LoadedExperiment, steps: int = 10, lo: float = 0.5, hi: float = 200.0,
                         tol: float = 0.1) -> LimitSearch:
    """Bisect tau_max in [lo, hi] [N m] for the smallest limit that still walks ``steps`` steps.

    Assumes walking is monotone in the limit; ``walks`` is false if even ``hi`` falls.
    """
    built = build(loaded)
    count = 0

    def walks(limit: float) -> bool:
        nonlocal count
        count += 1
        return walk(loaded, built, steps=steps, saturation=ClipSaturation(limit)).success

    if not walks(hi):
        return LimitSearch(lo, hi, steps, False, count)
    if walks(lo):
        return LimitSearch(lo, lo, steps, True, count)
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if walks(mid) else (mid, hi)
    return LimitSearch(lo, hi, steps, True, count)
