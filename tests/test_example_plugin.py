"""The example plugin of docs/plugins.md (examples/walkctl_hip_pd): registered through its entry point, it runs on
both engines, its kernel gives the torques of its Python oracle, and it passes ``walkctl check-plugin``."""

from __future__ import annotations

import dataclasses
import sys
import tomllib

import numpy as np
import pytest

import walkctl
from walkctl import registry
from walkctl.experiment import build, initial_state, simulation_options, start_time
from walkctl.io.experiment import load_experiment
from walkctl.simulation import simulate_walk

from .conftest import ROOT

EXAMPLE = ROOT / "examples" / "walkctl_hip_pd"


@pytest.fixture
def hip_pd(tmp_path, monkeypatch):
    """The example installed as a distribution with its entry point (as ``pip install`` would)."""
    dist = tmp_path / "walkctl_hip_pd-0.1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: walkctl-hip-pd\nVersion: 0.1.0\n")
    entry_points = tomllib.loads((EXAMPLE / "pyproject.toml").read_text())["project"]["entry-points"]
    lines = [f"{name} = {value}" for name, value in entry_points["walkctl.plugins"].items()]
    (dist / "entry_points.txt").write_text("[walkctl.plugins]\n" + "\n".join(lines) + "\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.syspath_prepend(str(EXAMPLE))
    monkeypatch.setattr(registry, "_specs", dict(registry._specs))
    monkeypatch.setattr(registry, "_plugins_loaded", False)
    yield
    sys.modules.pop("walkctl_hip_pd", None)


def test_the_example_plugin_walks_on_both_engines_with_the_same_torques(hip_pd):
    assert "hip_pd" in [spec.name for spec in walkctl.list_plugins("controller")]
    loaded = load_experiment(ROOT / "experiments" / "acrobot_multi_step.yaml",
                             ["controller={kind: hip_pd, kp: 300, kd: 30}"])
    built = build(loaded)
    q0, qd0 = initial_state(loaded, built)
    runs = {}
    for engine in ("scipy", "compiled"):
        opts = dataclasses.replace(simulation_options(loaded, built, 2), engine=engine, rtol=1e-11, atol=1e-11)
        runs[engine] = simulate_walk(built.plant, built.controller, built.saturation, q0, qd0, opts,
                                     built.linearization, t_start=start_time(loaded, built.reference))
        assert runs[engine].info["engine"] == engine
    a, b = runs["scipy"], runs["compiled"]
    assert (a.status, a.steps_completed) == (b.status, b.steps_completed)
    np.testing.assert_allclose(b.impacts.t, a.impacts.t, atol=1e-8)
    # the kernel's torque at the compiled walk's samples is the Python law's (at the controller's clock, which
    # stops at simulation.hold_after * T)
    clock_end = simulation_options(loaded, built, 2).controller_clock_end
    python = np.array([built.controller.oracle_torque(min(t, clock_end), q, qd)[0]
                       for t, q, qd in zip(b.t_step, b.q, b.qd)])
    np.testing.assert_allclose(b.tau_requested[:, 0], python, rtol=1e-12, atol=1e-9)


@pytest.mark.slow
def test_the_example_plugin_passes_check_plugin(hip_pd):
    """The checker of the docs' recipe on the example: config, protocol, layout, docstring, kernel vs oracle
    (on the two-joint robots it accepts; the others refuse it before anything is computed)."""
    report = walkctl.check_plugin("hip_pd", states=200)
    assert report.passed, report.summary()
    refused = [c for c in report.checks if c.name.endswith("refused")]
    assert {c.name.split("/")[0] for c in refused} == {"four_link", "five_link", "three_link_torso"}, report.summary()
