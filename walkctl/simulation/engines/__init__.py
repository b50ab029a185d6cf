"""The two engines a walk runs on, chosen by :func:`walkctl.simulation.driver.simulate_walk`.

:mod:`.scipy` integrates with ``solve_ivp`` in Python, the independent check of the integrator and the
events; :mod:`.compiled` runs the numba kernels of :mod:`walkctl.simulation.kernels`.  Each returns the walk's
:class:`~walkctl.simulation.result.WalkResult` without its message, with where the walk ended
(:class:`~walkctl.simulation.result.EngineWalk`).
"""
