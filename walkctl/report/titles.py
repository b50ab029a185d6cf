"""The titles of a walk's report figures, shared by :mod:`.walk` and :mod:`.observer_figures`."""

from __future__ import annotations

from ..io.results import WalkData
from .figures import saturation_label


def walk_title(data: WalkData, what: str) -> str:
    """Title of a figure of the walk: its name, ``what``, the saturation and a status other than completed."""
    name = f"{data.name}: " if data.name else ""
    status = "" if data.status == "completed" else f" [{data.status}]"
    return f"{name}{what}\n{saturation_label(data.saturation)}{status}"


def reference_title(data: WalkData, what: str) -> str:
    """Title of a figure of the reference alone (mu, polytopes, the tuned step): no saturation, no walk status."""
    name = f"{data.name}: " if data.name else ""
    return f"{name}{what}"
