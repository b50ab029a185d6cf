"""The pydantic model of a walkctl experiment.

An experiment has the plugin sections ``robot``, ``trajectory``,
``controller``, ``observer`` and ``saturation``, each a discriminated union on
``kind`` assembled from the registry (so a third-party plugin that registers a
config model is validated exactly like a built-in one; the models live beside
their plugins), and the sections ``simulation``, ``plant``, ``poincare`` and
``output`` defined here.  Everything sized by the robot is named by joint:
initial offsets and sensors by ``q_<joint>`` / ``qd_<joint>``, initial states
as vectors or mappings by joint name.  Loading YAML, config blocks and
``--set`` overrides lives in :mod:`walkctl.io.experiment`.
"""

from __future__ import annotations

import functools
import warnings
from typing import TYPE_CHECKING, Annotated, Any, Literal, Protocol, Union

from pydantic import BaseModel, Field, create_model, model_validator

from ..analysis.feasibility import FeasibilityConfig
from ..fields import Strict, quantity
from ..simulation.result import count, fall_phrase

if TYPE_CHECKING:
    from ..analysis.feasibility import Feasibility

SECTIONS: tuple[str, ...] = ("robot", "trajectory", "controller", "observer", "saturation")

_LEGACY_OFFSETS = {f"d{v}{i}": f"{v}{i}" for v in ("q", "qd") for i in range(1, 5)}


class InitialError(Strict):
    """Initial error of the plant against the reference's initial state."""

    velocity: float = quantity(0.05, "1", "section 5.2: about 5% of the reference initial velocities",
                               "relative error on the initial joint velocities", ge=-1, le=1)
    position: float = quantity(0.0, "rad", "section 5.2 uses zero position error",
                               "offset added to every initial joint angle", ge=-0.5, le=0.5)
    offsets: dict[str, float] = Field(
        default_factory=dict, description="offsets by signal, q_<joint> [rad] (within +/-1) or qd_<joint> [rad/s] "
                                          "(within +/-20), e.g. {q_pivot: 0.01, qd_hip: -0.1}; the 0.1.0 fields dq1 .. "
                                          "dqd4 still work and land here. Source: project choice (perturbation studies)",
        json_schema_extra={"units": "rad or rad/s", "source": "project choice"})

    @model_validator(mode="before")
    @classmethod
    def _legacy_fields(cls, data: object) -> object:
        if not isinstance(data, dict):
            return data
        legacy = {k: data[k] for k in _LEGACY_OFFSETS if k in data}
        if not legacy:
            return data
        warnings.warn(f"simulation.initial_error.{', '.join(legacy)} are deprecated; use "
                      f"simulation.initial_error.offsets with q_<joint> / qd_<joint> keys", DeprecationWarning,
                      stacklevel=2)
        out = {k: v for k, v in data.items() if k not in legacy}
        offsets = dict(out.get("offsets") or {})
        offsets.update({_LEGACY_OFFSETS[k]: v for k, v in legacy.items() if v != 0})
        out["offsets"] = offsets
        return out

    @model_validator(mode="after")
    def _bounded(self) -> "InitialError":
        for key, value in self.offsets.items():
            limit = 20.0 if key.startswith("qd") else 1.0
            if not -limit <= value <= limit:
                raise ValueError(f"offset {key} = {value} must lie within +/-{limit:g} "
                                 f"{'rad/s' if limit > 1 else 'rad'}")
        return self


class Push(Strict):
    """An impulsive push at the hip during one step."""

    step: int = Field(..., ge=0, description="index of the step (0-based) in which the push acts")
    phase: float = quantity(0.5, "1", "project choice", "time of the push as a fraction of the step time T",
                            ge=0, le=2)
    impulse: tuple[Annotated[float, Field(ge=-1e4, le=1e4)], Annotated[float, Field(ge=-1e4, le=1e4)]] = quantity(
        (0.0, 0.0), "N s", "project choice", "impulse (horizontal, vertical) applied at the hip; positive pushes "
        "forward/up")


