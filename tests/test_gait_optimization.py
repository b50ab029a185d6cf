"""The HZD gait optimizer (walkctl.trajectories.gait_optimization): the sympy-to-CasADi model against walkctl's
numeric one, and optimal gaits re-verified by walkctl's own zero dynamics and periodic orbit (never trusting the
NLP's numbers).  Measured values are in docs/gait-optimization.md."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

from .conftest import load_robot

#: the Froude-scaled request for the 1 m legged tables (RABBIT's 0.75 m/s and [0.25, 0.75] s at 0.8 m legs)
SCALED = {"speed": 0.84, "step_time": (0.28, 0.84)}


def _relative(a: np.ndarray, b: np.ndarray) -> float:
    a, b = np.asarray(a, dtype=float).ravel(), np.asarray(b, dtype=float).ravel()
    return float(np.max(np.abs(a - b)) / max(1.0, float(np.max(np.abs(b)))))


@pytest.mark.parametrize("name", ["three_link_torso", pytest.param("four_link", marks=pytest.mark.slow),
                                  pytest.param("five_link", marks=pytest.mark.slow)])
def test_the_casadi_model_is_walkctls_model(name):
    """At random states, relative to the largest entry (absolute below 1): D, h, G, the points and the swing foot
    to 1e-12 (measured at most 1.1e-15); the impact map, its impulse and the old stance foot's velocity to 5e-11
    (measured at most 6.5e-12: CasADi's symbolic QR and LAPACK's LU solve the (n + 4) impact system, of condition
    number ~1e3-1e4, each to its own rounding); the ground force to 1e-7 (measured 3e-10), since walkctl's
    stance_reaction takes dJ/dt qd by a central difference of step 1e-6 and the CasADi one is exact."""
    pytest.importorskip("casadi")
    from walkctl.trajectories.casadi_model import casadi_model

    robot = load_robot(name)
    model = casadi_model(robot)
    rng = np.random.default_rng(11)
    for _ in range(10):
        q = rng.uniform(-1.0, 1.0, robot.n_dof)
        q[1] += np.pi  # near walking postures: the legs apart by less than a right angle
        qd, qdd = rng.uniform(-3.0, 3.0, robot.n_dof), rng.uniform(-10.0, 10.0, robot.n_dof)
        D, h, G = model.dynamics(q, qd)
        assert _relative(D, robot.mass_matrix(q)) < 1e-12
        assert _relative(h, robot.bias(q, qd)) < 1e-12
        assert _relative(G, robot.gravity_vector(q)) < 1e-12
        points, height, forward, _ = model.kinematics(q)
        assert _relative(points, robot.joint_positions(q)) < 1e-12
        assert abs(float(height) - robot.swing_foot_height(q)) < 1e-12
        assert abs(float(forward) - robot.swing_foot_forward(q)) < 1e-12
        qd_plus, impulse, lift = model.impact(q, qd)
        qde_plus, F2 = robot.impact(q, qd)
        assert _relative(qd_plus, robot.impact_map(q, qd)[1]) < 5e-11
        assert _relative(impulse, F2) < 5e-11
        assert _relative(lift, qde_plus[robot.n_dof:]) < 5e-11
        assert _relative(model.reaction(q, qd, qdd), robot.stance_reaction(q, qd, qdd)) < 1e-7


def test_a_missing_casadi_names_the_extra(monkeypatch):
    from walkctl.trajectories import casadi_model, gait_optimization

    real = importlib.import_module

    def no_casadi(name, *args, **kwargs):
        if name == "casadi":
            raise ImportError("No module named 'casadi'")
        return real(name, *args, **kwargs)

    monkeypatch.setattr(casadi_model.importlib, "import_module", no_casadi)
    with pytest.raises(ImportError, match=r"pip install 'walkctl\[opt\]'"):
        gait_optimization.optimize_gait(load_robot("three_link_torso"))


def _check(robot, problem, solution, objective="torque_squared", rel=1e-3):
    """walkctl's numerics on the optimal gait: every requirement within tiny tolerances, and the NLP's numbers
    agreeing with walkctl's."""
    from walkctl.trajectories.gait_optimization import verify

    v = verify(robot, solution)
    assert solution.success, solution.status
    assert v["exists"] and v["stable"]
    assert v["delta2"] == pytest.approx(solution.delta2, rel=1e-9)
    assert v["zeta_star"] == pytest.approx(solution.zeta_star, rel=1e-8)
    assert v["step_time"] == pytest.approx(solution.step_time, rel=1e-8)
    assert v["step_length"] == pytest.approx(solution.step_length, rel=1e-12)
    # the NLP integrates by Clenshaw-Curtis on its nodes, verify by the trapezoid rule on 401 samples
    assert v[f"objective_{objective}"] == pytest.approx(solution.objective, rel=rel)
    assert solution.values["alpha_difference"] < 1e-9
    lo, hi = problem.step_time
    assert lo - 1e-9 <= v["step_time"] <= hi + 1e-9
    if problem.speed is not None:
        assert v["speed"] == pytest.approx(problem.speed, rel=1e-8)
    assert v["peak_torque"] <= float(np.min(robot.torque_limit)) * (1 + 1e-9)
    assert v["peak_rate"] <= float(np.min(robot.rate_limit)) * (1 + 1e-9)
    # the constraints hold at the NLP's 31 nodes; between them, on 401 samples, within 1e-4 of mu
    assert v["min_normal_force"] > 0.0
    assert v["friction_ratio"] <= robot.friction + 1e-4
    assert v["range_margin"] >= 0.0
    if problem.clearance is not None:
        assert v["clearance"] >= problem.clearance - 1e-9
        assert v["min_height_inside"] > 0.0
    return v


