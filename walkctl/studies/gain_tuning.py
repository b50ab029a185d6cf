"""``walkctl tune-gains``: the gentlest value of a law's time-scale gain for which a robot could walk, and converges.

The procedure of ``docs/choosing-gains.md`` (step 3), automated. A law declares the one gain that trades convergence
within a step against the torque it asks for after each impact (:class:`~walkctl.controllers.base.TimeScale`: the
analytical designs' Theta, the hzd law's epsilon, the LMI design's decay rate). For each value of its grid, from
the gentlest to the most aggressive, the experiment walks ``steps`` steps judged by the feasibility verdict at every
instant (torques within the motors' limits, friction, joint ranges, clearance: :mod:`walkctl.analysis.feasibility`);
then, from the gentlest value that walked feasibly on, the Poincaré map's fixed point is searched until one is
stable (spectral radius below 1). That value is chosen. Values whose law asked for more torque than the saturation
applied (a walk that rides the motors' limit, feasible because the limit clips it) come after every value that
stays within it: such a walk converges on the saturation's terms, not on its design's. Every value is walked, so the table also shows the whole
window of values that walk feasibly.

Nothing is written: the experiment file is the user's; the chosen value is printed as the ``--set`` that applies it.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from .. import registry
from ..controllers.base import TimeScale
from ..exceptions import ConfigError, DesignError, SingularityError, TuningError
from ..io.experiment import LoadedExperiment


@dataclass(frozen=True)
class GainTrial:
    """One value of the gain: its walk, verdict and (when tested) the Poincaré map's spectral radius."""

    value: float
    status: str
    steps_completed: int
    feasible: bool
    verdict: str
    peak_torque: float
    peak_requested: float = math.nan
    spectral_radius: float = math.nan
    converged: bool | None = None

    @property
    def walks(self) -> bool:
        """Every step walked, as a robot could."""
        return self.status == "completed" and self.feasible

    @property
    def stable(self) -> bool:
        return bool(self.converged) and self.spectral_radius < 1.0

    @property
    def saturated(self) -> bool:
        """The law asked for more than the saturation applied at some instant (its walk rides the limit)."""
        return bool(self.peak_requested > self.peak_torque * (1.0 + 1e-9))


@dataclass
class GainTuning:
    """What ``walkctl tune-gains`` found: every trial in the order tried, and the chosen one (None: none passed)."""

    gain: str
    units: str
    faster: str
    steps: int
    trials: list[GainTrial] = field(default_factory=list)
    chosen: GainTrial | None = None

    @property
    def window(self) -> tuple[float, float] | None:
        """The gentlest and the most aggressive values that walked feasibly (None: none did)."""
        ok = [t.value for t in self.trials if t.walks]
        return (ok[0], ok[-1]) if ok else None


def time_scale_of(loaded: LoadedExperiment) -> TimeScale:
    """The controller's :class:`TimeScale`, or a ConfigError naming the laws that have one."""
    scale = getattr(type(loaded.config.controller), "time_scale", None)
    if isinstance(scale, TimeScale):
        return scale
    having = []
    for spec in registry.list_plugins("controller"):
        try:
            theirs = getattr(spec.config_model(), "time_scale", None)
        except Exception:  # noqa: BLE001 - a third-party plugin that does not import is not one to name here
            continue
        if isinstance(theirs, TimeScale):
            having.append(f"{spec.name} ({theirs.field})")
    raise ConfigError(f"{loaded.source}: field 'controller': the law {loaded.config.controller.kind!r} has no "
                      f"time-scale gain to tune. Accepted: a controller with one: {', '.join(having)}.")


