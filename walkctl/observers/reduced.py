"""Reduced observer of section 6.1.1, registered as ``reduced``.

q1 (laser triangulation) and q2 (encoder) are measured, so xi1 and xi3 are
known; xi2 and xi4 are estimated through the auxiliary states

.. math::
    \\dot{\\tilde\\xi}_2 = \\xi_3 - k_2^2\\xi_1 d_{11}^{-1}(q_2) - k_2\\tilde\\xi_2 d_{11}^{-1}(q_2),\\qquad
    \\dot{\\tilde\\xi}_4 = \\alpha(q)\\tau_2 + \\beta(q, \\hat{\\dot q}) - k_4^2\\xi_3 - k_4\\tilde\\xi_4,

(6.9) and (6.14), with :math:`\\hat\\xi_2 = \\tilde\\xi_2 + k_2\\xi_1` and
:math:`\\hat\\xi_4 = \\tilde\\xi_4 + k_4\\xi_3`.  The errors obey (6.12) and (6.17):
:math:`\\dot e_2 = -k_2 d_{11}^{-1} e_2` exactly and
:math:`\\dot e_4 = -k_4 e_4 + \\beta(q, \\hat{\\dot q}) - \\beta(q, \\dot q)`.
The controller gets :math:`\\hat{\\dot q} = \\Phi_2(q)^{-1}(\\hat\\xi_2, \\hat\\xi_4)`.  At an
impact the estimated state (measured q, estimated qd) goes through the impact map.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal, cast

import numpy as np
from pydantic import Field

from ..exceptions import ConfigError
from ..fields import Strict, quantity
from ..linearization.acrobot_xi import AcrobotLinearization
from ..linearization.kernels import xi_alpha_beta
from ..numerics import (
    Description,
    jit_cache,  # noqa: F401  (numba's cache keyed by every kernel source)
)
from ..numerics.jit import compiled, entry_point
from ..numerics.kernel_data import documented
from ..numerics.kernel_types import (
    OBS_DERIVATIVE,
    OBS_DERIVATIVE_ARGUMENTS,
    OBS_ESTIMATE,
    OBS_ESTIMATE_ARGUMENTS,
    OBS_IMPACT,
    OBS_IMPACT_ARGUMENTS,
    call_ga,
)
from ..numerics.kernels import gamma_eval
from ..robots.base import Array
from .compiled import KernelObserver
from .kernels import AT, LAYOUT, W_EST, WORK_LAYOUT, impact_xi, solve2
from .sensor_kernels import read
from .sensors import Encoder, LaserTriangulation, Sensor, SensorConfig, build_sensors

if TYPE_CHECKING:
    from ..numerics.kernel_types import ObserverKernel
    from ..robots.base import GeneralizedAcrobot, Robot
    from ..robots.planar_biped import PlanarBiped


class ReducedObserverConfig(Strict):
    """Reduced observer of section 6.1.1: measures q1 (laser) and q2 (encoder), estimates xi2, xi4."""

    kind: Literal["reduced"] = "reduced"
    k2: float = quantity(10.0, "kg m^2/s", "section 6.1.1 (k2 = 10)", "gain of the xi2 estimate; e2 decays at "
                         "k2/d11", gt=0, le=1e5)
    k4: float = quantity(10.0, "1/s", "section 6.1.1 (k4 = 10)", "gain of the xi4 estimate", gt=0, le=1e5)
    initial_error: float = quantity(0.5, "1", "section 6.1.1 (about 50 %)", "relative error of the initial "
                                    "estimates of xi2 and xi4", ge=-2, le=2)
    sensors: dict[str, SensorConfig] = Field(
        default_factory=dict, description="sensor models by measured signal, q_<joint> (q_pivot, q_hip; the 0.1.0 "
        "names q1, q2 still work); q_pivot defaults to an ideal laser_triangulation, q_hip to an ideal encoder")


class ReducedObserver(KernelObserver):
    """Estimates (xi2, xi4), hence qd, from measured (q1, q2).

    Parameters
    ----------
    robot : Robot
        The biped (its impact map), a two-joint one.
    model : GeneralizedAcrobot
        Its generalized Acrobot (the robot itself, without constraints).
    k2, k4 : float
        Observer gains [kg m^2 / s and 1/s]; e2 decays at the rate k2 / d11(q2).
    initial_error : float
        Relative error of the initial estimates of xi2 and xi4.
    sensors : dict
        Built :class:`~.sensors.Sensor` objects for ``q_<pivot>`` and ``q_<hip>``.
    """

    n_states = 2
    #: the units of z = (xi2_tilde, xi4_tilde) and of (e2, e4), per column (the ``units`` of their result datasets)
    state_units = "kg m^2/s (xi2), N m/s (xi4)"

    @classmethod
    def from_config(cls, config: ReducedObserverConfig, *, robot: Robot, model: GeneralizedAcrobot,
                    **_: object) -> "ReducedObserver":
        """The registry's entry point: observe ``robot`` through its generalized Acrobot ``model``."""
        if model.constrained_joints:
            raise ConfigError(f"observer 'reduced': section 6.1.1 estimates xi2 and xi4 of a two-joint biped; this "
                              f"robot also has {', '.join(model.constrained_joints)}. Use observer: high_gain.")
        pivot, hip = robot.joint_names[:2]
        defaults: dict[str, Sensor] = {f"q_{pivot}": LaserTriangulation.ideal(robot.leg_length),
                                       f"q_{hip}": Encoder.ideal(1)}
        sensors = build_sensors(robot, config.sensors, defaults, "observer")
        return cls(robot, model, config.k2, config.k4, config.initial_error, sensors)

    def __init__(self, robot: Robot, model: GeneralizedAcrobot, k2: float, k4: float, initial_error: float,
                 sensors: dict[str, Sensor]):
        self.robot = robot
        self.model = model
        self.lin = AcrobotLinearization(self.model)
        self.k2, self.k4 = float(k2), float(k4)
        self.initial_error = float(initial_error)
        self.sensors = dict(sensors)
        self._q1, self._q2 = (self.sensors[f"q_{name}"] for name in robot.joint_names[:2])
        rates = [s.sample_rate for s in self.sensors.values() if s.sample_rate]
        self.sample_period = 1.0 / max(rates) if rates else None

    @property
    def kernel_sensors(self) -> list[Sensor]:
        """The sensors in the order of the kernel's rows and of its state S: q_<pivot>, q_<hip>."""
        return [self._q1, self._q2]

    # ------------------------------------------------------------ helpers
    def measured_q(self, q: Array, qd: Array) -> Array:
        """(q1, q2) as the sensors read them now (the compiled sensors, their held samples in S)."""
        c, S = self._ready()
        x = self._state(q, qd, np.zeros(0))
        n = len(q)
        return np.array([read(c.O, S, 0, x, n), read(c.O, S, 1, x, n)])

    def oracle_measured_q(self, q: Array, qd: Array) -> Array:
        """:meth:`measured_q` from the Python sensors (the test oracle)."""
        return np.array([self._q1.read(q, qd), self._q2.read(q, qd)])

    def _xi_hat(self, qm: Array, z: Array) -> tuple[float, float, float, float]:
        x1, _, x3, _ = self.lin._xi(qm[0], qm[1], 0.0, 0.0)
        return x1, z[0] + self.k2 * x1, x3, z[1] + self.k4 * x3

    def oracle_latch(self, t_global: float, q: Array, qd: Array) -> None:
        """The Python sensors' latch (a test oracle of :func:`.sensor_kernels.latch`; no engine calls it)."""
        for s in self.sensors.values():
            s.latch(t_global, q, qd)

    # ---------------------------------------------------------- interface
    def initial_state(self, t: float, q: Array, qd: Array) -> Array:
        """z(0) from the true (xi2, xi4) with the relative ``initial_error``."""
        return self.exact_state(q, qd, 1.0 + self.initial_error)

    def exact_state(self, q: Array, qd: Array, scale: float = 1.0) -> Array:
        """The observer state whose estimate is (q, qd), with xi2 and xi4 scaled by ``scale``."""
        x1, x2, x3, x4 = self.lin.xi(q, qd)
        return np.array([scale * x2 - self.k2 * x1, scale * x4 - self.k4 * x3])

    # ------------------------------------------------ test oracles (the laws the kernels replaced)
    def oracle_estimate(self, t: float, q: Array, qd: Array, z: Array) -> tuple[Array, Array]:
        """The Python law of :func:`reduced_estimate` (a test oracle; no engine calls it)."""
        qm = self.oracle_measured_q(q, qd)
        _, x2, _, x4 = self._xi_hat(qm, z)
        return qm, np.linalg.solve(self.lin.phi2(qm), np.array([x2, x4]))

    def oracle_derivative(self, t: float, q: Array, qd: Array, z: Array, tau: Array) -> Array:
        """The Python law of :func:`reduced_derivative`, (6.9) and (6.14) (a test oracle)."""
        qm, qdh = self.oracle_estimate(t, q, qd, z)
        x1, x2, x3, x4, alpha, beta, d11 = self.lin._xi_alpha_beta(qm[0], qm[1], qdh[0], qdh[1])
        k2, k4 = self.k2, self.k4
        return np.array([x3 - k2 * k2 * x1 / d11 - k2 * z[0] / d11,
                         alpha * float(tau[0]) + beta - k4 * k4 * x3 - k4 * z[1]])

    def oracle_impact(self, q: Array, qd: Array, z: Array) -> Array:
        """The Python law of :func:`reduced_impact` (a test oracle)."""
        qm, qdh = self.oracle_estimate(0.0, q, qd, z)
        return self.exact_state(*self.robot.impact_map(qm, qdh))

    def estimation_error(self, q: Array, qd: Array, z: Array, q_hat: Array | None = None) -> Array:
        """(e2, e4) of (6.11), (6.16): estimated minus true (xi2, xi4).

        ``q_hat`` is the measured q the estimate used (recorded with the sample); without it the sensors'
        present output, which for sampled sensors is the last held value, not the one of that sample.
        """
        _, x2, _, x4 = self.lin.xi(q, qd)
        _, h2, _, h4 = self._xi_hat(self.measured_q(q, qd) if q_hat is None else np.asarray(q_hat, dtype=float), z)
        return np.array([h2 - x2, h4 - x4])

    def kernel(self, horizon: float) -> ObserverKernel:
        """The compiled observer; ``horizon`` [s] bounds the global time, for the sensors' noise tables."""
        from ..numerics.kernel_types import ObserverKernel
        from .kernels import observer_data
        from .sensor_kernels import latch

        sensors = self.kernel_sensors
        topo = cast("PlanarBiped", self.robot).topology  # a robot with a segment table
        relabel = np.concatenate((topo.relabel_matrix.ravel(), topo.relabel_offset))
        samples = _noise_samples(sensors, horizon)
        data = observer_data(0, self.robot.n_dof, [self.k2, self.k4], False, sensors, relabel, samples)
        return ObserverKernel(reduced_estimate, reduced_derivative, reduced_impact, latch, data,
                              np.zeros(len(sensors)), self.n_states)

    def describe(self) -> Description:
        return {"kind": "reduced", "k2": self.k2, "k4": self.k4, "initial_error": self.initial_error,
                "sensors": {k: s.describe() for k, s in self.sensors.items()}}


