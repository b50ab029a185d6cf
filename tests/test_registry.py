"""The plugin registry: register/make/list, suggestions, entry points, and a
contract test over every registered plugin."""

from __future__ import annotations

import sys
import textwrap

import numpy as np
import pytest

import walkctl
from walkctl import registry
from walkctl.controllers.base import Controller, Saturation
from walkctl.exceptions import PluginNotFoundError
from walkctl.observers.base import Observer
from walkctl.robots.base import Robot
from walkctl.trajectories.base import Trajectory


def test_unknown_name_suggests_close_match():
    with pytest.raises(PluginNotFoundError, match="Did you mean 'analytical'"):
        walkctl.make("controller", "analytycal")


def test_register_make_list_roundtrip(monkeypatch):
    monkeypatch.setattr(registry, "_specs", dict(registry._specs))
    walkctl.register("saturation", "clip_at_3", "walkctl.controllers.saturation:ClipSaturation", tau_max=3.0)
    assert "clip_at_3" in [s.name for s in walkctl.list("saturation")]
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
        from walkctl.config import Strict
        import walkctl

        class ConstantConfig(Strict):
            kind: Literal["constant_torque"] = "constant_torque"
            value: float = 0.0

        class ConstantTorque:
            def __init__(self, robot, reference=None, value=0.0):
                self.value = value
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
    ctrl = walkctl.make("controller", "constant_torque", robot=walkctl.make("robot", "acrobot"), value=1.5)
    assert ctrl.torque(0.0, np.zeros(2), np.zeros(2))[0] == 1.5

    from walkctl.io.experiment import load_experiment

    exp = tmp_path / "exp.yaml"
    exp.write_text("robot: {kind: acrobot}\ntrajectory: {kind: pseudo_passive}\n"
                   "controller: {kind: constant_torque, value: 2.0}\n")
    loaded = load_experiment(exp)
    assert loaded.config.controller.value == 2.0
    sys.modules.pop("walkctl_demo_plugin", None)


# ---------------------------------------------------------------- contract
def _defaults(spec) -> dict:
    model = spec.config_model()
    return {} if model is None else model().model_dump(exclude={"kind"})


@pytest.fixture(scope="module")
def deps():
    robot = walkctl.make("robot", "acrobot")
    reference = walkctl.make("trajectory", "pseudo_passive", robot=robot)
    return robot, reference


@pytest.mark.parametrize("spec", registry.list(), ids=lambda s: s.id)
def test_every_registered_plugin_builds_and_honours_its_protocol(spec, deps):
    robot, reference = deps
    params = _defaults(spec)
    if spec.kind == "robot":
        obj = walkctl.make("robot", spec.name, **params)
        assert isinstance(obj, Robot)
        q = np.concatenate(([0.2, np.pi - 0.4], np.full(obj.n_dof - 2, 0.1)))
        qd = np.concatenate(([1.0, -0.5], np.full(obj.n_dof - 2, 0.3)))
        assert np.all(np.linalg.eigvalsh(obj.mass_matrix(q)) > 0)
        qp, qdp = obj.impact_map(q, qd)
        assert qp.shape == q.shape and qdp.shape == qd.shape
        assert obj.joint_positions(q).shape == (obj.n_dof + 1, 2)
    elif spec.kind == "trajectory":
        robot_kind = getattr(spec.config_model(), "robots", ("acrobot",))[0]
        walker = walkctl.make("robot", robot_kind)
        obj = walkctl.make("trajectory", spec.name, robot=walker, **params)
        assert isinstance(obj, Trajectory)
        q0, qd0 = obj.initial_state()
        assert obj.full_state(0.0).shape == (2 * walker.n_dof,) and obj.period > 0 and obj.t_max >= obj.period
        assert np.all(np.isfinite(obj.mu(np.linspace(0, obj.period, 5))))
    elif spec.kind == "controller":
        obj = walkctl.make("controller", spec.name, robot=robot, reference=reference, **params)
        assert isinstance(obj, Controller)
        q0, qd0 = reference.initial_state()
        tau = obj.torque(0.0, q0, qd0)
        assert tau.shape == (robot.n_inputs,) and np.all(np.isfinite(tau))
        assert obj.describe()["kind"] == spec.name
    elif spec.kind == "observer":
        obj = walkctl.make("observer", spec.name, robot=robot, model=robot, reference=reference, **params)
        assert isinstance(obj, Observer)
        q0, qd0 = reference.initial_state()
        obj.latch(0.0, q0, qd0)
        z0 = obj.initial_state(0.0, q0, qd0)
        assert z0.shape == (obj.n_states,)
        qh, qdh = obj.estimate(0.0, q0, qd0, z0)
        assert qh.shape == q0.shape and qdh.shape == qd0.shape
        assert obj.derivative(0.0, q0, qd0, z0, np.zeros(robot.n_inputs)).shape == (obj.n_states,)
        assert obj.impact(q0, qd0, z0).shape == (obj.n_states,)
        assert obj.describe()["kind"] == spec.name
    elif spec.kind == "saturation":
        obj = walkctl.make("saturation", spec.name, **params)
        assert isinstance(obj, Saturation)
        assert obj.apply(np.array([1e6])).shape == (1,)
    elif spec.kind == "sensor":
        obj = walkctl.make("sensor", spec.name, **params)
        q0, qd0 = reference.initial_state()
        obj.latch(0.0, q0, qd0)
        assert np.isfinite(obj.read(q0, qd0)) and obj.describe()["kind"] == spec.name
    else:  # pragma: no cover - a new kind must get a contract here
        pytest.fail(f"no contract for plugin kind {spec.kind}")
