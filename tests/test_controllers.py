"""Analytical controller of Theorem 5.3.1, passive controller and saturation."""

from __future__ import annotations

import numpy as np
import pytest

from walkctl.controllers.analytical import hurwitz_chain, theorem_531_conditions
from walkctl.controllers.saturation import ClipSaturation, NoSaturation
from walkctl.linearization import AcrobotLinearization
from walkctl.simulation import SimulationOptions, simulate_walk

from .conftest import make_controller

THESIS_GAINS = (-9.0, -6.0, -12.0, -8.0)  # the example of section 5.3


def test_hurwitz_condition_uses_corrected_signs():
    """docs/thesis-corrections.md item 5: lambda^3 - K4 lambda^2 - K3 lambda - K2 must be Hurwitz."""
    assert hurwitz_chain((-9, -6, -12, -8))
    assert not hurwitz_chain((9, 6, 12, 8))


def test_conditions_are_computed_from_the_reference(reference):
    c = theorem_531_conditions(reference, (-9.0, -6.0, -12.0, -8.0))
    t = np.linspace(0, reference.period, 801)
    mu = reference.mu(t)
    assert c.M1_upper == pytest.approx(np.abs(mu[:, 0]).max())
    mubar = mu[:, 1] + mu[:, 0] * mu[:, 2] - reference.mu3_dot(t)
    assert c.M2_lower == pytest.approx(mubar.min())
    assert c.margin_520 == pytest.approx(c.M1_upper - c.M2_lower * 1.5)
    # a K~1 large enough for (5.20) makes the conditions hold
    k1 = -6.0 * 1.1 * c.M1_upper / c.M2_lower
    assert theorem_531_conditions(reference, (k1, -6.0, -12.0, -8.0)).holds_520


def test_closed_loop_error_dynamics_match_the_feedback(reference, robot):
    """With tau from the controller, xi4' = alpha tau + beta equals the designed w."""
    ctrl = make_controller(reference, gains=THESIS_GAINS, theta=10.0)
    lin = AcrobotLinearization(reference.robot)
    q0, qd0 = reference.initial_state()
    tau = ctrl.torque(0.1, q0, qd0 * 1.05)
    w, alpha, beta = ctrl.feedback(0.1, q0, qd0 * 1.05)
    a2, b2 = lin.alpha_beta(q0, qd0 * 1.05)
    assert a2 * tau[0] + b2 == pytest.approx(w, rel=1e-12)


def test_tracks_reference_from_5_percent_velocity_error_within_a_step(reference, robot):
    """Theta = 20 as in section 5.3: the error shrinks by more than 100x within the first step.

    (The slow mode e1 is not asymptotically guaranteed here because (5.20) fails
    for the printed K~ on our robot; it stays at ~1e-3.)
    """
    ctrl = make_controller(reference, gains=THESIS_GAINS, theta=20.0)
    q0, qd0 = reference.initial_state()
    res = simulate_walk(robot, ctrl, NoSaturation(), q0, qd0 * 1.05, SimulationOptions(steps=1, max_step_duration=1.4),
                        AcrobotLinearization(reference.robot))
    assert res.status == "completed"
    lin = AcrobotLinearization(reference.robot)
    err = lambda i: np.linalg.norm(lin.xi(res.q[i], res.qd[i]) - reference.xi(res.t_step[i]))  # noqa: E731
    i_end = int(np.searchsorted(res.t, 0.65))
    assert err(i_end) < 1e-2 * err(0)
    assert res.impacts.t[0] == pytest.approx(reference.period, abs=1e-2)  # e1 ~ 1e-3 shifts the landing


def test_clip_saturation():
    sat = ClipSaturation(10.0)
    np.testing.assert_array_equal(sat.apply(np.array([-30.0, 3.0, 12.0])), [-10.0, 3.0, 10.0])
    with pytest.raises(ValueError):
        ClipSaturation(0.0)


def test_the_saturation_law_is_the_joint_clip_bit_for_bit():
    """motor_clip with the identity motor map (what both engines run) against np.clip, its oracle: equal to the
    bit (the identity map takes the clip alone), infinities and limits included."""
    from walkctl.controllers.saturation import NoSaturation

    rng = np.random.default_rng(5)
    sat = ClipSaturation(np.array([10.0, 40.0, np.inf]), ["a", "b", "c"])
    for tau in [*rng.normal(scale=30.0, size=(200, 3)), np.array([np.inf, -np.inf, 5.0]), np.array([10.0, -40.0, 0.0])]:
        np.testing.assert_array_equal(sat.apply(tau), sat.oracle_apply(tau))
    tau = rng.normal(scale=1e4, size=2)
    np.testing.assert_array_equal(NoSaturation().kernel(2)[1:4], [1.0, np.inf, np.inf])  # joint-wise, no limit
    np.testing.assert_array_equal(ClipSaturation(5.0).apply(tau), np.clip(tau, -5.0, 5.0))
