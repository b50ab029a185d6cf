"""The one check of every file walkctl writes, made before any compute.

Every command that writes (``simulate``, ``tune-trajectory``, ``poincare``, ``sweep``, ``saturation-study``,
``report``, ``animate``, ``export-model``, ``reproduce``, ``init``) and the Python API's ``save``/``report``
call :func:`check_output` on each output they know of before they compute anything. An output is refused
(:class:`~walkctl.exceptions.ConfigError`, exit 2, one paragraph naming the path) when it is

- empty, or a directory;
- an existing file that is not a regular file (a device, a FIFO, a socket): such a file is never opened (a
  FIFO would block the check for ever) and never replaced, even with ``--overwrite`` (a rename onto
  ``/dev/full`` run as root replaces the machine's device node);
- one of the command's inputs (``export-model robot.yaml -o robot.yaml``), by resolved path or by inode;
- in a place where no file can be created: the nearest existing folder is probed by creating and removing a
  temporary file there, because ``os.access`` says yes to root everywhere, ``/proc`` included.

A symlink at the target is accepted: the atomic writer (:mod:`walkctl.numerics.atomic`) replaces the link,
never writes through it. Whether an existing regular file may be replaced (a result of the same
configuration, ``--overwrite``) is each command's rule, decided after this check so that it never opens a
special file.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterable
from pathlib import Path

from ..exceptions import ConfigError
from ..numerics.atomic import refuse_special, special_kind

__all__ = ["check_output", "check_output_folder", "check_outputs", "refuse_special", "special_kind",
           "writable_folder"]


def _same_file(a: Path, b: Path) -> bool:
    try:
        if a.resolve() == b.resolve():
            return True
        return os.path.samefile(a, b)  # a hard link, or two spellings the resolution does not unify
    except OSError:
        return False


def writable_folder(folder: Path) -> Path | None:
    """The nearest existing folder at or above ``folder`` if a file can be created there (probed), else None.

    The probe creates and removes an empty hidden file: ``os.access`` answers for permissions only (and
    always yes to root), not for read-only mounts, ``/proc`` or a full inode table.
    """
    existing = next((p for p in (folder, *folder.parents) if os.path.lexists(p)), Path("."))
    if not existing.is_dir():
        return None
    try:
        fd, name = tempfile.mkstemp(prefix=".walkctl-probe-", dir=existing)
    except OSError:
        return None
    os.close(fd)
    try:
        os.unlink(name)
    except OSError:
        pass
    return existing


def check_output(path: str | os.PathLike[str], *, inputs: Iterable[object] = (),
                 source: object = None, what: str = "output") -> Path:
    """Refuse an output that walkctl must not write (see the module), before any compute.

    Parameters
    ----------
    path
        The file to be written.
    inputs
        The command's input files (the experiment, the sweep file, the robot table, the result read...),
        each a path or a pair (what it is, e.g. "the experiment file itself", path); entries that are not
        paths (None, an object in memory) and paths that do not exist are ignored.
    source
        What the message starts with (the experiment's file), if anything.
    what
        The output's role in the message ("output", "figure", "table").

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    ConfigError
        Naming the path and what is accepted.
    """
    p = Path(path)
    lead = f"{source}: " if source is not None else ""
    shown = f"{lead}the {what} {str(p)!r}"
    if not str(path) or str(p) == ".":
        raise ConfigError(f"{lead}the {what} path is empty; give a file name (e.g. results/walk.h5).")
    if p.is_dir():
        raise ConfigError(f"{shown} is a directory; give a file name in it (e.g. {p / 'walk.h5'}).")
    refuse_special(p, lead, what)
    for given in inputs:
        label, given = given if isinstance(given, tuple) else ("an input of this command", given)
        if isinstance(given, (str, os.PathLike)) and os.path.lexists(given) and _same_file(p, Path(given)):
            raise ConfigError(f"{shown} is {label} ({given}); writing there would destroy it. Give another "
                              f"output file.")
    parent = p.parent if str(p.parent) else Path(".")
    if writable_folder(parent) is None:
        raise ConfigError(f"{shown} cannot be written: no file can be created in {parent} (read-only, missing "
                          f"under a file, or a virtual file system). Give an output in a folder you can write to.")
    return p


def check_outputs(paths: Iterable[str | os.PathLike[str]], **kwargs: object) -> list[Path]:
    """:func:`check_output` of each path (same keyword arguments); returns them as Paths."""
    return [check_output(p, **kwargs) for p in paths]  # type: ignore[arg-type]  # check_output's own keywords


def check_output_folder(folder: str | os.PathLike[str], *, source: object = None, what: str = "output folder",
                        hint: str = "") -> Path:
    """Refuse, before any compute, a folder that walkctl is to write files into (``reproduce -o DIR``,
    ``init DIR``, ``report(directory)``) when it exists and is not a folder, or when no file can be created in
    it (nor in the nearest existing folder above it, if it is to be created).

    Parameters
    ----------
    folder
        The folder (created by the command if missing).
    source
        What the message starts with, if anything.
    what
        The folder's role in the message.
    hint
        A sentence added to the message (e.g. which option takes a file).

    Returns
    -------
    Path
        ``folder``.

    Raises
    ------
    ConfigError
    """
    p = Path(folder)
    lead = f"{source}: " if source is not None else ""
    extra = f" {hint}" if hint else ""
    if not str(folder):
        raise ConfigError(f"{lead}the {what} is empty; give a folder.{extra}")
    if os.path.lexists(p) and not p.is_dir():
        kind = special_kind(os.lstat(p).st_mode) or "a file"
        raise ConfigError(f"{lead}the {what} {str(p)!r} is {kind}, not a folder; give a folder (created if missing)."
                          f"{extra}")
    if writable_folder(p) is None:
        raise ConfigError(f"{lead}the {what} {str(p)!r} cannot be written: no file can be created there (read-only, "
                          f"or a virtual file system). Give a folder you can write to.{extra}")
    return p
