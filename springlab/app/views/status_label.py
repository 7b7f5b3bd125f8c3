"""A word-wrapped status line that keeps the height its text needs at its width.

A wrapped ``QLabel`` in a dock gets the height of its size hint, one line
or two, whatever its width: a longer message or a larger presentation zoom
then cuts its last lines. This one asks for the height of its text at its
width, and always at least ``lines`` lines, so most messages change nothing
around it (a plot above it keeps its size while a sweep starts and ends).
"""

from __future__ import annotations

from PySide6.QtCore import QEvent
from PySide6.QtWidgets import QLabel, QWidget

__all__ = ["StatusLabel"]


class StatusLabel(QLabel):
    """A wrapped label at least ``lines`` lines tall, and as tall as its text at its width."""

    def __init__(self, parent: QWidget | None = None, lines: int = 2) -> None:
        super().__init__(parent)
        self.setWordWrap(True)
        self._lines = lines
        self._fit()

    def setText(self, text: str) -> None:
        super().setText(text)
        self._fit()

    def resizeEvent(self, event) -> None:
        super().resizeEvent(event)
        if event.oldSize().width() != event.size().width():
            self._fit()

    def changeEvent(self, event) -> None:
        super().changeEvent(event)
        if event.type() == QEvent.Type.FontChange:
            self._fit()

    def _fit(self) -> None:
        margins = self.contentsMargins()
        least = self._lines * self.fontMetrics().lineSpacing() + margins.top() + margins.bottom()
        need = max(least, self.heightForWidth(self.width()) if self.width() > 0 else 0)
        if need != self.minimumHeight():
            self.setMinimumHeight(need)
