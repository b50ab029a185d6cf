"""The numbers of walkctl 0.1.0 still come out: every experiment's walk, and the Poincaré fixed points.

``tests/data/regression_0.1.0.json`` was recorded with walkctl 0.1.0 (commit 7e25c64, the hand-written
Acrobot and 4-link models) before the robots became tables.  Tolerances, and why:

* walks that complete: final state (plant and observer) and impact times to 1e-7 relative to their size;
  on the scipy engine over 3 steps (``walks_short``, recorded with 0.1.0 too: 10 of its steps take 30 s of
  the suite's two minutes), on the compiled engine over 10.
  10x rtol (1e-8) is below what these walks can reproduce: perturbing the initial velocity of walkctl 0.1.0's
  own runs by 1e-13 (relative) moved their results by up to 3.9e-8 (impact times of
  chapter5_approximate_analytical) and 1.4e-8 (final state of four_link_pseudo_passive); the adaptive step
  sequence amplifies any rounding difference to about the integration error.  The differences measured
  against 0.1.0 are 3e-8 to 6e-8.  The LMI designs reuse the gain recorded then, because a new solve differs
  by the interior-point solver's tolerance (about 4e-5 relative in K);
* falls: the same status and number of steps; the impact times before the fall and the fall time to 1e-6 s
  (the walk is diverging: the same 1e-13 perturbation moved 0.1.0's chapter5_analytical by 2.8e-7 s).
  chapter5_tilde_analytical's fall is not reproducible at rtol 1e-9 at all (below): it is compared with
  0.1.0 at rtol 1e-12, atol 1e-13 (``walks_tight`` in the data file), impact and fall times to 1e-8 s;
* the compiled engine (``simulation.engine: compiled``): the same status and steps, and for walks that
  complete the impact times to 1e-6 s.  It takes other step sizes wherever its rounding differs from
  scipy's by an ulp (numpy's dot products in the Runge-Kutta stages), which these walks amplify as above.
  A fall is a diverging trajectory, and its times are not reproducible at rtol 1e-9: chapter5_tilde_analytical
  requests +-1600 N m against a 15 N m limit, and where the clipped torque flips sign (t = 0.796 s) a
  difference of 2e-7 becomes 8e-2, so its first impact moves by 1.5 ms.  That the engines integrate the same
  equations is shown at tight tolerances in ``tests/test_compiled.py`` (there the two agree to 5e-11);
* Poincaré, on both engines: the fixed point to 1e-8, and the eigenvalues to 2e-5 or twice their change
  between the Jacobian's two step sizes, whichever is larger.  They come from central-difference Jacobians
  whose entries carry the integration noise rtol/h ~ 1e-7, amplified by the eigenvalues' conditioning, and
  that noise is a different draw on every CPU: with numpy's Haswell BLAS kernels (an AMD EPYC runs them)
  acrobot_pseudo_passive's eigenvalues are 5.9e-5 from 0.1.0's on the compiled engine (1.1e-7 with the
  SkylakeX kernels of the recording machine).  The change between the step sizes h = 1e-5 and 1e-6
  measures that noise on the machine at hand (the smaller step's is ten times larger): 7.5e-5 there, so
  the deviation was 0.79 of it; the reduced observer, 5.9e-6 of 2.8e-5.  The two engines' eigenvalues
  differ by less than that change too (reduced observer: 3.8e-6 between engines, 8.8e-6 between step sizes).

Two walks differ from 0.1.0 on purpose (docs/observers.md):

* four_link_high_gain_observer runs 0.1.0's observer, ``observer.dynamics: embedded`` (the default now adds
  the robot's own dynamics off the knee constraints, and walks);
* chapter5_tilde_analytical: 0.1.0 integrated the tilde law (5.57) through the zero of its divisor mu_bar2 on
  the reference's continuation (t = 0.8019 s, the clipped torque flipping sign) and landed at 0.8747 s. The
  law is undefined there, and the step now ends at that zero as ``controller_singular``: the test checks the
  time against the zero and that it comes before 0.1.0's impact.
"""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