def _noise_samples(sensors: list[Sensor], horizon: float) -> int:
    rates = [s.sample_rate for s in sensors if s.sample_rate]
    return int(horizon * max(rates)) + 16 if rates else 0


# ------------------------------------------------------------------------------- kernels
@compiled
def _reduced_estimate(ga, x, S, O, P, C, out, work):  # noqa: ANN001, ANN201 - numba types
    """(q_hat, qd_hat) into out: the measured q, qd_hat = Phi_2(q)^-1 (xi2_hat, xi4_hat); returns (xi1, xi3)."""
    n = int(O[AT.n])
    k2, k4 = O[AT.gains], O[AT.gains + 1]
    q1m, q2m = read(O, S, 0, x, n), read(O, S, 1, x, n)
    g = work[0:W_EST]
    call_ga(ga, P, C, q1m, q2m, 0.0, 0.0, g)
    x1 = q1m + gamma_eval(C, int(C[3]), q2m)
    x3 = g[6]
    xh2 = x[2 * n] + k2 * x1
    xh4 = x[2 * n + 1] + k4 * x3
    a, b = solve2(g[0], g[1], g[7], g[8], xh2, xh4)
    out[0], out[1], out[n], out[n + 1] = q1m, q2m, a, b
    return x1, x3


@entry_point(OBS_ESTIMATE)
@documented(OBS_ESTIMATE_ARGUMENTS, O=LAYOUT, work=WORK_LAYOUT)
def reduced_estimate(ga, t, x, S, O, P, C, out, work):  # noqa: ANN001, ANN201 - numba types
    """The reduced observer's estimate: q measured, qd from xi2_hat = z1 + k2 xi1, xi4_hat = z2 + k4 xi3."""
    _reduced_estimate(ga, x, S, O, P, C, out, work)


