"""Sensor models for the observers of Chapter 6 (registered under the kind ``sensor``).

* ``encoder`` measures a joint angle (the hip q2, knees, a torso);
* ``gyroscope`` measures the stance-leg rate qd1;
* ``laser_triangulation`` measures the distance l1 along a laser beam mounted on
  the stance leg at the angle alpha to it, (6.5)-(6.8), and returns q1 by the
  inverse (6.5).

Every sensor adds ``bias`` and, when ``sample_rate`` is set, holds its output
between samples and adds Gaussian noise drawn per sample from ``seed``: the
noise of sample k (at the global time k / rate) depends only on (seed, k), so a
run is reproducible bit for bit however the integrator steps.  The defaults
are an ideal, continuous sensor.  The simulation latches the held values at
every sample instant (:meth:`Sensor.latch`).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from typing import TYPE_CHECKING, Annotated, Literal, TypedDict, Union, Unpack

import numpy as np
from pydantic import Field, model_validator

from ..exceptions import ConfigError
from ..fields import Strict, quantity
from ..numerics import Description
from ..robots.base import Array

if TYPE_CHECKING:
    from ..robots.base import Robot

_NOISE_BLOCK = 4096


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


def signal_joint(name: str, joint_names: tuple[str, ...]) -> tuple[str, bool, int]:
    """(canonical name, is a rate, joint index) of a measured signal.

    Signals are named ``q_<joint>`` (an angle) and ``qd_<joint>`` (a rate), e.g.
    ``q_hip``, ``qd_pivot``; the 0.1.0 names ``q1``.. ``qdN`` (by coordinate
    number) still work, with a :class:`DeprecationWarning`.

    Raises
    ------
    ConfigError
        For a name that measures no joint of the robot.
    """
    for prefix, rate in (("qd_", True), ("q_", False)):
        if name.startswith(prefix) and name[len(prefix):] in joint_names:
            return name, rate, joint_names.index(name[len(prefix):])
    for prefix, rate in (("qd", True), ("q", False)):
        rest = name[len(prefix):]
        if name.startswith(prefix) and rest.isdigit() and 1 <= int(rest) <= len(joint_names):
            j = int(rest) - 1
            canonical = f"{'qd' if rate else 'q'}_{joint_names[j]}"
            warnings.warn(f"sensor signal {name!r} is deprecated; use {canonical!r}", DeprecationWarning, stacklevel=3)
            return canonical, rate, j
    accepted = ", ".join([f"q_{j}" for j in joint_names] + [f"qd_{j}" for j in joint_names])
    raise ConfigError(f"{name!r} names no joint signal of this robot; accepted: {accepted}.")


class SensorOptions(TypedDict):
    """The keyword arguments every :class:`Sensor` takes (a subclass passes them on)."""

    bias: float
    noise_std: float
    sample_rate: float | None
    seed: int


class Sensor:
    """A scalar measurement of the plant state with bias, noise and sample-and-hold.

    Subclasses define :meth:`signal` (the noise-free physical output) and may
    define :meth:`to_state` (the output in state units, e.g. l1 -> q1).
    """

    kind = "sensor"

    def __init__(self, *, bias: float, noise_std: float, sample_rate: float | None, seed: int):
        if noise_std > 0 and sample_rate is None:
            raise ConfigError(f"{self.kind} sensor: noise_std = {noise_std} needs a sample_rate (the noise is drawn "
                              f"once per sample); set sample_rate, e.g. 1000 Hz.")
        self.bias, self.noise_std = float(bias), float(noise_std)
        self.sample_rate = None if sample_rate is None else float(sample_rate)
        self.seed = int(seed)
        self._blocks: dict[int, Array] = {}
        self._held: float | None = None

    # --------------------------------------------------------------- noise
    def noise(self, k: int) -> float:
        """The noise of sample ``k``: a function of (seed, k) only."""
        if self.noise_std == 0.0:
            return 0.0
        b, i = divmod(k, _NOISE_BLOCK)
        if b not in self._blocks:
            self._blocks[b] = np.random.default_rng([self.seed, b]).standard_normal(_NOISE_BLOCK)
        return self.noise_std * float(self._blocks[b][i])

    def sample_index(self, t_global: float) -> int:
        return int(math.floor(t_global * self.sample_rate + 1e-9)) if self.sample_rate else 0

    # ------------------------------------------------------------ measuring
    def signal(self, q: Array, qd: Array) -> float:
        raise NotImplementedError

    def to_state(self, y: float) -> float:
        """Measured output in state units (identity unless the sensor measures something else)."""
        return y

    def latch(self, t_global: float, q: Array, qd: Array) -> None:
        """Sample now: hold signal + bias + noise of this sample until the next one."""
        k = self.sample_index(t_global)
        self._held = self.signal(q, qd) + self.bias + self.noise(k)

    def read(self, q: Array, qd: Array) -> float:
        """The current output in state units."""
        if self.sample_rate is None:
            return self.to_state(self.signal(q, qd) + self.bias)
        if self._held is None:
            raise RuntimeError(f"{self.kind} sensor read before its first sample")
        return self.to_state(self._held)

    def describe(self) -> Description:
        return {"kind": self.kind, "bias": self.bias, "noise_std": self.noise_std, "sample_rate": self.sample_rate,
                "seed": self.seed}


class Encoder(Sensor):
    """Rotary encoder on an actuated joint; ``joint`` is the index in q (1 = hip q2, 2, 3 = knees)."""

    kind = "encoder"

    def __init__(self, joint: int, **kw: Unpack[SensorOptions]):
        super().__init__(**kw)
        self.joint = int(joint)

    @classmethod
    def from_config(cls, config: SensorModelConfig, *, joint: int, **_: object) -> "Encoder":
        """The registry's entry point: this sensor on the joint of index ``joint``."""
        return cls(joint, bias=config.bias, noise_std=config.noise_std, sample_rate=config.sample_rate,
                   seed=config.seed)

    @classmethod
    def ideal(cls, joint: int) -> "Encoder":
        """A continuous sensor without bias or noise (the config's defaults)."""
        return cls.from_config(GyroscopeConfig() if cls is RateSensor else EncoderConfig(), joint=joint)

    def signal(self, q: Array, qd: Array) -> float:
        return float(q[self.joint])

    def describe(self) -> Description:
        return {**super().describe(), "joint": self.joint}


