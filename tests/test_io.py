"""Result files and experiment loading."""

from __future__ import annotations

import h5py
import pytest

from walkctl.io.experiment import load_experiment
from walkctl.io.hdf5 import atomic_h5

from .conftest import DEFAULT_EXPERIMENT, ROOT


def test_atomic_write_keeps_old_file_on_failure(tmp_path):
    path = tmp_path / "r.h5"
    with atomic_h5(path) as f:
        f.attrs["version"] = 1
    with pytest.raises(RuntimeError):
        with atomic_h5(path) as f:
            f.attrs["version"] = 2
            raise RuntimeError("crash while writing")
    with h5py.File(path) as f:
        assert f.attrs["version"] == 1
    assert [p.name for p in tmp_path.iterdir()] == ["r.h5"]


def test_block_with_field_override(tmp_path, monkeypatch):
    monkeypatch.setenv("WALKCTL_CONFIG_PATH", str(ROOT / "configs"))
    exp = tmp_path / "e.yaml"
    exp.write_text("robot: {use: compass_gait, slope: 0.05}\ntrajectory: pseudo_passive\ncontroller: passive\n")
    cfg = load_experiment(exp).config
    assert cfg.robot.point_masses[0].mass == 10.0 and cfg.robot.slope == 0.05
    assert cfg.observer.kind == "none" and cfg.saturation.kind == "actuator"  # a saturation left out: the robot's


def test_overrides_reach_nested_fields():
    cfg = load_experiment(DEFAULT_EXPERIMENT, ["simulation.initial_error.velocity=0.1", "robot=compass_gait"]).config
    assert cfg.simulation.initial_error.velocity == 0.1
    assert cfg.robot.point_masses[0].mass == 10.0


def test_every_physical_parameter_documents_units_and_source():
    from walkctl import registry

    for spec in registry.list_plugins():
        model = spec.config_model()
        models = [model]
        while models:
            m = models.pop()
            for name, info in m.model_fields.items():
                extra = info.json_schema_extra or {}
                if isinstance(info.default, float) or "units" in extra:
                    assert "units" in extra and "source" in extra, f"{spec.id}.{name} lacks units/source"
                # nested models: the segments and point masses of a robot table, joint constraints
                for arg in getattr(info.annotation, "__args__", ()) + (info.annotation,):
                    inner = getattr(arg, "__args__", (arg,))
                    models += [a for a in inner if isinstance(a, type) and hasattr(a, "model_fields")]


def test_set_reaches_a_segment_of_a_robot_table_by_name():
    cfg = load_experiment(DEFAULT_EXPERIMENT, ["robot.segments.stance_leg.mass=6.0"]).config
    assert cfg.robot.segments[0].mass == 6.0


def test_an_experiment_can_be_a_mapping_with_block_names():
    cfg = load_experiment({"robot": "acrobot", "trajectory": "pseudo_passive", "controller": "analytical"},
                          source=DEFAULT_EXPERIMENT).config
    assert cfg.robot.kind == "planar_biped" and cfg.name == "experiment"


def test_points_of_equals_the_per_sample_joint_positions():
    """``points_of`` evaluates the generated point terms on all samples at once (``PlanarBiped.joint_positions_batch``);
    the same expressions, so equal to the per-sample loop up to numpy's sin/cos against math's (an ulp: 1e-14 m
    allowed).  A robot without the batch method is called sample by sample."""
    import numpy as np

    from walkctl.io.results import points_of

    from .conftest import load_robot

    robot = load_robot("five_link")
    q = robot.topology.upright + np.random.default_rng(2).uniform(-0.5, 0.5, (200, robot.n_dof))
    loop = np.array([robot.joint_positions(x) for x in q])
    np.testing.assert_allclose(points_of(robot, q), loop, rtol=0, atol=1e-14)

    class ScalarOnly:
        n_dof, point_names, joint_positions = robot.n_dof, robot.point_names, robot.joint_positions

    np.testing.assert_array_equal(points_of(ScalarOnly(), q), loop)
