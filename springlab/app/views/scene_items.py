"""Pieces the animated drawings share: crisp pens and labels of a fixed pixel size."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QColor, QFont, QPen, QTransform
from PySide6.QtWidgets import QGraphicsItem, QGraphicsSimpleTextItem

__all__ = ["Label", "cosmetic_pen"]


def cosmetic_pen(colour: QColor | str, width: float = 2.0, style: Qt.PenStyle = Qt.PenStyle.SolidLine) -> QPen:
    """A pen ``width`` pixels wide at any zoom, with round joins and caps: crisp lines."""
    pen = QPen(QColor(colour), width, style)
    pen.setCosmetic(True)
    pen.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
    pen.setCapStyle(Qt.PenCapStyle.RoundCap)
    return pen


class Label(QGraphicsSimpleTextItem):
    """Text at a fixed pixel size, anchored at a scene point (0: left, 0.5: centre, 1: right)."""

    def __init__(self, text: str = "", parent: QGraphicsItem | None = None, anchor: tuple[float, float] = (0.5, 0.0)):
        super().__init__(text, parent)
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIgnoresTransformations)
        self.anchor = anchor
        self._realign()

    def setText(self, text: str) -> None:
        if text != self.text():
            super().setText(text)
            self._realign()

    def setFont(self, font: QFont) -> None:
        super().setFont(font)
        self._realign()

    def set_anchor(self, anchor: tuple[float, float]) -> None:
        self.anchor = anchor
        self._realign()

    def _realign(self) -> None:
        rect = super().boundingRect()
        self.setTransform(QTransform.fromTranslate(-self.anchor[0] * rect.width(), -self.anchor[1] * rect.height()))
