"""Figure styles of the reports: journal presets, matplotlib styles and style files.

::

    from walkctl.report import report_any
    report_any("results/walk.h5", formats=("pdf",), style="journal-column")

``style`` is one of

* a preset of :data:`PRESETS`: ``journal-column`` (figures 3.5 in wide, 7 pt text) or ``journal-page``
  (7 in wide, 8 pt text), both with PNG files at 300 dpi;
* the name of a matplotlib style (``matplotlib.style.available``, e.g. ``ggplot``);
* the path of a matplotlib style file (``*.mplstyle``: ``key: value`` lines of rcParams).

Every figure of a report is drawn and written inside :func:`style_context`; :func:`fit_figure` (called by
:func:`walkctl.report.walk.save_figure`) then gives it the style's width (the preset's, or the
``figure.figsize`` of a style file) and scales its height by the square root of the width ratio, so that a
figure designed 12 in wide keeps room for its panels in a 3.5 in column; its lines and markers are thinned
by the same factor (at most by half) and its titles are wrapped to the width.  Pages of text (summaries) keep
their size.
"""

from __future__ import annotations

import contextvars
import math
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib
import matplotlib.style
import numpy as np
from matplotlib.figure import Figure

from ..exceptions import ConfigError

_COMMON: dict[str, Any] = {
    "font.family": "serif",
    "mathtext.fontset": "dejavuserif",
    "axes.linewidth": 0.6,
    "grid.linewidth": 0.4,
    "lines.linewidth": 1.0,
    "lines.markersize": 3.0,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "legend.handlelength": 1.6,
    "savefig.dpi": 300,
    "pdf.fonttype": 42,
}

#: preset name -> rcParams; ``figure.figsize`` gives the width every figure is fitted to
PRESETS: dict[str, dict[str, Any]] = {
    "journal-column": {**_COMMON, "figure.figsize": (3.5, 2.6), "font.size": 7.0, "axes.titlesize": 7.0,
                       "axes.labelsize": 7.0, "xtick.labelsize": 6.0, "ytick.labelsize": 6.0,
                       "legend.fontsize": 6.0, "figure.titlesize": 7.5},
    "journal-page": {**_COMMON, "figure.figsize": (7.0, 4.3), "font.size": 8.0, "axes.titlesize": 8.0,
                     "axes.labelsize": 8.0, "xtick.labelsize": 7.0, "ytick.labelsize": 7.0,
                     "legend.fontsize": 7.0, "figure.titlesize": 9.0},
}

#: height of a fitted figure at most [in] (a tall page of text would otherwise run off the paper)
MAX_HEIGHT = 9.5


@dataclass(frozen=True)
class ActiveStyle:
    """What :func:`fit_figure` and the writers need of the style in force."""

    name: str
    width: float | None = None
    dpi: float | None = None


_ACTIVE: contextvars.ContextVar[ActiveStyle | None] = contextvars.ContextVar("walkctl_report_style", default=None)


def _accepted() -> str:
    return (f"a preset ({', '.join(PRESETS)}), a matplotlib style (e.g. {', '.join(sorted(matplotlib.style.available)[:3])}"
            f", ...) or the path of a matplotlib style file (*.mplstyle)")


def resolve_style(style: str | Path | Mapping[str, Any] | None) -> tuple[Any, ActiveStyle] | None:
    """The argument of :func:`matplotlib.style.context` for ``style`` and its :class:`ActiveStyle`.

    Returns ``None`` for ``style=None`` (matplotlib's defaults).

    Raises
    ------
    ConfigError
        If ``style`` is neither a preset, a matplotlib style, nor a readable style file.
    """
    if style is None:
        return None
    if isinstance(style, Mapping):
        rc = dict(style)
        size = rc.get("figure.figsize")
        return rc, ActiveStyle("rcParams", float(size[0]) if size is not None else None,
                               float(rc["savefig.dpi"]) if "savefig.dpi" in rc else None)
    name = str(style)
    if name in PRESETS:
        rc = PRESETS[name]
        return rc, ActiveStyle(name, float(rc["figure.figsize"][0]), float(rc["savefig.dpi"]))
    if name in matplotlib.style.available or name in ("default", "classic"):
        return name, ActiveStyle(name)
    path = Path(name).expanduser()
    if not path.is_file():
        raise ConfigError(f"style {name!r}: no such preset, matplotlib style or style file; accepted: {_accepted()}.")
    try:
        text = path.read_text(encoding="utf-8")
        keys = [line.split("#", 1)[0].split(":", 1)[0].strip() for line in text.splitlines()]
        unknown = [k for k in keys if k and k not in matplotlib.rcParams]
        if unknown:
            raise ValueError(f"unknown rcParams {', '.join(unknown[:3])}")
        from_file = matplotlib.rc_params_from_file(str(path), use_default_template=False, fail_on_error=True)
    except (OSError, ValueError, UnicodeDecodeError) as exc:
        raise ConfigError(f"style file {path}: cannot be read as a matplotlib style file ({exc}); accepted: "
                          f"{_accepted()}.") from None
    params = dict(from_file)
    size = params.get("figure.figsize")
    dpi = params.get("savefig.dpi")
    return params, ActiveStyle(str(path), float(size[0]) if size is not None else None,
                               float(dpi) if isinstance(dpi, (int, float)) else None)


