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

Autosave and recovery are in ``springlab.app.shell.session_recovery``, the
default dialogs in ``session_dialogs``. Saving over the open file asks first
when another program changed it since it was opened or saved.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Callable
from pathlib import Path

from PySide6.QtCore import QEvent, QObject, QSettings, QTimer
from PySide6.QtGui import QKeySequence
from PySide6.QtWidgets import QMenu

from springlab.app.files import session_file, session_io
from springlab.app.shell import session_dialogs as dialogs
from springlab.app.shell.declared import Action
from springlab.app.shell.session_recovery import AutosaveRecovery, autosave_banner, write_problem
from springlab.regular_files import NotRegularFileError, check_regular
from springlab.session import SUFFIX, Session, SessionError, dumps

#: The state's fields whose change is unsaved work.
UNSAVED_FIELDS = frozenset({"oscillator", "run", "seeds", "phase", "measurement"})

__all__ = ["SessionController", "install", "AUTOSAVE_MS"]

#: How often unsaved work is written to the recovery file.
AUTOSAVE_MS = 5000

logger = logging.getLogger(__name__)


class SessionController(AutosaveRecovery, QObject):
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
        self._stamp: session_io.FileStamp | None = None
        self.autosave_banner = autosave_banner(window)
        central = window.centralWidget()
        if central is not None and central.layout() is not None:
            central.layout().insertWidget(0, self.autosave_banner)
        self.ask_open_path: Callable[[], str | None] = lambda: dialogs.ask_open_path(window, self._start_directory())
        self.ask_save_path: Callable[[str], str | None] = lambda suggested: dialogs.ask_save_path(window, suggested)
        self.ask_unsaved: Callable[[], str] = lambda: dialogs.ask_unsaved(window)
        self.ask_restore: Callable[[str], bool] = lambda what: dialogs.ask_restore(window, what)
        self.ask_overwrite_changed: Callable[[str], bool] = lambda name: dialogs.ask_overwrite_changed(window, name)
        self.show_error: Callable[[str, str], None] = lambda title, text: dialogs.show_error(window, title, text)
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
            self.show_error("Cannot save session", f"{path}: {write_problem(error)}\n\n"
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

    def _start_directory(self) -> str:
        """Where the Open dialog starts: beside the open file, else the newest recent one, else home."""
        if self.path is not None:
            return str(self.path.parent)
        recent = session_io.recent_files(self.settings)
        return str(Path(recent[0]).parent) if recent else str(Path.home())

def _fill_recent(menu: QMenu, controller: SessionController) -> None:
    menu.clear()
    files = session_io.recent_files(controller.settings)
    for number, path in enumerate(files, start=1):
        action = menu.addAction(f"&{number} {Path(path).name}")
        action.setToolTip(path)
        action.setStatusTip(path)
        action.triggered.connect(lambda _=False, p=path: controller.open_path(p, confirmed=False))
    if not files:
        menu.addAction("(no recent sessions)").setEnabled(False)
    menu.addSeparator()
    clear = menu.addAction("&Clear recent sessions")
    clear.setEnabled(bool(files))
    clear.triggered.connect(lambda: controller.settings.remove(session_io.RECENT_KEY))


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
    recent.aboutToShow.connect(lambda: _fill_recent(recent, controller))
    parent.menus["file"].insertMenu(parent.action("save"), recent)
    controller.recent_menu = recent
    return controller
