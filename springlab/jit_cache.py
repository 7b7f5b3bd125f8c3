"""Where numba caches SpringLab's compiled kernels: found out, never changed, by the library.

numba caches every ``cache=True`` function in ``NUMBA_CACHE_DIR`` if set, else
next to its module (``__pycache__``), else in the user's cache directory; when
none of them can be written (a read-only install on a machine whose home is
read-only too) ``cache=True`` would raise ``RuntimeError`` when the kernels
are defined, so they are defined with ``cache=NUMBA_CAN_CACHE`` and then
compile in each process instead.
``choose()`` finds the place numba will use, and, when there is none, a
private per-user folder in the temporary directory; it changes nothing.
SpringLab's own entry point (:mod:`springlab.__main__`) acts on that choice
by setting ``NUMBA_CACHE_DIR`` before numba is imported; a program that
imports the library keeps numba's own rules. No Qt, no numba import.
"""

from __future__ import annotations

import os
import stat
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

__all__ = ["CacheChoice", "choose", "describe", "will_compile", "numba_can_cache"]  # NUMBA_CAN_CACHE: on use

#: The package folders that hold ``cache=True`` functions.
_PACKAGE = Path(__file__).resolve().parent
_MODULE_DIRS = (_PACKAGE / "model", _PACKAGE / "app")


@dataclass(frozen=True)
class CacheChoice:
    """Where compiled kernels are cached: ``kind``, the folder (None when off) and why, if unusual."""

    kind: str  # "NUMBA_CACHE_DIR", "in-tree", "user", "temporary" (to be set) or "none"
    path: str | None
    reason: str = ""

    @property
    def needs_setting(self) -> bool:
        """True when numba finds this place only if ``NUMBA_CACHE_DIR`` names it."""
        return self.kind == "temporary"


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


def numba_can_cache() -> bool:
    """True when numba's own rules find a writable cache folder (so ``cache=True`` kernels can be defined).

    False on a read-only install whose home is read-only too: the kernels are
    then compiled in each process instead of raising when they are defined.
    """
    return _numba_own_choice()[0] is not None


def choose() -> CacheChoice:
    """Where compiled kernels can be cached in this environment, and why there if it is not numba's default.

    Creates the private temporary folder when it is the only choice (so it
    can be checked); sets nothing.
    """
    own, problems = _numba_own_choice()
    if own is not None:
        return own
    folder, why_not = _private_temporary_dir()
    if folder is not None:
        return CacheChoice("temporary", str(folder), "; ".join(problems))
    return CacheChoice("none", None, "; ".join([*problems, why_not]))


def _numba_own_choice() -> tuple[CacheChoice | None, list[str]]:
    """The folder numba's own rules will cache in, or None and why each place cannot be written."""
    problems = []
    given = os.environ.get("NUMBA_CACHE_DIR")
    if given:
        problem = _problem(Path(given))
        if not problem:
            return CacheChoice("NUMBA_CACHE_DIR", given), []
        problems.append(f"NUMBA_CACHE_DIR {problem}")
    in_tree = [_problem(folder / "__pycache__") for folder in _MODULE_DIRS]
    if not any(in_tree):
        return CacheChoice("in-tree", str(_MODULE_DIRS[0] / "__pycache__"), "; ".join(problems)), []
    user = _user_cache_dir()
    if not (user_problem := _problem(user)):
        return CacheChoice("user", str(user), "; ".join([*problems, *filter(None, in_tree)])), []
    return None, [*problems, *filter(None, in_tree), user_problem]


def describe() -> str:
    """One line for Help ▸ Diagnostics and bug reports: where this process caches compiled kernels."""
    current = choose()
    where = "nowhere writable" if current.path is None else f"{current.kind}: {current.path}"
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


_can_cache: bool | None = None


def __getattr__(name: str) -> bool:
    """``NUMBA_CAN_CACHE``: read once, when a kernels' module first imports it (``njit(cache=NUMBA_CAN_CACHE)``).

    Computed on that first import rather than with this module, so that the
    entry point can set ``NUMBA_CACHE_DIR`` after importing this module and
    before the kernels are defined.
    """
    global _can_cache
    if name != "NUMBA_CAN_CACHE":
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    if _can_cache is None:
        _can_cache = numba_can_cache()
    return _can_cache
