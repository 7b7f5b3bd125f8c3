"""Autosave and recovery of a window's unsaved work, part of the ``SessionController``.

Each window autosaves to a recovery file of its own, under a lock
(``springlab.app.files.recovery``), so two windows never overwrite or delete
each other's work, and a start offers back only the work of windows that are
gone. A failed autosave shows a banner that stays until a save succeeds.
"""

from __future__ import annotations

import logging
from pathlib import Path

from PySide6.QtWidgets import QLabel, QWidget

from springlab.app.files import session_file, session_io
from springlab.app.files.recovery import InstanceRecovery, find_orphans, legacy_orphan
from springlab.session import Session, SessionError

__all__ = ["AutosaveRecovery", "write_problem", "autosave_banner"]

logger = logging.getLogger(__name__)


def write_problem(error: OSError | UnicodeEncodeError) -> str:
    """Why a write failed, in words: the system's reason, or the text no UTF-8 file can hold."""
    if isinstance(error, UnicodeEncodeError):
        code = ord(error.object[error.start])
        return f"the session holds text that cannot be written as UTF-8 (character U+{code:04X})"
    return error.strerror or str(error)



def autosave_banner(parent: QWidget) -> QLabel:
    """The red banner that says unsaved work is not being autosaved, hidden until it is needed."""
    banner = QLabel(parent)
    banner.setObjectName("autosave_banner")
    banner.setWordWrap(True)
    banner.setVisible(False)
    banner.setStyleSheet("QLabel { background: #b3261e; color: white; font-weight: bold; padding: 4px 8px; }")
    return banner


class AutosaveRecovery:
    """The autosave and recovery commands of the ``SessionController`` (which holds the document's path,
    its dirty flag and generation, the settings, ``autosave_banner`` and the dialogs)."""

    _recovery: InstanceRecovery | None = None

    @property
    def recovery(self) -> InstanceRecovery:
        """This window's recovery file and lock (made on first use, in the settings' folder)."""
        if self._recovery is None:
            self._recovery = InstanceRecovery(session_io.recovery_dir(self.settings))
        return self._recovery

    @property
    def recovery_file(self) -> Path:
        return self.recovery.file

    def autosave_now(self) -> bool:
        """Write unsaved work to the recovery file (atomically) if it changed since the last autosave."""
        if not self.dirty or self._autosaved == self._generation:
            return False
        recovery = self.recovery
        try:
            recovery.claim()
            session_io.save_session(session_file.capture(self.window), recovery.file)
            recovery.write_source(str(self.path) if self.path else "")
        except (OSError, UnicodeEncodeError) as error:
            self._set_autosave_problem(write_problem(error))
            return False
        self._set_autosave_problem("")
        self._autosaved = self._generation
        return True

    def _set_autosave_problem(self, reason: str) -> None:
        """Show (or, with "", hide) the banner that says unsaved work is not being autosaved."""
        banner = self.autosave_banner
        if reason:
            banner.setText(f"Autosave failed: {reason}. Unsaved changes are not protected against a crash "
                           "until a save succeeds: use File ▸ Save As… to keep them somewhere writable.")
        banner.setVisible(bool(reason))

    @property
    def autosave_failing(self) -> bool:
        return not self.autosave_banner.isHidden()

    def clear_recovery(self) -> None:
        """Delete this window's recovery file (never another window's) and let go of its lock."""
        if self._recovery is not None:
            self._recovery.clear()

    def offer_recovery(self) -> bool:
        """Offer the autosaved work of windows that are gone (a crash, a kill); True if one was restored.

        Work newer than its saved file is offered, newest first, one at a time: a
        declined or outdated one is deleted, the first accepted one is restored here
        (and the rest wait for the next start). Work of a window still running is
        never touched.
        """
        orphans = find_orphans(self.recovery.directory, self.recovery.instance)
        legacy = legacy_orphan(self.recovery.directory.parent,
                               session_io.read_text(self.settings, session_io.LEGACY_SOURCE_KEY))
        if legacy is not None:
            orphans.append(legacy)
        restored = False
        for orphan in orphans:
            if restored:
                orphan.release()
                continue
            restored = self._offer(orphan)
        if legacy is not None and not legacy.file.exists():
            self.settings.remove(session_io.LEGACY_SOURCE_KEY)
        return restored

    def _offer(self, orphan) -> bool:
        """Offer one orphan: unusable ones are set aside, ones whose work its file already holds are deleted."""
        source = orphan.source
        try:
            session = session_file.load(orphan.file)
        except (SessionError, OSError) as error:
            self._set_aside(orphan, str(error))
            return False
        if source and self._file_holds(Path(source), session):
            orphan.discard()  # the session file holds this very work: nothing is lost
            return False
        what = f"unsaved changes to {Path(source).name}" if source else "an unsaved session"
        if not self.ask_restore(what):
            orphan.discard()
            return False
        if not self._apply(session):
            orphan.release()
            return False
        self.path = Path(source) if source else None
        self._stamp = session_io.stamp_of(self.path) if self.path is not None else None
        self.dirty = False
        self.mark_dirty()  # recovered work is not saved yet
        if self.autosave_now():  # the work is safe in this window's own file before the orphan goes
            orphan.discard()
        else:
            orphan.release()
        self._status("Recovered unsaved work")
        return True

    @staticmethod
    def _file_holds(path: Path, session: Session) -> bool:
        """True when the session file at ``path`` holds the same work as ``session`` (not merely a newer time).

        Another window may have saved its own, different edits to that file after this
        autosave: only the same content means the autosaved work is kept there.
        """
        try:
            saved = session_file.load(path)
        except (SessionError, OSError):
            return False
        return session_file.content_of(saved) == session_file.content_of(session)

    def _set_aside(self, orphan, reason: str) -> None:
        kept = orphan.set_aside()
        where = (f"It was kept as {kept} and will not be offered again." if kept is not None
                 else "It is left where it is.")
        logger.warning("Unusable recovery file %s: %s", orphan.file, reason)
        self.show_error("Cannot recover session", f"A recovery file left by a window that closed without saving "
                                                  f"cannot be used: {reason}\n\n{where} "
                                                  "SpringLab starts without it.")
