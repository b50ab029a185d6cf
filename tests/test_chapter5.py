"""Chapter 5 designs: mu derivatives, LMI, Theorems 5.3.1-5.6.1, the analytic hybrid test of 7.2."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import walkctl
from walkctl.analysis.hybrid_stability import analytic_stability
from walkctl.analysis.poincare import Evaluator, ReturnMap, TimeSection, find_fixed_point
from walkctl.controllers.error_dynamics import B, error_matrix, mu_summary
from walkctl.controllers.extended_analytical import transformation_at
from walkctl.controllers.lmi import lyapunov_margins, polytope_vertices, solve_lmi
from walkctl.controllers.saturation import NoSaturation
from walkctl.exceptions import DesignError
from walkctl.linearization import AcrobotLinearization
from walkctl.simulation import SimulationOptions, simulate_walk

#: cases of parametrized tests that take more than 2 s (measured; marked slow by tests/conftest.py, deselected by
#: the README's `python -m pytest`, run by `.ci/run`)
SLOW_CASES = frozenset({
    'test_every_controller_tracks_both_references_and_is_stable[pseudo_passive-lmi]',
    'test_jets_of_a_whole_time_grid_equal_the_jets_of_each_time[five_link]',
    'test_jets_of_a_whole_time_grid_equal_the_jets_of_each_time[four_link]',
})


CONTROLLERS = ["analytical", "lmi", "extended_analytical", "approximate_analytical", "tilde_analytical"]
REFERENCES = ["pseudo_passive", "multi_step"]


@pytest.fixture(scope="module")
def refs(robot):
    return {k: walkctl.make("trajectory", k, robot=robot) for k in REFERENCES}


@pytest.mark.parametrize("kind", REFERENCES)
def test_mu_derivatives_match_finite_differences_one_order_lower(refs, kind):
    ref = refs[kind]
    t = np.linspace(0.05, ref.period - 0.05, 7)
    h = 1e-4
    d = ref.mu_derivatives(t, 4)
    fd = (ref.mu_derivatives(t + h, 4)[..., :-1] - ref.mu_derivatives(t - h, 4)[..., :-1]) / (2 * h)
    scale = np.abs(d[..., 1:]).max(axis=(0, 1))
    np.testing.assert_array_less(np.abs(fd - d[..., 1:]).max(axis=(0, 1)), 1e-5 * scale + 1e-9)
    np.testing.assert_allclose(d[..., 0], ref.mu(t), atol=1e-11)


@pytest.mark.parametrize("robot_name", ["acrobot", "four_link", "five_link"])
def test_jets_of_a_whole_time_grid_equal_the_jets_of_each_time(robot_name):
    """mu_derivatives takes the jets of every grid time in one pass (arrays of coefficients); each equals the
    jet of its own time, constrained joints (the 4-link's knees, RABBIT's torso) included."""
    from walkctl.experiment import build
    from walkctl.io.experiment import load_experiment
    from walkctl.trajectories.derivatives import mu_derivatives, mu_jets

    from .conftest import ROOT

    gait = {"acrobot": "multi_step", "four_link": "four_link_pseudo_passive",
            "five_link": "five_link_pseudo_passive"}[robot_name]
    loaded = load_experiment({"robot": robot_name, "trajectory": gait, "controller": "passive"},
                             source=ROOT / "experiments" / "x.yaml")
    ref = build(loaded).reference
    t = np.linspace(0.0, 1.2 * ref.period, 13)  # past T too: the constraints' tangent continuation
    grid = mu_derivatives(ref, t, 4)
    each = np.array([[j.derivatives() for j in mu_jets(ref, float(ti), 4)] for ti in t])
    np.testing.assert_allclose(grid, each, rtol=1e-11, atol=1e-11 * np.abs(each).max())


@pytest.mark.parametrize("kind", REFERENCES)
def test_controllability_along_the_reference(refs, kind):
    s = mu_summary(refs[kind])
    assert s.min_controllability > 0.1  # (5.15) mu1 mu3 + mu2 stays away from zero


def test_lmi_solution_satisfies_its_inequalities_when_rechecked(refs):
    vertices = polytope_vertices(refs["multi_step"], "box")
    design = solve_lmi(vertices, decay=1.0, margin=1e-3)
    margins = lyapunov_margins(design.Q, design.gain[None, :] @ design.Q, vertices, 1.0)
    assert margins.max() <= -1e-3 + 1e-8
    assert np.linalg.eigvalsh(design.Q).min() > 0
    # and the closed loop is Hurwitz at every vertex
    for mu in vertices:
        assert np.linalg.eigvals(error_matrix(mu) + B @ design.gain[None, :]).real.max() < 0


def test_prism_is_tighter_than_box(refs):
    ref = refs["multi_step"]
    box = polytope_vertices(ref, "box")
    prism = polytope_vertices(ref, "prism")
    from scipy.spatial import ConvexHull

    assert ConvexHull(prism).volume < 0.5 * ConvexHull(box).volume
    samples = ref.mu(np.linspace(0, ref.period, 201))
    hull = ConvexHull(prism)
    assert np.all(hull.equations[:, :3] @ samples.T + hull.equations[:, 3:4] <= 1e-9)


def test_infeasible_lmi_names_the_condition(refs):
    with pytest.raises(DesignError, match="infeasible.*decay rate"):
        solve_lmi(polytope_vertices(refs["multi_step"], "box"), decay=50.0)


def test_extended_transformation_gives_constant_closed_loop(robot, refs):
    ctrl = walkctl.make("controller", "extended_analytical", robot=refs["multi_step"].robot, reference=refs["multi_step"])
    companion = np.diag(np.ones(3), 1)
    companion[3] = ctrl.K
    for t in (0.05, 0.3, 0.65):
        X, Kt, L, Xdot = transformation_at(refs["multi_step"], t)
        K_hat = (ctrl.K @ X - Kt) / L
        A_cl = error_matrix(refs["multi_step"].mu(t)) + B @ K_hat[None, :]
        transformed = Xdot @ np.linalg.inv(X) + X @ A_cl @ np.linalg.inv(X)
        np.testing.assert_allclose(transformed, companion, atol=1e-6 * np.abs(companion).max())
        np.testing.assert_allclose(ctrl.gain(t), K_hat, rtol=1e-5, atol=1e-6 * np.abs(K_hat).max())


@pytest.mark.slow
def test_approximate_analytical_eta_chain(robot, refs):
    """(5.41): eta5' = eta6 + o(e) with a quadratic residual; eta6' = eta7, eta7' = eta8, eta8' = mu."""
    ref = refs["multi_step"]
    ctrl = walkctl.make("controller", "approximate_analytical", robot=ref.robot, reference=ref)
    q0, qd0 = ref.initial_state()
    residual_first = []
    for scale in (0.02, 0.01):
        def rhs(t, x):
            return np.concatenate((x[2:], robot.acceleration(x[:2], x[2:], ctrl.torque(t, x[:2], x[2:]))))

        sol = solve_ivp(rhs, (0, 0.4), np.concatenate((q0, qd0 * (1 + scale))), method="DOP853", rtol=1e-12,
                        atol=1e-12, dense_output=True)
        h, worst = 1e-5, np.zeros(4)

        def eta(tt):
            x = sol.sol(tt)
            return ctrl.coordinates(tt, x[:2], x[2:], ctrl.torque(tt, x[:2], x[2:])[0])

        for t in np.linspace(0.05, 0.35, 5):
            (ep, _), (em, _), (e0, mu0) = eta(t + h), eta(t - h), eta(t)
            worst = np.maximum(worst, np.abs((ep - em) / (2 * h) - np.array([e0[1], e0[2], e0[3], mu0])))
        residual_first.append(worst[0])
        assert worst[1] < 1e-6 and worst[2] < 1e-5 and worst[3] < 1e-3
    assert residual_first[1] < 0.35 * residual_first[0]  # quadratic: halving e quarters it


def test_tilde_error_dynamics(robot, refs):
    """(5.57)-(5.58): e~1' = mu~1 e~1 + e2 + o(e) along closed-loop trajectories; the residual is quadratic."""
    ref = refs["multi_step"]
    ctrl = walkctl.make("controller", "tilde_analytical", robot=ref.robot, reference=ref)
    lin = AcrobotLinearization(ref.robot)
    from scipy.interpolate import CubicSpline

    from walkctl.controllers.tilde_analytical import tilde_tables

    t_grid, table = tilde_tables(ref, 801)
    spline = CubicSpline(t_grid, table)
    q0, qd0 = ref.initial_state()

    def rhs(t, x):
        return np.concatenate((x[2:], robot.acceleration(x[:2], x[2:], ctrl.torque(t, x[:2], x[2:]))))

    residuals = []
    for scale in (2e-3, 1e-3):
        sol = solve_ivp(rhs, (0, 0.4), np.concatenate((q0, qd0 * (1 + scale))), method="DOP853", rtol=1e-13,
                        atol=1e-13, dense_output=True)

        def etilde(t):
            x = sol.sol(t)
            e = lin.xi(x[:2], x[2:]) - ref.xi(t)
            mu3, mubar2, mut1 = spline(t)
            return (e[0] - mu3 * e[1]) / mubar2, e[1], mut1

        h, worst, size = 1e-5, 0.0, 0.0
        for t in np.linspace(0.05, 0.35, 5):
            d = (etilde(t + h)[0] - etilde(t - h)[0]) / (2 * h)
            e1, e2, mut1 = etilde(t)
            worst = max(worst, abs(d - (mut1 * e1 + e2)))
            size = max(size, abs(e2))
        residuals.append(worst / size)
    assert residuals[1] < 0.6 * residuals[0]  # the relative residual shrinks linearly: o(e) is quadratic
    assert residuals[1] < 0.02
    assert ctrl.bounds.holds