from walkctl.experiment import build, poincare_analysis, walk
from walkctl.io.experiment import load_experiment

from .conftest import ROOT

#: cases of parametrized tests that take more than 2 s (measured; marked slow by tests/conftest.py, deselected by
#: the README's `python -m pytest`, run by `.ci/run`)
SLOW_CASES = frozenset({
    'test_poincare_fixed_point_and_eigenvalues_of_walkctl_010[acrobot_multi_step-scipy]',
    'test_poincare_fixed_point_and_eigenvalues_of_walkctl_010[acrobot_pseudo_passive-scipy]',
    'test_poincare_fixed_point_and_eigenvalues_of_walkctl_010[acrobot_reduced_observer-scipy]',
    'test_walk_gives_the_numbers_of_walkctl_010[acrobot_high_gain_observer-scipy]',
    'test_walk_gives_the_numbers_of_walkctl_010[acrobot_reduced_observer-scipy]',
    'test_walk_gives_the_numbers_of_walkctl_010[acrobot_reduced_observer_lowest_gains-scipy]',
    'test_walk_gives_the_numbers_of_walkctl_010[chapter4_multi_step-scipy]',
    'test_walk_gives_the_numbers_of_walkctl_010[chapter4_pseudo_passive-scipy]',
    'test_walk_gives_the_numbers_of_walkctl_010[chapter5_approximate_analytical-scipy]',
    'test_walk_gives_the_numbers_of_walkctl_010[chapter5_extended_analytical-compiled]',
    'test_walk_gives_the_numbers_of_walkctl_010[chapter5_extended_analytical-scipy]',
    'test_walk_gives_the_numbers_of_walkctl_010[four_link_high_gain_observer-compiled]',
    'test_walk_gives_the_numbers_of_walkctl_010[four_link_high_gain_observer-scipy]',
    'test_walk_gives_the_numbers_of_walkctl_010[four_link_pseudo_passive-compiled]',
    'test_walk_gives_the_numbers_of_walkctl_010[four_link_pseudo_passive-scipy]',
})


RECORDED = json.loads((ROOT / "tests" / "data" / "regression_0.1.0.json").read_text())
#: Poincaré analyses run here (the 8-D ones of the high-gain observer and the 4-link take minutes on the scipy
#: engine; their fixed points and eigenvalues agreed to 1.6e-9 and 6e-5 when measured, see the closing note)
POINCARE = ("acrobot_multi_step", "acrobot_pseudo_passive", "compass_gait_passive", "acrobot_reduced_observer")


def _load(name: str, overrides: list[str]):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        return load_experiment(ROOT / "experiments" / f"{name}.yaml", overrides)


#: 0.1.0's behaviour where the default changed since
OLD_BEHAVIOUR = {"four_link_high_gain_observer": ["observer.dynamics=embedded"],
                 # 0.1.0 walked it unsaturated; it now clips at the Acrobot's 39 N m actuator
                 "acrobot_multi_step": ["saturation=none"]}
#: walks that now end at the zero of their law's divisor mu_bar2, before 0.1.0's next impact
CONTROLLER_SINGULAR = ("chapter5_tilde_analytical",)
#: 0.1.0's falls that ended inside a blow-up, qd_hip = -2.76e7 and -2.63e7 rad/s in its x_final (the "-2.8e7
#: rad/s" of issue 16): they now end where a joint rate reaches simulation.max_joint_rate, in the same step, earlier
DIVERGED = ("chapter4_pseudo_passive", "four_link_high_gain_observer")


def _overrides(rec: dict, engine: str, name: str = "") -> list[str]:
    gain = [f"controller.gain={json.dumps(rec['lmi_gain'])}"] if "lmi_gain" in rec else []
    # 0.1.0 ran the controllers on the reference's continuation past T
    return [*gain, f"simulation.engine={engine}", "simulation.reference_end=continue", *OLD_BEHAVIOUR.get(name, [])]


