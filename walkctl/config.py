"""Pydantic models of a walkctl experiment.

An experiment has the sections ``robot``, ``trajectory``, ``controller``,
``observer``, ``saturation``, ``simulation`` and ``output``.  Each plugin
section is a discriminated union on ``kind``, assembled from the registry by
:func:`experiment_model`, so a third-party plugin that registers a config model
is validated exactly like a built-in one.

Every physical parameter is a field with its units, bounds and source; the
thesis gives no numeric parameters, so every default is a project assumption
and says so.  Loading YAML, config blocks and ``--set`` overrides lives in
:mod:`walkctl.io.experiment`.
"""

from __future__ import annotations

import functools
from typing import Annotated, Any, ClassVar, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, create_model, model_validator

ASSUMED = "project default (the thesis gives no numeric parameters)"


def quantity(default: Any, units: str, source: str, description: str, **bounds: Any) -> Any:
    """A field for a physical quantity: units, bounds and source in the schema."""
    return Field(
        default,
        description=f"{description} [{units}]. Source: {source}.",
        json_schema_extra={"units": units, "source": source},
        **bounds,
    )


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


# --------------------------------------------------------------------- robots
class AcrobotConfig(Strict):
    """Two identical legs with a point mass at the hip (sections 2.1.1, 2.2).

    Identical legs are required because the legs swap roles at every impact;
    the hip mass is what turns the Acrobot into the compass gait.
    """

    kind: Literal["acrobot"] = "acrobot"
    leg_mass: float = quantity(5.0, "kg", ASSUMED, "mass m of one leg", gt=0, le=1e3)
    leg_length: float = quantity(1.0, "m", ASSUMED, "length l of one leg", gt=0, le=10)
    leg_com: float = quantity(0.5, "m", ASSUMED + "; uniform leg",
                              "distance a from the foot to the leg's centre of mass (lc1 of (2.19); lc2 = l - a)",
                              ge=0, le=10)
    leg_inertia: float | None = quantity(None, "kg m^2", ASSUMED + "; null means a uniform rod m l^2/12",
                                         "moment of inertia of one leg about its centre of mass", ge=0, le=1e3)
    hip_mass: float = quantity(0.0, "kg", ASSUMED + "; the compass_gait block sets 10",
                               "point mass at the hip", ge=0, le=1e3)
    gravity: float = quantity(9.81, "m/s^2", "standard gravity, rounded", "gravitational acceleration g", gt=0, le=100)
    slope: float = quantity(0.0, "rad", ASSUMED, "ground slope, positive when the ground descends in the walking "
                            "direction", ge=-0.5, le=0.5)

    @model_validator(mode="after")
    def _com_on_leg(self) -> "AcrobotConfig":
        if self.leg_com > self.leg_length:
            raise ValueError(f"leg_com ({self.leg_com}) must not exceed leg_length ({self.leg_length})")
        return self


class FourLinkConfig(Strict):
    """The 4-link of section 2.1.2: two identical legs of a shank and a thigh, knees actuated.

    Defaults are uniform rods of 2.5 kg and 0.5 m, so that with the knees locked
    straight each leg is the default Acrobot leg.
    """

    kind: Literal["four_link"] = "four_link"
    shank_mass: float = quantity(2.5, "kg", ASSUMED, "mass of one shank", gt=0, le=1e3)
    shank_length: float = quantity(0.5, "m", ASSUMED, "length of one shank", gt=0, le=10)
    shank_com: float = quantity(0.25, "m", ASSUMED + "; uniform rod", "distance from the foot to the shank's "
                                "centre of mass", ge=0, le=10)
    shank_inertia: float | None = quantity(None, "kg m^2", ASSUMED + "; null means a uniform rod m l^2/12",
                                           "moment of inertia of one shank about its centre of mass", ge=0, le=1e3)
    thigh_mass: float = quantity(2.5, "kg", ASSUMED, "mass of one thigh", gt=0, le=1e3)
    thigh_length: float = quantity(0.5, "m", ASSUMED, "length of one thigh", gt=0, le=10)
    thigh_com: float = quantity(0.25, "m", ASSUMED + "; uniform rod", "distance from the knee to the thigh's "
                                "centre of mass", ge=0, le=10)
    thigh_inertia: float | None = quantity(None, "kg m^2", ASSUMED + "; null means a uniform rod m l^2/12",
                                           "moment of inertia of one thigh about its centre of mass", ge=0, le=1e3)
    hip_mass: float = quantity(0.0, "kg", ASSUMED, "point mass at the hip", ge=0, le=1e3)
    gravity: float = quantity(9.81, "m/s^2", "standard gravity, rounded", "gravitational acceleration g", gt=0, le=100)
    slope: float = quantity(0.0, "rad", ASSUMED, "ground slope, positive when the ground descends in the walking "
                            "direction", ge=-0.5, le=0.5)

    @property
    def leg_length(self) -> float:
        return self.shank_length + self.thigh_length

    @model_validator(mode="after")
    def _com_on_segments(self) -> "FourLinkConfig":
        for seg in ("shank", "thigh"):
            if getattr(self, f"{seg}_com") > getattr(self, f"{seg}_length"):
                raise ValueError(f"{seg}_com ({getattr(self, f'{seg}_com')}) must not exceed {seg}_length "
                                 f"({getattr(self, f'{seg}_length')})")
        return self


