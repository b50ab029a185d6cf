"""``walkctl sweep``: grids and Monte Carlo studies over any config field, locally or on Dask."""

from .sweep_run import SweepOutcome, run_sweep
from .sweep_spec import Sweep, SweepSpec, load_sweep

__all__ = ["Sweep", "SweepOutcome", "SweepSpec", "load_sweep", "run_sweep"]
