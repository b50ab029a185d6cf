"""A gait before any walk (``walkctl show-gait``, :func:`walkctl.show_gait`, :mod:`walkctl.report.gait_page`): the
numbers are walkctl's own of the orbit, the zero dynamics' identities hold on the drawn curves, every shipped gait
is within its robot's limits, and bad input is refused before anything is computed."""

from __future__ import annotations

import numpy as np
import pytest

import walkctl
import walkctl.exceptions
from walkctl.robots.motors import actuator_limits, motor_torques

from .conftest import ROOT, run_cli

#: every gait walkctl ships: each is re-checked within its robot's limits by walkctl's own zero dynamics
SHIPPED_GAITS = tuple(sorted(p.stem for p in (ROOT / "configs" / "gaits").glob("*.yaml")))


@pytest.fixture(scope="module", params=SHIPPED_GAITS)
def view(request):
    return walkctl.show_gait(request.param)


def test_the_numbers_are_the_design_records(view):
    """The page shows the numbers ``walkctl optimize-gait`` verified and recorded under ``design.verified`` when it
    wrote the gait: one function (orbit_numbers) at one sampling. Tolerance 1e-8 relative: the same code on the
    stored coefficients (alpha_0, alpha_1 re-derived on loading to 1e-15) leaves only the rounding of sums over 401
    samples (about 1e-13 on any x86-64 CPU), while another sampling would differ by far more (the gait's own
    201-sample orbit: 5e-3 in the least swing-foot height, 7e-5 in the objective, measured on rabbit_075_margin)."""
    recorded = view.sheet.block.design.get("verified")
    if not isinstance(recorded, dict):
        pytest.skip(f"{view.sheet.name} has no design record of optimize-gait")
    assert set(recorded) <= set(view.numbers)  # a gait written before the cost of transport was recorded has less
    for key, value in recorded.items():
        assert view.numbers[key] == pytest.approx(value, rel=1e-8, abs=1e-12), key
    u = motor_torques(view.sheet.robot, view.sheet.gait.orbit.tau)  # the 201-sample orbit drawn: within 1e-3
    assert float(np.max(np.abs(u))) == pytest.approx(view.numbers["peak_torque"], rel=1e-3)


def test_every_shipped_gait_is_within_its_robots_limits(view):
    """Judged by walkctl's zero dynamics (the optimizer designed them to these limits; this re-checks them)."""
    v, robot = view.numbers, view.sheet.robot
    torque, rate = actuator_limits(robot)
    assert v["peak_torque"] <= np.min(torque) and v["peak_rate"] <= np.min(rate)
    assert v["friction_ratio"] <= robot.friction and v["min_normal_force"] > 0.0
    assert v["exists"] == 1.0 and v["stable"] == 1.0 and 0.0 < v["delta2"] < 1.0
    assert v["range_margin"] > 0.0


def _momentum_rate_residual(gait, samples):
    """max |d sigma/dt - kappa(theta)| / max |kappa| over the orbit's interior samples, d sigma/dt by central
    differences of the orbit's (t, sigma)."""
    from walkctl.trajectories.hzd_orbit import periodic_orbit

    o = periodic_orbit(gait.robot, gait.constraints, samples, restricted=gait.rmap)
    rate = (o.sigma[2:] - o.sigma[:-2]) / (o.t[2:] - o.t[:-2])
    kappa = np.array([gait.zero_dynamics.kappa(th) for th in o.theta[1:-1]])
    return float(np.max(np.abs(rate - kappa)) / np.max(np.abs(kappa)))


def test_the_drawn_orbit_solves_the_zero_dynamics(view):
    """The portrait's orbit is a solution of the zero dynamics d sigma/dt = kappa(theta) = -dV/dq1 (Westervelt et
    al. 2007, chapter 5): its sigma(theta) comes from V_zd's quadrature and its t(theta) from int I/sigma, while
    kappa is the model's gravity term, so the three agree only if the orbit is right. Central differences are
    second order: measured 2.6e-5 to 4.3e-5 of max |kappa| at 201 samples on the shipped gaits, 4x less at 401;
    tested below 1e-4 and a ratio above 3. The restricted map's fixed point is one: rho(zeta*) = zeta*."""
    g = view.sheet.gait
    coarse, fine = _momentum_rate_residual(g, 201), _momentum_rate_residual(g, 401)
    assert coarse < 1e-4 and coarse / fine > 3.0, (coarse, fine)
    assert g.rmap(g.rmap.zeta_star) == pytest.approx(g.rmap.zeta_star, rel=1e-12)


def test_every_figure_draws_the_orbit(view):
    """Each figure plots the orbit's own samples (drawn, not rendered: rendering is the slow test below)."""
    o = view.sheet.gait.orbit
    joints = view.figure("joints").axes[0]
    curves = [line for line in joints.lines if not line.get_label().startswith("_")]  # the ranges are unlabelled
    assert [c.get_label() for c in curves] == list(view.sheet.robot.joint_names)
    assert np.array_equal(curves[0].get_ydata(), o.q[:, 0])
    portrait = view.figure("zero_dynamics").axes[1]
    assert any(np.array_equal(line.get_ydata(), o.sigma) for line in portrait.lines)
    assert view.figure("stick").axes and view.figure("limits").axes
    with pytest.raises(walkctl.exceptions.ConfigError, match="joints, limits, zero_dynamics, stick"):
        view.figure("torque")
    assert repr(view).startswith(f"GaitView({view.sheet.name} on ")


@pytest.mark.slow
def test_the_page_shows_every_figure(tmp_path):
    view = walkctl.show_gait("rabbit_075")
    text = view.save(tmp_path / "gait.html").read_text()
    assert text.count("<img") == 4
    assert "peak motor torque" in text and "five_link" in text
    assert "how the gait was made" in text  # the shipped gaits carry their design record


@pytest.mark.slow
def test_show_gait_from_an_experiment_and_on_the_command_line(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    view = walkctl.show_gait(ROOT / "experiments" / "four_link_hzd.yaml")
    assert view.sheet.block.robot == "four_link"
    code, out = run_cli("show-gait", "rabbit_075", "-o", "r.png")
    assert code == 0 and (tmp_path / "r.png").stat().st_size > 0 and "peak motor torque" in out, out


@pytest.mark.parametrize("args, expected", [
    (("rabit_075",), "Did you mean 'rabbit_075'"),
    (("rabbit_075", "-o", "x.txt"), "show-gait writes .html"),
    ((str(ROOT / "experiments" / "acrobot_multi_step.yaml"),), "not an HZD gait"),
    (("rabbit_075", "--robot", "four_link"), "designed on another robot"),
])
def test_show_gait_refuses_bad_input(args, expected, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out = run_cli("show-gait", *args)
    assert code == 2 and expected in out, out
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_a_gait_file_of_a_robot_that_is_no_block_needs_the_robot(tmp_path, monkeypatch):
    text = (ROOT / "configs" / "gaits" / "four_link_05.yaml").read_text().replace("robot: four_link", "robot: mine")
    (tmp_path / "g.yaml").write_text(text)
    monkeypatch.chdir(tmp_path)
    code, out = run_cli("show-gait", "g.yaml")
    assert code == 2 and "mine" in out, out
    code, out = run_cli("show-gait", "g.yaml", "--robot", "four_link", "-o", "g.html")
    assert code == 0 and (tmp_path / "g.html").is_file(), out
