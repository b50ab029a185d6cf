"""Running a built experiment: tune, walk, Poincaré analysis; results through :mod:`walkctl.io.results`.

Everything ``walkctl simulate``, ``tune-trajectory`` and ``poincare`` do is
available here::

    from walkctl.io.experiment import load_experiment
    from walkctl.experiment import run_simulation
    run = run_simulation(load_experiment("experiments/acrobot_pseudo_passive.yaml"))
    run.result.status, run.path
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from ..analysis.hypotheses import hypothesis_report
from ..analysis.tracking import tracking_errors
from ..exceptions import ConfigError
from ..io import results
from ..io.experiment import LoadedExperiment
from ..simulation import SimulationOptions, WalkResult, simulate_walk
from ..trajectories.reference_step import ReferenceStep
from .build import Built, build, build_reference, build_robot, initial_state, push_events, specs_used, start_time


def output_path(loaded: LoadedExperiment, output: str | Path | None, suffix: str = "") -> Path:
    """``-o`` if given, else ``output.path`` with ``{name}`` filled in and ``suffix`` before the extension."""
    if output is not None:
        return Path(output)
    path = Path(loaded.config.output.path.replace("{name}", loaded.config.name))
    return path.with_name(path.stem + suffix + path.suffix) if suffix else path


@dataclass
class TuneRun:
    reference: ReferenceStep
    path: Path


def tune_trajectory(loaded: LoadedExperiment, output: str | Path | None = None) -> TuneRun:
    """Tune the experiment's reference and write it to HDF5 (``/reference``)."""
    robot = build_robot(loaded)
    reference = build_reference(loaded, robot)
    path = output_path(loaded, output, "_reference")
    results.write_reference_file(path, loaded, reference, specs_used(loaded)[:2])
    return TuneRun(reference, path)


def simulation_options(loaded: LoadedExperiment, built: Built, steps: int | None = None) -> SimulationOptions:
    s = loaded.config.simulation
    leg = built.plant.leg_length
    period = built.reference.period
    return SimulationOptions(
        steps=steps or s.steps, method=s.method, rtol=s.rtol, atol=s.atol,
        max_step_duration=s.max_step_time * period, min_hip_height=s.min_hip_height * leg,
        min_step_forward=s.min_step_forward * leg, sample_time=s.sample_time,
        check_hypotheses=s.check_hypotheses, engine=s.engine, max_evaluations=s.max_evaluations,
        controller_clock_end=s.hold_after * period if s.reference_end == "hold" else math.inf,
        controller_horizon=built.controller_horizon)


def walk(loaded: LoadedExperiment, built: Built, *, steps: int | None = None, saturation: Any = None) -> WalkResult:
    """The experiment's walk: its plant, initial state and start phase, pushes and fall detection.

    ``saturation`` replaces the configured one (e.g. to compare with no limit).
    """
    q0, qd0 = initial_state(loaded, built)
    return simulate_walk(built.plant, built.controller, built.saturation if saturation is None else saturation,
                         q0, qd0, simulation_options(loaded, built, steps), built.linearization,
                         t_start=start_time(loaded, built.reference), pushes=push_events(loaded, built.reference),
                         observer=built.observer)


@dataclass
class SimulationRun:
    built: Built
    result: WalkResult
    path: Path
    analysis: dict[str, Any]


def run_simulation(loaded: LoadedExperiment, *, reference_file: str | Path | None = None,
                   output: str | Path | None = None, steps: int | None = None,
                   unsaturated: bool = True) -> SimulationRun:
    """Build, walk and write the result file; the walk's status is in ``result.status``.

    With a saturation in the loop and ``unsaturated`` set, the same walk without
    saturation is also simulated and stored (``/unsaturated``), as the thesis's
    figures compare both.
    """
    from ..controllers.saturation import NoSaturation

    built = build(loaded, reference_file)
    result = walk(loaded, built, steps=steps)
    free = None
    if unsaturated and loaded.config.saturation.kind != "none":
        free = walk(loaded, built, steps=steps, saturation=NoSaturation())
    analysis = analyse_walk(built, result)
    path = output_path(loaded, output)
    results.write_walk_file(path, loaded, built, result, analysis, specs_used(loaded), free)
    return SimulationRun(built, result, path, analysis)


def analyse_walk(built: Built, result: WalkResult) -> dict[str, Any]:
    """Tracking errors, step durations, clearance and the hypotheses of section 2.2, per step."""
    return {**tracking_errors(built.reference, built.plant, result), **hypothesis_report(built.plant, result)}


