"""Hybrid zero dynamics on the table robots: the phase, the Bézier constraints, impact invariance by construction,
and the full robot under the input-output linearizing law moving exactly by its zero dynamics.

Gaits here are the straight blend between the symmetric step's end postures (plus a swing-knee bend), enough to
check identities; they are not optimized walks.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from walkctl.controllers.hzd_law import hzd_torque
from walkctl.linearization.phase import PhaseVariable, virtual_leg_angle, virtual_leg_phase
from walkctl.robots.postures import symmetric_posture
from walkctl.trajectories.bezier import bezier
from walkctl.trajectories.hzd_gait import blend_constraints
from walkctl.trajectories.virtual_constraints import VirtualConstraints
from walkctl.trajectories.zero_dynamics import ZeroDynamics

from .conftest import ROBOT_BLOCKS, load_robot


def blend_gait(robot, step_length=0.3, degree=5, knee_bend=0.5):
    """The blend between the symmetric step's end postures (:func:`walkctl.trajectories.hzd_gait.blend_constraints`)."""
    return blend_constraints(robot, step_length, degree, knee_bend)


@pytest.mark.parametrize("name", ["four_link", "five_link"])
def test_the_virtual_leg_angle_is_linear_where_femur_and_tibia_are_equal(name):
    robot = load_robot(name)
    q0, qT = symmetric_posture(robot, 0.3)
    phase = virtual_leg_phase(robot, 0.5 * (q0 + qT))
    rng = np.random.default_rng(3)
    for q in 0.5 * (q0 + qT) + 0.4 * rng.standard_normal((50, robot.n_dof)):
        # the hip lies on the bisector of the stance knee: atan2 of the hip is q1 + q3/2, exactly
        assert abs(virtual_leg_angle(robot, q) - phase(q)) < 1e-12
    assert phase.c[0] == pytest.approx(1.0) and phase.c[2] == pytest.approx(0.5)


def test_bezier_matches_its_power_form_and_end_conditions():
    rng = np.random.default_rng(0)
    alpha = rng.standard_normal((3, 6))
    M = 5
    for s in (0.0, 0.2, 0.77, 1.0):
        h, dh, ddh = bezier(alpha, s, 2)
        for i in range(3):
            p = sum(alpha[i, k] * math.comb(M, k) * np.polynomial.Polynomial([0, 1]) ** k
                    * np.polynomial.Polynomial([1, -1]) ** (M - k) for k in range(M + 1))
            assert (h[i], dh[i], ddh[i]) == pytest.approx((p(s), p.deriv()(s), p.deriv(2)(s)), abs=1e-12)
    h0, dh0 = bezier(alpha, 0.0, 1)
    h1, dh1 = bezier(alpha, 1.0, 1)
    np.testing.assert_allclose(h0, alpha[:, 0], atol=1e-14)
    np.testing.assert_allclose(dh0, M * (alpha[:, 1] - alpha[:, 0]), atol=1e-13)
    np.testing.assert_allclose(h1, alpha[:, -1], atol=1e-14)
    np.testing.assert_allclose(dh1, M * (alpha[:, -1] - alpha[:, -2]), atol=1e-13)


@pytest.mark.parametrize("name", ROBOT_BLOCKS)
def test_every_impact_along_the_ray_lands_on_the_surface(name):
    """Impact invariance by construction: for pre-impact velocities k omega-, the impact map (solved on its own,
    not through the construction's matrix) gives y = 0 and dy/dt = 0.  Measured: |dy/dt| <= 7.2e-14 k on the
    shipped tables; 1e-12 k leaves room for another CPU's rounding of the impact's linear solve."""
    robot = load_robot(name)
    vc = blend_gait(robot)
    q_minus, omega, _ = vc.surface(vc.theta_minus)
    assert abs(robot.swing_foot_height(q_minus)) < 1e-12
    np.testing.assert_allclose(vc.outputs(q_minus, omega)[1], 0.0, atol=1e-12)  # the ray is tangent to the surface
    for k in np.random.default_rng(7).uniform(0.1, 4.0, 5):
        q_plus, qd_plus = robot.impact_map(q_minus, k * omega)
        y, y_dot = vc.outputs(q_plus, qd_plus)
        assert np.abs(y).max() < 1e-12
        assert np.abs(y_dot).max() < 1e-12 * k
        assert vc.phase(q_plus) == pytest.approx(vc.theta_plus, abs=1e-12)


def test_a_phase_that_is_an_output_is_refused(four_link):
    with pytest.raises(ValueError, match="singular"):
        VirtualConstraints(np.eye(4)[1:], PhaseVariable((0.0, 1.0, 0.0, 0.0)), np.zeros((3, 6)), -0.1, 0.1)