class RateSensor(Encoder):
    """Joint-rate sensor: the ``gyroscope`` on the stance leg (qd1, the default), or a tachometer."""

    kind = "gyroscope"

    def signal(self, q: Array, qd: Array) -> float:
        return float(qd[self.joint])


class LaserTriangulation(Sensor):
    """The laser-beam measurement of q1, (6.5)-(6.8), on level ground.

    The sensor sits at the distance ``l`` from the foot along the stance leg
    and its beam makes the angle ``alpha`` with the leg (Figs. 6.1-6.2).  With
    :math:`\\tilde q_1 = q_1 + \\pi/2` the angle between leg and ground, and the beam on the
    side where that angle is :math:`\\pi - \\tilde q_1`, the sine rule in the triangle
    foot-sensor-spot gives the measured beam length

    .. math:: l_1 = l\\,\\frac{\\sin\\tilde q_1}{\\sin(\\tilde q_1 - \\alpha)},\\qquad \\tilde q_1 > \\alpha,

    decreasing in :math:`\\tilde q_1`, and (6.5) inverts it:

    .. math:: \\tilde q_1 = \\arcsin\\frac{l_1\\sin\\alpha}{\\sqrt{l^2 + l_1^2 - 2 l l_1\\cos\\alpha}}
              \\ (l_1 \\ge l/\\cos\\alpha),\\qquad \\pi - \\arcsin(\\cdot)\\ (l_1 \\le l/\\cos\\alpha).

    (6.7) simplifies to :math:`d\\tilde q_1/dl_1 = -l\\sin\\alpha/(l^2 + l_1^2 - 2 l l_1\\cos\\alpha)`,
    whose magnitude is at most :math:`1/(l\\sin\\alpha)` (6.8).
    """

    kind = "laser_triangulation"

    def __init__(self, leg_length: float, mounting_angle: float, **kw: Unpack[SensorOptions]):
        super().__init__(**kw)
        if not 0 < mounting_angle < math.pi / 2:
            raise ConfigError(f"laser_triangulation: mounting_angle {mounting_angle} rad must be in (0, pi/2)")
        self.l, self.alpha = float(leg_length), float(mounting_angle)

    @classmethod
    def from_config(cls, config: LaserTriangulationConfig, *, leg_length: float, **_: object) -> "LaserTriangulation":
        """The registry's entry point: the beam on a stance leg of ``leg_length`` [m]."""
        return cls(leg_length, config.mounting_angle, bias=config.bias, noise_std=config.noise_std,
                   sample_rate=config.sample_rate, seed=config.seed)

    @classmethod
    def ideal(cls, leg_length: float) -> "LaserTriangulation":
        return cls.from_config(LaserTriangulationConfig(), leg_length=leg_length)

    def beam_length(self, q1: float) -> float:
        """l1 for the stance-leg angle q1 (on level ground)."""
        qt = q1 + math.pi / 2
        return self.l * math.sin(qt) / math.sin(qt - self.alpha)

    def ground_angle(self, l1: float) -> float:
        """q~1(l1) of (6.5)."""
        l, a = self.l, self.alpha
        r = math.sqrt(l * l + l1 * l1 - 2 * l * l1 * math.cos(a))
        base = math.asin(min(1.0, l1 * math.sin(a) / r))
        return base if l1 >= l / math.cos(a) else math.pi - base

    def sensitivity(self, l1: float) -> float:
        """dq~1/dl1 of (6.7), simplified."""
        l, a = self.l, self.alpha
        return -l * math.sin(a) / (l * l + l1 * l1 - 2 * l * l1 * math.cos(a))

    def signal(self, q: Array, qd: Array) -> float:
        return self.beam_length(float(q[0]))

    def to_state(self, y: float) -> float:
        return self.ground_angle(y) - math.pi / 2

    def describe(self) -> Description:
        return {**super().describe(), "leg_length": self.l, "mounting_angle": self.alpha}


def build_sensors(robot: Robot, configs: Mapping[str, SensorConfig], defaults: Mapping[str, Sensor],
                  source: str) -> dict[str, Sensor]:
    """Sensors by canonical signal name: the configured ones (``{signal: SensorConfig}``) over ``defaults``.

    Raises
    ------
    ConfigError
        For a signal the observer does not use, or a laser on anything but q1.
    """
    from .. import registry

    out = dict(defaults)
    for name, cfg in configs.items():
        canonical, rate, joint = signal_joint(name, tuple(robot.joint_names))
        if canonical not in defaults:
            raise ConfigError(f"{source}.sensors.{name}: this observer does not use {canonical}; it measures "
                              f"{', '.join(defaults)}.")
        spec = registry.spec("sensor", cfg.kind)
        if cfg.kind == "laser_triangulation" and (rate or joint != 0):
            raise ConfigError(f"{source}.sensors.{name}: the laser triangulation of (6.5) measures the stance-leg "
                              f"angle, q_{robot.joint_names[0]}, only.")
        out[canonical] = spec.load()(cfg, joint=joint, leg_length=robot.leg_length)
    return out
