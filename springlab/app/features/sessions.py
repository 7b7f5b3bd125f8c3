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
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable
from pathlib import Path

from PySide6.QtCore import QEvent, QObject, QSettings, QTimer
from PySide6.QtGui import QKeySequence
from PySide6.QtWidgets import QFileDialog, QMenu, QMessageBox

from springlab.session import SUFFIX, Session, SessionError

from .. import session_file, session_io

__all__ = ["SessionController", "install", "AUTOSAVE_MS"]

#: How often unsaved work is written to the recovery file.
AUTOSAVE_MS = 5000
FILE_FILTER = "SpringLab sessions (*.springlab.json);;JSON files (*.json);;All files (*)"


class SessionController(QObject):
    """The window's current document: its path, whether it has unsaved changes, and the file commands."""

    def __init__(self, window) -> None:
        super().__init__(window)
        self.window = window
        self.path: Path | None = None
        self.dirty = False
        self.started = False
        self._settings: QSettings | None = None
        self._applying = False
        self._generation = 0
        self._autosaved = 0
        self._fresh: Session = session_file.capture(window)
        self.ask_open_path: Callable[[], str | None] = self._dialog_open_path
        self.ask_save_path: Callable[[str], str | None] = self._dialog_save_path
        self.ask_unsaved: Callable[[], str] = self._dialog_unsaved
        self.ask_restore: Callable[[str], bool] = self._dialog_restore
        self.show_error: Callable[[str, str], None] = self._dialog_error
        self.autosave_timer = QTimer(self)
        self.autosave_timer.setInterval(AUTOSAVE_MS)
        self.autosave_timer.timeout.connect(self.autosave_now)

        window.state.changed.connect(self.mark_dirty)
        window.seeds.changed.connect(self.mark_dirty)
        controls = window.phase_controls
        for box in (controls.field_box, controls.nullcline_box, controls.equilibria_box, controls.manifold_box):
            box.toggled.connect(self.mark_dirty)
        controls.density_box.valueChanged.connect(self.mark_dirty)
        controls.style_box.currentIndexChanged.connect(self.mark_dirty)
        controls.time_slider.valueChanged.connect(self.mark_dirty)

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
    def recovery_file(self) -> Path:
        return session_io.recovery_path(self.settings)

    # -- the dirty flag and title ---------------------------------------------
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
        """Write the session to ``path`` atomically; the old file survives any failure."""
        path = Path(path)
        try:
            session_io.save_session(session_file.capture(self.window), path)
        except OSError as error:
            self.show_error("Cannot save session", f"{path}: {error.strerror or error}\n\n"
                                                   "Nothing was overwritten.")
            return False
        self.path = path.resolve()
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
        try:
            self.recovery_file.parent.mkdir(parents=True, exist_ok=True)
            session_io.save_session(session_file.capture(self.window), self.recovery_file)
        except OSError as error:
            self._status(f"Autosave failed: {error.strerror or error}")
            return False
        self.settings.setValue(session_io.RECOVERY_SOURCE_KEY, str(self.path) if self.path else "")
        self._autosaved = self._generation
        return True

    def clear_recovery(self) -> None:
        with contextlib.suppress(OSError):
            self.recovery_file.unlink(missing_ok=True)
        self.settings.remove(session_io.RECOVERY_SOURCE_KEY)

    def offer_recovery(self) -> bool:
        """After a crash: offer the autosaved work if it is newer than its saved file; True if restored."""
        recovery = self.recovery_file
        if not recovery.exists():
            return False
        source = str(self.settings.value(session_io.RECOVERY_SOURCE_KEY, "") or "")
        with contextlib.suppress(OSError):
            if source and Path(source).stat().st_mtime >= recovery.stat().st_mtime:
                self.clear_recovery()  # the file was saved after the autosave: nothing is lost
                return False
        what = f"unsaved changes to {Path(source).name}" if source else "an unsaved session"
        if not self.ask_restore(what):
            self.clear_recovery()
            return False
        try:
            session = session_file.load(recovery)
        except (SessionError, OSError) as error:
            self.show_error("Cannot recover session", f"The recovery file is unusable: {error}")
            self.clear_recovery()
            return False
        if not self._apply(session):
            return False
        self.path = Path(source) if source else None
        self.dirty = False
        self.mark_dirty()  # recovered work is not saved yet
        self._status("Recovered unsaved work")
        return True

    # -- start and close -----------------------------------------------------------
    def start(self, *, restore_last: bool = True) -> None:
        """What the running app adds: geometry and last session back, recovery offer, autosave, close prompt."""
        self.started = True
        window = self.window
        window.installEventFilter(self)
        geometry = self.settings.value(session_io.GEOMETRY_KEY)
        if geometry is not None:
            window.restoreGeometry(geometry)
        state = self.settings.value(session_io.WINDOW_STATE_KEY)
        if state is not None:
            window.restoreState(state)
        last = str(self.settings.value(session_io.LAST_KEY, "") or "")
        if restore_last and last:
            if Path(last).exists():
                self.open_path(last)
            else:
                self._status(f"Last session {last} is gone")
        self.offer_recovery()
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

    # -- default dialogs (replaced in tests) ---------------------------------------
    def _start_directory(self) -> str:
        if self.path is not None:
            return str(self.path.parent)
        recent = session_io.recent_files(self.settings)
        return str(Path(recent[0]).parent) if recent else str(Path.home())

    def _dialog_open_path(self) -> str | None:
        path, _ = QFileDialog.getOpenFileName(self.window, "Open session", self._start_directory(), FILE_FILTER)
        return path or None

    def _dialog_save_path(self, suggested: str) -> str | None:
        path, _ = QFileDialog.getSaveFileName(self.window, "Save session", suggested, FILE_FILTER)
        if not path:
            return None
        return path if path.endswith(".json") else path + SUFFIX

    def _dialog_unsaved(self) -> str:
        box = QMessageBox(QMessageBox.Icon.Warning, "Unsaved changes",
                          "This session has unsaved changes.", parent=self.window)
        box.setInformativeText("Save them first?")
        box.setStandardButtons(QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard
                               | QMessageBox.StandardButton.Cancel)
        box.setDefaultButton(QMessageBox.StandardButton.Save)
        answer = box.exec()
        return {QMessageBox.StandardButton.Save: "save",
                QMessageBox.StandardButton.Discard: "discard"}.get(QMessageBox.StandardButton(answer), "cancel")

    def _dialog_restore(self, what: str) -> bool:
        answer = QMessageBox.question(self.window, "Recover unsaved work",
                                      f"SpringLab did not close properly. Restore {what}?")
        return answer == QMessageBox.StandardButton.Yes

    def _dialog_error(self, title: str, text: str) -> None:
        QMessageBox.warning(self.window, title, text)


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