# --------------------------------------------------------------- trajectories
class StepDesignConfig(Strict):
    """A symmetric reference step of length D and time T, tuned to land at T."""

    #: robot kinds this gait is designed for
    robots: ClassVar[tuple[str, ...]] = ("acrobot",)

    step_length: float = quantity(0.25, "m", ASSUMED, "step length D, the distance between the feet at impact",
                                  gt=0, le=5)
    step_time: float = quantity(0.7, "s", ASSUMED, "step time T", gt=0, le=10)
    xi2_bracket: tuple[float, float] | None = quantity(
        None, "kg m^2/s", "section 4.1.1 (xi2(0) is tuned numerically)",
        "interval searched for xi2(0); null derives one from the step", )
    root_tolerance: float = quantity(1e-13, "rad", "project choice", "tolerance on xi1(T) of the root finder",
                                     gt=0, le=1e-3)
    rtol: float = quantity(1e-12, "1", "project choice", "relative tolerance of the reference integration",
                           gt=0, le=1e-3)
    atol: float = quantity(1e-12, "1", "project choice", "absolute tolerance of the reference integration",
                           gt=0, le=1e-3)
    horizon: float = quantity(1.6, "1", "project choice",
                              "reference is defined on [0, horizon * T] so that late impacts still have one",
                              ge=1.0, le=5.0)
    samples: int = Field(2001, ge=101, le=200001, description="grid points of the stored reference on [0, horizon*T]")


class PseudoPassiveConfig(StepDesignConfig):
    """Pseudo-passive reference of section 4.1.1: w_ref = 0."""

    kind: Literal["pseudo_passive"] = "pseudo_passive"


class MultiStepConfig(StepDesignConfig):
    """Cyclic multi-step reference of section 4.2.1: w_ref = a + b t, designed through the impact map."""

    kind: Literal["multi_step"] = "multi_step"


class FourLinkStepConfig(StepDesignConfig):
    """A 4-link step: the Acrobot design on the embedded Acrobot, plus the knee constraints (4.3).

    The defaults are the gait picked by a scan over D, T, the knee bend and
    b_stance, b_swing (docs/four-link.md): larger swing bends or slower steps
    reach the singular set of the embedded linearization before landing.
    """

    robots: ClassVar[tuple[str, ...]] = ("four_link",)
    step_length: float = quantity(0.2, "m", ASSUMED + "; picked by a scan", "step length D, the distance "
                                  "between the feet at impact", gt=0, le=5)
    step_time: float = quantity(0.5, "s", ASSUMED + "; picked by a scan", "step time T", gt=0, le=10)

    knee_bend: float = quantity(0.2, "rad", ASSUMED + "; picked by a scan", "knee bend c at both ends of the step (stance q3 = -c, "
                                "swing q4 = c)", ge=0, le=1.0)
    stance_bend: float = quantity(-0.1, "rad", ASSUMED + "; b_stance of (4.3), picked by a scan", "mid-step change of the stance "
                                  "knee (negative bends it)", ge=-1.0, le=1.0)
    swing_bend: float = quantity(0.3, "rad", ASSUMED + "; b_swing of (4.3), picked by a scan", "mid-step bend of the swing knee; "
                                 "positive lifts the foot backwards", ge=-1.5, le=1.5)
    knee_poles: tuple[float, float] = quantity((-20.0, -20.0), "1/s", "project choice (section 3.2 leaves "
                                               "the knee loop open)", "poles of the knee constraint-error loop")

    @model_validator(mode="after")
    def _stable_knees(self) -> "FourLinkStepConfig":
        if not all(p < 0 for p in self.knee_poles):
            raise ValueError(f"knee_poles {list(self.knee_poles)} must be negative (a stable knee loop)")
        return self


