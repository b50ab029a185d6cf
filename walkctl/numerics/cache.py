"""The user cache directory: where it is, whether its code may run, its locks, checksummed files and notes.

Generated model modules and compiled kernels live in one per-user directory that any install (a wheel in
site-packages included) can write to: ``$WALKCTL_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/walkctl`` or
``~/.cache/walkctl`` (``~/Library/Caches/walkctl`` on macOS, ``%LOCALAPPDATA%\\walkctl\\Cache`` on Windows).

The cache holds code that walkctl runs (Python modules it imports, pickles numba loads), so the trust check
below is a security boundary (the README's section on the cache states the model):

* **Trust.** Cached code is loaded only from a folder owned by the current user and not writable by group or
  others, checked on every folder from the cache root down and on every file before it is read
  (:func:`untrusted_reason`); on a file system without ``flock``, or where the owner of the folder cannot be
  established, the cache is not trusted either. An untrusted cache is not read or written: the run compiles
  into a private folder of its own (:func:`private_root`, removed at exit) and says so in one line on
  standard error, with the fix; with ``$WALKCTL_STRICT_CACHE=1`` (``walkctl --strict-cache``) it is an error
  instead (:class:`CacheError`, exit 2).
* **Damage.** Every entry is written with the sha256 of its content (:func:`write_checked`,
  :func:`read_checked`, the generated models' manifests): a truncated, empty or garbage entry (a killed
  write, a full disk, a bad copy) is detected, not loaded, and rebuilt, with a note. The checksums guard
  against damage, not against tampering (whoever can write the files can write checksums that match): the
  ownership and permission check is the boundary.
* **Locks.** An entry is built under an exclusive ``fcntl.flock`` on its lock file (:func:`entry_lock`),
  which the operating system releases when its holder exits or is killed: two processes never build the same
  entry at once, and a killed build leaves no stale lock.
"""

from __future__ import annotations

import atexit
import errno
import functools
import hashlib
import json
import os
import shutil
import stat
import sys
import tempfile
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

from ..exceptions import ConfigError
from .atomic import write_text_atomic  # noqa: F401  (re-exported: the users of the cache's module write with it)

CACHE_ENV = "WALKCTL_CACHE_DIR"
#: "1": an untrusted or unusable cache is an error (exit 2), not a run compiled in private
STRICT_ENV = "WALKCTL_STRICT_CACHE"
#: the header of a checksummed cache file: this magic, then the sha256 of the rest (32 bytes), then the rest
MAGIC = b"walkctl-checked-1\n"
#: how long :func:`entry_lock` waits for another process's build before it builds without the lock: longer
#: than any single compilation (the walk kernel: about 60 s at load 4), short enough that a holder which hangs
#: does not stop every other run for good
LOCK_TIMEOUT = 900.0


class CacheError(ConfigError):
    """The cache cannot be used: a file where its folder should be, or (strict mode) an untrusted folder."""


def configured_root() -> Path:
    """The cache folder as configured (:envvar:`WALKCTL_CACHE_DIR` or the platform's default), not created."""
    root = os.environ.get(CACHE_ENV)
    if root:
        return Path(root).expanduser()
    if sys.platform == "darwin":
        return Path.home() / "Library" / "Caches" / "walkctl"
    if sys.platform == "win32":
        return Path(os.environ.get("LOCALAPPDATA", Path.home())) / "walkctl" / "Cache"
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "walkctl"


def strict() -> bool:
    """Whether an untrusted or unusable cache is an error (:data:`STRICT_ENV`)."""
    return os.environ.get(STRICT_ENV, "").strip().lower() in ("1", "true", "yes", "on")


# ----------------------------------------------------------------------------------------------- notes
_noted: set[str] = set()


def note(message: str, key: str | None = None) -> None:
    """Print ``message`` as one line on standard error, once per process for each ``key`` (default: itself)."""
    key = message if key is None else key
    if key in _noted:
        return
    _noted.add(key)
    print(f"walkctl: {' '.join(message.split())}", file=sys.stderr, flush=True)


# ----------------------------------------------------------------------------------------------- trust
def _my_uid() -> int | None:
    """The effective user id, None where there is none (Windows)."""
    geteuid = getattr(os, "geteuid", None)
    return geteuid() if geteuid is not None else None


def _owner(st: os.stat_result) -> int | None:
    """The owner of a file as the OS reports it; None when it cannot be established."""
    return getattr(st, "st_uid", None)


