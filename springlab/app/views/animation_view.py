"""The spring-mass-damper drawn as students picture it, moving with the trajectory.

A wall, a zig-zag spring of a fixed number of coils that stretches and
compresses with x, a dashpot whose size follows b (hidden when b = 0), the
mass as a block whose side grows as m^(1/3) (its volume as m), the driving
force F(t) as an arrow, and the equilibrium x = 0 with a metre scale. Painted
by Qt's own QGraphicsScene with cosmetic pens and labels that ignore the view
transform, so it stays crisp at any size; frames only move items.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QFont, QPainter, QPainterPath, QPen, QTransform
from PySide6.QtWidgets import (
    QGraphicsItem,
    QGraphicsItemGroup,
    QGraphicsPathItem,
    QGraphicsRectItem,
    QGraphicsScene,
    QGraphicsSimpleTextItem,
    QGraphicsView,
    QWidget,
)

from springlab.app.drawing.auto_range import nice_ceiling
from springlab.app.drawing.theme import Theme
from springlab.model import Oscillator
from springlab.model.energy import driving_force

__all__ = ["AnimationView", "block_side", "COILS"]

# Scene geometry, in scene units; y grows downward and the floor is y = 0.
WALL_X = 0.0
WALL_WIDTH = 26.0
WALL_HEIGHT = 150.0
X_EQUILIBRIUM = 420.0  # block centre at x = 0
REACH = 100.0  # scene units for the largest |x| of the trajectory
SPRING_Y = -42.0
DAMPER_Y = -16.0
YOKE = (-56.0, -4.0)  # the plate on the block's face that spring and dashpot hold
COILS = 12  # zig-zag peaks of the spring, whatever its length
COIL_AMPLITUDE = 10.0
SPRING_LEAD = 14.0
ARROW_MAX = 100.0  # arrow length at the largest |F|
SCENE_RECT = QRectF(-40.0, -200.0, 660.0, 238.0)
BLOCK_SIDE_AT_1KG = 60.0
BLOCK_SIDE_LIMITS = (24.0, 130.0)


def block_side(m: float) -> float:
    """Side of the drawn block for mass ``m`` [kg]: ∝ m^(1/3), so its area reads as mass."""
    return float(min(max(BLOCK_SIDE_AT_1KG * m ** (1.0 / 3.0), BLOCK_SIDE_LIMITS[0]), BLOCK_SIDE_LIMITS[1]))


def _pen(colour: QColor | str, width: float = 2.0, style: Qt.PenStyle = Qt.PenStyle.SolidLine) -> QPen:
    pen = QPen(QColor(colour), width, style)
    pen.setCosmetic(True)  # width in pixels at any zoom: crisp lines
    pen.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
    pen.setCapStyle(Qt.PenCapStyle.RoundCap)
    return pen


def _format_metres(value: float) -> str:
    if value == 0:
        return "0"
    text = f"{value:.3g}".replace("-", "−")
    return f"{text} m"


class _Label(QGraphicsSimpleTextItem):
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

    def _realign(self) -> None:
        rect = super().boundingRect()
        self.setTransform(QTransform.fromTranslate(-self.anchor[0] * rect.width(), -self.anchor[1] * rect.height()))


class AnimationView(QGraphicsView):
    """The moving system. ``set_system`` on a new trajectory, ``show_sample`` on every frame."""

    def __init__(self, theme: Theme, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("animation_view")
        self.setToolTip("The spring-mass-damper moving with the main trajectory: Space plays and pauses")
        self.setRenderHints(QPainter.RenderHint.Antialiasing | QPainter.RenderHint.TextAntialiasing)
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setVerticalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setFrameShape(QGraphicsView.Shape.NoFrame)
        self.setViewportUpdateMode(QGraphicsView.ViewportUpdateMode.BoundingRectViewportUpdate)
        self.setMinimumSize(300, 120)
        self.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        scene = QGraphicsScene(self)
        scene.setSceneRect(SCENE_RECT)
        scene.setItemIndexMethod(QGraphicsScene.ItemIndexMethod.NoIndex)  # items move every frame
        self.setScene(scene)
        self.theme = theme
        self.oscillator: Oscillator | None = None
        self.side = block_side(1.0)
        self.metres_per_reach = 1.0
        self.force_scale = 0.0
        self.x = 0.0
        self.force = 0.0

        self.wall = QGraphicsPathItem()
        self.floor = QGraphicsPathItem()
        self.equilibrium = QGraphicsPathItem()
        self.ruler = QGraphicsPathItem()
        self.spring = QGraphicsPathItem()
        self.cylinder = QGraphicsPathItem()
        self.fluid = QGraphicsRectItem()
        self.block = QGraphicsItemGroup()
        self.body = QGraphicsRectItem(self.block)
        self.yoke = QGraphicsRectItem(self.block)
        self.piston = QGraphicsPathItem(self.block)
        self.mass_label = _Label("", self.block, anchor=(0.5, 0.5))
        self.arrow = QGraphicsPathItem()
        self.force_label = _Label("", anchor=(0.5, 1.0))
        self.zero_label = _Label("x = 0", anchor=(0.5, 0.0))
        self.time_label = _Label("", anchor=(0.0, 0.0))
        self.tick_labels = [_Label("", anchor=(0.5, 0.0)) for _ in range(2)]
        for item in (self.wall, self.floor, self.equilibrium, self.ruler, self.fluid, self.cylinder, self.spring,
                     self.block, self.arrow, self.force_label, self.zero_label, self.time_label, *self.tick_labels):
            scene.addItem(item)
        self.fluid.setZValue(1)
        self.cylinder.setZValue(2)
        self.spring.setZValue(3)
        self.block.setZValue(5)
        self.arrow.setZValue(6)
        self.time_label.setPos(SCENE_RECT.left() + 8, SCENE_RECT.top() + 6)
        self.spring.setToolTip("The spring: it pulls the mass back toward x = 0")
        self.cylinder.setToolTip("The dashpot: its damping force opposes the velocity; larger for larger b")
        self.body.setToolTip("The mass m")
        self.arrow.setToolTip("The driving force F(t)")
        self._draw_fixed()
        self.set_theme(theme)

    # -- setup ------------------------------------------------------------
    def _draw_fixed(self) -> None:
        wall = QPainterPath()
        wall.addRect(QRectF(WALL_X - WALL_WIDTH, -WALL_HEIGHT, WALL_WIDTH, WALL_HEIGHT))
        for y in np.arange(-WALL_HEIGHT + 14, 0, 18):  # hatching: a fixed support
            wall.moveTo(WALL_X - WALL_WIDTH, y + 10)
            wall.lineTo(WALL_X, y - 6)
        self.wall.setPath(wall)
        floor = QPainterPath()
        floor.moveTo(WALL_X - WALL_WIDTH, 0)
        floor.lineTo(SCENE_RECT.right() - 10, 0)
        self.floor.setPath(floor)
        marker = QPainterPath()
        marker.moveTo(X_EQUILIBRIUM, 12)
        marker.lineTo(X_EQUILIBRIUM, -WALL_HEIGHT)
        self.equilibrium.setPath(marker)
        self.equilibrium.setToolTip("Equilibrium: the spring is relaxed at x = 0")
        self.zero_label.setPos(X_EQUILIBRIUM, 14)
        ruler = QPainterPath()
        for k in (-2, -1, 1, 2):  # labelled at ±REACH, plain ticks half way
            ruler.moveTo(X_EQUILIBRIUM + k * REACH / 2, 0)
            ruler.lineTo(X_EQUILIBRIUM + k * REACH / 2, 9 if k % 2 == 0 else 5)
        self.ruler.setPath(ruler)
        for label, k in zip(self.tick_labels, (-1, 1), strict=True):
            label.setPos(X_EQUILIBRIUM + k * REACH, 14)

    def set_theme(self, theme: Theme) -> None:
        """Colours of ``theme``: its background, foreground and curve colours."""
        self.theme = theme
        fg, bg = QColor(theme.foreground), QColor(theme.background)
        self.setBackgroundBrush(QBrush(bg))
        self.wall.setPen(_pen(fg, 1.5))
        shade = QColor(fg)
        shade.setAlpha(40)
        self.wall.setBrush(QBrush(shade))
        self.floor.setPen(_pen(fg, 2))
        faint = QColor(fg)
        faint.setAlpha(150)
        self.equilibrium.setPen(_pen(faint, 1.5, Qt.PenStyle.DashLine))
        self.ruler.setPen(_pen(faint, 1.5))
        self.spring.setPen(_pen(fg, 2.2))
        block = QColor(theme.main_curve)
        self.body.setBrush(QBrush(block))
        self.body.setPen(_pen(fg, 1.5))
        self.yoke.setBrush(QBrush(block))
        self.yoke.setPen(_pen(fg, 1.5))
        light_block = block.lightnessF() > 0.55
        self._inside_text = QColor("#111111") if light_block else QColor("#FFFFFF")
        damper = QColor(theme.seed_colours[1])
        self._damper_colour = damper
        arrow = QColor(theme.seed_colours[0])
        self.arrow.setPen(_pen(arrow, 3))
        self.arrow.setBrush(QBrush(arrow))
        self.force_label.setBrush(QBrush(arrow))
        for label in (self.zero_label, self.time_label, *self.tick_labels):
            label.setBrush(QBrush(fg))
        self._style_damper()
        self._place_mass_label()

    def setFont(self, font: QFont) -> None:
        super().setFont(font)
        for label in (self.mass_label, self.force_label, self.zero_label, self.time_label, *self.tick_labels):
            label.setFont(font)

    def _style_damper(self) -> None:
        osc = self.oscillator
        b = osc.b if osc is not None else 0.0
        style = Qt.PenStyle.DashLine if b < 0 else Qt.PenStyle.SolidLine
        self.cylinder.setPen(_pen(self._damper_colour, 2, style))
        self.piston.setPen(_pen(self._damper_colour, 2.5, style))
        fluid = QColor(self._damper_colour)
        fluid.setAlpha(int(50 + 110 * min(abs(b) / 3.0, 1.0)))
        self.fluid.setBrush(QBrush(fluid))
        self.fluid.setPen(QPen(Qt.PenStyle.NoPen))

    # -- data in ----------------------------------------------------------
    def set_system(self, osc: Oscillator, solution) -> None:
        """Size the drawing for ``osc`` and the range of ``solution`` (a new trajectory)."""
        self.oscillator = osc
        self.side = side = block_side(osc.m)
        x = np.asarray(solution.x)
        self.metres_per_reach = nice_ceiling(float(np.max(np.abs(x), initial=0.0)))
        for label, k in zip(self.tick_labels, (-1, 1), strict=True):
            label.setText(_format_metres(k * self.metres_per_reach))
        with np.errstate(all="ignore"):
            forces = np.abs(driving_force(osc, np.asarray(solution.t)))
        top = float(np.max(forces[np.isfinite(forces)], initial=0.0)) if osc.is_driven else 0.0
        self.force_scale = ARROW_MAX / top if top > 0 else 0.0

        body = QRectF(-side / 2, -side, side, side)
        self.body.setRect(body)
        self.body.setToolTip(f"The mass m = {osc.m:g} kg (the block's volume grows with m)")
        self.yoke.setRect(QRectF(-side / 2 - 4, YOKE[0], 8, YOKE[1] - YOKE[0]))
        self.yoke.setVisible(side < -YOKE[0] + 2)  # only where the block is shorter than the plate
        self.yoke.setToolTip("A rigid plate on the mass that the spring and the dashpot hold")
        self._place_mass_label()
        self._draw_damper(osc.b, side)
        self.arrow.setVisible(self.force_scale > 0)
        self.force_label.setVisible(self.force_scale > 0)

    def _place_mass_label(self) -> None:
        if self.oscillator is None:
            return
        side = self.side
        self.mass_label.setText(f"{self.oscillator.m:g} kg")
        inside = side >= 56
        self.mass_label.anchor = (0.5, 0.5) if inside else (0.5, 1.0)
        self.mass_label._realign()
        self.mass_label.setPos(0, -side / 2 if inside else self._top() - 4)
        self.mass_label.setBrush(QBrush(self._inside_text if inside else QColor(self.theme.foreground)))

    def _draw_damper(self, b: float, side: float) -> None:
        """Cylinder fixed to the wall, piston on the block; a thicker dashpot for a larger |b|."""
        visible = b != 0
        for item in (self.cylinder, self.fluid, self.piston):
            item.setVisible(visible)
        if not visible:
            return
        height = 8.0 + 14.0 * math.sqrt(min(abs(b) / 3.0, 1.0))
        shortest = X_EQUILIBRIUM - REACH - side / 2 - WALL_X  # spring length at the largest compression
        start = WALL_X + 14.0
        length = shortest - 40.0
        rod = 0.5 * (2 * REACH + 32.0 + shortest - 20.0)  # keeps the piston inside over the whole stroke
        top, bottom = DAMPER_Y - height / 2, DAMPER_Y + height / 2
        cylinder = QPainterPath()
        cylinder.moveTo(WALL_X, DAMPER_Y)
        cylinder.lineTo(start, DAMPER_Y)
        cylinder.moveTo(start + length, top)
        cylinder.lineTo(start, top)
        cylinder.lineTo(start, bottom)
        cylinder.lineTo(start + length, bottom)
        self.cylinder.setPath(cylinder)
        self.fluid.setRect(QRectF(start, top, length, height))
        piston = QPainterPath()  # in block coordinates: the face is at −side/2
        face = -side / 2
        piston.moveTo(face, DAMPER_Y)
        piston.lineTo(face - rod, DAMPER_Y)
        piston.moveTo(face - rod, top + 3)
        piston.lineTo(face - rod, bottom - 3)
        self.piston.setPath(piston)
        self.cylinder.setToolTip(f"The dashpot, b = {b:g} N·s/m" + (" (negative: it pushes energy in)" if b < 0
                                                                    else ""))
        self._style_damper()

    def _top(self) -> float:
        """Scene y of the top of the block and its plate."""
        return min(-self.side, YOKE[0]) if self.yoke.isVisible() else -self.side

    # -- frames -----------------------------------------------------------
    def scene_x(self, x: float) -> float:
        """Scene position of the block centre for position ``x`` [m] (clamped to the drawing)."""
        offset = x / self.metres_per_reach * REACH
        return X_EQUILIBRIUM + float(min(max(offset, -1.05 * REACH), 1.05 * REACH))

    @property
    def displayed_x(self) -> float:
        """The position [m] the block is drawn at, read back from the scene."""
        return (self.block.pos().x() - X_EQUILIBRIUM) / REACH * self.metres_per_reach

    def show_sample(self, t: float, x: float, force: float) -> None:
        """Draw the system at time ``t`` with the mass at ``x`` [m] and driving force ``force`` [N]."""
        self.x, self.force = x, force
        centre = self.scene_x(x)
        self.block.setPos(centre, 0.0)
        self.spring.setPath(self._spring_path(WALL_X, centre - self.side / 2))
        if self.force_scale > 0:
            top = self._top() - (0.0 if self.side >= 56 else 20.0)  # above the mass label of a small block
            self.arrow.setPath(self._arrow_path(centre, top - 14.0, force * self.force_scale))
            self.force_label.setText(f"F = {force:.2f} N".replace("-", "−"))
            self.force_label.setPos(centre, top - 22.0)
        self.time_label.setText(f"t = {t:.2f} s")

    @staticmethod
    def _spring_path(start: float, end: float) -> QPainterPath:
        """A zig-zag of ``COILS`` peaks between straight leads: its pitch stretches with the length."""
        path = QPainterPath(QPointF(start, SPRING_Y))
        lead = min(SPRING_LEAD, 0.15 * (end - start))
        a, b = start + lead, end - lead
        path.lineTo(a, SPRING_Y)
        pitch = (b - a) / (2 * COILS)
        for i in range(2 * COILS):
            sign = -1.0 if i % 2 == 0 else 1.0
            path.lineTo(a + (i + 0.5) * pitch, SPRING_Y + sign * COIL_AMPLITUDE)
        path.lineTo(b, SPRING_Y)
        path.lineTo(end, SPRING_Y)
        return path

    @staticmethod
    def _arrow_path(x: float, y: float, length: float) -> QPainterPath:
        path = QPainterPath()
        if abs(length) < 1.0:
            return path
        head = math.copysign(min(12.0, abs(length)), length)
        tip = x + length
        path.moveTo(x, y)
        path.lineTo(tip - head, y)
        path.moveTo(tip, y)
        path.lineTo(tip - head, y - 6)
        path.lineTo(tip - head, y + 6)
        path.closeSubpath()
        return path

    # -- fit ----------------------------------------------------------------
    def resizeEvent(self, event) -> None:
        super().resizeEvent(event)
        self.fitInView(SCENE_RECT, Qt.AspectRatioMode.KeepAspectRatio)

    def showEvent(self, event) -> None:
        super().showEvent(event)
        self.fitInView(SCENE_RECT, Qt.AspectRatioMode.KeepAspectRatio)
