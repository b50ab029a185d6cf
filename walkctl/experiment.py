"""Library functions behind the CLI: build an experiment, tune, simulate, write.

Everything ``walkctl simulate`` and ``walkctl tune-trajectory`` do is available
here::

    from walkctl.io.experiment import load_experiment
    from walkctl.experiment import run_simulation
    run = run_simulation(load_experiment("experiments/acrobot_pseudo_passive.yaml"))
    run.result.status, run.path
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from . import registry
from .config import SECTIONS, plugin_params
from .exceptions import ConfigError, ResultFileError
from .io.experiment import LoadedExperiment
from .io.hdf5 import atomic_h5, provenance, reference_arrays, write_group
from .linearization.acrobot_xi import AcrobotLinearization
from .simulation import PushEvent, SimulationOptions, WalkResult, simulate_walk

#: trajectory fields that change how a reference is found, not which reference it is
_TUNING_ONLY = {"xi2_bracket", "root_tolerance", "samples", "horizon"}


@dataclass
class Built:
    """The plugins of one experiment, built from its config.

    ``robot`` is the model the reference and the controller use; ``plant`` is
    the simulated robot, which differs from it under model mismatch (``plant:``).
    """

    robot: Any
    reference: Any
    controller: Any
    observer: Any
    saturation: Any
    plant: Any = None

    def __post_init__(self) -> None:
        if self.plant is None:
            self.plant = self.robot


def _section(loaded: LoadedExperiment, name: str) -> Any:
    return getattr(loaded.config, name)


def build_robot(loaded: LoadedExperiment) -> Any:
    cfg = loaded.config.robot
    return registry.make("robot", cfg.kind, **plugin_params(cfg))


def build_plant(loaded: LoadedExperiment, robot: Any) -> Any:
    """The simulated robot: the model with the ``plant:`` fields changed (model mismatch)."""
    mismatch = dict(loaded.config.plant)
    if not mismatch:
        return robot
    cfg = loaded.config.robot
    unknown = sorted(set(mismatch) - set(type(cfg).model_fields) - {"kind"}) + (["kind"] if "kind" in mismatch else [])
    if unknown:
        raise ConfigError(f"{loaded.source}: field 'plant' names {', '.join(unknown)}, which the {cfg.kind} robot does "
                          f"not have or which cannot differ; accepted: {', '.join(f for f in type(cfg).model_fields if f != 'kind')}.")
    return registry.make("robot", cfg.kind, **{**plugin_params(cfg), **mismatch})


def build_reference(loaded: LoadedExperiment, robot: Any, reference_file: str | Path | None = None) -> Any:
    """Tune the reference, or rebuild the tuned one stored in ``reference_file``."""
    cfg = loaded.config.trajectory
    robots = getattr(type(cfg), "robots", None)
    if robots is not None and loaded.config.robot.kind not in robots:
        raise ConfigError(f"{loaded.source}: trajectory.kind {cfg.kind!r} is designed for the robot "
                          f"{' or '.join(robots)}, but robot.kind is {loaded.config.robot.kind!r}; change one of them.")
    params = plugin_params(cfg)
    if reference_file is not None:
        params["xi2_0"] = _stored_xi2(loaded, Path(reference_file))
    return registry.make("trajectory", cfg.kind, robot=robot, **params)


def _stored_xi2(loaded: LoadedExperiment, path: Path) -> float:
    try:
        with h5py.File(path, "r") as f:
            design = json.loads(f["reference"].attrs["design"])
            stored_cfg = json.loads(f["reference"].attrs["experiment_sections"])
    except (OSError, KeyError) as exc:
        raise ResultFileError(f"{path}: no tuned reference found (/reference with a 'design' attribute): {exc}. "
                              f"Write one with 'walkctl tune-trajectory'.") from None
    current = {s: getattr(loaded.config, s).model_dump(mode="json") for s in ("robot", "trajectory")}
    diffs = []
    for s in ("robot", "trajectory"):
        for key, value in current[s].items():
            if s == "trajectory" and key in _TUNING_ONLY:
                continue
            if stored_cfg.get(s, {}).get(key) != value:
                diffs.append(f"{s}.{key}: file {stored_cfg.get(s, {}).get(key)!r}, experiment {value!r}")
    if diffs:
        raise ConfigError(f"{path}: the stored reference was tuned for a different robot or gait ("
                          + "; ".join(diffs) + "). Re-run 'walkctl tune-trajectory' for this experiment, or drop "
                          "--reference to tune anew.")
    return float(design["xi2_0"])


def build(loaded: LoadedExperiment, reference_file: str | Path | None = None) -> Built:
    robot = build_robot(loaded)
    reference = build_reference(loaded, robot, reference_file)
    c = loaded.config
    # the gait lives on a generalized Acrobot: the robot itself, or the Acrobot embedded in the 4-link
    model = getattr(reference, "robot", robot)
    controller = registry.make("controller", c.controller.kind, robot=model, reference=reference,
                               **plugin_params(c.controller))
    if model is not robot:
        from .controllers.embedded import KneeConstraintController

        controller = KneeConstraintController(robot, model, controller)
    observer = registry.make("observer", c.observer.kind, robot=robot, model=model, reference=reference,
                             **plugin_params(c.observer))
    saturation = registry.make("saturation", c.saturation.kind, **plugin_params(c.saturation))
    return Built(robot, reference, controller, observer, saturation, build_plant(loaded, robot))


def specs_used(loaded: LoadedExperiment) -> list[dict[str, Any]]:
    return [registry.spec(s, getattr(loaded.config, s).kind).describe() for s in SECTIONS]


def output_path(loaded: LoadedExperiment, output: str | Path | None) -> Path:
    if output is not None:
        return Path(output)
    return Path(loaded.config.output.path.format(name=loaded.config.name))


def _write_reference(f: h5py.File, loaded: LoadedExperiment, reference: Any) -> None:
    sections = {s: getattr(loaded.config, s).model_dump(mode="json") for s in ("robot", "trajectory")}
    arrays = reference_arrays(reference)
    t_d = np.linspace(0.0, reference.period, 141)
    arrays["mu_derivatives_t"] = t_d
    arrays["mu_derivatives"] = reference.mu_derivatives(t_d, 4)  # (N, 3, 5): d^k mu_i / dt^k
    g = write_group(f, "reference", arrays, {"design": reference.describe(), "experiment_sections": sections})
    _write_polytopes(g, reference)


def _write_polytopes(group: h5py.Group, reference: Any) -> None:
    """The box and prism polytopes around mu(t) (Fig. 5.1), for the report."""
    from scipy.spatial import ConvexHull

    from .controllers.error_dynamics import mu_summary
    from .controllers.lmi import polytope_vertices

    box = polytope_vertices(reference, "box")
    prism = polytope_vertices(reference, "prism")
    group.create_dataset("polytope_box", data=box)
    group.create_dataset("polytope_prism", data=prism)
    group.create_dataset("polytope_prism_simplices", data=ConvexHull(prism).simplices)
    group.attrs["mu_summary"] = json.dumps(mu_summary(reference).as_dict())


@dataclass
class TuneRun:
    reference: Any
    path: Path


def tune_trajectory(loaded: LoadedExperiment, output: str | Path | None = None) -> TuneRun:
    """Tune the experiment's reference and write it to HDF5 (``/reference``)."""
    robot = build_robot(loaded)
    reference = build_reference(loaded, robot)
    path = output_path(loaded, output)
    if output is None:
        path = path.with_name(path.stem + "_reference.h5")
    with atomic_h5(path) as f:
        f.attrs.update(provenance(loaded.resolved_yaml(), list(loaded.overrides), specs_used(loaded)[:2]))
        f.attrs["status"] = "tuned"
        f.attrs["message"] = f"xi2(0) = {reference.meta.get('xi2_0')}"
        _write_reference(f, loaded, reference)
    return TuneRun(reference, path)


