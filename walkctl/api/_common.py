"""What the API's results share: the base class :class:`_Result` (the result file, in memory or on disk, and
the report's figures) and the helpers of their tables (an optional import, units, NaN padding)."""

from __future__ import annotations

import importlib
import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..exceptions import ConfigError, ResultFileError
from ..io.files.layout import write_image
from ..io.files.walk import WalkData
from ..io.units import description_unit

if TYPE_CHECKING:
    from matplotlib.figure import Figure


# --------------------------------------------------------------------------- helpers
def checked_suffix(path: str | os.PathLike[str], suffixes: Sequence[str], what: str) -> Path:
    """``path`` when its suffix is one of ``suffixes`` (any case), else a ConfigError: ``<path>: <what>; got ...``,
    ``what`` saying what each suffix writes."""
    path = Path(path)
    if path.suffix.lower() not in suffixes:
        raise ConfigError(f"{path}: {what}; got the suffix {path.suffix or '(none)'!r}.")
    return path


def _optional(module: str, what: str) -> Any:
    """Import an optional dependency of the API, or say how to install it."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise ImportError(f"{what} needs {module}, which is not installed. Install the API extra: "
                          f"pip install \"walkctl[api]\" (or: pip install {module}).") from exc


def _units_of(description: str) -> str:
    """The units in the last ``[...]`` of a description (``"peak torque [N m]"`` -> ``"N m"``), else ``""``."""
    return description_unit(description) or ""


def _count(n: int, word: str) -> str:
    """``"1 step"``, ``"3 steps"``."""
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def _attrs(units: str, description: str) -> dict[str, str]:
    return {"units": units, "long_name": description}


def _file_attrs(data: WalkData, name: str) -> dict[str, Any]:
    """The root attributes of a result file worth carrying into an xarray Dataset."""
    keep = ("kind", "status", "message", "steps_completed", "walkctl_version", "schema_version", "created", "config",
            "overrides")
    return {"name": name, **{k: data.attrs[k] for k in keep
                             if k in data.attrs and isinstance(data.attrs[k], (str, int, float))}}


# --------------------------------------------------------------------------- results
class _Result:
    """What every result has: its data, its file (in memory or on disk) and its figures."""

    kind = "result"
    data: Any

    def __init__(self, data: Any, *, path: str | os.PathLike[str] | None = None,
                 image: bytes | Callable[[], bytes] | None = None) -> None:
        self.data = data
        self.path = None if path is None else Path(path)
        # a result computed in this process makes its file's bytes only when they are asked for (save, report)
        self._image = image

    @property
    def name(self) -> str:
        """The experiment's (or sweep's) name."""
        return str(getattr(self.data, "name", "") or (self.path.stem if self.path is not None else ""))

    def _summary(self) -> str:
        return ""

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name}: {self._summary()}>"

    #: the figure of :meth:`_repr_html_` (a notebook's view of the result), if this result draws it
    _repr_figure = ""

    def _key_numbers(self) -> list[tuple[str, str]]:
        """(label, value) rows of :meth:`_repr_html_`."""
        return []

    def _repr_figure_name(self) -> str:
        return self._repr_figure

    def _repr_html_(self) -> str:
        """A notebook's view: the verdict, the key numbers as a table and a small figure (no file is written)."""
        import base64
        import html

        from ..report.page import figure_png

        rows = "".join(f"<tr><th style='text-align:left'>{html.escape(k)}</th><td style='text-align:left'>"
                       f"{html.escape(v)}</td></tr>" for k, v in self._key_numbers())
        parts = [f"<div><p><b>{html.escape(type(self).__name__)} {html.escape(self.name)}</b>: "
                 f"{html.escape(self._summary())}</p>", f"<table>{rows}</table>" if rows else ""]
        chosen = self._repr_figure_name()
        if chosen in self._figure_functions():
            try:
                png = figure_png(self.figure(chosen), dpi=45)
            except (ValueError, KeyError, IndexError) as exc:  # a partial file: the table alone
                parts.append(f"<p>(no {html.escape(chosen)} figure: {html.escape(str(exc)[:100])})</p>")
            else:
                parts.append(f'<img alt="{html.escape(chosen)}" '
                             f'src="data:image/png;base64,{base64.b64encode(png).decode("ascii")}">')
        return "".join(parts) + "</div>"

    # ----------------------------------------------------------------- files
    def image(self) -> bytes:
        """The bytes of the result file (the file :meth:`save` writes)."""
        if callable(self._image):
            self._image = self._image()
        if self._image is None:
            if self.path is None:
                raise ResultFileError(f"{self!r} holds no result file to save.")
            self._image = self.path.read_bytes()
        return self._image

    def save(self, path: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
        """Write the result file (HDF5, atomically): the file the command line writes for this run.

        Parameters
        ----------
        path : str or Path
            The file to write (``.h5``).
        overwrite : bool
            Replace an existing file.

        Returns
        -------
        Path
            ``path``; :func:`load` reads it back.

        Raises
        ------
        ConfigError
            If ``path`` is a directory, a device, FIFO or socket (even with ``overwrite``), or cannot be
            written (:func:`walkctl.io.outputs.check_output`), or exists and ``overwrite`` is false.
        """
        from ..io.outputs import check_output

        target = check_output(path)
        if target.exists() and not overwrite:
            raise ConfigError(f"{target} exists; pass overwrite=True to replace it.")
        return write_image(target, self.image())

    def report(self, directory: str | os.PathLike[str] | None = None, *, formats: Sequence[str] = ("png",),
               style: str | None = None) -> list[Path]:
        """Write what ``walkctl report`` writes for this result's file: every figure and the HTML page
        ``<stem>.html`` (summary tables, the walk played in the page, the figures embedded; it opens offline).

        Parameters
        ----------
        directory : str or Path, optional
            Where to write (default: beside the result file). A result without a file (simulated in memory) is
            first saved there as ``<name>.h5``, the page's source, so ``directory`` is then required.
        formats : sequence of str
            ``png`` (the default) and/or ``pdf`` (the page embeds the PNGs).
        style : str, optional
            A preset (``journal-column``, ``journal-page``), a matplotlib style or a style file.

        Returns
        -------
        list of Path
            The written files, the page last.

        Raises
        ------
        ValueError
            For an in-memory result without ``directory``.
        ConfigError
            If that ``<name>.h5`` exists already (as :meth:`save`), or ``directory`` (default: the result
            file's folder) is a file or cannot be written (:func:`walkctl.io.outputs.check_output_folder`).
        """
        from ..io.outputs import check_output_folder
        from ..report import report_any

        source = self.path
        where = Path(directory) if directory is not None else source.parent if source is not None else None
        if where is not None:  # before anything is drawn: report("walk.html") names a file, not a folder
            check_output_folder(where, what="report folder", hint="report() takes the folder to write the figures "
                                "and the page into.")
        if source is None:
            if directory is None:
                raise ValueError(f"this {self.kind} has no result file; report(directory) saves it there first")
            Path(directory).mkdir(parents=True, exist_ok=True)
            source = self.save(Path(directory) / f"{self.name or self.kind}.h5")
        return report_any(source, Path(directory) if directory is not None else None, formats, style)

    # ----------------------------------------------------------------- figures
    def _figure_functions(self) -> dict[str, Callable[[Any], Figure]]:
        return {}

    @property
    def figure_names(self) -> list[str]:
        """The figures :meth:`figure` can draw for this result (those ``walkctl report`` draws for its file)."""
        return list(self._figure_functions())

    def figure(self, name: str) -> Figure:
        """Draw one report figure.

        Parameters
        ----------
        name : str
            One of :attr:`figure_names`, e.g. ``"positions_velocities"``, ``"torque"``, ``"stick_figures"`` or
            ``"summary"`` for a walk, ``"heatmaps"`` or ``"curves"`` for a sweep.

        Returns
        -------
        matplotlib.figure.Figure

        Raises
        ------
        ValueError
            For a figure this result has not.
        """
        functions = self._figure_functions()
        if name not in functions:
            raise ValueError(f"no figure {name!r} for this {self.kind}; available: {', '.join(functions)}")
        return functions[name](self.data)

    def figures(self, names: Sequence[str] | None = None) -> dict[str, Figure]:
        """Draw report figures (all of :attr:`figure_names`, or ``names``).

        Returns
        -------
        dict
            Figure name -> matplotlib Figure.
        """
        return {name: self.figure(name) for name in (names if names is not None else self.figure_names)}

    def save_figures(self, directory: str | os.PathLike[str], *, names: Sequence[str] | None = None,
                     formats: Sequence[str] = ("png",), stem: str | None = None) -> list[Path]:
        """Draw figures and write them as ``<directory>/<stem>_<figure>.<format>``.

        Parameters
        ----------
        directory : str or Path
            Created if missing.
        names : sequence of str, optional
            Figures to draw (default: all of :attr:`figure_names`).
        formats : sequence of str
            ``png`` and/or ``pdf``.
        stem : str, optional
            File name prefix (default: the result file's stem, else the name).

        Returns
        -------
        list of Path
            The written files.

        Raises
        ------
        ConfigError
            ``directory`` is a file or cannot be written (before any figure is drawn).
        """
        from ..report.walk import save_figure

        bad = [f for f in formats if f not in ("png", "pdf")]
        if bad:
            raise ValueError(f"formats: {bad[0]!r}; accepted are png and pdf.")
        from ..io.outputs import check_output_folder

        out = check_output_folder(directory, what="figure folder", hint="save_figures() takes the folder to write "
                                  "the figures into.")
        out.mkdir(parents=True, exist_ok=True)
        prefix = stem or (self.path.stem if self.path is not None else self.name or self.kind)
        written: list[Path] = []
        for name in (names if names is not None else self.figure_names):
            written += save_figure(self.figure(name), out / f"{prefix}_{name}", formats)
        return written