@pytest.mark.slow
def test_analytic_hybrid_test_agrees_with_numeric_poincare(robot, refs):
    ref = refs["multi_step"]
    ctrl = walkctl.make("controller", "extended_analytical", robot=ref.robot, reference=ref)
    analytic = analytic_stability(ctrl)
    opts = SimulationOptions(steps=1, rtol=1e-12, atol=1e-12, max_step_duration=1.4)
    rmap = ReturnMap(robot, ctrl, NoSaturation(), opts, TimeSection(ref.period / 2), AcrobotLinearization(ref.robot))
    with Evaluator(rmap, 2) as ev:
        numeric = find_fixed_point(ev, ref.state(ref.period / 2))
    a = np.sort(np.abs(analytic.eigenvalues))
    n = np.sort(np.abs(numeric.eigenvalues))
    np.testing.assert_allclose(a, n, atol=1e-3)
    # (7.9) as printed, without the moving impact time, does not agree: report, don't hide
    assert np.max(np.abs(analytic.eigenvalues_79)) > np.max(np.abs(analytic.eigenvalues)) + 0.1


@pytest.mark.parametrize("kind", CONTROLLERS)
@pytest.mark.parametrize("reference", REFERENCES)
def test_every_controller_tracks_both_references_and_is_stable(robot, refs, kind, reference):
    ref = refs[reference]
    ctrl = walkctl.make("controller", kind, robot=ref.robot, reference=ref)
    lin = AcrobotLinearization(ref.robot)
    q0, qd0 = ref.initial_state()
    walk = simulate_walk(robot, ctrl, NoSaturation(), q0, qd0 * 1.05,
                         SimulationOptions(steps=20, max_step_duration=1.4), lin)
    assert walk.success, walk.message
    opts = SimulationOptions(steps=1, rtol=1e-11, atol=1e-11, max_step_duration=1.4)
    rmap = ReturnMap(robot, ctrl, NoSaturation(), opts, TimeSection(ref.period / 2), lin)
    with Evaluator(rmap, 2) as ev:
        res = find_fixed_point(ev, ref.state(ref.period / 2), tol=1e-9)
    assert res.converged, res.message
    assert res.spectral_radius < 1