@dataclass
class SimulationRun:
    built: Built
    result: WalkResult
    path: Path
    analysis: dict[str, Any]


def simulation_options(loaded: LoadedExperiment, period: float, steps: int | None = None) -> SimulationOptions:
    s = loaded.config.simulation
    leg = float(getattr(loaded.config.robot, "leg_length", 1.0))
    return SimulationOptions(
        steps=steps or s.steps, method=s.method, rtol=s.rtol, atol=s.atol,
        max_step_duration=s.max_step_time * period, min_hip_height=s.min_hip_height * leg,
        min_step_forward=s.min_step_forward * leg, sample_time=s.sample_time)


def start_time(loaded: LoadedExperiment, reference: Any) -> float:
    """Controller time of the initial state: ``start_phase * T`` (0 with an explicit initial state)."""
    sim = loaded.config.simulation
    return 0.0 if sim.initial_state is not None else sim.start_phase * reference.period


def initial_state(loaded: LoadedExperiment, reference: Any) -> tuple[np.ndarray, np.ndarray]:
    """The initial state with the configured errors.

    The base is ``simulation.initial_state`` if given, else the reference's state
    at ``start_phase * T``; then the relative velocity error, the common angle
    offset and the per-joint offsets dq1, dq2, dqd1, dqd2 are applied.
    """
    sim = loaded.config.simulation
    err = sim.initial_error
    if sim.initial_state is not None:
        q0, qd0 = np.array(sim.initial_state.q), np.array(sim.initial_state.qd)
    else:
        x = reference.full_state(start_time(loaded, reference))
        n = len(x) // 2
        q0, qd0 = x[:n].copy(), x[n:].copy()
    n = len(q0)
    dq = np.array([err.dq1, err.dq2, err.dq3, err.dq4])
    dqd = np.array([err.dqd1, err.dqd2, err.dqd3, err.dqd4])
    if np.any(dq[n:]) or np.any(dqd[n:]):
        raise ConfigError(f"{loaded.source}: simulation.initial_error sets knee offsets (dq3, dq4, dqd3, dqd4), "
                          f"but the {loaded.config.robot.kind} robot has {n} joints; remove them.")
    q = q0 + err.position + dq[:n]
    qd = qd0 * (1.0 + err.velocity) + dqd[:n]
    return q, qd


