"""Contract test over the registry's cross-product: robot x gait x controller x observer, and every metric.

Each combination is built from the shipped config blocks and walked one step on the default engine; the
walk's metrics are computed.  A combination the robot cannot support is refused before anything is
computed, with a ConfigError naming the section; a design without a solution on that gait (an LMI that is
infeasible, a theorem's condition that fails) is a DesignError naming why.  Everything else must walk its
step or end with a walk status (a fall is a result, not an error).  The parts are built once per distinct
robot, gait, controller and observer (:class:`walkctl.experiment.BuildCache`).
"""

from __future__ import annotations

import itertools
import math

import pytest
import yaml

from walkctl import registry
from walkctl.analysis.metrics import METRICS, walk_metrics
from walkctl.analysis.tracking import swing_foot_clearance
from walkctl.exceptions import ConfigError, DesignError
from walkctl.experiment import BuildCache, build, walk
from walkctl.experiment.check import trajectory_section
from walkctl.io.experiment import load_experiment

from .conftest import ROOT

#: cases of parametrized tests that take more than 2 s (measured; marked slow by tests/conftest.py, deselected by
#: the README's `python -m pytest`, run by `.ci/run`)
SLOW_CASES = frozenset({
    'test_every_combination_walks_a_step_or_is_refused_clearly[compass_gait-multi_step-extended_analytical-high_gain]',
    'test_every_combination_walks_a_step_or_is_refused_clearly[compass_gait-multi_step-lmi_prism-high_gain]',
    'test_every_combination_walks_a_step_or_is_refused_clearly[compass_gait-pseudo_passive-lmi_prism-high_gain]',
    'test_every_combination_walks_a_step_or_is_refused_clearly[five_link-five_link_pseudo_passive-analytical-high_gain]',
    'test_every_combination_walks_a_step_or_is_refused_clearly[five_link-five_link_pseudo_passive-approximate_analytical-high_gain]',
    'test_every_combination_walks_a_step_or_is_refused_clearly[five_link-five_link_pseudo_passive-extended_analytical-high_gain]',
    'test_every_combination_walks_a_step_or_is_refused_clearly[five_link-five_link_pseudo_passive-lmi_prism-high_gain]',
    'test_every_combination_walks_a_step_or_is_refused_clearly[four_link-four_link_pseudo_passive-analytical-high_gain]',
    'test_every_combination_walks_a_step_or_is_refused_clearly[four_link-four_link_pseudo_passive-approximate_analytical-high_gain]',
    'test_every_combination_walks_a_step_or_is_refused_clearly[four_link-four_link_pseudo_passive-extended_analytical-high_gain]',
    'test_every_combination_walks_a_step_or_is_refused_clearly[four_link-four_link_pseudo_passive-lmi_prism-high_gain]',
})


#: every robot table with the gaits shipped for it: trajectory blocks, and HZD gaits (configs/gaits/) by name
GAITS = {"acrobot": ["pseudo_passive", "multi_step"], "compass_gait": ["pseudo_passive", "multi_step"],
         "four_link": ["four_link_pseudo_passive", "hzd:four_link_05"],
         "five_link": ["five_link_pseudo_passive", "hzd:rabbit_075"], "three_link_torso": ["hzd:three_link_torso_05"]}
CONTROLLERS = sorted(p.stem for p in (ROOT / "configs" / "controllers").glob("*.yaml"))
OBSERVERS = sorted(p.stem for p in (ROOT / "configs" / "observers").glob("*.yaml"))
CASES = [(robot, gait, controller, observer) for robot, gaits in GAITS.items() for gait in gaits
         for controller, observer in itertools.product(CONTROLLERS, OBSERVERS)]
CACHE = BuildCache(max_entries=512)


def _kind(section: str, block: str) -> str:
    return yaml.safe_load((ROOT / "configs" / section / f"{block}.yaml").read_text(encoding="utf-8"))["kind"]


def test_every_registered_plugin_is_in_the_cross_product():
    """A new built-in controller or observer needs a config block, and so enters the test."""
    for kind, blocks in (("controller", CONTROLLERS), ("observer", OBSERVERS)):
        registered = {s.name for s in registry.list_plugins(kind) if not s.deprecated}
        assert registered <= {_kind(f"{kind}s", b) for b in blocks}, kind


def _load(robot: str, gait: str, controller: str, observer: str):
    data = {"name": f"{robot}-{gait}-{controller}-{observer}", "robot": robot, "trajectory": trajectory_section(gait),
            "controller": controller, "observer": observer, "saturation": "none",
            "simulation": {"steps": 1, "initial_error": {"velocity": 0.01, "position": 0.0},
                           "max_evaluations": 100_000}}  # one step needs 1e3-2e4; a blow-up stops at 1e5
    return load_experiment(data, source=ROOT / "experiments" / "contract.yaml")


@pytest.mark.parametrize("robot,gait,controller,observer", CASES, ids=["-".join(c) for c in CASES])
def test_every_combination_walks_a_step_or_is_refused_clearly(robot, gait, controller, observer):
    loaded = _load(robot, gait, controller, observer)
    try:
        built = build(loaded, cache=CACHE)
    except ConfigError as exc:  # the robot lacks a capability the plugin needs: named before any compute
        assert "field 'controller.kind'" in str(exc) or "field 'observer.kind'" in str(exc), str(exc)
        assert len(str(exc)) < 600
        return
    except DesignError as exc:  # a valid combination whose design has no solution on this gait
        assert str(exc), "a design error must say why"
        return
    result = walk(loaded, built)
    assert result.status in ("completed", "fell", "singular", "diverged", "no_impact", "contact_lost", "joint_limit",
                             "integration_failed"), result.message
    assert result.t.size and result.q.shape[1] == built.plant.n_dof
    assert result.tau.shape[1] == built.plant.n_inputs
    values = walk_metrics(built, result, swing_foot_clearance(built.plant, result, built.reference.period))
    assert set(values) == set(METRICS) - {"spectral_radius"}
    assert values["steps_walked"] == result.steps_completed
    if result.status != "integration_failed":  # a blow-up's last samples may hold no finite torque
        for name in ("peak_torque", "rms_torque", "rms_tracking_error"):
            assert math.isfinite(values[name]) and values[name] >= 0, (name, values[name])