def _walk_step(robot, vc, q, qd):
    """The full robot under the linearizing law from (q, qd) until the phase reaches theta-: the pre-impact state
    and the largest |y| on the way."""
    n, B = robot.n_dof, robot.input_matrix()

    def rhs(t, x):
        tau = hzd_torque(robot, vc, x[:n], x[n:])
        return np.concatenate((x[n:], np.linalg.solve(robot.mass_matrix(x[:n]), B @ tau - robot.bias(x[:n], x[n:]))))

    def end(t, x):
        return vc.phase(x[:n]) - vc.theta_minus
    end.terminal = True
    sol = solve_ivp(rhs, (0.0, 5.0), np.concatenate((q, qd)), method="DOP853", rtol=1e-11, atol=1e-12, events=end)
    assert sol.status == 1, "the step did not reach theta-"
    x = sol.y_events[0][0]
    y_max = max(np.abs(vc.outputs(sol.y[:n, i], sol.y[n:, i])[0]).max() for i in range(sol.y.shape[1]))
    return x[:n], x[n:], y_max


def _sigma(robot, q, qd):
    return float(np.asarray(robot.mass_matrix(q))[0] @ qd)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["four_link", "five_link"])
def test_the_full_robot_moves_by_its_zero_dynamics_and_the_restricted_map(name):
    """Two steps of the full model under the law, from the surface: it stays on the surface, its momentum at theta-
    is the zero dynamics' sqrt(2 (zeta+ - V_zd(theta-))), the swing foot lands at theta-, the impact scales sigma by
    delta, and zeta- after two steps is the restricted map applied twice.  Measured: relative errors <= 1.3e-13
    with the integrator's rtol 1e-11; 1e-9 bounds what that rtol allows on any machine."""
    robot = load_robot(name)
    vc = blend_gait(robot)
    zd = ZeroDynamics(robot, vc)
    rmap = zd.restricted_map()
    zeta_minus = 3.0 * (abs(rmap.v_max) + abs(rmap.v_minus)) + 40.0  # enough momentum for two steps
    sigma_plus = math.sqrt(2.0 * rmap.delta2 * zeta_minus)
    q, qd = zd.state(vc.theta_plus, sigma_plus)
    predicted = zeta_minus
    for _ in range(2):
        predicted = rmap(predicted)
        q_minus, qd_minus, y_max = _walk_step(robot, vc, q, qd)
        assert y_max < 1e-9
        assert abs(robot.swing_foot_height(q_minus)) < 1e-9
        sigma_minus = _sigma(robot, q_minus, qd_minus)
        assert sigma_minus == pytest.approx(zd.sigma(vc.theta_minus, _sigma(robot, q, qd)), rel=1e-9)
        assert 0.5 * sigma_minus**2 == pytest.approx(predicted, rel=1e-9)
        q, qd = robot.impact_map(q_minus, qd_minus)
        assert _sigma(robot, q, qd) == pytest.approx(zd.delta() * sigma_minus, rel=1e-12)


@pytest.mark.slow
def test_the_restricted_maps_fixed_point_is_a_periodic_walk_of_the_full_robot():
    """Down a 0.06 rad slope the blended 4-link gait has a fixed point (flat ground: V_zd(theta-) > 0, none):
    one step of the full model from zeta* returns to zeta* after the impact.  Measured: 3.5e-13 (state) and 6.8e-13
    (zeta), relative; 1e-9 bounds what the integrator's rtol 1e-11 allows on any machine."""
    robot = load_robot("four_link", slope=0.06)
    vc = blend_gait(robot)
    zd = ZeroDynamics(robot, vc)
    rmap = zd.restricted_map()
    assert rmap.exists and rmap.stable and 0.0 < rmap.delta2 < 1.0
    assert rmap(rmap.zeta_star) == pytest.approx(rmap.zeta_star, rel=1e-12)
    q, qd = zd.state(vc.theta_plus, math.sqrt(2.0 * rmap.delta2 * rmap.zeta_star))
    q_minus, qd_minus, _ = _walk_step(robot, vc, q, qd)
    q_plus, qd_plus = robot.impact_map(q_minus, qd_minus)
    np.testing.assert_allclose(np.concatenate((q_plus, qd_plus)), np.concatenate((q, qd)), rtol=1e-9, atol=1e-9)
    assert 0.5 * _sigma(robot, q_minus, qd_minus) ** 2 == pytest.approx(rmap.zeta_star, rel=1e-9)


