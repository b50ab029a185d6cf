"""The periodic orbit of an HZD gait, read off its zero dynamics without simulating.

At the restricted map's fixed point zeta* (:mod:`.zero_dynamics`) the whole step is known in closed form
along the phase: sigma(theta) = sqrt(2 (delta^2 zeta* - V_zd(theta))), theta' = sigma / I(theta),
q = q(theta), qd = dq/dtheta theta', and the time

.. math:: t(\\theta) = \\int_{\\theta^+}^{\\theta}\\frac{I(\\tau)}{\\sigma(\\tau)}\\,d\\tau

(8-point Gauss-Legendre between consecutive samples).

The torques are the linearizing law's on the surface (y = 0, dy/dt = 0, so v = 0):
:math:`\\tau = -(L D^{-1} B)^{-1} b` (:meth:`.VirtualConstraints.decoupling`), and
the accelerations are the full model's under them, so the ground force follows from Newton for the whole robot.
This is what a gait design constrains (torque, joint rate, friction, clearance) and what a simulated walk at the
fixed point must reproduce.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..numerics import Array
from ..robots.base import Robot
from .virtual_constraints import VirtualConstraints
from .zero_dynamics import RestrictedMap, ZeroDynamics, gauss_legendre_batch


@dataclass(frozen=True)
class PeriodicOrbit:
    """Samples of the fixed point's step, from theta+ to theta-.

    Attributes
    ----------
    theta, t : ndarray, shape (N,)
        Phase [rad] and time since the impact [s].
    q, qd, qdd : ndarray, shape (N, n)
    tau : ndarray, shape (N, n - 1)
        Joint torques [N m].
    force : ndarray, shape (N, 2)
        Ground force on the stance foot, (tangential, normal) [N].
    clearance : ndarray, shape (N,)
        Swing-foot height [m].
    sigma : ndarray, shape (N,)
        The momentum about the stance foot, sqrt(2 (delta^2 zeta* - V_zd(theta))) signed [kg m^2/s].
    """

    theta: Array
    t: Array
    q: Array
    qd: Array
    qdd: Array
    tau: Array
    force: Array
    clearance: Array
    sigma: Array

    @property
    def period(self) -> float:
        return float(self.t[-1])

    @property
    def friction_ratio(self) -> float:
        """The largest |T|/N over the step (inf where the foot would have to be pulled down)."""
        tangential, normal = self.force[:, 0], self.force[:, 1]
        return float(np.max(np.abs(tangential) / normal)) if np.all(normal > 0.0) else math.inf


def surface_torque(robot: Robot, constraints: VirtualConstraints, q: Array, qd: Array) -> tuple[Array, Array]:
    """(tau, qdd) that keep a state on the surface on it: d2y/dt2 = 0."""
    A, b, _ = constraints.decoupling(robot, q, qd)
    tau = np.asarray(np.linalg.solve(A, -b), dtype=float)
    D = np.asarray(robot.mass_matrix(q), dtype=float)
    qdd = np.linalg.solve(D, np.asarray(robot.input_matrix(), dtype=float) @ tau - np.asarray(robot.bias(q, qd)))
    return tau, np.asarray(qdd, dtype=float)


def periodic_orbit(robot: Robot, constraints: VirtualConstraints, samples: int = 201, *,
                   zero_dynamics: ZeroDynamics | None = None, restricted: RestrictedMap | None = None) -> PeriodicOrbit:
    """The fixed point's step sampled at ``samples`` phases.

    ``zero_dynamics`` and ``restricted`` (its :meth:`~.ZeroDynamics.restricted_map`) are reused when the caller
    has them already (a gait checks its fixed point first).

    Raises
    ------
    ValueError
        The gait has no fixed point with momentum over the whole step (:attr:`RestrictedMap.exists`).
    """
    zd = zero_dynamics if zero_dynamics is not None else ZeroDynamics(robot, constraints)
    rmap = restricted if restricted is not None else zd.restricted_map()
    if not rmap.exists:
        raise ValueError(f"the gait has no periodic orbit: delta^2 = {rmap.delta2:.4g}, V_zd(theta-) = "
                         f"{rmap.v_minus:.4g}, max V_zd = {rmap.v_max:.4g} (a fixed point needs delta^2 < 1 and "
                         f"delta^2 zeta* > max V_zd)")
    vc = constraints
    # sigma's sign: the one that runs theta from theta+ to theta-
    sigma_plus = zd.fixed_point_sigma_plus(rmap)
    thetas = np.linspace(vc.theta_plus, vc.theta_minus, samples)
    # the time between samples, dt = I/sigma dtheta, by the 8-point Gauss-Legendre rule, every node in one pass
    steps = gauss_legendre_batch(lambda th: zd.inertia_batch(th) / _sigma(zd, th, sigma_plus), thetas[:-1],
                                 thetas[1:])
    times = np.concatenate(([0.0], np.cumsum(steps)))
    q_all, dq_all, _ = vc.surface_batch(thetas)
    sigmas = _sigma(zd, thetas, sigma_plus)
    rates = sigmas / zd.inertia_batch(thetas)
    qs: list[Array] = []
    qds: list[Array] = []
    qdds: list[Array] = []
    taus: list[Array] = []
    forces: list[Array] = []
    heights: list[float] = []
    for q, dq, theta_dot in zip(q_all, dq_all, rates):
        qd = dq * theta_dot
        tau, qdd = surface_torque(robot, vc, q, qd)
        for store, value in ((qs, q), (qds, qd), (qdds, qdd), (taus, tau)):
            store.append(value)
        forces.append(np.asarray(robot.stance_reaction(q, qd, qdd), dtype=float))
        heights.append(robot.swing_foot_height(q))
    return PeriodicOrbit(thetas, times, np.array(qs), np.array(qds), np.array(qdds), np.array(taus),
                         np.array(forces), np.array(heights), sigmas)


def _sigma(zd: ZeroDynamics, theta: Array, sigma_plus: float) -> Array:
    """sigma at N phases from sigma+ (:meth:`.ZeroDynamics.sigma`, vectorized; nan where the momentum vanishes)."""
    zeta = 0.5 * sigma_plus * sigma_plus - zd.potential_batch(theta)
    return np.where(zeta > 0.0, math.copysign(1.0, sigma_plus) * np.sqrt(np.maximum(2.0 * zeta, 0.0)), np.nan)


def orbit_numbers(robot: Robot, constraints: VirtualConstraints, samples: int = 401, *,
                  orbit: PeriodicOrbit | None = None, restricted: RestrictedMap | None = None) -> dict[str, float]:
    """What a gait's design is judged on, by walkctl's own zero dynamics (never an optimizer's numbers).

    Parameters
    ----------
    robot : Robot
        The model robot (a table robot: its motors, limits, joint ranges, mass).
    constraints : VirtualConstraints
    samples : int
        Phases of the orbit when ``orbit`` is not given.
    orbit, restricted : optional
        The gait's :func:`periodic_orbit` and :meth:`~.ZeroDynamics.restricted_map`, reused when known.

    Returns
    -------
    dict
        ``delta2``, ``zeta_star``, ``exists`` and ``stable`` (1/0), ``step_time`` [s], ``step_length`` [m],
        ``speed`` [m/s], ``peak_torque`` (the motors', :func:`~walkctl.robots.motors.motor_torques`) [N m],
        ``peak_rate`` (the motors') [rad/s], ``friction_ratio``, ``min_normal_force`` [N], ``clearance`` (the swing
        foot's height at s = 1/2) [m], ``min_height_inside`` (its least height for s in (0.05, 0.95)) [m],
        ``range_margin`` (the least distance to a joint range) [rad], and the two objectives by the trapezoid rule
        on the samples: ``objective_torque_squared`` :math:`\\frac{1}{L}\\int_0^T|u|^2dt` and
        ``objective_cost_of_transport`` :math:`\\frac{1}{m g L}\\int_0^T\\sum_i|u_i\\omega_i|dt`.
    """
    from ..robots.motors import motor_map, motor_torques

    vc = constraints
    rmap = restricted if restricted is not None else ZeroDynamics(robot, vc).restricted_map()
    orbit = orbit if orbit is not None else periodic_orbit(robot, vc, samples, restricted=rmap)
    u = motor_torques(robot, orbit.tau)
    rates = orbit.qd @ motor_map(robot)[0].T
    length = float(robot.swing_foot_forward(vc.surface(vc.theta_minus)[0]))
    s = (orbit.theta - vc.theta_plus) / vc.span
    inside = (s > 0.05) & (s < 0.95)
    margins = list(range_margins(robot, orbit.q).values())
    weight = float(robot.total_mass) * float(robot.gravity)
    return {"delta2": rmap.delta2, "zeta_star": rmap.zeta_star, "exists": float(rmap.exists),
            "stable": float(rmap.stable), "step_time": orbit.period, "step_length": length,
            "speed": length / orbit.period, "peak_torque": float(np.max(np.abs(u))),
            "peak_rate": float(np.max(np.abs(rates))), "friction_ratio": orbit.friction_ratio,
            "min_normal_force": float(np.min(orbit.force[:, 1])),
            "clearance": float(robot.swing_foot_height(vc.surface(vc.theta_plus + 0.5 * vc.span)[0])),
            "min_height_inside": float(np.min(orbit.clearance[inside])),
            "range_margin": float(min(margins)) if margins else math.inf,
            "objective_torque_squared": _trapezoid(np.sum(u * u, axis=1), orbit.t) / length,
            "objective_cost_of_transport": _trapezoid(np.sum(np.abs(u * rates), axis=1), orbit.t)
            / (weight * length)}


def range_margins(robot: Robot, q: Array) -> dict[int, float]:
    """The least distance [rad] of samples ``q`` (N, n) to each joint's range, by joint index, for the joints the
    table gives a range (a table robot's ``topology.ranges``; none for another robot)."""
    ranges = getattr(getattr(robot, "topology", None), "ranges", ())
    return {j: float(min(np.min(q[:, j] - r[0]), np.min(r[1] - q[:, j]))) for j, r in enumerate(ranges)
            if r is not None}


def _trapezoid(y: Array, t: Array) -> float:
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)))
