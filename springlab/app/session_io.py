"""Files and settings behind sessions: atomic writes, the settings store, recent files, recovery.

A save never leaves a half-written file: the bytes go to a temporary file in
the same directory, are flushed and fsynced, and ``os.replace`` swaps it in;
if anything fails, the old file is untouched and the temporary one removed.
Settings (recent files, the last session, window geometry, the recovery
file's owner) live in one INI file per user, which tests point elsewhere
with ``QSettings.setPath``.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

from PySide6.QtCore import QSettings

from springlab.session import Session, dumps

__all__ = [
    "atomic_write",
    "save_session",
    "open_settings",
    "recent_files",
    "add_recent",
    "remove_recent",
    "recovery_path",
    "MAX_RECENT",
]

#: Entries in File ▸ Open Recent.
MAX_RECENT = 8
ORGANIZATION = "SpringLab"
APPLICATION = "SpringLab"
RECENT_KEY = "sessions/recent"
LAST_KEY = "sessions/last"
RECOVERY_SOURCE_KEY = "sessions/recovery_source"
GEOMETRY_KEY = "window/geometry"
WINDOW_STATE_KEY = "window/state"


def _new_file_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def atomic_write(path: str | os.PathLike, data: bytes) -> None:
    """Replace ``path`` with ``data`` all at once: a crash leaves the old file or the new, never a mix."""
    target = Path(path)
    directory = target.parent if str(target.parent) else Path(".")
    try:
        mode = target.stat().st_mode & 0o777
    except FileNotFoundError:
        mode = _new_file_mode()
    handle, temporary = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())
        os.chmod(temporary, mode)
        os.replace(temporary, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise
    # Make the rename itself durable; not every file system allows fsync on a directory.
    with contextlib.suppress(OSError):
        fd = os.open(directory, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def save_session(session: Session, path: str | os.PathLike) -> None:
    """Write ``session`` as JSON to ``path`` atomically."""
    atomic_write(path, dumps(session).encode("utf-8"))


def open_settings() -> QSettings:
    """SpringLab's per-user settings, as an INI file (its folder follows ``QSettings.setPath``)."""
    return QSettings(QSettings.Format.IniFormat, QSettings.Scope.UserScope, ORGANIZATION, APPLICATION)


def _string_list(value: object) -> list[str]:
    if value is None:
        return []
    if isinstance(value, str):
        return [value] if value else []
    return [str(item) for item in value if item]


def recent_files(settings: QSettings) -> list[str]:
    """Recently opened or saved sessions, newest first."""
    return _string_list(settings.value(RECENT_KEY))[:MAX_RECENT]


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


def recovery_path(settings: QSettings) -> Path:
    """Where autosave writes: beside the settings file, so tests that move settings move it too."""
    return Path(settings.fileName()).parent / "recovery.springlab.json"
