"""Every shipped experiment does what its ``expect:`` field says, at its full length (``simulation.steps``).

``expect`` is the one statement of what an experiment shows (walks N steps, or falls after k steps and
how, and why); ``walkctl simulate`` prints it beside the outcome.  The compiled engine makes the full
length affordable here (tests/test_compiled.py shows it walks as the scipy engine does).
"""

from __future__ import annotations

import pytest

from walkctl.analysis.feasibility import judge
from walkctl.experiment import walk

from .conftest import ROOT, built_experiment

#: cases of parametrized tests that take more than 2 s (measured; marked slow by tests/conftest.py, deselected by
#: the README's `python -m pytest`, run by `.ci/run`)
SLOW_CASES = frozenset({
    'test_experiment_does_what_it_expects[acrobot_reduced_observer_thesis_gains]',
    'test_experiment_does_what_it_expects[five_link_pseudo_passive]',
    'test_experiment_does_what_it_expects[four_link_high_gain_observer]',
    'test_experiment_does_what_it_expects[four_link_multi_step]',
    'test_experiment_does_what_it_expects[four_link_pseudo_passive]',
})


EXPERIMENTS = sorted((ROOT / "experiments").glob("*.yaml"))


@pytest.mark.parametrize("path", EXPERIMENTS, ids=lambda p: p.stem)
def test_experiment_does_what_it_expects(path):
    # the compiled engine asked for by name: it raises if a shipped plugin had no kernel (engine auto would run
    # a short walk on the scipy engine while the engine is not in the cache)
    loaded, built = built_experiment(path.stem, "simulation.engine=compiled")
    expect = loaded.config.expect
    assert expect is not None, f"{path.name} has no expect: field"
    res = walk(loaded, built)
    assert res.info["engine"] == "compiled"
    steps = loaded.config.simulation.steps
    verdict = judge(built.plant, res, built.reference.period, loaded.config.feasibility)
    ok, sentence = expect.verdict(res.status, res.steps_completed, steps, steps, verdict)
    assert ok, f"{path.name}: {sentence}: {res.message}; {verdict.verdict()}"


@pytest.mark.parametrize("outcome,steps_walked,status,result,ok", [
    ("walks", None, None, ("completed", 10), True),
    ("walks", None, None, ("singular", 3), False),
    ("falls", 3, "singular", ("singular", 3), True),
    ("falls", 3, "singular", ("no_impact", 3), False),
    ("falls", 3, None, ("completed", 10), False),
])
def test_the_verdict(outcome, steps_walked, status, result, ok):
    from walkctl.io.schema import Expect

    e = Expect(outcome=outcome, steps_walked=steps_walked, status=status, why="a test")
    assert e.verdict(*result, 10, 10)[0] is ok
    # the first 2 steps of a walk expected to fall after 3 must walk
    assert e.verdict("completed", 2, 2, 10)[0] is (outcome == "walks" or steps_walked == 3)


def test_the_verdict_of_feasibility():
    """``walks`` needs a feasible walk; ``infeasible`` a completed one that is not, with the condition named."""
    from walkctl.analysis.feasibility import Feasibility, Violation, not_judged
    from walkctl.io.schema import Expect

    ok = Feasibility(("torque",), (), True)
    bad = Feasibility(("torque", "friction"), (Violation("friction", 0, 0.2, 0.2, 0.7, 0.6, ""),
                                               Violation("torque", 0, 0.0, 0.0, 91.0, 39.0, "N m", "hip")), True)
    walks = Expect(outcome="walks", why="a test")
    assert walks.verdict("completed", 10, 10, 10, ok)[0]
    assert not walks.verdict("completed", 10, 10, 10, bad)[0]
    assert walks.verdict("completed", 10, 10, 10, not_judged())[0]  # not judged: the old meaning
    assert bad.first is not None and bad.first.condition == "torque"  # the earliest, t = 0
    assert Expect(outcome="infeasible", violation="torque", why="a test").verdict("completed", 10, 10, 10, bad)[0]
    assert not Expect(outcome="infeasible", violation="friction", why="a").verdict("completed", 10, 10, 10, bad)[0]
    assert not Expect(outcome="infeasible", why="a test").verdict("completed", 10, 10, 10, ok)[0]
    assert not Expect(outcome="infeasible", why="a test").verdict("singular", 3, 10, 10, bad)[0]


def test_the_readme_experiment_is_valid_and_its_gains_hold():
    """The experiment file shown in the README loads as written, and its explicit gains satisfy (5.19)-(5.20)
    (the README's gains once failed (5.20): simulate printed FAILS and walked on)."""
    import re

    import yaml

    from walkctl.experiment import build
    from walkctl.io.experiment import load_experiment

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    block = next(b for b in re.findall(r"```yaml\n(.*?)```", text, re.S) if b.startswith("name: "))
    config = yaml.safe_load(block)
    loaded = load_experiment(config, source=ROOT / "experiments" / "readme.yaml")
    built = build(loaded)
    theorem = built.controller.describe()["theorem_5_3_1"]
    assert config["controller"]["gains"] == list(built.controller.describe()["gains"])
    assert theorem["holds_519"] and theorem["holds_520"] and theorem["holds"]
    assert built.conditions_used is not None and "FAILS" not in built.conditions_used.summary()