def untrusted_reason(path: Path, top: Path | None = None) -> str | None:
    """Why cached code at ``path`` may not be loaded, or None when it may.

    Every folder from ``top`` (default: ``path`` itself) down to ``path`` and ``path`` itself must be owned
    by the current user and not writable by group or others, and must not be a symbolic link.
    """
    path = Path(path)
    chain = [path]
    if top is not None:
        top = Path(top)
        chain = [top] + [p for p in reversed(path.parents) if p.is_relative_to(top) and p != top] + \
                ([path] if path != top else [])
    me = _my_uid()
    for p in chain:
        try:
            st = os.lstat(p)
        except FileNotFoundError:
            continue  # not there yet: nothing to load from it
        except OSError as exc:
            return f"the owner of {p} cannot be established ({exc.strerror})"
        if stat.S_ISLNK(st.st_mode):
            return f"{p} is a symbolic link"
        owner = _owner(st)
        if me is None or owner is None:
            return f"the owner of {p} cannot be established"
        if owner != me:
            return f"{p} is owned by user id {owner}, not by you ({me})"
        if st.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
            return f"{p} is writable by group or others"
    return None


def _flock_reason(folder: Path) -> str | None:
    """Why ``flock`` cannot lock files in ``folder`` (None: it can, or the folder is read-only: no builds)."""
    try:
        import fcntl
    except ImportError:
        return "this system has no fcntl.flock"
    try:
        fd = os.open(folder / ".lock", os.O_RDWR | os.O_CREAT, 0o600)
    except OSError:
        return None  # a read-only cache: nothing is built in it, so nothing needs a lock
    try:
        fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        fcntl.flock(fd, fcntl.LOCK_UN)
    except OSError as exc:
        if exc.errno not in (errno.EWOULDBLOCK, errno.EAGAIN):  # held by another process: flock works
            return f"flock does not work in {folder} ({exc.strerror})"
    finally:
        os.close(fd)
    return None


@functools.lru_cache(maxsize=None)
def _private_root() -> Path:
    path = Path(tempfile.mkdtemp(prefix="walkctl-cache-"))  # 0700, owned by this user
    atexit.register(shutil.rmtree, path, ignore_errors=True)
    return path


def private_root() -> Path:
    """A private cache folder for this process only (0700, removed at exit): code compiled for this run."""
    return _private_root()


def existing_private_root() -> Path | None:
    """:func:`private_root` if this process has made one, else None (without making one)."""
    return _private_root() if _private_root.cache_info().currsize else None


@dataclass(frozen=True)
class CacheState:
    """The cache in use by this process.

    Attributes
    ----------
    root : Path
        The folder cached code is read from and written to: the configured one, or :func:`private_root`.
    configured : Path
        The folder the configuration names.
    trusted : bool
        Whether ``root`` is the configured folder (it passed :func:`untrusted_reason` and the lock check).
    reason : str
        Why the configured folder is not used ("" when it is).
    """

    root: Path
    configured: Path
    trusted: bool
    reason: str = ""


def _not_used(configured: Path, reason: str, fix: str) -> CacheState:
    if strict():
        raise CacheError(f"the cache folder {configured} is not used: {reason}. walkctl loads compiled code only "
                         f"from a folder of your own that no one else can write ({fix}), and --strict-cache "
                         f"(WALKCTL_STRICT_CACHE=1) makes any other cache an error instead of a run compiled in "
                         f"memory.")
    note(f"the cache {configured} is not used ({reason}): compiling in memory for this run; fix: {fix}",
         key=f"untrusted:{configured}")
    return CacheState(private_root(), configured, False, reason)


def _state(configured: Path, strict_mode: bool) -> CacheState:
    own = f"set {CACHE_ENV} to a folder of your own"
    if configured.exists() and not configured.is_dir():
        raise CacheError(f"the cache folder {configured} is not a folder: walkctl keeps its generated models and "
                         f"compiled kernels there. Remove it, or set {CACHE_ENV} to a folder of your own.")
    try:
        configured.mkdir(parents=True, exist_ok=True, mode=0o700)
    except OSError as exc:
        return _not_used(configured, f"it cannot be created: {exc.strerror}", own)
    reason = untrusted_reason(configured)
    if reason is not None:
        fix = f"`chmod go-w {configured}`, or {own}" if "writable" in reason else own
        return _not_used(configured, reason, fix)
    reason = _flock_reason(configured)
    if reason is not None:
        return _not_used(configured, reason, f"set {CACHE_ENV} to a folder on a local file system")
    return CacheState(configured, configured, True)


_states: dict[tuple[str, bool], CacheState] = {}


def state() -> CacheState:
    """The cache this process uses (checked once per configured folder; see the module).

    Raises
    ------
    CacheError
        The configured folder is a file; or, in strict mode, it is not trusted.
    """
    configured = configured_root()
    key = (str(configured), strict())
    if key not in _states:
        _states[key] = _state(configured, key[1])
    return _states[key]


def persistent() -> bool:
    """Whether what this process compiles is kept for later runs (a trusted cache it can write)."""
    st = state()
    return st.trusted and os.access(st.root, os.W_OK)


