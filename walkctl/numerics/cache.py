"""The user cache directory and content fingerprints.

Generated model modules and compiled kernels live in one per-user directory
that any install (a wheel in site-packages included) can write to:
``$WALKCTL_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/walkctl`` or
``~/.cache/walkctl`` (``~/Library/Caches/walkctl`` on macOS,
``%LOCALAPPDATA%\\walkctl\\Cache`` on Windows).
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
from pathlib import Path
from typing import Any

from .atomic import write_text_atomic  # noqa: F401  (the cache's writes: re-exported for its users)

CACHE_ENV = "WALKCTL_CACHE_DIR"


def cache_dir(*parts: str) -> Path:
    """The cache directory (created on demand), or one of its subdirectories."""
    root = os.environ.get(CACHE_ENV)
    if root:
        base = Path(root)
    elif sys.platform == "darwin":
        base = Path.home() / "Library" / "Caches" / "walkctl"
    elif sys.platform == "win32":
        base = Path(os.environ.get("LOCALAPPDATA", Path.home())) / "walkctl" / "Cache"
    else:
        base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "walkctl"
    path = base.joinpath(*parts)
    path.mkdir(parents=True, exist_ok=True)
    return path


def fingerprint(data: Any, length: int = 16) -> str:
    """A stable hex digest of JSON-able ``data`` (keys sorted, floats by repr)."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:length]


