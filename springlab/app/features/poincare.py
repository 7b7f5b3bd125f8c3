"""Feature: the Poincaré section dock."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QDockWidget

from ..poincare_panel import PoincarePanel


def install(window) -> None:
    panel = PoincarePanel(window.state, window.theme, window)
    dock = QDockWidget("Poincaré section", window)
    dock.setObjectName("poincare_dock")
    dock.setWidget(panel)
    window.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, dock)
    dock.hide()
    window.poincare_panel = panel
    window.poincare_dock = dock
    action = dock.toggleViewAction()
    action.setText("&Poincaré section")
    action.setShortcut("Ctrl+Shift+P")
    action.setObjectName("action_poincare")
    action.setToolTip("Stroboscopic section of a driven system; click to seed orbits")
    window.menus["view"].addAction(action)
    dock.visibilityChanged.connect(lambda shown: _give_room(window, dock) if shown else None)
    window.theme_changed.connect(panel.set_theme)
    window.closing.connect(panel.shutdown)


#: Width a right-hand dock gets when it opens, so its plot is readable.
DOCK_WIDTH = 460


def _give_room(window, dock) -> None:
    if dock.width() < DOCK_WIDTH and not dock.isFloating():
        window.resizeDocks([dock], [DOCK_WIDTH], Qt.Orientation.Horizontal)
