"""Recovery files, one per running window, each guarded by a lock that says whether its owner still runs.

Every window that autosaves writes ``<id>.springlab.json`` in the ``recovery``
folder beside the settings, with ``<id>.source`` naming the session file it
belongs to (empty for an untitled one), and holds ``<id>.lock`` (a
``QLockFile``: the owner's pid, process name and host) for as long as it has
unsaved work there. At start a window offers back only the recovery files
whose lock it can take: their owner is gone (``QLockFile`` treats a lock whose
pid is no longer running as stale, and a missing lock as free). A file whose
lock is held belongs to a window still open, here or in another process,
and is never offered, never deleted. Taking the lock of an orphan also keeps
two windows starting together from both offering it.
"""

from __future__ import annotations

import contextlib
import logging
import os
import re
import secrets
from dataclasses import dataclass, field
from pathlib import Path

from PySide6.QtCore import QLockFile

from springlab.regular_files import open_regular

__all__ = ["RECOVERY_DIR", "LEGACY_FILE", "Orphan", "InstanceRecovery", "find_orphans", "legacy_orphan"]

logger = logging.getLogger(__name__)

#: The folder, beside the settings file, that holds every window's recovery files.
RECOVERY_DIR = "recovery"
SUFFIX = ".springlab.json"
#: The one recovery file per user of SpringLab 0.1, beside the settings (its source was a settings key).
LEGACY_FILE = "recovery.springlab.json"
#: What an unusable recovery file is renamed with (before ``SUFFIX``), so that no start offers it again.
UNUSABLE = ".unusable"
#: Longest ``.source`` file read: a path, not a document.
MAX_SOURCE_BYTES = 8192
_ID = re.compile(r"^[0-9]+-[0-9a-f]{6,32}$")


def _lock(path: Path) -> QLockFile:
    lock = QLockFile(str(path))
    lock.setStaleLockTime(0)  # stale only when its process is gone, however old
    return lock


def _read_source(path: Path) -> str:
    """The session path recorded beside a recovery file; "" when there is none or it is unusable."""
    try:
        with open_regular(path, "SpringLab reads only regular files") as handle:
            data = handle.read(MAX_SOURCE_BYTES + 1)
    except FileNotFoundError:
        return ""
    except OSError as error:
        logger.warning("Ignoring the recovery source %s: %s", path, error.strerror or error)
        return ""
    if len(data) > MAX_SOURCE_BYTES:
        logger.warning("Ignoring the recovery source %s: longer than %d bytes", path, MAX_SOURCE_BYTES)
        return ""
    try:
        return data.decode("utf-8").strip()
    except UnicodeDecodeError:
        logger.warning("Ignoring the recovery source %s: not UTF-8 text", path)
        return ""


@dataclass
class Orphan:
    """A recovery file whose owner is gone, locked by this process while it is offered."""

    instance: str
    file: Path
    source: str
    lock: QLockFile = field(repr=False)

    def discard(self) -> None:
        """Delete the orphan's files and its lock: its work was declined, recovered or saved since."""
        for path in (self.file, self.file.with_name(f"{self.instance}.source")):
            with contextlib.suppress(OSError):
                path.unlink(missing_ok=True)
        self.lock.unlock()

    def release(self) -> None:
        """Keep the files for a later start, and let go of the lock."""
        self.lock.unlock()

    def set_aside(self) -> Path | None:
        """Keep an unusable recovery file under a name no start offers again; its new path (None if it stays).

        A file that cannot be read or validated would be offered, and refused, at every start;
        it may still hold work a person can read, so it is renamed, not deleted.
        """
        kept = self.file.with_name(f"{self.instance}{UNUSABLE}{SUFFIX}")
        try:
            os.replace(self.file, kept)
        except OSError as error:
            logger.warning("Cannot set the recovery file %s aside: %s", self.file, error.strerror or error)
            kept = None
        with contextlib.suppress(OSError):
            self.file.with_name(f"{self.instance}.source").unlink(missing_ok=True)
        self.lock.unlock()
        return kept


def find_orphans(directory: Path, own: str = "") -> list[Orphan]:
    """The recovery files in ``directory`` whose owners are no longer running, newest first.

    Each returned orphan's lock is held by the caller until ``discard`` or ``release``.
    """
    try:
        entries = list(directory.iterdir())
    except OSError:
        return []
    found = []
    for path in entries:
        name = path.name
        if not name.endswith(SUFFIX):
            continue
        instance = name[:-len(SUFFIX)]
        if instance == own or not _ID.match(instance):
            continue
        try:
            if not path.is_file():
                continue
            modified = path.stat().st_mtime
        except OSError:
            continue
        lock = _lock(directory / f"{instance}.lock")
        if not lock.tryLock(0):
            continue  # a running window's work: not ours to offer or delete
        found.append((modified, Orphan(instance, path, _read_source(directory / f"{instance}.source"), lock)))
    found.sort(key=lambda item: item[0], reverse=True)
    return [orphan for _, orphan in found]


def legacy_orphan(settings_dir: Path, source: str) -> Orphan | None:
    """SpringLab 0.1's single recovery file, if one is left, as an orphan to offer once.

    That version kept no lock, so its file counts as left behind; a lock in the
    recovery folder still keeps two starting windows from both offering it.
    """
    path = settings_dir / LEGACY_FILE
    try:
        if not path.is_file():
            return None
        (settings_dir / RECOVERY_DIR).mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    lock = _lock(settings_dir / RECOVERY_DIR / "legacy.lock")
    if not lock.tryLock(0):
        return None
    return Orphan("legacy", path, source, lock)


class InstanceRecovery:
    """This window's own recovery file, source note and lock, in ``directory``."""

    def __init__(self, directory: Path) -> None:
        self.directory = directory
        self.instance = f"{os.getpid()}-{secrets.token_hex(4)}"
        self._lock: QLockFile | None = None

    @property
    def file(self) -> Path:
        return self.directory / f"{self.instance}{SUFFIX}"

    @property
    def source_file(self) -> Path:
        return self.directory / f"{self.instance}.source"

    @property
    def locked(self) -> bool:
        return self._lock is not None and self._lock.isLocked()

    def claim(self) -> None:
        """Take this window's lock (before its first recovery file); ``OSError`` if it cannot be taken."""
        if self.locked:
            return
        self.directory.mkdir(parents=True, exist_ok=True)
        lock = _lock(self.directory / f"{self.instance}.lock")
        if not lock.tryLock(0):
            raise OSError(f"cannot lock {lock.fileName()} ({lock.error().name})")
        self._lock = lock

    def write_source(self, source: str) -> None:
        from springlab.app.files.session_io import atomic_write

        atomic_write(self.source_file, source.encode("utf-8"))

    def clear(self) -> None:
        """Delete this window's recovery files and let go of its lock (only its own: never another's)."""
        for path in (self.file, self.source_file):
            with contextlib.suppress(OSError):
                path.unlink(missing_ok=True)
        if self._lock is not None:
            self._lock.unlock()
            self._lock = None