_Angle = Annotated[float, Field(ge=-20, le=20)]
_Rate = Annotated[float, Field(ge=-1e3, le=1e3)]


class InitialState(Strict):
    """An explicit initial state, used instead of the reference's (e.g. for a passive walker).

    ``q`` and ``qd`` are vectors in coordinate order, or mappings by joint name
    (joints left out are 0).
    """

    q: tuple[_Angle, ...] | dict[str, _Angle] = quantity(..., "rad", "project choice", "joint angles")
    qd: tuple[_Rate, ...] | dict[str, _Rate] = quantity(..., "rad/s", "project choice", "joint rates")


class SimulationConfig(Strict):
    steps: int = Field(10, ge=1, le=100000, description="number of steps (impacts) to simulate")
    method: Literal["RK45", "DOP853", "Radau", "BDF", "LSODA", "RK23"] = Field(
        "DOP853", description="scipy.integrate.solve_ivp method of the swing phase")
    engine: Literal["auto", "compiled", "scipy"] = Field(
        "auto", description="compiled: the numba engine (DOP853 only, same steps and events as scipy's); scipy: "
                            "solve_ivp; auto: compiled when every plugin in the loop has a kernel, else scipy")
    rtol: float = Field(1e-9, gt=0, le=1e-2, description="relative tolerance of solve_ivp")
    atol: float = Field(1e-10, gt=0, le=1e-2, description="absolute tolerance of solve_ivp")
    initial_error: InitialError = Field(default_factory=InitialError)
    initial_state: InitialState | None = Field(
        None, description="start here instead of at the reference's initial state (initial_error still applies)")
    start_phase: float = quantity(0.0, "1", "section 7.1 (the Poincare section t = T/2 is 0.5)",
                                  "start at the reference state at t = start_phase * T, with the controller clock "
                                  "there (ignored with initial_state)", ge=0, le=1)
    pushes: tuple[Push, ...] = Field((), description="impulsive pushes at the hip (disturbance studies)")
    reference_end: Literal["hold", "continue"] = Field(
        "hold", description="what the controller tracks when a step lasts longer than the reference's T: hold "
                            "(the reference's continuation up to hold_after * T, then its clock stops there, so it "
                            "tracks that state with the mu and feed-forward of that time, as a saturated phase "
                            "variable does), or continue (walkctl 0.1.0: the continuation however long the step, "
                            "on which mu_bar2 crosses zero near 1.13-1.15 T and the designs' conditions no longer "
                            "hold); see docs/observers.md")
    hold_after: float = quantity(1.05, "1", "project choice (docs/observers.md)",
                                 "with reference_end: hold, the controller's clock stops at this multiple of T: past "
                                 "T, so that a walk whose impacts come just after T (the multi-step walk's come at "
                                 "1.004 T) keeps a smooth Poincare map, and before the continuation's first "
                                 "singularity (1.13 T on the shipped references; checked when the experiment is "
                                 "built)", ge=1, le=20)
    max_step_time: float = quantity(2.0, "1", "project choice",
                                    "a step without impact for longer than this many step times T is a fall",
                                    gt=1, le=20)
    max_evaluations: int = Field(
        1_000_000, ge=1000, le=10**9,
        description="a step that needs more right-hand-side evaluations than this ends the walk as "
                    "integration_failed: the closed loop has become too stiff to integrate (a robot spinning out "
                    "of control, an observer diverging); a normal step takes 1e3-1e4")
    max_joint_rate: float = quantity(1000.0, "rad/s", "project choice (docs/result-format.md, status diverged)",
                                     "a joint rate reaching this ends the walk as diverged: the closed loop has left "
                                     "the physical range (an unsaturated law near its singular set, a diverging "
                                     "observer), and the walk ends where it did instead of deep in the blow-up, whose "
                                     "last samples reached 2.5e5-2.9e8 rad/s; walks stay under 40 rad/s, the "
                                     "wildest shipped fall reaches 140 rad/s", gt=10, le=1e6)
    min_hip_height: float = quantity(0.5, "1", "project choice",
                                     "the robot has fallen when the hip is lower than this fraction of the leg length",
                                     gt=0, lt=1)
    min_step_forward: float = quantity(0.02, "1", "docs/thesis-corrections.md item 12",
                                       "the swing foot must be this fraction of the leg length in front of the "
                                       "stance foot for a ground crossing to count as an impact", ge=0, lt=1)
    sample_time: float = quantity(0.001, "s", "project choice: the feasibility verdict judges every sample, and "
                                  "1 ms resolves the torque peak after an impact", "spacing of the recorded samples",
                                  gt=1e-5, le=1)
    stop_on: tuple[Literal["torque", "friction", "liftoff", "clearance", "range", "rate"], ...] = Field(
        (), description="end the walk, as infeasible, at the first sample that breaks one of these conditions of "
                        "the feasibility verdict (walkctl.analysis.feasibility); empty: judge and record only; "
                        "clearance is judged as feasibility.clearance says (auto: only on legs with knees). "
                        "Sweeps and saturation studies judge their walks with every condition unless set")
    check_hypotheses: bool = Field(False, description="deprecated (walkctl 0.2): stop_on: [friction, liftoff, "
                                   "range], the hypotheses of section 2.2; kept one release as an alias")

    @model_validator(mode="after")
    def _alias(self) -> "SimulationConfig":
        if self.check_hypotheses:
            warnings.warn("simulation.check_hypotheses is deprecated; write simulation.stop_on: [friction, liftoff, "
                          "range]", FutureWarning, stacklevel=2)
            if not self.stop_on:
                object.__setattr__(self, "stop_on", ("friction", "liftoff", "range"))
        return self