#: walks whose numbers at the experiment's rtol 1e-9 depend on the rounding of the design and the integrator
ILL_CONDITIONED = set(RECORDED.get("walks_tight", {}))


@pytest.mark.parametrize("engine", ["scipy", "compiled"])
@pytest.mark.parametrize("name", sorted(RECORDED["walks"]))
def test_walk_gives_the_numbers_of_walkctl_010(name, engine):
    rec = RECORDED["walks"][name]
    tight = name in ILL_CONDITIONED
    if tight:
        rec = RECORDED["walks_tight"][name]
    elif engine == "scipy" and name in RECORDED["walks_short"]:
        rec = {**rec, **RECORDED["walks_short"][name]}
    tolerances = [f"simulation.rtol={rec['rtol']}", f"simulation.atol={rec['atol']}"] if tight else []
    loaded = _load(name, _overrides(rec, engine, name) + tolerances)
    built = build(loaded)
    res = walk(loaded, built, steps=rec["steps"])
    assert res.info["engine"] == engine
    if name in CONTROLLER_SINGULAR:
        assert (res.status, res.steps_completed) == ("controller_singular", 0), res.message
        assert float(res.t[-1]) == pytest.approx(built.controller_horizon, abs=1e-12)
        assert built.controller_horizon < rec["impact_t"][0]
        return
    if name in DIVERGED:
        assert (res.status, res.steps_completed) == ("diverged", rec["steps_completed"]), res.message
        assert rec["t_end"] - 1e-2 < float(res.t[-1]) < rec["t_end"]
        assert np.abs(res.qd[-1]).max() == pytest.approx(1000.0, rel=1e-9)
        np.testing.assert_allclose(res.impacts.t, rec["impact_t"], rtol=0, atol=1e-5)  # compiled: 1.5e-6 s
        return
    assert (res.status, res.steps_completed) == (rec["status"], rec["steps_completed"]), res.message
    if tight:
        np.testing.assert_allclose(res.impacts.t, rec["impact_t"], rtol=0, atol=1e-8)
        assert float(res.t[-1]) == pytest.approx(rec["t_end"], abs=1e-8)
    elif engine == "compiled":
        if res.status == "completed":
            np.testing.assert_allclose(res.impacts.t, rec["impact_t"], rtol=0, atol=1e-6)
    elif res.status == "completed":
        x_old = np.array(rec["x_final"])
        np.testing.assert_allclose(res.x_final, x_old, rtol=1e-7, atol=1e-7 * max(1.0, float(np.max(np.abs(x_old)))))
        np.testing.assert_allclose(res.impacts.t, rec["impact_t"], rtol=1e-7, atol=1e-7)
    else:
        assert float(res.t[-1]) == pytest.approx(rec["t_end"], abs=1e-6)
        np.testing.assert_allclose(res.impacts.t, rec["impact_t"], rtol=0, atol=1e-6)


@pytest.mark.parametrize("engine", ["scipy", "compiled"])
@pytest.mark.parametrize("name", POINCARE)
def test_poincare_fixed_point_and_eigenvalues_of_walkctl_010(name, engine):
    rec = RECORDED["poincare"][name]
    loaded = _load(name, [f"simulation.engine={engine}", "simulation.reference_end=continue"])
    result = poincare_analysis(loaded, build(loaded), workers=1)[0]
    assert result.converged, result.message
    np.testing.assert_allclose(result.fixed_point, rec["fixed_point"], rtol=0, atol=1e-8)
    old = np.array(rec["eigenvalues_re"]) + 1j * np.array(rec["eigenvalues_im"])
    order = lambda e: np.array(sorted(e, key=lambda z: (-round(abs(z), 6), z.imag)))  # noqa: E731
    noise = float(np.abs(order(result.eigenvalues) - order(np.linalg.eigvals(result.jacobian_small_step))).max())
    np.testing.assert_allclose(order(result.eigenvalues), order(old), rtol=0, atol=max(2e-5, 2 * noise))
