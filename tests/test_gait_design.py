"""HZD gaits as a user meets them: ``walkctl optimize-gait`` (checks before compute, the gait block it writes and
re-reads), the shipped gaits' orbits, and ``walkctl poincare``'s one-dimensional test against the full map."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from walkctl.experiment import build
from walkctl.experiment.run import run_poincare
from walkctl.io.experiment import load_experiment

from .conftest import ROOT, run_cli

HZD_EXPERIMENTS = ("five_link_hzd", "four_link_hzd", "three_link_torso_hzd")


@pytest.mark.parametrize("name", HZD_EXPERIMENTS)
def test_the_orbits_states_are_the_quadratures(name):
    """full_state (a Hermite inversion of t(theta), every sample one evaluation of D) against phase_at (Brent's
    method on the Gauss-Legendre time): measured 7.8e-10 at most (rabbit_075), exact at t = 0."""
    gait = build(load_experiment(ROOT / "experiments" / f"{name}.yaml")).reference
    zd = gait.zero_dynamics
    times = np.linspace(0.0, gait.period, 9)
    fast = gait.full_state(times)
    for t, x in zip(times, fast):
        theta = gait.phase_at(float(t))
        exact = np.concatenate(zd.state(theta, zd.sigma(theta, gait._sigma_plus())))
        assert np.abs(x - exact).max() <= 1e-8 * max(1.0, np.abs(exact).max())
    np.testing.assert_allclose(fast[0], np.concatenate(zd.state(gait.constraints.theta_plus, gait._sigma_plus())),
                               rtol=0, atol=1e-13)


@pytest.mark.parametrize("name", HZD_EXPERIMENTS)
def test_poincare_agrees_with_the_restricted_map(name, tmp_path):
    """From the walk's initial state (5 % velocity error, not the orbit), the full-order map's fixed point lies
    on the surface with the restricted orbit's momentum, and its eigenvalue nearest delta^2 is delta^2: measured
    sigma within 2.7e-13 relative, |y|, |dy/dt| below 3.6e-11, the eigenvalue within 5.8e-10 at epsilon = 0.1 s
    (the issue asks 1e-6 and 0.05); both say stable."""
    run = run_poincare(load_experiment(ROOT / "experiments" / f"{name}.yaml"), steps=2, output=tmp_path / "p.h5",
                       workers=1)
    check = run.restricted
    assert check is not None and run.result.converged
    assert check.sigma_relative < 1e-6
    assert check.output_norm < 1e-6
    assert check.eigenvalue_gap < 1e-3
    assert check.stable and run.result.stable


def test_optimize_gait_refuses_before_computing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out = run_cli("optimize-gait", "four_link", "-o", "../elsewhere/x")
    assert code == 2 and "block name" in out, out
    (tmp_path / "configs" / "gaits").mkdir(parents=True)
    (tmp_path / "configs" / "gaits" / "taken.yaml").write_text("robot: x\n")
    code, out = run_cli("optimize-gait", "four_link", "-o", "taken")
    assert code == 2 and "exists" in out and "--overwrite" in out, out
    code, out = run_cli("optimize-gait", "four_link", "-o", "fine", "--speed", "0.5", "--step-length", "0.3",
                        "--samples", "4")
    assert code == 2 and "samples" in out, out
    code, out = run_cli("optimize-gait", "four_link", "-o", "fine", "--page", "page.txt")
    assert code == 2 and ".html" in out, out
    assert (tmp_path / "configs" / "gaits" / "taken.yaml").read_text() == "robot: x\n"
    assert not (tmp_path / "configs" / "gaits" / "fine.yaml").exists()


def test_a_missing_optimizer_names_the_extra(tmp_path, monkeypatch):
    from walkctl.trajectories import casadi_model, gait_optimization  # noqa: F401 - imported before the patch,
    # so that its own name for require_casadi stays the real one for the tests after this one

    def missing() -> None:
        raise ImportError("the gait optimizer needs CasADi (with its bundled IPOPT): pip install 'walkctl[opt]'")

    monkeypatch.setattr(casadi_model, "require_casadi", missing)
    monkeypatch.chdir(tmp_path)
    code, out = run_cli("optimize-gait", "four_link", "-o", "g")
    assert code == 2 and "walkctl[opt]" in out, out
    assert not (tmp_path / "configs").exists()


@pytest.mark.slow
def test_optimize_gait_writes_a_gait_that_walks(tmp_path, monkeypatch):
    """The whole command on the 4-link at 0.5 m/s: IPOPT converges, walkctl confirms the limits, the block is
    written, reloads (fingerprint and impact invariance re-checked) and walks 20 confirming steps feasibly on both
    engines, which agree; the block records the settings and walkctl's own numbers; the page shows the gait and
    both walks."""
    pytest.importorskip("casadi")
    monkeypatch.chdir(tmp_path)
    code, out = run_cli("optimize-gait", "four_link", "-o", "mine", "--speed", "0.5", "--steps", "20", "--quiet")
    assert code == 0, out
    for engine in ("compiled", "scipy"):
        assert f"confirming walk ({engine} engine): completed, 20 steps; feasibility: feasible" in out, out
    assert "the engines' impact times agree within" in out
    page = (tmp_path / "mine_gait.html").read_text()
    assert page.count("<img") == 4 + 2 and "the confirming walk on the scipy engine" in page
    path = tmp_path / "configs" / "gaits" / "mine.yaml"
    block = yaml.safe_load(path.read_text())
    assert block["robot"] == "four_link" and block["design"]["settings"]["speed"] == 0.5
    assert block["design"]["verified"]["peak_torque"] <= 39.0
    loaded = load_experiment({"name": "mine", "robot": "four_link", "trajectory": {"kind": "hzd", "gait": "mine"},
                              "controller": "hzd", "saturation": "actuator"}, source=tmp_path / "x.yaml")
    gait = build(loaded).reference
    assert abs(gait.describe()["step_length"] / gait.period - 0.5) < 1e-6


@pytest.mark.parametrize("option", [("--speed", "0"), ("--speed", "-0.5"), ("--torque-limit", "0")])
def test_optimize_gait_refuses_a_non_positive_request(tmp_path, monkeypatch, option):
    monkeypatch.chdir(tmp_path)
    code, out = run_cli("optimize-gait", "four_link", "-o", "g", *option)
    assert code == 2 and "positive" in out, out


@pytest.mark.slow
def test_an_impossible_gait_is_a_design_error(tmp_path, monkeypatch):
    """Limits no gait meets: exit 6 naming why, and nothing written."""
    pytest.importorskip("casadi")
    monkeypatch.chdir(tmp_path)
    code, out = run_cli("optimize-gait", "four_link", "-o", "g", "--torque-limit", "0.001", "--steps", "0",
                        "--quiet")
    assert code == 6, out
    assert "nothing was written" in out
    assert not (tmp_path / "configs").exists()


def test_engines_that_end_differently_disagree_whatever_their_impact_times():
    """optimize-gait's check of the two engines: impact times compared step by step; a walk that falls where the
    other completes (or after another number of impacts) is a disagreement, not a fall of the gait."""
    from types import SimpleNamespace

    from walkctl.studies.gait_design import engine_gap

    def walk(status, times):
        return SimpleNamespace(status=status, impacts=SimpleNamespace(t=np.asarray(times, dtype=float)))

    assert engine_gap(walk("completed", [0.5, 1.0]), walk("completed", [0.5, 1.0 + 3e-13])) == pytest.approx(3e-13)
    assert engine_gap(walk("fell", [0.5]), walk("fell", [0.5])) == 0.0
    assert engine_gap(walk("completed", [0.5, 1.0]), walk("fell", [0.5])) == float("inf")
    assert engine_gap(walk("completed", []), walk("completed", [])) == 0.0
