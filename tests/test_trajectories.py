"""The pseudo-passive reference of section 4.1.1."""

from __future__ import annotations

import math

import numpy as np
import pytest

import walkctl
from walkctl.exceptions import ConfigError, TuningError
from walkctl.linearization import AcrobotLinearization
from walkctl.robots.postures import symmetric_posture

from .conftest import load_robot


def _tune(robot, kind="pseudo_passive", step_length=0.25, step_time=0.7, **kw):
    return walkctl.make("trajectory", kind, robot=robot, step_length=step_length, step_time=step_time, **kw)


def test_tuned_reference_lands_at_T(reference, robot):
    assert abs(reference.landing_error()) < 1e-9
    qT = reference.state(reference.period)[:2]
    _, q_end = symmetric_posture(robot, 0.25)
    np.testing.assert_allclose(qT, q_end, atol=1e-9)
    # and the swing foot is in front of the stance foot by D
    assert robot.swing_foot_forward(qT) == pytest.approx(0.25, abs=1e-9)


def test_symmetric_posture_is_mapped_onto_itself_by_relabeling(robot):
    q0, qT = symmetric_posture(robot, 0.4)
    np.testing.assert_allclose(robot.relabel(qT, np.zeros(2))[0], q0, atol=1e-14)
    assert robot.swing_foot_height(q0) == pytest.approx(0.0, abs=1e-14)
    assert robot.swing_foot_forward(q0) == pytest.approx(-0.4)


def test_xi_of_integrated_state_matches_polynomials(reference, robot):
    """w_ref = 0: the integrated (q, qd) must give xi2 quadratic, xi3 linear, xi4 constant."""
    lin = AcrobotLinearization(reference.robot)
    t = np.linspace(0, reference.period, 15)
    from_state = np.array([lin.xi(x[:2], x[2:]) for x in reference.state(t)])
    np.testing.assert_allclose(from_state, reference.xi(t), rtol=1e-9, atol=1e-9)
    xi4 = reference.xi(t)[:, 3]
    np.testing.assert_allclose(xi4, xi4[0], atol=0)
    # xi4 = g M (x_c(T) - x_c(0)) / T: the centre of mass moves D at constant speed
    M, g = robot.total_mass, robot.gravity
    assert xi4[0] == pytest.approx(g * M * 0.25 / reference.period, rel=1e-12)


def test_reference_torque_makes_w_zero(reference, robot):
    lin = AcrobotLinearization(reference.robot)
    for t in np.linspace(0, reference.period, 9):
        x = reference.state(t)
        alpha, beta = lin.alpha_beta(x[:2], x[2:])
        assert alpha * reference.tau(t)[0] + beta == pytest.approx(0.0, abs=1e-8)


def test_mu3_dot_matches_finite_differences_of_mu3(reference):
    t = np.linspace(0.05, reference.period - 0.05, 9)
    h = 1e-5
    fd = (reference.mu(t + h)[:, 2] - reference.mu(t - h)[:, 2]) / (2 * h)
    np.testing.assert_allclose(reference.mu3_dot(t), fd, rtol=1e-5, atol=1e-7)


def test_controller_terms_agree_with_vector_interface(reference):
    for t in np.linspace(0, reference.period, 7):
        terms = reference.controller_terms(t)
        np.testing.assert_allclose(terms[:4], reference.xi(t), rtol=1e-12, atol=1e-12)
        assert terms[5] == pytest.approx(reference.mu(t)[2], rel=1e-9, abs=1e-12)


def test_reload_with_stored_xi2_reproduces_reference(reference, robot):
    again = _tune(robot, xi2_0=reference.meta["xi2_0"])
    t = np.linspace(0, reference.period, 11)
    np.testing.assert_allclose(again.q(t), reference.q(t), atol=1e-12)


def test_unbracketed_tuning_names_interval_and_fix(robot):
    with pytest.raises(TuningError) as info:
        _tune(robot, xi2_bracket=(100.0, 200.0))
    msg = str(info.value)
    assert "[100, 200]" in msg and "step_time" in msg and "xi2_bracket" in msg


def test_step_length_out_of_reach(robot):
    with pytest.raises(ConfigError, match="trajectory.step_length: step length 2.5 m"):
        _tune(robot, step_length=2.5)


def test_reference_on_a_slope_lands(robot):
    sloped = load_robot("acrobot", slope=0.03)
    ref = _tune(sloped)
    assert abs(ref.landing_error()) < 1e-9
    assert math.isfinite(ref.meta["xi2_0"])


# ------------------------------------------------------------------ multi-step (4.2.1)
@pytest.fixture(scope="module")
def multi_step(robot):
    return _tune(robot, "multi_step")


def test_multi_step_reference_is_cyclic_through_the_impact(multi_step, robot):
    xT = multi_step.state(multi_step.period)
    q_plus, qd_plus = robot.impact_map(xT[:2], xT[2:])
    q0, qd0 = multi_step.initial_state()
    np.testing.assert_allclose(q_plus, q0, atol=1e-9)
    np.testing.assert_allclose(qd_plus, qd0, atol=1e-9)


def test_multi_step_lands_at_T(multi_step, robot):
    xT = multi_step.state(multi_step.period)
    height = robot.swing_foot_height(xT[:2])
    descent_speed = -(robot.swing_foot_jacobian(xT[:2]) @ xT[2:])[1]
    assert descent_speed > 0
    assert abs(height / descent_speed) < 1e-9  # landing-time error [s]


def test_multi_step_design_equations(multi_step, robot):
    """xi3 moves by g M D over the step, (4.9); w_ref = a + b t is linear."""
    xi = multi_step.xi(np.array([0.0, multi_step.period]))
    M, g = robot.total_mass, robot.gravity
    assert xi[1, 2] - xi[0, 2] == pytest.approx(g * M * 0.25, rel=1e-12)
    a, b = multi_step.w_coeffs
    assert multi_step.w(0.3) == pytest.approx(a + 0.3 * b)
    lin = AcrobotLinearization(multi_step.robot)
    for t in np.linspace(0, multi_step.period, 7):
        x = multi_step.state(t)
        alpha, beta = lin.alpha_beta(x[:2], x[2:])
        assert alpha * multi_step.tau(t)[0] + beta == pytest.approx(a + b * t, abs=1e-7)


def test_multi_step_and_pseudo_passive_share_the_interface(multi_step, reference):
    for ref in (multi_step, reference):
        t = np.linspace(0, ref.period, 5)
        assert ref.xi(t).shape == (5, 4) and ref.mu(t).shape == (5, 3) and ref.tau(t).shape == (5, 1)
        assert len(ref.controller_terms(0.1)) == 6
