"""Actions whose truth is the state's: Undo and Redo follow its history, checkable actions its flags."""

from __future__ import annotations

from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import QWidget

from springlab.app.state.history import History
from springlab.app.state.simulation import SimulationState

__all__ = ["history_actions", "bind_checkable"]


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


def bind_checkable(action: QAction, state: SimulationState, path: str) -> None:
    """Make ``action`` show the flag at ``path`` in the state and set it when toggled."""
    action.setCheckable(True)
    field = path.split(".")[0]

    def show(fields: frozenset[str] = frozenset({field})) -> None:
        if field in fields and action.isChecked() != bool(state.get(path)):
            action.blockSignals(True)
            action.setChecked(bool(state.get(path)))
            action.blockSignals(False)

    action.toggled.connect(lambda on: state.set(path, on))
    state.edited.connect(show)
    action.destroyed.connect(lambda: state.edited.disconnect(show))
    show()
