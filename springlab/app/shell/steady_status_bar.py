"""A status bar as tall with no message as with one, there from the start.

``QMainWindow.statusBar()`` makes the bar on first use, and an empty bar is
shorter than one showing text: the first message of a session, or any
message after a quiet spell, would push the plots up by a line. This bar is
made with the window and always keeps one line of text's height.
"""

from __future__ import annotations

from PySide6.QtCore import QSize
from PySide6.QtWidgets import QStatusBar

__all__ = ["SteadyStatusBar"]


class SteadyStatusBar(QStatusBar):
    """One line of text high whatever it shows (the height follows the font, so the zoom)."""

    def _line(self) -> int:
        return self.fontMetrics().height() + 8

    def sizeHint(self) -> QSize:
        hint = super().sizeHint()
        return QSize(hint.width(), max(hint.height(), self._line()))

    def minimumSizeHint(self) -> QSize:
        hint = super().minimumSizeHint()
        return QSize(hint.width(), max(hint.height(), self._line()))
