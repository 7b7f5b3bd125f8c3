"""What the GUI tests share: a shown main window, and waiting for its coalesced redraw."""

from __future__ import annotations

from springlab.app import MainWindow
from springlab.pg_setup import configure_pyqtgraph

__all__ = ["settle", "shown_window"]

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
