"""The workspaces of a window: a toolbar and View ▸ Workspace entries, and arranging the window as one.

The workspace shown is the state's ``display.workspace``: once the window is
arranged as a workspace, it follows the state, and the entries' check marks
are read from it, so an opened session or a script that names another
workspace arranges the window and moves the marks the way a menu does. The running app remembers the last workspace
in its settings, so that it reopens in it.
"""

from __future__ import annotations

from PySide6.QtCore import QObject, Qt, QTimer
from PySide6.QtGui import QAction, QActionGroup
from PySide6.QtWidgets import QMainWindow, QToolBar

from springlab.app.shell.window_menus import make_action
from springlab.app.shell.workspaces import WORKSPACES, Workspace, apply_workspace, by_key, reach_oscillator

__all__ = ["WindowWorkspaces", "WORKSPACE_KEY"]

#: The settings key of the workspace the window shows, so that the app reopens in it.
WORKSPACE_KEY = "window/workspace"


class WindowWorkspaces(QObject):
    """A window's workspace entries (F5-F8, Alt+1-4) and ``apply``.

    ``arranged`` says whether the window is arranged as a workspace at all (a
    bare window keeps the docks where the features put them); ``saved`` is
    the workspace the running app last showed.
    """

    def __init__(self, window: QMainWindow) -> None:
        super().__init__(window)
        self._window = window
        self.arranged = False
        self._applied: str | None = None  # the workspace the docks were last arranged as
        self.toolbar = toolbar = QToolBar("Workspaces", window)
        toolbar.setObjectName("workspace_toolbar")
        toolbar.setMovable(False)
        toolbar.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
        window.addToolBar(Qt.ToolBarArea.TopToolBarArea, toolbar)
        view = window.menus["view"]
        menu = view.addMenu("&Workspace")
        view.insertMenu(view.actions()[0], menu)
        group = QActionGroup(window)
        #: The checkable entry of each workspace, by key.
        self.actions: dict[str, QAction] = {}
        for workspace in WORKSPACES:
            action = make_action(window, workspace.title, lambda _=False, k=workspace.key: self.apply(k),
                                 list(workspace.shortcuts), workspace.tip, f"workspace_{workspace.key}")
            action.setCheckable(True)
            group.addAction(action)
            menu.addAction(action)
            toolbar.addAction(action)
            self.actions[workspace.key] = action
        window.state.edited.connect(self._state_edited)
        window.parameter_panel.rows_changed.connect(self._parameter_rows_changed)

    @property
    def current(self) -> str | None:
        """The key of the workspace the window is arranged as (the state's), or ``None`` in a bare window."""
        return self._window.state.display.workspace if self.arranged else None

    def apply(self, key: str | Workspace) -> None:
        """Arrange the window as a workspace, fitted to its screen, and remember it (in the state, the settings)."""
        workspace = key if isinstance(key, Workspace) else by_key(key)
        window = self._window
        self.arranged = True
        self._applied = workspace.key
        window.state.set_display(workspace=workspace.key)
        apply_workspace(window, workspace)
        self._show_check()
        settings = self._started_settings()
        if settings is not None:
            settings.setValue(WORKSPACE_KEY, workspace.key)
        window.workspace_changed.emit(workspace.key)

    def saved(self) -> str | None:
        """The workspace the running app last showed, from its settings (never in a bare window)."""
        settings = self._started_settings()
        saved = settings.value(WORKSPACE_KEY) if settings is not None else None
        return saved if isinstance(saved, str) and saved in {w.key for w in WORKSPACES} else None

    def _parameter_rows_changed(self) -> None:
        """A law's constant came or went: a workspace that shows the oscillator's rows keeps them all in view."""
        def reach() -> None:
            if self.current is not None:
                reach_oscillator(self._window, by_key(self.current).reach_oscillator)

        QTimer.singleShot(0, self, reach)  # once the new rows are laid out

    def _state_edited(self, fields: frozenset[str]) -> None:
        if "display" not in fields:
            return
        if self.arranged and self.current != self._applied:
            self.apply(self.current)
        else:
            self._show_check()

    def _show_check(self) -> None:
        """Check the entry of the state's workspace once the window is arranged; none before."""
        current = self.current
        if current is not None:
            self.actions[current].setChecked(True)  # the group unchecks the others
            return
        for action in self.actions.values():
            action.setChecked(False)

    def _started_settings(self):
        """The user's settings once the running app has started the sessions (never in a bare window)."""
        sessions = self._window.features.get("sessions")
        return sessions.settings if sessions is not None and getattr(sessions, "started", False) else None
