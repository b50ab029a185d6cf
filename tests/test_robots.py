"""Physics of the Acrobot model: (2.20)-(2.22), energy, impact (2.36), relabeling."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from walkctl.robots.acrobot import Acrobot


def _states(rng, n=20):
    for _ in range(n):
        yield (np.array([rng.uniform(-0.5, 0.5), math.pi + rng.uniform(-0.8, 0.8)]),
               rng.uniform(-3, 3, size=2))


@pytest.mark.parametrize("hip_mass", [0.0, 10.0])
def test_closed_form_matches_planar_chain(rng, hip_mass):
    robot = Acrobot.create(hip_mass=hip_mass)
    for q, _ in _states(rng):
        np.testing.assert_allclose(robot.mass_matrix(q), robot.chain.mass_matrix(q), rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(robot.gravity_vector(q), robot.chain.gravity_vector(q), rtol=1e-13, atol=1e-12)


def test_coriolis_makes_Ddot_minus_2C_skew(robot, rng):
    for q, qd in _states(rng):
        eps = 1e-6
        Ddot = (robot.mass_matrix(q + eps * qd) - robot.mass_matrix(q - eps * qd)) / (2 * eps)
        N = Ddot - 2 * robot.coriolis_matrix(q, qd)
        np.testing.assert_allclose(N + N.T, 0.0, atol=1e-8)


def test_gravity_is_gradient_of_potential(robot, rng):
    for q, _ in _states(rng, 5):
        grad = [(robot.chain.potential_energy(q + 1e-6 * e) - robot.chain.potential_energy(q - 1e-6 * e)) / 2e-6
                for e in np.eye(2)]
        np.testing.assert_allclose(robot.gravity_vector(q), grad, rtol=1e-8)


@pytest.mark.parametrize("hip_mass", [0.0, 10.0])
def test_energy_conserved_in_zero_torque_swing(hip_mass):
    robot = Acrobot.create(hip_mass=hip_mass)
    zero = np.zeros(1)

    def rhs(t, x):
        return np.concatenate((x[2:], robot.acceleration(x[:2], x[2:], zero)))

    x0 = np.array([-0.2, math.pi + 0.4, 1.2, -0.5])
    sol = solve_ivp(rhs, (0, 1.0), x0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
    energies = np.array([robot.energy(x[:2], x[2:]) for x in sol.sol(np.linspace(0, 1, 200)).T])
    assert np.max(np.abs(energies - energies[0])) / abs(energies[0]) < 1e-8


def test_relabeling_keeps_geometry(robot, rng):
    for q, qd in _states(rng):
        joints = robot.joint_positions(q)
        q_new, _ = robot.relabel(q, qd)
        new = robot.joint_positions(q_new) + joints[2]  # new stance foot = old swing foot
        np.testing.assert_allclose(new[0], joints[2], atol=1e-14)
        np.testing.assert_allclose(new[1], joints[1], atol=1e-14)  # hip stays
        np.testing.assert_allclose(new[2], joints[0], atol=1e-14)  # new swing foot = old stance foot


def test_relabeling_of_velocities_is_the_derivative_of_positions(robot, rng):
    for q, qd in _states(rng, 5):
        eps = 1e-7
        qp, _ = robot.relabel(q + eps * qd, qd)
        qm, _ = robot.relabel(q - eps * qd, qd)
        np.testing.assert_allclose((qp - qm) / (2 * eps), robot.relabel(q, qd)[1], rtol=1e-7)


def _impact_posture(robot, half_angle=0.2):
    return np.array([half_angle, math.pi - 2 * half_angle])


@pytest.mark.parametrize("hip_mass", [0.0, 10.0])
def test_impact_conserves_angular_momentum_about_impact_point(hip_mass, rng):
    robot = Acrobot.create(hip_mass=hip_mass)
    q = _impact_posture(robot)
    foot = robot.joint_positions(q)[2]
    for _ in range(10):
        qd = np.array([rng.uniform(0.5, 2), rng.uniform(-2, 1)])
        before = robot.chain.angular_momentum(q, qd, about=foot)
        qde, _ = robot.chain.impact_velocities(q, qd)
        after = robot.chain.angular_momentum(q, qde[:2], about=foot, base_velocity=qde[2:])
        assert after == pytest.approx(before, rel=1e-12, abs=1e-12)
        # the same, after relabeling: the new chain pivots about the old swing foot
        q_new, qd_new = robot.impact_map(q, qd)
        relabeled = robot.chain.angular_momentum(q_new, qd_new, about=np.zeros(2))
        assert relabeled == pytest.approx(before, rel=1e-12, abs=1e-12)


def test_impact_stops_the_old_swing_foot_and_lifts_the_new_one(robot, rng):
    q = _impact_posture(robot)
    for _ in range(10):
        qd = np.array([rng.uniform(0.5, 2), rng.uniform(-2, 1)])
        qde, impulse = robot.chain.impact_velocities(q, qd)
        E2 = robot.chain.swing_foot_jacobian(q)
        np.testing.assert_allclose(E2 @ qde, 0.0, atol=1e-12)  # (2.35): no rebound, no slip
        assert impulse[1] > 0  # the ground pushes up
        q_new, qd_new = robot.impact_map(q, qd)
        assert robot.swing_foot_height(q_new) == pytest.approx(0.0, abs=1e-14)
        # the new swing foot (old stance foot) moves upwards right after the impact
        _, Jj = robot.chain._point_jacobians(q_new)
        assert (Jj[-1] @ qd_new)[1] > 0


def test_extended_inertia_corrects_sign_of_thesis_227(robot):
    """NOTES item 2: the printed coupling entries of (2.27) have the wrong sign."""
    q = np.array([0.3, 2.7])
    t1, t2, t3, t4, t5 = robot.theta
    De = robot.chain.extended_mass_matrix(q)
    c1, s1, c12, s12 = math.cos(q[0]), math.sin(q[0]), math.cos(q.sum()), math.sin(q.sum())
    assert De[0, 2] == pytest.approx(t4 * c1 + t5 * c12)  # printed: -theta4 cos q1 - theta5 cos(q1+q2)
    assert De[0, 3] == pytest.approx(-(t4 * s1 + t5 * s12))  # printed: +theta4 sin q1 + ...
    np.testing.assert_allclose(De[:2, :2], robot.mass_matrix(q), atol=1e-13)
    assert np.all(np.linalg.eigvalsh(De) > 0)


def test_impact_velocity_matrix_is_linear_map(robot, rng):
    q = _impact_posture(robot)
    Phi = robot.impact_velocity_matrix(q)
    qd = rng.normal(size=2)
    np.testing.assert_allclose(Phi @ qd, robot.impact_map(q, qd)[1], atol=1e-13)


def test_swing_foot_height_on_slope(rng):
    robot = Acrobot.create(slope=0.05)
    th = 0.2
    q = np.array([0.05 + th, math.pi - 2 * th])  # symmetric posture about the ground normal
    assert robot.swing_foot_height(q) == pytest.approx(0.0, abs=1e-14)
    assert robot.swing_foot_forward(q) == pytest.approx(2 * math.sin(th))


def test_compass_gait_block_has_hip_mass(compass):
    assert compass.params.m_hip == 10.0
    assert compass.params.total_mass == pytest.approx(20.0)
    assert compass.symmetric_legs