def push_events(loaded: LoadedExperiment, reference: Any) -> tuple[PushEvent, ...]:
    return tuple(PushEvent(p.step, p.phase * reference.period, p.impulse) for p in loaded.config.simulation.pushes)


def tracking_errors(built: Built, result: WalkResult) -> dict[str, Any]:
    """xi - xi_ref right after each impact and at the end of each step (norms per step)."""
    lin = AcrobotLinearization(built.reference.robot)
    ref = built.reference
    post, pre = [], []
    for qp, qdp in zip(result.impacts.q_plus, result.impacts.qd_plus):
        post.append(lin.xi(qp, qdp) - ref.xi(0.0))
    for k, (qm, qdm) in enumerate(zip(result.impacts.q_minus, result.impacts.qd_minus)):
        tk = float(result.t_step[result.step == k].max())  # controller time at the impact
        pre.append(lin.xi(qm, qdm) - ref.xi(min(tk, ref.t_max)))
    return {"xi_error_after_impact": np.array(post).reshape(-1, 4),
            "xi_error_before_impact": np.array(pre).reshape(-1, 4),
            "step_durations": np.diff(np.concatenate(([0.0], result.impacts.t))),
            "swing_foot_clearance": swing_foot_clearance(built.plant, result, ref.period)}


def swing_foot_clearance(robot: Any, result: WalkResult, period: float, margin: float = 0.1) -> np.ndarray:
    """Lowest swing-foot height [m] of each step, away from lift-off and touch-down.

    Samples with ``margin * T < t_step < (1 - margin) * T`` count.  A negative
    value means the foot passed through the ground, which a straight-legged
    Acrobot must do at mid-step (`NOTES.md` item 12).
    """
    steps = np.unique(result.step)
    out = np.full(len(steps), np.nan)
    for i, k in enumerate(steps):
        mask = (result.step == k) & (result.t_step > margin * period) & (result.t_step < (1 - margin) * period)
        if mask.any():
            out[i] = min(robot.swing_foot_height(q) for q in result.q[mask])
    return out


def walk(loaded: LoadedExperiment, built: Built, *, steps: int | None = None, saturation: Any = None) -> WalkResult:
    """The experiment's walk: its plant, initial state and start phase, pushes and fall detection.

    ``saturation`` replaces the configured one (e.g. to compare with no limit).
    """
    q0, qd0 = initial_state(loaded, built.reference)
    return simulate_walk(built.plant, built.controller, built.saturation if saturation is None else saturation,
                         q0, qd0, simulation_options(loaded, built.reference.period, steps),
                         _linearization_for(loaded, built), t_start=start_time(loaded, built.reference),
                         pushes=push_events(loaded, built.reference), observer=built.observer)


def run_simulation(loaded: LoadedExperiment, *, reference_file: str | Path | None = None,
                   output: str | Path | None = None, steps: int | None = None,
                   unsaturated: bool = True) -> SimulationRun:
    """Build, walk and write the result file; the walk's status is in ``result.status``.

    With a saturation in the loop and ``unsaturated`` set, the same walk without
    saturation is also simulated and stored (``/unsaturated``), as the thesis's
    figures compare both.
    """
    from .controllers.saturation import NoSaturation

    built = build(loaded, reference_file)
    result = walk(loaded, built, steps=steps)
    free = None
    if unsaturated and loaded.config.saturation.kind != "none":
        free = walk(loaded, built, steps=steps, saturation=NoSaturation())
    analysis = tracking_errors(built, result)
    path = output_path(loaded, output)
    write_simulation(path, loaded, built, result, analysis, free)
    return SimulationRun(built, result, path, analysis)


