"""The playback time in the plots: a line on x(t) and a dot on every phase trajectory."""

from __future__ import annotations

import pyqtgraph as pg
from PySide6.QtGui import QBrush, QColor, QPen
from PySide6.QtWidgets import QGraphicsEllipseItem, QGraphicsItem

from springlab.app.drawing.theme import Theme
from springlab.app.views.playback import sample_index
from springlab.app.views.seed_layer import seed_colour

__all__ = ["PlaybackCursors", "cursor_points", "DOT_SIZE"]


def cursor_points(t: float, solution, seed_runs: dict, dt: float) -> list[tuple[int | None, float, float]]:
    """Where each trajectory is at time ``t``: (seed id or None for the main one, x, v).

    Sample round(t/dt) of the main trajectory, and of each seed's run from its own start;
    a seed whose run does not reach ``t`` is left out.
    """
    i = sample_index(t, dt, len(solution.t))
    points: list[tuple[int | None, float, float]] = [(None, float(solution.x[i]), float(solution.v[i]))]
    offset = round(t / dt) if dt > 0 else 0
    for seed_id, run in seed_runs.items():
        j = run.start + offset
        if 0 <= j < len(run.t):
            points.append((seed_id, float(run.x[j]), float(run.v[j])))
    return points



#: Diameter of a playback dot on the phase plane [px].
DOT_SIZE = 13.0


class _Dot(QGraphicsEllipseItem):
    """A dot of fixed pixel size at a data point: a plain Qt item, so moving it repaints
    only its own few pixels (one scatter item for all dots would repaint their whole
    bounding box, most of the plot, on every frame)."""

    def __init__(self) -> None:
        super().__init__(-DOT_SIZE / 2, -DOT_SIZE / 2, DOT_SIZE, DOT_SIZE)
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIgnoresTransformations)
        self.setZValue(30)


class PlaybackCursors:
    """The playback time in the plots: a line on x(t) and a dot on every phase trajectory.

    Own items, beside the plots' field-time cursor and dots, so the two times
    never fight. ``points`` holds what the dots show: (seed id or None, x, v),
    and ``dots`` the dot items in the same order (the first is the main trajectory's).
    """

    def __init__(self, time_plot: pg.PlotWidget, phase_plot: pg.PlotWidget, theme: Theme) -> None:
        self.line = pg.InfiniteLine(angle=90, movable=False)
        self.line.setZValue(30)
        time_plot.addItem(self.line)
        self._phase_plot = phase_plot
        self.dots: list[_Dot] = []
        self.theme = theme
        self.points: list[tuple[int | None, float, float]] = []
        self._styles: dict[int, int] = {}  # the seeds' styles the dots were coloured for
        self.visible = True
        self.set_theme(theme)

    @property
    def items(self) -> set:
        """Every item this object puts in the plots."""
        return {self.line, *self.dots}

    def set_theme(self, theme: Theme) -> None:
        self.theme = theme
        colour = pg.mkColor(theme.foreground)
        colour.setAlpha(200)
        self.line.setPen(pg.mkPen(colour, width=2))
        pen = QPen(QColor(theme.foreground), 2.0)
        pen.setCosmetic(True)
        self._pen = pen
        self._colours: list[str | None] = [None] * len(self.dots)  # restyle on the next frame
        for dot in self.dots:
            dot.setPen(pen)

    def set_visible(self, visible: bool) -> None:
        self.visible = visible
        self.line.setVisible(visible)
        for dot in self.dots:
            dot.setVisible(visible and dot.data(0) is not None)

    def _dot(self, k: int) -> _Dot:
        while len(self.dots) <= k:
            dot = _Dot()
            dot.setPen(self._pen)
            self._phase_plot.addItem(dot)
            self.dots.append(dot)
            self._colours.append(None)
        return self.dots[k]

    def show(self, t: float, solution, seed_runs: dict, seeds, dt: float) -> None:
        """Put the cursors at time ``t``: sample round(t/dt) of each trajectory."""
        if solution is None or not self.visible:
            return
        self.line.setValue(t)
        points = cursor_points(t, solution, seed_runs, dt)
        styles = {seed.id: seed.style for seed in seeds}
        if points == self.points and styles == self._styles and all(self._colours[:len(points)]):
            return  # the dots are where they are (a parameter change at the same time and start)
        self.points, self._styles = points, styles
        for k, (seed_id, x, v) in enumerate(points):
            dot = self._dot(k)
            colour = self.theme.main_curve if seed_id is None else seed_colour(self.theme, styles.get(seed_id, 0))
            name = QColor(colour).name()
            if self._colours[k] != name:
                self._colours[k] = name
                dot.setBrush(QBrush(QColor(colour)))
            dot.setData(0, seed_id if seed_id is not None else -1)
            dot.setPos(x, v)
            dot.setVisible(True)
        for dot in self.dots[len(points):]:
            dot.setData(0, None)
            dot.setVisible(False)
