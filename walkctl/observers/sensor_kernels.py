"""The sensors' kernels: what a sensor reads and what its latch holds, for both engines.

The Python models of :mod:`.sensors` (:meth:`~.sensors.Sensor.latch`, :meth:`~.sensors.Sensor.read`) are the
test oracles of these; an observer reads its sensors through :func:`read` (rows of O in the layout
:data:`.kernels.ROW`, held samples in S) and samples them with :func:`latch`.
"""

from __future__ import annotations

import math

from ..numerics import jit_cache  # noqa: F401  (numba's cache keyed by every kernel source)
from ..numerics.jit import compiled, entry_point
from ..numerics.kernel_data import documented
from ..numerics.kernel_types import OBS_LATCH, OBS_LATCH_ARGUMENTS
from .kernels import AT, LAYOUT, RT, SENSOR_ROW


@compiled
def signal(O, r, x, n):  # noqa: ANN001, ANN201 - numba types
    """The noise-free output of the sensor of row ``r`` (:meth:`.sensors.Sensor.signal`)."""
    kind = int(O[r + RT.kind])
    j = int(O[r + RT.joint])
    if kind == 0:
        return x[j]
    if kind == 1:
        return x[n + j]
    l, a = O[r + RT.leg_length], O[r + RT.mounting_angle]
    qt = x[0] + math.pi / 2
    return l * math.sin(qt) / math.sin(qt - a)


@compiled
def to_state(O, r, y):  # noqa: ANN001, ANN201 - numba types
    """The output ``y`` in state units (:meth:`.sensors.Sensor.to_state`: the laser's inverse (6.5))."""
    if int(O[r + RT.kind]) != 2:
        return y
    l, a = O[r + RT.leg_length], O[r + RT.mounting_angle]
    rr = math.sqrt(l * l + y * y - 2 * l * y * math.cos(a))
    base = math.asin(min(1.0, y * math.sin(a) / rr))
    return (base if y >= l / math.cos(a) else math.pi - base) - math.pi / 2


@compiled
def read(O, S, i, x, n):  # noqa: ANN001, ANN201 - numba types
    """Sensor i's output in state units: continuous, or the value held since its last sample."""
    r = int(O[AT.sensors]) + SENSOR_ROW * i
    if O[r + RT.rate] == 0.0:
        return to_state(O, r, signal(O, r, x, n) + O[r + RT.bias])
    return to_state(O, r, S[i])


@entry_point(OBS_LATCH)
@documented(OBS_LATCH_ARGUMENTS, O=LAYOUT)
def latch(t_global, x, S, O):  # noqa: ANN001, ANN201 - numba types
    """Sample every sampled sensor: signal + bias + the noise of sample floor(t rate + 1e-9) (NaN past the end
    of its noise table)."""
    n = int(O[AT.n])
    for i in range(int(O[AT.n_sensors])):
        r = int(O[AT.sensors]) + SENSOR_ROW * i
        rate = O[r + RT.rate]
        if rate == 0.0:
            continue
        k = int(math.floor(t_global * rate + 1e-9))
        noise = 0.0
        if O[r + RT.noise_std] != 0.0:
            off, length = int(O[r + RT.table]), int(O[r + RT.table_length])
            noise = O[r + RT.noise_std] * O[off + k] if k < length else math.nan
        S[i] = signal(O, r, x, n) + O[r + RT.bias] + noise
