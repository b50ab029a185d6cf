"""The compiled engine against the scipy engine it replaces.

* Every robot table's kernels equal its Python model to 1e-12 (relative), at random states.
* Every experiment, 20 steps, against the scipy engine's walks recorded by
  ``tests/data/record_scipy_engine.py`` (minutes of scipy time, too long to repeat here): the same status
  and steps at the experiment's tolerances, with impact times within 1e-6 s for walks that complete;
  at rtol 1e-12 (atol 1e-13) impact and end times and final states within ten times what a change of CPU
  moved them by (measured, see the test's docstring), at least 1e-9.  At the experiments' rtol 1e-9 the engines differ by up to 2.4e-7 s
  (acrobot_high_gain_observer): a 1-ulp rounding difference (numpy's BLAS dot product in the Runge-Kutta
  stages against the kernel's loop) changes the step sequence, and the walk amplifies it to the size of
  the integration error, as it amplifies a 1e-13 change of the initial state on the scipy engine alone.
  Tightening the tolerance shrinks the difference with it (to 1.9e-10 s at rtol 1e-12), which is what
  shows that the two integrate the same equations with the same events.  A fall is a diverging walk:
  chapter5_tilde_analytical's clipped torque flips sign at t = 0.796 s, where 2e-7 becomes 8e-2, so at
  rtol 1e-9 its fall time differs by 1.3e-2 s (at rtol 1e-12 by 1e-11 s).
* Live, for the fast experiments: the same comparison at rtol 1e-11.
* Pushes, the Poincaré section (``end_at``, ``section_time``) and sampled, noisy sensors take the same path.
* ``engine: auto`` falls back to scipy for a plugin without a kernel, ``engine: compiled`` says why not.
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from numba import njit

from walkctl.exceptions import EngineError
from walkctl.experiment.run import initial_state, push_events, simulation_options, start_time
from walkctl.numerics import kernel_types as kt
from walkctl.simulation import PushEvent, simulate_walk

from .conftest import ROBOT_BLOCKS, ROOT, built_experiment, load_robot


#: cases of parametrized tests that take more than 2 s (measured; marked slow by tests/conftest.py, deselected by
#: the README's `python -m pytest`, run by `.ci/run`)
SLOW_CASES = frozenset({
    'test_compiled_engine_reproduces_the_scipy_engine_over_20_steps[acrobot_high_gain_observer]',
    'test_compiled_engine_reproduces_the_scipy_engine_over_20_steps[acrobot_reduced_observer_pseudo_passive]',
    'test_compiled_engine_reproduces_the_scipy_engine_over_20_steps[chapter5_approximate_analytical]',
    'test_compiled_engine_reproduces_the_scipy_engine_over_20_steps[chapter5_extended_analytical]',
    'test_compiled_engine_reproduces_the_scipy_engine_over_20_steps[chapter7_analytic_test]',
    'test_compiled_engine_reproduces_the_scipy_engine_over_20_steps[five_link_pseudo_passive]',
    'test_compiled_engine_reproduces_the_scipy_engine_over_20_steps[four_link_high_gain_observer]',
    'test_compiled_engine_reproduces_the_scipy_engine_over_20_steps[four_link_multi_step]',
    'test_compiled_engine_reproduces_the_scipy_engine_over_20_steps[four_link_pseudo_passive]',
    'test_engines_agree_live_at_tight_tolerance[acrobot_high_gain_observer-2]',
    'test_engines_agree_live_at_tight_tolerance[chapter5_approximate_analytical-2]',
    'test_engines_agree_live_at_tight_tolerance[four_link_high_gain_observer-2]',
    'test_engines_agree_live_at_tight_tolerance[four_link_pseudo_passive-2]',
})


@njit(cache=True)
def _robot_kernels(fns, P, q, qd, f, out_acc, out_guard, out_dyn, out_imp, out_push):
    x = np.concatenate((q, qd))
    kt.call_accel(fns[0], P, x, f, out_acc)
    kt.call_guard(fns[1], P, q, out_guard)
    kt.call_dyn(fns[2], P, q, qd, out_dyn)
    kt.call_impact(fns[3], P, q, qd, out_imp)
    kt.call_push(fns[4], P, q, out_push)


@pytest.mark.parametrize("name", ROBOT_BLOCKS)
def test_robot_kernels_equal_the_python_model(name, rng):
    robot = load_robot(name)
    k = robot.kernel()
    n = robot.n_dof
    fns = np.array([kt.address(k.accel, kt.ACCEL, "accel"), kt.address(k.guard, kt.GUARD, "guard"),
                    kt.address(k.dyn, kt.DYN, "dyn"), kt.address(k.impact, kt.IMPACT, "impact"),
                    kt.address(k.push, kt.PUSH, "push")])
    for _ in range(20):
        q, qd, f = rng.uniform(-1.5, 1.5, n), rng.uniform(-3, 3, n), rng.uniform(-20, 20, n)
        acc, guard, dyn, imp, push = (np.empty(n), np.empty(4), np.empty(n * (n + 1) // 2 + n), np.empty(n + 4),
                                      np.empty(2 * n))
        _robot_kernels(fns, k.params, q, qd, f, acc, guard, dyn, imp, push)
        close = lambda a, b: np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12 * max(1.0, np.abs(b).max()))  # noqa: E731
        B = np.zeros((n, robot.n_inputs))
        B[list(robot.actuated), range(robot.n_inputs)] = 1.0
        close(acc, np.linalg.solve(robot.mass_matrix(q), f - robot.bias(q, qd)))
        close(guard, np.concatenate((robot.swing_foot_position(q), robot.joint_positions(q)[robot.point_names.index("hip")])))
        D = robot.mass_matrix(q)
        close(dyn, np.concatenate((D[np.triu_indices(n)], robot.bias(q, qd))))
        qde, impulse = robot.impact(q, qd)
        close(imp, np.concatenate((qde, impulse)))
        close(push.reshape(n, 2), np.linalg.solve(D, robot.hip_jacobian(q).T))


def _experiment(name: str, *overrides: str):
    return built_experiment(name, *overrides)


def _both(loaded, built, steps: int, tol: float | None = None, **kw):
    out = {}
    for engine in ("scipy", "compiled"):
        opts = dataclasses.replace(simulation_options(loaded, built, steps), engine=engine)
        if tol is not None:
            opts = dataclasses.replace(opts, rtol=tol, atol=tol)
        q0, qd0 = initial_state(loaded, built)
        kw.setdefault("t_start", start_time(loaded, built.reference))
        kw.setdefault("pushes", push_events(loaded, built.reference))
        out[engine] = simulate_walk(built.plant, built.controller, built.saturation, q0, qd0, opts,
                                    built.linearization, observer=built.observer, **kw)
        assert out[engine].info["engine"] == engine
    return out["scipy"], out["compiled"]


def _agree(a, b, t_tol: float, x_tol: float) -> None:
    assert (a.status, a.steps_completed) == (b.status, b.steps_completed), (a.message, b.message)
    np.testing.assert_allclose(b.impacts.t, a.impacts.t, rtol=0, atol=t_tol)
    np.testing.assert_allclose(b.impacts.q_minus, a.impacts.q_minus, rtol=0, atol=x_tol)
    scale = max(1.0, float(np.abs(a.x_final).max()))
    np.testing.assert_allclose(b.x_final, a.x_final, rtol=0, atol=x_tol * scale)


SCIPY = json.loads((ROOT / "tests" / "data" / "scipy_engine_20_steps.json").read_text())
EXPERIMENTS = sorted(p.stem for p in (ROOT / "experiments").glob("*.yaml"))


@pytest.mark.parametrize("name", EXPERIMENTS)
def test_compiled_engine_reproduces_the_scipy_engine_over_20_steps(name):
    """The compiled engine against the scipy engine's walk recorded on another machine, on the same design.

    A design the solver does not reproduce to rounding across CPUs is replayed from the record (``overrides``:
    the LMI gain, ``tests/data/record_scipy_engine.py``); everything else is built here, so what is left
    differs by rounding, in the build (the tuned reference: its table by up to 3e-11 relative between numpy's
    BLAS kernels) and in the scipy engine's dot products, and each walk amplifies it in its own way.  At rtol
    1e-12 the impact times, the end time and the final state (relative to its size) are compared to ten
    times the largest difference that ``tests/data/measure_cpu_spread.py`` measured for that walk over
    numpy's and scipy's BLAS kernels (OPENBLAS_CORETYPE Prescott, Nehalem, Sandybridge, Haswell = Zen,
    SkylakeX) and NUMBA_CPU_NAME=generic (``cpu_spread`` in the record: what a CPU changes), and to at least
    1e-9 (the engines on one machine: up to 2.7e-10 s).  Most walks moved by 1e-14 to 7e-10 s; the reduced
    observer behind a 20 N m clip by 1.8e-8 s with the Sandybridge kernels.  The factor ten is for CPUs not
    emulated.  Before the LMI gain was replayed, Haswell's kernels (an AMD EPYC runs them) put
    chapter5_lmi_prism's impacts 2.5e-7 s off.
    """
    assert name in SCIPY["walks"], f"no scipy walk recorded for {name}: run tests/data/record_scipy_engine.py {name}"
    recorded = SCIPY["walks"][name]
    spread = SCIPY.get("cpu_spread", {}).get("walks", {}).get(name)
    assert spread is not None, f"no CPU spread measured for {name}: run tests/data/measure_cpu_spread.py --write"
    tol = {k: max(1e-9, 10 * spread.get(k, 0.0)) for k in ("impact_t", "t_end", "x_final")}
    loaded, built = _experiment(name, *recorded.get("overrides", []))
    q0, qd0 = initial_state(loaded, built)
    for which in ("default", "tight"):
        rec = recorded[which]
        opts = dataclasses.replace(simulation_options(loaded, built, SCIPY["about"]["steps"]), engine="compiled",
                                   rtol=rec["rtol"], atol=rec["atol"])
        res = simulate_walk(built.plant, built.controller, built.saturation, q0, qd0, opts, built.linearization,
                            t_start=start_time(loaded, built.reference), pushes=push_events(loaded, built.reference),
                            observer=built.observer)
        if rec["status"] == "integration_failed" and which == "tight":
            # a blow-up: where the integrator gives up (step size underflow, the evaluation budget) is not
            # reproducible; four_link_high_gain_observer at rtol 1e-12 stops in step 1 on scipy, in step 2 here
            assert res.status == "integration_failed", (which, res.message)
            continue
        assert (res.status, res.steps_completed) == (rec["status"], rec["steps_completed"]), (which, res.message)
        if which == "tight":
            np.testing.assert_allclose(res.impacts.t, rec["impact_t"], rtol=0, atol=tol["impact_t"])
            assert float(res.t[-1]) == pytest.approx(rec["t_end"], abs=tol["t_end"])
            if res.status == "completed":
                x = np.array(rec["x_final"])
                np.testing.assert_allclose(res.x_final, x, rtol=0, atol=tol["x_final"] * max(1.0, float(np.abs(x).max())))
        elif res.status == "completed":
            np.testing.assert_allclose(res.impacts.t, rec["impact_t"], rtol=0, atol=1e-6)


@pytest.mark.slow
def test_the_replayed_lmi_gains_are_the_lmi_design_of_this_machine():
    """The recorded LMI gains (replayed by the 20-step comparison) against a fresh solve of (5.14) here.

    The optimum of (5.14) is the smallest gain bound kappa; where Q and Y are not unique on the optimal face
    the interior-point solver's K depends on its arithmetic: 1.9e-8 (chapter5_lmi_box) and 1.4e-7
    (acrobot_reduced_observer_thesis_gains) relative between numpy's SkylakeX and Haswell BLAS kernels, 4e-5
    between walkctl 0.1.0's solver versions and today's (``tests/test_regression.py``).  1e-4 relative holds
    the design to what a solver can promise and still catches a changed design (a different polytope moves K
    by percents).
    """
    replayed = {name: w["overrides"] for name, w in SCIPY["walks"].items() if w.get("overrides")}
    assert replayed, "no LMI design is replayed: record_scipy_engine.py found none"
    for name, overrides in replayed.items():
        (gain,) = (json.loads(o.split("=", 1)[1]) for o in overrides if o.startswith("controller.gain="))
        _, built = _experiment(name)
        np.testing.assert_allclose(built.controller.design.gain, gain, rtol=1e-4, err_msg=name)


#: (experiment, steps): every robot but the 5-link, every controller and observer kind
WALKS = [("acrobot_multi_step", 3), ("acrobot_pseudo_passive", 3), ("acrobot_reduced_observer", 3),
         ("acrobot_high_gain_observer", 2), ("chapter4_multi_step", 2), ("chapter5_analytical", 2),
         ("chapter5_approximate_analytical", 2), ("chapter5_extended_analytical", 2), ("chapter5_lmi_box", 2),
         ("chapter5_tilde_analytical", 2), ("compass_gait_passive", 3), ("four_link_pseudo_passive", 2),
         ("four_link_high_gain_observer", 2)]


@pytest.mark.parametrize("name,steps", WALKS)
def test_engines_agree_live_at_tight_tolerance(name, steps):
    loaded, built = _experiment(name)
    a, b = _both(loaded, built, steps, tol=1e-11)
    _agree(a, b, t_tol=1e-8, x_tol=1e-7)


def test_engines_take_the_same_steps_where_the_rounding_agrees():
    """The multi-step Acrobot, unsaturated: the same evaluations, samples and torques to rounding, at the default
    rtol (clipped at its 39 N m, the engines' states differ by 1.4e-12 rad around the clip's corner)."""
    loaded, built = _experiment("acrobot_multi_step", "saturation=none")
    a, b = _both(loaded, built, 3)
    assert a.nfev == b.nfev and a.t.shape == b.t.shape
    np.testing.assert_allclose(b.t, a.t, rtol=0, atol=1e-12)
    np.testing.assert_allclose(b.q, a.q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(b.tau, a.tau, rtol=1e-9, atol=1e-9)
    assert (b.step == a.step).all()


def test_pushes_and_the_poincare_section_take_the_same_path():
    loaded, built = _experiment("acrobot_multi_step", "saturation=none")
    T = built.reference.period
    pushes = (PushEvent(0, 0.3 * T, (2.0, 0.0)), PushEvent(1, 0.5 * T, (-1.5, 0.5)))
    a, b = _both(loaded, built, 2, tol=1e-11, pushes=pushes, end_at=0.5 * T, section_time=0.5 * T, t_start=0.5 * T)
    _agree(a, b, t_tol=1e-8, x_tol=1e-7)
    assert list(a.section_steps) == list(b.section_steps) == [0, 1, 2]
    np.testing.assert_allclose(b.section_states, a.section_states, rtol=0, atol=1e-7)
    plain, _ = _both(loaded, built, 2, tol=1e-11, end_at=0.5 * T, t_start=0.5 * T)
    assert np.abs(plain.x_final - a.x_final).max() > 1e-2  # the pushes did act


@pytest.mark.slow
def test_sampled_noisy_sensors_take_the_same_path():
    loaded, built = _experiment(
        "acrobot_reduced_observer",
        "observer.sensors={q_pivot: {kind: laser_triangulation, noise_std: 0.001, sample_rate: 500, seed: 3}, "
        "q_hip: {kind: encoder, noise_std: 0.0005, sample_rate: 1000, seed: 4}}")
    a, b = _both(loaded, built, 2, tol=1e-11)
    _agree(a, b, t_tol=1e-8, x_tol=1e-7)
    np.testing.assert_allclose(b.q_hat, a.q_hat, rtol=0, atol=1e-6)


def test_auto_falls_back_to_scipy_for_a_plugin_without_kernel_and_compiled_says_why():
    loaded, built = _experiment("acrobot_multi_step")

    class PythonOnly:  # a third-party controller: the law of the built one, no kernel
        def __init__(self, inner):
            self.inner = inner

        def torque(self, t, q, qd):
            return self.inner.torque(t, q, qd)

    opts = simulation_options(loaded, built, 1)
    q0, qd0 = initial_state(loaded, built)
    res = simulate_walk(built.plant, PythonOnly(built.controller), built.saturation, q0, qd0, opts,
                        built.linearization)
    assert res.info["engine"] == "scipy" and res.status == "completed"
    with pytest.raises(EngineError, match="PythonOnly has no kernel"):
        simulate_walk(built.plant, PythonOnly(built.controller), built.saturation, q0, qd0,
                      dataclasses.replace(opts, engine="compiled"), built.linearization)
    with pytest.raises(EngineError, match="RK45"):
        simulate_walk(built.plant, built.controller, built.saturation, q0, qd0,
                      dataclasses.replace(opts, engine="compiled", method="RK45"), built.linearization)


def test_a_kernel_of_the_wrong_signature_is_refused_before_it_is_called():
    loaded, built = _experiment("acrobot_multi_step")
    robot_kernel = built.plant.kernel()
    with pytest.raises(TypeError, match="signature"):
        kt.address(robot_kernel.accel, kt.GA, "the model's ga")
