"""Pick a writable place for numba's compiled-code cache before anything is compiled.

numba caches every ``cache=True`` function in ``NUMBA_CACHE_DIR`` if set, else
next to its module (``__pycache__``), else in the user's cache directory; when
none of them can be written (a read-only install on a machine whose home is
read-only too) it raises ``RuntimeError`` at import and SpringLab would not
start. ``configure()`` runs when ``springlab.model`` is imported, before numba
is: it checks those places and, only when none is writable, points
``NUMBA_CACHE_DIR`` at a private per-user folder in the temporary directory,
or as a last resort turns on-disk caching off (each start then compiles
again). Either fallback logs one warning that says why. No Qt, no numba import
unless caching must be turned off.
"""

from __future__ import annotations

import logging
import os
import stat
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

__all__ = ["CacheChoice", "configure", "choice", "describe", "will_compile"]

logger = logging.getLogger(__name__)

#: The package folders that hold ``cache=True`` functions.
_PACKAGE = Path(__file__).resolve().parent
_MODULE_DIRS = (_PACKAGE / "model", _PACKAGE / "app")


@dataclass(frozen=True)
class CacheChoice:
    """Where compiled kernels are cached: ``kind``, the folder (None when off) and why, if unusual."""

    kind: str  # "NUMBA_CACHE_DIR", "in-tree", "user", "temporary" or "off"
    path: str | None
    reason: str = ""


_choice: CacheChoice | None = None


def _problem(path: Path) -> str:
    """"" if numba could create and write files in ``path``, else the reason it could not."""
    try:
        os.makedirs(path, exist_ok=True)
        tempfile.TemporaryFile(dir=path).close()
    except OSError as error:
        return f"{path}: {error.strerror or error}"
    return ""


def _user_cache_dir() -> Path:
    """numba's user-wide cache folder, as ``numba.misc.appdirs`` computes it (without importing numba)."""
    if sys.platform == "win32":
        base = os.environ.get("LOCALAPPDATA") or str(Path.home() / "AppData" / "Local")
        return Path(base) / "numba" / "Cache"
    if sys.platform == "darwin":
        return Path.home() / "Library" / "Caches" / "numba"
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "numba"


def _private_temporary_dir() -> tuple[Path | None, str]:
    """A per-user folder in the temporary directory that only this user can write, or (None, why not).

    numba's cache holds pickles, so a folder another user could have planted
    is never used: it must be ours and closed to group and others.
    """
    user = os.getuid() if hasattr(os, "getuid") else os.environ.get("USERNAME", "user")
    path = Path(tempfile.gettempdir()) / f"springlab-numba-{user}"
    try:
        path.mkdir(mode=0o700, exist_ok=True)
        info = path.lstat()
        if not stat.S_ISDIR(info.st_mode):
            return None, f"{path} is not a folder"
        if hasattr(os, "getuid") and (info.st_uid != os.getuid() or info.st_mode & 0o022):
            return None, f"{path} belongs to another user or is writable by others"
    except OSError as error:
        return None, f"{path}: {error.strerror or error}"
    problem = _problem(path)
    return (None, problem) if problem else (path, "")


def _turn_caching_off() -> None:
    """Make ``njit(cache=True)`` compile in memory only: numba would otherwise raise at import."""
    from numba.core import dispatcher

    dispatcher.Dispatcher.enable_caching = lambda self: None


def _use_cache_dir(path: Path) -> None:
    os.environ["NUMBA_CACHE_DIR"] = str(path)
    config = sys.modules.get("numba.core.config")
    if config is not None:  # numba already imported: its locators read config.CACHE_DIR
        config.CACHE_DIR = str(path)


def configure() -> CacheChoice:
    """Decide once per process where compiled kernels are cached; returns (and remembers) the choice."""
    global _choice
    if _choice is not None:
        return _choice
    problems = []
    given = os.environ.get("NUMBA_CACHE_DIR")
    if given:
        problem = _problem(Path(given))
        if not problem:
            _choice = CacheChoice("NUMBA_CACHE_DIR", given)
            return _choice
        problems.append(f"NUMBA_CACHE_DIR {problem}")
    in_tree = [_problem(folder / "__pycache__") for folder in _MODULE_DIRS]
    user = _user_cache_dir()
    if not any(in_tree):
        _choice = CacheChoice("in-tree", str(_MODULE_DIRS[0] / "__pycache__"), "; ".join(problems))
    elif not (user_problem := _problem(user)):
        _choice = CacheChoice("user", str(user), "; ".join([*problems, *filter(None, in_tree)]))
    else:
        problems += [*filter(None, in_tree), user_problem]
        folder, why_not = _private_temporary_dir()
        if folder is not None:
            _use_cache_dir(folder)
            _choice = CacheChoice("temporary", str(folder), "; ".join(problems))
            logger.warning("SpringLab: no writable cache for compiled kernels (%s); caching them in %s instead.",
                           _choice.reason, folder)
            return _choice
        problems.append(why_not)
        _turn_caching_off()
        _choice = CacheChoice("off", None, "; ".join(problems))
        logger.warning("SpringLab: compiled kernels cannot be cached on disk (%s), so each start compiles "
                       "them again (a few seconds). Set NUMBA_CACHE_DIR to a writable folder to fix this.",
                       _choice.reason)
        return _choice
    if problems:  # the user's NUMBA_CACHE_DIR is unusable: numba quietly skips it, so say so
        logger.warning("SpringLab: %s; numba caches compiled kernels in %s instead.", problems[0], _choice.path)
    return _choice


def choice() -> CacheChoice:
    """The cache decision made at import (making it now if it was not made yet)."""
    return configure()


def describe() -> str:
    """One line for Help ▸ Diagnostics and bug reports."""
    current = choice()
    where = "off (compiled in memory each start)" if current.path is None else f"{current.kind}: {current.path}"
    return f"{where}" + (f" — because {current.reason}" if current.reason else "")


def will_compile(dispatcher: object) -> bool:
    """True when calling the numba ``dispatcher`` now would compile it: nothing is in its disk cache yet.

    Reads only the cache's small index file, which numba itself reads first and
    finds empty (or made for another version of the source) when the kernel was
    never compiled on this machine. False for a dispatcher that has compiled in
    this process already or is not a cached numba function.
    """
    if getattr(dispatcher, "overloads", None):
        return False
    cache = getattr(dispatcher, "_cache", None)
    index_file = getattr(cache, "_cache_file", None)
    if cache is None:
        return False
    if index_file is None:  # caching is off: every start compiles
        return type(cache).__name__ == "NullCache"
    try:
        return not index_file._load_index()
    except Exception:  # an unreadable index: numba compiles, as it would
        return True


configure()