class FourLinkPseudoPassiveConfig(FourLinkStepConfig):
    """Pseudo-passive 4-link step of section 4.1.2: knees on (4.3), w_ref = 0."""

    kind: Literal["four_link_pseudo_passive"] = "four_link_pseudo_passive"


# ---------------------------------------------------------------- controllers
class AnalyticalConfig(Strict):
    """Analytical design of Theorem 5.3.1 (section 5.3)."""

    kind: Literal["analytical"] = "analytical"
    gains: tuple[float, float, float, float] | None = Field(
        None, description="normalized gains K~ = (K~1..K~4) of (5.18); null designs them from the reference: "
                          "K~2..K~4 from normalized_poles, K~1 so that (5.20) holds with k1_margin. "
                          "lambda^3 - K~4 lambda^2 - K~3 lambda - K~2 must be Hurwitz (NOTES.md item 5)")
    theta: float = quantity(10.0, "1/s", "project choice for our robot (section 5.3 uses 20 for its own)",
                            "amplifying parameter Theta", gt=0, le=1e4)
    normalized_poles: tuple[float, float, float] = Field(
        (-1.0, -2.0, -3.0), description="roots of the normalized chain polynomial; Theta scales them [1]")
    k1_margin: float = quantity(1.5, "1", "project choice", "K~1/K~2 = k1_margin * M^1/M_2, so that (5.20) holds",
                                gt=1, le=100)


class LMIConfig(Strict):
    """LMI design of section 5.2: quadratic stability over a polytope containing mu(t)."""

    kind: Literal["lmi"] = "lmi"
    polytope: Literal["box", "prism"] = Field("prism", description="box: 8 vertices from the bounds of mu "
                                              "(Fig. 5.1a); prism: convex hull of the samples of mu (Fig. 5.1b)")
    decay_rate: float = quantity(1.0, "1/s", "project choice (section 5.2 has none)",
                                 "guaranteed decay rate lambda of the Lyapunov function", ge=0, le=100)
    gain_bound: float | None = Field(None, gt=0, description="bound on ||K||; null minimises ||K||")
    margin: float = quantity(1e-3, "1", "project choice", "epsilon replacing the strict inequalities (5.11)-(5.12)",
                             gt=0, le=1)
    solver: Literal["CLARABEL", "SCS"] = Field("CLARABEL", description="cvxpy SDP solver (both install from pip)")
    gain: tuple[float, float, float, float] | None = Field(None, description="use this K instead of solving")


class TildeAnalyticalConfig(Strict):
    """Theorem 5.6.1 (section 5.6): e~1 = (e1 - mu3 e2)/mu_bar2 and a pole-placed chain."""

    kind: Literal["tilde_analytical"] = "tilde_analytical"
    rate_factor: float = quantity(3.0, "1", "project choice", "poles at -max(min_rate, rate_factor * M1), M1 the "
                                  "bound of |mu~1| (5.58) over the reference", gt=0, le=1000)
    min_rate: float = quantity(8.0, "1/s", "project choice", "slowest allowed closed-loop rate", gt=0, le=1e4)
    poles: tuple[float, float, float, float] | None = Field(None, description="explicit closed-loop poles [1/s]")
    gains: tuple[float, float, float, float] | None = Field(None, description="explicit K, overrides the poles")


class ExtendedAnalyticalConfig(Strict):
    """Theorem 5.4.1 (section 5.4): time-varying transformation to a chain of integrators."""

    kind: Literal["extended_analytical"] = "extended_analytical"
    poles: tuple[float, float, float, float] = Field(
        (-8.0, -9.0, -10.0, -11.0), description="closed-loop poles of (5.34) [1/s]. Source: project choice, about "
        "the speed of the analytical design with Theta = 10", json_schema_extra={"units": "1/s", "source": "project choice"})
    samples: int = Field(201, ge=21, le=100001, description="grid points of the tabulated gain K^(t) (5.35)")


