"""A right-hand dock for an analysis panel, hidden until asked for from View."""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QDockWidget, QWidget

__all__ = ["add_side_dock", "DOCK_WIDTH"]

#: Width a right-hand dock gets when it opens, so its plot is readable.
DOCK_WIDTH = 460


def add_side_dock(window, build: Callable[[], QWidget], *, title: str, name: str, action_text: str, shortcut: str,
                  tip: str) -> QDockWidget:
    """Dock the panel ``build()`` makes on the right (tabbed with other side docks), hidden, with a View toggle.

    The dock starts hidden, so the panel is built only when the dock is first
    shown or ``window.<name>_panel`` is first read. From then on it follows
    the window's theme and stops its background work when the window closes.
    """
    dock = QDockWidget(title, window)
    dock.setObjectName(f"{name}_dock")
    lazy = window.build_on_show(dock, build, f"{name}_panel")
    lazy.built.connect(lambda panel: _follow_window(window, panel))
    window.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, dock)
    others = [d for d in getattr(window, "side_docks", []) if d is not dock]
    if others:
        window.tabifyDockWidget(others[-1], dock)
    window.side_docks = [*others, dock]
    dock.hide()  # the default window stays uncluttered
    action = dock.toggleViewAction()
    action.setText(action_text)
    action.setShortcut(shortcut)
    action.setObjectName(f"action_{name}")
    action.setToolTip(tip)
    window.menus["view"].addAction(action)
    dock.visibilityChanged.connect(lambda shown: _give_room(window, dock) if shown else None)
    return dock


def _follow_window(window, panel) -> None:
    """From its build on (with the theme of that moment), the panel follows the window."""
    window.theme_changed.connect(panel.set_theme)
    window.closing.connect(panel.shutdown)


def _give_room(window, dock: QDockWidget) -> None:
    if dock.width() < DOCK_WIDTH and not dock.isFloating():
        window.resizeDocks([dock], [DOCK_WIDTH], Qt.Orientation.Horizontal)
