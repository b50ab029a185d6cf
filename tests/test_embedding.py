"""The generalized Acrobot of a biped with constrained joints (section 3.2) and the 4-link gaits (4.1.2, 4.2.2)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import walkctl
from walkctl.controllers.embedded import ConstrainedJointController
from walkctl.exceptions import TuningError
from walkctl.linearization.acrobot_xi import AcrobotLinearization
from walkctl.linearization.joint_constraints import JointConstraint
from walkctl.robots.postures import symmetric_posture
from walkctl.trajectories.gait import constraint_end_slopes, embed_step

from .conftest import ROOT

GAIT = {"step_length": 0.2, "step_time": 0.5, "constraint_poles": (-20.0, -20.0), "require_clearance": True,
        "constraints": {"stance_knee": {"start": -0.2, "bend": -0.1}, "swing_knee": {"start": 0.2, "bend": 0.3}}}
KneeConstraint = JointConstraint


def _knees(bend=0.0, stance=0.0, swing=0.0, end_bend=None):
    return {"stance_knee": {"start": -bend, "bend": stance},
            "swing_knee": {"start": bend if end_bend is None else end_bend, "bend": swing}}


@pytest.fixture(scope="module")
def gait(four_link):
    return walkctl.make("trajectory", "pseudo_passive", robot=four_link, **GAIT)


def test_knee_constraint_matches_ends_slopes_and_bend_and_contains_4_3():
    k = KneeConstraint.matching(3.3, 2.9, start_value=-0.2, end_value=0.1, start_slope=1.5, end_slope=-2.0, bend=0.3)
    assert k.evaluate(3.3)[:2] == pytest.approx((-0.2, 1.5), abs=1e-12)
    assert k.evaluate(2.9)[:2] == pytest.approx((0.1, -2.0), abs=1e-12)
    hermite = KneeConstraint.matching(3.3, 2.9, start_value=-0.2, end_value=0.1, start_slope=1.5, end_slope=-2.0)
    assert k(3.1) - hermite(3.1) == pytest.approx(0.3, abs=1e-12)
    # (4.3) as printed
    q20, q2T, b, v = 3.3, 2.9, 0.4, 0.05
    printed = lambda q2: 16 * b * (q2 - q20) ** 2 * (q2 - q2T) ** 2 / (q2T - q20) ** 4 + v  # noqa: E731
    k43 = KneeConstraint.printed(q20, q2T, v, b)
    for q2 in np.linspace(q2T, q20, 7):
        assert k43(q2) == pytest.approx(printed(q2), abs=1e-12)
    # derivatives by central differences, and the tangent continuation past the ends
    for q2 in (3.2, 3.05, 2.95, 3.4, 2.7):
        f, df, ddf = k.evaluate(q2)
        h = 1e-5
        assert df == pytest.approx((k(q2 + h) - k(q2 - h)) / (2 * h), abs=1e-7)
        assert ddf == pytest.approx((k(q2 + h) - 2 * f + k(q2 - h)) / h**2, abs=2e-3)


def test_postures_relabel_onto_each_other(four_link):
    for bend, end_bend in ((0.0, None), (0.2, None), (0.5, 0.05)):
        q0, qT = symmetric_posture(four_link, 0.2, start={"stance_knee": -bend,
                                                          "swing_knee": bend if end_bend is None else end_bend})
        qp, _ = four_link.relabel(qT, np.zeros(4))
        assert np.max(np.abs(qp - q0)) < 1e-14
        assert four_link.swing_foot_height(q0) == pytest.approx(0.0, abs=1e-14)
        assert four_link.swing_foot_forward(qT) == pytest.approx(0.2, abs=1e-14)


def test_straight_knees_give_back_the_acrobot(four_link, robot, reference):
    model = embed_step(four_link, 0.25, _knees(), cyclic=False)
    la, lm = AcrobotLinearization(reference.robot), AcrobotLinearization(model)
    for q1, q2, qd1, qd2 in [(-0.1, math.pi + 0.2, 1.0, -0.5), (0.12, math.pi - 0.3, 0.7, -1.2)]:
        a, m = la._xi_alpha_beta(q1, q2, qd1, qd2), lm._xi_alpha_beta(q1, q2, qd1, qd2)
        assert np.allclose(a[1:], m[1:], rtol=1e-12, atol=1e-12)
        assert np.allclose(la.mu_factors([q1, q2]), lm.mu_factors([q1, q2]), rtol=1e-12)
        # gamma agrees up to its constant
        assert (a[0] - m[0]) - (la.p([0.0, math.pi]) - lm.p([0.0, math.pi])) == pytest.approx(0.0, abs=1e-10)
    ref_m = walkctl.make("trajectory", "pseudo_passive", robot=four_link, step_length=0.25, step_time=0.7,
                         constraints=_knees())
    assert ref_m.meta["xi2_0"] == pytest.approx(reference.meta["xi2_0"], rel=1e-10)


@pytest.mark.slow
def test_embedded_xi_obeys_3_48_along_a_constrained_4_link_motion(four_link, gait):
    """Integrate the full 4-link with the knee-constraint controller and check xi' = (xi2/d11, xi3, xi4, w)."""
    model = gait.robot
    ctrl = walkctl.make("controller", "analytical", robot=model, reference=gait)
    full = ConstrainedJointController(four_link, model, ctrl)
    lin = AcrobotLinearization(model)
    x0 = gait.full_state(0.0)
    x0[4:] *= 1.05

    def rhs(t, x):
        return np.concatenate((x[4:], four_link.acceleration(x[:4], x[4:], full.torque(t, x[:4], x[4:]))))

    sol = solve_ivp(rhs, (0.0, 0.3), x0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
    h = 1e-5
    for t in (0.05, 0.15, 0.25):
        x = sol.sol(t)
        assert np.max(np.abs(model.constraint_error(x[:4], x[4:]))) < 1e-9  # the knees stay on phi
        xi = lin.xi(x[:2], x[4:6])
        dxi = (lin.xi(sol.sol(t + h)[:2], sol.sol(t + h)[4:6]) - lin.xi(sol.sol(t - h)[:2], sol.sol(t - h)[4:6])) / (2 * h)
        alpha, beta = lin.alpha_beta(x[:2], x[4:6])
        u = ctrl.torque(t, x[:2], x[4:6])[0]
        d11 = model.mass_matrix(x[:2])[0, 0]
        expected = np.array([xi[1] / d11, xi[2], xi[3], alpha * u + beta])
        assert np.allclose(dxi, expected, rtol=1e-6, atol=1e-6 * np.abs(expected).max())


def test_zero_error_closed_loop_reproduces_the_reference(four_link, gait):
    model = gait.robot
    ctrl = ConstrainedJointController(four_link, model, walkctl.make("controller", "analytical", robot=model,
                                                                      reference=gait))
    x0 = gait.full_state(0.0)
    sol = solve_ivp(lambda t, x: np.concatenate((x[4:], four_link.acceleration(x[:4], x[4:], ctrl.torque(t, x[:4], x[4:])))),
                    (0.0, gait.period), x0, method="DOP853", rtol=1e-11, atol=1e-11)
    assert np.max(np.abs(sol.y[:, -1] - gait.full_state(gait.period))) < 1e-7


@pytest.mark.slow
def test_pseudo_passive_gait_lands_clears_the_ground_and_scuffing_is_rejected(four_link, gait):
    q0, qT = gait.robot.full_postures
    assert np.max(np.abs(gait.full_state(gait.period)[:4] - qT)) < 1e-8
    assert gait.meta["interior_min_foot"] > 0
    assert gait.meta["foot_clearance"] > 0.005 and gait.meta["leg_clearance"] > 0.4
    with pytest.raises(TuningError, match="scuffs"):
        walkctl.make("trajectory", "pseudo_passive", robot=four_link, **{**GAIT, "constraints": _knees(0.2, -0.1, 0.0)})


def test_knee_end_slopes_keep_the_constraints_through_the_impact(four_link):
    """(4.27)-(4.28): any (qd1, qd2)(T) with qd3,4 = f3,4 qd2 maps to qd3,4(0) = b3,4 qd2(0)."""
    _, qT = symmetric_posture(four_link, 0.2, start={"stance_knee": -0.2, "swing_knee": 0.2})
    (b3, b4), (f3, f4) = constraint_end_slopes(four_link, qT)
    rng = np.random.default_rng(3)
    for qd1, qd2 in rng.normal(size=(4, 2)):
        _, qdp = four_link.impact_map(qT, np.array([qd1, qd2, f3 * qd2, f4 * qd2]))
        assert qdp[2] == pytest.approx(b3 * qdp[1], abs=1e-12) and qdp[3] == pytest.approx(b4 * qdp[1], abs=1e-12)


def test_cyclic_knee_slopes_put_the_singular_set_across_every_step(four_link):
    """The finding behind the missing multi-step 4-link gait (docs/four-link.md).

    det(Phi_2) is affine in the knee slopes; with the slopes (4.27)-(4.28) it has one sign at the landing
    posture for every q1 in [-0.8, 0.8] and the other sign at mid-step for every q1, so every step from
    mid-step to landing crosses alpha = 0.
    """
    model = embed_step(four_link, 0.2, _knees(0.2), cyclic=True)
    lin = AcrobotLinearization(model)
    q0, qT = model.full_postures
    q1s = np.linspace(-0.8, 0.8, 17)
    end = [lin.singularity_measure([q1, qT[1]]) for q1 in q1s]
    mid = [lin.singularity_measure([q1, 0.5 * (q0[1] + qT[1])]) for q1 in q1s]
    assert min(end) > 0 and max(mid) < 0


@pytest.mark.slow
def test_four_link_pseudo_passive_walk_settles_on_its_own_periodic_walk(tmp_path):
    """Analytical law (Theta = 20) through the embedding: 12 steps, post-impact error converging."""
    from walkctl.experiment import build, walk
    from walkctl.io.experiment import load_experiment

    loaded = load_experiment({"robot": "four_link", "trajectory": "four_link_pseudo_passive",
                              "controller": {"kind": "analytical", "theta": 20}, "saturation": "none",
                              "simulation": {"steps": 12, "max_step_time": 1.5, "initial_error": {"velocity": 0.05}}},
                             source=ROOT / "experiments" / "x.yaml")
    built = build(loaded)
    res = walk(loaded, built)
    assert res.success and res.steps_completed == 12
    lin = AcrobotLinearization(built.reference.robot)
    err = [np.linalg.norm(lin.xi(q, qd) - built.reference.xi(0.0)) for q, qd in zip(res.impacts.q_plus,
                                                                                    res.impacts.qd_plus)]
    assert abs(err[-1] - err[-2]) < 1e-3 * err[-1] and abs(err[-1] - err[-2]) < abs(err[1] - err[0])
    durations = np.diff(res.impacts.t)
    assert abs(durations[-1] - durations[-2]) < 1e-4


@pytest.mark.slow
def test_five_link_walks_20_steps_to_a_stable_fixed_point_with_a_torque_peak_after_each_impact():
    """RABBIT through the embedding (knees and torso constrained): docs/four-link.md, "The 5-link"."""
    from walkctl.experiment import build, poincare_analysis, walk
    from walkctl.io.experiment import load_experiment

    loaded = load_experiment(ROOT / "experiments" / "five_link_pseudo_passive.yaml")
    built = build(loaded)
    res = walk(loaded, built)
    assert res.status == "completed" and res.steps_completed == 20, res.message
    fixed = poincare_analysis(loaded, built, workers=2)[0]
    assert fixed.converged and fixed.residual < 1e-9, fixed.message
    assert fixed.stable and fixed.spectral_radius == pytest.approx(0.194, abs=5e-3)
    # the impact breaks the zero-slope constraints: kN m at the hip just after it, little once settled
    early, late = res.t_step < 0.02, res.t_step > 0.15
    assert np.abs(res.tau[early, 0]).max() > 5e3 and np.abs(res.tau[late]).max() < 200


@pytest.mark.parametrize("stance_bend,crosses", [(-0.1, False), (0.0, False), (0.1, True), (0.2, True)])
def test_a_stretching_stance_knee_puts_the_singular_set_across_the_4_link_step(stance_bend, crosses):
    """docs/four-link.md: along the path between the end postures det(Phi_2) of the embedded Acrobot keeps its
    sign when the stance knee bends further at mid-step, and changes it early in the step when it stretches
    (the thesis's +0.1, +0.2), where the pseudo-passive tuning then finds no landing root."""
    import warnings

    from walkctl.experiment.build import build_robot
    from walkctl.io.experiment import load_experiment
    from walkctl.trajectories.tuning import StepGeometry, embed_step

    from .conftest import ROOT

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        loaded = load_experiment(ROOT / "experiments" / "four_link_pseudo_passive.yaml")
    cfg = loaded.config.trajectory
    cons = {k: v.model_copy(update={"bend": stance_bend}) if k == "stance_knee" else v
            for k, v in cfg.constraints.items()}
    model = embed_step(build_robot(loaded), cfg.step_length, cons, cyclic=False,
                       constraint_poles=cfg.constraint_poles)
    geo = StepGeometry(model, cfg.step_length, cfg.step_time)
    q0, qT = geo.postures
    dets = np.array([geo.lin.singularity_measure(q0 + s * (qT - q0)) for s in np.linspace(0, 1, 21)])
    assert dets[0] < 0 and dets[-1] < 0
    assert bool(np.any(dets > 0)) is crosses
