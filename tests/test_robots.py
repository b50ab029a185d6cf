"""The physics every robot of configs/robots/ must satisfy: the contract of :class:`walkctl.robots.Robot`.

Swing-phase model (2.7) from the kinetic energy, energy conservation with zero
torque, the impact (2.30)-(2.36) conserving angular momentum about the impact
point with the corrected D_e of (2.27), and the relabeling derived from the
table (corrected (2.37)-(2.38), (2.41)-(2.42); docs/thesis-corrections.md items 1, 2, 14).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from walkctl.robots import Robot
from walkctl.robots.postures import symmetric_posture

from .conftest import ROBOT_BLOCKS, load_robot


def _states(robot, rng, n=12):
    for _ in range(n):
        q = robot.topology.upright + rng.uniform(-0.4, 0.4, robot.n_dof)
        yield q, rng.uniform(-2.5, 2.5, robot.n_dof)


@pytest.fixture(scope="module", params=ROBOT_BLOCKS)
def any_robot(request):
    return load_robot(request.param)


def test_every_robot_satisfies_the_protocol(any_robot):
    assert isinstance(any_robot, Robot)
    assert any_robot.n_inputs == len(any_robot.actuated) and 0 not in any_robot.actuated


def test_mass_matrix_is_the_kinetic_energy_of_the_tree(any_robot, rng):
    """Generated D and G against the independent numeric tree (Jacobians of every mass)."""
    for q, _ in _states(any_robot, rng):
        D = any_robot.mass_matrix(q)
        np.testing.assert_allclose(D, any_robot.tree.mass_matrix(q), rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(D, D.T, atol=0)
        assert np.all(np.linalg.eigvalsh(D) > 0)
        np.testing.assert_allclose(any_robot.gravity_vector(q), any_robot.tree.gravity_vector(q), rtol=1e-12,
                                   atol=1e-12)


def test_coriolis_makes_Ddot_minus_2C_skew(any_robot, rng):
    for q, qd in _states(any_robot, rng, 6):
        eps = 1e-6
        Ddot = (any_robot.mass_matrix(q + eps * qd) - any_robot.mass_matrix(q - eps * qd)) / (2 * eps)
        N = Ddot - 2 * any_robot.coriolis_matrix(q, qd)
        np.testing.assert_allclose(N + N.T, 0.0, atol=1e-7)
        np.testing.assert_allclose(any_robot.coriolis_matrix(q, qd) @ qd + any_robot.gravity_vector(q),
                                   any_robot.bias(q, qd), rtol=1e-12, atol=1e-11)


def test_gravity_is_the_gradient_of_the_potential(any_robot, rng):
    for q, _ in _states(any_robot, rng, 4):
        grad = [(any_robot.tree.potential_energy(q + 1e-6 * e) - any_robot.tree.potential_energy(q - 1e-6 * e)) / 2e-6
                for e in np.eye(any_robot.n_dof)]
        np.testing.assert_allclose(any_robot.gravity_vector(q), grad, rtol=1e-7, atol=1e-7)


def test_acceleration_solves_the_swing_phase_model(any_robot, rng):
    for q, qd in _states(any_robot, rng, 4):
        tau = rng.normal(size=any_robot.n_inputs)
        qdd = any_robot.acceleration(q, qd, tau)
        lhs = any_robot.mass_matrix(q) @ qdd + any_robot.bias(q, qd)
        np.testing.assert_allclose(lhs, any_robot.input_matrix() @ tau, atol=1e-10)


def test_energy_is_conserved_with_zero_torque(any_robot):
    zero = np.zeros(any_robot.n_inputs)
    n = any_robot.n_dof

    def rhs(t, x):
        return np.concatenate((x[n:], any_robot.acceleration(x[:n], x[n:], zero)))

    x0 = np.concatenate((any_robot.topology.upright + 0.2, np.full(n, 0.6)))
    x0[1] -= 0.6
    sol = solve_ivp(rhs, (0, 0.8), x0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
    energies = np.array([any_robot.energy(x[:n], x[n:]) for x in sol.sol(np.linspace(0, 0.8, 100)).T])
    assert np.max(np.abs(energies - energies[0])) / np.max(np.abs(energies)) < 1e-9


def test_relabeling_keeps_every_point_and_swaps_the_feet(any_robot, rng):
    names = list(any_robot.point_names)
    hip = names.index(any_robot.joint_names[1])
    for q, qd in _states(any_robot, rng, 8):
        old = any_robot.joint_positions(q)
        q_new, _ = any_robot.relabel(q, qd)
        new = any_robot.joint_positions(q_new) + old[names.index("swing_foot")]
        np.testing.assert_allclose(new[0], old[names.index("swing_foot")], atol=1e-13)
        np.testing.assert_allclose(new[names.index("swing_foot")], old[0], atol=1e-13)
        np.testing.assert_allclose(new[hip], old[hip], atol=1e-13)
        # every point stays where it was (as a set: the legs exchange their names)
        for p in new:
            assert np.min(np.linalg.norm(old - p, axis=1)) < 1e-12
        # the relabeling is an involution
        q_back, _ = any_robot.relabel(q_new, qd)
        np.testing.assert_allclose(q_back, q, atol=1e-13)


def test_relabeling_of_velocities_is_the_derivative_of_positions(any_robot, rng):
    for q, qd in _states(any_robot, rng, 4):
        eps = 1e-7
        qp, _ = any_robot.relabel(q + eps * qd, qd)
        qm, _ = any_robot.relabel(q - eps * qd, qd)
        np.testing.assert_allclose((qp - qm) / (2 * eps), any_robot.relabel(q, qd)[1], rtol=1e-7, atol=1e-9)


def _landing(robot):
    start = {"stance_knee": -0.2, "swing_knee": 0.2} if "stance_knee" in robot.joint_names else {}
    if "torso" in robot.joint_names:
        return symmetric_posture(robot, 0.3, start=start, absolute={"torso": 0.1})[1]
    return symmetric_posture(robot, 0.3, start=start)[1]


def test_impact_conserves_angular_momentum_about_the_impact_point(any_robot, rng):
    q = _landing(any_robot)
    foot = any_robot.swing_foot_position(q)
    for _ in range(6):
        qd = rng.uniform(-2, 2, any_robot.n_dof)
        before = any_robot.tree.angular_momentum(q, qd, about=foot)
        qde, _ = any_robot.impact(q, qd)
        n = any_robot.n_dof
        after = any_robot.tree.angular_momentum(q, qde[:n], about=foot, base_velocity=qde[n:])
        assert after == pytest.approx(before, rel=1e-12, abs=1e-11)
        q_new, qd_new = any_robot.impact_map(q, qd)
        relabeled = any_robot.tree.angular_momentum(q_new, qd_new, about=np.zeros(2))
        assert relabeled == pytest.approx(before, rel=1e-12, abs=1e-11)


def test_impact_stops_the_landing_foot_and_lands_it_on_the_ground(any_robot, rng):
    q = _landing(any_robot)
    assert any_robot.swing_foot_height(q) == pytest.approx(0.0, abs=1e-12)
    for _ in range(6):
        qd = rng.uniform(-2, 2, any_robot.n_dof)
        qde, _ = any_robot.impact(q, qd)
        n = any_robot.n_dof
        E2 = np.hstack((any_robot.swing_foot_jacobian(q), np.eye(2)))
        np.testing.assert_allclose(E2 @ qde, 0.0, atol=1e-12)  # (2.35): no rebound, no slip
        q_new, qd_new = any_robot.impact_map(q, qd)
        assert any_robot.swing_foot_height(q_new) == pytest.approx(0.0, abs=1e-12)
        np.testing.assert_allclose(any_robot.impact_velocity_matrix(q) @ qd, qd_new, atol=1e-12)
        del n


def test_extended_inertia_corrects_the_signs_of_227(robot):
    """docs/thesis-corrections.md item 2: the printed coupling entries of (2.27) have the wrong sign."""
    from walkctl.robots.acrobot import AcrobotParameters

    q = np.array([0.3, 2.7])
    t1, t2, t3, t4, t5 = AcrobotParameters.from_robot(robot).thetas
    De = robot.extended_mass_matrix(q)
    c1, s1, c12, s12 = math.cos(q[0]), math.sin(q[0]), math.cos(q.sum()), math.sin(q.sum())
    assert De[0, 2] == pytest.approx(t4 * c1 + t5 * c12)  # printed: -theta4 cos q1 - theta5 cos(q1+q2)
    assert De[0, 3] == pytest.approx(-(t4 * s1 + t5 * s12))  # printed: +theta4 sin q1 + ...
    np.testing.assert_allclose(De[:2, :2], robot.mass_matrix(q), atol=1e-13)
    assert np.all(np.linalg.eigvalsh(De) > 0)


def test_stance_reaction_balances_a_robot_at_rest(any_robot):
    """Standing still upright, the ground carries the weight: N = M g, no tangential force."""
    q = any_robot.topology.upright.copy()
    zero = np.zeros(any_robot.n_dof)
    F = any_robot.stance_reaction(q, zero, zero)
    np.testing.assert_allclose(F, [0.0, any_robot.total_mass * any_robot.gravity], atol=1e-9)


def test_swing_foot_height_on_a_slope():
    robot = load_robot("acrobot", slope=0.05)
    th = 0.2
    q = np.array([0.05 + th, math.pi - 2 * th])  # symmetric about the ground normal
    assert robot.swing_foot_height(q) == pytest.approx(0.0, abs=1e-14)
    assert robot.swing_foot_forward(q) == pytest.approx(2 * math.sin(th))


def test_compass_gait_block_has_a_hip_mass(compass):
    assert compass.total_mass == pytest.approx(20.0)
    assert compass.symmetric_legs


def test_batch_methods_equal_the_per_sample_ones(any_robot):
    """The ``*_batch`` methods run the same generated code on arrays (numpy's sin and cos).

    Tolerances: positions, heights and J_c are the same expressions, so they differ only where numpy's sin or
    cos differs from math's (at most an ulp: 1e-15 m, 1e-15 of |J_c| allowed as 1e-14); qdd is solved by LAPACK
    instead of the unrolled Cholesky, which differ by about cond(D) eps |qdd| (cond(D) < 1e3 for these states:
    rtol 1e-11); the stance force's central difference (h = 1e-6) turns an ulp of J_c into eps |J_c| |qd| / h,
    about 1e-9 m/s^2 at |qd| = 2.5 rad/s, times M <= 32 kg: 1e-7 N allowed.
    """
    r = any_robot
    rng = np.random.default_rng(7)
    N, n = 300, r.n_dof
    q = r.topology.upright + rng.uniform(-0.4, 0.4, (N, n))
    qd = rng.uniform(-2.5, 2.5, (N, n))
    tau = rng.uniform(-5, 5, (N, r.n_inputs))
    qdd = np.array([r.acceleration(*x) for x in zip(q, qd, tau)])
    np.testing.assert_allclose(r.acceleration_batch(q, qd, tau), qdd, rtol=1e-11, atol=1e-11)
    np.testing.assert_allclose(r.stance_reaction_batch(q, qd, qdd),
                               [r.stance_reaction(*x) for x in zip(q, qd, qdd)], rtol=0, atol=1e-7)
    np.testing.assert_allclose(r.com_jacobian_batch(q), [r.com_jacobian(x) for x in q], rtol=0, atol=1e-14)
    np.testing.assert_allclose(r.joint_positions_batch(q), [r.joint_positions(x) for x in q], rtol=0, atol=1e-14)
    np.testing.assert_allclose(r.swing_foot_height_batch(q), [r.swing_foot_height(x) for x in q], rtol=0,
                               atol=1e-14)
    assert r.joint_positions_batch(q[:0]).shape == (0, len(r.point_names), 2)
