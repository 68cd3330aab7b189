"""The user's cache folder for Ressort: ``$XDG_CACHE_HOME/ressort`` (``~/.cache/ressort``).

What is kept there can always be rebuilt (Lark's grammar analysis, numba's compiled
kernels when the sources' folder is read-only, the durations of a suite's cases); a
folder that cannot be made means no cache, never an error."""

from __future__ import annotations

import os
from pathlib import Path


def user_cache_folder() -> Path:
    """Where the cache lives (not created)."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "ressort"


def made_user_cache_folder() -> Path | None:
    """The cache folder, made (private to the user) if missing; None if it cannot be."""
    folder = user_cache_folder()
    try:
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
    except OSError:
        return None
    return folder
