"""Running a built experiment: tune, walk, Poincaré analysis; results through :mod:`walkctl.io.files`.

Everything ``walkctl simulate``, ``tune-trajectory`` and ``poincare`` do is
available here::

    from walkctl.io.experiment import load_experiment
    from walkctl.experiment import run_simulation
    run = run_simulation(load_experiment("experiments/acrobot_pseudo_passive.yaml"))
    run.result.status, run.path
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import os
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..analysis import feasibility as feas
from ..analysis.hypotheses import ground_forces, hypothesis_report
from ..analysis.hzd_stability import RestrictedCheck, restricted_check
from ..analysis.tracking import gait_errors
from ..exceptions import ConfigError
from ..io.experiment import LoadedExperiment
from ..io.files.reference import write_reference_file
from ..io.files.schema import root_attributes
from ..io.files.walk import write_poincare_file, write_walk_file
from ..simulation import SimulationOptions, WalkResult, simulate_walk
from ..trajectories.hzd_gait import HZDGait
from ..trajectories.reference_step import ReferenceStep
from .build import (
    Built,
    build,
    build_robot,
    initial_state,
    push_events,
    reference_step,
    specs_used,
    start_time,
)

if TYPE_CHECKING:
    from ..analysis.hybrid_stability import AnalyticStability
    from ..analysis.poincare import PoincareResult
    from ..controllers.base import Saturation


def check_steps(loaded: LoadedExperiment, steps: object, section: str, given_as: str = "--steps ") -> None:
    """A step count given apart from the config (``--steps``, ``steps=``) obeys the schema's bounds of
    ``<section>.steps``, checked before any compute; ``given_as`` names it in the message.

    Raises
    ------
    ConfigError
    """
    if steps is None:
        return
    if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)):
        raise ConfigError(f"{given_as}{steps!r}: expected a whole number of steps.")
    info = type(getattr(loaded.config, section)).model_fields["steps"]
    lo = next((m.ge for m in info.metadata if hasattr(m, "ge")), None)
    hi = next((m.le for m in info.metadata if hasattr(m, "le")), None)
    if (lo is not None and steps < lo) or (hi is not None and steps > hi):
        raise ConfigError(f"{given_as}{steps}: out of the bounds of {section}.steps; accepted: {lo} to {hi}.")


def overrides_tag(overrides: tuple[str, ...] | list[str]) -> str:
    """Six hex digits of the ``--set`` overrides, in the default output name of a run that has any."""
    return hashlib.sha256(json.dumps(list(overrides)).encode()).hexdigest()[:6]


def output_path(loaded: LoadedExperiment, output: str | Path | None, suffix: str = "", *,
                overwrite: bool = False, inputs: tuple[str | Path | None, ...] = ()) -> Path:
    """``-o`` if given, else ``output.path`` with ``{name}`` filled in, ``-<overrides_tag>`` when there are
    ``--set`` overrides, and ``suffix`` before the extension; checked by :func:`check_output` (``inputs``: the
    command's input files besides the experiment, e.g. ``--reference``)."""
    if output is not None:
        path = Path(output)
    else:
        template = loaded.config.output.path
        filled = template.replace("{name}", loaded.config.name)
        if "{" in filled or "}" in filled:
            raise ConfigError(f"{loaded.source}: field 'output.path' ({template[:80]!r}) has a placeholder other "
                              f"than {{name}}; accepted: a path with {{name}} (the experiment's name).")
        path = Path(filled)
        tag = f"-{overrides_tag(loaded.overrides)}" if loaded.overrides else ""
        path = path.with_name(path.stem + tag + suffix + path.suffix)
    check_output(loaded, path, overwrite, inputs)
    return path


def check_output(loaded: LoadedExperiment, path: Path, overwrite: bool = False,
                 inputs: tuple[str | Path | None, ...] = ()) -> None:
    """Refuse, before any compute, an output that cannot be written or would destroy something.

    Refused: what :func:`walkctl.io.outputs.check_output` refuses (an empty name, a directory, a device, FIFO
    or socket even with ``overwrite``, the experiment file or another of ``inputs``, a place where no file can
    be created), and an existing file that is not a result of the same configuration (the root attribute
    ``config`` equal to this run's resolved configuration) unless ``overwrite``.

    Raises
    ------
    ConfigError
    """
    from ..io.outputs import check_output as check_file

    source = loaded.source if isinstance(loaded.source, Path) else None
    check_file(path, inputs=(("the experiment file itself", source), *inputs), source=loaded.source)
    # only a regular file (or a link) gets here: opening it to read its configuration cannot block
    if path.exists() and not overwrite and not _same_configuration(path, loaded.resolved_yaml()):
        raise ConfigError(f"{loaded.source}: the output {str(path)!r} exists and holds another result (not a "
                          f"walkctl result of this configuration); it is replaced only with --overwrite. Give "
                          f"another -o, or --overwrite.")


def _same_configuration(path: Path, config_yaml: str) -> bool:
    """Whether ``path`` is a walkctl result file of this resolved configuration."""
    stored = root_attributes(path, "config").get("config")
    return isinstance(stored, str) and stored == config_yaml


@dataclass
class TuneRun:
    reference: ReferenceStep
    path: Path


def tune_trajectory(loaded: LoadedExperiment, output: str | Path | None = None, overwrite: bool = False) -> TuneRun:
    """Tune the experiment's reference and write it to HDF5 (``/reference``)."""
    path = output_path(loaded, output, "_reference", overwrite=overwrite)
    robot = build_robot(loaded)
    reference = reference_step(loaded, robot)
    write_reference_file(path, loaded, reference, specs_used(loaded)[:2])
    return TuneRun(reference, path)


def simulation_options(loaded: LoadedExperiment, built: Built, steps: int | None = None,
                       planned_steps: float = 0.0) -> SimulationOptions:
    """The walk's :class:`~walkctl.simulation.SimulationOptions` from the config (``steps`` replaces
    ``simulation.steps``; ``planned_steps``: see :attr:`~walkctl.simulation.SimulationOptions.planned_steps`)."""
    s = loaded.config.simulation
    leg = built.plant.leg_length
    period = built.reference.period
    return SimulationOptions(
        steps=steps or s.steps, method=s.method, rtol=s.rtol, atol=s.atol,
        max_step_duration=s.max_step_time * period, min_hip_height=s.min_hip_height * leg,
        min_step_forward=s.min_step_forward * leg, sample_time=s.sample_time, max_joint_rate=s.max_joint_rate,
        engine=s.engine, max_evaluations=s.max_evaluations,
        controller_clock_end=s.hold_after * period if s.reference_end == "hold" else math.inf,
        controller_horizon=built.controller_horizon, planned_steps=planned_steps)


#: the share of the machine's memory one walk's samples may take
MEMORY_SHARE = 0.25


def sample_memory(loaded: LoadedExperiment, built: Built, steps: int | None = None) -> tuple[int, float]:
    """(samples, bytes) a walk records at most: half of ``max_step_time`` per step (the compiled engine's
    first allocation) at ``sample_time``, each with t, q, qd, the torques, the estimates and the observer
    state, held about three times over (the engine's buffers, the result, the file's datasets)."""
    s = loaded.config.simulation
    n, m, nz = built.plant.n_dof, built.plant.n_inputs, getattr(built.observer, "n_states", 0)
    span = ((steps or s.steps) + 1) * s.max_step_time * built.reference.period / 2
    samples = int(span / s.sample_time)
    return samples, 3.0 * 8 * samples * (4 * n + 2 * m + nz + 3)


def check_memory(loaded: LoadedExperiment, built: Built, steps: int | None = None) -> None:
    """Refuse a walk whose samples would take more than :data:`MEMORY_SHARE` of the machine's memory."""
    samples, need = sample_memory(loaded, built, steps)
    try:
        total = float(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):  # not on this system: assume 8 GiB
        total = 8.0 * 2**30
    if need > MEMORY_SHARE * total:
        raise ConfigError(
            f"{loaded.source}: fields 'simulation.sample_time' and 'simulation.steps': "
            f"{steps or loaded.config.simulation.steps} "
            f"steps sampled every {loaded.config.simulation.sample_time:g} s record up to {samples:,} samples, about "
            f"{need / 2**30:.1f} GiB, more than {MEMORY_SHARE:.0%} of this machine's {total / 2**30:.1f} GiB. "
            f"Accepted: a larger sample_time or fewer steps.")


def walk(loaded: LoadedExperiment, built: Built, *, steps: int | None = None, saturation: Saturation | None = None,
         on_step: Callable[[int], None] | None = None, planned_steps: float = 0.0,
         stop_on: tuple[str, ...] | None = None) -> WalkResult:
    """The experiment's walk: its plant, initial state and start phase, pushes and fall detection.

    ``saturation`` replaces the configured one (e.g. to compare with no limit). A walk whose samples would
    not fit in memory is refused first (:func:`check_memory`). ``on_step`` is called with the count of
    impacts after each (:func:`walkctl.simulation.simulate_walk`). ``planned_steps``: the steps walked with
    this experiment in all (``math.inf`` for a study of many walks), for ``engine: auto``'s choice.
    ``stop_on`` replaces ``simulation.stop_on``: the walk ends, as ``infeasible``, at the first violation of
    one of these conditions of the feasibility verdict (:func:`walkctl.analysis.feasibility.stopped`).
    """
    check_memory(loaded, built, steps)
    q0, qd0 = initial_state(loaded, built)
    result = simulate_walk(built.plant, built.controller, built.saturation if saturation is None else saturation,
                           q0, qd0, simulation_options(loaded, built, steps, planned_steps), built.linearization,
                           t_start=start_time(loaded, built.reference), pushes=push_events(loaded, built.reference),
                           observer=built.observer, on_step=on_step)
    conditions = loaded.config.simulation.stop_on if stop_on is None else stop_on
    if conditions:
        verdict = feas.judge(built.plant, result, built.reference.period, loaded.config.feasibility,
                             tuple(conditions))
        result = feas.stopped(result, verdict)
    return result


def study_stop_on(loaded: LoadedExperiment, exclude: tuple[str, ...] = ()) -> tuple[str, ...]:
    """The ``stop_on`` of a study's walks (sweeps, saturation studies): the experiment's when it sets
    ``simulation.stop_on``, else every condition of the feasibility verdict but ``exclude``, so that a walk
    counts as walked only when a robot could do it."""
    sim = loaded.config.simulation
    if "stop_on" in sim.model_fields_set or sim.check_hypotheses:
        return tuple(sim.stop_on)
    return tuple(c for c in feas.CONDITIONS if c not in exclude)


#: ``on_step(which, impacts)`` of :func:`run_simulation`: ``which`` is :data:`WALK` or :data:`FREE_WALK`
StepReport = Callable[[str, int], None]
WALK, FREE_WALK = "the walk", "without the torque limit"


@dataclass
class SimulationRun:
    built: Built
    result: WalkResult
    path: Path
    analysis: dict[str, Any]


def run_simulation(loaded: LoadedExperiment, *, reference_file: str | Path | None = None,
                   output: str | Path | None = None, steps: int | None = None,
                   unsaturated: bool = True, overwrite: bool = False, on_step: StepReport | None = None
                   ) -> SimulationRun:
    """Build, walk and write the result file; the walk's status is in ``result.status``.

    With a saturation in the loop and ``unsaturated`` set, the same walk without
    saturation is also simulated and stored (``/unsaturated``), as the thesis's
    figures compare both. ``on_step(which, impacts)`` reports each impact of either walk.
    """
    path = output_path(loaded, output, overwrite=overwrite, inputs=(reference_file,))  # before any compute
    built = build(loaded, reference_file)
    result, free, analysis = simulation_walks(loaded, built, steps=steps, unsaturated=unsaturated, on_step=on_step)
    write_walk_file(path, loaded, built, result, analysis, specs_used(loaded), free)
    return SimulationRun(built, result, path, analysis)


def has_free_walk(loaded: LoadedExperiment, unsaturated: bool = True) -> bool:
    """Whether ``simulate`` also walks without the torque limit: ``unsaturated``, and a saturation whose config
    model asks for the comparison (``compare_unsaturated``: ``clip``, as the thesis's Chapter 5 figures)."""
    return unsaturated and bool(getattr(type(loaded.config.saturation), "compare_unsaturated", True))


def simulation_walks(loaded: LoadedExperiment, built: Built, *, steps: int | None = None, unsaturated: bool = True,
                     on_step: StepReport | None = None) -> tuple[WalkResult, WalkResult | None, dict[str, Any]]:
    """(the walk, the same walk without saturation or None, the walk's analysis): what ``simulate`` stores."""
    from ..controllers.saturation import NoSaturation

    def report(which: str) -> Callable[[int], None] | None:
        return None if on_step is None else functools.partial(on_step, which)

    # engine auto weighs the steps of both walks
    planned = (2 if has_free_walk(loaded, unsaturated) else 1) * (steps or loaded.config.simulation.steps)
    result = walk(loaded, built, steps=steps, on_step=report(WALK), planned_steps=planned)
    free = None
    if has_free_walk(loaded, unsaturated):
        free = walk(loaded, built, steps=steps, saturation=NoSaturation(), on_step=report(FREE_WALK),
                    planned_steps=planned)
    return result, free, analyse_walk(built, result, loaded.config.feasibility)


def analyse_walk(built: Built, result: WalkResult, config: feas.FeasibilityConfig | None = None) -> dict[str, Any]:
    """Tracking errors, step durations, clearance, the hypotheses of section 2.2 and the saturated share, per
    step, and the feasibility verdict under ``"feasibility"`` (:func:`walkctl.analysis.feasibility.judge`)."""
    forces = ground_forces(built.plant, result)  # once, for the hypotheses and the verdict
    hypotheses = hypothesis_report(built.plant, result, forces)
    return {**gait_errors(built.reference, built.plant, result), **hypotheses,
            "saturated_fraction": feas.saturated_fraction(built.plant, result),
            "feasibility": feas.judge(built.plant, result, built.reference.period, config,
                                      hypotheses=hypotheses, forces=forces)}


@dataclass
class PoincareRun:
    built: Built
    result: PoincareResult  # analysis.poincare.PoincareResult
    walk: WalkResult
    distances: np.ndarray
    fitted_rate: float
    path: Path
    analytic: AnalyticStability | None = None  # analysis.hybrid_stability.AnalyticStability
    #: the long walk's feasibility verdict (walkctl.analysis.feasibility.Feasibility)
    feasibility: feas.Feasibility | None = None
    #: an HZD gait's restricted Poincaré map beside the full map (walkctl.analysis.hzd_stability.RestrictedCheck)
    restricted: RestrictedCheck | None = None


def run_poincare(loaded: LoadedExperiment, *, section: str | None = None, workers: int | None = None,
                 steps: int | None = None, reference_file: str | Path | None = None,
                 output: str | Path | None = None, overwrite: bool = False,
                 on_evaluation: Callable[[int], None] | None = None) -> PoincareRun:
    """Fixed point, Jacobian and eigenvalues of the return map, plus a long walk (sections 7.1-7.2).

    The long walk starts at the experiment's initial state; its distance to the
    fixed point on the section, step by step, is stored with the fitted rate.
    With ``poincare.analytic_test`` the analytic test (7.5)-(7.10) is evaluated too.
    ``on_evaluation`` is called with the count of return-map evaluations after each one.
    """
    from ..analysis.poincare import TimeSection, convergence_rate

    cfg = loaded.config.poincare
    path = output_path(loaded, output, "_poincare", overwrite=overwrite, inputs=(reference_file,))
    built = build(loaded, reference_file)
    analytic = None
    if cfg.analytic_test:
        from ..analysis.hybrid_stability import analytic_stability

        analytic = analytic_stability(built.controller)
    n_steps = cfg.steps if steps is None else steps
    check_memory(loaded, built, n_steps)  # the long walk's, before the fixed point's search
    result, rmap, sec, opts = poincare_analysis(loaded, built, section=section, workers=workers,
                                                on_evaluation=on_evaluation)
    restricted = None
    if isinstance(built.reference, HZDGait) and result.converged:  # the one-dimensional test beside the full map
        restricted = restricted_check(built.reference, rmap.to_state(result.fixed_point), result.eigenvalues)
        result.extra["restricted_map"] = restricted.as_dict()
    q0, qd0 = initial_state(loaded, built)
    walk_opts = replace(simulation_options(loaded, built), steps=n_steps)  # simulation tolerances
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
    analysis = analyse_walk(built, long_walk, loaded.config.feasibility)
    write_poincare_file(path, loaded, built, long_walk, analysis, specs_used(loaded),
                                result, sec, states, distances, rate, analytic)
    return PoincareRun(built, result, long_walk, distances, rate, path, analytic, analysis["feasibility"], restricted)


def poincare_analysis(loaded: LoadedExperiment, built: Built, *, section: str | None = None,
                      workers: int | None = None, on_evaluation: Callable[[int], None] | None = None
                      ) -> tuple[Any, Any, Any, SimulationOptions]:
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
    else:  # the walk's initial state (an HZD gait's with its error: the search does not start on the orbit)
        q0, qd0 = initial_state(loaded, built)
        guess = rmap.from_state(np.concatenate((q0, qd0)))
    with Evaluator(rmap, workers or cfg.workers, on_evaluation) as ev:
        result = find_fixed_point(ev, guess, tol=cfg.tolerance, max_iter=cfg.max_iterations, h=cfg.step,
                                  h_check=cfg.check_step)
    return result, rmap, sec, opts