class ApproximateAnalyticalConfig(Strict):
    """Theorem 5.5.1 (section 5.5): eta5..eta8 and mu, the chain (5.41) stabilized by (5.42)."""

    kind: Literal["approximate_analytical"] = "approximate_analytical"
    poles: tuple[float, float, float, float] = Field(
        (-8.0, -9.0, -10.0, -11.0), description="poles of the chain (5.43) [1/s]. Source: project choice, like "
        "extended_analytical", json_schema_extra={"units": "1/s", "source": "project choice"})
    samples: int = Field(201, ge=21, le=100001, description="grid points of the tabulated reference functions")


class PassiveConfig(Strict):
    """Zero hip torque: a passive walker."""

    kind: Literal["passive"] = "passive"


# ------------------------------------------------------------------ observers
class NoObserverConfig(Strict):
    """The controller sees the true state."""

    kind: Literal["none"] = "none"


class SensorModelConfig(Strict):
    """Bias, noise and sample-and-hold of one sensor; the defaults are an ideal, continuous sensor."""

    bias: float = quantity(0.0, "sensor units (rad, rad/s, or m for the laser)", "project choice",
                           "constant offset added to the output", ge=-10, le=10)
    noise_std: float = quantity(0.0, "sensor units", "project choice", "standard deviation of the Gaussian noise "
                                "drawn once per sample (needs sample_rate)", ge=0, le=10)
    sample_rate: float | None = quantity(None, "Hz", "project choice", "sample-and-hold rate; null is continuous",
                                         gt=0, le=1e6)
    seed: int = Field(0, ge=0, description="seed of the noise; the noise of sample k depends only on (seed, k)")

    @model_validator(mode="after")
    def _noise_needs_rate(self) -> "SensorModelConfig":
        if self.noise_std > 0 and self.sample_rate is None:
            raise ValueError(f"noise_std = {self.noise_std} needs a sample_rate: the noise is drawn once per sample")
        return self


class EncoderConfig(SensorModelConfig):
    """Rotary encoder on an actuated joint (q2, the 4-link knees)."""

    kind: Literal["encoder"] = "encoder"


class GyroscopeConfig(SensorModelConfig):
    """Rate sensor: the gyroscope on the stance leg (qd1), or a tachometer on an actuated joint."""

    kind: Literal["gyroscope"] = "gyroscope"


class LaserTriangulationConfig(SensorModelConfig):
    """Laser-beam distance l1 on the stance leg, converted to q1 by (6.5); level ground."""

    kind: Literal["laser_triangulation"] = "laser_triangulation"
    mounting_angle: float = quantity(1.0471975511965976, "rad", "section 6.1.1 (alpha = pi/3)",
                                     "angle alpha between the beam and the stance leg", gt=0, lt=1.5707963267948966)


SensorConfig = Annotated[Union[EncoderConfig, GyroscopeConfig, LaserTriangulationConfig], Field(discriminator="kind")]


class ReducedObserverConfig(Strict):
    """Reduced observer of section 6.1.1: measures q1 (laser) and q2 (encoder), estimates xi2, xi4."""

    kind: Literal["reduced"] = "reduced"
    k2: float = quantity(10.0, "kg m^2/s", "section 6.1.1 (k2 = 10)", "gain of the xi2 estimate; e2 decays at "
                         "k2/d11", gt=0, le=1e5)
    k4: float = quantity(10.0, "1/s", "section 6.1.1 (k4 = 10)", "gain of the xi4 estimate", gt=0, le=1e5)
    initial_error: float = quantity(0.5, "1", "section 6.1.1 (about 50 %)", "relative error of the initial "
                                    "estimates of xi2 and xi4", ge=-2, le=2)
    sensors: dict[Literal["q1", "q2"], SensorConfig] = Field(
        default_factory=dict, description="sensor models by measured signal; q1 defaults to an ideal "
        "laser_triangulation, q2 to an ideal encoder")


