"""``walkctl sweep``: grids and Monte Carlo studies over any config field, locally or on Dask."""

from .run import SweepOutcome, run_sweep
from .spec import Sweep, SweepSpec, load_sweep

__all__ = ["Sweep", "SweepOutcome", "SweepSpec", "load_sweep", "run_sweep"]
