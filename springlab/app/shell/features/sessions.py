"""File ▸ New, Open, Open Recent, Save and Save As; unsaved-changes prompts, autosave and recovery.

``install`` gives the window a ``SessionController`` as ``window.sessions``.
The controller's commands that take a path (``open_path``, ``save_to``) never
show a dialog; the menu actions ask for paths and answers through injectable
callables (``ask_open_path``, ``ask_save_path``, ``ask_unsaved``,
``ask_restore``, ``show_error``), so tests replace them and nothing modal
blocks. What touches the user's settings and files on its own (restoring the
last session and geometry, autosave, the prompt on close) starts only with
``start()``, which the application's ``main`` calls: a window built in a test
or a script never reads or writes them.

Each window autosaves to a recovery file of its own, under a lock
(``springlab.app.files.recovery``), so two windows never overwrite or delete each
other's work, and a start offers back only the work of windows that are gone.
Saving over the open file asks first when another program changed it since it
was opened or saved. A failed autosave shows a banner that stays until a save
succeeds.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Callable
from pathlib import Path

from PySide6.QtCore import QEvent, QObject, QSettings, QTimer
from PySide6.QtGui import QKeySequence
from PySide6.QtWidgets import QLabel, QMenu

from springlab.app.files import session_file, session_io
from springlab.app.files.recovery import InstanceRecovery
from springlab.app.shell.declared import Action
from springlab.app.shell.features.session_dialogs import SessionDialogs, fill_recent
from springlab.app.shell.features.session_start import SessionStart
from springlab.regular_files import NotRegularFileError
from springlab.session import SUFFIX, Session, SessionError, dumps

#: The state's fields whose change is unsaved work.
UNSAVED_FIELDS = frozenset({"oscillator", "run", "seeds", "phase", "measurement"})

__all__ = ["SessionController", "install", "AUTOSAVE_MS"]

#: How often unsaved work is written to the recovery file.
AUTOSAVE_MS = 5000

logger = logging.getLogger(__name__)


class SessionController(SessionStart, SessionDialogs, QObject):
    """The window's current document: its path, whether it has unsaved changes, and the file commands."""

    def __init__(self, window) -> None:
        super().__init__(window)
        self.window = window
        self.path: Path | None = None
        self.dirty = False
        self.started = False
        self._settings: QSettings | None = None
        self._applying = False
        #: File ▸ Open Recent, filled each time it opens.
        self.recent_menu: QMenu | None = None
        self._generation = 0
        self._autosaved = 0
        self._fresh: Session = session_file.capture(window)
        self._recovery: InstanceRecovery | None = None
        self._stamp: session_io.FileStamp | None = None
        self.autosave_banner = QLabel(window)
        self.autosave_banner.setObjectName("autosave_banner")
        self.autosave_banner.setWordWrap(True)
        self.autosave_banner.setVisible(False)
        self.autosave_banner.setStyleSheet("QLabel { background: #b3261e; color: white; font-weight: bold;"
                                           " padding: 4px 8px; }")
        central = window.centralWidget()
        if central is not None and central.layout() is not None:
            central.layout().insertWidget(0, self.autosave_banner)
        self.ask_open_path: Callable[[], str | None] = self._dialog_open_path
        self.ask_save_path: Callable[[str], str | None] = self._dialog_save_path
        self.ask_unsaved: Callable[[], str] = self._dialog_unsaved
        self.ask_restore: Callable[[str], bool] = self._dialog_restore
        self.ask_overwrite_changed: Callable[[str], bool] = self._dialog_overwrite_changed
        self.show_error: Callable[[str, str], None] = self._dialog_error
        self.autosave_timer = QTimer(self)
        self.autosave_timer.setInterval(AUTOSAVE_MS)
        self.autosave_timer.timeout.connect(self.autosave_now)

        window.state.edited.connect(self._state_edited)

    # -- settings -----------------------------------------------------------
    @property
    def settings(self) -> QSettings:
        if self._settings is None:
            self._settings = session_io.open_settings()
        return self._settings

    @settings.setter
    def settings(self, settings: QSettings) -> None:
        self._settings = settings

    @property
    def recovery(self) -> InstanceRecovery:
        """This window's recovery file and lock (made on first use, in the settings' folder)."""
        if self._recovery is None:
            self._recovery = InstanceRecovery(session_io.recovery_dir(self.settings))
        return self._recovery

    @property
    def recovery_file(self) -> Path:
        return self.recovery.file

    # -- the dirty flag and title ---------------------------------------------
    def _state_edited(self, fields: frozenset[str]) -> None:
        """Unsaved work is what the user made and chose to show, not where the plots look or how large."""
        if fields & UNSAVED_FIELDS:
            self.mark_dirty()

    def mark_dirty(self, *_args) -> None:
        if self._applying:
            return
        self._generation += 1
        if not self.dirty:
            self.dirty = True
            self._update_title()

    def _set_clean(self) -> None:
        self.dirty = False
        self._autosaved = self._generation
        self._update_title()

    def _update_title(self) -> None:
        window = self.window
        if self.path is None and not self.dirty:
            window.setWindowModified(False)
            window.setWindowTitle("SpringLab")
            return
        name = self.path.name if self.path is not None else "Untitled"
        window.setWindowTitle(f"{name}[*] — SpringLab")
        window.setWindowModified(self.dirty)

    def _status(self, text: str) -> None:
        self.window.statusBar().showMessage(text, 6000)

    # -- commands -------------------------------------------------------------
    def maybe_discard(self) -> bool:
        """True when the current session may be replaced: it is saved, or the user saved or discarded it."""
        if not self.dirty:
            return True
        answer = self.ask_unsaved()
        if answer == "save":
            return self.save()
        return answer == "discard"

    def new_session(self) -> bool:
        """Back to the starting example with no seeds (after the unsaved-changes prompt)."""
        if not self.maybe_discard():
            return False
        current = session_file.capture(self.window)
        fresh = Session(self._fresh.oscillator, self._fresh.run, (), None, None, self._fresh.phase,
                        current.display, self._fresh.preset)
        self._apply(fresh)
        self.path = None
        self._stamp = None
        self._set_clean()
        self.clear_recovery()
        self._status("New session")
        return True

    def open_dialog(self) -> bool:
        """File ▸ Open: prompt for unsaved changes, ask for a file, open it."""
        if not self.maybe_discard():
            return False
        path = self.ask_open_path()
        return self.open_path(path, confirmed=True) if path else False

    def open_path(self, path: str | os.PathLike, *, confirmed: bool = True) -> bool:
        """Validate the file completely, then show it; on any problem show one message and change nothing."""
        if not confirmed and not self.maybe_discard():
            return False
        path = Path(path)
        try:
            session = session_file.load(path)
        except SessionError as error:
            self.show_error("Cannot open session", f"{path.name}: {error}\n\nThe current session is unchanged.")
            return False
        except NotRegularFileError as error:
            self.show_error("Cannot open session", f"{error}\n\nThe current session is unchanged.")
            return False
        except OSError as error:
            if isinstance(error, FileNotFoundError):
                session_io.remove_recent(self.settings, path)
            reason = error.strerror or str(error)
            self.show_error("Cannot open session", f"{path.name}: cannot read it: {reason}\n\n"
                                                   "The current session is unchanged.")
            return False
        if not self._apply(session):
            return False
        self.path = path.resolve()
        self._stamp = session_io.stamp_of(self.path)
        self._set_clean()
        session_io.add_recent(self.settings, self.path)
        self.clear_recovery()
        self._status(f"Opened {self.path.name}")
        return True

    def _apply(self, session: Session) -> bool:
        self._applying = True
        try:
            session_file.apply(self.window, session)
        except SessionError as error:  # the window refused the state; nothing was changed
            self.show_error("Cannot open session", f"{error}\n\nThe current session is unchanged.")
            return False
        finally:
            self._applying = False
        return True

    def save(self) -> bool:
        """File ▸ Save: to the current file, or ask for one."""
        if self.path is None:
            return self.save_as()
        return self.save_to(self.path)

    def save_as(self) -> bool:
        suggested = str(self.path) if self.path is not None else str(Path.home() / f"untitled{SUFFIX}")
        path = self.ask_save_path(suggested)
        return self.save_to(path) if path else False

    def save_to(self, path: str | os.PathLike) -> bool:
        """Write the session to ``path`` atomically; the old file survives any failure.

        Over the open file, when another program changed it since it was opened or
        last saved here, ``ask_overwrite_changed`` decides first.
        """
        path = Path(path)
        if (self.path is not None and path.resolve() == self.path
                and session_io.changed_since(path, self._stamp) and not self.ask_overwrite_changed(path.name)):
            self._status(f"Not saved: {path.name} was changed by another program")
            return False
        try:
            data = dumps(session_file.capture(self.window)).encode("utf-8")
            session_io.atomic_write(path, data)
        except (OSError, UnicodeEncodeError) as error:
            self.show_error("Cannot save session", f"{path}: {_write_problem(error)}\n\n"
                                                   "Nothing was overwritten.")
            return False
        self.path = path.resolve()
        self._stamp = session_io.stamp_of(self.path, data)
        self._set_autosave_problem("")
        self._set_clean()
        session_io.add_recent(self.settings, self.path)
        self.clear_recovery()
        self._status(f"Saved {self.path.name}")
        return True

    # -- autosave and recovery ---------------------------------------------------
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
            self._set_autosave_problem(_write_problem(error))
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

    # -- start and close -----------------------------------------------------------
    def start(self, *, restore_last: bool = True) -> None:
        """What the running app adds: geometry and last session back, recovery offer, autosave, close prompt."""
        self.started = True
        window = self.window
        window.installEventFilter(self)
        settings = self.settings
        geometry = session_io.read_bytes(settings, session_io.GEOMETRY_KEY)
        if geometry is not None and not window.restoreGeometry(geometry):
            logger.warning("Settings %s: %s is not a saved window geometry; ignored",
                           settings.fileName(), session_io.GEOMETRY_KEY)
        state = session_io.read_bytes(settings, session_io.WINDOW_STATE_KEY)
        # A window in a workspace is arranged by it (the workspace is saved, and applied again once shown):
        # a dock layout restored under it would leave that layout's tab bars on screen.
        if state is not None and window.workspace is None and not window.restoreState(state):
            logger.warning("Settings %s: %s is not a saved window layout; ignored",
                           settings.fileName(), session_io.WINDOW_STATE_KEY)
        self._remove_stale_temporaries()
        last = session_io.read_text(settings, session_io.LAST_KEY)
        if restore_last and last:
            self._at_start("Reopening the last session", lambda: self._open_last(last))
        self._at_start("Recovering unsaved work", self.offer_recovery)
        self.autosave_timer.start()

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        if watched is self.window and event.type() == QEvent.Type.Close and self.started:
            if not self.maybe_discard():
                event.ignore()
                return True
            self._closing()
        return False

    def _closing(self) -> None:
        settings = self.settings
        settings.setValue(session_io.GEOMETRY_KEY, self.window.saveGeometry())
        settings.setValue(session_io.WINDOW_STATE_KEY, self.window.saveState())
        if self.path is not None:
            settings.setValue(session_io.LAST_KEY, str(self.path))
        else:
            settings.remove(session_io.LAST_KEY)
        self.clear_recovery()
        self.autosave_timer.stop()
        settings.sync()

