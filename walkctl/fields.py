"""Building blocks of every config model: strict frozen models and physical quantities.

Every physical parameter of walkctl is a :func:`quantity`: a pydantic field
with its units, bounds and source in the schema (``walkctl schema`` prints
them).  Floats reject NaN and infinities at load time.  The thesis gives no
numeric parameters, so a default that is a project assumption says so
(:data:`ASSUMED`).
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field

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
    """Unknown fields are errors, models are immutable, and floats must be finite."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
