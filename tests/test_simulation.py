"""Hybrid simulation: guards, impacts, falls and partial results."""

from __future__ import annotations

import numpy as np
import pytest


from walkctl.controllers.analytical import AnalyticalController
from walkctl.controllers.passive import PassiveController
from walkctl.controllers.saturation import ClipSaturation, NoSaturation
from walkctl.linearization import AcrobotLinearization
from walkctl.simulation import SimulationOptions, SwingFootImpact, simulate_walk

THESIS_GAINS = (-9.0, -6.0, -12.0, -8.0)  # the example of section 5.3


@pytest.fixture(scope="module")
def walk(robot, reference):
    ctrl = AnalyticalController(robot, reference, gains=THESIS_GAINS, theta=10.0)
    q0, qd0 = reference.initial_state()
    return simulate_walk(robot, ctrl, NoSaturation(), q0, qd0 * 1.05, SimulationOptions(steps=3, max_step_duration=1.4),
                         AcrobotLinearization(robot))


def test_mid_step_ground_crossing_is_not_an_impact(robot, walk):
    """NOTES item 12: the straight swing leg passes the ground at mid-step."""
    heights = np.array([robot.swing_foot_height(q) for q in walk.q[walk.step == 0]])
    assert heights.min() < 0  # it does pass through the ground
    assert len(walk.impacts) == 3
    for qm in walk.impacts.q_minus:
        assert robot.swing_foot_forward(qm) > 0.2


def test_impacts_are_located_on_the_guard(robot, walk):
    for qm in walk.impacts.q_minus:
        assert abs(robot.swing_foot_height(qm)) < 1e-10
    for qm, qdm, qp, qdp in zip(walk.impacts.q_minus, walk.impacts.qd_minus, walk.impacts.q_plus,
                                walk.impacts.qd_plus):
        q_new, qd_new = robot.impact_map(qm, qdm)
        np.testing.assert_allclose(qp, q_new)
        np.testing.assert_allclose(qdp, qd_new)


def test_samples_are_consistent(walk):
    assert walk.status == "completed" and walk.success
    assert np.all(np.diff(walk.t) >= 0)
    assert set(np.unique(walk.step)) == {0, 1, 2}
    np.testing.assert_allclose(walk.tau, walk.tau_requested)  # no saturation
    # the controller clock restarts at every impact
    for k in range(1, 3):
        assert walk.t_step[walk.step == k][0] == 0.0


def test_saturation_records_requested_and_applied(robot, reference):
    ctrl = AnalyticalController(robot, reference, gains=THESIS_GAINS, theta=10.0)
    q0, qd0 = reference.initial_state()
    res = simulate_walk(robot, ctrl, ClipSaturation(5.0), q0, qd0 * 1.05, SimulationOptions(steps=2, max_step_duration=1.4),
                        AcrobotLinearization(robot))
    assert np.abs(res.tau).max() <= 5.0 + 1e-12
    assert np.abs(res.tau_requested).max() > 5.0


def test_fall_keeps_partial_results(robot, reference):
    q0, qd0 = reference.initial_state()
    res = simulate_walk(robot, PassiveController(robot), NoSaturation(), q0, 0.2 * qd0,
                        SimulationOptions(steps=5, max_step_duration=3.0))
    assert res.status == "fell" and not res.success
    assert "hip below" in res.message
    assert len(res.t) > 10 and res.t[-1] > 0.1
    assert robot.hip_height(res.q[-1]) == pytest.approx(0.5, abs=1e-6)


def test_no_impact_within_time_limit(robot, reference):
    q0, qd0 = reference.initial_state()
    res = simulate_walk(robot, PassiveController(robot), NoSaturation(), q0, 0.2 * qd0,
                        SimulationOptions(steps=5, max_step_duration=0.05))
    assert res.status == "no_impact" and len(res.impacts) == 0
    assert res.t[-1] == pytest.approx(0.05)


def test_guard_is_a_frozen_dataclass(robot):
    g = SwingFootImpact(robot, 0.02)
    assert g.terminal and g.direction == -1.0
    with pytest.raises(AttributeError):
        g.min_forward = 0.5  # type: ignore[misc]