class PoincareConfig(Strict):
    """Settings of ``walkctl poincare`` (sections 7.1-7.2)."""

    section: Literal["time", "post_impact"] = Field(
        "time", description="time section t = phase * T within each step (thesis), or just after each impact")
    phase: float = quantity(0.5, "1", "section 7.1 (T/2)", "section time as a fraction of the step time T",
                            ge=0, le=1)
    guess: tuple[Annotated[float, Field(ge=-1e3, le=1e3)], ...] | None = Field(
        None, description="initial guess of the fixed point in section coordinates: (q, qd) (and the observer state) "
                          "for the time section, (q without the hip, qd) for the post-impact section; null: from the "
                          "reference")
    tolerance: float = Field(1e-9, gt=0, le=1e-3, description="Newton stops when max|P(x) - x| is below this")
    max_iterations: int = Field(12, ge=1, le=200, description="Newton iterations")
    step: float = Field(1e-5, gt=0, le=1e-1, description="relative central-difference step of the Jacobian")
    check_step: float = Field(1e-6, gt=0, le=1e-1, description="second step, to check the Jacobian")
    rtol: float = Field(1e-12, gt=0, le=1e-3, description="solve_ivp relative tolerance for P")
    atol: float = Field(1e-12, gt=0, le=1e-3, description="solve_ivp absolute tolerance for P")
    steps: int = Field(150, ge=1, le=100000, description="steps of the long walk that shows the convergence (at "
                       "least one: the rate needs the distance after a step)")
    workers: int = Field(2, ge=1, le=256, description="processes evaluating P in parallel")
    analytic_test: bool = Field(False, description="also evaluate the analytic test (7.5)-(7.10), with and without "
                                "the saltation term of the moving impact time (needs a design with a time-varying "
                                "error transformation: extended_analytical)")


