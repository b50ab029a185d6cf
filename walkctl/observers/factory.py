"""Registry entry points of the observers: sensor configs become :class:`~.sensors.Sensor` objects."""

from __future__ import annotations

from typing import Any

from .. import registry
from .high_gain import HighGainObserver
from .reduced import ReducedObserver

#: joint index of the signal each sensor name measures
_JOINT = {"q1": 0, "q2": 1, "q3": 2, "q4": 3, "qd1": 0, "qd2": 1, "qd3": 2, "qd4": 3}


def build_sensors(robot: Any, sensors: dict[str, Any] | None) -> dict[str, Any]:
    """Sensor objects from ``{signal: {kind: ..., bias: ..., ...}}``."""
    built = {}
    for name, cfg in (sensors or {}).items():
        params = dict(cfg)
        kind = params.pop("kind")
        if kind == "laser_triangulation":
            params["leg_length"] = robot.leg_length
        else:
            params["joint"] = _JOINT[name]
        built[name] = registry.make("sensor", kind, **params)
    return built


def reduced(robot: Any, sensors: dict[str, Any] | None = None, **kw: Any) -> ReducedObserver:
    return ReducedObserver(robot, sensors=build_sensors(robot, sensors), **kw)


def high_gain(robot: Any, sensors: dict[str, Any] | None = None, **kw: Any) -> HighGainObserver:
    return HighGainObserver(robot, sensors=build_sensors(robot, sensors), **kw)
