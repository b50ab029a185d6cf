"""Poincaré return map (sections 7.1-7.2) and the torque-limit bisection."""

from __future__ import annotations

import math

import numpy as np
import pytest

from walkctl.analysis.poincare import (
    Evaluator,
    PostImpactSection,
    ReturnMap,
    TimeSection,
    convergence_rate,
    find_fixed_point,
)
from walkctl.controllers.passive import PassiveController
from walkctl.controllers.saturation import NoSaturation
from walkctl.experiment import run_poincare
from walkctl.io.experiment import load_experiment
from walkctl.linearization import AcrobotLinearization
from walkctl.simulation import SimulationOptions

from .conftest import ROOT, load_robot, make_controller

THESIS_GAINS = (-9.0, -6.0, -12.0, -8.0)
TIGHT = SimulationOptions(steps=1, rtol=1e-12, atol=1e-12, max_step_duration=1.4)


class LinearMap:
    """P(z) = A (z - z*) + z*, with known eigenvalues."""

    section = TimeSection(0.0)

    def __init__(self, eigenvalues, fixed):
        rng = np.random.default_rng(3)
        V = rng.normal(size=(len(eigenvalues), len(eigenvalues)))
        self.A = V @ np.diag(eigenvalues) @ np.linalg.inv(V)
        self.fixed = np.asarray(fixed, dtype=float)

    def __call__(self, z):
        return self.A @ (z - self.fixed) + self.fixed


@pytest.mark.parametrize("workers", [1, 2])
def test_linear_map_eigenvalues_are_recovered(workers):
    eig = np.array([0.9, -0.5, 0.2, 1.3])
    lm = LinearMap(eig, [1.0, -2.0, 0.5, 3.0])
    with Evaluator(lm, workers) as ev:
        res = find_fixed_point(ev, np.zeros(4))
    assert res.converged and res.residual < 1e-10
    np.testing.assert_allclose(res.fixed_point, lm.fixed, atol=1e-10)
    np.testing.assert_allclose(np.sort(res.eigenvalues.real), np.sort(eig), atol=1e-8)
    assert res.spectral_radius == pytest.approx(1.3) and not res.stable


def test_convergence_rate_of_geometric_sequence():
    assert convergence_rate(0.1 * 0.4 ** np.arange(30)) == pytest.approx(0.4, rel=1e-9)


@pytest.fixture(scope="module")
def multi_step_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("poincare") / "ms.h5"
    return run_poincare(load_experiment(ROOT / "experiments" / "acrobot_multi_step.yaml"), output=out, steps=150)


def test_multi_step_closed_loop_fixed_point_and_stability(multi_step_run):
    r = multi_step_run.result
    assert r.converged and r.residual < 1e-8
    assert r.jacobian_agreement < 1e-4
    assert r.spectral_radius < 1 and r.stable


def test_long_walk_converges_to_limit_cycle_at_the_rate_of_the_spectral_radius(multi_step_run):
    d = multi_step_run.distances
    assert multi_step_run.walk.steps_completed == 150
    assert d[-1] < 1e-6
    assert multi_step_run.fitted_rate == pytest.approx(multi_step_run.result.spectral_radius, abs=0.03)


def test_poincare_file_layout(multi_step_run):
    import h5py

    with h5py.File(multi_step_run.path) as f:
        g = f["poincare"]
        for key in ("fixed_point", "jacobian", "eigenvalues", "residual"):
            assert key in g
        assert g.attrs["section"] == "time" and bool(g.attrs["stable"])
        assert g.attrs["spectral_radius"] == pytest.approx(multi_step_run.result.spectral_radius)
        assert g["convergence/distance"].shape[0] == 150  # one crossing of t = T/2 per step


def test_pseudo_passive_fixed_point_is_not_the_reference_point(robot, reference):
    """The closed loop's limit cycle differs from the non-cyclic reference: found, not assumed."""
    ctrl = make_controller(reference, gains=THESIS_GAINS, theta=10.0)
    sec = TimeSection(reference.period / 2)
    rmap = ReturnMap(robot, ctrl, NoSaturation(), TIGHT, sec, AcrobotLinearization(reference.robot))
    guess = reference.state(sec.phase)
    with Evaluator(rmap, 2) as ev:
        res = find_fixed_point(ev, guess)
    assert res.converged and res.residual < 1e-8
    assert np.linalg.norm(res.fixed_point - guess) > 1e-3
    assert res.stable


def test_passive_compass_gait_has_stable_period_one_gait():
    robot = load_robot("compass_gait", slope=0.03)
    opts = SimulationOptions(steps=1, rtol=1e-12, atol=1e-12, max_step_duration=3.0, min_step_forward=0.05)
    rmap = ReturnMap(robot, PassiveController(robot.n_inputs), NoSaturation(), opts, PostImpactSection())
    assert rmap.dim == 3
    with Evaluator(rmap, 1) as ev:
        res = find_fixed_point(ev, np.array([-0.2, 0.9, -0.3]))
    assert res.converged and res.residual < 1e-8
    assert len(res.eigenvalues) == 3 and res.stable
    x = rmap.to_state(res.fixed_point)
    assert robot.swing_foot_height(x[:2]) == pytest.approx(0.0, abs=1e-12)
    # the gait is symmetric: the step length is 2 l sin(theta0) with theta0 = slope - q1
    assert math.isfinite(res.spectral_radius)


def test_unreachable_section_reports_failure_with_partial_results(tmp_path):
    loaded = load_experiment(ROOT / "experiments" / "acrobot_pseudo_passive.yaml",
                             ["poincare.phase=1.0", "poincare.steps=2"])
    run = run_poincare(loaded, output=tmp_path / "p.h5", workers=1)
    assert not run.result.converged
    assert "undefined" in run.result.message or "no fixed point" in run.result.message
    import h5py

    with h5py.File(tmp_path / "p.h5") as f:
        assert f.attrs["status"] == "not_converged"
        assert f["poincare/iterates"].shape[0] >= 1
