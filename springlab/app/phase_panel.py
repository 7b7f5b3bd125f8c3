"""The phase plane: the direction field of the current oscillator and trajectories.

The field is computed by ``springlab.model.direction_field`` over the visible
region and redrawn as one item of segment pairs. Segments are centred on the
grid points and have equal length on screen, whatever the axis aspect.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtGui import QColor

from springlab.model import Oscillator, Solution, direction_field

from .plot_style import RangeKeeper, apply_theme, configure_plot
from .screen_curve import ScreenCurve
from .theme import Theme

__all__ = ["PhasePlot", "field_segments"]

#: Segment length as a fraction of the smaller grid cell side on screen.
SEGMENT_FRACTION = 0.7


def field_segments(
    X: np.ndarray, Y: np.ndarray, U: np.ndarray, V: np.ndarray, pixel_size: tuple[float, float], length_px: float
) -> tuple[np.ndarray, np.ndarray]:
    """Endpoints of segments centred on (X, Y), ``length_px`` long on screen.

    ``pixel_size`` is the data size of one pixel along x and y; the unit field
    vectors are re-normalised in screen space so every segment looks the same
    length. Zero vectors give zero-length segments. Returns x and y arrays of
    endpoint pairs for ``connect="pairs"``.
    """
    px, py = pixel_size
    su, sv = U / px, V / py
    norm = np.hypot(su, sv)
    norm[norm == 0] = 1.0
    half_x = 0.5 * length_px * (su / norm) * px
    half_y = 0.5 * length_px * (sv / norm) * py
    xs = np.empty(2 * X.size)
    ys = np.empty(2 * X.size)
    xs[0::2] = (X - half_x).ravel()
    xs[1::2] = (X + half_x).ravel()
    ys[0::2] = (Y - half_y).ravel()
    ys[1::2] = (Y + half_y).ravel()
    return xs, ys


class PhasePlot(pg.PlotWidget):
    """Velocity against position, with the direction field and the main trajectory."""

    def __init__(self, theme: Theme, density: int = 25, parent=None) -> None:
        super().__init__(parent=parent)
        configure_plot(self, "phase_plot", "Position x [m]", "Velocity v [m/s]")
        self.setToolTip("Phase plane: velocity v against position x, with the direction field.")
        self.density = density
        self._oscillator: Oscillator | None = None
        self._field_time = 0.0
        self.field = pg.PlotCurveItem(connect="pairs")
        self.field.setZValue(-10)
        self.trajectory = ScreenCurve(name="trajectory")
        self.start_marker = pg.ScatterPlotItem(size=14, symbol="o")
        self.field_note = pg.TextItem(anchor=(0, 0))
        self.field_note.setZValue(20)
        for item in (self.field, self.trajectory, self.start_marker):
            self.addItem(item)
        self.field_note.setParentItem(self.getPlotItem().getViewBox())
        self.field_note.setPos(6, 4)
        self.ranges = RangeKeeper(self)
        view = self.getPlotItem().getViewBox()
        self.trajectory.attach(view)
        view.sigRangeChanged.connect(self._refresh_field)
        view.sigResized.connect(self._refresh_field)
        self.set_theme(theme)

    def set_theme(self, theme: Theme) -> None:
        apply_theme(self, theme)
        colour = QColor(theme.field)
        colour.setAlpha(theme.field_alpha)
        self.field.setPen(pg.mkPen(colour, width=1))  # width 1 strokes ~8x faster than 1.5
        self.trajectory.setPen(pg.mkPen(theme.main_curve, width=1))
        self.start_marker.setBrush(pg.mkBrush(theme.main_curve))
        self.start_marker.setPen(pg.mkPen(theme.foreground, width=1.5))
        self.field_note.setColor(theme.foreground)
        backdrop = QColor(theme.background)
        backdrop.setAlpha(210)
        self.field_note.fill = pg.mkBrush(backdrop)

    def show_solution(self, oscillator: Oscillator, solution: Solution) -> None:
        """Draw the trajectory, its start, and the field of ``oscillator`` at t = 0."""
        self._oscillator = oscillator
        self.start_marker.setData([solution.x[0]], [solution.v[0]])
        self.field_note.setText("Field at t = 0 (the driving makes it change with time)"
                                if oscillator.is_driven else "")
        x_bounds = (min(float(np.min(solution.x)), 0.0), max(float(np.max(solution.x)), 0.0))
        v_bounds = (min(float(np.min(solution.v)), 0.0), max(float(np.max(solution.v)), 0.0))
        self.ranges.fit(x_bounds, v_bounds)
        self.trajectory.set_samples(solution.x, solution.v)
        self._refresh_field()

    def view_limits(self) -> tuple[tuple[float, float], tuple[float, float]]:
        (x0, x1), (y0, y1) = self.getPlotItem().getViewBox().viewRange()
        return (x0, x1), (y0, y1)

    def _refresh_field(self, *_args) -> None:
        if self._oscillator is None:
            return
        view = self.getPlotItem().getViewBox()
        pixel = view.viewPixelSize()
        if not (pixel[0] > 0 and pixel[1] > 0):
            return
        xlim, ylim = self.view_limits()
        n = self.density
        # Grid points sit at cell centres, so no segment is cut at the border.
        dx = (xlim[1] - xlim[0]) / n
        dy = (ylim[1] - ylim[0]) / n
        X, Y, U, V = direction_field(
            self._oscillator,
            (xlim[0] + dx / 2, xlim[1] - dx / 2),
            (ylim[0] + dy / 2, ylim[1] - dy / 2),
            n,
            self._field_time,
        )
        length = SEGMENT_FRACTION * min(dx / pixel[0], dy / pixel[1])
        xs, ys = field_segments(X, Y, U, V, pixel, length)
        self.field.setData(xs, ys, connect="pairs", skipFiniteCheck=True)
