"""Files and settings behind sessions: atomic writes, the settings store, recent files, recovery.

A save never leaves a half-written file: the bytes go to a temporary file in
the same directory, are flushed and fsynced, and ``os.replace`` swaps it in;
if anything fails, the old file is untouched and the temporary one removed.
Settings (recent files, the last session, window geometry, the recovery
file's owner) live in one INI file per user, which tests point elsewhere
with ``QSettings.setPath``. The settings file is the user's to edit and may hold
anything: every value is read through a typed reader here that logs a warning
and falls back to the default for a value of the wrong type, and a settings
path that is not a regular file is never opened.
"""

from __future__ import annotations

import contextlib
import hashlib
import logging
import os
import re
import secrets
import stat
import tempfile
import time
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from PySide6.QtCore import QByteArray, QSettings

from springlab.interrupt import hold_temporary, release_temporary
from springlab.regular_files import NotRegularFileError, check_regular, check_target, kind_of, open_regular
from springlab.session import Session, dumps

__all__ = [
    "atomic_write",
    "save_session",
    "open_settings",
    "settings_path",
    "recent_files",
    "add_recent",
    "remove_recent",
    "recovery_dir",
    "read_text",
    "read_bytes",
    "FileStamp",
    "stamp_of",
    "changed_since",
    "temporary_name_pattern",
    "remove_stale_temporaries",
    "MAX_RECENT",
]

logger = logging.getLogger(__name__)

#: Entries in File ▸ Open Recent.
MAX_RECENT = 8
ORGANIZATION = "SpringLab"
APPLICATION = "SpringLab"
RECENT_KEY = "sessions/recent"
LAST_KEY = "sessions/last"
#: Where SpringLab 0.1 noted the session its single recovery file belonged to.
LEGACY_SOURCE_KEY = "sessions/recovery_source"
GEOMETRY_KEY = "window/geometry"
WINDOW_STATE_KEY = "window/state"


