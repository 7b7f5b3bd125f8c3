"""The residuals of a fit in a strip under x(t), on x(t)'s own time axis.

The strip is a second plot in the time plot's view, below its plot and
linked to its time axis, so a pattern in the residuals (a law the model
lacks) sits right under the stretch of motion that made it, at every pan
and zoom. It takes a quarter of the height while a fit is shown and leaves
the view as it was when there is none. The time plot becomes a layout of
the two the first time a fit is shown; its own plot item stays the same.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg

from springlab.app.drawing.scatter import Scatter
from springlab.app.drawing.theme import Theme

__all__ = ["ResidualStrip", "STRIP_SHARE"]

#: The strip's share of the time plot's height while it is shown.
STRIP_SHARE = 0.25


class ResidualStrip:
    """Measurement − model against the run's time, under ``time_plot``'s plot."""

    def __init__(self, time_plot: pg.PlotWidget, theme: Theme) -> None:
        self.time_plot = time_plot
        self.item = pg.PlotItem(enableMenu=False)
        self.item.setObjectName("residual_strip")
        self.item.hideButtons()
        self.item.showGrid(x=True, y=True, alpha=0.25)
        self.item.setLabel("left", "Residual [m]")
        self.item.hideAxis("bottom")  # the time axis is x(t)'s, just above
        self.item.getAxis("left").enableAutoSIPrefix(False)
        self.item.setXLink(time_plot.getPlotItem())
        self.points = Scatter(size=3, pen=None)
        self.points.setObjectName("residual_strip_points")
        self.item.addItem(self.points)
        self.zero = pg.InfiniteLine(pos=0.0, angle=0, movable=False)
        self.item.addItem(self.zero)
        self._layout: pg.GraphicsLayout | None = None
        self.shown = False
        self.set_theme(theme)

    def set_theme(self, theme: Theme) -> None:
        self.points.setBrush(pg.mkBrush(theme.measurement))
        self.zero.setPen(pg.mkPen(theme.foreground, width=1))
        axis = self.item.getAxis("left")
        axis.setPen(theme.foreground)
        axis.setTextPen(theme.foreground)
        axis.setLabel(axis.labelText, color=theme.foreground)

    def match_time_plot(self) -> None:
        """The left axis in x(t)'s fonts and width (the presentation zoom's), so both plots start at one x."""
        main = self.time_plot.getPlotItem().getAxis("left")
        axis = self.item.getAxis("left")
        font = main.style.get("tickFont")
        if font is not None:
            axis.setStyle(tickFont=font, tickTextOffset=max(3, int(font.pointSizeF() / 3)))
            axis.label.setFont(font)
        axis.setLabel(axis.labelText)
        width = getattr(main, "fixedWidth", None)
        if width:
            axis.setWidth(width)

    def show(self, t: np.ndarray | None, residuals: np.ndarray | None, unit: str = "m") -> None:
        """Draw the residuals at the times ``t`` under x(t); ``None`` takes the strip away."""
        if t is None or residuals is None:
            self.points.setData([], [])
            self._detach()
            return
        self._attach()
        self.item.setLabel("left", f"Residual [{unit}]")
        self.points.setData(t, residuals)
        spread = float(np.max(np.abs(residuals))) * 1.1 if len(residuals) else 0.0
        spread = spread if spread > 0.0 else 1.0
        self.item.getViewBox().setYRange(-spread, spread, padding=0)

    def _attach(self) -> None:
        if self.shown:
            return
        main = self.time_plot.getPlotItem()
        if self._layout is None:
            self._layout = pg.GraphicsLayout()
            self._layout.setContentsMargins(0, 0, 0, 0)
            self.time_plot.setCentralItem(self._layout)
            self._layout.addItem(main, row=0, col=0)
        self.match_time_plot()
        self._layout.addItem(self.item, row=1, col=0)
        grid = self._layout.layout
        grid.setRowStretchFactor(0, round((1 - STRIP_SHARE) * 100))
        grid.setRowStretchFactor(1, round(STRIP_SHARE * 100))
        self.item.show()
        self.shown = True

    def _detach(self) -> None:
        if not self.shown or self._layout is None:
            return
        self._layout.removeItem(self.item)
        self.item.hide()
        self.shown = False
