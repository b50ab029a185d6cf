"""What the observers' kernels share: the declared layouts of their data ``O`` and scratch ``work``, the packing
of ``O``, and the impact helpers.

Each observer's cfuncs are in its own module (:mod:`.reduced`, :mod:`.high_gain`, :mod:`.none`), the sensors'
in :mod:`.sensor_kernels`; the Python laws they replaced are kept there as the ``oracle_*`` methods.

Observer data ``O`` (:data:`LAYOUT`): the header, then the sensors' rows (:data:`ROW`, in the order the kernel
reads them), the relabeling of the model robot, the noise tables, then the high-gain observer's bounds and
robot; the header holds the offsets of the parts.  The sensors' held samples live in the state ``S``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..linearization.kernels import xi_alpha_beta
from ..numerics import (
    Array,
    jit_cache,  # noqa: F401  (numba's cache keyed by every kernel source)
)
from ..numerics.jit import compiled
from ..numerics.kernel_data import Layout, Slot
from ..numerics.kernel_types import call_ga, call_impact

if TYPE_CHECKING:
    from .sensors import Sensor

#: the observer data O
LAYOUT = Layout("O", (
    Slot("kind", 1, "-", "0 reduced, 1 high gain"),
    Slot("n", 1, "-", "degrees of freedom of the robot"),
    Slot("n_sensors", 1, "-", "number of sensor rows"),
    Slot("sensors", 1, "-", "offset of the first sensor row (layout ``row``: kind, joint, bias, noise_std, rate, "
         "leg_length, mounting_angle, table, table_length)"),
    Slot("relabel", 1, "-", "offset of the model robot's relabeling: its n x n matrix row-major, then its offset"),
    Slot("gains", 4, "SI", "the observer's gains: (k2, k4, 0, 0) of (6.9), (6.14), or L of (6.22)"),
    Slot("bounds", 1, "-", "offset of the (3, 2) clipping bounds of eta2..eta4 (0: none)"),
    Slot("constrained", 1, "-", "1 on a robot with constrained joints (the observer of 6.1.3)"),
    Slot("robot", 1, "-", "offset of the robot whose accel the derivative calls (0: none): the number of its "
         "parameters, the parameters, the number of its actuated joints, their indices"),
    Slot("tail", None, "-", "the sensor rows, the relabeling, the noise tables (standard normals of samples 0, "
         "1, ...), the bounds, the robot"),
))
AT = LAYOUT.at
HEADER = LAYOUT.fixed_size

#: one sensor's row in O
ROW = Layout("row", (
    Slot("kind", 1, "-", "0 angle encoder, 1 rate sensor, 2 laser triangulation (6.5)"),
    Slot("joint", 1, "-", "index in q of the joint measured"),
    Slot("bias", 1, "sensor units", "constant offset"),
    Slot("noise_std", 1, "sensor units", "standard deviation of the noise of each sample"),
    Slot("rate", 1, "Hz", "sample rate (0: continuous)"),
    Slot("leg_length", 1, "m", "the laser's stance-leg length l"),
    Slot("mounting_angle", 1, "rad", "the laser's beam angle alpha"),
    Slot("table", 1, "-", "offset of its noise table in O"),
    Slot("table_length", 1, "-", "samples in its noise table"),
))
RT = ROW.at
SENSOR_ROW = ROW.fixed_size

#: the scratch of an observer kernel
WORK_LAYOUT = Layout("work", (
    Slot("g", 64, "SI", "the model's ga output"),
    Slot("est", None, "SI", "the estimate (2n), the mapped state (2n), a copy of the estimate (2n), the impact "
         "solution (n + 4); the derivative's robot term uses the 3n after the estimate"),
))
WT = WORK_LAYOUT.at
W_EST = WT.est


@compiled
def solve2(a, b, c, d, u, v):  # noqa: ANN001, ANN201 - numba types
    """The solution of [[a, b], [c, d]] (x, y) = (u, v)."""
    det = a * d - b * c
    return (d * u - b * v) / det, (a * v - c * u) / det


@compiled
def impact_scratch(est, work, n):  # noqa: ANN001, ANN201 - numba types
    """Views (q+, qd+, q_hat, qd_hat) in work, the estimate copied into the last two."""
    qp = work[W_EST + 2 * n:W_EST + 3 * n]
    qdp = work[W_EST + 3 * n:W_EST + 4 * n]
    qh = work[W_EST + 4 * n:W_EST + 5 * n]
    qdh = work[W_EST + 5 * n:W_EST + 6 * n]
    for i in range(n):
        qh[i] = est[i]
        qdh[i] = est[n + i]
    return qp, qdp, qh, qdh


@compiled
def impact_model(imp, P, O, qh, qdh, out_q, out_qd, work):  # noqa: ANN001, ANN201 - numba types
    """The model robot's impact map (2.36) and relabeling at the estimated state."""
    n = int(O[AT.n])
    sol = work[W_EST + 6 * n:W_EST + 7 * n + 4]
    call_impact(imp, P, qh, qdh, sol)
    r = int(O[AT.relabel])
    for i in range(n):
        a = O[r + n * n + i]
        b = 0.0
        for j in range(n):
            a += O[r + i * n + j] * qh[j]
            b += O[r + i * n + j] * sol[j]
        out_q[i] = a
        out_qd[i] = b