def test_tilde_theta_multiplies_the_chain_poles():
    """docs/thesis-corrections.md, section 5.6: Theta applies (Theta^4 K1, ..., Theta K4), so the thesis's
    K = (-16, -32, -24, -8) = (s + 2)^4 at Theta = 10 has all four poles at -20; with it the thesis's gains walk
    the pseudo-passive reference (unsaturated), without it they do not."""
    import warnings

    from walkctl.experiment import build, walk
    from walkctl.io.experiment import load_experiment

    from .conftest import ROOT

    results = {}
    for theta in (1.0, 10.0):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            loaded = load_experiment(ROOT / "experiments" / "chapter5_tilde_analytical.yaml",
                                     [f"controller={{kind: tilde_analytical, gains: [-16, -32, -24, -8], theta: {theta}}}",
                                      "saturation=none", "simulation.engine=compiled"])
        built = build(loaded)
        k1, k2, k3, k4 = built.controller._k
        poles = np.roots([1.0, -k4, -k3, -k2, -k1])
        np.testing.assert_allclose(poles, -2.0 * theta, atol=1e-2 * theta)  # a quadruple root: ~1e-4 relative
        results[theta] = walk(loaded, built).status
    assert results == {1.0: "no_impact", 10.0: "completed"}


def test_prism6_is_six_vertices_containing_mu_with_two_box_corners(reference):
    """Fig. 5.1b: a 6-vertex prism around mu(t) on [0, T], between the box and the convex hull in volume, and
    the LMI (5.14) solved on it holds at each of its vertices."""
    from scipy.spatial import Delaunay

    from walkctl.controllers.lmi import polytope_volume

    mu = reference.mu(np.linspace(0.0, reference.period, 201))
    box, prism, hull = (polytope_vertices(reference, k) for k in ("box", "prism6", "hull"))
    assert len(prism) == 6 and len(box) == 8 and len(hull) > 50
    assert (Delaunay(prism).find_simplex(mu, tol=1e-9) >= 0).all()
    corners = {tuple(np.round(v, 12)) for v in box}
    assert sum(tuple(np.round(v, 12)) in corners for v in prism) == 2
    assert polytope_volume(hull) < polytope_volume(prism) < polytope_volume(box)
    design = solve_lmi(prism, decay=1.0, margin=1e-3)
    assert (lyapunov_margins(design.Q, design.gain[None, :] @ design.Q, prism, 1.0) < 0).all()
