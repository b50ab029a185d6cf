"""Hybrid simulation: guards, impacts, falls and partial results."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from walkctl.controllers.passive import PassiveController
from walkctl.controllers.saturation import ClipSaturation, NoSaturation
from walkctl.linearization import AcrobotLinearization
from walkctl.simulation import SimulationOptions, SwingFootImpact, simulate_walk

from .conftest import make_controller

THESIS_GAINS = (-9.0, -6.0, -12.0, -8.0)  # the example of section 5.3


@pytest.fixture(scope="module")
def walk(robot, reference):
    ctrl = make_controller(reference, gains=THESIS_GAINS, theta=10.0)
    q0, qd0 = reference.initial_state()
    return simulate_walk(robot, ctrl, NoSaturation(), q0, qd0 * 1.05, SimulationOptions(steps=3, max_step_duration=1.4),
                         AcrobotLinearization(reference.robot))


def test_mid_step_ground_crossing_is_not_an_impact(robot, walk):
    """docs/thesis-corrections.md item 12: the straight swing leg passes the ground at mid-step."""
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
    ctrl = make_controller(reference, gains=THESIS_GAINS, theta=10.0)
    q0, qd0 = reference.initial_state()
    res = simulate_walk(robot, ctrl, ClipSaturation(5.0), q0, qd0 * 1.05, SimulationOptions(steps=2, max_step_duration=1.4),
                        AcrobotLinearization(reference.robot))
    assert np.abs(res.tau).max() <= 5.0 + 1e-12
    assert np.abs(res.tau_requested).max() > 5.0


def test_fall_keeps_partial_results(robot, reference):
    q0, qd0 = reference.initial_state()
    res = simulate_walk(robot, PassiveController(robot.n_inputs), NoSaturation(), q0, 0.2 * qd0,
                        SimulationOptions(steps=5, max_step_duration=3.0))
    assert res.status == "fell" and not res.success
    assert "hip below" in res.message
    assert len(res.t) > 10 and res.t[-1] > 0.1
    assert robot.hip_height(res.q[-1]) == pytest.approx(0.5, abs=1e-6)


def test_no_impact_within_time_limit(robot, reference):
    q0, qd0 = reference.initial_state()
    res = simulate_walk(robot, PassiveController(robot.n_inputs), NoSaturation(), q0, 0.2 * qd0,
                        SimulationOptions(steps=5, max_step_duration=0.05))
    assert res.status == "no_impact" and len(res.impacts) == 0
    assert res.t[-1] == pytest.approx(0.05)


def test_guard_is_a_frozen_dataclass(robot):
    g = SwingFootImpact(robot, 0.02)
    assert g.terminal and g.direction == -1.0
    with pytest.raises(AttributeError):
        g.min_forward = 0.5  # type: ignore[misc]


def test_push_changes_angular_momentum_by_the_impulse_moment(robot, rng):
    from walkctl.simulation import PushEvent

    for _ in range(5):
        q = np.array([rng.uniform(-0.3, 0.3), np.pi + rng.uniform(-0.5, 0.5)])
        qd = rng.uniform(-1, 1, size=2)
        impulse = rng.uniform(-3, 3, size=2)
        x_new = PushEvent(0, 0.1, tuple(impulse)).apply(robot, np.concatenate((q, qd)))
        before = robot.tree.angular_momentum(q, qd, about=np.zeros(2))
        after = robot.tree.angular_momentum(q, x_new[2:], about=np.zeros(2))
        hip = robot.joint_positions(q)[1]
        assert after - before == pytest.approx(hip[0] * impulse[1] - hip[1] * impulse[0], rel=1e-10, abs=1e-12)
        np.testing.assert_array_equal(x_new[:2], q)  # positions do not jump


def test_push_is_applied_during_its_step(robot, reference):
    from walkctl.simulation import PushEvent

    ctrl = make_controller(reference, gains=THESIS_GAINS, theta=10.0)
    q0, qd0 = reference.initial_state()
    opts = SimulationOptions(steps=2, max_step_duration=1.4)
    calm = simulate_walk(robot, ctrl, NoSaturation(), q0, qd0, opts)
    pushed = simulate_walk(robot, ctrl, NoSaturation(), q0, qd0, opts, pushes=(PushEvent(1, 0.3, (0.2, 0.0)),))
    assert pushed.success, pushed.message
    assert calm.impacts.t[0] == pytest.approx(pushed.impacts.t[0], abs=1e-12)  # step 0 untouched
    assert abs(calm.impacts.t[1] - pushed.impacts.t[1]) > 1e-4


def test_model_mismatch_builds_a_different_plant():
    from walkctl.experiment import build
    from walkctl.io.experiment import load_experiment

    from .conftest import ROOT

    loaded = load_experiment(ROOT / "experiments" / "acrobot_multi_step.yaml",
                             ["plant.segments.stance_leg.mass=5.5"])
    built = build(loaded)
    # the swing leg mirrors the stance leg, so both legs of the plant change
    assert [s.mass for s in built.plant.topology.segments] == [5.5, 5.5]
    assert [s.mass for s in built.robot.topology.segments] == [5.0, 5.0]
    assert built.controller.robot is built.model and built.model.robot is built.robot


def test_the_controller_clock_stops_at_clock_end(robot, reference):
    """``simulation.reference_end: hold``: past T the controller sees t = T (the state still moves)."""
    from walkctl.simulation.engines.scipy import ClosedLoop

    ctrl = make_controller(reference, gains=THESIS_GAINS, theta=10.0)
    T = reference.period
    held = ClosedLoop(robot, ctrl, NoSaturation(), clock_end=T)
    free = ClosedLoop(robot, ctrl, NoSaturation())
    q, qd = reference.initial_state()
    x = np.concatenate((q, qd * 1.02))
    for t in (1.05 * T, 1.3 * T):
        np.testing.assert_array_equal(held.torques(t, x)[0], free.torques(T, x)[0])
        assert not np.allclose(free.torques(t, x)[0], free.torques(T, x)[0])
    np.testing.assert_array_equal(held.torques(0.5 * T, x)[0], free.torques(0.5 * T, x)[0])


# ------------------------------------------------------------------ engine auto's choice (issue 21)
@functools.lru_cache(maxsize=1)
def _multi_step():
    from .conftest import built_experiment

    return built_experiment("acrobot_multi_step")


def _auto_walk(monkeypatch, cached, steps=2, planned=0.0, compile_seconds=None):
    import dataclasses

    import walkctl.simulation.driver as driver
    import walkctl.simulation.engines.compiled as compiled
    from walkctl.experiment.run import initial_state, simulation_options, start_time

    monkeypatch.setattr(compiled, "engine_is_cached", lambda: cached)
    if compile_seconds is not None:
        monkeypatch.setattr(driver, "COMPILE_SECONDS", compile_seconds)
    loaded, built = _multi_step()
    opts = dataclasses.replace(simulation_options(loaded, built, steps), engine="auto", planned_steps=planned)
    q0, qd0 = initial_state(loaded, built)
    return simulate_walk(built.plant, built.controller, built.saturation, q0, qd0, opts, built.linearization,
                         t_start=start_time(loaded, built.reference))


def _scipy_walk(steps):
    import dataclasses

    from walkctl.experiment.run import initial_state, simulation_options, start_time

    loaded, built = _multi_step()
    opts = dataclasses.replace(simulation_options(loaded, built, steps), engine="scipy")
    q0, qd0 = initial_state(loaded, built)
    return simulate_walk(built.plant, built.controller, built.saturation, q0, qd0, opts, built.linearization,
                         t_start=start_time(loaded, built.reference))


def _same_walk(a, b):
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.impacts.t, b.impacts.t)
    assert (a.status, a.nfev) == (b.status, b.nfev)


def test_auto_runs_a_short_walk_on_scipy_while_the_engine_is_not_compiled(monkeypatch):
    """Not in the cache: one step takes well under a second on the scipy engine, against COMPILE_SECONDS; the
    probe step is then the whole walk, the scipy engine's exactly, and the choice is recorded."""
    res = _auto_walk(monkeypatch, cached=False, steps=1)
    assert res.info["engine"] == "scipy" and res.success and res.steps_completed == 1
    choice = res.info["engine_choice"]
    assert choice.startswith("auto: scipy") and "1 steps take about" in choice and "walkctl precompile" in choice
    ref = _scipy_walk(1)
    _same_walk(res, ref)
    assert "engine_choice" not in ref.info  # an engine asked for by name


@pytest.mark.slow
def test_auto_compiles_when_the_walk_would_take_longer_on_scipy(monkeypatch):
    """A longer walk on scipy walks its probe step again: the scipy engine's result exactly.  A study of many
    walks (planned_steps = inf) compiles without a probe; a walk whose estimate exceeds the compile time compiles
    after its probe step; with the engine in the cache, auto says so."""
    _same_walk(_auto_walk(monkeypatch, cached=False, steps=2), _scipy_walk(2))
    res = _auto_walk(monkeypatch, cached=False, planned=float("inf"))
    assert res.info["engine"] == "compiled" and "a study of many walks" in res.info["engine_choice"]
    res = _auto_walk(monkeypatch, cached=False, compile_seconds=1e-3)
    assert res.info["engine"] == "compiled" and "would take about" in res.info["engine_choice"]
    res = _auto_walk(monkeypatch, cached=True)
    assert res.info["engine"] == "compiled" and "cache" in res.info["engine_choice"]