def _new_file_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def atomic_write(path: str | os.PathLike, data: bytes | Iterable[bytes]) -> None:
    """Replace ``path`` with ``data`` all at once: a crash leaves the old file or the new, never a mix.

    ``data`` may come in pieces (a large export, formatted as it is written); an exception
    while they are made, Ctrl-C among them, leaves the old file and no temporary one.

    ``NotRegularFileError`` (an ``OSError``) when ``path`` is a folder, a named pipe or a device.
    """
    target = Path(path)
    directory = target.parent if str(target.parent) else Path(".")
    # A rename over a pipe or a device node would replace it for every program: refuse instead.
    try:
        mode = check_regular(target, "SpringLab writes only regular files").st_mode & 0o777
    except FileNotFoundError:
        mode = _new_file_mode()
    # The pid in the name lets a later start tell a crashed save's leftover from one in progress.
    try:
        handle, temporary = tempfile.mkstemp(prefix=f".{target.name}.{os.getpid()}.", suffix=".tmp", dir=directory)
    except OSError as error:
        raise _about(error, target) from None
    hold_temporary(temporary)
    try:
        with os.fdopen(handle, "wb") as stream:
            for piece in (data,) if isinstance(data, bytes) else data:
                stream.write(piece)
            stream.flush()
            os.fsync(stream.fileno())
        os.chmod(temporary, mode)
        os.replace(temporary, target)
    except BaseException as error:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        if isinstance(error, OSError):  # the user's file, not the temporary one, is what could not be written
            raise _about(error, target) from error
        raise
    finally:
        release_temporary(temporary)
    # Make the rename itself durable; not every file system allows fsync on a directory.
    with contextlib.suppress(OSError):
        fd = os.open(directory, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def _about(error: OSError, target: Path) -> OSError:
    """``error`` naming ``target``: a failed write is the user's file that could not be written."""
    if error.filename == os.fspath(target):
        return error
    reason = error.strerror or str(error)
    try:
        return type(error)(error.errno or 0, reason, os.fspath(target))
    except TypeError:  # a subclass with arguments of its own
        return OSError(error.errno or 0, reason, os.fspath(target))


def save_session(session: Session, path: str | os.PathLike) -> None:
    """Write ``session`` as JSON to ``path`` atomically."""
    atomic_write(path, dumps(session).encode("utf-8"))


def settings_path() -> Path:
    """The INI file of SpringLab's per-user settings, found without reading it.

    A ``QSettings`` reads its files as it is made, so the folder comes from one
    made for a name nothing uses (it follows ``QSettings.setPath`` as the real one would).
    """
    probe = QSettings(QSettings.Format.IniFormat, QSettings.Scope.UserScope,
                      f"{ORGANIZATION}-probe-{secrets.token_hex(6)}")
    return Path(probe.fileName()).parent / ORGANIZATION / f"{APPLICATION}.ini"


def open_settings() -> QSettings:
    """SpringLab's per-user settings, as an INI file (its folder follows ``QSettings.setPath``).

    When that path is a named pipe, a folder or a device, reading it would block
    or fail: a warning is logged and the settings of this run go to a fresh
    private folder instead, so the app starts with its defaults.
    """
    path = settings_path()
    try:
        _check_folder(path.parent)
        check_target(path, "SpringLab keeps its settings only in a regular file")
    except OSError as error:  # not a regular file, a folder that is a file, no access
        error = error if isinstance(error, NotRegularFileError) else (error.strerror or error)
        fallback = Path(tempfile.mkdtemp(prefix="springlab-settings-")) / f"{APPLICATION}.ini"
        logger.warning("Settings %s: %s; using defaults, kept in %s for this run only", path, error, fallback)
        path = fallback
    return QSettings(str(path), QSettings.Format.IniFormat)


def _check_folder(folder: Path) -> None:
    """Refuse a settings folder that exists as something else than a folder (a file named like it)."""
    try:
        info = os.stat(folder)
    except FileNotFoundError:
        return  # made on the first write
    if not stat.S_ISDIR(info.st_mode):
        raise NotADirectoryError(0, f"{folder} is not a folder (it is {kind_of(info.st_mode)})", str(folder))


def _kind(value: object) -> str:
    if isinstance(value, str):
        return f"the text {value[:40]!r}"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    return type(value).__name__


def read_text(settings: QSettings, key: str) -> str:
    """The string at ``key``, or "" (with a warning in the log) when it holds anything else."""
    value = settings.value(key)
    if value is None:
        return ""
    if not isinstance(value, str):
        logger.warning("Settings %s: %s must be text, got %s; ignored", settings.fileName(), key, _kind(value))
        return ""
    if "\0" in value:
        logger.warning("Settings %s: %s holds a NUL character, which no path or name can; ignored",
                       settings.fileName(), key)
        return ""
    return value


def read_bytes(settings: QSettings, key: str) -> QByteArray | None:
    """The byte array at ``key`` (as ``saveGeometry`` writes it), or None (with a warning) for anything else."""
    value = settings.value(key)
    if value is None:
        return None
    if isinstance(value, (bytes, bytearray)):
        value = QByteArray(bytes(value))
    if not isinstance(value, QByteArray) or value.isEmpty():
        logger.warning("Settings %s: %s must be saved window data, got %s; ignored",
                       settings.fileName(), key, _kind(value))
        return None
    return value


def _string_list(settings: QSettings, key: str) -> list[str]:
    value = settings.value(key)
    if value is None:
        return []
    if isinstance(value, str):
        return [value] if value else []
    if not isinstance(value, list):
        logger.warning("Settings %s: %s must be a list of paths, got %s; ignored",
                       settings.fileName(), key, _kind(value))
        return []
    kept = [item for item in value if isinstance(item, str) and item and "\0" not in item]
    if len(kept) != len([item for item in value if item != ""]):
        logger.warning("Settings %s: %s holds entries that are not paths; they are ignored",
                       settings.fileName(), key)
    return kept


def recent_files(settings: QSettings) -> list[str]:
    """Recently opened or saved sessions, newest first."""
    return _string_list(settings, RECENT_KEY)[:MAX_RECENT]


def add_recent(settings: QSettings, path: str | os.PathLike) -> list[str]:
    """Put ``path`` first in the recent list (once), keeping ``MAX_RECENT``."""
    path = str(Path(path).resolve())
    files = [path] + [p for p in recent_files(settings) if p != path]
    settings.setValue(RECENT_KEY, files[:MAX_RECENT])
    return files[:MAX_RECENT]


def remove_recent(settings: QSettings, path: str | os.PathLike) -> list[str]:
    path = str(Path(path).resolve())
    files = [p for p in recent_files(settings) if p != path]
    settings.setValue(RECENT_KEY, files)
    return files


def recovery_dir(settings: QSettings) -> Path:
    """Where windows autosave: beside the settings file, so tests that move settings move it too."""
    return Path(settings.fileName()).parent / "recovery"


# -- what a file held when it was opened or saved -------------------------------------
@dataclass(frozen=True)
class FileStamp:
    """A file's modification time, size and content hash, to notice another program's change."""

    mtime_ns: int
    size: int
    sha256: str


def stamp_of(path: str | os.PathLike, data: bytes | None = None) -> FileStamp | None:
    """The stamp of the file at ``path`` now (``data``: its content when the caller has it); None if unreadable."""
    try:
        info = check_regular(path, "SpringLab reads only regular files")
        if data is None:
            with open_regular(path, "SpringLab reads only regular files") as handle:
                data = handle.read()
    except OSError:
        return None
    return FileStamp(info.st_mtime_ns, info.st_size, hashlib.sha256(data).hexdigest())


def changed_since(path: str | os.PathLike, stamp: FileStamp | None) -> bool:
    """True when the file at ``path`` holds something else than when ``stamp`` was taken.

    Time and size first; when only they differ (a touch, a copy with the same bytes),
    the hash decides. A file that is gone has not been changed by anyone to keep.
    """
    if stamp is None:
        return False
    try:
        info = os.stat(path)
    except OSError:
        return False
    if (info.st_mtime_ns, info.st_size) == (stamp.mtime_ns, stamp.size):
        return False
    now = stamp_of(path)
    return now is None or now.sha256 != stamp.sha256


# -- leftovers of a crash during a save ---------------------------------------------------
def temporary_name_pattern() -> re.Pattern[str]:
    """Names ``atomic_write`` gives its temporary files: ``.<target>.<pid>.<8 random>.tmp``."""
    return re.compile(r"^\.(?P<target>.+)\.(?P<pid>[0-9]{1,10})\.[a-z0-9_]{8}\.tmp$")


#: A temporary file of a process that still runs is left alone unless it is older than this [s]
#: (the pid then belongs to another program: no save takes this long).
STALE_TEMPORARY_S = 3600.0
#: And never one younger than this [s], whoever wrote it.
FRESH_TEMPORARY_S = 60.0


def _process_running(pid: int) -> bool:
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # it exists but belongs to someone else
        return True
    return True


def remove_stale_temporaries(directories: Iterable[str | os.PathLike], now: float | None = None) -> list[Path]:
    """Delete what a crash during ``atomic_write`` left in ``directories``; returns what was removed.

    Only regular files named exactly as ``atomic_write`` names them, at least a
    minute old, whose pid is not running (or that are over an hour old).
    """
    now = time.time() if now is None else now
    pattern = temporary_name_pattern()
    removed = []
    for directory in dict.fromkeys(str(d) for d in directories):
        try:
            names = os.listdir(directory)
        except (OSError, ValueError):  # gone, unreadable, or a path holding a NUL
            continue
        for name in names:
            match = pattern.match(name)
            if match is None or int(match["pid"]) == os.getpid():
                continue
            path = Path(directory) / name
            try:
                info = path.lstat()
            except OSError:
                continue
            age = now - info.st_mtime
            if not stat.S_ISREG(info.st_mode) or age < FRESH_TEMPORARY_S:
                continue
            if _process_running(int(match["pid"])) and age < STALE_TEMPORARY_S:
                continue
            try:
                path.unlink()
            except OSError as error:
                logger.warning("Cannot remove the leftover temporary file %s: %s", path, error.strerror or error)
                continue
            logger.info("Removed %s, left by an interrupted save", path)
            removed.append(path)
    return removed
