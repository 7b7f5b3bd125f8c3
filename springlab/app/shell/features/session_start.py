"""What a session window does at its start: reopen the last session, offer back the work of windows that are gone.

A mixin of ``SessionController`` (``sessions``): each step refuses in words what a
previous run left that it cannot use, and whatever it does not foresee is caught
by ``_at_start``, so that no file or setting can make every start fail. Whether an
autosave's work is lost is decided by contents (``_file_holds``), never by times.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from pathlib import Path

from springlab.app.files import session_file, session_io
from springlab.app.files.recovery import find_orphans, legacy_orphan
from springlab.regular_files import check_regular
from springlab.session import Session, SessionError

__all__ = ["SessionStart"]

logger = logging.getLogger("springlab.app.shell.features.sessions")


class SessionStart:
    """The start's steps of the window's ``SessionController``: recovery offers, the last session, leftovers."""

    def offer_recovery(self) -> bool:
        """Offer the autosaved work of windows that are gone (a crash, a kill); True if one was restored.

        Work that its saved file does not hold is offered, newest first, one at a time: a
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

    def _at_start(self, what: str, step: Callable[[], object]) -> None:
        """Run one step of the start; whatever a previous run left that it trips on, the start goes on.

        The steps refuse what they know in words already; this is for what they do not
        foresee, so that no file or setting can make every start fail.
        """
        try:
            step()
        except Exception as error:
            logger.exception("%s failed", what)
            self.show_error("SpringLab", f"{what} failed: {error}\n\nSpringLab starts with the default session.")

    def _open_last(self, last: str) -> None:
        """Reopen the last session; one that is gone or not a regular file is only noted, never opened."""
        try:
            check_regular(last)
        except FileNotFoundError:
            self._status(f"Last session {last} is gone")
            return
        except OSError as error:
            logger.warning("Settings %s: the last session %s: %s; not opened", self.settings.fileName(), last,
                           error.strerror or error)
            self._status(f"Last session not opened: {error.strerror or error}")
            return
        self.open_path(last)

    def _remove_stale_temporaries(self) -> None:
        """Delete what a crash during a save left beside the recovery files and the recent sessions."""
        folders = [self.recovery.directory]
        folders += [Path(path).parent for path in session_io.recent_files(self.settings)]
        session_io.remove_stale_temporaries(folders)
