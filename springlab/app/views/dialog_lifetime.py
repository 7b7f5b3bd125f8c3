"""A non-modal dialog that is deleted once closed: a closed dialog is only hidden, and keeps its pixel buffer.

A dialog kept as the main window's child for the next time it is asked for
holds its window and a backing store of its size (1 MB for the diagnostics)
all session, for a window that is shown for a moment.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QByteArray, Qt
from PySide6.QtWidgets import QDialog

__all__ = ["DialogSlot"]


class DialogSlot:
    """A window's one non-modal dialog: made when shown, deleted when closed, shown again where it was."""

    def __init__(self, make: Callable[[], QDialog]) -> None:
        self._make = make
        self._geometry: QByteArray | None = None
        self.dialog: QDialog | None = None

    def show(self) -> tuple[QDialog, bool]:
        """Show the dialog: (it, whether it was made just now)."""
        made = self.dialog is None
        if self.dialog is None:
            dialog = self.dialog = self._make()
            dialog.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
            if self._geometry is not None:
                dialog.restoreGeometry(self._geometry)
            dialog.finished.connect(lambda _result: self._closed(dialog))
        self.dialog.show()
        return self.dialog, made

    def _closed(self, dialog: QDialog) -> None:
        self._geometry = dialog.saveGeometry()
        if self.dialog is dialog:
            self.dialog = None