@pytest.mark.slow
def test_the_orbit_read_off_the_zero_dynamics_is_the_simulated_walk():
    """periodic_orbit (quadrature along the phase, no simulation) against the full model walked from zeta*: the
    step's duration, and the torques of the law at the simulated states.  Measured: 3.6e-14 s and 2.4e-11 of the
    peak torque; the bounds (1e-9 s, 1e-7) leave room for another CPU's rounding in the integrator."""
    from walkctl.trajectories.hzd_orbit import periodic_orbit

    robot = load_robot("four_link", slope=0.06)
    vc = blend_gait(robot)
    orbit = periodic_orbit(robot, vc, samples=41)
    n, B = robot.n_dof, robot.input_matrix()

    def rhs(t, x):
        tau = hzd_torque(robot, vc, x[:n], x[n:])
        return np.concatenate((x[n:], np.linalg.solve(robot.mass_matrix(x[:n]), B @ tau - robot.bias(x[:n], x[n:]))))

    sol = solve_ivp(rhs, (0.0, 5.0), np.concatenate((orbit.q[0], orbit.qd[0])), method="DOP853", rtol=1e-11,
                    atol=1e-12, t_eval=orbit.t[:-1], events=lambda t, x: vc.phase(x[:n]) - vc.theta_minus)
    assert sol.t_events[0][0] == pytest.approx(orbit.period, abs=1e-9)
    simulated = np.array([hzd_torque(robot, vc, sol.y[:n, i], sol.y[n:, i]) for i in range(sol.y.shape[1])])
    np.testing.assert_allclose(simulated, orbit.tau[:-1], atol=1e-7 * np.abs(orbit.tau).max())
    np.testing.assert_allclose(sol.y[:n].T, orbit.q[:-1], atol=1e-9)


@pytest.mark.slow
def test_the_full_order_maps_dominant_eigenvalue_is_delta_squared():
    """The full-order map x+ -> x+ (impact to impact, 8-D) of the 4-link down 0.06 rad under the law at
    epsilon = 0.05: the surface's directions contract, and the dominant eigenvalue is the restricted map's
    delta^2 (measured: 5.1e-8 apart at epsilon 0.05, 2.1e-8 at 0.02; at 0.1, slower than this gait's 0.108 s
    step, a pair of modulus 1.076 makes it unstable, docs/hzd.md).  Central differences with h = 1e-6 on steps
    integrated at rtol 1e-11 leave errors of order 1e-7; 1e-5 bounds them on any machine."""
    robot = load_robot("four_link", slope=0.06)
    vc = blend_gait(robot)
    zd = ZeroDynamics(robot, vc)
    rmap = zd.restricted_map()
    n, B = robot.n_dof, robot.input_matrix()
    x0 = np.concatenate(zd.state(vc.theta_plus, math.sqrt(2.0 * rmap.delta2 * rmap.zeta_star)))

    def step(x):
        def rhs(t, x):
            tau = hzd_torque(robot, vc, x[:n], x[n:], epsilon=0.05)
            return np.concatenate((x[n:], np.linalg.solve(robot.mass_matrix(x[:n]),
                                                          B @ tau - robot.bias(x[:n], x[n:]))))

        def end(t, x):
            return vc.phase(x[:n]) - vc.theta_minus
        end.terminal, end.direction = True, 1.0
        sol = solve_ivp(rhs, (0.0, 3.0), x, method="DOP853", rtol=1e-11, atol=1e-12, events=end)
        q_plus, qd_plus = robot.impact_map(sol.y_events[0][0][:n], sol.y_events[0][0][n:])
        return np.concatenate((q_plus, qd_plus))

    J = np.column_stack([(step(x0 + e) - step(x0 - e)) / 2e-6 for e in np.eye(2 * n) * 1e-6])
    moduli = np.sort(np.abs(np.linalg.eigvals(J)))[::-1]
    assert moduli[0] == pytest.approx(rmap.delta2, abs=1e-5)
    assert moduli[1] < 0.5  # the surface's directions: 0.34 measured


@pytest.mark.parametrize("name", ["four_link", "five_link"])
def test_the_batched_zero_dynamics_are_the_scalar_ones(name):
    """V_zd and the orbit's time over all quadrature nodes at once (potential_batch, gauss_legendre_batch) against
    the scalar path they replaced: one model call per node (inertia, kappa) through the scalar gauss_legendre
    rule, panel by panel.  Same nodes and weights, so they differ only in the order of the rounding: measured
    1.7e-16 relative in V_zd and 0 in the step time (four_link, five_link); 1e-12 leaves room for any CPU's."""
    from walkctl.trajectories.hzd_orbit import periodic_orbit
    from walkctl.trajectories.zero_dynamics import PANELS, gauss_legendre

    robot = load_robot(name, slope=0.06)
    vc = blend_gait(robot)
    zd = ZeroDynamics(robot, vc)
    edges = np.linspace(vc.theta_plus, vc.theta_minus, PANELS + 1)
    pieces = [gauss_legendre(lambda t: zd.inertia(t) * zd.kappa(t), float(a), float(b))
              for a, b in zip(edges[:-1], edges[1:])]
    scalar = -np.concatenate(([0.0], np.cumsum(pieces)))
    batch = zd.potential_batch(edges)
    assert np.abs(batch - scalar).max() <= 1e-12 * max(1.0, np.abs(scalar).max())
    rmap = zd.restricted_map()
    if rmap.exists:
        orbit = periodic_orbit(robot, vc, samples=21)
        sigma_plus = zd.fixed_point_sigma_plus(rmap)
        period = sum(gauss_legendre(lambda t: zd.inertia(t) / zd.sigma(t, sigma_plus), float(a), float(b))
                     for a, b in zip(orbit.theta[:-1], orbit.theta[1:]))
        assert abs(orbit.period - period) <= 1e-12 * period