def _write_problem(error: OSError | UnicodeEncodeError) -> str:
    """Why a write failed, in words: the system's reason, or the text no UTF-8 file can hold."""
    if isinstance(error, UnicodeEncodeError):
        code = ord(error.object[error.start])
        return f"the session holds text that cannot be written as UTF-8 (character U+{code:04X})"
    return error.strerror or str(error)


#: The session commands come first in File, above Import measurement, the exports and Quit.
_FIRST = ("import_measurement", "export_image", "quit")

ACTIONS = (
    Action("new", "&New session", lambda sessions: sessions.new_session(), "file", QKeySequence.StandardKey.New,
           "Start again from the default example, with no seeds", before=_FIRST),
    Action("open", "&Open…", lambda sessions: sessions.open_dialog(), "file", QKeySequence.StandardKey.Open,
           "Open a saved session (*.springlab.json)", before=_FIRST),
    Action("save", "&Save", lambda sessions: sessions.save(), "file", QKeySequence.StandardKey.Save,
           "Save the session: parameters, laws, seeds, views and options", before=_FIRST),
    Action("save_as", "Save &As…", lambda sessions: sessions.save_as(), "file", "Ctrl+Shift+S",
           "Save the session to a new file", before=_FIRST, separator_after=True),
)


def install(parent) -> SessionController:
    """The sessions controller behind ``ACTIONS`` and File ▸ Open Recent; the window keeps it as ``window.sessions``."""
    controller = SessionController(parent)
    recent = QMenu("Open &Recent", parent.menus["file"])
    recent.setObjectName("menu_recent")
    recent.aboutToShow.connect(lambda: fill_recent(recent, controller))
    parent.menus["file"].insertMenu(parent.action("save"), recent)
    controller.recent_menu = recent
    return controller
