"""The figure formats of every report, apart from the drawing code (no matplotlib: the command line checks a
``--format`` before anything is computed, and a run without figures never imports matplotlib)."""

from __future__ import annotations

from collections.abc import Sequence

from ..exceptions import ConfigError

#: the formats a report can write
FORMATS = ("png", "pdf")
#: what a report writes when no format is given: PNG alone (each format takes about as long to write, and PNG is
#: what the HTML page shows); ``both`` or ``("png", "pdf")`` adds the PDF files
DEFAULT_FORMATS = ("png",)


def normalize_formats(formats: str | Sequence[str]) -> tuple[str, ...]:
    """The figure formats as a tuple of :data:`FORMATS`: ``"png"``, ``("pdf",)``, ``"both"``, ``".png"``.

    Raises
    ------
    ConfigError
        For an empty selection or a format other than png and pdf.
    """
    items = [formats] if isinstance(formats, str) else list(formats)
    out: list[str] = []
    for item in items:
        name = str(item).strip().lower().lstrip(".")
        for f in (FORMATS if name == "both" else (name,)):
            if f not in FORMATS:
                raise ConfigError(f"figure format {item!r}: accepted are {', '.join(FORMATS)} and both.")
            if f not in out:
                out.append(f)
    if not out:
        raise ConfigError(f"no figure format given; accepted are {', '.join(FORMATS)} and both.")
    return tuple(out)