@compiled
def impact_xi(ga, imp, P, C, O, est, work, n):  # noqa: ANN001, ANN201 - numba types
    """(xi1, xi2, xi3, xi4, q2) after the impact map (2.36) and relabeling of the estimated state ``est`` (2n,),
    a view of work after the ga output): what an observer's exact state after the impact needs."""
    qp, qdp, qh, qdh = impact_scratch(est, work, n)
    impact_model(imp, P, O, qh, qdh, qp, qdp, work)
    g = work[0:W_EST]
    call_ga(ga, P, C, qp[0], qp[1], qdp[0], qdp[1], g)
    x1, x2, x3, x4, _, _, _ = xi_alpha_beta(g, C, qp[0], qp[1], qdp[0], qdp[1])
    return x1, x2, x3, x4, qp[1]


# ------------------------------------------------------------------------------- data
def sensor_rows(sensors: list[Sensor], noise_samples: int) -> tuple[list[float], list[Array]]:
    """Rows of the sensors (in the order the kernel reads them) and their noise tables."""
    from .sensors import Encoder, LaserTriangulation, RateSensor

    rows: list[float] = []
    tables: list[Array] = []
    for s in sensors:
        kind = 2 if isinstance(s, LaserTriangulation) else (1 if isinstance(s, RateSensor) else 0)
        assert isinstance(s, (Encoder, LaserTriangulation))
        table = (np.array([s.noise(k) / s.noise_std for k in range(noise_samples)])
                 if s.noise_std > 0 and s.sample_rate else np.zeros(0))
        rows += list(ROW.pack(kind=kind, joint=getattr(s, "joint", 0), bias=s.bias, noise_std=s.noise_std,
                              rate=s.sample_rate or 0.0, leg_length=getattr(s, "l", 0.0),
                              mounting_angle=getattr(s, "alpha", 0.0), table=-1.0, table_length=len(table)))
        tables.append(table)
    return rows, tables


def observer_data(kind: int, n: int, gains: list[float], constrained: bool, sensors: list[Sensor], relabel: Array,
                  noise_samples: int, bounds: Array | None = None,
                  robot: tuple[Array, tuple[int, ...]] | None = None) -> Array:
    """The array O of an observer (:data:`LAYOUT`); the offsets of its parts are filled in here.  ``bounds``
    (3, 2), the high-gain observer's clipping of eta2..eta4, go after the noise tables (O.bounds = 0: none);
    ``robot`` (its parameter vector and actuated joints), whose accel the derivative calls, last."""
    rows, tables = sensor_rows(sensors, noise_samples)
    relabel_off = HEADER + len(rows)
    noise_off = relabel_off + relabel.size
    for i, t in enumerate(tables):
        rows[SENSOR_ROW * i + RT.table] = float(noise_off)
        noise_off += len(t)
    tail = [np.asarray(bounds, dtype=float).ravel()] if bounds is not None else []
    robot_off = 0.0
    if robot is not None:
        params, actuated = robot
        robot_off = float(noise_off + sum(t.size for t in tail))
        tail.append(np.concatenate(([float(params.size)], np.asarray(params, dtype=float), [float(len(actuated))],
                                    np.asarray(actuated, dtype=float))))
    head = LAYOUT.pack(kind=kind, n=n, n_sensors=len(sensors), sensors=HEADER, relabel=relabel_off,
                       gains=list(gains) + [0.0] * (4 - len(gains)), bounds=noise_off if bounds is not None else 0.0,
                       constrained=1.0 if constrained else 0.0, robot=robot_off, tail=np.zeros(0))
    return np.concatenate((head, np.array(rows), relabel, *tables, *tail))
