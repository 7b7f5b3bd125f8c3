"""Feature: the resonance explorer dock (amplitude against ω)."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QDockWidget

from ..resonance_panel import ResonancePanel


def install(window) -> None:
    panel = ResonancePanel(window.state, window.theme, window)
    dock = QDockWidget("Resonance", window)
    dock.setObjectName("resonance_dock")
    dock.setWidget(panel)
    window.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, dock)
    if getattr(window, "poincare_dock", None) is not None:  # installed before us (name order)
        window.tabifyDockWidget(window.poincare_dock, dock)
    dock.hide()  # opened from View ▸ Resonance, so the default window stays uncluttered
    window.resonance_panel = panel
    window.resonance_dock = dock
    action = dock.toggleViewAction()
    action.setText("&Resonance explorer")
    action.setShortcut("Ctrl+Shift+R")
    action.setObjectName("action_resonance")
    action.setToolTip("Amplitude against driving frequency; sweeps for nonlinear laws")
    window.menus["view"].addAction(action)
    dock.visibilityChanged.connect(lambda shown: _give_room(window, dock) if shown else None)
    window.theme_changed.connect(panel.set_theme)
    window.closing.connect(panel.shutdown)


#: Width a right-hand dock gets when it opens, so its plot is readable.
DOCK_WIDTH = 460


def _give_room(window, dock) -> None:
    if dock.width() < DOCK_WIDTH and not dock.isFloating():
        window.resizeDocks([dock], [DOCK_WIDTH], Qt.Orientation.Horizontal)
