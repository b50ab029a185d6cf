"""Where a fallen walk ends (issue 16): its last sample and ``x_final`` are the state at the fall event.

* every fall status, on both engines: the last sample is ``x_final``, and a guard's fall ends on its guard;
* ``diverged``: an unsaturated walk near the singular set of its law (the basin sweep's corner, q1 - 0.1 rad,
  qd1 - 1.5 rad/s at T/2) ran on to the singular set with rates of 2.5e5 rad/s and 1.9e14 N m; it now ends
  where a rate reaches ``simulation.max_joint_rate``, the same state on both engines;
* ``integration_failed`` by the evaluation budget: both engines end at the last accepted step within the
  budget (the scipy engine ended at the state where its last solve began, 0.19 s earlier than the compiled
  engine, whose last sample was extrapolated with the rejected step's size);
* a law undefined past some instant (``SingularityError`` in the scipy engine) ends the walk at the last
  accepted step before it, with its samples (it ended at the step's start, dropping them).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from walkctl.exceptions import SingularityError
from walkctl.experiment.run import initial_state, push_events, simulation_options, start_time
from walkctl.simulation import simulate_walk

from .conftest import built_experiment

#: cases of parametrized tests that take more than 2 s (measured; marked slow by tests/conftest.py, deselected by
#: the README's `python -m pytest`, run by `.ci/run`)
SLOW_CASES = frozenset({
    'test_a_fall_ends_at_its_event_on_both_engines[no_impact]',
})


# unsaturated, as the basin sweep was run before the experiment took the robot's actuator limit
BASIN = ("acrobot_multi_step", "saturation=none", "simulation.steps=20", "simulation.start_phase=0.5",
         "simulation.initial_error.velocity=0.0")

#: status -> (experiment, overrides): a real walk of the shipped configurations that ends so
FALLS = {
    "fell": ("acrobot_multi_step", ("saturation={kind: clip, tau_max: 2.0}", "simulation.initial_error.velocity=0.2")),
    "singular": ("chapter5_analytical", ("simulation.steps=3",)),
    "no_impact": ("chapter4_pseudo_passive", ()),
    "diverged": (BASIN[0], BASIN[1:] + ("simulation.initial_error.offsets.q_pivot=-0.1",
                                        "simulation.initial_error.offsets.qd_pivot=-1.5")),
    "integration_failed": ("acrobot_multi_step", ("saturation=none", "simulation.max_evaluations=1500",
                                                  "simulation.steps=2")),
}


def _walk(name: str, overrides: tuple[str, ...], engine: str, controller=None):
    loaded, built = built_experiment(name, *overrides)
    opts = dataclasses.replace(simulation_options(loaded, built), engine=engine)
    q0, qd0 = initial_state(loaded, built)
    res = simulate_walk(built.plant, controller or built.controller, built.saturation, q0, qd0, opts,
                        built.linearization, t_start=start_time(loaded, built.reference),
                        pushes=push_events(loaded, built.reference), observer=built.observer)
    return built, opts, res


def _last_sample_is_the_end_state(res, n: int) -> None:
    np.testing.assert_allclose(np.concatenate((res.q[-1], res.qd[-1])), res.x_final[:2 * n], rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("status", sorted(FALLS))
def test_a_fall_ends_at_its_event_on_both_engines(status):
    name, overrides = FALLS[status]
    runs = {e: _walk(name, overrides, e) for e in ("compiled", "scipy")}
    built, opts, a = runs["scipy"]
    b = runs["compiled"][2]
    n = built.plant.n_dof
    for res in (a, b):
        assert res.status == status, res.message
        _last_sample_is_the_end_state(res, n)
        q, qd = res.x_final[:n], res.x_final[n:2 * n]
        if status == "fell":
            assert built.plant.hip_height(q) == pytest.approx(opts.min_hip_height, abs=1e-9)
        elif status == "singular":
            assert abs(built.linearization.singularity_measure(q)) == pytest.approx(1e-5, rel=1e-6)
        elif status == "diverged":
            assert np.abs(qd).max() == pytest.approx(opts.max_joint_rate, rel=1e-9)
        elif status == "no_impact":
            assert res.t_step[-1] == pytest.approx(opts.step_limit, abs=1e-12)
        assert np.abs(qd).max() <= opts.max_joint_rate * (1 + 1e-9)  # no sample of a blow-up
    # at the experiments' rtol 1e-9 the engines differ by up to 2.4e-7 s (tests/test_compiled.py)
    assert (a.steps_completed, a.t[-1]) == (b.steps_completed, pytest.approx(b.t[-1], abs=1e-6))
    np.testing.assert_allclose(b.x_final[:2 * n], a.x_final[:2 * n], rtol=0, atol=1e-4 * max(1, np.abs(a.x_final).max()))


def test_a_runaway_ends_where_a_rate_reaches_the_bound_with_readable_torques():
    built, opts, res = _walk(FALLS["diverged"][0], FALLS["diverged"][1], "compiled")
    assert "a joint rate reached 1000 rad/s" in res.message and "simulation.max_joint_rate" in res.message
    assert np.abs(res.tau[-1]).max() < 1e8  # 1.9e14 N m at the singular set it used to run on to
    slower = _walk(FALLS["diverged"][0], FALLS["diverged"][1] + ("simulation.max_joint_rate=200",), "compiled")[2]
    assert slower.status == "diverged" and slower.t[-1] < res.t[-1]
    assert np.abs(slower.qd[-1]).max() == pytest.approx(200.0, rel=1e-9)


def test_the_evaluation_budget_ends_both_engines_at_the_same_accepted_step():
    name, overrides = FALLS["integration_failed"]
    a = _walk(name, overrides, "scipy")[2]
    b = _walk(name, overrides, "compiled")[2]
    assert "more than 1,500 right-hand-side evaluations" in a.message
    assert a.nfev == b.nfev and a.t.shape == b.t.shape  # the same steps, to their rounding (3e-9 s at rtol 1e-9)
    np.testing.assert_allclose(b.t, a.t, rtol=0, atol=1e-8)
    np.testing.assert_allclose(b.x_final, a.x_final, rtol=0, atol=1e-7)


class _UndefinedAfter:
    """The built law, raising SingularityError from controller time ``t_bad`` on (a Python-only plugin: scipy)."""

    def __init__(self, inner, t_bad: float):
        self.inner, self.t_bad = inner, t_bad

    def torque(self, t, q, qd):
        if t >= self.t_bad:
            raise SingularityError(f"undefined from t = {self.t_bad}")
        return self.inner.torque(t, q, qd)


def test_a_law_undefined_from_some_instant_ends_at_the_last_step_before_it():
    loaded, built = built_experiment("acrobot_multi_step")
    t_bad = 0.3
    _, _, res = _walk("acrobot_multi_step", (), "auto", controller=_UndefinedAfter(built.controller, t_bad))
    assert res.info["engine"] == "scipy"
    assert res.status == "integration_failed" and "the law is undefined there: undefined from t = 0.3" in res.message
    assert t_bad - 1e-2 < res.t[-1] < t_bad  # its samples are kept, up to the last accepted step
    _last_sample_is_the_end_state(res, built.plant.n_dof)
    # the same walk without the undefined law passes through that state
    full = _walk("acrobot_multi_step", ("simulation.steps=1",), "scipy")[2]
    i = np.searchsorted(full.t, res.t[-2])
    np.testing.assert_allclose(res.q[-2], full.q[i], atol=1e-6)