def _observer_arrays(built: Built, result: WalkResult) -> dict[str, np.ndarray]:
    """Estimates and estimation errors (estimated minus true, in the observer's coordinates) per sample."""
    if result.z is None:
        return {}
    obs = built.observer
    n = result.q.shape[1]
    err = np.array([obs.estimation_error(q, qd, z) for q, qd, z in zip(result.q, result.qd, result.z)])
    return {"observer_state": result.z, "q_hat": result.q_hat, "qd_hat": result.qd_hat,
            "estimation_error": err.reshape(len(result.t), -1), "qd_error": (result.qd_hat - result.qd).reshape(-1, n)}


def write_simulation(path: Path, loaded: LoadedExperiment, built: Built, result: WalkResult,
                     analysis: dict[str, Any], unsaturated: WalkResult | None = None) -> None:
    with atomic_h5(path) as f:
        f.attrs.update(provenance(loaded.resolved_yaml(), list(loaded.overrides), specs_used(loaded)))
        f.attrs["status"] = result.status
        f.attrs["message"] = result.message
        f.attrs["steps_completed"] = result.steps_completed
        _write_reference(f, loaded, built.reference)
        sim = write_group(f, "simulation", {
            "t": result.t, "q": result.q, "qd": result.qd, "tau": result.tau,
            "tau_requested": result.tau_requested, "step": result.step, "t_step": result.t_step,
            **_observer_arrays(built, result)},
            {"nfev": result.nfev, "status": result.status, "observer": built.observer.describe()})
        imp = result.impacts
        write_group(sim, "impacts", {"t": imp.t, "q_minus": imp.q_minus, "qd_minus": imp.qd_minus,
                                     "q_plus": imp.q_plus, "qd_plus": imp.qd_plus})
        write_group(f, "analysis", {k: v for k, v in analysis.items()},
                    {"controller": built.controller.describe(), "saturation": built.saturation.describe()})
        if unsaturated is not None:
            write_group(f, "unsaturated", {"t": unsaturated.t, "q": unsaturated.q, "qd": unsaturated.qd,
                                           "tau": unsaturated.tau, "step": unsaturated.step,
                                           "t_step": unsaturated.t_step, "impact_t": unsaturated.impacts.t},
                        {"status": unsaturated.status, "message": unsaturated.message})


@dataclass
class PoincareRun:
    built: Built
    result: Any  # analysis.poincare.PoincareResult
    walk: WalkResult
    distances: np.ndarray
    fitted_rate: float
    path: Path


def _linearization_for(loaded: LoadedExperiment, built: Built) -> Any:
    """The near-singular guard's linearization: that of the generalized Acrobot the gait lives on."""
    return AcrobotLinearization(built.reference.robot) if loaded.config.controller.kind != "passive" else None


def run_poincare(loaded: LoadedExperiment, *, section: str | None = None, workers: int | None = None,
                 steps: int | None = None, reference_file: str | Path | None = None,
                 output: str | Path | None = None) -> PoincareRun:
    """Fixed point, Jacobian and eigenvalues of the return map, plus a long walk (sections 7.1-7.2).

    The long walk starts at the experiment's initial state; its distance to the
    fixed point on the section, step by step, is stored with the fitted rate.
    """
    from .analysis.poincare import TimeSection, convergence_rate

    cfg = loaded.config.poincare
    built = build(loaded, reference_file)
    result, rmap, sec, opts, lin = poincare_analysis(loaded, built, section=section, workers=workers)
    base = simulation_options(loaded, built.reference.period)
    n_steps = cfg.steps if steps is None else steps
    q0, qd0 = initial_state(loaded, built.reference)
    walk_opts = SimulationOptions(**{**base.__dict__, "steps": max(n_steps, 1)})  # the walk uses simulation tolerances
    if isinstance(sec, TimeSection):
        walk = simulate_walk(built.plant, built.controller, built.saturation, q0, qd0, walk_opts, lin,
                             t_start=start_time(loaded, built.reference), section_time=sec.phase,
                             observer=built.observer)
        states = walk.section_states
    else:
        walk = simulate_walk(built.plant, built.controller, built.saturation, q0, qd0, walk_opts, lin)
        states = np.vstack((np.concatenate((q0, qd0))[None, :],
                            np.hstack((walk.impacts.q_plus, walk.impacts.qd_plus))))
    reduced = np.array([rmap.from_state(x) for x in states]).reshape(-1, rmap.dim)
    distances = np.linalg.norm(reduced - result.fixed_point, axis=1) if result.converged else np.full(len(reduced), np.nan)
    floor = max(1e-10, 100 * walk_opts.rtol)  # below this the distance is integration noise
    rate = convergence_rate(distances, floor=floor) if result.converged else float("nan")
    path = output_path(loaded, output)
    if output is None:
        path = path.with_name(path.stem + "_poincare.h5")
    _write_poincare(path, loaded, built, walk, result, sec, states, distances, rate)
    return PoincareRun(built, result, walk, distances, rate, path)


