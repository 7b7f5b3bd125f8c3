"""The spring-mass-damper drawn as students picture it, moving with the trajectory.

A wall, a zig-zag spring of a fixed number of coils that stretches and
compresses with x, a dashpot whose size follows b (hidden when b = 0), the
mass as a block whose side grows as m^(1/3) (its volume as m), the driving
force F(t) as an arrow, and the equilibrium x = 0 with a metre scale. Painted
by Qt's own QGraphicsScene with cosmetic pens and labels that ignore the view
transform, so it stays crisp at any size; frames only move items.

When the spring law is a pendulum's (``k*sin(x)``, see ``is_pendulum``) the
same view draws a pendulum instead, x being its angle in radians
(``pendulum_drawing``). Given the window's ``SimulationState``, the mass can
be dragged: the drag sets x₀ (Shift+drag: v₀) through the state, and
``grabbed`` asks the owner to stop playback and go to t = 0 so the drawing
shows the initial state being set.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from PySide6.QtCore import QRectF, Qt, Signal
from PySide6.QtGui import QBrush, QColor, QFont, QPainter, QPainterPath, QPen
from PySide6.QtWidgets import (
    QGraphicsItemGroup,
    QGraphicsPathItem,
    QGraphicsRectItem,
    QGraphicsScene,
    QGraphicsView,
    QWidget,
)

from springlab.app.drawing.auto_range import nice_ceiling
from springlab.app.drawing.theme import Theme
from springlab.app.state.simulation import SimulationState
from springlab.app.views.mass_drag import MassDrag, _Drag
from springlab.app.views.pendulum_drawing import (
    PENDULUM_RECT,
    PendulumDrawing,
    is_pendulum,
)
from springlab.app.views.scene_items import Label as _Label
from springlab.app.views.scene_items import cosmetic_pen as _pen
from springlab.app.views.spring_geometry import (
    ARROW_MAX,
    BLOCK_SIDE_LIMITS,
    COILS,
    DRAG_TIP,
    REACH,
    SCENE_RECT,
    TOOLTIPS,
    WALL_HEIGHT,
    WALL_WIDTH,
    WALL_X,
    X_EQUILIBRIUM,
    YOKE,
    block_side,
    damper_paths,
    force_arrow_path,
    format_metres,
    spring_path,
)

if TYPE_CHECKING:
    from springlab.model.oscillator import Oscillator

__all__ = ["AnimationView", "block_side", "is_pendulum", "BLOCK_SIDE_LIMITS", "COILS", "REACH", "WALL_X",
           "X_EQUILIBRIUM"]

class AnimationView(MassDrag, QGraphicsView):
    """The moving system. ``set_system`` on a new trajectory, ``show_sample`` on every frame.

    ``state``: where a drag of the mass writes x₀ or v₀; without it the mass cannot be dragged.
    """

    grabbed = Signal()

    def __init__(self, theme: Theme, state: SimulationState | None = None, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("animation_view")
        self.state = state
        self.setToolTip(TOOLTIPS["spring"] + (DRAG_TIP if state is not None else ""))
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
        self._sized_for: float | None = None  # the m the block is drawn for
        self._damper_drawn_for: tuple[float, float] | None = None  # the dashpot's (height, block side)
        self._damper_pens: tuple | None = None  # the dashpot's pen colour and style
        self._damper_fluid: tuple[int, int] | None = None  # and its fluid's colour and alpha
        self._fluid_brushes: dict[tuple[int, int], QBrush] = {}  # by colour and alpha: at most 111 per colour
        self.metres_per_reach = 1.0
        self.force_scale = 0.0
        self._force_top: tuple[tuple, float] | None = None  # (what the driving and the run were, largest |F|)
        self.velocity_per_reach = 1.0
        self.t = 0.0
        self.x = 0.0
        self.force = 0.0
        self._drawn_sample: tuple | None = None  # what show_sample last drew the spring drawing for
        self.mode = "spring"
        self._ranges = (0.0, 0.0)  # the last trajectory's largest |x| and |v|, for the scales after a drag
        self._drag: _Drag | None = None
        self.setMouseTracking(state is not None)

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
        self.pendulum = PendulumDrawing(scene)
        self.spring_items = [self.wall, self.floor, self.equilibrium, self.ruler, self.fluid, self.cylinder,
                             self.spring, self.block, self.arrow, self.force_label, self.zero_label,
                             *self.tick_labels]
        self.drag_arrow = QGraphicsPathItem()
        self.drag_arrow.setZValue(40)
        self.drag_arrow.setVisible(False)
        self.drag_label = _Label("", anchor=(0.0, 0.0))
        self.drag_label.setZValue(41)
        self.drag_label.setVisible(False)
        scene.addItem(self.drag_arrow)
        scene.addItem(self.drag_label)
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
        self.pendulum.set_theme(theme)
        drag = QColor(theme.seed_colours[2])
        self.drag_arrow.setPen(_pen(drag, 3))
        self.drag_arrow.setBrush(QBrush(drag))
        self.drag_label.setBrush(QBrush(fg))

    def setFont(self, font: QFont) -> None:
        super().setFont(font)
        for label in (self.mass_label, self.force_label, self.zero_label, self.time_label, self.drag_label,
                      *self.tick_labels):
            label.setFont(font)
        self.pendulum.setFont(font)
        self.fit()

    def _style_damper(self) -> None:
        osc = self.oscillator
        b = osc.b if osc is not None else 0.0
        style = Qt.PenStyle.DashLine if b < 0 else Qt.PenStyle.SolidLine
        pens = (self._damper_colour.rgba(), style)
        if pens != self._damper_pens:  # the colour or the sign of b: most changes of b keep both
            self._damper_pens = pens
            self.cylinder.setPen(_pen(self._damper_colour, 2, style))
            self.piston.setPen(_pen(self._damper_colour, 2.5, style))
            self.fluid.setPen(QPen(Qt.PenStyle.NoPen))
        key = (pens[0], int(50 + 110 * min(abs(b) / 3.0, 1.0)))  # a more viscous fluid for a larger |b|
        if key != self._damper_fluid:
            self._damper_fluid = key
            brush = self._fluid_brushes.get(key)
            if brush is None:  # a drag of b goes back and forth over the same few alphas
                fluid = QColor(self._damper_colour)
                fluid.setAlpha(key[1])
                brush = self._fluid_brushes[key] = QBrush(fluid)
            self.fluid.setBrush(brush)

    # -- data in ----------------------------------------------------------
    def set_system(self, osc: Oscillator, solution) -> None:
        """Size the drawing for ``osc`` and the range of ``solution`` (a new trajectory).

        While the mass is being dragged the scales stay as they were, so the mass stays under the pointer;
        they follow the new trajectory when the drag ends.
        """
        self.oscillator = osc
        self._set_mode("pendulum" if is_pendulum(osc) else "spring")
        x_low, x_high, v_low, v_high = solution.extent
        self._ranges = (max(-x_low, x_high, 0.0), max(-v_low, v_high, 0.0))
        if self._drag is None:
            self._set_scales()
        top = self._largest_force(osc, solution.t) if osc.is_driven else 0.0
        self.force_scale = ARROW_MAX / top if top > 0 else 0.0
        if self.mode == "pendulum":  # the hidden drawing is sized when it is shown (``_set_mode`` calls here first)
            self.pendulum.set_system(osc, top)
            self.pendulum.set_visible(True)
            self.fit()  # the readouts may have changed
        if self._sized_for != osc.m:  # the block and its label follow m alone
            self._sized_for = osc.m
            self.side = side = block_side(osc.m)
            self.body.setRect(QRectF(-side / 2, -side, side, side))
            self.body.setToolTip(f"The mass m = {osc.m:g} kg (the block's volume grows with m)")
            self.yoke.setRect(QRectF(-side / 2 - 4, YOKE[0], 8, YOKE[1] - YOKE[0]))
            self.yoke.setVisible(side < -YOKE[0] + 2)  # only where the block is shorter than the plate
            self.yoke.setToolTip("A rigid plate on the mass that the spring and the dashpot hold")
            self._place_mass_label()
        self._draw_damper(osc.b, self.side)
        self.arrow.setVisible(self.force_scale > 0 and self.mode == "spring")
        self.force_label.setVisible(self.force_scale > 0 and self.mode == "spring")

    def _largest_force(self, osc: Oscillator, t: np.ndarray) -> float:
        """The largest |F| at the run's samples: the arrow's scale, kept while the driving and the run's
        times stay (the lesson's A·sin(ω·t) reads neither m, k nor b; a formula law may)."""
        parameters = (osc.A, osc.omega) if osc.has_default_laws else (osc.m, osc.k, osc.b, osc.A, osc.omega)
        key = (osc.forcing, parameters, osc.constants, len(t), float(t[0]) if len(t) else 0.0,
               float(t[-1]) if len(t) else 0.0)
        if self._force_top is None or self._force_top[0] != key:
            with np.errstate(all="ignore"):
                forces = np.abs(np.broadcast_to(osc.driving_force(np.asarray(t)), np.shape(t)))
            self._force_top = (key, float(np.max(forces[np.isfinite(forces)], initial=0.0)))
        return self._force_top[1]

    def _set_scales(self) -> None:
        """The metre (or radian) scale and the velocity scale of a drag, from the last trajectory."""
        largest_x, largest_v = self._ranges
        metres = nice_ceiling(largest_x)
        self.velocity_per_reach = nice_ceiling(largest_v)
        if metres != self.metres_per_reach or not self.tick_labels[0].text():
            self.metres_per_reach = metres
            for label, k in zip(self.tick_labels, (-1, 1), strict=True):
                label.setText(format_metres(k * metres))

    def _set_mode(self, mode: str) -> None:
        """Show the spring drawing or the pendulum, and fit the view to the one shown."""
        if mode == self.mode:
            return
        self.mode = mode
        for item in self.spring_items:
            item.setVisible(mode == "spring")
        self.pendulum.set_visible(mode == "pendulum")
        self.scene().setSceneRect(self.drawing_rect)
        self.time_label.setPos(SCENE_RECT.left() + 8, SCENE_RECT.top() + 6)
        tip = TOOLTIPS[mode] + (DRAG_TIP if self.state is not None else "")
        self.setToolTip(tip)
        self.fit()

    @property
    def drawing_rect(self) -> QRectF:
        """The part of the scene the current drawing takes."""
        return PENDULUM_RECT if self.mode == "pendulum" else SCENE_RECT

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
        visible = b != 0 and self.mode == "spring"
        for item in (self.cylinder, self.fluid, self.piston):
            item.setVisible(visible)
        if not visible:
            return
        self.cylinder.setToolTip(f"The dashpot, b = {b:g} N·s/m" + (" (negative: it pushes energy in)" if b < 0
                                                                    else ""))
        self._style_damper()
        height = 8.0 + 14.0 * math.sqrt(min(abs(b) / 3.0, 1.0))
        if self._damper_drawn_for == (height, side):
            return
        self._damper_drawn_for = (height, side)
        cylinder, fluid, piston = damper_paths(height, side)
        self.cylinder.setPath(cylinder)
        self.fluid.setRect(fluid)
        self.piston.setPath(piston)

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
        """The position [m] the block is drawn at (the pendulum's angle [rad]), read back from the scene."""
        if self.mode == "pendulum":
            centre = self.pendulum.bob.pos()
            return math.atan2(centre.x(), centre.y())
        return (self.block.pos().x() - X_EQUILIBRIUM) / REACH * self.metres_per_reach

    def show_sample(self, t: float, x: float, force: float) -> None:
        """Draw the system at time ``t`` with the mass at ``x`` [m] and driving force ``force`` [N]."""
        self.t, self.x, self.force = t, x, force
        if self.mode == "pendulum":
            self._drawn_sample = None
            self.time_label.setText(f"t = {t:.2f} s")
            self.pendulum.show(x, force)
            return
        # A parameter change at the same time and place (b, mostly) redraws nothing here.
        drawn = (t, x, force, self.side, self.metres_per_reach, self.force_scale, self.yoke.isVisible())
        if drawn == self._drawn_sample:
            return
        self._drawn_sample = drawn
        self.time_label.setText(f"t = {t:.2f} s")
        centre = self.scene_x(x)
        self.block.setPos(centre, 0.0)
        self.spring.setPath(spring_path(WALL_X, centre - self.side / 2))
        if self.force_scale > 0:
            top = self._top() - (0.0 if self.side >= 56 else 20.0)  # above the mass label of a small block
            self.arrow.setPath(force_arrow_path(centre, top - 14.0, force * self.force_scale))
            self.force_label.setText(f"F = {force:.2f} N".replace("-", "−"))
            self.force_label.setPos(centre, top - 22.0)