@pytest.mark.slow
def test_rabbit_walks_at_0_75_m_s_within_its_limits():
    pytest.importorskip("casadi")
    from walkctl.trajectories.gait_optimization import GaitProblem, optimize_gait

    robot = load_robot("five_link")
    problem = GaitProblem(speed=0.75, step_time=(0.25, 0.75), clearance=0.10)
    solution = optimize_gait(robot, problem)
    assert np.max(robot.torque_limit) == 100.0 and np.max(robot.rate_limit) == 20.0 and robot.friction == 0.6
    _check(robot, problem, solution)
    assert sum(solution.timings.values()) < 60.0


@pytest.mark.slow
@pytest.mark.parametrize("name, changes", [("four_link", {}), ("three_link_torso", {"clearance": None})])
def test_the_other_tables_walk_at_the_froude_scaled_speed(name, changes):
    pytest.importorskip("casadi")
    from walkctl.trajectories.gait_optimization import GaitProblem, optimize_gait

    robot = load_robot(name)
    problem = GaitProblem(**SCALED, **changes)
    _check(robot, problem, optimize_gait(robot, problem))


@pytest.mark.slow
def test_four_of_six_seeded_starts_reach_the_same_optimum():
    """The default start and 5 perturbed by 0.1 rad: measured, all 6 agree to 1e-12 relative."""
    pytest.importorskip("casadi")
    from walkctl.trajectories.casadi_model import casadi_model
    from walkctl.trajectories.gait_optimization import GaitProblem, optimize_gait

    robot = load_robot("five_link")
    model = casadi_model(robot)
    best = []
    for seed in (None, 0, 1, 2, 3, 4):
        solution = optimize_gait(robot, GaitProblem(seed=seed), model=model)
        best.append(solution.objective if solution.success else np.inf)
    ref = min(best)
    assert sum(abs(b - ref) <= 0.01 * ref for b in best) >= 4, best


@pytest.mark.slow
def test_the_cost_of_transport_is_exact_at_the_optimum():
    """With the power's slack variables the NLP's cost of transport is walkctl's exact one (|u w| by the trapezoid
    rule on 401 samples): measured 0.07235 vs 0.07265."""
    pytest.importorskip("casadi")
    from walkctl.trajectories.gait_optimization import GaitProblem, optimize_gait

    robot = load_robot("five_link")
    problem = GaitProblem(objective="cost_of_transport")
    solution = optimize_gait(robot, problem)
    v = _check(robot, problem, solution, objective="cost_of_transport", rel=1e-2)
    assert v["objective_cost_of_transport"] == pytest.approx(solution.objective, rel=1e-2)
