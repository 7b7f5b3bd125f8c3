"""Qt's Fusion style with check boxes and radio buttons outlined in the theme's colour.

Fusion draws an unchecked indicator as the base colour inside an outline a
shade darker than the window: on a dark window that is black on black, and
the box cannot be seen. ``ThemedStyle`` lets Fusion draw it, then strokes the
outline again in ``Theme.indicator_outline`` (at least 3:1 against the window
in every theme).
"""

from __future__ import annotations

from PySide6.QtCore import QRectF, Qt
from PySide6.QtGui import QColor, QPainter, QPen
from PySide6.QtWidgets import QProxyStyle, QStyle, QStyleFactory

__all__ = ["ThemedStyle", "BASE_STYLE"]

BASE_STYLE = "Fusion"
_CHECK = QStyle.PrimitiveElement.PE_IndicatorCheckBox
_RADIO = QStyle.PrimitiveElement.PE_IndicatorRadioButton


class ThemedStyle(QProxyStyle):
    """Fusion, with indicator outlines in ``outline``."""

    def __init__(self, outline: str = "#7A7A7A") -> None:
        super().__init__(QStyleFactory.create(BASE_STYLE))
        self.outline = QColor(outline)

    def drawPrimitive(self, element, option, painter, widget=None) -> None:
        super().drawPrimitive(element, option, painter, widget)
        if element != _CHECK and element != _RADIO:
            return
        painter.save()
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        painter.setPen(QPen(self.outline, 1.0))
        painter.setBrush(Qt.BrushStyle.NoBrush)
        rect = QRectF(option.rect).adjusted(1.5, 1.5, -1.5, -1.5)
        if element == _RADIO:
            painter.drawEllipse(rect)
        else:
            painter.drawRoundedRect(rect, 1.5, 1.5)
        painter.restore()