@dataclass
class PoincareRun:
    built: Built
    result: Any  # analysis.poincare.PoincareResult
    walk: WalkResult
    distances: np.ndarray
    fitted_rate: float
    path: Path
    analytic: Any = None  # analysis.hybrid_stability.AnalyticStability


def run_poincare(loaded: LoadedExperiment, *, section: str | None = None, workers: int | None = None,
                 steps: int | None = None, reference_file: str | Path | None = None,
                 output: str | Path | None = None) -> PoincareRun:
    """Fixed point, Jacobian and eigenvalues of the return map, plus a long walk (sections 7.1-7.2).

    The long walk starts at the experiment's initial state; its distance to the
    fixed point on the section, step by step, is stored with the fitted rate.
    With ``poincare.analytic_test`` the analytic test (7.5)-(7.10) is evaluated too.
    """
    from ..analysis.poincare import TimeSection, convergence_rate

    cfg = loaded.config.poincare
    built = build(loaded, reference_file)
    analytic = None
    if cfg.analytic_test:
        from ..analysis.hybrid_stability import analytic_stability

        analytic = analytic_stability(built.controller)
    result, rmap, sec, opts = poincare_analysis(loaded, built, section=section, workers=workers)
    n_steps = cfg.steps if steps is None else steps
    q0, qd0 = initial_state(loaded, built)
    walk_opts = replace(simulation_options(loaded, built), steps=max(n_steps, 1))  # simulation tolerances
    if isinstance(sec, TimeSection):
        long_walk = simulate_walk(built.plant, built.controller, built.saturation, q0, qd0, walk_opts,
                                  built.linearization, t_start=start_time(loaded, built.reference),
                                  section_time=sec.phase, observer=built.observer)
        assert long_walk.section_states is not None  # set whenever section_time is given
        states = long_walk.section_states
    else:
        long_walk = simulate_walk(built.plant, built.controller, built.saturation, q0, qd0, walk_opts,
                                  built.linearization)
        states = np.vstack((np.concatenate((q0, qd0))[None, :],
                            np.hstack((long_walk.impacts.q_plus, long_walk.impacts.qd_plus))))
    reduced = np.array([rmap.from_state(x) for x in states]).reshape(-1, rmap.dim)
    distances = (np.linalg.norm(reduced - result.fixed_point, axis=1) if result.converged
                 else np.full(len(reduced), np.nan))
    floor = max(1e-10, 100 * walk_opts.rtol)  # below this the distance is integration noise
    rate = convergence_rate(distances, floor=floor) if result.converged else float("nan")
    path = output_path(loaded, output, "_poincare")
    results.write_poincare_file(path, loaded, built, long_walk, analyse_walk(built, long_walk), specs_used(loaded),
                                result, sec, states, distances, rate, analytic)
    return PoincareRun(built, result, long_walk, distances, rate, path, analytic)


def poincare_analysis(loaded: LoadedExperiment, built: Built, *, section: str | None = None,
                      workers: int | None = None) -> tuple[Any, Any, Any, SimulationOptions]:
    """Fixed point and Jacobian of the return map of a built experiment.

    Returns ``(result, return_map, section, options)``.
    """
    from ..analysis.poincare import Evaluator, PostImpactSection, ReturnMap, TimeSection, find_fixed_point

    cfg = loaded.config.poincare
    period = built.reference.period
    kind = section or cfg.section
    sec = TimeSection(cfg.phase * period) if kind == "time" else PostImpactSection()
    opts = replace(simulation_options(loaded, built), rtol=cfg.rtol, atol=cfg.atol)
    rmap = ReturnMap(built.plant, built.controller, built.saturation, opts, sec, built.linearization,
                     observer=built.observer)
    if cfg.guess is not None:
        if len(cfg.guess) != rmap.dim:
            raise ConfigError(f"{loaded.source}: field 'poincare.guess' has {len(cfg.guess)} values; the {kind} "
                              f"section of this robot needs {rmap.dim} ({rmap.describe_coordinates()}).")
        guess = np.array(cfg.guess, dtype=float)
    elif isinstance(sec, TimeSection):
        x_ref = built.reference.full_state(sec.phase)
        n = len(x_ref) // 2
        guess = np.concatenate((x_ref, built.observer.exact_state(x_ref[:n], x_ref[n:])))
    else:
        q0, qd0 = initial_state(loaded, built)
        guess = rmap.from_state(np.concatenate((q0, qd0)))
    with Evaluator(rmap, workers or cfg.workers) as ev:
        result = find_fixed_point(ev, guess, tol=cfg.tolerance, max_iter=cfg.max_iterations, h=cfg.step,
                                  h_check=cfg.check_step)
    return result, rmap, sec, opts
