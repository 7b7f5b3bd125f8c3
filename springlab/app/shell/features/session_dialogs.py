"""The session commands' default questions (file dialogs, message boxes) and File ▸ Open Recent.

A mixin of ``SessionController``: the controller calls these through replaceable
attributes (``ask_open_path``, ``ask_restore``, ``show_error``, …), which tests set
so that nothing modal blocks.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtWidgets import QFileDialog, QMenu, QMessageBox

from springlab.app.files import session_io
from springlab.session import SUFFIX

__all__ = ["SessionDialogs", "fill_recent", "FILE_FILTER"]

FILE_FILTER = "SpringLab sessions (*.springlab.json);;JSON files (*.json);;All files (*)"


class SessionDialogs:
    """The default dialogs of the window's ``SessionController`` (``self.window``, ``self.path``, ``self.settings``)."""

    def _start_directory(self) -> str:
        if self.path is not None:
            return str(self.path.parent)
        recent = session_io.recent_files(self.settings)
        return str(Path(recent[0]).parent) if recent else str(Path.home())

    def _dialog_open_path(self) -> str | None:
        path, _ = QFileDialog.getOpenFileName(self.window, "Open session", self._start_directory(), FILE_FILTER)
        return path or None

    def _dialog_save_path(self, suggested: str) -> str | None:
        path, _ = QFileDialog.getSaveFileName(self.window, "Save session", suggested, FILE_FILTER)
        if not path:
            return None
        return path if path.endswith(".json") else path + SUFFIX

    def _dialog_unsaved(self) -> str:
        box = QMessageBox(QMessageBox.Icon.Warning, "Unsaved changes",
                          "This session has unsaved changes.", parent=self.window)
        box.setInformativeText("Save them first?")
        box.setStandardButtons(QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard
                               | QMessageBox.StandardButton.Cancel)
        box.setDefaultButton(QMessageBox.StandardButton.Save)
        answer = box.exec()
        return {QMessageBox.StandardButton.Save: "save",
                QMessageBox.StandardButton.Discard: "discard"}.get(QMessageBox.StandardButton(answer), "cancel")

    def _dialog_restore(self, what: str) -> bool:
        answer = QMessageBox.question(self.window, "Recover unsaved work",
                                      f"SpringLab did not close properly. Restore {what}?")
        return answer == QMessageBox.StandardButton.Yes

    def _dialog_overwrite_changed(self, name: str) -> bool:
        answer = QMessageBox.question(
            self.window, "File changed on disk",
            f"{name} was changed by another program since it was opened or saved here. "
            "Save over it, replacing those changes?",
            QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Cancel,
            QMessageBox.StandardButton.Cancel)
        return answer == QMessageBox.StandardButton.Save

    def _dialog_error(self, title: str, text: str) -> None:
        QMessageBox.warning(self.window, title, text)


def fill_recent(menu: QMenu, controller) -> None:
    """Fill File ▸ Open Recent from the settings as it opens, with a command to clear the list."""
    menu.clear()
    files = session_io.recent_files(controller.settings)
    for number, path in enumerate(files, start=1):
        action = menu.addAction(f"&{number} {Path(path).name}")
        action.setToolTip(path)
        action.setStatusTip(path)
        action.triggered.connect(lambda _=False, p=path: controller.open_path(p, confirmed=False))
    if not files:
        menu.addAction("(no recent sessions)").setEnabled(False)
    menu.addSeparator()
    clear = menu.addAction("&Clear recent sessions")
    clear.setEnabled(bool(files))
    clear.triggered.connect(lambda: controller.settings.remove(session_io.RECENT_KEY))