def poincare_analysis(loaded: LoadedExperiment, built: Built, *, section: str | None = None,
                      workers: int | None = None) -> tuple[Any, Any, Any, SimulationOptions, Any]:
    """Fixed point and Jacobian of the return map of a built experiment.

    Returns ``(result, return_map, section, options, linearization)``.
    """
    from .analysis.poincare import Evaluator, ReturnMap, TimeSection, PostImpactSection, find_fixed_point

    cfg = loaded.config.poincare
    period = built.reference.period
    kind = section or cfg.section
    sec = TimeSection(cfg.phase * period) if kind == "time" else PostImpactSection()
    base = simulation_options(loaded, period)
    opts = SimulationOptions(**{**base.__dict__, "rtol": cfg.rtol, "atol": cfg.atol})
    lin = _linearization_for(loaded, built)
    rmap = ReturnMap(built.plant, built.controller, built.saturation, opts, sec, lin, observer=built.observer)
    if cfg.guess is not None:
        if len(cfg.guess) != rmap.dim:
            raise ConfigError(f"{loaded.source}: field 'poincare.guess' has {len(cfg.guess)} values; the {kind} "
                              f"section needs {rmap.dim}.")
        guess = np.array(cfg.guess, dtype=float)
    elif isinstance(sec, TimeSection):
        x_ref = built.reference.full_state(sec.phase)
        n = len(x_ref) // 2
        guess = np.concatenate((x_ref, built.observer.exact_state(x_ref[:n], x_ref[n:])))
    else:
        q0, qd0 = initial_state(loaded, built.reference)
        guess = rmap.from_state(np.concatenate((q0, qd0)))
    with Evaluator(rmap, workers or cfg.workers) as ev:
        result = find_fixed_point(ev, guess, tol=cfg.tolerance, max_iter=cfg.max_iterations, h=cfg.step,
                                  h_check=cfg.check_step)
    return result, rmap, sec, opts, lin


def _write_poincare(path: Path, loaded: LoadedExperiment, built: Built, walk: WalkResult, result: Any, sec: Any,
                    states: np.ndarray, distances: np.ndarray, rate: float) -> None:
    analysis = tracking_errors(built, walk)
    with atomic_h5(path) as f:
        f.attrs.update(provenance(loaded.resolved_yaml(), list(loaded.overrides), specs_used(loaded)))
        f.attrs["status"] = ("stable" if result.stable else "unstable") if result.converged else "not_converged"
        f.attrs["message"] = result.message
        f.attrs["steps_completed"] = walk.steps_completed
        _write_reference(f, loaded, built.reference)
        sim = write_group(f, "simulation", {
            "t": walk.t, "q": walk.q, "qd": walk.qd, "tau": walk.tau, "tau_requested": walk.tau_requested,
            "step": walk.step, "t_step": walk.t_step, **_observer_arrays(built, walk)},
            {"nfev": walk.nfev, "status": walk.status, "message": walk.message,
             "observer": built.observer.describe()})
        imp = walk.impacts
        write_group(sim, "impacts", {"t": imp.t, "q_minus": imp.q_minus, "qd_minus": imp.qd_minus,
                                     "q_plus": imp.q_plus, "qd_plus": imp.qd_plus})
        write_group(f, "analysis", analysis, {"controller": built.controller.describe(),
                                              "saturation": built.saturation.describe()})
        g = write_group(f, "poincare", {
            "fixed_point": result.fixed_point, "jacobian": result.jacobian,
            "jacobian_small_step": result.jacobian_small_step, "eigenvalues": result.eigenvalues.astype(complex),
            "residual": result.residual, "iterates": result.iterates, "residuals": result.residuals}, {
            "section": sec.name, "phase": float(getattr(sec, "phase", float("nan"))),
            "spectral_radius": result.spectral_radius, "stable": result.stable, "converged": result.converged,
            "message": result.message, "jacobian_agreement": result.jacobian_agreement, "fitted_rate": rate,
            "evaluations": result.evaluations, "steps": list(result.steps)})
        write_group(g, "convergence", {"k": np.arange(len(distances)), "distance": distances, "states": states})
