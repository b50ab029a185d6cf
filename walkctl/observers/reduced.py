"""Reduced observer of section 6.1.1, registered as ``reduced``.

q1 (laser triangulation) and q2 (encoder) are measured, so xi1 and xi3 are
known; xi2 and xi4 are estimated through the auxiliary states

.. math::
    \\dot{\\tilde\\xi}_2 = \\xi_3 - k_2^2\\xi_1 d_{11}^{-1}(q_2) - k_2\\tilde\\xi_2 d_{11}^{-1}(q_2),\\qquad
    \\dot{\\tilde\\xi}_4 = \\alpha(q)\\tau_2 + \\beta(q, \\hat{\\dot q}) - k_4^2\\xi_3 - k_4\\tilde\\xi_4,

(6.9) and (6.14), with :math:`\\hat\\xi_2 = \\tilde\\xi_2 + k_2\\xi_1` and
:math:`\\hat\\xi_4 = \\tilde\\xi_4 + k_4\\xi_3`.  The errors obey (6.12) and (6.17):
:math:`\\dot e_2 = -k_2 d_{11}^{-1} e_2` exactly and :math:`\\dot e_4 = -k_4 e_4 + \\beta(q, \\hat{\\dot q}) - \\beta(q, \\dot q)`.
The controller gets :math:`\\hat{\\dot q} = \\Phi_2(q)^{-1}(\\hat\\xi_2, \\hat\\xi_4)`.  At an
impact the estimated state (measured q, estimated qd) goes through the impact map.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from pydantic import Field

from ..exceptions import ConfigError
from ..fields import Strict, quantity
from ..linearization.acrobot_xi import AcrobotLinearization
from ..robots.base import Array
from .sensors import Encoder, LaserTriangulation, Sensor, SensorConfig, build_sensors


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


class ReducedObserver:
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
    def from_config(cls, config: ReducedObserverConfig, *, robot: Any, model: Any, **_: Any) -> "ReducedObserver":
        """The registry's entry point: observe ``robot`` through its generalized Acrobot ``model``."""
        if model.constrained_joints:
            raise ConfigError(f"observer 'reduced': section 6.1.1 estimates xi2 and xi4 of a two-joint biped; this "
                              f"robot also has {', '.join(model.constrained_joints)}. Use observer: high_gain.")
        pivot, hip = robot.joint_names[:2]
        defaults: dict[str, Sensor] = {f"q_{pivot}": LaserTriangulation.ideal(robot.leg_length),
                                       f"q_{hip}": Encoder.ideal(1)}
        sensors = build_sensors(robot, config.sensors, defaults, "observer")
        return cls(robot, model, config.k2, config.k4, config.initial_error, sensors)

    def __init__(self, robot: Any, model: Any, k2: float, k4: float, initial_error: float,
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

    # ------------------------------------------------------------ helpers
    def measured_q(self, q: Array, qd: Array) -> Array:
        return np.array([self._q1.read(q, qd), self._q2.read(q, qd)])

    def _xi_hat(self, qm: Array, z: Array) -> tuple[float, float, float, float]:
        x1, _, x3, _ = self.lin._xi(qm[0], qm[1], 0.0, 0.0)
        return x1, z[0] + self.k2 * x1, x3, z[1] + self.k4 * x3

    def latch(self, t_global: float, q: Array, qd: Array) -> None:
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

    def estimate(self, t: float, q: Array, qd: Array, z: Array) -> tuple[Array, Array]:
        qm = self.measured_q(q, qd)
        _, x2, _, x4 = self._xi_hat(qm, z)
        return qm, np.linalg.solve(self.lin.phi2(qm), np.array([x2, x4]))

    def derivative(self, t: float, q: Array, qd: Array, z: Array, tau: Array) -> Array:
        qm, qdh = self.estimate(t, q, qd, z)
        x1, x2, x3, x4, alpha, beta, d11 = self.lin._xi_alpha_beta(qm[0], qm[1], qdh[0], qdh[1])
        k2, k4 = self.k2, self.k4
        return np.array([x3 - k2 * k2 * x1 / d11 - k2 * z[0] / d11,
                         alpha * float(tau[0]) + beta - k4 * k4 * x3 - k4 * z[1]])

    def impact(self, q: Array, qd: Array, z: Array) -> Array:
        qm, qdh = self.estimate(0.0, q, qd, z)
        return self.exact_state(*self.robot.impact_map(qm, qdh))

    def estimation_error(self, q: Array, qd: Array, z: Array, q_hat: Array | None = None) -> Array:
        """(e2, e4) of (6.11), (6.16): estimated minus true (xi2, xi4).

        ``q_hat`` is the measured q the estimate used (recorded with the sample); without it the sensors'
        present output, which for sampled sensors is the last held value, not the one of that sample.
        """
        _, x2, _, x4 = self.lin.xi(q, qd)
        _, h2, _, h4 = self._xi_hat(self.measured_q(q, qd) if q_hat is None else np.asarray(q_hat, dtype=float), z)
        return np.array([h2 - x2, h4 - x4])

    def kernel(self, horizon: float) -> Any:
        """The compiled observer; ``horizon`` [s] bounds the global time, for the sensors' noise tables."""
        from ..numerics.kernel_types import ObserverKernel
        from . import kernels as k

        sensors = [self._q1, self._q2]
        topo = self.robot.topology
        relabel = np.concatenate((topo.relabel_matrix.ravel(), topo.relabel_offset))
        samples = _noise_samples(sensors, horizon)
        data = k.observer_data(0, self.robot.n_dof, [self.k2, self.k4], False, sensors, relabel, samples)
        return ObserverKernel(k.reduced_estimate, k.reduced_derivative, k.reduced_impact, k.latch, data,
                              np.zeros(len(sensors)), self.n_states)

    def describe(self) -> dict[str, Any]:
        return {"kind": "reduced", "k2": self.k2, "k4": self.k4, "initial_error": self.initial_error,
                "sensors": {k: s.describe() for k, s in self.sensors.items()}}


def _noise_samples(sensors: list[Sensor], horizon: float) -> int:
    rates = [s.sample_rate for s in sensors if s.sample_rate]
    return int(horizon * max(rates)) + 16 if rates else 0
