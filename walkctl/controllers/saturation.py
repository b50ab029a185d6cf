"""Torque saturation plugins: ``none``, ``clip`` (+/- tau_max per actuator) and ``actuator`` (the robot's own
limits, ``actuators.torque_limit`` of its table).

Every saturation is one law, :func:`motor_clip`: each motor's torque :math:`u = M_a^{-T}\\tau` is clipped to
its limit and mapped back, :math:`\\tau = M_a^T \\mathrm{clip}(u)`, with :math:`M_a` the identity where the
motors are the actuated joints (then it is the joint-wise clip, bit for bit).  The compiled engine inlines it
(:func:`walkctl.simulation.kernels.loop.saturate`); ``apply``, which the scipy engine calls, runs the same
function.  Its data, :data:`LAYOUT`, come from the plugin's ``kernel(m)``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, ClassVar, Literal, cast

import numpy as np
from pydantic import Field

from ..exceptions import ConfigError
from ..fields import Strict, quantity
from ..numerics import Description
from ..numerics.jit import compiled, inlined
from ..numerics.kernel_data import Layout, Slot
from ..robots.base import Array

if TYPE_CHECKING:
    from ..robots.base import Robot

#: the data of :func:`motor_clip`
LAYOUT = Layout("S", (
    Slot("motors", 1, "-", "the number m of motors (= actuators)"),
    Slot("joint_wise", 1, "-", "1 when the motors are the actuated joints (M_a = I: the clip alone, no products)"),
    Slot("tables", None, "N m, 1", "the limits of the m motors (inf: none), then M_a^-T and M_a^T row-major (m x m "
                                   "each; the identity for motors that are the actuated joints)"),
))
AT = LAYOUT.at


@inlined
def motor_clip(tau_req, S, tau, u):  # noqa: ANN001, ANN201 - numba types
    """tau = M_a^T clip(M_a^-T tau_req, -limit, limit) into tau (m,), S in :data:`LAYOUT`.

    Parameters
    ----------
    tau_req : (m,), N m
        The requested joint torques of the actuated joints.
    S : (2 + m + 2 m^2,), N m and 1
        ``S.motors`` at 0, ``S.joint_wise`` at 1, then the limits, M_a^-T and M_a^T (:data:`LAYOUT`).
    tau : (m,), N m
        The applied torques.
    u : (m,), N m
        Scratch: the motors' clipped torques.
    """
    m = int(S[AT.motors])
    lim = AT.tables
    if S[AT.joint_wise] != 0.0:  # the hot path of most robots: 3 % of a 4-link's walk, measured
        for i in range(m):
            v = tau_req[i]
            if v > S[lim + i]:
                v = S[lim + i]
            elif v < -S[lim + i]:
                v = -S[lim + i]
            tau[i] = v
        return
    inv = lim + m
    fwd = inv + m * m
    for i in range(m):
        v = 0.0
        for j in range(m):
            a = S[inv + i * m + j]
            if a != 0.0:  # the identity map gives tau_req exactly (and no 0 * inf)
                v += a * tau_req[j]
        if v > S[lim + i]:
            v = S[lim + i]
        elif v < -S[lim + i]:
            v = -S[lim + i]
        u[i] = v
    for i in range(m):
        v = 0.0
        for j in range(m):
            a = S[fwd + i * m + j]
            if a != 0.0:
                v += a * u[j]
        tau[i] = v


@compiled
def _apply(tau_req, S, tau, u):  # noqa: ANN001, ANN202 - numba types
    motor_clip(tau_req, S, tau, u)


def saturation_data(limits: Array, block: Array | None = None) -> Array:
    """:data:`LAYOUT` for these motor limits (m,) and motor map M_a (m, m; None: the identity)."""
    limits = np.asarray(limits, dtype=float).reshape(-1)
    m = limits.size
    M = np.eye(m) if block is None else np.asarray(block, dtype=float)
    return LAYOUT.pack(motors=float(m), joint_wise=float(np.array_equal(M, np.eye(m))),
                       tables=np.concatenate((limits, np.linalg.inv(M.T).ravel(), M.T.ravel())))


def apply_saturation(S: Array, tau: Array) -> Array:
    """:func:`motor_clip` from Python: the applied torques (m,) for the requested ``tau``."""
    req = np.ascontiguousarray(tau, dtype=float).reshape(-1)
    out = np.zeros(req.size)
    _apply(req, np.ascontiguousarray(S, dtype=float), out, np.zeros(req.size))
    return out

_Limit = Annotated[float, Field(gt=0, le=1e5)]


class NoSaturationConfig(Strict):
    """Applied torque = requested torque."""

    kind: Literal["none"] = "none"
    #: whether ``simulate`` also walks without the limit, to compare (the thesis's figures of Chapter 5 do)
    compare_unsaturated: ClassVar[bool] = False


class ClipSaturationConfig(Strict):
    """Clip every actuator to +/- its limit."""

    kind: Literal["clip"] = "clip"
    compare_unsaturated: ClassVar[bool] = True
    tau_max: _Limit | dict[str, _Limit] = quantity(
        10.0, "N m", "sections 5.2-5.3 use +/-10 N m", "torque limit +/- tau_max: one for every actuator, or a "
        "mapping by joint name (actuators left out are unlimited)")


class ActuatorSaturationConfig(Strict):
    """Clip every actuator to the robot's own limit (``actuators.torque_limit`` of its table); the default
    saturation of an experiment that names none. A robot that states no limit is not limited."""

    kind: Literal["actuator"] = "actuator"
    #: the robot's own limit is the walk; the request is recorded beside the applied torque
    compare_unsaturated: ClassVar[bool] = False


class NoSaturation:
    """Applied torque = requested torque."""

    @classmethod
    def from_config(cls, config: NoSaturationConfig, **_: object) -> "NoSaturation":
        return cls()

    def apply(self, tau: Array) -> Array:
        """The applied torques: :func:`motor_clip` without limits, as the compiled engine runs it."""
        return apply_saturation(self.kernel(np.size(tau)), tau)

    def oracle_apply(self, tau: Array) -> Array:
        """The requested torques (the test oracle of :meth:`apply`)."""
        return np.asarray(tau, dtype=float)

    def kernel(self, m: int) -> Array:
        """The data of :func:`motor_clip`: no limit."""
        return saturation_data(np.full(m, np.inf))

    def describe(self) -> Description:
        return {"kind": "none"}


class ClipSaturation:
    """Symmetric clipping of each actuator to [-tau_max_i, tau_max_i] [N m]."""

    @classmethod
    def from_config(cls, config: ClipSaturationConfig, *, biped: Robot | None = None, **_: object) -> "ClipSaturation":
        """The registry's entry point; a mapping by joint name needs the ``biped`` to order the actuators."""
        if not isinstance(config.tau_max, dict):
            return cls(config.tau_max)
        biped = cast("Robot", biped)  # a mapping by name: the registry passes the robot
        names = [biped.joint_names[j] for j in biped.actuated]
        unknown = sorted(set(config.tau_max) - set(names))
        if unknown:
            raise ConfigError(f"saturation.tau_max names {', '.join(unknown)}, which no motor drives; the actuated "
                              f"joints are {', '.join(names)}.")
        return cls(np.array([config.tau_max.get(n, np.inf) for n in names]), names)

    def __init__(self, tau_max: float | Array, joints: list[str] | None = None):
        limits = np.asarray(tau_max, dtype=float)
        if not np.all(limits > 0):
            raise ValueError(f"tau_max must be positive, got {tau_max}")
        self.tau_max: float | Array = float(limits) if limits.ndim == 0 else limits
        self.joints = joints

    def apply(self, tau: Array) -> Array:
        """The applied torques: :func:`motor_clip`, as the compiled engine runs it."""
        return apply_saturation(self.kernel(np.size(tau)), tau)

    def oracle_apply(self, tau: Array) -> Array:
        """The clip in numpy (the test oracle of :meth:`apply`)."""
        return np.clip(tau, -self.tau_max, self.tau_max)

    def kernel(self, m: int) -> Array:
        """The data of :func:`motor_clip`: the limit of each actuator, the identity motor map."""
        return saturation_data(np.broadcast_to(np.asarray(self.tau_max, dtype=float), (m,)))

    def describe(self) -> Description:
        limit = self.tau_max if isinstance(self.tau_max, float) else dict(zip(self.joints or [], self.tau_max.tolist()))
        return {"kind": "clip", "tau_max": limit}


