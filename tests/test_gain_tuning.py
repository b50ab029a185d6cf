"""``walkctl tune-gains`` (:mod:`walkctl.studies.gain_tuning`): the gentlest time-scale gain with which the robot
walks feasibly and whose Poincaré map is stable; bad input refused before any walk."""

from __future__ import annotations

import pytest

from walkctl import registry
from walkctl.controllers.base import TimeScale
from walkctl.exceptions import ConfigError
from walkctl.io.experiment import load_experiment
from walkctl.studies.gain_tuning import time_scale_of, tune_gains, variant

from .conftest import ROOT, run_cli


def test_every_declared_time_scale_runs_from_gentle_to_aggressive_within_its_fields_bounds():
    """Each grid value is accepted by the field (the loader validates it), and the first is the gentlest."""
    declared = {}
    for spec in registry.list_plugins("controller"):
        scale = getattr(spec.config_model(), "time_scale", None)
        if isinstance(scale, TimeScale):
            declared[spec.name] = scale
            model = spec.config_model()
            for value in scale.grid:
                model.model_validate({"kind": spec.name, scale.field: value})
    assert {"analytical": "theta", "hzd": "epsilon", "lmi": "decay_rate"}.items() <= \
        {k: v.field for k, v in declared.items()}.items()
    with pytest.raises(ValueError, match="gentlest"):
        TimeScale("theta", "larger", (10.0, 5.0), "1/s")
    with pytest.raises(ValueError, match="gentlest"):
        TimeScale("epsilon", "smaller", (0.1, 0.5), "s")


def test_a_variant_changes_only_the_gain_and_the_steps():
    loaded = load_experiment(ROOT / "experiments" / "four_link_hzd.yaml")
    v = variant(loaded, "epsilon", 0.2, 7)
    assert v.config.controller.epsilon == 0.2 and v.config.simulation.steps == 7
    assert v.config.trajectory.model_dump() == loaded.config.trajectory.model_dump()
    assert v.config.robot.model_dump() == loaded.config.robot.model_dump()
    assert v.source == loaded.source
    # what the file left unset stays unset: the study's walks stop at every condition, as a sweep's do
    from walkctl.experiment.run import study_stop_on

    assert study_stop_on(v) == study_stop_on(loaded) and "torque" in study_stop_on(v)
    with pytest.raises(ConfigError, match="controller.epsilon"):
        variant(loaded, "epsilon", -1.0, 7)


def test_a_law_without_a_time_scale_is_refused_naming_those_with_one():
    loaded = load_experiment(ROOT / "experiments" / "compass_gait_passive.yaml")
    with pytest.raises(ConfigError, match="analytical \\(theta\\).*hzd \\(epsilon\\)"):
        time_scale_of(loaded)


@pytest.mark.parametrize("args, expected", [
    (("compass_gait_passive.yaml",), "has no time-scale gain"),
    (("four_link_hzd.yaml", "--values", "0.1,x"), "--values"),
    (("four_link_hzd.yaml", "--values", "0.1,-1"), "greater than 0"),
    (("nowhere.yaml",), "no such experiment file"),
])
def test_tune_gains_refuses_bad_input(args, expected):
    code, out = run_cli("tune-gains", str(ROOT / "experiments" / args[0]), *args[1:])
    assert code == 2 and expected in out, out


@pytest.mark.slow
def test_the_hzd_law_is_tuned_where_the_full_map_becomes_stable():
    """On the 4-link's HZD gait: epsilon = 0.2 s walks 20 steps feasibly, but its full-order Poincaré map is
    unstable (measured spectral radius 2.80: the outputs converge too slowly for the impacts); 0.1 s is the
    gentlest stable one of the two, and its spectral radius is near delta^2 = 0.634 of the restricted map, as
    hybrid zero dynamics predicts for a fast enough law (docs/hzd.md: within 0.05 at epsilon = 0.1)."""
    loaded = load_experiment(ROOT / "experiments" / "four_link_hzd.yaml")
    found = tune_gains(loaded, values=(0.1, 0.2), steps=20)
    assert [t.value for t in found.trials] == [0.2, 0.1]  # the gentlest first
    gentle, fast = found.trials
    assert gentle.walks and gentle.converged and gentle.spectral_radius > 1.0
    assert found.chosen is not None and found.chosen.value == 0.1
    assert abs(found.chosen.spectral_radius - 0.634) < 0.05
    assert found.window == (0.2, 0.1)


@pytest.mark.slow
def test_tune_gains_on_the_command_line_prints_the_table_and_the_choice():
    code, out = run_cli("tune-gains", str(ROOT / "experiments" / "four_link_hzd.yaml"), "--values", "0.1,0.5",
                        "--steps", "20", "--no-poincare")
    assert code == 0, out
    assert "chosen: --set controller.epsilon=0.1" in out and "walks feasibly for epsilon from 0.1 to 0.1" in out
