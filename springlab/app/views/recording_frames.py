"""The frames of a recording: the animation and, if chosen, x(t) and the phase plane with the time cursor.

The animation is a view of its own, off screen, laid out for its part of the
frame, so recording never moves the window's drawing. The plots are the
window's: each is painted once, without the playback cursors, at its part of
the frame (laid out there for a moment, then given back its size, as an
image export does); every frame then copies that picture and draws the
cursor line and dots on it, which keeps a frame to a few milliseconds.

Like an image export, a frame of W × H is laid out at W/s × H/s and painted at
scale s = max(1, W/1280, H/720), so text keeps its share of the picture.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import pyqtgraph as pg
from PySide6.QtCore import QPoint, QPointF, QRect, QRectF, QSize, Qt
from PySide6.QtGui import QBrush, QColor, QFont, QImage, QPainter, QPen, QRegion, QTransform
from PySide6.QtWidgets import QApplication, QWidget

from springlab.app.drawing.theme import Theme
from springlab.app.views.animation_view import AnimationView
from springlab.app.views.playback import sample_index
from springlab.app.views.playback_cursors import DOT_SIZE, cursor_points
from springlab.app.views.seed_layer import seed_colour

if TYPE_CHECKING:
    from springlab.model.oscillator import Oscillator

__all__ = ["FrameComposer", "frame_layout", "frame_scale"]

#: Share of a frame the plots take: their height above a wide drawing, or beside a tall one its width.
PLOTS_SHARE = 0.6
TALL_DRAWING_SHARE = 0.42


def frame_scale(width: int, height: int) -> float:
    """The paint scale of a W × H frame: 1 up to 1280 × 720, then growing with the frame."""
    return max(1.0, width / 1280, height / 720)


def frame_layout(size: tuple[int, int], with_plots: bool, tall_drawing: bool) -> dict[str, QRect]:
    """Where the animation (and the plots) go in a frame of ``size``.

    A wide drawing (the spring) runs along the bottom under x(t) and the phase plane side by
    side; a tall one (the pendulum) stands on the left beside the two plots, one above the other.
    """
    width, height = size
    if not with_plots:
        return {"animation": QRect(0, 0, width, height)}
    if tall_drawing:
        left = round(width * TALL_DRAWING_SHARE)
        half = height // 2
        return {"animation": QRect(0, 0, left, height), "time": QRect(left, 0, width - left, half),
                "phase": QRect(left, half, width - left, height - half)}
    top = round(height * PLOTS_SHARE)
    half = width // 2
    return {"time": QRect(0, 0, half, top), "phase": QRect(half, 0, width - half, top),
            "animation": QRect(0, top, width, height - top)}


@dataclass
class _Backdrop:
    """A plot painted once for the film: the picture, data → pixel, and the data area in pixels."""

    image: QImage
    to_pixels: QTransform
    area: QRectF


def _capture(plot: pg.PlotWidget, size: QSize, scale: float, hidden: Iterable) -> _Backdrop:
    """``plot`` laid out at ``size``/``scale`` and painted at ``scale`` with the ``hidden`` items left out."""
    shown = [(item, item.isVisible()) for item in hidden]
    # Buttons over the plot (its own controls) are for the screen, not the film.
    overlays = [child for child in plot.findChildren(QWidget, options=Qt.FindChildOption.FindDirectChildrenOnly)
                if child is not plot.viewport() and child.isVisible()]
    old_size = plot.size()
    for item, _visible in shown:
        item.setVisible(False)
    for child in overlays:
        child.setVisible(False)
    try:
        plot.resize(QSize(max(1, round(size.width() / scale)), max(1, round(size.height() / scale))))
        QApplication.sendPostedEvents(None, 0)  # let the plot's layout settle before painting
        image = QImage(size, QImage.Format.Format_RGB32)
        image.fill(plot.backgroundBrush().color())
        painter = QPainter(image)
        try:
            painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
            painter.setRenderHint(QPainter.RenderHint.TextAntialiasing, True)
            painter.scale(scale, scale)
            QWidget.render(plot, painter, QPoint(), QRegion(QRect(0, 0, plot.width(), plot.height())),
                           QWidget.RenderFlag.DrawWindowBackground | QWidget.RenderFlag.DrawChildren)
        finally:
            painter.end()
        view_box = plot.getPlotItem().getViewBox()
        offset = plot.viewport().pos()
        scene_to_pixels = (plot.viewportTransform() * QTransform.fromTranslate(offset.x(), offset.y())
                           * QTransform.fromScale(scale, scale))
        to_pixels = view_box.childGroup.sceneTransform() * scene_to_pixels
        area = scene_to_pixels.mapRect(view_box.sceneBoundingRect())
    finally:
        if plot.size() != old_size:
            plot.resize(old_size)
        for item, visible in shown:
            item.setVisible(visible)
        for child in overlays:
            child.setVisible(True)
    return _Backdrop(image, to_pixels, area)


class FrameComposer:
    """Draws frame after frame of one trajectory at a fixed size; ``frame(t)`` is the picture at time t.

    ``plots``: the window's x(t) and phase-plane widgets, or None for the animation alone;
    ``hidden``: their items to leave out of the pictures (the live playback cursors).
    ``seed_runs`` and ``seeds`` give the phase plane a dot on every seeded trajectory.
    """

    def __init__(self, size: tuple[int, int], theme: Theme, font: QFont, oscillator: Oscillator, solution,
                 dt: float, *, plots: tuple[pg.PlotWidget, pg.PlotWidget] | None = None,
                 hidden: Iterable = (), seed_runs: dict | None = None, seeds=()) -> None:
        self.size = size
        self.theme = theme
        self.oscillator = oscillator
        self.solution = solution
        self.dt = dt
        self.seed_runs = seed_runs or {}
        self._styles = {seed.id: seed.style for seed in seeds}
        self.scale = scale = frame_scale(*size)
        animation = AnimationView(theme)
        animation.setAttribute(Qt.WidgetAttribute.WA_DontShowOnScreen, True)
        animation.setFont(font)
        animation.set_system(oscillator, solution)
        self.layout = frame_layout(size, plots is not None, animation.mode == "pendulum")
        area = self.layout["animation"]
        animation.setMinimumSize(1, 1)
        animation.resize(max(1, round(area.width() / scale)), max(1, round(area.height() / scale)))
        animation.show()
        animation.fit()
        self.animation = animation
        self.backdrops: dict[str, _Backdrop] = {}
        if plots is not None:
            hidden = list(hidden)
            for key, plot in zip(("time", "phase"), plots, strict=True):
                self.backdrops[key] = _capture(plot, self.layout[key].size(), scale, hidden)

    def close(self) -> None:
        """Free the off-screen animation."""
        self.animation.close()
        self.animation.deleteLater()

    def frame(self, t: float) -> QImage:
        """The picture at simulated time ``t`` [s]."""
        width, height = self.size
        image = QImage(width, height, QImage.Format.Format_RGB32)
        image.fill(QColor(self.theme.background))
        painter = QPainter(image)
        try:
            painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
            painter.setRenderHint(QPainter.RenderHint.TextAntialiasing, True)
            solution = self.solution
            i = sample_index(t, self.dt, len(solution.t))
            t_i = float(solution.t[i])
            self.animation.show_sample(t_i, float(solution.x[i]), float(self.oscillator.driving_force(t_i)))
            # QWidget.render under the painter's scale, as for the plots: QGraphicsView.render would
            # scale the drawing but not its labels of a fixed pixel size.
            area = self.layout["animation"]
            painter.save()
            painter.translate(area.topLeft())
            painter.scale(self.scale, self.scale)
            view = self.animation
            QWidget.render(view, painter, QPoint(), QRegion(QRect(0, 0, view.width(), view.height())),
                           QWidget.RenderFlag.DrawChildren)
            painter.restore()
            if self.backdrops:
                self._draw_plots(painter, t)
        finally:
            painter.end()
        return image

    def _draw_plots(self, painter: QPainter, t: float) -> None:
        fg = QColor(self.theme.foreground)
        line = QColor(fg)
        line.setAlpha(200)
        time_plot = self.backdrops["time"]
        corner = self.layout["time"].topLeft()
        painter.drawImage(corner, time_plot.image)
        painter.save()
        painter.translate(corner)
        painter.setClipRect(time_plot.area)
        x = time_plot.to_pixels.map(QPointF(t, 0.0)).x()
        painter.setPen(QPen(line, 2.0 * self.scale))
        painter.drawLine(QPointF(x, time_plot.area.top()), QPointF(x, time_plot.area.bottom()))
        painter.restore()

        phase = self.backdrops["phase"]
        corner = self.layout["phase"].topLeft()
        painter.drawImage(corner, phase.image)
        painter.save()
        painter.translate(corner)
        painter.setClipRect(phase.area)
        painter.setPen(QPen(fg, 2.0 * self.scale))
        radius = DOT_SIZE / 2 * self.scale
        for seed_id, x, v in reversed(cursor_points(t, self.solution, self.seed_runs, self.dt)):
            colour = self.theme.main_curve if seed_id is None else seed_colour(self.theme,
                                                                               self._styles.get(seed_id, 0))
            painter.setBrush(QBrush(QColor(colour)))
            painter.drawEllipse(phase.to_pixels.map(QPointF(x, v)), radius, radius)
        painter.restore()
