"""Nothing on screen moves when it has no reason to: a status message, a refused zoom step, a first workspace.

Each test takes the geometry of every widget shown (relative to the window)
before and after, and they must be equal.
"""

from __future__ import annotations

import pytest
from gui import settle, shown_window
from PySide6.QtCore import QEvent, QObject, QPoint
from PySide6.QtWidgets import QStatusBar, QWidget

from springlab.app import MainWindow
from springlab.app.shell.workspaces import WORKSPACES


def layout_of(window) -> dict[str, tuple[int, int, int, int]]:
    """Every shown widget's rectangle in the window's coordinates, by its path of object names."""
    found = {"window": window.geometry().getRect()}
    for widget in window.findChildren(QWidget):
        if not widget.isVisible() or widget.isWindow():
            continue
        corner = widget.mapTo(window, QPoint(0, 0))
        key = f"{widget.objectName() or type(widget).__name__}#{id(widget)}"
        found[key] = (corner.x(), corner.y(), widget.width(), widget.height())
    return found


def moved(before: dict, after: dict) -> dict:
    return {key: (before.get(key), after.get(key)) for key in before.keys() | after.keys()
            if before.get(key) != after.get(key)}


def wait_layout(qtbot, window) -> None:
    settle(qtbot, window)
    qtbot.wait(50)


@pytest.fixture
def window(qtbot):
    win = shown_window(qtbot)  # sized to its (offscreen) screen, as it starts
    wait_layout(qtbot, win)
    return win


def test_the_status_bar_is_there_before_its_first_message(qtbot):
    win = MainWindow()
    qtbot.addWidget(win)
    bar = win.findChild(QStatusBar)  # ``statusBar()`` would make one
    assert bar is not None and bar.minimumSizeHint().height() >= bar.fontMetrics().height()


def test_a_status_message_moves_nothing(qtbot, window):
    bar = window.statusBar()
    assert bar.isVisible()
    bar.clearMessage()
    wait_layout(qtbot, window)
    before = layout_of(window)
    bar.showMessage("Preset: Driven · 5,000 steps of Euler-Cromer with a long tail of words to show")
    wait_layout(qtbot, window)
    assert moved(before, layout_of(window)) == {}
    bar.clearMessage()
    wait_layout(qtbot, window)
    assert moved(before, layout_of(window)) == {}


def test_a_refused_zoom_step_moves_nothing(qtbot, window):
    for _ in range(20):
        zoom = window.zoom
        window.step_zoom(+1)
        wait_layout(qtbot, window)
        if window.zoom == zoom:
            break
    assert window.zoom > 1.0
    before, zoom = layout_of(window), window.zoom
    window.step_zoom(+1)  # refused: the largest zoom that fits
    wait_layout(qtbot, window)
    assert window.zoom == zoom
    assert moved(before, layout_of(window)) == {}


@pytest.mark.parametrize("key", [w.key for w in WORKSPACES if w.key != "phase_plane"])
def test_the_first_switch_to_a_workspace_keeps_the_window_and_lays_out_once(qtbot, window, key):
    where = window.geometry()
    window.workspace_actions[key].trigger()
    wait_layout(qtbot, window)
    assert window.geometry() == where
    first = layout_of(window)
    qtbot.wait(2000)  # a deferred second layout (a wrong split redone later) would show by now
    settle(qtbot, window)
    assert moved(first, layout_of(window)) == {}
    window.workspace_actions["phase_plane"].trigger()
    wait_layout(qtbot, window)
    assert window.geometry() == where


def test_the_first_message_of_a_start_moves_nothing(qtbot):
    """As the app starts: the window paints, then draws and says so in the status bar; nothing moves then."""
    win = MainWindow(paint_first=True)
    qtbot.addWidget(win)
    painted: list[dict] = []

    class FirstPaint(QObject):
        def eventFilter(self, watched, event):
            if event.type() == QEvent.Type.Paint and not painted:
                painted.append(layout_of(win))  # as the user first sees the window
            return False

    spy = FirstPaint(win)
    win.installEventFilter(spy)
    drawn = []
    win.first_drawn.connect(lambda: drawn.append(True))
    win.show()
    qtbot.waitUntil(lambda: bool(drawn), timeout=60_000)
    wait_layout(qtbot, win)
    assert win.statusBar().currentMessage(), "the first draw says what it drew"
    changed = {key: rects for key, rects in moved(painted[0], layout_of(win)).items() if None not in rects}
    assert changed == {}
