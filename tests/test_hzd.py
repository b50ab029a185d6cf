"""The hzd trajectory and controller as plugins: the kernel against its Python oracle on every robot, the gait
block's checks (another robot, tampered coefficients, a missing block), and the families that keep HZD gaits
and the thesis's references apart."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from walkctl.controllers.hzd import HZDController
from walkctl.exceptions import ConfigError
from walkctl.io.experiment import load_experiment
from walkctl.trajectories.hzd_gait import GaitBlock, blend_constraints, constraints_of, gait_block

from .conftest import ROBOT_BLOCKS, ROOT, load_robot, run_cli

EXPERIMENT = ROOT / "experiments" / "four_link_hzd.yaml"


@pytest.mark.parametrize("name", ROBOT_BLOCKS)
def test_the_kernel_is_its_python_oracle_on_every_robot(name):
    """The compiled law (Cholesky of D, Gaussian elimination of A, as both engines run it) against
    hzd_law.hzd_torque (numpy's solves), at 20 seeded states off the surface.  Measured: 6.6e-13 of the torque
    (4-link), 2.2e-14 on the others: the two differ only in the order of their rounding, so 1e-9 leaves room for
    any CPU's while a wrong term (a sign, a missing h'' s_dot^2) shows at order 1."""
    robot = load_robot(name)
    vc = blend_constraints(robot)
    law = HZDController(robot, vc, epsilon=0.1)
    rng = np.random.default_rng(1)
    q_mid = vc.surface(0.5 * (vc.theta_plus + vc.theta_minus))[0]
    for _ in range(20):
        q, qd = q_mid + 0.2 * rng.standard_normal(robot.n_dof), rng.standard_normal(robot.n_dof)
        oracle = law.oracle_torque(0.0, q, qd)
        assert np.abs(law.torque(0.0, q, qd) - oracle).max() <= 1e-9 * max(1.0, np.abs(oracle).max())


def test_on_the_surface_the_law_is_the_orbit_torque(four_link):
    """On the surface (y = 0, dy/dt = 0) the PD adds nothing: the law's torque keeps d2y/dt2 = 0 exactly, whatever
    epsilon (the torque of hzd_orbit.surface_torque)."""
    from walkctl.trajectories.hzd_orbit import surface_torque

    vc = blend_constraints(four_link)
    q, dq, _ = vc.surface(0.03)
    qd = 2.0 * dq
    expected, _ = surface_torque(four_link, vc, q, qd)
    for eps in (0.02, 0.1, 1.0):
        np.testing.assert_allclose(HZDController(four_link, vc, eps).torque(0.0, q, qd), expected, rtol=1e-9,
                                   atol=1e-9)


def _block(robot_name: str, **changes) -> GaitBlock:
    robot = load_robot(robot_name, **changes)
    return gait_block(robot, robot_name, blend_constraints(robot))


def test_a_gait_is_refused_on_another_robot():
    block = _block("five_link")
    with pytest.raises(ConfigError, match="designed on another robot"):
        constraints_of(block, load_robot("five_link", slope=0.02))  # the slope is part of the model
    with pytest.raises(ConfigError, match="designed on another robot"):
        constraints_of(block, load_robot("four_link"))


def test_coefficients_that_are_not_impact_invariant_are_refused():
    robot = load_robot("four_link")
    block = _block("four_link")
    assert np.allclose(constraints_of(block, robot).alpha, block.alpha, atol=1e-15)
    alpha = [list(row) for row in block.alpha]
    alpha[1][1] += 1e-6  # alpha_1 of an output: its post-impact slope
    with pytest.raises(ConfigError, match="impact-invariant"):
        constraints_of(block.model_copy(update={"alpha": alpha}), robot)


def test_a_missing_gait_block_names_the_folder_and_the_close_name(tmp_path):
    data = yaml.safe_load(EXPERIMENT.read_text())
    data["trajectory"]["gait"] = "four_link_5"
    with pytest.raises(ConfigError, match="gaits/.*Did you mean .four_link_05."):
        load_experiment(data, source=EXPERIMENT)


@pytest.mark.parametrize("override, section", [
    ("controller=analytical", "controller.kind"),
    ("observer=high_gain", "observer.kind"),
])
def test_the_thesis_plugins_are_refused_on_an_hzd_gait(override, section):
    """A Chapter 5 design (or an observer of the generalized Acrobot) on virtual constraints: exit 2, naming the
    field, the two families and what is accepted, before anything is computed."""
    code, out = run_cli("simulate", EXPERIMENT, "--steps", "1", "--no-figures", "--set", override)
    assert code == 2, out
    assert section in out and "hybrid zero dynamics" in out and "Accepted with this trajectory" in out


def test_the_hzd_controller_is_refused_on_a_reference_step():
    code, out = run_cli("simulate", ROOT / "experiments" / "four_link_pseudo_passive.yaml", "--steps", "1",
                        "--no-figures", "--set", "controller=hzd")
    assert code == 2, out
    assert "controller.kind" in out and "reference step" in out and "analytical" in out


def test_an_hzd_gait_is_not_tuned():
    code, out = run_cli("tune-trajectory", EXPERIMENT)
    assert code == 2, out
    assert "optimize-gait" in out


def _experiment_with_gait(tmp_path, drop=(), **changes):
    """An experiment in tmp_path whose gait block (configs/gaits/bad.yaml) is four_link_05 with ``changes`` and
    without the fields ``drop``."""
    block = yaml.safe_load((ROOT / "configs" / "gaits" / "four_link_05.yaml").read_text())
    block.update(changes)
    for key in drop:
        del block[key]
    (tmp_path / "configs" / "gaits").mkdir(parents=True)
    (tmp_path / "configs" / "gaits" / "bad.yaml").write_text(yaml.safe_dump(block))
    data = yaml.safe_load(EXPERIMENT.read_text())
    data["trajectory"]["gait"] = "bad"
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize("changes, field", [
    ({"alpha": [[0.0] * 6, [0.0] * 5, [0.0] * 6]}, "alpha"),  # ragged
    ({"phase": [1.0, 0.0, 0.5]}, "phase"),  # a joint short
    ({"phase": [0.0, 1.0, 0.0, 0.0]}, "phase"),  # the phase is an output: H singular
    ({"drop": ("alpha",)}, "alpha"),  # missing
])
def test_a_bad_gait_block_is_one_paragraph_naming_its_field(tmp_path, changes, field):
    """Exit 2 and a message naming the field (and, past the schema, the gait file), never a traceback."""
    path = _experiment_with_gait(tmp_path, **changes)
    code, out = run_cli("simulate", path, "--steps", "1", "--no-figures", "-o", tmp_path / "x.h5")
    assert code == 2, out
    assert field in out and len(out) < 1500, out
    assert not (tmp_path / "x.h5").exists()


def test_another_robots_gait_names_the_gait_file(tmp_path):
    block = yaml.safe_load((ROOT / "configs" / "gaits" / "rabbit_075.yaml").read_text())
    path = _experiment_with_gait(tmp_path, **{k: block[k] for k in ("fingerprint", "robot")})
    code, out = run_cli("simulate", path, "--steps", "1", "--no-figures", "-o", tmp_path / "x.h5")
    assert code == 2 and "bad.yaml" in out and "designed on another robot" in out, out
