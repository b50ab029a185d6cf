"""Identities of the order-3 linearizing coordinates (section 3.1.3)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from walkctl.exceptions import SingularityError
from walkctl.linearization import AcrobotLinearization, collocated_linearization
from walkctl.linearization.involutivity import check_involutivity


@pytest.fixture(scope="module")
def lin(model):
    return AcrobotLinearization(model)


def test_p_is_continuous_across_q2_equal_pi(lin):
    """docs/thesis-corrections.md item 4: the printed arctan of (3.24) jumps at q2 = pi."""
    q1 = 0.1
    for eps in (1e-3, 1e-6, 1e-9):
        below = lin.p(np.array([q1, math.pi - eps]))
        above = lin.p(np.array([q1, math.pi + eps]))
        assert abs(above - below) < 10 * eps
    exact = lin.p(np.array([q1, math.pi]))
    assert math.isfinite(exact)


def test_gamma_is_primitive_of_d12_over_d11(lin, robot):
    from walkctl.robots.acrobot import AcrobotParameters

    t1, t2, t3 = AcrobotParameters.from_robot(robot).thetas[:3]
    for q2 in np.linspace(-7.0, 7.0, 57):
        h = 1e-5
        numeric = (lin.gamma(q2 + h) - lin.gamma(q2 - h)) / (2 * h)
        exact = (t2 + t3 * math.cos(q2)) / (t1 + t2 + 2 * t3 * math.cos(q2))
        assert numeric == pytest.approx(exact, rel=1e-8, abs=1e-9)
    assert lin.gamma(0.0) == 0.0


def test_xi3_is_g_M_times_horizontal_com(lin, robot, rng):
    """docs/thesis-corrections.md item 3: sigma' = g (m1 + m2) x_c (the sign of (3.26) is wrong)."""
    M = robot.total_mass
    for _ in range(10):
        q = np.array([rng.uniform(-0.4, 0.4), math.pi + rng.uniform(-0.6, 0.6)])
        xi3 = lin.xi(q, np.zeros(2))[2]
        assert xi3 == pytest.approx(robot.gravity * M * robot.center_of_mass(q)[0], rel=1e-12)
        assert xi3 == pytest.approx(-robot.gravity_vector(q)[0], rel=1e-12)


def test_xi_derivatives_along_a_trajectory_with_torque(lin, robot):
    """d/dt xi = (xi2/d11, xi3, xi4, alpha tau + beta), by finite differences."""
    tau_of_t = lambda t: 3.0 * math.sin(5 * t) - 1.0  # noqa: E731

    def rhs(t, x):
        return np.concatenate((x[2:], robot.acceleration(x[:2], x[2:], np.array([tau_of_t(t)]))))

    x0 = np.array([-0.15, math.pi + 0.3, 1.0, 0.7])
    sol = solve_ivp(rhs, (0, 0.6), x0, method="DOP853", rtol=1e-13, atol=1e-13, dense_output=True)
    h = 1e-5
    for t in np.linspace(0.05, 0.55, 11):
        xp, xm, x = sol.sol(t + h), sol.sol(t - h), sol.sol(t)
        dxi = (lin.xi(xp[:2], xp[2:]) - lin.xi(xm[:2], xm[2:])) / (2 * h)
        xi = lin.xi(x[:2], x[2:])
        alpha, beta = lin.alpha_beta(x[:2], x[2:])
        d11 = robot.mass_matrix(x[:2])[0, 0]
        claimed = np.array([xi[1] / d11, xi[2], xi[3], alpha * tau_of_t(t) + beta])
        np.testing.assert_allclose(dxi, claimed, rtol=1e-6, atol=1e-6)


def test_inverse_map_round_trip(lin, rng):
    for _ in range(10):
        q = np.array([rng.uniform(-0.3, 0.3), math.pi + rng.uniform(-0.5, 0.5)])
        qd = rng.uniform(-2, 2, size=2)
        q_back, qd_back = lin.inverse(lin.xi(q, qd), q + rng.uniform(-0.05, 0.05, size=2))
        np.testing.assert_allclose(q_back, q, atol=1e-12)
        np.testing.assert_allclose(qd_back, qd, atol=1e-10)


