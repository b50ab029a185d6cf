"""The compiled engine: numba kernels of the closed loop, composed at run time through function pointers.

A walk runs in one cached numba function (:func:`.walk.walk_kernel`): DOP853
with scipy's coefficients and step control, dense output, event location by
Brent's method, impacts, relabeling, pushes, sensors and the recording of
samples.  Every plugin in the loop enters as a ``numba.cfunc`` of a fixed
signature (:mod:`.types`) and its data as float arrays, so each kernel is
compiled once, cached on disk, and combined with any other without compiling
again.  How a plugin provides a kernel is described in :mod:`.types`.
"""
