"""The Edit menu's Undo and Redo, following the state's plain-Python history."""

from __future__ import annotations

from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import QWidget

from springlab.app.state.history import History

__all__ = ["history_actions"]


def history_actions(history: History, parent: QWidget) -> tuple[QAction, QAction]:
    """Undo and Redo actions (``action_undo``, ``action_redo``) whose text and enabled state track ``history``."""
    undo = QAction("&Undo", parent)
    undo.setObjectName("action_undo")
    undo.setShortcuts(QKeySequence.StandardKey.Undo)
    undo.triggered.connect(history.undo)
    redo = QAction("&Redo", parent)
    redo.setObjectName("action_redo")
    redo.setShortcuts([QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")])
    redo.triggered.connect(history.redo)

    def follow() -> None:
        undo.setEnabled(history.can_undo())
        undo.setText(f"&Undo {history.undo_text()}".rstrip())
        redo.setEnabled(history.can_redo())
        redo.setText(f"&Redo {history.redo_text()}".rstrip())

    history.changed.connect(follow)
    undo.destroyed.connect(lambda: history.changed.disconnect(follow))
    follow()
    return undo, redo