class Expect(Strict):
    """What an experiment is expected to do at its full length (``simulation.steps``): the one statement of it,
    read by the test suite (``tests/test_experiments.py``) and printed beside the outcome by ``walkctl simulate``."""

    outcome: Literal["walks", "falls", "infeasible"] = Field(
        description="walks: every step of simulation.steps, feasibly (walkctl.analysis.feasibility); infeasible: "
                    "every step, but not as a robot could (the verdict names the condition); falls: it ends early")
    steps_walked: int | None = Field(None, ge=0, description="falls: the impacts before it ends (0: in the first "
                                                             "step)")
    status: Literal["no_impact", "fell", "singular", "diverged", "integration_failed", "contact_lost", "joint_limit",
                    "impact_infeasible", "controller_singular", "infeasible"] | None = Field(
        None, description="falls: how it ends")
    violation: Literal["torque", "friction", "liftoff", "clearance", "range", "rate"] | None = Field(
        None, description="infeasible: the condition of the first violation")
    why: str = Field(description="one or two sentences: why, with the numbers that show it")

    def verdict(self, status: str, steps_completed: int, steps: int, full: int,
                feasibility: Feasibility | None = None) -> tuple[bool, str]:
        """(the walk of ``steps`` steps did what is expected of the first ``steps`` of ``full``, a sentence
        saying what was expected and what happened).

        ``feasibility`` is the walk's :class:`~walkctl.analysis.feasibility.Feasibility` (None: not judged, as
        for a result file written before walkctl 0.2): ``walks`` needs a feasible walk, ``infeasible`` a
        completed walk that is not."""
        completed = status == "completed" and steps_completed >= steps
        feasible = None if feasibility is None or not feasibility.checked else feasibility.feasible
        first = None if feasibility is None else feasibility.first
        walks = self.outcome != "falls" or (self.steps_walked is not None and steps <= self.steps_walked)
        judged = "" if feasible is None else " feasibly"
        if walks and self.outcome == "infeasible":
            # a shorter run may end before the violation: then only its condition, if it came, is judged
            ok = completed and (feasible is False or (steps < full and feasible is not None)) and (
                self.violation is None or first is None or first.condition == self.violation)
            want = f"walks {count(steps)} infeasibly" + (f" ({self.violation})" if self.violation else "")
        elif walks and self.outcome == "walks":
            ok = completed and feasible is not False
            want = f"walks {count(steps)}{judged}"
        elif walks:  # the first steps of a walk expected to fall after more: walked, feasible or not
            ok = completed
            want = f"walks {count(steps)}"
        else:
            ok = status != "completed" and (self.steps_walked is None or steps_completed == self.steps_walked) and (
                self.status is None or status == self.status)
            n = self.steps_walked
            want = ("falls" if n is None else f"falls in step {n + 1} after {count(n, 'completed step')}") + (
                f" ({self.status})" if self.status else "")
        got = f"walked {count(steps_completed)}" if status == "completed" else (
            f"{fall_phrase(steps_completed)} ({status})")
        if status == "completed" and feasible is not None:
            got += " feasibly" if feasible else f" infeasibly ({first.condition if first else '?'})"
        part = "" if steps == full else f" (of the {full} steps the expectation is for)"
        return ok, f"expected: {want}{part}; {got}: {'as expected' if ok else 'NOT as expected'}"


class OutputConfig(Strict):
    path: str = Field("results/{name}.h5", description="result file; {name} is the experiment file's stem")
    figures: bool = Field(True, description="draw the report figures after the run")


# ------------------------------------------------------------- whole experiment
class SectionConfig(Protocol):
    """A plugin section of an experiment: one of the config models registered for its kind."""

    @property
    def kind(self) -> str: ...

    def model_dump(self, *, mode: str = ..., exclude: set[str] | None = ..., exclude_unset: bool = ...) -> dict[str, Any]: ...


