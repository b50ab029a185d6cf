"""Sensor models for the observers of Chapter 6 (registered under the kind ``sensor``).

* ``encoder`` measures an actuated joint angle (q2, and the 4-link knees);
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
from typing import Any

import numpy as np

from ..exceptions import ConfigError
from ..robots.base import Array

_NOISE_BLOCK = 4096


class Sensor:
    """A scalar measurement of the plant state with bias, noise and sample-and-hold.

    Subclasses define :meth:`signal` (the noise-free physical output) and may
    define :meth:`to_state` (the output in state units, e.g. l1 -> q1).
    """

    kind = "sensor"

    def __init__(self, *, bias: float = 0.0, noise_std: float = 0.0, sample_rate: float | None = None,
                 seed: int = 0):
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

    def describe(self) -> dict[str, Any]:
        return {"kind": self.kind, "bias": self.bias, "noise_std": self.noise_std, "sample_rate": self.sample_rate,
                "seed": self.seed}


class Encoder(Sensor):
    """Rotary encoder on an actuated joint; ``joint`` is the index in q (1 = hip q2, 2, 3 = knees)."""

    kind = "encoder"

    def __init__(self, joint: int = 1, **kw: Any):
        super().__init__(**kw)
        self.joint = int(joint)

    def signal(self, q: Array, qd: Array) -> float:
        return float(q[self.joint])

    def describe(self) -> dict[str, Any]:
        return {**super().describe(), "joint": self.joint}


class RateSensor(Encoder):
    """Joint-rate sensor: the ``gyroscope`` on the stance leg (qd1, the default), or a tachometer."""

    kind = "gyroscope"

    def __init__(self, joint: int = 0, **kw: Any):
        super().__init__(joint=joint, **kw)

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

    def __init__(self, leg_length: float = 1.0, mounting_angle: float = math.pi / 3, **kw: Any):
        super().__init__(**kw)
        if not 0 < mounting_angle < math.pi / 2:
            raise ConfigError(f"laser_triangulation: mounting_angle {mounting_angle} rad must be in (0, pi/2)")
        self.l, self.alpha = float(leg_length), float(mounting_angle)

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

    def describe(self) -> dict[str, Any]:
        return {**super().describe(), "leg_length": self.l, "mounting_angle": self.alpha}
