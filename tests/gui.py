"""What the GUI tests share: a shown main window, and waiting for its coalesced redraw."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QDockWidget

from springlab.app import MainWindow
from springlab.pg_setup import configure_pyqtgraph

__all__ = ["settle", "show_every_dock", "shown_window"]

configure_pyqtgraph()  # the app's own drawing options (antialiasing), as in the running app


def settle(qtbot, win, timeout: int = 5000) -> None:
    """Wait until the window has drawn every change asked of it."""
    qtbot.waitUntil(lambda: not win.scheduler.pending, timeout=timeout)


def shown_window(qtbot) -> MainWindow:
    """A main window on screen (offscreen), its first redraw done; closed with the test."""
    win = MainWindow()
    qtbot.addWidget(win)
    win.show()
    qtbot.waitExposed(win)
    settle(qtbot, win)
    return win


def show_every_dock(window: MainWindow) -> None:
    """Every dock on screen at once: the tabbed ones moved beside each other, so every panel works."""
    demo = window.demo
    for dock in window.findChildren(QDockWidget):
        dock.show()
    bottom, right = Qt.DockWidgetArea.BottomDockWidgetArea, Qt.DockWidgetArea.RightDockWidgetArea
    for dock, area, orientation in ((demo.energy_dock, bottom, Qt.Orientation.Horizontal),
                                    (demo.comparison_dock, bottom, Qt.Orientation.Horizontal),
                                    (window.docks["poincare"], right, Qt.Orientation.Vertical)):
        window.removeDockWidget(dock)
        window.addDockWidget(area, dock, orientation)
        dock.show()
