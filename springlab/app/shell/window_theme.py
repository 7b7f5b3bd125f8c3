"""The theme of a window: the state's ``display.theme``, shown on every widget and plot.

``request`` writes the theme's name into the state; the window follows the
state, so an opened session or a script changes the look the same way a menu
does, and the theme menu's check marks are read from the state.
"""

from __future__ import annotations

from PySide6.QtCore import QObject
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QMainWindow

from springlab.app.drawing.palette import apply_window_theme
from springlab.app.drawing.theme import THEMES, Theme

__all__ = ["WindowTheme"]


class WindowTheme(QObject):
    """Shows the state's theme in ``window``; ``theme_changed`` of the window tells the panels."""

    def __init__(self, window: QMainWindow) -> None:
        super().__init__(window)
        self._window = window
        self.shown: Theme | None = None
        self.actions: dict[str, QAction] = {}
        window.state.edited.connect(self._state_edited)

    @property
    def theme(self) -> Theme:
        return THEMES[self._window.state.display.theme]

    def request(self, name: str) -> None:
        if name not in THEMES:
            raise KeyError(f"no theme {name!r}; the themes are {', '.join(THEMES)}")
        self._window.state.set_display(theme=name)
        if self.shown is not THEMES[name]:
            self.show(THEMES[name])

    def _state_edited(self, fields: frozenset[str]) -> None:
        if "display" in fields and self.theme is not self.shown:
            self.show(self.theme)

    def show(self, theme: Theme) -> None:
        window = self._window
        self.shown = theme
        apply_window_theme(theme)  # the whole window: Fusion style and the theme's QPalette
        for plot in (window.time_plot, window.phase_plot):
            plot.set_theme(theme)
        window.seed_panel.set_theme(theme)
        window.banner.setStyleSheet(f"QLabel {{ color: {theme.banner}; font-weight: bold; }}")
        for name, action in self.actions.items():
            action.setChecked(name == theme.name)
        window.theme_changed.emit(theme)