def variant(loaded: LoadedExperiment, name: str, value: float, steps: int) -> LoadedExperiment:
    """``loaded`` with ``controller.<name> = value`` and ``simulation.steps = steps``: the resolved experiment loaded
    again with those two overrides, so a value out of the field's bounds is the loader's ConfigError naming it.

    Only the fields the experiment set are passed on (``exclude_unset``): what it left to its defaults stays
    unset, so that choices made on what was set (a study's ``stop_on``, :func:`~walkctl.experiment.run.study_stop_on`)
    are the experiment's own."""
    from ..io.experiment import load_experiment

    again = load_experiment(loaded.config.model_dump(mode="json", exclude_unset=True),
                            [f"controller.{name}={value!r}",
                                                                     f"simulation.steps={steps}"],
                            source=loaded.source)
    return dataclasses.replace(again, overrides=(*loaded.overrides, *again.overrides), blocks=loaded.blocks,
                               file_steps=loaded.file_steps)


def tune_gains(loaded: LoadedExperiment, *, values: Sequence[float] | None = None, steps: int = 30,
               poincare: bool = True, on_trial: Callable[[GainTrial], None] | None = None) -> GainTuning:
    """Walk every value of the gain, then test convergence from the gentlest feasible one on (module docstring).

    Parameters
    ----------
    loaded : LoadedExperiment
        The experiment; its controller must declare a :class:`TimeScale`.
    values : sequence of float, optional
        The values to try (default: the law's grid), ordered here from the gentlest to the most aggressive.
    steps : int
        Steps of each walk.
    poincare : bool
        Test convergence by the Poincaré map (the experiment's ``poincare:`` section); False: choose the gentlest
        value that walks feasibly.
    on_trial : callable, optional
        Called with each trial as it is done (progress).

    Returns
    -------
    GainTuning

    Raises
    ------
    ConfigError
        The law has no time-scale gain, or a value is out of the field's bounds (checked before any walk).
    """
    from ..analysis import feasibility as feas
    from ..experiment import BuildCache, build
    from ..experiment.run import poincare_analysis, study_stop_on, walk

    scale = time_scale_of(loaded)
    grid = sorted(set(float(v) for v in (values if values is not None else scale.grid)),
                  reverse=scale.faster == "smaller")
    variants = [variant(loaded, scale.field, v, steps) for v in grid]  # every value checked before any walk
    out = GainTuning(scale.field, scale.units, scale.faster, steps)
    cache = BuildCache()
    built_of = {}
    for v, exp in zip(grid, variants):
        try:
            built = build(exp, cache=cache)
        except (DesignError, TuningError, SingularityError) as exc:  # no design at this value: a result
            trial = GainTrial(v, "design failed", 0, False, str(exc)[:200], math.nan)
        else:
            result = walk(exp, built, planned_steps=float(steps * len(grid)), stop_on=study_stop_on(exp))
            verdict = feas.judge(built.plant, result, built.reference.period, exp.config.feasibility)
            peak = float(np.max(np.abs(result.tau))) if result.tau.size else math.nan
            asked = float(np.max(np.abs(result.tau_requested))) if result.tau_requested.size else math.nan
            # a walk stop_on ended is infeasible at its stop, which its truncated samples no longer show
            feasible = bool(verdict.feasible) and result.status != "infeasible"
            trial = GainTrial(v, result.status, int(result.steps_completed), feasible,
                              verdict.verdict() if result.status == "completed" else result.message[:200], peak,
                              asked)
            built_of[v] = built
        out.trials.append(trial)
        if on_trial is not None:
            on_trial(trial)
    # the gentlest value whose law stays within the saturation first (one that rides the limit converges on the
    # saturation's terms, not its design's), then the saturated ones, each in order from the gentlest
    order = sorted(range(len(out.trials)), key=lambda i: (out.trials[i].saturated, i))
    for i in order:
        trial = out.trials[i]
        if not trial.walks:
            continue
        if not poincare:
            out.chosen = trial
            break
        exp = variants[i]
        result, *_ = poincare_analysis(exp, built_of[trial.value])
        tested = dataclasses.replace(trial, spectral_radius=float(result.spectral_radius),
                                     converged=bool(result.converged))
        out.trials[i] = tested
        if on_trial is not None:
            on_trial(tested)
        if tested.stable:
            out.chosen = tested
            break
    return out