class HighGainObserverConfig(Strict):
    """High-gain observer of sections 6.1.2-6.1.3: measures q2 and qd1 (and the 4-link's actuated joints)."""

    kind: Literal["high_gain"] = "high_gain"
    theta: float = quantity(20.0, "1/s", "section 6.1.2 (Theta = 20)", "amplifying parameter Theta of (6.25)",
                            gt=0, le=1e4)
    normalized_poles: tuple[float, float, float, float] = Field(
        (-1.0, -1.5, -2.0, -2.5), description="roots of the error polynomial for Theta = 1, placed by L~ [1]")
    gains: tuple[float, float, float, float] | None = Field(
        None, description="L~ given explicitly instead of placed (the thesis prints -1e4 (0.0046, 0.0791, 0.6026, "
                          "1.7160))")
    initial_error: float = quantity(0.2, "1", "section 6.1.2 (about 20 %)", "relative error of the initial "
                                    "estimates of eta2..eta4", ge=-2, le=2)
    sensors: dict[Literal["q2", "qd1", "q3", "q4", "qd2", "qd3", "qd4"], SensorConfig] = Field(
        default_factory=dict, description="sensor models by measured signal (ideal by default); q3..qd4 are the "
        "4-link's")


# ----------------------------------------------------------------- saturation
class NoSaturationConfig(Strict):
    kind: Literal["none"] = "none"


class ClipSaturationConfig(Strict):
    kind: Literal["clip"] = "clip"
    tau_max: float = quantity(10.0, "N m", "section 5.2-5.3 use +/-10 Nm", "torque limit +/- tau_max per actuator",
                              gt=0, le=1e5)


# ----------------------------------------------------------------- simulation
class InitialError(Strict):
    """Initial error of the plant against the reference's initial state."""

    velocity: float = quantity(0.05, "1", "section 5.2: about 5% of the reference initial velocities",
                               "relative error on the initial joint velocities", ge=-1, le=1)
    position: float = quantity(0.0, "rad", "section 5.2 uses zero position error",
                               "offset added to every initial joint angle", ge=-0.5, le=0.5)
    dq1: float = quantity(0.0, "rad", "project choice (perturbation studies)", "offset added to q1", ge=-1, le=1)
    dq2: float = quantity(0.0, "rad", "project choice (perturbation studies)", "offset added to q2", ge=-1, le=1)
    dqd1: float = quantity(0.0, "rad/s", "project choice (perturbation studies)", "offset added to qd1",
                           ge=-20, le=20)
    dqd2: float = quantity(0.0, "rad/s", "project choice (perturbation studies)", "offset added to qd2",
                           ge=-20, le=20)
    dq3: float = quantity(0.0, "rad", "project choice (4-link only)", "offset added to the stance knee q3",
                          ge=-1, le=1)
    dq4: float = quantity(0.0, "rad", "project choice (4-link only)", "offset added to the swing knee q4",
                          ge=-1, le=1)
    dqd3: float = quantity(0.0, "rad/s", "project choice (4-link only)", "offset added to qd3", ge=-20, le=20)
    dqd4: float = quantity(0.0, "rad/s", "project choice (4-link only)", "offset added to qd4", ge=-20, le=20)


class Push(Strict):
    """An impulsive push at the hip during one step."""

    step: int = Field(..., ge=0, description="index of the step (0-based) in which the push acts")
    phase: float = quantity(0.5, "1", "project choice", "time of the push as a fraction of the step time T",
                            ge=0, le=2)
    impulse: tuple[float, float] = Field(
        (0.0, 0.0), description="impulse (horizontal, vertical) applied at the hip [N s]; positive pushes forward/up",
        json_schema_extra={"units": "N s", "source": "project choice"})


class InitialState(Strict):
    """An explicit initial state, used instead of the reference's (e.g. for a passive walker)."""

    q: tuple[float, float] = Field(..., description="joint angles (q1, q2) [rad]")
    qd: tuple[float, float] = Field(..., description="joint rates (qd1, qd2) [rad/s]")


class SimulationConfig(Strict):
    steps: int = Field(10, ge=1, le=100000, description="number of steps (impacts) to simulate")
    method: Literal["RK45", "DOP853", "Radau", "BDF", "LSODA", "RK23"] = Field(
        "DOP853", description="scipy.integrate.solve_ivp method of the swing phase")
    rtol: float = Field(1e-9, gt=0, le=1e-2, description="relative tolerance of solve_ivp")
    atol: float = Field(1e-10, gt=0, le=1e-2, description="absolute tolerance of solve_ivp")
    initial_error: InitialError = Field(default_factory=InitialError)
    initial_state: InitialState | None = Field(
        None, description="start here instead of at the reference's initial state (initial_error still applies)")
    start_phase: float = quantity(0.0, "1", "section 7.1 (the Poincare section t = T/2 is 0.5)",
                                  "start at the reference state at t = start_phase * T, with the controller clock "
                                  "there (ignored with initial_state)", ge=0, le=1)
    pushes: tuple[Push, ...] = Field((), description="impulsive pushes at the hip (disturbance studies)")
    max_step_time: float = quantity(2.0, "1", "project choice",
                                    "a step without impact for longer than this many step times T is a fall",
                                    gt=1, le=20)
    min_hip_height: float = quantity(0.5, "1", "project choice",
                                     "the robot has fallen when the hip is lower than this fraction of the leg length",
                                     gt=0, lt=1)
    min_step_forward: float = quantity(0.02, "1", "NOTES.md item 12",
                                       "the swing foot must be this fraction of the leg length in front of the "
                                       "stance foot for a ground crossing to count as an impact", ge=0, lt=1)
    sample_time: float = quantity(0.002, "s", "project choice", "spacing of the recorded samples", gt=0, le=1)


