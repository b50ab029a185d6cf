"""Studies over many walks: sweeps (grids, Monte Carlo) and the saturation study."""
