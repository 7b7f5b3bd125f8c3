"""What the user does with the animation: drag the mass to set x₀ (Shift: v₀), and the fit to the view.

A mixin of ``AnimationView``: the drag writes the initial value through the
window's state, rounded to the parameter's step, and shows it in the corner
while the drawing holds the initial state.
"""

from __future__ import annotations

import math

from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QFontMetricsF

from springlab.app.state.specs import SPECS
from springlab.app.views.pendulum_drawing import PENDULUM_RECT, ROD, PendulumDrawing, arrow_path, format_angle
from springlab.app.views.spring_geometry import LABEL_MARGIN, REACH, SCENE_RECT, X_EQUILIBRIUM

__all__ = ["MassDrag"]


class MassDrag:
    """Dragging the mass and fitting the drawing, for an ``AnimationView``."""

    def mass_at(self, point: QPointF, slack: float = 6.0) -> bool:
        """Whether scene ``point`` is on the mass (the block or the bob)."""
        if self.mode == "pendulum":
            return self.pendulum.hits_bob(point, slack)
        return self.block.sceneBoundingRect().adjusted(-slack, -slack, slack, slack).contains(point)

    def position_at(self, point: QPointF) -> float:
        """The x₀ a drop at scene ``point`` means: metres on the drawn scale, or the pendulum's angle."""
        if self.mode == "pendulum":
            value = PendulumDrawing.angle_at(point)
        else:
            offset = min(max(point.x() - X_EQUILIBRIUM, -1.05 * REACH), 1.05 * REACH)
            value = offset / REACH * self.metres_per_reach
        return _on_grid("x0", value)

    def velocity_at(self, point: QPointF) -> float:
        """The v₀ a Shift+drag to scene ``point`` means: the drag along the path, on the velocity scale.

        A drag of the drawing's reach (the metre scale's length, or the pendulum's rod) is the
        trajectory's largest speed, rounded up to a round number.
        """
        if self.mode == "pendulum":
            along, reach = self.pendulum.tangential_offset(point), ROD
        else:
            along, reach = point.x() - self.block.pos().x(), REACH
        along = min(max(along, -1.5 * reach), 1.5 * reach)
        return _on_grid("v0", along / reach * self.velocity_per_reach)

    def mousePressEvent(self, event) -> None:
        point = self.mapToScene(event.position().toPoint())
        if (self.state is None or event.button() != Qt.MouseButton.LeftButton or self.oscillator is None
                or not self.mass_at(point)):
            super().mousePressEvent(event)
            return
        shift = bool(event.modifiers() & Qt.KeyboardModifier.ShiftModifier)
        self._drag = _Drag("v0" if shift else "x0", self.x)
        self.grabbed.emit()
        self.viewport().setCursor(Qt.CursorShape.ClosedHandCursor)
        self._drag_to(point)
        event.accept()

    def mouseMoveEvent(self, event) -> None:
        point = self.mapToScene(event.position().toPoint())
        if self._drag is not None:
            self._drag_to(point)
            event.accept()
            return
        if self.state is not None:
            hover = self.oscillator is not None and self.mass_at(point)
            self.viewport().setCursor(Qt.CursorShape.OpenHandCursor if hover else Qt.CursorShape.ArrowCursor)
        super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event) -> None:
        if self._drag is None:
            super().mouseReleaseEvent(event)
            return
        self._drag_to(self.mapToScene(event.position().toPoint()))
        self.end_drag()
        event.accept()

    def end_drag(self) -> None:
        """Finish a drag: hide its arrow and let the scales follow the trajectory again."""
        if self._drag is None:
            return
        self._drag = None
        self.drag_arrow.setVisible(False)
        self.drag_label.setVisible(False)
        self.viewport().setCursor(Qt.CursorShape.OpenHandCursor)
        self._set_scales()
        self.show_sample(self.t, self.x, self.force)

    def _drag_to(self, point: QPointF) -> None:
        drag = self._drag
        if drag is None or self.state is None:
            return
        if drag.field == "x0":
            x0 = self.position_at(point)
            drag.position = x0
            start_force = float(self.oscillator.driving_force(0.0)) if self.oscillator is not None else 0.0
            self.show_sample(0.0, x0, start_force)
            self._show_drag_label(f"x₀ = {x0:.2f} rad" if self.mode == "pendulum" else f"x₀ = {x0:.2f} m")
            self.state.update(x0=x0)
            return
        v0 = self.velocity_at(point)
        unit = "rad/s" if self.mode == "pendulum" else "m/s"
        reach = ROD if self.mode == "pendulum" else REACH
        length = v0 / self.velocity_per_reach * reach if self.velocity_per_reach > 0 else 0.0
        if self.mode == "pendulum":
            start, direction = self.pendulum.bob_centre, self.pendulum.tangent()
        else:
            face = self.block.pos().x() + math.copysign(self.side / 2, v0)  # from the face it pushes
            start, direction = QPointF(face, -self.side / 2), QPointF(1.0, 0.0)
        self.drag_arrow.setPath(arrow_path(start, direction, length))
        self.drag_arrow.setVisible(True)
        self._show_drag_label(f"v₀ = {v0:.2f} {unit}")
        self.state.update(v0=v0)

    def _show_drag_label(self, text: str) -> None:
        """The value being set, in the corner: under the pendulum's readouts, or beside the time above the spring."""
        metrics = QFontMetricsF(self.time_label.font())
        pixel = 1.0 / max(self.transform().m11(), 1e-9)
        if self.mode == "pendulum":
            offset = QPointF(0.0, (1 + len(self.pendulum.readouts)) * metrics.height() * pixel)
        else:
            offset = QPointF((self.time_label.boundingRect().width() + 2 * metrics.height()) * pixel, 0.0)
        self.drag_label.setText(text.replace("-", "−"))
        self.drag_label.setPos(self.time_label.pos() + offset)
        self.drag_label.setVisible(True)

    # -- fit ----------------------------------------------------------------
    def fit(self) -> None:
        """Fit the drawing to the view, keeping its proportions.

        The pendulum's readouts (time, angle, law) are text of a fixed pixel size: they get a band
        of their own beside the circle in a wide view, or above it in a tall one, whichever leaves
        the circle larger, and stand in the view's top left corner.
        """
        if self.mode == "spring":
            self.fitInView(SCENE_RECT, Qt.AspectRatioMode.KeepAspectRatio)
            return
        labels = [self.time_label, *self.pendulum.readouts]
        metrics = QFontMetricsF(self.time_label.font())
        line = metrics.height()
        widest = max([metrics.horizontalAdvance(format_angle(-12.34))]
                     + [label.boundingRect().width() for label in labels])
        band_width = widest + 2 * LABEL_MARGIN
        band_height = line * (len(labels) + 1) + 2 * LABEL_MARGIN  # and a line for a drag's value
        viewport = self.viewport()
        width, height = max(viewport.width(), 1), max(viewport.height(), 1)
        wide, high = PENDULUM_RECT.width(), PENDULUM_RECT.height()
        beside = min((width - band_width) / wide, height / high)
        above = min(width / wide, (height - band_height) / high)
        scale = max(beside, above, 1e-3)
        rect = QRectF(PENDULUM_RECT)
        if beside >= above:
            rect.setLeft(rect.left() - band_width / scale)
        else:
            rect.setTop(rect.top() - band_height / scale)
        self.scene().setSceneRect(rect)
        self.fitInView(rect, Qt.AspectRatioMode.KeepAspectRatio)
        corner = self.mapToScene(0, 0)
        pixel = 1.0 / max(self.transform().m11(), 1e-9)
        y = corner.y() + LABEL_MARGIN * pixel
        for label in labels:
            label.setPos(corner.x() + LABEL_MARGIN * pixel, y)
            y += line * pixel

    def resizeEvent(self, event) -> None:
        super().resizeEvent(event)
        self.fit()

    def showEvent(self, event) -> None:
        super().showEvent(event)
        self.fit()


class _Drag:
    """A drag of the mass in progress: which initial value it sets (``x0`` or ``v0``), and the x₀ shown."""

    __slots__ = ("field", "position")

    def __init__(self, field: str, position: float) -> None:
        self.field, self.position = field, position


def _on_grid(name: str, value: float) -> float:
    """``value`` rounded to the spin box's step of ``name`` and kept within its limits."""
    spec = SPECS[name]
    low, high = spec.limits
    if not math.isfinite(value):
        return 0.0
    return round(round(min(max(value, low), high) / spec.step) * spec.step, spec.decimals)