class PoincareConfig(Strict):
    """Settings of ``walkctl poincare`` (sections 7.1-7.2)."""

    section: Literal["time", "post_impact"] = Field(
        "time", description="time section t = phase * T within each step (thesis), or just after each impact")
    phase: float = quantity(0.5, "1", "section 7.1 (T/2)", "section time as a fraction of the step time T",
                            ge=0, le=1)
    guess: tuple[float, ...] | None = Field(
        None, description="initial guess of the fixed point in section coordinates: (q1, q2, qd1, qd2) for the "
                          "time section, (q1, qd1, qd2) for the post-impact section; null: from the reference")
    tolerance: float = Field(1e-9, gt=0, le=1e-3, description="Newton stops when max|P(x) - x| is below this")
    max_iterations: int = Field(12, ge=1, le=200, description="Newton iterations")
    step: float = Field(1e-5, gt=0, le=1e-1, description="relative central-difference step of the Jacobian")
    check_step: float = Field(1e-6, gt=0, le=1e-1, description="second step, to check the Jacobian")
    rtol: float = Field(1e-12, gt=0, le=1e-3, description="solve_ivp relative tolerance for P")
    atol: float = Field(1e-12, gt=0, le=1e-3, description="solve_ivp absolute tolerance for P")
    steps: int = Field(150, ge=0, le=100000, description="steps of the long walk that shows the convergence")
    workers: int = Field(2, ge=1, le=256, description="processes evaluating P in parallel")


class OutputConfig(Strict):
    path: str = Field("results/{name}.h5", description="result file; {name} is the experiment file's stem")
    figures: bool = Field(True, description="draw the report figures after the run")


# ------------------------------------------------------------- whole experiment
SECTIONS: tuple[str, ...] = ("robot", "trajectory", "controller", "observer", "saturation")


def plugin_union(kind: str) -> Any:
    """Discriminated union over the config models registered for ``kind``."""
    from . import registry

    models = tuple(m for m in (s.config_model() for s in registry.list(kind)) if m is not None)
    if len(models) == 1:
        return Annotated[models[0], Field(discriminator="kind")]
    return Annotated[Union[models], Field(discriminator="kind")]  # type: ignore[valid-type]


@functools.lru_cache(maxsize=8)
def _experiment_model(registry_signature: tuple[str, ...]) -> type[BaseModel]:
    fields: dict[str, Any] = {
        "name": (str, Field("experiment", description="experiment name, used in output paths")),
        "description": (str, Field("", description="free text")),
    }
    for section in SECTIONS:
        fields[section] = (plugin_union(section), ...)
    fields["simulation"] = (SimulationConfig, Field(default_factory=SimulationConfig))
    fields["plant"] = (dict[str, float], Field(
        default_factory=dict, description="model mismatch: robot fields whose values differ in the simulated plant "
                                          "(e.g. leg_mass: 5.5); the controller and reference keep the robot's"))
    fields["poincare"] = (PoincareConfig, Field(default_factory=PoincareConfig))
    fields["output"] = (OutputConfig, Field(default_factory=OutputConfig))
    return create_model("Experiment", __config__=ConfigDict(extra="forbid", frozen=True), **fields)


def experiment_model() -> type[BaseModel]:
    """The pydantic model of a whole experiment, for the plugins registered now."""
    from . import registry

    return _experiment_model(tuple(s.id for s in registry.list()))


def plugin_params(section: BaseModel) -> dict[str, Any]:
    """A plugin section as keyword arguments for :func:`walkctl.registry.make`."""
    return section.model_dump(exclude={"kind"})
