"""Units of swept config fields and of metrics: the ``units`` of a sweep file's axes, parameters and metrics
(:mod:`walkctl.io.results`) and the axis labels of the sweep report.

The unit of a config path (``saturation.tau_max``, ``plant.segments.stance_leg.mass``, ...) comes from the
schema: every physical field is a :func:`walkctl.fields.quantity` whose ``json_schema_extra`` holds its
``units``.  :func:`path_unit` walks the config models along the path (a plugin section through the model of
the plugin named by the base experiment's ``kind``; ``plant`` through the robot's model; list and mapping
entries by name), and falls back to :data:`COMMON_UNITS` and a few name rules.  A unit that depends on the
signal (``rad or rad/s``, ``sensor units``) is resolved from a ``q_<joint>`` / ``qd_<joint>`` component of the
path.  Unknown units are ``None``: no unit is shown.
"""

from __future__ import annotations

import re
import types
import typing
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Union

from pydantic import BaseModel

if TYPE_CHECKING:
    from pydantic.fields import FieldInfo

#: units of common sweep paths, used when the config models cannot be walked
COMMON_UNITS: dict[str, str] = {
    "saturation.tau_max": "N m",
    "simulation.initial_error.velocity": "1",
    "simulation.initial_error.position": "rad",
    "simulation.sample_time": "s",
    "trajectory.step_length": "m",
    "trajectory.step_time": "s",
    "robot.slope": "rad",
    "robot.gravity": "m/s^2",
}
#: the last component of a path -> unit, the last fallback
_NAME_UNITS: dict[str, str] = {"mass": "kg", "length": "m", "com": "m", "inertia": "kg m^2", "slope": "rad",
                               "gravity": "m/s^2", "step_length": "m", "step_time": "s", "tau_max": "N m",
                               "sample_rate": "Hz"}
_SIGNAL = re.compile(r"^(qd|q)(_|\d)")
_AMBIGUOUS = ("rad or rad/s", "sensor units")


def _signal_unit(parts: list[str]) -> str | None:
    """``rad`` for a ``q_<joint>`` (or ``q2``) component of the path, ``rad/s`` for ``qd_<joint>``."""
    for part in reversed(parts):
        m = _SIGNAL.match(part)
        if m:
            return "rad/s" if m.group(1) == "qd" else "rad"
    return None


def _models(annotation: object) -> list[type[BaseModel]]:
    """The pydantic models inside an annotation (through Annotated, Optional, Union, tuple, list, dict)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    out: list[type[BaseModel]] = []
    origin = typing.get_origin(annotation)
    if origin is None:
        return out
    args = typing.get_args(annotation)
    if origin is typing.Annotated:
        args = args[:1]
    elif origin is dict or origin is Mapping:
        args = args[1:]
    for arg in args:
        if arg is not Ellipsis:
            out += [m for m in _models(arg) if m not in out]
    return out


def _is_container(annotation: object) -> bool:
    """Whether the annotation holds its models in a list, tuple or mapping (entries named in the path)."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _is_container(typing.get_args(annotation)[0])
    if origin in (Union, types.UnionType):
        return any(_is_container(a) for a in typing.get_args(annotation))
    return origin in (list, tuple, dict, Mapping)


def _field_units(field: FieldInfo) -> str | None:
    extra = field.json_schema_extra
    if isinstance(extra, Mapping) and isinstance(extra.get("units"), str):
        return str(extra["units"])
    return None


def _walk(models: list[type[BaseModel]], parts: list[str], seen: list[str]) -> str | None:
    """The units of ``parts`` inside the first of ``models`` that has them."""
    if not parts:
        return None
    name, rest = parts[0], parts[1:]
    for model in models:
        field = model.model_fields.get(name)
        if field is None:
            continue
        units = _field_units(field)
        inner = _models(field.annotation)
        if rest and inner:
            if _is_container(field.annotation) and all(rest[0] not in m.model_fields for m in inner):
                found = _walk(inner, rest[1:], seen + [name, rest[0]])  # a list or mapping entry by name
            else:
                found = _walk(inner, rest, seen + [name])
            if found is not None:
                return found
        if units is not None:
            if units in _AMBIGUOUS or units.startswith("sensor units"):
                return _signal_unit(seen + parts)
            return units
    return None


def _section_models(section: str, base: Mapping[str, Any] | None) -> list[type[BaseModel]]:
    """The config models a path's first component leads to."""
    from .. import registry

    if section == "plant":  # robot fields of the simulated plant
        section = "robot"
    if section in ("robot", "trajectory", "controller", "observer", "saturation"):
        block = (base or {}).get(section)
        kind = block.get("kind") if isinstance(block, Mapping) else block if isinstance(block, str) else None
        specs = registry.list_plugins(section)  # the base's plugin first: another axis may change the kind
        ordered = [s for s in specs if s.name == kind] + [s for s in specs if s.name != kind]
        return [m for m in (s.config_model() for s in ordered) if m is not None]
    from .schema import experiment_model

    field = experiment_model().model_fields.get(section)
    return _models(field.annotation) if field is not None else []


def path_unit(path: str, base: Mapping[str, Any] | None = None) -> str | None:
    """The unit of a config path from the schema, e.g. ``"N m"`` for ``saturation.tau_max``.

    Parameters
    ----------
    path : str
        Dotted config path as written in a sweep axis.
    base : mapping, optional
        The resolved base experiment, whose ``kind`` of each plugin section picks the config model.

    Returns
    -------
    str or None
        The schema's units (``"1"`` for a dimensionless quantity), or ``None`` if unknown.
    """
    parts = [p for p in str(path).split(".") if p]
    if not parts:
        return None
    try:
        found = _walk(_section_models(parts[0], base), parts[1:], [parts[0]]) if len(parts) > 1 else None
    except Exception:  # noqa: BLE001 - a plugin's odd model must not break a figure; fall back below
        found = None
    if found is not None:
        return found
    if path in COMMON_UNITS:
        return COMMON_UNITS[path]
    signal = _signal_unit(parts[1:]) if parts[0] in ("simulation", "observer") else None
    return signal or _NAME_UNITS.get(parts[-1])


_BRACKETS = re.compile(r"\[([^\[\]]+)\]")


def description_unit(description: str) -> str | None:
    """The unit written in a metric's description, its last ``[...]`` (``"RMS applied torque [N m]"``)."""
    found = _BRACKETS.findall(description or "")
    return found[-1].strip() if found else None


def with_unit(label: str, unit: str | None) -> str:
    """``"label [unit]"``, or ``label`` when the unit is unknown."""
    return f"{label} [{unit}]" if unit else label
