"""Many polylines in one plot item, each with its own pen, thinned to the screen and painted together.

Twenty seeded trajectories drawn as twenty ``PlotCurveItem`` s pay per item on
every parameter change: pyqtgraph's data update with its checks and signals,
the bounds, and in the scene one paint call each with its own clip, transform
and painter state. A ``CurveBundle`` holds one ``QPainterPath`` per line and
pays the item's costs once; in a window with 20 seeds that took a fifth off
the frame. Each line is thinned as a ``ScreenCurve`` is (``screen_indices``)
and drawn with the same strokes, so the pixels are those of one curve per line.
The pens are cosmetic (pyqtgraph's ``mkPen``): their widths are in pixels.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Mapping
from dataclasses import dataclass, field

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QPainter, QPainterPath, QPen

from springlab.app.drawing.bounded_curve import finite_extent
from springlab.app.drawing.screen_curve import BOLD_OFFSETS, MAX_POINTS, screen_indices
from springlab.app.drawing.view_scale import same_scale, scale_watch

__all__ = ["Polyline", "CurveBundle", "HOVER_PX"]

#: How near the pointer (screen pixels) must come to a line for its tooltip.
HOVER_PX = 5.0


@dataclass(eq=False)
class Polyline:
    """One line of a bundle: all its samples, its pen and tooltip, and what it draws at the current scale."""

    x: np.ndarray
    y: np.ndarray
    pen: QPen
    tip: str = ""
    #: Indices of the samples drawn at the scale the line was last thinned at.
    drawn: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.int64))
    path: QPainterPath | None = None
    #: (x min, x max, y min, y max) of the drawn samples, ``()`` when none is finite.
    extent: tuple[float, ...] = ()
    #: (pixel size, most points) the line was thinned at; None until it is.
    scale: tuple | None = None

    @property
    def samples(self) -> tuple[np.ndarray, np.ndarray]:
        return self.x, self.y


class CurveBundle(pg.GraphicsObject):
    """The ``lines`` of a plot in one item; ``bold`` draws each as three shifted one-pixel passes.

    ``set_lines`` replaces them: a line given again at the same scale keeps
    its path. The lines are thinned again when the attached view pans, zooms
    or resizes. ``max_points`` caps each line's samples on screen (not over an
    ``increasing`` x axis, which draws per pixel column).
    """

    def __init__(self, *, min_px: float = 1.5, increasing: bool = False, bold: bool = False,
                 max_points: int = MAX_POINTS, antialias: bool = True) -> None:
        super().__init__()
        self.min_px = min_px
        self.increasing = increasing
        self.max_points = max_points
        self.lines: dict[Hashable, Polyline] = {}
        self._bold = bold
        self._view: pg.ViewBox | None = None
        self._pixel = (0.0, 0.0)
        self._extent: tuple[float, ...] = ()
        self._rect: QRectF | None = None
        self._antialias = antialias
        self.setVisible(False)  # nothing to draw yet; a visible empty item still costs a paint

    @property
    def bold(self) -> bool:
        return self._bold

    @bold.setter
    def bold(self, bold: bool) -> None:
        if bold != self._bold:
            self._bold = bold
            self._geometry_changed()

    def attach(self, view: pg.ViewBox) -> None:
        """Thin again whenever ``view`` changes scale (``scale_watch``)."""
        self._view = view
        scale_watch(view).connect(self.refresh)

    def set_lines(self, lines: Mapping[Hashable, Polyline]) -> None:
        """Draw ``lines`` (painted in their order) instead of the lines before."""
        if not lines and not self.lines:
            return  # most plots have no seeds: every change would pay a geometry change for nothing
        self.lines = dict(lines)
        self._layout(replaced=True)

    def restyled(self) -> None:
        """Repaint after the lines' pens were replaced."""
        self._geometry_changed()

    def refresh(self) -> None:
        """Thin the lines again where the view's scale is not the one they were thinned at."""
        if self.lines:
            self._layout(replaced=False)

    def _layout(self, replaced: bool) -> None:
        pixel = self._view.viewPixelSize() if self._view is not None else (0.0, 0.0)
        low_x = low_y = math.inf
        high_x = high_y = -math.inf
        thinned = False
        for line in self.lines.values():
            scale = line.scale
            if scale is None or scale[1] != self.max_points or not same_scale(pixel, scale[0]):
                _thin(line, pixel, self.min_px, self.increasing, self.max_points)
                line.scale = (pixel, self.max_points)
                thinned = True
            if line.extent:
                x0, x1, y0, y1 = line.extent
                low_x, high_x, low_y, high_y = min(low_x, x0), max(high_x, x1), min(low_y, y0), max(high_y, y1)
        if not (replaced or thinned):
            return  # a pan: the same paths, and the bounds in data units stay
        self._pixel = pixel
        self._extent = (low_x, high_x, low_y, high_y) if low_x <= high_x else ()
        if self.isVisible() != bool(self.lines):
            self.setVisible(bool(self.lines))  # through pyqtgraph's itemChange: not free
        self._geometry_changed()
        self.informViewBoundsChanged()

    def _geometry_changed(self) -> None:
        self.prepareGeometryChange()
        self._rect = None
        self.update()

    def viewTransformChanged(self) -> None:
        self._geometry_changed()  # the padding is in pixels

    def boundingRect(self) -> QRectF:
        if self._rect is None:
            self._rect = self._padded_extent()
        return self._rect

    def _padded_extent(self) -> QRectF:
        if not self._extent:
            return QRectF()
        px, py = self._view.viewPixelSize() if self._view is not None else self._pixel
        widest = max((max(line.pen.widthF(), 1.0) for line in self.lines.values()), default=1.0)
        pad = widest * 0.7072 + (1.0 if self._bold else 0.0)  # pyqtgraph's pen padding, and the bold passes
        x0, x1, y0, y1 = self._extent
        rect = QRectF(x0 - pad * px, y0 - pad * py, x1 - x0 + 2 * pad * px, y1 - y0 + 2 * pad * py)
        return rect if all(map(math.isfinite, (rect.left(), rect.top(), rect.width(), rect.height()))) else QRectF()

    def paint(self, painter: QPainter, option, widget=None) -> None:
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, self._antialias)
        painter.setBrush(Qt.BrushStyle.NoBrush)
        px, py = self._pixel
        offsets = BOLD_OFFSETS if self._bold else BOLD_OFFSETS[:1]
        for line in self.lines.values():
            path = line.path
            if path is None:
                continue
            painter.setPen(line.pen)
            for dx, dy in offsets:  # a line's passes one after another, as a bold ScreenCurve paints them
                painter.translate(dx * px, dy * py)
                painter.drawPath(path)
                painter.translate(-dx * px, -dy * py)

    def hoverEvent(self, event) -> None:
        """Show the tooltip of the line under the pointer (pyqtgraph sends hover events to every item there)."""
        key = None if event.isExit() else self.line_at(event.pos())
        tip = self.lines[key].tip if key is not None else ""
        if tip != self.toolTip():
            self.setToolTip(tip)

    def line_at(self, pos: QPointF, radius_px: float = HOVER_PX) -> Hashable | None:
        """The key of the line nearest ``pos`` (item coordinates) within ``radius_px`` screen pixels, or None.

        Of lines as near, the later one: it is painted on top.
        """
        px, py = self._pixel
        if not (px > 0 and py > 0):
            return None
        x, y = pos.x(), pos.y()
        rx, ry = radius_px * px, radius_px * py
        found, nearest = None, radius_px
        for key, line in self.lines.items():
            if not line.extent or line.path is None:
                continue
            x0, x1, y0, y1 = line.extent
            if not (x0 - rx <= x <= x1 + rx and y0 - ry <= y <= y1 + ry):
                continue
            distance = _distance_px(line.x[line.drawn], line.y[line.drawn], x, y, px, py)
            if distance <= nearest:
                found, nearest = key, distance
        return found


