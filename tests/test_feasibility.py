"""The feasibility verdict (walkctl.analysis.feasibility): could a robot do this walk?

Each condition is checked against an independent computation on the same samples (the per-step hypothesis
metrics of section 2.2, the robot's own forward kinematics), and ``simulation.stop_on`` against the walk it
stops: the same walk up to its first violation, sample for sample.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from walkctl.analysis import feasibility as feas
from walkctl.analysis.hypotheses import hypothesis_report
from walkctl.exceptions import ConfigError
from walkctl.experiment import walk
from walkctl.io.experiment import load_experiment

from .conftest import ROOT, built_experiment


def _walk(name: str, *overrides: str, steps: int = 3):
    loaded, built = built_experiment(name, *overrides)
    res = walk(loaded, built, steps=steps)
    return loaded, built, res


def test_the_unsaturated_acrobot_breaks_its_torque_limit_at_t0_and_slips():
    loaded, built, res = _walk("acrobot_multi_step", "saturation=none")
    v = feas.judge(built.plant, res, built.reference.period, loaded.config.feasibility)
    assert not v.feasible and v.first is not None
    first = v.first
    # the initial error's torque, at the first sample, against the table's 39 N m
    assert (first.condition, first.joint, first.step, first.sample) == ("torque", "hip", 0, 0)
    assert first.value == pytest.approx(float(np.abs(res.tau[0]).max()), rel=1e-15)
    assert first.limit == 39.0 and v.limits["torque_limit"] == [39.0]
    # the friction ratio: the per-step hypothesis metric of the same samples, its worst over the walk
    ratio = float(np.nanmax(hypothesis_report(built.plant, res)["max_friction_ratio"]))
    assert v.peaks["friction_ratio"] == pytest.approx(ratio, rel=1e-12)
    assert ratio > 0.6 and "friction" in {x.condition for x in v.violations}
    assert not v.clearance_judged and "foot scuffing not judged" not in v.verdict()  # infeasible: no such note


def test_clipped_at_the_actuator_it_is_feasible_on_both_engines():
    for engine in ("scipy", "compiled"):
        loaded, built, res = _walk("acrobot_multi_step", f"simulation.engine={engine}", steps=2)
        assert loaded.config.saturation.kind == "actuator" and res.info["engine"] == engine
        assert float(np.abs(res.tau).max()) == pytest.approx(39.0, rel=1e-12)  # the clip is at the table's limit
        v = feas.judge(built.plant, res, built.reference.period, loaded.config.feasibility)
        assert v.feasible and v.verdict() == "feasible (foot scuffing not judged)", v.verdict()
        assert v.peaks["requested_torque"] > 90  # what the law asked for, recorded beside it
        share = feas.saturated_fraction(built.plant, res)
        assert share[0] > 0 and share[1] == 0  # clipped only at the start of the first step


def test_stop_on_keeps_the_walk_up_to_its_first_violation():
    loaded, built, full = _walk("acrobot_multi_step", "robot.actuators.rate_limit=1.2")
    v = feas.judge(built.plant, full, built.reference.period, loaded.config.feasibility, ("rate",))
    first = v.first
    assert first is not None and first.condition == "rate" and first.sample > 0
    assert abs(full.qd[first.sample, 1]) > 1.2 >= np.abs(full.qd[:first.sample, 1]).max()
    stopped = feas.stopped(full, v)
    assert stopped.status == "infeasible" and "rate hip" in stopped.message
    n = first.sample + 1
    np.testing.assert_array_equal(stopped.t, full.t[:n])
    np.testing.assert_array_equal(stopped.q, full.q[:n])
    assert len(stopped.impacts) == int(full.step[first.sample])
    np.testing.assert_array_equal(stopped.x_final, np.concatenate((full.q[n - 1], full.qd[n - 1])))
    # the same through the experiment's simulation.stop_on
    loaded2, built2 = built_experiment("acrobot_multi_step", "robot.actuators.rate_limit=1.2",
                                       "simulation.stop_on=[rate]")
    again = walk(loaded2, built2, steps=3)
    assert again.status == "infeasible" and len(again.t) == n


def test_an_impact_violation_stops_before_that_impact():
    # no initial error: the stance foot's |T|/N stays below 0.07 over the steps, the impact impulse's is 0.42
    overrides = ("simulation.initial_error.velocity=0.0", "robot.friction=0.3")
    loaded, built, full = _walk("acrobot_multi_step", *overrides)
    v = feas.judge(built.plant, full, built.reference.period, loaded.config.feasibility, ("friction",))
    first = v.first
    assert first is not None and (first.condition, first.impact, first.joint) == ("friction", 0, "landing foot")
    assert first.value > 0.3 and first.time == pytest.approx(float(full.impacts.t[0]), abs=0)
    stopped = feas.stopped(full, v)
    assert len(stopped.impacts) == 0 and set(np.unique(stopped.step)) == {0}  # the step up to the impact only
    assert stopped.t[-1] == pytest.approx(full.impacts.t[0], abs=1e-12)  # the state at the impact, not after
    # a violation at the next step's first sample shares the impact's time, and comes after the impact's
    tk = float(full.impacts.t[0])
    after = feas.Violation("torque", 1, tk, 0.0, 50.0, 39.0, "N m", "hip", sample=int(np.argmax(full.step == 1)))
    both = feas.Feasibility(("torque", "friction"), (after, first), False)
    assert both.first is first and feas.stopped(full, both).steps_completed == 0


def test_the_clearance_is_judged_where_the_swing_leg_has_a_knee():
    loaded, built, res = _walk("acrobot_multi_step", "feasibility.clearance=judged")
    v = feas.judge(built.plant, res, built.reference.period, loaded.config.feasibility)
    # the straight leg dips 1.2 mm into the ground at mid-step (docs/thesis-corrections.md item 12)
    assert v.first is not None and v.first.condition == "clearance" and -2e-3 < v.first.value < 0
    q = res.q[v.first.sample]
    assert v.first.value == pytest.approx(built.plant.swing_foot_height(q), rel=1e-12)
    lo, hi = loaded.config.feasibility.clearance_window
    assert lo * built.reference.period < v.first.t_step < hi * built.reference.period
    import yaml

    from walkctl.robots.biped_table import BipedTopology, PlanarBipedConfig

    table = yaml.safe_load((ROOT / "configs" / "robots" / "four_link.yaml").read_text(encoding="utf-8"))

    class FourLink:  # the table's topology is all the rule reads
        topology = BipedTopology.from_config(PlanarBipedConfig(**table))

    assert feas.swing_leg_shortens(FourLink()) and not feas.swing_leg_shortens(built.plant)


def test_no_judgement_when_switched_off():
    loaded, built, res = _walk("acrobot_multi_step", "saturation=none", "feasibility.check=false", steps=1)
    v = feas.judge(built.plant, res, built.reference.period, loaded.config.feasibility)
    assert not v.checked and not v.feasible and "not judged" in v.verdict()


def test_the_verdict_round_trips_through_its_dict():
    loaded, built, res = _walk("acrobot_multi_step", "saturation=none", steps=1)
    v = feas.judge(built.plant, res, built.reference.period, loaded.config.feasibility)
    back = feas.from_dict(v.as_dict())
    assert back is not None and back.verdict() == v.verdict() and back.violations == v.violations
    assert feas.from_dict({}) is None


def test_every_shipped_table_states_its_limits_and_their_source():
    import yaml

    for path in sorted((ROOT / "configs" / "robots").glob("*.yaml")):
        table = yaml.safe_load(path.read_text(encoding="utf-8"))
        act = table.get("actuators") or {}
        assert act.get("torque_limit") and act.get("rate_limit") and len(act.get("source", "")) > 20, path.name
        assert 0 < table.get("friction", 0) < 1.5, path.name


def test_a_limit_for_a_joint_no_motor_drives_is_refused():
    with pytest.raises(ConfigError, match="actuators.torque_limit names pivot"):
        load_experiment(ROOT / "experiments" / "acrobot_multi_step.yaml",
                        ["robot.actuators.torque_limit={pivot: 5.0}"])
    exp = load_experiment(ROOT / "experiments" / "acrobot_multi_step.yaml",
                          ["robot.actuators.torque_limit={hip: 5.0}"])
    assert exp.config.robot.actuators.torque_limit == {"hip": 5.0}


def test_a_deprecated_check_hypotheses_is_stop_on_the_hypotheses():
    with pytest.warns(FutureWarning, match="stop_on"):  # shown to users of the command line, as it should

        exp = load_experiment(ROOT / "experiments" / "acrobot_multi_step.yaml", ["simulation.check_hypotheses=true"])
    assert exp.config.simulation.stop_on == ("friction", "liftoff", "range")


def test_the_limits_of_a_table_and_of_a_robot_without_one():
    loaded, built = built_experiment("acrobot_multi_step")
    torque, rate = feas.actuator_limits(built.plant)
    assert torque.tolist() == [39.0] and rate.tolist() == [17.9]  # the hip motor, configs/robots/acrobot.yaml

    class NoTable:  # a robot plugin that states no limits (the Robot protocol does not require them)
        n_inputs, n_dof, actuated = 1, 2, (1,)

    torque, rate = feas.actuator_limits(NoTable())
    assert torque.tolist() == [math.inf] and rate.tolist() == [math.inf]
    rows, names = feas.motor_map(NoTable())
    assert rows.tolist() == [[0.0, 1.0]] and names == ("q2",)


def test_rabbits_hip_motors_sit_between_the_torso_and_the_femurs():
    """The motors' torques by virtual work: u . (M qd) = tau . qd for any torques and rates; the swing hip motor
    turns q2 - q5, so its torque is tau_hip and the stance hip motor's tau_torso + tau_hip."""
    import yaml

    from walkctl.robots.biped_table import PlanarBipedConfig
    from walkctl.robots.planar_biped import PlanarBiped

    table = yaml.safe_load((ROOT / "configs" / "robots" / "five_link.yaml").read_text(encoding="utf-8"))
    rabbit = PlanarBiped(PlanarBipedConfig(**table))
    rng = np.random.default_rng(3)
    tau, qd = rng.normal(size=(7, 4)), rng.normal(size=(7, 5))
    u = feas.motor_torques(rabbit, tau)
    rows, names = feas.motor_map(rabbit)
    np.testing.assert_allclose(np.sum(u * (qd @ rows.T), axis=1), np.sum(tau * qd[:, 1:], axis=1), rtol=1e-12)
    hip, torso = names.index("swing_hip"), names.index("stance_hip")
    np.testing.assert_allclose(u[:, hip], tau[:, 0], rtol=1e-12)  # the actuated joints: hip, knees, torso
    np.testing.assert_allclose(u[:, torso], tau[:, 3] + tau[:, 0], rtol=1e-12)
    # saturation: actuator clips the motors, not the joints
    from walkctl.controllers.saturation import ActuatorSaturation, ActuatorSaturationConfig, MotorSaturation

    sat = ActuatorSaturation.from_config(ActuatorSaturationConfig(), biped=rabbit)
    assert isinstance(sat, MotorSaturation) and callable(getattr(sat, "kernel", None))  # both engines
    big = np.array([150.0, 20.0, -30.0, -80.0])  # hip, stance knee, swing knee, torso [N m]
    # the law both engines run against its numpy oracle: the motor map's entries are 0 and +-1, exact in both
    np.testing.assert_array_equal(sat.apply(big), sat.oracle_apply(big))
    for request in rng.normal(scale=150.0, size=(50, 4)):
        np.testing.assert_allclose(sat.apply(request), sat.oracle_apply(request), rtol=1e-14, atol=1e-12)
    clipped = feas.motor_torques(rabbit, sat.apply(big))
    assert np.abs(clipped).max() == pytest.approx(100.0) and np.all(np.abs(clipped) <= 100.0 + 1e-9)
    small = np.array([30.0, 20.0, -30.0, -40.0])
    np.testing.assert_allclose(sat.apply(small), small, rtol=1e-15)
