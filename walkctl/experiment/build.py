"""Building an experiment: the plugins from a loaded config, checked against each other.

Every plugin comes from the registry.  Before anything is computed, each is
checked against the robot's capabilities (:func:`walkctl.robots.capabilities`,
``requires`` in its spec), so an invalid combination is a ConfigError naming
the section.  The gait lives on the robot's generalized Acrobot (the
reference's ``robot``); controllers are designed on it, and on a robot with
constrained joints the controller spec's ``wrapper`` turns the design into a
controller of the whole robot.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, TypeVar

import numpy as np

from .. import registry
from ..exceptions import ConfigError, DesignError, ResultFileError, SingularityError, TuningError
from ..io.experiment import LoadedExperiment
from ..io.schema import SECTIONS, overlay
from ..linearization.acrobot_xi import AcrobotLinearization
from ..robots.base import GeneralizedAcrobot, Robot, capabilities
from ..simulation import PushEvent
from ..trajectories.base import Gait
from ..trajectories.hzd_gait import HZDGait
from ..trajectories.reference_step import ReferenceStep

if TYPE_CHECKING:
    from ..controllers.base import Controller, DesignConditions, Saturation
    from ..observers.base import Observer

#: trajectory fields that change how a reference is found, not which reference it is
_TUNING_ONLY = {"xi2_bracket", "root_tolerance", "samples", "horizon"}
#: the config sections each built part depends on (a part is rebuilt only when one of them changes)
STAGES: dict[str, tuple[str, ...]] = {
    "robot": ("robot",),
    "plant": ("robot", "plant"),
    "reference": ("robot", "trajectory"),
    "controller": ("robot", "trajectory", "controller"),
    "observer": ("robot", "trajectory", "observer"),
    "saturation": ("robot", "plant", "saturation"),
}
_T = TypeVar("_T")


@dataclass
class BuildCache:
    """Built parts of experiments, keyed by a hash of the config sections they depend on (:data:`STAGES`).

    A study that runs many variants of one experiment (a basin of attraction, a Monte Carlo over plant
    masses) passes one cache to :func:`build`: the reference is tuned and the controller designed once per
    distinct robot, gait and controller, not once per run.  The parts are shared between the runs, so they
    must not be changed by a walk (walkctl's are not: a walk keeps its state in the engine).
    """

    max_entries: int = 64
    parts: dict[str, Any] = field(default_factory=dict)
    hits: int = 0
    misses: int = 0

    def get(self, loaded: LoadedExperiment, stage: str, make: Callable[[], _T], extra: str = "") -> _T:
        """The part ``stage`` of ``loaded`` (``extra`` distinguishes parts the sections do not determine)."""
        if self.max_entries <= 0:
            return make()
        key = stage + ":" + stage_key(loaded, stage) + extra
        if key in self.parts:
            self.hits += 1
            return self.parts[key]
        self.misses += 1
        value = make()
        if len(self.parts) >= self.max_entries:
            self.parts.pop(next(iter(self.parts)))
        self.parts[key] = value
        return value


def stage_key(loaded: LoadedExperiment, stage: str) -> str:
    """Hash of the sections a built part depends on (:data:`STAGES`)."""
    data = {s: _section(loaded, s) for s in STAGES[stage]}
    dumped = {s: (v.model_dump(mode="json") if hasattr(v, "model_dump") else v) for s, v in data.items()}
    return hashlib.sha256(json.dumps(dumped, sort_keys=True, default=str).encode()).hexdigest()[:20]


@dataclass
class Built:
    """The plugins of one experiment, built from its config.

    ``robot`` is the model the reference and the controller use, ``model`` its
    generalized Acrobot (the reference's), ``plant`` the simulated robot, which
    differs from ``robot`` under model mismatch (``plant:``).  ``linearization``
    is set when the controller needs the order-3 linearization, whose singular
    set then ends a walk (``singular_guard`` of the controller's spec).
    """

    robot: Robot
    reference: ReferenceStep | HZDGait
    controller: Controller
    observer: Observer
    saturation: Saturation
    plant: Robot
    linearization: AcrobotLinearization | None
    #: controller time [s] from which the law is undefined (:attr:`SimulationOptions.controller_horizon`)
    controller_horizon: float = math.inf
    #: the controller's design conditions over every controller time the walk can use (None: it has none)
    conditions_used: DesignConditions | None = None
    #: that window's end [s]: ``hold_after`` T (hold), else the horizon, the table's end or the step limit
    window_end: float = math.nan

    @property
    def model(self) -> GeneralizedAcrobot | Robot:
        """The reference's generalized Acrobot, or for an HZD gait the model robot itself."""
        return self.reference.robot


def _section(loaded: LoadedExperiment, name: str) -> Any:
    return getattr(loaded.config, name)


def check_compatible(loaded: LoadedExperiment, robot: Robot) -> None:
    """Every plugin's ``requires`` against the robot's capabilities, and the controller's and the observer's gait
    family against the trajectory's (:data:`walkctl.registry.FAMILIES`); ConfigError naming the section."""
    trajectory = registry.spec("trajectory", _section(loaded, "trajectory").kind)
    for section in ("controller", "observer"):
        kind = _section(loaded, section).kind
        spec = registry.spec(section, kind)
        if spec.family not in ("any", trajectory.family):
            fits = sorted(s.name for s in registry.list_plugins(section) if s.family in ("any", trajectory.family))
            raise ConfigError(
                f"{loaded.source}: field '{section}.kind': {kind!r} works on {registry.FAMILIES[spec.family]}, and "
                f"the trajectory {trajectory.name!r} is {registry.FAMILIES[trajectory.family]}. Accepted with this "
                f"trajectory: {', '.join(fits) or 'none'}.")
    caps = capabilities(robot)
    for section in ("trajectory", "controller", "observer"):
        kind = _section(loaded, section).kind
        spec = registry.spec(section, kind)
        missing = [c for c in spec.requires if c not in caps]
        if missing:
            why = "; ".join(registry.CAPABILITIES[c] for c in missing)
            raise ConfigError(f"{loaded.source}: field '{section}.kind': {kind!r} needs a robot where {why}, and "
                              f"this robot ({', '.join(robot.joint_names)}; actuated: "
                              f"{', '.join(robot.joint_names[j] for j in robot.actuated) or 'none'}) is not one.")


def build_robot(loaded: LoadedExperiment) -> Robot:
    return registry.make_from_config("robot", loaded.config.robot)


def build_plant(loaded: LoadedExperiment, robot: Robot) -> Robot:
    """The simulated robot: the robot section with the ``plant:`` fields overlaid (model mismatch)."""
    mismatch = dict(loaded.config.plant)
    if not mismatch:
        return robot
    cfg = loaded.config.robot
    if "kind" in mismatch:
        raise ConfigError(f"{loaded.source}: field 'plant.kind': the plant is the robot with some values changed; "
                          f"its kind cannot differ.")
    known = cfg.model_dump(mode="json")
    unknown = sorted(set(mismatch) - set(known))
    if unknown:  # the registry passes unknown keys on as context, where a plugin would ignore them
        raise ConfigError(f"{loaded.source}: field 'plant.{unknown[0]}': the robot ({cfg.kind}) has no field "
                          f"{unknown[0]!r}; accepted: {', '.join(k for k in known if k != 'kind')} (a table "
                          f"robot's segment by name, e.g. plant.segments.stance_leg.mass).")
    try:
        fields = overlay(known, mismatch)
    except KeyError as exc:
        raise ConfigError(f"{loaded.source}: field 'plant': {exc.args[0]}.") from None
    try:
        return registry.make("robot", cfg.kind, **{k: v for k, v in fields.items() if k != "kind"})
    except ConfigError as exc:
        raise ConfigError(f"{loaded.source}: field 'plant' (overlaid on the robot section): {exc}") from None


#: [m] a stored reference must land to this (a tuned one lands to about 1e-11 m)
STORED_LANDING_TOLERANCE = 1e-7


def reference_step(loaded: LoadedExperiment, robot: Robot) -> ReferenceStep:
    """The experiment's reference step (``walkctl tune-trajectory``); ConfigError for a gait of another family
    (an HZD gait is designed, not tuned: ``walkctl optimize-gait``)."""
    kind = loaded.config.trajectory.kind
    family = registry.spec("trajectory", kind).family
    reference = build_reference(loaded, robot) if family == "reference" else None
    if not isinstance(reference, ReferenceStep):  # checked before the gait is built
        raise ConfigError(f"{loaded.source}: field 'trajectory.kind': {kind!r} is {registry.FAMILIES[family]}, not "
                          f"a reference step to tune; its gait is designed by walkctl optimize-gait and checked when "
                          f"an experiment is built (walkctl simulate, walkctl poincare).")
    return reference


def build_reference(loaded: LoadedExperiment, robot: Robot, reference_file: str | Path | None = None
                    ) -> ReferenceStep | HZDGait:
    """Tune the reference, or rebuild the tuned one stored in ``reference_file``."""
    cfg = loaded.config.trajectory
    params = {}  # the tuner's context beside its section: a stored reference's xi2_0
    if reference_file is not None:
        params["xi2_0"] = _stored_xi2(loaded, Path(reference_file))
    # a stored xi2_0 comes from a file: a damaged one (1e308) overflows on its way to the error below, whose
    # paragraph says what is wrong; numpy's RuntimeWarnings around it would only repeat it, badly
    quiet = np.errstate(over="ignore", invalid="ignore", divide="ignore") if reference_file is not None \
        else contextlib.nullcontext()
    try:
        with quiet:
            reference = registry.make_from_config("trajectory", cfg, robot=robot, **params)
        if reference_file is not None and abs(reference.landing_error()) > STORED_LANDING_TOLERANCE:
            raise TuningError(f"its swing foot is {reference.landing_error():.3g} m above the ground at T")
        return reference
    except (TuningError, SingularityError, ValueError) as exc:
        if reference_file is not None and not isinstance(exc, ConfigError):
            raise ResultFileError(f"{reference_file}: the stored xi2_0 = {params['xi2_0']:.10g} does not give a "
                                  f"reference step of this gait ({type(exc).__name__}: {str(exc)[:200]}); the file "
                                  f"was changed or comes from another version. Drop --reference to tune anew.") from None
        if isinstance(exc, SingularityError):  # the reference itself meets the singular set: it cannot be tuned
            raise TuningError(f"{loaded.source}: field 'trajectory' ({cfg.kind}): {str(exc)[:300]}") from None
        if isinstance(exc, TuningError):
            raise
        if isinstance(exc, ConfigError) and str(exc).startswith("trajectory."):
            raise ConfigError(f"{loaded.source}: field '{str(exc).partition(':')[0]}':{str(exc).partition(':')[2]}"
                              ) from None
        raise


def _stored_xi2(loaded: LoadedExperiment, path: Path) -> float:
    from ..io.files.reference import read_reference_design

    design, stored_cfg = read_reference_design(path)
    current = {s: _section(loaded, s).model_dump(mode="json") for s in ("robot", "trajectory")}
    diffs = []
    for s in ("robot", "trajectory"):
        for key, value in current[s].items():
            if s == "trajectory" and key in _TUNING_ONLY:
                continue
            if stored_cfg.get(s, {}).get(key) != value:
                diffs.append(f"{s}.{key}: file {json.dumps(stored_cfg.get(s, {}).get(key))[:80]}, experiment "
                             f"{json.dumps(value)[:80]}")
    if diffs:
        raise ConfigError(f"{path}: the stored reference was tuned for a different robot or gait ("
                          + "; ".join(diffs[:6]) + "). Re-run 'walkctl tune-trajectory' for this experiment, or drop "
                          "--reference to tune anew.")
    try:
        xi2 = float(design["xi2_0"])
    except (KeyError, TypeError, ValueError):
        raise ResultFileError(f"{path}: /reference has no numeric xi2_0 in its design attribute.") from None
    if not math.isfinite(xi2):
        raise ResultFileError(f"{path}: /reference's xi2_0 is {xi2}; the file was changed after walkctl wrote it.")
    return xi2


def build(loaded: LoadedExperiment, reference_file: str | Path | None = None, cache: BuildCache | None = None
          ) -> Built:
    """Build every plugin of the experiment (checks first, then the tuning and the designs).

    With a ``cache``, parts built before for the same config sections are reused (:class:`BuildCache`).
    """
    cache = cache if cache is not None else BuildCache(max_entries=0)
    robot = cache.get(loaded, "robot", lambda: build_robot(loaded))
    check_compatible(loaded, robot)
    plant = cache.get(loaded, "plant", lambda: build_plant(loaded, robot))
    stored = "" if reference_file is None else f":{Path(reference_file).resolve()}"
    reference = cache.get(loaded, "reference", lambda: build_reference(loaded, robot, reference_file), stored)
    model = reference.robot
    c = loaded.config
    cspec = registry.spec("controller", c.controller.kind)

    def make_controller() -> Controller:
        try:
            controller = registry.make_from_config("controller", c.controller, robot=model, reference=reference,
                                                   biped=robot)
        except SingularityError as exc:  # a design that meets a singularity has no solution: not a fall (3)
            raise DesignError(f"{loaded.source}: field 'controller' ({c.controller.kind}): the design is undefined "
                              f"on this reference: {str(exc)[:300]}") from None
        wrapper = cspec.load_wrapper()
        if wrapper is not None and isinstance(reference, ReferenceStep) and reference.robot.constrained_joints:
            controller = wrapper(robot, reference.robot, controller)
        return controller

    controller = cache.get(loaded, "controller", make_controller, stored)
    observer = cache.get(loaded, "observer", lambda: registry.make_from_config(
        "observer", c.observer, robot=robot, model=model, reference=reference), stored)
    # the motors' limits are the simulated robot's (plant: overlays them too)
    saturation = cache.get(loaded, "saturation", lambda: registry.make_from_config(
        "saturation", c.saturation, biped=plant))
    # the order-3 linearization's singular set ends a walk of a Chapter 5 design (a reference step's family)
    lin = AcrobotLinearization(reference.robot) if cspec.singular_guard and isinstance(reference, ReferenceStep) \
        else None
    sim = c.simulation
    horizon, window_end = math.inf, math.nan
    if lin is not None and isinstance(reference, ReferenceStep):
        if sim.reference_end == "hold":
            if sim.hold_after > 1.0:
                _check_controller_times(loaded, reference, sim.hold_after)
            window_end = sim.hold_after * reference.period
        else:
            step_limit = sim.max_step_time * reference.period
            until = getattr(controller, "undefined_after", None)
            zero = until(step_limit) if until is not None else None
            horizon = math.inf if zero is None else zero
            window_end = min(step_limit, horizon, reference.t_max)
    conditions = getattr(controller, "conditions_until", None)
    used = conditions(window_end) if conditions is not None and window_end > reference.period else None
    return Built(robot, reference, controller, observer, saturation, plant, lin, horizon, used, window_end)


def _check_controller_times(loaded: LoadedExperiment, reference: ReferenceStep, hold_after: float) -> None:
    """The controller runs on the reference's continuation up to ``hold_after`` T: mu_bar2 must not vanish there
    (:func:`~walkctl.trajectories.derivatives.continuation_singularity`)."""
    from ..trajectories.derivatives import continuation_singularity

    t_bad = continuation_singularity(reference, hold_after * reference.period)
    if t_bad is not None:
        at = t_bad / reference.period
        raise DesignError(
            f"{loaded.source}: field 'simulation.hold_after': the controller would run on the reference's "
            f"continuation up to {hold_after:g} T, but mu_bar2 = mu2 + mu1 mu3 - mu3' crosses zero there at "
            f"t = {at:.4g} T, where the Chapter 5 designs are undefined. Accepted: a value between 1 and "
            f"{math.floor(at * 1000) / 1000:g}, or simulation.reference_end: continue.")


def specs_used(loaded: LoadedExperiment) -> list[dict[str, Any]]:
    return [registry.spec(s, _section(loaded, s).kind).describe() for s in SECTIONS]


def start_time(loaded: LoadedExperiment, reference: Gait) -> float:
    """Controller time of the initial state: ``start_phase * T`` (0 with an explicit initial state)."""
    sim = loaded.config.simulation
    return 0.0 if sim.initial_state is not None else sim.start_phase * reference.period


def _vector(value: Sequence[float] | Mapping[str, float], robot: Robot, what: str, source: Path) -> np.ndarray:
    names = list(robot.joint_names)
    if isinstance(value, dict):
        unknown = sorted(set(value) - set(names))
        if unknown:
            raise ConfigError(f"{source}: field 'simulation.initial_state.{what}' names {', '.join(unknown)}; the "
                              f"robot's joints are {', '.join(names)}.")
        return np.array([float(value.get(n, 0.0)) for n in names])
    if len(value) != len(names):
        raise ConfigError(f"{source}: field 'simulation.initial_state.{what}' has {len(value)} values; the robot has "
                          f"{len(names)} joints ({', '.join(names)}); give a vector of {len(names)} or a mapping by "
                          f"joint name.")
    return np.array(value, dtype=float)


def initial_state(loaded: LoadedExperiment, built: Built) -> tuple[np.ndarray, np.ndarray]:
    """The initial state with the configured errors.

    The base is ``simulation.initial_state`` if given, else the reference's state
    at ``start_phase * T`` (the constrained joints on their constraints); then the
    relative velocity error, the common angle offset and the per-joint offsets
    (``initial_error.offsets``) are applied.
    """
    return state_at_start(loaded, built.plant, built.reference)


def state_at_start(loaded: LoadedExperiment, robot: Robot, reference: Gait | None
                   ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`initial_state` from the simulated robot and the reference alone (``reference`` may be None when the
    experiment gives ``simulation.initial_state``)."""
    from ..observers.sensors import signal_joint

    sim = loaded.config.simulation
    err = sim.initial_error
    if sim.initial_state is not None:
        q0 = _vector(sim.initial_state.q, robot, "q", loaded.source)
        qd0 = _vector(sim.initial_state.qd, robot, "qd", loaded.source)
    else:
        assert reference is not None, "an experiment without simulation.initial_state starts on its reference"
        x = reference.full_state(start_time(loaded, reference))
        n = len(x) // 2
        q0, qd0 = x[:n].copy(), x[n:].copy()
    q = q0 + err.position
    qd = qd0 * (1.0 + err.velocity)
    for key, value in err.offsets.items():
        try:
            _, rate, j = signal_joint(key, tuple(robot.joint_names))
        except ConfigError as exc:
            raise ConfigError(f"{loaded.source}: field 'simulation.initial_error.offsets.{key}': {exc}") from None
        (qd if rate else q)[j] += value
    return q, qd


def initial_posture(loaded: LoadedExperiment) -> tuple[Robot, np.ndarray]:
    """The simulated robot and the posture a walk of ``loaded`` starts in (:func:`initial_state`'s q), with only
    the robot, the plant and the reference built (no controller design).

    Raises
    ------
    ConfigError, TuningError
        As :func:`build_reference`, or for a bad ``simulation.initial_state``.
    """
    robot = build_robot(loaded)
    plant = build_plant(loaded, robot)
    reference = build_reference(loaded, robot) if loaded.config.simulation.initial_state is None else None
    return plant, state_at_start(loaded, plant, reference)[0]


def push_events(loaded: LoadedExperiment, reference: Gait) -> tuple[PushEvent, ...]:
    return tuple(PushEvent(p.step, p.phase * reference.period, p.impulse) for p in loaded.config.simulation.pushes)
