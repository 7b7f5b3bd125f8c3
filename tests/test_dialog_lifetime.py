"""Closed diagnostics give their window back: a dialog parented to the main window and only closed is hidden,
and keeps its window and a backing store of its size (1 MB) all session."""

from __future__ import annotations

from PySide6.QtCore import QRect
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QDialog

from springlab.app import MainWindow
from springlab.app.shell.diagnostics import DiagnosticsDialog


def _window(qtbot) -> MainWindow:
    window = MainWindow()
    qtbot.addWidget(window)
    window.show()
    qtbot.waitExposed(window)
    return window


def _dialogs(window, qtbot) -> list[QDialog]:
    """The window's dialogs, as Qt's own class (a dialog whose Python object is gone is no longer of its class)."""
    qtbot.wait(50)  # deleteLater runs with the event loop
    return window.findChildren(QDialog)


def test_closed_diagnostics_are_deleted_and_open_again_where_they_were(qtbot):
    window = _window(qtbot)
    action = window.findChild(QAction, "action_diagnostics")
    action.trigger()
    first = window.features["diagnostics"].dialog
    qtbot.waitExposed(first)
    action.trigger()
    assert window.features["diagnostics"].dialog is first  # while open, the one dialog is shown again
    first.setGeometry(QRect(120, 90, 520, 360))
    place = first.geometry()
    first.close()
    assert window.features["diagnostics"].dialog is None
    assert _dialogs(window, qtbot) == []
    action.trigger()
    second = window.features["diagnostics"].dialog
    assert isinstance(second, DiagnosticsDialog) and second.isVisible()
    assert second.geometry().size() == place.size()
    second.reject()
    assert _dialogs(window, qtbot) == []
