"""The questions the ``SessionController`` asks through dialogs: the defaults of its ``ask_*`` callables.

Tests and scripts replace the callables, so nothing modal ever blocks them.
"""

from __future__ import annotations

from PySide6.QtWidgets import QFileDialog, QMessageBox, QWidget

from springlab.session import SUFFIX

__all__ = ["ask_open_path", "ask_save_path", "ask_unsaved", "ask_restore", "ask_overwrite_changed", "show_error",
           "FILE_FILTER"]

FILE_FILTER = "SpringLab sessions (*.springlab.json);;JSON files (*.json);;All files (*)"


def ask_open_path(parent: QWidget, directory: str) -> str | None:
    path, _ = QFileDialog.getOpenFileName(parent, "Open session", directory, FILE_FILTER)
    return path or None


def ask_save_path(parent: QWidget, suggested: str) -> str | None:
    """A path to save to; a name without ``.json`` gets the session suffix."""
    path, _ = QFileDialog.getSaveFileName(parent, "Save session", suggested, FILE_FILTER)
    if not path:
        return None
    return path if path.endswith(".json") else path + SUFFIX


def ask_unsaved(parent: QWidget) -> str:
    """``save``, ``discard`` or ``cancel``: what to do with unsaved changes."""
    box = QMessageBox(QMessageBox.Icon.Warning, "Unsaved changes", "This session has unsaved changes.",
                      parent=parent)
    box.setInformativeText("Save them first?")
    box.setStandardButtons(QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard
                           | QMessageBox.StandardButton.Cancel)
    box.setDefaultButton(QMessageBox.StandardButton.Save)
    answer = box.exec()
    return {QMessageBox.StandardButton.Save: "save",
            QMessageBox.StandardButton.Discard: "discard"}.get(QMessageBox.StandardButton(answer), "cancel")


def ask_restore(parent: QWidget, what: str) -> bool:
    answer = QMessageBox.question(parent, "Recover unsaved work",
                                  f"SpringLab did not close properly. Restore {what}?")
    return answer == QMessageBox.StandardButton.Yes


def ask_overwrite_changed(parent: QWidget, name: str) -> bool:
    answer = QMessageBox.question(
        parent, "File changed on disk",
        f"{name} was changed by another program since it was opened or saved here. "
        "Save over it, replacing those changes?",
        QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Cancel,
        QMessageBox.StandardButton.Cancel)
    return answer == QMessageBox.StandardButton.Save


def show_error(parent: QWidget, title: str, text: str) -> None:
    QMessageBox.warning(parent, title, text)