def _thin(line: Polyline, pixel: tuple[float, float], min_px: float, increasing: bool, max_points: int) -> None:
    line.drawn = screen_indices(line.x, line.y, pixel, min_px, increasing, max_points)
    x, y = line.x[line.drawn], line.y[line.drawn]
    line.extent = finite_extent(x, y)
    line.path = pg.arrayToQPath(x, y, connect="finite") if len(x) > 1 and line.extent else None


def _distance_px(xs: np.ndarray, ys: np.ndarray, x: float, y: float, px: float, py: float) -> float:
    """Screen distance in pixels from (x, y) to the polyline through (xs, ys); inf if it has no finite segment."""
    sx, sy = (xs - x) / px, (ys - y) / py  # the pointer at the origin
    if len(sx) < 2:
        return math.inf
    ax, ay, dx, dy = sx[:-1], sy[:-1], np.diff(sx), np.diff(sy)
    with np.errstate(all="ignore"):
        length2 = dx * dx + dy * dy
        t = np.clip(-(ax * dx + ay * dy) / np.where(length2 > 0, length2, 1.0), 0.0, 1.0)
        cx, cy = ax + t * dx, ay + t * dy
        squared = cx * cx + cy * cy
    squared = squared[np.isfinite(squared)]
    return math.sqrt(float(squared.min())) if len(squared) else math.inf