@entry_point(OBS_DERIVATIVE)
@documented(OBS_DERIVATIVE_ARGUMENTS, O=LAYOUT, work=WORK_LAYOUT)
def reduced_derivative(ga, accel, t, x, tau, S, O, P, C, out, work):  # noqa: ANN001, ANN201 - numba types
    """z' of (6.9) and (6.14) at the estimate."""
    n = int(O[AT.n])
    est = work[W_EST:W_EST + 2 * n]
    _reduced_estimate(ga, x, S, O, P, C, est, work)
    g = work[0:W_EST]
    call_ga(ga, P, C, est[0], est[1], est[n], est[n + 1], g)
    x1, x2, x3, x4, alpha, beta, d11 = xi_alpha_beta(g, C, est[0], est[1], est[n], est[n + 1])
    k2, k4 = O[AT.gains], O[AT.gains + 1]
    z0, z1 = x[2 * n], x[2 * n + 1]
    out[0] = x3 - k2 * k2 * x1 / d11 - k2 * z0 / d11
    out[1] = alpha * tau[0] + beta - k4 * k4 * x3 - k4 * z1


@entry_point(OBS_IMPACT)
@documented(OBS_IMPACT_ARGUMENTS, O=LAYOUT, work=WORK_LAYOUT)
def reduced_impact(ga, imp, x, S, O, P, C, out, work):  # noqa: ANN001, ANN201 - numba types
    """z+: the exact observer state of the impact map (2.36) of the estimated state."""
    n = int(O[AT.n])
    est = work[W_EST:W_EST + 2 * n]
    _reduced_estimate(ga, x, S, O, P, C, est, work)
    x1, x2, x3, x4, _ = impact_xi(ga, imp, P, C, O, est, work, n)
    out[0] = x2 - O[AT.gains] * x1
    out[1] = x4 - O[AT.gains + 1] * x3
