"""A recorded measurement drawn over x(t) and in the phase plane, and the fit drawn through it.

The points are the recording lined up with the model's run
(``compute.measured_motion``), in the theme's measurement colour, which no
seed uses; the fitted motion is a dashed line of the same colour over x(t)
until Apply makes it the model's own. An accelerometer's recording has no x
to draw: the layer then draws nothing (the Fit panel says so).
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt

from springlab.app.compute.measured_motion import MeasuredPoints
from springlab.app.drawing.bounded_curve import BoundedCurve
from springlab.app.drawing.scatter import Scatter
from springlab.app.drawing.theme import Theme

__all__ = ["MeasurementLayer", "POINT_SIZE"]

#: Diameter of a measured point [px at zoom 1].
POINT_SIZE = 4


class MeasurementLayer:
    """The measurement's points on x(t) and the phase plane, and the fitted curve on x(t)."""

    def __init__(self, time_plot: pg.PlotWidget, phase_plot: pg.PlotWidget, theme: Theme) -> None:
        self.time_points = Scatter(size=POINT_SIZE, pen=None)
        self.time_points.setObjectName("measurement_time_points")
        self.phase_points = Scatter(size=POINT_SIZE, pen=None)
        self.phase_points.setObjectName("measurement_phase_points")
        self.fit_curve = BoundedCurve()
        self.fit_curve.setObjectName("measurement_fit_curve")
        for item in (self.time_points, self.phase_points, self.fit_curve):
            item.setZValue(5)  # under the model's curve, which a good fit threads through them
            item.setVisible(False)
        self.fit_curve.setZValue(6)  # the fit over its points
        time_plot.addItem(self.time_points)
        time_plot.addItem(self.fit_curve)
        phase_plot.addItem(self.phase_points)
        self.points: MeasuredPoints | None = None
        self.set_theme(theme)

    def set_theme(self, theme: Theme) -> None:
        brush = pg.mkBrush(theme.measurement)
        self.time_points.setBrush(brush)
        self.phase_points.setBrush(brush)
        self.fit_curve.setPen(pg.mkPen(theme.measurement, width=1.5, style=Qt.PenStyle.DashLine))

    def show(self, points: MeasuredPoints | None) -> None:
        """Draw ``points`` (``None``: no measurement, or an accelerometer's, with no x to draw)."""
        self.points = points
        for item in (self.time_points, self.phase_points):
            item.setVisible(points is not None)
        if points is None:
            self.show_fit(None)
            return
        self.time_points.setData(points.t, points.x)
        self.phase_points.setData(points.x, points.v)

    def show_fit(self, curve: tuple[np.ndarray, np.ndarray] | None) -> None:
        """The fitted motion (t, x) in the run's coordinates over x(t), or none."""
        self.fit_curve.setVisible(curve is not None)
        if curve is not None:
            self.fit_curve.setData(*curve)
