"""The plugin registry: register/make/list_plugins, ids, suggestions, entry points and their failures."""

from __future__ import annotations

import sys
import textwrap

import numpy as np
import pytest

import walkctl
from walkctl import registry
from walkctl.exceptions import PluginNotFoundError


def test_unknown_name_suggests_close_match():
    with pytest.raises(PluginNotFoundError, match="Did you mean 'analytical'"):
        walkctl.make("controller", "analytycal")


def test_register_make_list_roundtrip(monkeypatch):
    monkeypatch.setattr(registry, "_specs", dict(registry._specs))
    walkctl.register("saturation", "clip_at_3", "walkctl.controllers.saturation:ClipSaturation.from_config",
                     config="walkctl.controllers.saturation:ClipSaturationConfig", tau_max=3.0)
    assert "clip_at_3" in [s.name for s in walkctl.list_plugins("saturation")]
    sat = walkctl.make("saturation", "clip_at_3")
    assert sat.tau_max == 3.0
    assert walkctl.make("saturation", "clip_at_3", tau_max=4.0).tau_max == 4.0
    with pytest.raises(ValueError, match="already registered"):
        walkctl.register("saturation", "clip_at_3", "walkctl.controllers.saturation:NoSaturation")
    with pytest.raises(ValueError, match="unknown plugin kind"):
        walkctl.register("gizmo", "x", "a:b")


def test_imports_are_lazy():
    spec = registry.spec("controller", "analytical")
    assert isinstance(spec.entry_point, str)  # resolved only by make()


def test_third_party_plugin_through_entry_points(tmp_path, monkeypatch):
    """A package installed with an entry point in ``walkctl.plugins`` adds a controller."""
    pkg = tmp_path / "walkctl_demo_plugin.py"
    pkg.write_text(textwrap.dedent('''
        from typing import Literal
        import numpy as np
        from walkctl.fields import Strict
        import walkctl

        class ConstantConfig(Strict):
            kind: Literal["constant_torque"] = "constant_torque"
            value: float = 0.0

        class ConstantTorque:
            def __init__(self, config, **context):
                self.value = config.value
            def torque(self, t, q, qd):
                return np.array([self.value])
            def describe(self):
                return {"kind": "constant_torque", "value": self.value}

        def register_plugins():
            walkctl.register("controller", "constant_torque", ConstantTorque, config=ConstantConfig)
    '''))
    dist = tmp_path / "walkctl_demo_plugin-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: walkctl-demo-plugin\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text("[walkctl.plugins]\ndemo = walkctl_demo_plugin:register_plugins\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(registry, "_specs", dict(registry._specs))
    monkeypatch.setattr(registry, "_plugins_loaded", False)
    ctrl = walkctl.make("controller", "constant_torque", value=1.5)
    assert ctrl.torque(0.0, np.zeros(2), np.zeros(2))[0] == 1.5

    from walkctl.io.experiment import load_experiment

    exp = tmp_path / "exp.yaml"
    exp.write_text("robot: acrobot\ntrajectory: {kind: pseudo_passive}\n"
                   "controller: {kind: constant_torque, value: 2.0}\n")
    loaded = load_experiment(exp)
    assert loaded.config.controller.value == 2.0
    sys.modules.pop("walkctl_demo_plugin", None)


def test_gymnasium_style_ids_and_the_builtin_list_is_not_shadowed():
    assert walkctl.make("saturation/clip", tau_max=3.0).tau_max == 3.0
    assert registry.spec("controller/analytical") is registry.spec("controller", "analytical")
    with pytest.raises(PluginNotFoundError, match="kind/name"):
        registry.spec("analytical")
    namespace: dict = {}
    exec("from walkctl import *", namespace)  # noqa: S102 - the point of the test
    assert "list" not in namespace and "list_plugins" in namespace


def test_a_plugin_whose_registration_fails_is_skipped_with_a_warning_naming_it(tmp_path, monkeypatch):
    (tmp_path / "walkctl_broken_plugin.py").write_text("def register_plugins():\n    raise RuntimeError('boom')\n")
    dist = tmp_path / "walkctl_broken_plugin-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: walkctl-broken-plugin\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text("[walkctl.plugins]\nbroken = walkctl_broken_plugin:register_plugins\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(registry, "_specs", dict(registry._specs))
    monkeypatch.setattr(registry, "_plugins_loaded", False)
    monkeypatch.setattr(registry, "plugin_errors", {})
    with pytest.warns(RuntimeWarning, match="'broken'.*boom"):
        names = [s.name for s in walkctl.list_plugins("controller")]
    assert "analytical" in names and "broken" in registry.plugin_errors
    sys.modules.pop("walkctl_broken_plugin", None)


def test_deprecated_kinds_still_build_and_warn(robot):
    with pytest.warns(DeprecationWarning, match="robot/acrobot is deprecated"):
        old = walkctl.make("robot", "acrobot", leg_mass=5.0)
    q, qd = np.array([0.1, 3.0]), np.array([0.5, -1.0])
    np.testing.assert_allclose(old.mass_matrix(q), robot.mass_matrix(q), atol=1e-14)
    np.testing.assert_allclose(old.bias(q, qd), robot.bias(q, qd), atol=1e-14)


def test_a_validated_section_is_built_without_validating_it_again(monkeypatch):
    """make_from_config takes the config model as load_experiment validated it (an experiment's sections), make
    validates plain keyword arguments: each section is validated once."""
    from walkctl.controllers.saturation import ClipSaturationConfig
    from walkctl.experiment import build_robot

    from .conftest import ROOT

    loaded = walkctl.load_experiment(ROOT / "experiments" / "acrobot_multi_step.yaml")

    def again(*args, **kwargs):
        raise AssertionError("a validated section was validated again")

    monkeypatch.setattr(registry, "validate", again)
    assert tuple(build_robot(loaded).joint_names) == ("pivot", "hip")
    assert registry.make_from_config("saturation", ClipSaturationConfig(tau_max=3.0)).tau_max == 3.0
    with pytest.raises(TypeError, match="not dict"):
        registry.make_from_config("saturation", {"kind": "clip", "tau_max": 3.0})  # type: ignore[arg-type]
    monkeypatch.undo()
    assert walkctl.make("saturation/clip", tau_max=3.0).tau_max == 3.0  # plain values: validated by make


def test_a_validated_section_takes_the_specs_context_defaults(monkeypatch):
    monkeypatch.setattr(registry, "_specs", dict(registry._specs))
    seen = {}

    def factory(config, **context):
        seen.update(context)
        return config

    walkctl.register("saturation", "clip_with_context", factory,
                     config="walkctl.controllers.saturation:ClipSaturationConfig", tau_max=3.0, where="default")
    from walkctl.controllers.saturation import ClipSaturationConfig

    config = ClipSaturationConfig.model_construct(kind="clip_with_context", tau_max=5.0)
    assert registry.make_from_config("saturation", config) is config and seen == {"where": "default"}
    registry.make_from_config("saturation", config, where="given")
    assert seen == {"where": "given"}
