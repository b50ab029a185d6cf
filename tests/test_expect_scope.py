"""``expect:`` is judged only for the experiment the file describes: a ``--set`` of the output options or of
``simulation.steps`` keeps it judged (on the expectation's own steps), any other says "not judged"."""

from __future__ import annotations

from pathlib import Path

import pytest

from walkctl.experiment import run_simulation
from walkctl.io.experiment import expect_not_judged, expectation_line, load_experiment
from walkctl.io.results import read_walk
from walkctl.report.run_page import _verdict

ROOT = Path(__file__).resolve().parents[1]
MULTI = ROOT / "experiments" / "acrobot_multi_step.yaml"  # expect: walks (20 steps, feasibly)
FALLS = ROOT / "experiments" / "chapter5_analytical.yaml"  # expect: falls in step 3 after 2 completed steps


def test_which_overrides_keep_the_expectation() -> None:
    assert expect_not_judged([]) is None
    assert expect_not_judged(["simulation.steps=5", "output.figures=false", "output.path=x.h5"]) is None
    assert expect_not_judged(["output={path: y.h5}"]) is None
    assert expect_not_judged(["simulation.steps=5", "controller.theta=15"]) == "controller.theta"
    assert expect_not_judged(["simulation.max_step_time=2"]) == "simulation.max_step_time"
    assert expect_not_judged(["robot=compass_gait"]) == "robot"
    assert expect_not_judged(["simulation={steps: 3}"]) == "simulation"  # a whole section may change anything


def test_a_shorter_walk_is_judged_on_the_expectations_steps() -> None:
    loaded = load_experiment(MULTI, ["simulation.steps=3"])
    assert loaded.config.simulation.steps == 3 and loaded.expect_steps() == 20
    line = expectation_line(loaded, "completed", 3, 3)
    assert line == ("expected: walks 3 steps (of the 20 steps the expectation is for); walked 3 steps: "
                    "as expected")
    # a fall in the first of those 3 steps is judged against the file's expectation too: NOT as expected
    assert "NOT as expected" in expectation_line(loaded, "singular", 0, 3)
    assert "fell in step 1 after 0 completed steps (singular)" in expectation_line(loaded, "singular", 0, 3)


def test_another_set_is_not_judged() -> None:
    loaded = load_experiment(MULTI, ["controller.theta=12"])
    line = expectation_line(loaded, "singular", 1, 20)
    assert line.startswith("expect: not judged: --set changed controller.theta") and "NOT as expected" not in line
    assert expectation_line(load_experiment(MULTI, ["expect=null"]), "completed", 20, 20) is None


def test_a_fall_expected_in_step_3() -> None:
    loaded = load_experiment(FALLS)
    line = expectation_line(loaded, "singular", 2, loaded.config.simulation.steps)
    assert line == ("expected: falls in step 3 after 2 completed steps (singular); fell in step 3 after 2 "
                    "completed steps (singular): as expected")
    assert "walked 1 step:" in expectation_line(load_experiment(MULTI, ["simulation.steps=1"]), "completed", 1, 1)


@pytest.mark.slow
def test_the_page_says_not_judged(tmp_path: Path) -> None:
    changed = run_simulation(load_experiment(MULTI, ["controller.theta=12", "simulation.steps=2"]),
                             output=tmp_path / "changed.h5")
    line, _ = _verdict(read_walk(changed.path))
    assert "expect: not judged: --set changed controller.theta" in line and "as expected" not in line
    shorter = run_simulation(load_experiment(MULTI, ["simulation.steps=2"]), output=tmp_path / "short.h5")
    line, _ = _verdict(read_walk(shorter.path))
    assert "(of the 20 steps the expectation is for); walked 2 steps feasibly: as expected" in line
