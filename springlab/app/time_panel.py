"""The x(t) panel: position against time for the main trajectory."""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg

from springlab.model import Solution

from .plot_style import RangeKeeper, apply_theme, configure_plot
from .screen_curve import ScreenCurve
from .theme import Theme

__all__ = ["TimePlot"]


class TimePlot(pg.PlotWidget):
    """x(t) of the main trajectory, drawn in the main curve colour."""

    def __init__(self, theme: Theme, parent=None) -> None:
        super().__init__(parent=parent)
        configure_plot(self, "time_plot", "Time t [s]", "Position x [m]")
        self.setToolTip("Position x(t). Drag to pan, wheel to zoom; View ▸ Reset view restores.")
        self.curve = ScreenCurve(name="x(t)")
        self.addItem(self.curve)
        self.curve.attach(self.getPlotItem().getViewBox())
        self.ranges = RangeKeeper(self)
        self.set_theme(theme)

    def set_theme(self, theme: Theme) -> None:
        apply_theme(self, theme)
        self.curve.setPen(pg.mkPen(theme.main_curve, width=1))

    def show_solution(self, solution: Solution) -> None:
        """Draw x(t); the solution's arrays are finite by the model's contract."""
        self.ranges.fit((float(solution.t[0]), float(solution.t[-1])),
                        (float(np.min(solution.x)), float(np.max(solution.x))), exact_x=True)
        self.curve.set_samples(solution.t, solution.x)
