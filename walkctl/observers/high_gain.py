"""High-gain observers of sections 6.1.2 (Acrobot) and 6.1.3 (4-link), registered as ``high_gain``.

With :math:`\\eta_1 = p - q_1 = \\gamma(q_2)` (6.19) and :math:`\\eta_{2,3,4} = \\xi_{2,3,4}` (6.20),
the robot reads (6.21) and the observer (6.22) is

.. math::
    \\dot{\\hat\\eta}_1 = -L_1(\\eta_1 - \\hat\\eta_1) + d_{11}^{-1}(q_2)\\hat\\eta_2 - \\dot q_1,\\quad
    \\dot{\\hat\\eta}_{2,3} = -L_{2,3}(\\eta_1 - \\hat\\eta_1) + \\hat\\eta_{3,4},\\quad
    \\dot{\\hat\\eta}_4 = -L_4(\\eta_1 - \\hat\\eta_1) + \\beta(\\hat\\eta) + \\alpha\\tau_2,

measuring q2 (encoder) and qd1 (gyroscope).  The error e = eta_hat - eta obeys (6.23),
whose linear part is

.. math:: \\dot e = \\begin{bmatrix}L_1 & d_{11}^{-1} & 0 & 0\\\\ L_2 & 0 & 1 & 0\\\\ L_3 & 0 & 0 & 1\\\\
          L_4 & 0 & 0 & 0\\end{bmatrix} e .

(6.24) drops the :math:`d_{11}^{-1}`; here it is kept at its mean m over the reference, so the
characteristic polynomial is :math:`\\lambda^4 - L_1\\lambda^3 - mL_2\\lambda^2 - mL_3\\lambda - mL_4`,
and :math:`\\tilde L` places its roots at the normalized poles; (6.25) scales them by Theta.
The estimate returned to the controller is :math:`\\hat q_1` from :math:`\\hat\\eta_3 = s(\\hat q_1, q_2)`
(s is :math:`a\\sin q_1 + b\\cos q_1` at fixed q2, solved in closed form) and
:math:`\\hat{\\dot q}_2` from :math:`\\Phi_2(\\hat q)^{-1}(\\hat\\eta_2, \\hat\\eta_4)` (dividing by
:math:`d_{12}` alone fails where :math:`d_{12} = 0`, which a swinging leg reaches).

On a biped with constrained joints (the 4-link of 6.1.3, a 5-link) the
observer runs on the generalized Acrobot: the constrained joints' angles and
every rate are measured too, so only q1 is estimated, and the hip input is the
embedded one, :math:`u = \\tau_2 + \\sum_k \\phi_k'\\tau_k`.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from pydantic import Field

from ..fields import Strict, quantity
from ..linearization.acrobot_xi import AcrobotLinearization
from ..robots.base import Array
from .sensors import Encoder, RateSensor, Sensor, SensorConfig, build_sensors


class HighGainObserverConfig(Strict):
    """High-gain observer of sections 6.1.2-6.1.3: measures q2 and qd1 (and the 4-link's actuated joints)."""

    kind: Literal["high_gain"] = "high_gain"
    theta: float = quantity(20.0, "1/s", "section 6.1.2 (Theta = 20)", "amplifying parameter Theta of (6.25)",
                            gt=0, le=1e4)
    normalized_poles: tuple[float, float, float, float] = Field(
        (-1.0, -1.5, -2.0, -2.5), description="roots of the error polynomial for Theta = 1, placed by L~ [1]")
    gains: tuple[float, float, float, float] | None = Field(
        None, description="L~ given explicitly instead of placed (the thesis prints -1e4 (0.0046, 0.0791, 0.6026, "
                          "1.7160))")
    initial_error: float = quantity(0.2, "1", "section 6.1.2 (about 20 %)", "relative error of the initial "
                                    "estimates of eta2..eta4", ge=-2, le=2)
    estimate_margin: float | None = quantity(
        5.0, "1", "Khalil, Nonlinear Systems (2002), section 14.5: saturate the estimates outside a compact set",
        "the estimates of eta2..eta4 that enter beta, alpha, the impact map and the controller are clipped to their "
        "range along the reference on [0, T], widened on each side by this multiple of the larger of its span and "
        "its largest magnitude (the observer's own state is not clipped); null: no clipping (walkctl 0.1.0)",
        ge=0, le=100)
    dynamics: Literal["robot", "embedded"] = Field(
        "robot", description="the model the observer integrates on a robot with constrained joints: embedded "
        "(section 6.1.3: the generalized Acrobot's beta, alpha, exact only on the constraints, so after each "
        "impact's knee-velocity jump the estimate of q1 drifts and the 4-link falls in its third step), or robot "
        "(adds Phi_2(q_hat) (qdd_robot - qdd_embedded) to eta2', eta4': exact off the constraints too; "
        "docs/observers.md). Identical on a robot without constrained joints")
    sensors: dict[str, SensorConfig] = Field(
        default_factory=dict, description="sensor models by measured signal (ideal by default): q_<hip>, "
        "qd_<pivot> and, on a robot with constrained joints, their angles and every other rate (the 0.1.0 names "
        "q2, qd1, q3, ... still work)")


def high_gain_design(normalized_poles: tuple[float, ...], m: float) -> Array:
    """L~ with the roots of lambda^4 - L1 lambda^3 - m L2 lambda^2 - m L3 lambda - m L4 at the poles (Theta = 1)."""
    c = np.real(np.poly(normalized_poles))  # lambda^4 + c1 lambda^3 + ... + c4
    return np.array([-c[1], -c[2] / m, -c[3] / m, -c[4] / m])


class HighGainObserver:
    """Estimates eta = (gamma(q2), xi2, xi3, xi4), hence q1 (and qd2 on a two-joint biped).

    Parameters
    ----------
    robot : Robot
        The biped (its impact map).
    model : GeneralizedAcrobot
        Its generalized Acrobot.
    theta : float
        Amplifying parameter Theta of (6.25) [1/s].
    gains_normalized : ndarray, shape (4,)
        L~ (for Theta = 1).
    initial_error : float
        Relative error of the initial estimates of eta2..eta4.
    sensors : dict
        Built sensors by canonical signal name (:func:`measured_signals`).
    mean_inv_d11 : float
        The mean of 1/d11 over the reference, which enters the design.
    """

    n_states = 4
    #: the units of z = eta_hat and of e = eta_hat - eta, per column (the ``units`` of their result datasets)
    state_units = "rad (eta1), kg m^2/s (eta2), N m (eta3), N m/s (eta4)"

    @classmethod
    def from_config(cls, config: HighGainObserverConfig, *, robot: Any, model: Any, reference: Any = None,
                    **_: Any) -> "HighGainObserver":
        """The registry's entry point: L~ placed by pole placement unless given (6.24)-(6.25)."""
        if reference is not None:
            t = np.linspace(0.0, reference.period, 101)
            mean_inv_d11 = float(np.mean(reference.mu(t)[:, 1]))
        else:
            mean_inv_d11 = 1.0 / model.phi_terms(0.0, math.pi)[0]
        designed = config.gains is None
        gains = (high_gain_design(config.normalized_poles, mean_inv_d11) if designed
                 else np.asarray(config.gains, dtype=float))
        defaults = {name: (RateSensor if name.startswith("qd_") else Encoder).ideal(robot.joint_names.index(
            name.split("_", 1)[1])) for name in measured_signals(robot, model)}
        sensors = build_sensors(robot, config.sensors, defaults, "observer")
        obs = cls(robot, model, config.theta, gains, config.initial_error, sensors, mean_inv_d11)
        obs.robot_dynamics = config.dynamics == "robot" and obs.constrained
        if config.estimate_margin is not None and reference is not None:
            obs.bounds = estimate_bounds(obs, reference, config.estimate_margin)
        obs.normalized_poles = tuple(float(p) for p in config.normalized_poles)
        obs.designed = designed
        return obs

    def __init__(self, robot: Any, model: Any, theta: float, gains_normalized: Array, initial_error: float,
                 sensors: dict[str, Sensor], mean_inv_d11: float):
        self.robot = robot
        self.model = model
        self.lin = AcrobotLinearization(self.model)
        self.theta = float(theta)
        self.initial_error = float(initial_error)
        self.constrained = bool(model.constrained_joints)
        self.mean_inv_d11 = float(mean_inv_d11)
        self.normalized_poles: tuple[float, ...] = ()
        self.designed = False
        self.gains_normalized = np.asarray(gains_normalized, dtype=float)
        self.L = self.gains_normalized * self.theta ** np.arange(1, 5)
        self.sensors = dict(sensors)
        names = measured_signals(robot, model)
        self._angle = [self.sensors[n] for n in names if n.startswith("q_")]  # hip, then constrained joints
        self._rate = [self.sensors[n] for n in names if n.startswith("qd_")]  # pivot, then hip, constrained
        rates = [s.sample_rate for s in self.sensors.values() if s.sample_rate]
        self.sample_period = 1.0 / max(rates) if rates else None
        #: (3, 2) lower and upper bounds of the estimates of eta2..eta4 that the model terms see; None: unclipped
        self.bounds: Array | None = None
        #: whether eta2', eta4' carry the robot's own dynamics off the constraints (``dynamics: robot``)
        self.robot_dynamics = False

    def clipped(self, z: Array) -> tuple[float, float, float]:
        """(eta2_hat, eta3_hat, eta4_hat) within :attr:`bounds` (as they are when there are none)."""
        e = [float(z[1]), float(z[2]), float(z[3])]
        if self.bounds is not None:
            e = [min(max(v, float(lo)), float(hi)) for v, (lo, hi) in zip(e, self.bounds)]
        return e[0], e[1], e[2]

    @property
    def error_matrix(self) -> Array:
        """The linear part of (6.23) with d11^-1 at its mean, shape (4, 4)."""
        L = self.L
        return np.array([[L[0], self.mean_inv_d11, 0, 0], [L[1], 0, 1, 0], [L[2], 0, 0, 1], [L[3], 0, 0, 0]])

    # ------------------------------------------------------------ helpers
    def latch(self, t_global: float, q: Array, qd: Array) -> None:
        for s in self.sensors.values():
            s.latch(t_global, q, qd)

    def _q1_from_s(self, s: float, q2: float) -> float:
        """q1 with s(q1, q2) = s: s = a sin q1 + b cos q1 at fixed q2."""
        b = self.model.xi_alpha_beta_terms(0.0, q2, 0.0, 0.0)[1]
        a = self.model.xi_alpha_beta_terms(0.5 * math.pi, q2, 0.0, 0.0)[1]
        r, phase = math.hypot(a, b), math.atan2(b, a)
        return math.asin(max(-1.0, min(1.0, s / r))) - phase

    def _estimate(self, q: Array, qd: Array, z: Array) -> tuple[Array, Array]:
        angles = [s.read(q, qd) for s in self._angle]
        rates = [s.read(q, qd) for s in self._rate]
        q2, qd1 = angles[0], rates[0]
        eta2, eta3, eta4 = self.clipped(z)
        q1 = self._q1_from_s(eta3, q2)
        if self.constrained:
            return np.array([q1, *angles]), np.array(rates)
        # qd2 from both estimated rates: Phi_2 is regular off the singular set, d12 alone is not
        qd = np.linalg.solve(self.lin.phi2((q1, q2)), np.array([eta2, eta4]))
        return np.array([q1, q2]), np.array([qd1, qd[1]])

    # ---------------------------------------------------------- interface
    def initial_state(self, t: float, q: Array, qd: Array) -> Array:
        """eta of the true state with eta2..eta4 scaled by 1 + ``initial_error``."""
        eta = self.exact_state(q, qd)
        eta[1:] *= 1.0 + self.initial_error
        return eta

    def exact_state(self, q: Array, qd: Array) -> Array:
        """The observer state of an exact estimate: eta(q, qd)."""
        _, x2, x3, x4 = self.lin.xi(q, qd)
        return np.array([self.model.gamma(float(q[1])), x2, x3, x4])

    def estimate(self, t: float, q: Array, qd: Array, z: Array) -> tuple[Array, Array]:
        return self._estimate(q, qd, z)

    def derivative(self, t: float, q: Array, qd: Array, z: Array, tau: Array) -> Array:
        qh, qdh = self._estimate(q, qd, z)
        q2m, qd1m = float(qh[1]), float(qdh[0])
        _, _, _, _, alpha, beta, d11 = self.lin._xi_alpha_beta(qh[0], q2m, qdh[0], qdh[1])
        u = float(tau[0])
        if self.constrained:
            slopes = self.model.constraint_values(q2m)[1::3]
            u += sum(s * float(t) for s, t in zip(slopes, tau[1:]))
        r = self.model.gamma(q2m) - float(z[0])  # eta1 - eta1_hat
        L = self.L
        out = np.array([-L[0] * r + z[1] / d11 - qd1m, -L[1] * r + z[2], -L[2] * r + z[3],
                        -L[3] * r + beta + alpha * u])
        if self.robot_dynamics:
            out[[1, 3]] += self.off_constraint_terms(qh, qdh, tau, u)
        return out

    def off_constraint_terms(self, q: Array, qd: Array, tau: Array, u: float) -> Array:
        r"""What the robot's own dynamics add to :math:`(\dot\eta_2, \dot\eta_4)` at (q, qd), shape (2,).

        :math:`\eta = (\gamma(q_2), \xi_2, \xi_3, \xi_4)` are functions of :math:`(q_1, q_2, \dot q_1,
        \dot q_2)` alone, with :math:`(\xi_2, \xi_4) = \Phi_2(q)\,(\dot q_1, \dot q_2)` and
        :math:`\xi_3 = s(q)` (3.35), so along any motion
        :math:`\tfrac{d}{dt}(\xi_2, \xi_4) = \Phi_2\ddot q_{1,2} + \dot\Phi_2\dot q_{1,2}` and
        :math:`\dot\eta_1, \dot\eta_3` do not involve accelerations.  (6.22) evaluates it with the generalized
        Acrobot's accelerations under :math:`u = \tau_2 + \sum_k\phi_k'\tau_k`, which are the robot's only
        while the constrained joints are on their constraints; the difference is

        .. math:: \delta = \Phi_2(\hat q)\,\big(\ddot q_{1,2}^{robot}(\hat q, \dot q, \tau)
                  - \ddot q_{1,2}^{embedded}(\hat q, \dot q, u)\big),

        zero on the constraints, and large after an impact's knee-velocity jump (0.6 rad/s on the 4-link).
        """
        qdd = self.robot.acceleration(q, qd, tau)
        m1, m2 = self.model.reduced_acceleration(float(q[0]), float(q[1]), float(qd[0]), float(qd[1]), u)
        return self.lin.phi2((q[0], q[1])) @ np.array([qdd[0] - m1, qdd[1] - m2])

    def impact(self, q: Array, qd: Array, z: Array) -> Array:
        qh, qdh = self._estimate(q, qd, z)
        qp, qdp = self.robot.impact_map(qh, qdh)
        return self.exact_state(qp, qdp)

    def estimation_error(self, q: Array, qd: Array, z: Array, q_hat: Array | None = None) -> Array:
        """e = eta_hat - eta, shape (4,) (the state z is eta_hat itself: ``q_hat`` is not needed)."""
        return np.asarray(z, dtype=float) - self.exact_state(q, qd)

    def kernel(self, horizon: float) -> Any:
        """The compiled observer; ``horizon`` [s] bounds the global time, for the sensors' noise tables."""
        from ..numerics.kernel_types import ObserverKernel
        from . import kernels as k
        from .reduced import _noise_samples

        sensors = self._angle + self._rate
        topo = self.robot.topology
        relabel = np.concatenate((topo.relabel_matrix.ravel(), topo.relabel_offset))
        rk = self.robot.kernel() if self.robot_dynamics else None
        robot = None if rk is None else (rk.params, self.robot.actuated)
        data = k.observer_data(1, self.robot.n_dof, list(self.L), self.constrained, sensors, relabel,
                               _noise_samples(sensors, horizon), self.bounds, robot)
        return ObserverKernel(k.high_gain_estimate, k.high_gain_derivative, k.high_gain_impact, k.latch, data,
                              np.zeros(len(sensors)), self.n_states, None if rk is None else rk.accel)

    def describe(self) -> dict[str, Any]:
        return {"kind": "high_gain", "theta": self.theta, "normalized_poles": list(self.normalized_poles),
                "dynamics": "robot" if self.robot_dynamics else "embedded",
                "gains_normalized": self.gains_normalized.tolist(), "designed": self.designed,
                "L": self.L.tolist(), "mean_inv_d11": self.mean_inv_d11, "initial_error": self.initial_error,
                "estimate_bounds": None if self.bounds is None else self.bounds.tolist(),
                "sensors": {k: s.describe() for k, s in self.sensors.items()}}


def estimate_bounds(observer: HighGainObserver, reference: Any, margin: float, samples: int = 201) -> Array:
    """(3, 2): the range of eta2..eta4 along the reference on [0, T], widened on each side by ``margin`` times
    the larger of its span and its largest magnitude."""
    eta = np.array([observer.exact_state(x[:2], x[2:]) for x in
                    np.atleast_2d(reference.state(np.linspace(0.0, reference.period, samples)))])[:, 1:]
    lo, hi = eta.min(axis=0), eta.max(axis=0)
    # the span alone is no scale: the pseudo-passive reference's xi4 is constant (w_ref = 0)
    scale = np.maximum(hi - lo, np.abs(eta).max(axis=0))
    return np.column_stack((lo - margin * scale, hi + margin * scale))


def measured_signals(robot: Any, model: Any) -> list[str]:
    """What the high-gain observer measures: q_<hip> and qd_<pivot>; with constrained joints also their angles,
    qd_<hip> and their rates (6.1.3)."""
    names = robot.joint_names
    extra = list(model.constrained_joints)
    if not extra:
        return [f"q_{names[1]}", f"qd_{names[0]}"]
    return [f"q_{names[1]}", *(f"q_{j}" for j in extra), f"qd_{names[0]}", f"qd_{names[1]}", *(f"qd_{j}" for j in extra)]
