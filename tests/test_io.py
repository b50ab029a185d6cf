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
    assert cfg.robot.hip_mass == 10.0 and cfg.robot.slope == 0.05
    assert cfg.observer.kind == "none" and cfg.saturation.kind == "none"


def test_overrides_reach_nested_fields():
    cfg = load_experiment(DEFAULT_EXPERIMENT, ["simulation.initial_error.velocity=0.1", "robot=compass_gait"]).config
    assert cfg.simulation.initial_error.velocity == 0.1
    assert cfg.robot.hip_mass == 10.0


def test_every_physical_parameter_documents_units_and_source():
    from walkctl import registry

    for spec in registry.list():
        model = spec.config_model()
        for name, info in model.model_fields.items():
            extra = info.json_schema_extra or {}
            if isinstance(info.default, float) or "units" in extra:
                assert "units" in extra and "source" in extra, f"{spec.id}.{name} lacks units/source"
