"""The dashpot of the drawn spring-mass-damper: a cylinder on the wall, its fluid, a piston on the block.

Its height and the fluid's opacity follow |b| (a more viscous fluid for a
larger damping), a negative b draws it dashed, and it is hidden at b = 0.
Pens, brushes and paths are set only when what they show changes, since a
drag of the b slider redraws it on every step.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QBrush, QColor, QPen
from PySide6.QtWidgets import QGraphicsItem, QGraphicsPathItem, QGraphicsRectItem, QGraphicsScene

from springlab.app.views.scene_items import cosmetic_pen
from springlab.app.views.spring_geometry import damper_height, damper_parts

__all__ = ["Dashpot"]


class Dashpot:
    """The dashpot's items: ``cylinder`` and ``fluid`` in ``scene``, ``piston`` a child of ``block``."""

    def __init__(self, scene: QGraphicsScene, block: QGraphicsItem) -> None:
        self.cylinder = QGraphicsPathItem()
        self.fluid = QGraphicsRectItem()
        self.piston = QGraphicsPathItem(block)
        scene.addItem(self.fluid)
        scene.addItem(self.cylinder)
        self.fluid.setZValue(1)
        self.cylinder.setZValue(2)
        self.cylinder.setToolTip("The dashpot: its damping force opposes the velocity; larger for larger b")
        self.items = (self.cylinder, self.fluid, self.piston)
        self._colour = QColor("#000000")
        self._b = 0.0
        self._drawn_for: tuple[float, float] | None = None  # (height, block side)
        self._pens: tuple | None = None  # the pens' colour and style
        self._fluid: tuple[int, int] | None = None  # the fluid's colour and alpha
        self._brushes: dict[tuple[int, int], QBrush] = {}  # by colour and alpha: at most 111 per colour

    def set_colour(self, colour: QColor) -> None:
        self._colour = QColor(colour)
        self._style()

    def _style(self) -> None:
        b = self._b
        style = Qt.PenStyle.DashLine if b < 0 else Qt.PenStyle.SolidLine
        pens = (self._colour.rgba(), style)
        if pens != self._pens:  # the colour or the sign of b: most changes of b keep both
            self._pens = pens
            self.cylinder.setPen(cosmetic_pen(self._colour, 2, style))
            self.piston.setPen(cosmetic_pen(self._colour, 2.5, style))
            self.fluid.setPen(QPen(Qt.PenStyle.NoPen))
        key = (pens[0], int(50 + 110 * min(abs(b) / 3.0, 1.0)))
        if key != self._fluid:
            self._fluid = key
            brush = self._brushes.get(key)
            if brush is None:  # a drag of b goes back and forth over the same few alphas
                fluid = QColor(self._colour)
                fluid.setAlpha(key[1])
                brush = self._brushes[key] = QBrush(fluid)
            self.fluid.setBrush(brush)

    def show(self, b: float, side: float, visible: bool) -> None:
        """The dashpot for damping ``b`` beside a block of ``side``, or hidden (``visible`` false or b = 0)."""
        self._b = b
        visible = visible and b != 0
        for item in self.items:
            item.setVisible(visible)
        if not visible:
            return
        self.cylinder.setToolTip(f"The dashpot, b = {b:g} N·s/m" + (" (negative: it pushes energy in)" if b < 0
                                                                    else ""))
        self._style()
        height = damper_height(b)
        if self._drawn_for == (height, side):
            return
        self._drawn_for = (height, side)
        cylinder, fluid, piston = damper_parts(height, side)
        self.cylinder.setPath(cylinder)
        self.fluid.setRect(fluid)
        self.piston.setPath(piston)