def check_style(style: str | Path | Mapping[str, Any] | None) -> None:
    """Raise :class:`ConfigError` now if ``style`` is not accepted (before any figure is drawn)."""
    resolve_style(style)


@contextmanager
def style_context(style: str | Path | Mapping[str, Any] | None) -> Iterator[ActiveStyle | None]:
    """Draw and write figures in ``style`` (see the module); ``None`` changes nothing.

    Nested contexts are allowed; an inner ``None`` keeps the outer style.
    """
    resolved = resolve_style(style)
    if resolved is None:
        yield _ACTIVE.get()
        return
    rc, active = resolved
    token = _ACTIVE.set(active)
    try:
        with matplotlib.style.context(rc):
            yield active
    finally:
        _ACTIVE.reset(token)


def active_style() -> ActiveStyle | None:
    """The style of the innermost :func:`style_context`, if any."""
    return _ACTIVE.get()


def mark_page(fig: Figure) -> Figure:
    """Mark ``fig`` as a page of text (a summary): :func:`fit_figure` keeps its size, the style only its fonts."""
    setattr(fig, "_walkctl_page", True)
    return fig


def _tokens(line: str) -> list[str]:
    """The words of ``line``, a mathtext ``$...$`` group kept in one word."""
    out: list[str] = []
    for word in line.split(" "):
        if out and out[-1].count("$") % 2 == 1:
            out[-1] += " " + word
        else:
            out.append(word)
    return out


def wrap_title(text: str, width_in: float, fontsize: float) -> str:
    """``text`` with every line longer than ``width_in`` inches (at ``fontsize`` points) broken between words
    (never inside ``$...$``)."""
    chars = max(int(width_in * 72.0 / (0.52 * max(fontsize, 1.0))), 12)
    lines: list[str] = []
    for line in text.split("\n"):
        current = ""
        for word in _tokens(line):
            visible = len(current) + 1 + len(word.replace("$", "").replace("\\", ""))
            if current and visible > chars:
                lines.append(current)
                current = word
            else:
                current = f"{current} {word}" if current else word
        lines.append(current)
    return "\n".join(lines)


def fit_figure(fig: Figure) -> Figure:
    """Give ``fig`` the width of the active style (height scaled by the square root of the width ratio) and
    wrap its titles to that width.  Pages of text (:func:`mark_page`) keep their size."""
    active = _ACTIVE.get()
    if active is None or not active.width or getattr(fig, "_walkctl_page", False):
        return fig
    w, h = fig.get_size_inches()
    if w <= 0 or h <= 0:
        return fig
    ratio = active.width / w
    fig.set_size_inches(active.width, min(h * math.sqrt(ratio), MAX_HEIGHT), forward=False)
    thin = min(max(math.sqrt(ratio), 0.5), 1.0)  # lines drawn for a 12 in figure, thinner in a column
    if thin < 1.0:
        for ax in fig.axes:
            for line in ax.lines:
                line.set_linewidth(line.get_linewidth() * thin)
                line.set_markersize(line.get_markersize() * thin)
            for coll in ax.collections:
                coll.set_linewidth((np.asarray(coll.get_linewidth(), dtype=np.float64) * thin).tolist())
    titles = [getattr(f, "_suptitle", None) for f in (fig, *fig.subfigs)]
    for ax in fig.axes:
        titles += [ax.title, getattr(ax, "_left_title", None), getattr(ax, "_right_title", None)]
    for text in titles:
        if text is not None and text.get_text():
            text.set_text(wrap_title(text.get_text(), active.width * 0.95, text.get_fontsize()))
    return fig


def png_dpi(default: float) -> float:
    """Resolution of PNG files: the active style's ``savefig.dpi`` if it sets one, else ``default``."""
    active = _ACTIVE.get()
    return active.dpi if active is not None and active.dpi else default