def _singular_q(lin):
    """A posture on det(Phi_2) = 0, found along q1 at fixed q2."""
    from scipy.optimize import brentq

    q2 = math.pi - 0.4
    q1 = brentq(lambda a: lin.singularity_measure(np.array([a, q2])), -1.5, -0.5)
    return np.array([q1, q2])


def test_singular_set_gives_clear_error(lin):
    q = _singular_q(lin)
    with pytest.raises(SingularityError, match="singular"):
        lin.check_regular(q)
    with pytest.raises(SingularityError):
        lin.inverse(lin.xi(q, np.ones(2)), q)


def test_alpha_det_phi1_det_phi2_share_the_singular_set(lin, robot, rng):
    for _ in range(10):
        q = np.array([rng.uniform(-1, 1), math.pi + rng.uniform(-1, 1)])
        D = robot.mass_matrix(q)
        det2 = np.linalg.det(lin.phi2(q))
        alpha, _ = lin.alpha_beta(q, np.zeros(2))
        assert alpha == pytest.approx(det2 / np.linalg.det(D), rel=1e-12)
        assert np.linalg.det(lin.phi1(q)) == pytest.approx(det2 / D[0, 0], rel=1e-12)


def test_collocated_linearization_makes_q2_double_integrator(robot, rng):
    for _ in range(5):
        q = np.array([rng.uniform(-0.3, 0.3), math.pi + rng.uniform(-0.5, 0.5)])
        qd = rng.uniform(-2, 2, size=2)
        v = rng.uniform(-5, 5)
        form = collocated_linearization(robot, q, qd)
        qdd = robot.acceleration(q, qd, np.array([form.torque(v)]))
        assert qdd[1] == pytest.approx(v, rel=1e-12, abs=1e-12)
        assert qdd[0] == pytest.approx(form.J * v + form.R, rel=1e-12, abs=1e-12)


@pytest.mark.slow
def test_involutivity_check(robot):
    rep = check_involutivity(robot, samples=4)
    assert rep.delta1_involutive
    assert not rep.delta2_involutive
    assert rep.coefficient_38_error < 1e-10
    assert rep.lie_g_sigma < 1e-10 and rep.lie_g_lf_sigma < 1e-9
    assert rep.alpha_error < 1e-10


def test_the_constraint_branch_at_the_steps_ends_does_not_depend_on_rounding():
    """A reference lands at s = 1 up to rounding (|s(T) - 1| ~ 5e-12): on either side the quartic holds, with
    the same phi'' on both engines; the tangent starts only END_BAND past the end (docs/thesis-corrections.md,
    "Rounding at the step's ends").  With the switch at s = 1 these rounding-sized offsets gave phi'' = 0 on
    one side and the quartic's curvature on the other."""
    from walkctl.linearization.joint_constraints import END_BAND, JointConstraint
    from walkctl.linearization.kernels import constraint_values

    c = JointConstraint.matching(2.9, 3.3, start_value=-0.2, end_value=-0.25, start_slope=0.3, end_slope=-0.4,
                                 bend=-0.1)
    span = c.q2_end - c.q2_start
    C = np.array([1.0, 0.0, 0.0, 12.0, 1.0, c.q2_start, c.q2_end, *c.coefficients])
    out = np.empty(3)
    for end, s_end, side in ((c.q2_end, 1.0, 1.0), (c.q2_start, 0.0, -1.0)):
        for offset in (-5e-12, 5e-12, -0.5 * END_BAND, 0.5 * END_BAND):
            q2 = end + offset * span
            on_quartic = np.array(c._quartic((q2 - c.q2_start) / span, 1.0 / span))
            np.testing.assert_array_equal(c.evaluate(q2), on_quartic)
            np.testing.assert_array_equal(np.ravel(c.evaluate(np.array([q2]))), on_quartic)
            constraint_values(C, q2, out)
            np.testing.assert_allclose(out, on_quartic, rtol=1e-14, atol=1e-14)
        assert abs(on_quartic[2]) > 0.1  # a curvature the tangent would have dropped
        switch = end + side * END_BAND * span
        inside, outside = c.evaluate(switch - side * 1e-12), c.evaluate(switch + side * 1e-12)
        np.testing.assert_allclose(inside[:2], outside[:2], rtol=0, atol=1e-10)  # phi, phi' continuous
        assert outside[2] == 0.0
        constraint_values(C, switch + side * 1e-12, out)
        np.testing.assert_allclose(out, outside, rtol=1e-14, atol=1e-14)