class ExperimentConfig(Protocol):
    """The static view of a model made by :func:`experiment_model` (its plugin sections are unions assembled
    from the registry at run time, so the class itself exists only then)."""

    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def robot(self) -> SectionConfig: ...
    @property
    def trajectory(self) -> SectionConfig: ...
    @property
    def controller(self) -> SectionConfig: ...
    @property
    def observer(self) -> SectionConfig: ...
    @property
    def saturation(self) -> SectionConfig: ...
    @property
    def simulation(self) -> SimulationConfig: ...
    @property
    def plant(self) -> dict[str, Any]: ...
    @property
    def poincare(self) -> PoincareConfig: ...
    @property
    def output(self) -> OutputConfig: ...
    @property
    def expect(self) -> Expect | None: ...
    @property
    def feasibility(self) -> FeasibilityConfig: ...

    def model_dump(self, *, mode: str = ..., exclude: set[str] | None = ..., exclude_unset: bool = ...) -> dict[str, Any]: ...


def plugin_union(kind: str) -> Any:
    """Discriminated union over the config models registered for ``kind``."""
    from .. import registry

    models = tuple(m for m in (s.config_model() for s in registry.list_plugins(kind)) if m is not None)
    if len(models) == 1:
        return Annotated[models[0], Field(discriminator="kind")]
    return Annotated[Union[models], Field(discriminator="kind")]


@functools.lru_cache(maxsize=8)
def _experiment_model(registry_signature: tuple[tuple[str, type[BaseModel] | None], ...]) -> type[BaseModel]:
    fields: dict[str, Any] = {
        "name": (str, Field("experiment", description="experiment name, used in output paths")),
        "description": (str, Field("", description="free text")),
    }
    for section in SECTIONS:
        fields[section] = (plugin_union(section), ...)
    fields["simulation"] = (SimulationConfig, Field(default_factory=SimulationConfig))
    fields["plant"] = (dict[str, Any], Field(
        default_factory=dict, description="model mismatch: robot fields whose values differ in the simulated plant, "
                                          "overlaid on the robot section (a segment by name, e.g. segments: "
                                          "{stance_leg: {mass: 5.5}}; a mirrored leg follows its counterpart); the "
                                          "controller and reference keep the robot's"))
    fields["poincare"] = (PoincareConfig, Field(default_factory=PoincareConfig))
    fields["feasibility"] = (FeasibilityConfig, Field(default_factory=FeasibilityConfig,
                                                      description="how the walks are judged: could a robot do them"))
    fields["output"] = (OutputConfig, Field(default_factory=OutputConfig))
    fields["expect"] = (Expect | None, Field(None, description="what the experiment is expected to do at its full "
                                                               "length, and why"))
    # Strict's config and its check of every float, also in plant: (plain data) and the top-level fields
    return create_model("Experiment", __base__=Strict, **fields)


def experiment_model() -> type[BaseModel]:
    """The pydantic model of a whole experiment, for the plugins registered now."""
    from .. import registry

    # keyed by the config classes too: a plugin module imported again (a reloaded entry point) makes new classes
    # under the same ids, and a model built on the old ones would hand make_from_config configs it refuses
    return _experiment_model(tuple((s.id, s.config_model()) for s in registry.list_plugins()))


def overlay(base: dict[str, Any], changes: dict[str, Any]) -> dict[str, Any]:
    """``base`` with ``changes`` merged in: mappings recursively, lists of named mappings by ``name``.

    ``overlay({"segments": [{"name": "leg", "mass": 5}]}, {"segments": {"leg": {"mass": 6}}})`` changes the
    mass of the segment named ``leg``.

    Raises
    ------
    KeyError
        Naming a list entry that does not exist.
    """
    out = dict(base)
    for key, value in changes.items():
        old = out.get(key)
        if isinstance(old, dict) and isinstance(value, dict):
            out[key] = overlay(old, value)
        elif isinstance(old, (list, tuple)) and isinstance(value, dict) and all(
                isinstance(e, dict) and "name" in e for e in old):
            by_name = {e["name"]: e for e in old}
            missing = sorted(set(value) - set(by_name))
            if missing:
                raise KeyError(f"{key}: no entry named {', '.join(map(str, missing))}; entries: "
                               f"{', '.join(map(str, by_name))}")
            out[key] = [overlay(e, value[e["name"]]) if e["name"] in value else e for e in old]
        else:
            out[key] = value
    return out
