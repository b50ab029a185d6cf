"""Writing a file so that it is never half-written, never written through a link, and never lost.

Every result, figure and table walkctl writes goes through :func:`atomic_path`: the content goes to a hidden
temporary file beside the target (``.<name>.<pid>.<random>.tmp``), which is flushed to disk, given the
permissions of a file created under the user's umask, and renamed onto the target. A rename replaces a
symlink planted at the target instead of writing through it, and a reader sees the old file or the new one,
never a part. Temporary files left by a process that no longer runs (killed mid-write) are removed when the
same target is written again. A target that exists and is not a regular file or a symlink (a device, a
FIFO, a socket) is never replaced: :class:`~walkctl.exceptions.ConfigError` before the body runs and again
just before the rename (:func:`refuse_special`).
"""

from __future__ import annotations

import os
import stat
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

from ..exceptions import ConfigError


def special_kind(mode: int) -> str | None:
    """The kind of a non-regular file from its ``st_mode`` ("a FIFO", "a character device", ...), or None for a
    regular file, a directory or a symlink."""
    for test, name in ((stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"),
                       (getattr(stat, "S_ISDOOR", None), "a door"), (getattr(stat, "S_ISPORT", None), "an event port")):
        if test is not None and test(mode):
            return name
    if stat.S_ISREG(mode) or stat.S_ISDIR(mode) or stat.S_ISLNK(mode):
        return None
    return "a special file"


def refuse_special(path: str | os.PathLike[str], where: str = "", what: str = "output") -> None:
    """Raise :class:`~walkctl.exceptions.ConfigError` if ``path`` exists and is neither a regular file, a
    directory nor a symlink, or is a symlink to such a file (by ``lstat`` and ``stat``: nothing is opened, so
    a FIFO cannot block); ``where`` starts the message, ``what`` names the file's role."""
    kind = None
    for look in (os.lstat, os.stat):  # the file, and what a link there points to (reading it would block too)
        try:
            kind = kind or special_kind(look(path).st_mode)
        except OSError:  # missing, or a dangling link
            pass
    if kind is not None:
        raise ConfigError(f"{where}the {what} {str(path)!r} is {kind}, not a regular file; walkctl never opens or "
                          f"replaces such a file, even with --overwrite. Give a file name in a folder (e.g. "
                          f"results/walk.h5).")


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


def remove_stale_temporaries(path: Path) -> list[Path]:
    """Remove ``.<name>.<pid>.*.tmp`` beside ``path`` whose writing process is gone; returns them."""
    removed = []
    for tmp in path.parent.glob(f".{path.name}.*.tmp"):
        parts = tmp.name[len(path.name) + 2:].split(".")
        if parts and parts[0].isdigit() and not _alive(int(parts[0])):
            tmp.unlink(missing_ok=True)
            removed.append(tmp)
    return removed


def _fsync_dir(directory: Path) -> None:
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:  # not supported here (e.g. some network file systems)
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


@contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """A temporary path to write; on success it is synced and renamed onto ``path`` (see the module).

    The body writes the temporary file by name (``h5py.File(tmp, "w")``, ``fig.savefig(tmp, format=...)``)
    and closes it. On an exception the temporary file is removed and ``path`` is left as it was.

    Raises
    ------
    ConfigError
        ``path`` is a device, a FIFO or a socket (checked by ``lstat``, never opened): a rename would replace
        it with a regular file; or a directory.
    """
    path = Path(path)
    refuse_special(path)
    if path.is_dir():  # a rename onto it fails after the work (IsADirectoryError): say so first
        raise ConfigError(f"the output {str(path)!r} is a directory; walkctl writes a file there. Move the "
                          f"directory away or give another output.")
    path.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(path)
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.{os.getpid()}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        with open(tmp, "rb") as f:
            os.fsync(f.fileno())
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes it 0600
        refuse_special(path)  # again: one may have been made there while the body ran
        os.replace(tmp, path)
        _fsync_dir(path.parent)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` through :func:`atomic_path`."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