class ActuatorSaturation(ClipSaturation):
    """Symmetric clipping of each actuator to the robot's ``actuators.torque_limit`` [N m] (unlimited where the
    table states none): what the motors can give, as the feasibility verdict judges it. For a robot whose motors
    are its actuated joints; :class:`MotorSaturation` for one whose table lists other ``motors``."""

    @classmethod
    def from_config(cls, config: ActuatorSaturationConfig, *, biped: Robot | None = None,  # type: ignore[override]  # may return a MotorSaturation
                    **_: object) -> "ActuatorSaturation | MotorSaturation":
        """The registry's entry point: the limits of ``biped`` (the simulated robot, whose motors they are)."""
        biped = cast("Robot", biped)  # the registry passes the simulated robot
        m = int(biped.n_inputs)
        limits = np.asarray(getattr(biped, "torque_limit", np.full(m, np.inf)), dtype=float).reshape(m)
        names = [str(n) for n in getattr(biped, "motor_names", [biped.joint_names[j] for j in biped.actuated])]
        source = getattr(getattr(biped, "topology", None), "limits_source", "")
        rows = getattr(biped, "motor_map", None)
        if rows is not None:
            block = np.asarray(rows, dtype=float)[:, list(biped.actuated)]
            if not np.array_equal(block, np.eye(m)):
                return MotorSaturation(limits, names, source, block)
        return cls(limits, names, source)

    def __init__(self, tau_max: Array, joints: list[str], source: str = ""):
        super().__init__(tau_max, joints)
        self.source = source

    @property
    def limited(self) -> bool:
        """Whether any actuator has a finite limit."""
        return bool(np.isfinite(np.asarray(self.tau_max, dtype=float)).any())

    def describe(self) -> Description:
        limits = np.asarray(self.tau_max, dtype=float).reshape(-1)
        return {"kind": "actuator", "tau_max": {j: (float(v) if np.isfinite(v) else None)
                                                for j, v in zip(self.joints or [], limits)},
                "source": self.source or "the robot states no limit: unlimited"}


