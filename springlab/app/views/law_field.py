"""The widgets of one force law: its formula field and the line under it that previews the text.

The field reports Escape (so the panel can put the running law back) and
the focus moving to another widget of the window (so the panel can commit
it); the window losing the focus, a popup, or the field being hidden (the
window closing) is not leaving it. The preview keeps room for its longest
usual message at its current width, so a message that appears while typing
moves nothing around it.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QRect, Qt, Signal
from PySide6.QtGui import QFocusEvent, QFontMetrics, QKeyEvent
from PySide6.QtWidgets import QLabel, QLineEdit, QSizePolicy, QWidget

__all__ = ["LawField", "LawPreview", "RESERVED_TEXT"]

#: The longest message a preview shows while a formula is typed: the room it keeps at every width.
RESERVED_TEXT = "✗ It cannot be read: check for a missing operator, number or parenthesis."


class LawField(QLineEdit):
    """A formula field; ``escaped`` on Escape while its text differs from ``running``; ``left`` when the user
    moves the focus from it to another widget of the window; ``entered`` when it gets the focus."""

    escaped = Signal()
    left = Signal()
    entered = Signal()

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        #: The text of the law in use, which Escape brings back.
        self.running = ""

    def keyPressEvent(self, event: QKeyEvent) -> None:
        if event.key() == Qt.Key.Key_Escape and self.text() != self.running:
            self.escaped.emit()
            event.accept()
            return
        super().keyPressEvent(event)  # an Escape with nothing to undo goes on to the dialog or window

    def focusInEvent(self, event: QFocusEvent) -> None:
        super().focusInEvent(event)
        self.entered.emit()

    def focusOutEvent(self, event: QFocusEvent) -> None:
        super().focusOutEvent(event)
        elsewhere = event.reason() not in (Qt.FocusReason.ActiveWindowFocusReason, Qt.FocusReason.PopupFocusReason)
        if elsewhere and self.isVisible():
            self.left.emit()


class LawPreview(QLabel):
    """A wrapped label at least as tall as ``RESERVED_TEXT`` needs at its width."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWordWrap(True)
        self.setTextFormat(Qt.TextFormat.PlainText)
        self.setAlignment(Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignTop)  # a one-line law sits under its field
        policy = QSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Minimum)
        policy.setHeightForWidth(True)
        self.setSizePolicy(policy)

    def reserved_height(self, width: int) -> int:
        """The height ``RESERVED_TEXT`` takes wrapped at ``width`` (contents margins included)."""
        margins = self.contentsMargins()
        inner = max(1, width - margins.left() - margins.right() - 2 * self.margin())
        flags = int(Qt.TextFlag.TextWordWrap) | int(Qt.AlignmentFlag.AlignLeft)
        height = QFontMetrics(self.font()).boundingRect(QRect(0, 0, inner, 1 << 20), flags, RESERVED_TEXT).height()
        return height + margins.top() + margins.bottom() + 2 * self.margin()

    def heightForWidth(self, width: int) -> int:
        return max(super().heightForWidth(width), self.reserved_height(width))

    def minimumSizeHint(self):
        hint = super().minimumSizeHint()
        hint.setHeight(max(hint.height(), self.reserved_height(max(self.width(), hint.width()))))
        return hint

    def sizeHint(self):
        hint = super().sizeHint()
        hint.setHeight(max(hint.height(), self.heightForWidth(max(self.width(), hint.width()))))
        return hint

    def changeEvent(self, event: QEvent) -> None:
        super().changeEvent(event)
        if event.type() == QEvent.Type.FontChange:  # a presentation zoom: the room grows with the text
            self.updateGeometry()