def install(window) -> None:
    """Add the session commands at the top of the File menu and ``window.sessions``."""
    controller = SessionController(window)
    window.sessions = controller
    file_menu = window.menus["file"]
    actions = [
        window.make_action("&New session", controller.new_session, QKeySequence.StandardKey.New,
                           "Start again from the default example, with no seeds", "action_new"),
        window.make_action("&Open…", controller.open_dialog, QKeySequence.StandardKey.Open,
                           "Open a saved session (*.springlab.json)", "action_open"),
        None,
        window.make_action("&Save", controller.save, QKeySequence.StandardKey.Save,
                           "Save the session: parameters, laws, seeds, views and options", "action_save"),
        window.make_action("Save &As…", controller.save_as, "Ctrl+Shift+S",
                           "Save the session to a new file", "action_save_as"),
    ]
    recent = QMenu("Open &Recent", file_menu)
    recent.setObjectName("menu_recent")
    recent.aboutToShow.connect(lambda: _fill_recent(recent, controller))
    existing = file_menu.actions()
    anchor = existing[0] if existing else None  # sessions come first, above exports and Quit
    for action in actions:
        if action is None:
            file_menu.insertMenu(anchor, recent)
        else:
            file_menu.insertAction(anchor, action)
    file_menu.insertSeparator(anchor)
    window.recent_menu = recent