def cache_dir(*parts: str) -> Path:
    """The cache folder in use (:func:`state`), or one of its subfolders, created on demand when possible.

    A subfolder that cannot be created (a read-only cache) is returned all the same: what is in it is read,
    what would be written to it is compiled in memory instead (the writers say so).
    """
    path = state().root.joinpath(*parts)
    try:
        path.mkdir(parents=True, exist_ok=True, mode=0o700)
    except OSError:
        pass
    return path


# ------------------------------------------------------------------------------------- checked files
def checked_bytes(payload: bytes) -> bytes:
    """``payload`` framed with :data:`MAGIC` and its sha256 (the format of :func:`write_checked`)."""
    return MAGIC + hashlib.sha256(payload).digest() + payload


def unframe(data: bytes) -> bytes | None:
    """The payload of :func:`checked_bytes` output, or None when ``data`` is not intact."""
    head = len(MAGIC) + 32
    if len(data) < head or not data.startswith(MAGIC):
        return None
    payload = data[head:]
    return payload if hashlib.sha256(payload).digest() == data[len(MAGIC):head] else None


def write_private(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (a temporary file renamed onto it), readable by the user only.

    Cache files are 0600 whatever the umask: a group-writable file would fail the trust check.
    """
    path = Path(path)
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.{os.getpid()}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(name, path)
    except BaseException:
        Path(name).unlink(missing_ok=True)
        raise


def write_checked(path: Path, payload: bytes) -> None:
    """Write ``payload`` with its checksum (:func:`checked_bytes`) through :func:`write_private`."""
    write_private(path, checked_bytes(payload))


def entry_untrusted(path: Path, top: Path) -> str | None:
    """:func:`untrusted_reason` for a file of the cache folder ``top``; in strict mode a failure raises.

    Raises
    ------
    CacheError
        In strict mode, for a file that fails the check.
    """
    reason = untrusted_reason(path, top)
    if reason is not None and strict():
        raise CacheError(f"the cache entry {path} is not loaded: {reason}. Fix it with `chmod -R go-w {top}`, "
                         f"or set {CACHE_ENV} to a folder of your own.")
    return reason


def read_checked(path: Path, top: Path) -> tuple[bytes | None, str]:
    """The payload of a checksummed file and "" or, when it may not or cannot be used, None and why.

    ``top``: the cache folder the trust check starts from. The reason is "missing" for an absent file.

    Raises
    ------
    CacheError
        In strict mode, for a file that fails the trust check.
    """
    reason = entry_untrusted(path, top)
    if reason is not None:
        return None, f"untrusted: {reason}"
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        return None, "missing"
    except OSError as exc:
        return None, f"unreadable: {exc.strerror}"
    payload = unframe(data)
    if payload is None:
        return None, "damaged" if data else "empty"
    return payload, ""


# ------------------------------------------------------------------------------------------------- locks
def acquire_lock(path: Path, what: str) -> int | None:
    """An exclusive ``flock`` on the lock file ``path`` for building ``what``: its file descriptor, or None.

    A second process waits (and says so, once, on standard error) until the first releases the lock, exits
    or is killed (the OS drops the locks of a dead process). None where the lock file cannot be created (a
    read-only cache, in which nothing is built) or after :data:`LOCK_TIMEOUT`: the caller builds without it.
    :func:`release_lock` releases it.
    """
    try:
        import fcntl
    except ImportError:  # pragma: no cover  (such a cache is untrusted: private to one process)
        return None
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o600)
    except OSError:
        return None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return fd
    except OSError as exc:
        if exc.errno not in (errno.EWOULDBLOCK, errno.EAGAIN):
            os.close(fd)
            return None
    note(f"waiting for another walkctl process that is building {what} (lock {path})")
    deadline = time.monotonic() + LOCK_TIMEOUT
    while time.monotonic() < deadline:
        time.sleep(0.05)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return fd
        except OSError as exc:
            if exc.errno not in (errno.EWOULDBLOCK, errno.EAGAIN):
                break
    os.close(fd)
    note(f"the lock {path} was held for more than {LOCK_TIMEOUT:.0f} s: building {what} without it")
    return None


def release_lock(fd: int | None) -> None:
    """Release a lock of :func:`acquire_lock` (closing its descriptor releases it)."""
    if fd is not None:
        os.close(fd)


@contextmanager
def entry_lock(path: Path, what: str) -> Iterator[bool]:
    """:func:`acquire_lock` for the body of a ``with``; yields whether the lock is held."""
    fd = acquire_lock(path, what)
    try:
        yield fd is not None
    finally:
        release_lock(fd)


# ------------------------------------------------------------------------------------------- fingerprints
def fingerprint(data: object, length: int = 16) -> str:
    """A stable hex digest of JSON-able ``data`` (keys sorted, floats by repr)."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:length]