class MotorSaturation:
    """``saturation: actuator`` for motors that are not the actuated joints (RABBIT's hip motors between the
    torso and each femur): each motor's torque :math:`u = M_a^{-T}\\tau` is clipped to its limit and mapped back,
    :math:`\\tau = M_a^T \\mathrm{clip}(u)` (:func:`walkctl.analysis.feasibility.motor_torques`).

    Both engines run :func:`motor_clip` with this motor map.
    """

    def __init__(self, tau_max: Array, motors: list[str], source: str, block: Array):
        self.tau_max = np.asarray(tau_max, dtype=float)
        self.motors = motors
        self.source = source
        self.block = np.asarray(block, dtype=float)
        self._data = saturation_data(self.tau_max, self.block)

    def apply(self, tau: Array) -> Array:
        """The applied torques: :func:`motor_clip`, as the compiled engine runs it."""
        return apply_saturation(self._data, tau)

    def oracle_apply(self, tau: Array) -> Array:
        """The motor-space clip in numpy (the test oracle of :meth:`apply`)."""
        u = np.linalg.solve(self.block.T, np.asarray(tau, dtype=float))
        return self.block.T @ np.clip(u, -self.tau_max, self.tau_max)

    def kernel(self, m: int) -> Array:
        """The data of :func:`motor_clip`: the motors' limits and map."""
        if m != self.tau_max.size:
            raise ValueError(f"{m} actuators, {self.tau_max.size} motors")
        return self._data

    def describe(self) -> Description:
        return {"kind": "actuator", "tau_max": {j: (float(v) if np.isfinite(v) else None)
                                                for j, v in zip(self.motors, self.tau_max)},
                "motor_map": self.block.tolist(), "source": self.source}
