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
from typing import TYPE_CHECKING, Literal, cast

import numpy as np
from pydantic import Field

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
    call_accel,
    call_ga,
)
from ..numerics.kernels import gamma_eval
from ..robots.base import Array
from .compiled import KernelObserver
from .kernels import AT, LAYOUT, W_EST, WORK_LAYOUT, impact_xi, solve2
from .sensor_kernels import read
from .sensors import Encoder, RateSensor, Sensor, SensorConfig, build_sensors

if TYPE_CHECKING:
    from ..numerics.kernel_types import ObserverKernel
    from ..robots.base import GeneralizedAcrobot, KernelRobot, Robot
    from ..robots.planar_biped import PlanarBiped
    from ..trajectories.reference_step import ReferenceStep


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


class HighGainObserver(KernelObserver):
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
    def from_config(cls, config: HighGainObserverConfig, *, robot: Robot, model: GeneralizedAcrobot,
                    reference: ReferenceStep | None = None, **_: object) -> "HighGainObserver":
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

    def __init__(self, robot: Robot, model: GeneralizedAcrobot, theta: float, gains_normalized: Array, initial_error: float,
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
    def kernel_sensors(self) -> list[Sensor]:
        """The sensors in the order of the kernel's rows and of its state S: the angles, then the rates."""
        return self._angle + self._rate

    @property
    def error_matrix(self) -> Array:
        """The linear part of (6.23) with d11^-1 at its mean, shape (4, 4)."""
        L = self.L
        return np.array([[L[0], self.mean_inv_d11, 0, 0], [L[1], 0, 1, 0], [L[2], 0, 0, 1], [L[3], 0, 0, 0]])

    # ------------------------------------------------------------ helpers
    def oracle_latch(self, t_global: float, q: Array, qd: Array) -> None:
        """The Python sensors' latch (a test oracle of :func:`.sensor_kernels.latch`; no engine calls it)."""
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

    # ------------------------------------------------ test oracles (the laws the kernels replaced)
    def oracle_estimate(self, t: float, q: Array, qd: Array, z: Array) -> tuple[Array, Array]:
        """The Python law of :func:`high_gain_estimate` (a test oracle; no engine calls it)."""
        return self._estimate(q, qd, z)

    def oracle_derivative(self, t: float, q: Array, qd: Array, z: Array, tau: Array) -> Array:
        """The Python law of :func:`high_gain_derivative`, (6.22) (a test oracle)."""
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

    def oracle_impact(self, q: Array, qd: Array, z: Array) -> Array:
        """The Python law of :func:`high_gain_impact` (a test oracle)."""
        qh, qdh = self._estimate(q, qd, z)
        qp, qdp = self.robot.impact_map(qh, qdh)
        return self.exact_state(qp, qdp)

    def estimation_error(self, q: Array, qd: Array, z: Array, q_hat: Array | None = None) -> Array:
        """e = eta_hat - eta, shape (4,) (the state z is eta_hat itself: ``q_hat`` is not needed)."""
        return np.asarray(z, dtype=float) - self.exact_state(q, qd)

    def kernel(self, horizon: float) -> ObserverKernel:
        """The compiled observer; ``horizon`` [s] bounds the global time, for the sensors' noise tables."""
        from ..numerics.kernel_types import ObserverKernel
        from .kernels import observer_data
        from .reduced import _noise_samples
        from .sensor_kernels import latch

        sensors = self.kernel_sensors
        topo = cast("PlanarBiped", self.robot).topology  # a robot with a segment table
        relabel = np.concatenate((topo.relabel_matrix.ravel(), topo.relabel_offset))
        rk = cast("KernelRobot", self.robot).kernel() if self.robot_dynamics else None
        robot = None if rk is None else (rk.params, self.robot.actuated)
        data = observer_data(1, self.robot.n_dof, list(self.L), self.constrained, sensors, relabel,
                               _noise_samples(sensors, horizon), self.bounds, robot)
        return ObserverKernel(high_gain_estimate, high_gain_derivative, high_gain_impact, latch, data,
                              np.zeros(len(sensors)), self.n_states, None if rk is None else rk.accel)

    def describe(self) -> Description:
        return {"kind": "high_gain", "theta": self.theta, "normalized_poles": list(self.normalized_poles),
                "dynamics": "robot" if self.robot_dynamics else "embedded",
                "gains_normalized": self.gains_normalized.tolist(), "designed": self.designed,
                "L": self.L.tolist(), "mean_inv_d11": self.mean_inv_d11, "initial_error": self.initial_error,
                "estimate_bounds": None if self.bounds is None else self.bounds.tolist(),
                "sensors": {k: s.describe() for k, s in self.sensors.items()}}


def estimate_bounds(observer: HighGainObserver, reference: ReferenceStep, margin: float, samples: int = 201) -> Array:
    """(3, 2): the range of eta2..eta4 along the reference on [0, T], widened on each side by ``margin`` times
    the larger of its span and its largest magnitude."""
    eta = np.array([observer.exact_state(x[:2], x[2:]) for x in
                    np.atleast_2d(reference.state(np.linspace(0.0, reference.period, samples)))])[:, 1:]
    lo, hi = eta.min(axis=0), eta.max(axis=0)
    # the span alone is no scale: the pseudo-passive reference's xi4 is constant (w_ref = 0)
    scale = np.maximum(hi - lo, np.abs(eta).max(axis=0))
    return np.column_stack((lo - margin * scale, hi + margin * scale))


def measured_signals(robot: Robot, model: GeneralizedAcrobot) -> list[str]:
    """What the high-gain observer measures: q_<hip> and qd_<pivot>; with constrained joints also their angles,
    qd_<hip> and their rates (6.1.3)."""
    names = robot.joint_names
    extra = list(model.constrained_joints)
    if not extra:
        return [f"q_{names[1]}", f"qd_{names[0]}"]
    return [f"q_{names[1]}", *(f"q_{j}" for j in extra), f"qd_{names[0]}", f"qd_{names[1]}", *(f"qd_{j}" for j in extra)]


# ------------------------------------------------------------------------------- kernels
@compiled
def _q1_from_s(ga, P, C, s, q2, work):  # noqa: ANN001, ANN201 - numba types
    """q1 with s(q1, q2) = s: s = a sin q1 + b cos q1 at fixed q2 (:meth:`HighGainObserver._q1_from_s`)."""
    g = work[0:W_EST]
    call_ga(ga, P, C, 0.0, q2, 0.0, 0.0, g)
    b = g[6]
    call_ga(ga, P, C, 0.5 * math.pi, q2, 0.0, 0.0, g)
    a = g[6]
    r, phase = math.hypot(a, b), math.atan2(b, a)
    return math.asin(max(-1.0, min(1.0, s / r))) - phase


@compiled
def _high_gain_estimate(ga, x, S, O, P, C, out, work):  # noqa: ANN001, ANN201 - numba types
    """q_hat, qd_hat: the sensors' angles and rates, q1 from eta3 = s(q1, q2) (and qd2 from Phi_2 without
    constraints)."""
    n = int(O[AT.n])
    constrained = O[AT.constrained] != 0.0
    nz = 2 * n
    q2 = read(O, S, 0, x, n)
    if constrained:
        rates0 = n - 1  # angles: hip and the constrained joints; then the rates of every joint
        qd1 = read(O, S, rates0, x, n)
    else:
        qd1 = read(O, S, 1, x, n)
    eta2, eta3, eta4 = x[nz + 1], x[nz + 2], x[nz + 3]
    off = int(O[AT.bounds])
    if off > 0:  # the estimates the model terms see, clipped (HighGainObserver.clipped)
        eta2 = min(max(eta2, O[off]), O[off + 1])
        eta3 = min(max(eta3, O[off + 2]), O[off + 3])
        eta4 = min(max(eta4, O[off + 4]), O[off + 5])
    q1 = _q1_from_s(ga, P, C, eta3, q2, work)
    if constrained:
        out[0] = q1
        for i in range(n - 1):
            out[1 + i] = read(O, S, i, x, n)
        for i in range(n):
            out[n + i] = read(O, S, n - 1 + i, x, n)
        return
    g = work[0:W_EST]
    call_ga(ga, P, C, q1, q2, 0.0, 0.0, g)
    _, b = solve2(g[0], g[1], g[7], g[8], eta2, eta4)
    out[0], out[1], out[n], out[n + 1] = q1, q2, qd1, b


@entry_point(OBS_ESTIMATE)
@documented(OBS_ESTIMATE_ARGUMENTS, O=LAYOUT, work=WORK_LAYOUT)
def high_gain_estimate(ga, t, x, S, O, P, C, out, work):  # noqa: ANN001, ANN201 - numba types
    """The high-gain observer's estimate: q1 from eta3_hat, the measured angles and rates (and qd2 from
    Phi_2(q_hat)^-1 (eta2_hat, eta4_hat) on a two-joint biped)."""
    _high_gain_estimate(ga, x, S, O, P, C, out, work)


@entry_point(OBS_DERIVATIVE)
@documented(OBS_DERIVATIVE_ARGUMENTS, O=LAYOUT, work=WORK_LAYOUT)
def high_gain_derivative(ga, accel, t, x, tau, S, O, P, C, out, work):  # noqa: ANN001, ANN201 - numba types
    """eta_hat' of (6.22) at the estimate, with the robot's own dynamics off the constraints where O.robot is
    set (:meth:`HighGainObserver.off_constraint_terms`)."""
    n = int(O[AT.n])
    est = work[W_EST:W_EST + 2 * n]
    _high_gain_estimate(ga, x, S, O, P, C, est, work)
    q2m, qd1m = est[1], est[n]
    g = work[0:W_EST]
    call_ga(ga, P, C, est[0], q2m, est[n], est[n + 1], g)
    _, _, _, _, alpha, beta, d11 = xi_alpha_beta(g, C, est[0], q2m, est[n], est[n + 1])
    u = tau[0]
    m = int(C[0])
    if O[AT.constrained] != 0.0:
        for k in range(m):
            u += g[11 + 3 * k] * tau[1 + k]
    z = x[2 * n:]
    r = gamma_eval(C, int(C[3]), q2m) - z[0]
    L0, L1, L2, L3 = O[AT.gains], O[AT.gains + 1], O[AT.gains + 2], O[AT.gains + 3]
    out[0] = -L0 * r + z[1] / d11 - qd1m
    out[1] = -L1 * r + z[2]
    out[2] = -L2 * r + z[3]
    out[3] = -L3 * r + beta + alpha * u
    off = int(O[AT.robot])
    if off > 0:  # dynamics: robot (HighGainObserver.off_constraint_terms): + Phi_2 (qdd_robot - qdd_embedded)
        d12, d22, h1, h2, ds1, ds2 = g[1], g[2], g[4], g[5], g[7], g[8]
        det = d11 * d22 - d12 * d12
        m1 = (-d22 * h1 - d12 * (u - h2)) / det
        m2 = (d11 * (u - h2) + d12 * h1) / det
        n_par = int(O[off])
        act = off + 1 + n_par
        xs = work[W_EST + 2 * n:W_EST + 4 * n]
        f = work[W_EST + 4 * n:W_EST + 5 * n]
        qdd = work[W_EST + 5 * n:W_EST + 6 * n]
        for i in range(2 * n):
            xs[i] = est[i]
        for i in range(n):
            f[i] = 0.0
        for j in range(int(O[act])):
            f[int(O[act + 1 + j])] = tau[j]
        call_accel(accel, O[off + 1:act], xs, f, qdd)
        a1, a2 = qdd[0] - m1, qdd[1] - m2
        out[1] += d11 * a1 + d12 * a2
        out[3] += ds1 * a1 + ds2 * a2


@entry_point(OBS_IMPACT)
@documented(OBS_IMPACT_ARGUMENTS, O=LAYOUT, work=WORK_LAYOUT)
def high_gain_impact(ga, imp, x, S, O, P, C, out, work):  # noqa: ANN001, ANN201 - numba types
    """eta+: eta of the impact map (2.36) of the estimated state."""
    n = int(O[AT.n])
    est = work[W_EST:W_EST + 2 * n]
    _high_gain_estimate(ga, x, S, O, P, C, est, work)
    _, x2, x3, x4, q2p = impact_xi(ga, imp, P, C, O, est, work, n)
    out[0] = gamma_eval(C, int(C[3]), q2p)
    out[1], out[2], out[3] = x2, x3, x4
