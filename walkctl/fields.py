"""Building blocks of every config model: strict frozen models and physical quantities.

Every physical parameter of walkctl is a :func:`quantity`: a pydantic field
with its units, bounds and source in the schema (``walkctl schema`` prints
them).  Every float of a config, also inside tuples, lists and mappings, must
be finite and of magnitude below :data:`MAX_MAGNITUDE`, checked at load time
(:class:`Strict`).  The thesis gives no numeric parameters, so a default that
is a project assumption says so (:data:`ASSUMED`).
"""

from __future__ import annotations

import math
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, field_validator
from pydantic_core import PydanticCustomError

ASSUMED = "project default (the thesis gives no numeric parameters)"
#: no physical parameter of walkctl comes near this; beyond it a value is a typo (1e300) that would
#: only show up as an overflow deep inside a design or a simulation
MAX_MAGNITUDE = 1e15


def quantity(default: object, units: str, source: str, description: str, **bounds: Any) -> Any:
    """A field for a physical quantity: units, bounds and source in the schema."""
    return Field(
        default,
        description=f"{description} [{units}]. Source: {source}.",
        json_schema_extra={"units": units, "source": source},
        **bounds,
    )


def unbounded_float(value: object) -> tuple[str, float] | None:
    """The first float in ``value`` (a float, or tuples, lists and mappings of them) that is not finite or
    not below :data:`MAX_MAGNITUDE` in magnitude, as (where it is, e.g. ``"[1]"``, the float); None if none is.

    A nested config model is skipped: it checks its own fields.
    """
    todo: list[tuple[str, Any]] = [("", value)]
    while todo:  # a loop, not recursion: a mapping of plain data (``plant:``) may nest deeply
        where, v = todo.pop()
        if isinstance(v, float):
            if not (math.isfinite(v) and abs(v) < MAX_MAGNITUDE):
                return where, v
        elif isinstance(v, dict):
            todo.extend((f"{where}[{k!r}]", x) for k, x in reversed(v.items()))
        elif isinstance(v, (list, tuple)):
            todo.extend((f"{where}[{i}]", x) for i, x in reversed(list(enumerate(v))))
    return None


class Strict(BaseModel):
    """Unknown fields are errors, models are immutable, and floats must be finite and bounded.

    ``allow_inf_nan=False`` makes pydantic refuse NaN and infinities in every
    float field; :meth:`_bounded_floats` refuses absurd magnitudes (1e300)
    anywhere, and NaN in fields of any type (``dict[str, Any]``).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @field_validator("*", mode="after")
    @classmethod
    def _bounded_floats(cls, value: object) -> object:
        found = unbounded_float(value)
        if found is not None:
            where, bad = found
            raise PydanticCustomError("finite_magnitude", "{element}{value} is not a finite number of magnitude "
                                      "below {limit}", {"element": f"element {where[:80]} = " if where else "",
                                                        "value": f"{bad:g}", "limit": f"{MAX_MAGNITUDE:g}"})
        return value
