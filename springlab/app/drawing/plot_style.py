"""Shared set-up of the plots: labelled axes, theme, fonts, and stable ranges."""

from __future__ import annotations

import math

import pyqtgraph as pg
from PySide6.QtCore import QObject
from PySide6.QtGui import QFont
from PySide6.QtWidgets import QGraphicsView

from springlab.app.drawing.auto_range import stable_range
from springlab.app.drawing.axis_titles import AxisTitles
from springlab.app.drawing.theme import Theme

__all__ = ["configure_plot", "label_axes", "apply_theme", "apply_font_size", "RangeKeeper", "PHASE_AXES", "ANGLE_AXES",
           "QWIDGETSIZE_MAX", "top_above_legend"]


def configure_plot(plot: pg.PlotWidget, name: str, bottom: str, left: str) -> None:
    """Name ``plot`` and give it quantity-and-unit axis labels, a grid, no SI prefixes.

    Its background is painted, not cached: the background is one brush, and
    pyqtgraph's background cache is a viewport-sized copy of that fill, which a
    plot in a hidden panel keeps at the size it was last painted (4 MB for a
    plot on a 1920 × 1080 screen). Qt frees that copy only with the view, so the
    cache is turned off before the first paint.
    """
    plot.setObjectName(name)
    plot.setCacheMode(QGraphicsView.CacheModeFlag.CacheNone)
    item = plot.getPlotItem()
    item.setLabel("bottom", bottom)
    item.setLabel("left", left)
    item.showGrid(x=True, y=True, alpha=0.25)
    item.setMenuEnabled(False)
    item.hideButtons()
    item.getViewBox().disableAutoRange()
    for axis in ("bottom", "left"):
        item.getAxis(axis).enableAutoSIPrefix(False)
    AxisTitles(item)


#: Qt's largest widget size (QWIDGETSIZE_MAX, which PySide6 does not export): a maximum that does not limit.
QWIDGETSIZE_MAX = (1 << 24) - 1
#: The phase plane's axes for a spring (metres) and for a pendulum (the angle in radians).
PHASE_AXES = ("Position x [m]", "Velocity v [m/s]")
ANGLE_AXES = ("Angle θ = x [rad]", "Angular velocity θ′ = v [rad/s]")


def top_above_legend(plot: pg.PlotWidget, bottom: float, highest: float, gap_px: float,
                     share: tuple[float, float]) -> float:
    """The y axis' top at which ``highest`` sits ``gap_px`` below the plot's legend (at the top of its view).

    The legend's rows, as a fraction of the view's height, are kept within ``share`` (least, most).
    Where that room would take the range past the largest float (a run that blew up to 1e306 J),
    the top is ``highest`` itself: the legend may then cover the curves' top, but the range is one
    the plot can show.
    """
    item = plot.getPlotItem()
    view, legend = item.getViewBox(), item.legend
    shown = legend is not None and legend.isVisible()
    rows = legend.mapRectToParent(legend.boundingRect()).bottom() + gap_px if shown else 0.0
    fraction = min(max(rows / view.height(), share[0]), share[1]) if view.height() > 0 else share[0]
    top = highest / (1.0 - fraction) - fraction / (1.0 - fraction) * bottom  # no product of two large numbers
    return top if math.isfinite(top) and math.isfinite(top - bottom) else highest


def label_axes(plot: pg.PlotWidget, bottom: str, left: str) -> None:
    """Set the axis labels if they differ (a label set again re-lays the plot out)."""
    item = plot.getPlotItem()
    titles = getattr(item, "axis_titles", None)  # it may show a short form of the title set
    changed = False
    for name, text in (("bottom", bottom), ("left", left)):
        axis = item.getAxis(name)
        if (titles.full(name) if titles is not None else axis.labelText) != text:
            axis.setLabel(text)
            changed = True
    if changed and titles is not None:
        titles.fit()


def apply_theme(plot: pg.PlotWidget, theme: Theme) -> None:
    """The theme's background and axis colours (curves are each panel's own)."""
    plot.setBackground(theme.background)
    item = plot.getPlotItem()
    for name in ("bottom", "left"):
        axis = item.getAxis(name)
        axis.setPen(theme.foreground)
        axis.setTextPen(theme.foreground)
        label = axis.labelText
        axis.setLabel(label, color=theme.foreground)


def apply_font_size(plot: pg.PlotWidget, point_size: float) -> None:
    """Tick and axis-label fonts at ``point_size``, for the presentation zoom."""
    font = QFont()
    font.setPointSizeF(point_size)
    item = plot.getPlotItem()
    for name in ("bottom", "left"):
        axis = item.getAxis(name)
        axis.setStyle(tickFont=font, tickTextOffset=max(3, int(point_size / 3)))
        axis.label.setFont(font)
        axis.setLabel(axis.labelText)
        # Make room for the larger tick labels.
        if name == "left":
            axis.setWidth(int(point_size * 6.0))
        else:
            axis.setHeight(int(point_size * 4.0))
    legend = getattr(plot, "overlay_legend", None)  # a legend in the title row, read as far away as the axes
    if legend is not None:
        legend.set_point_size(point_size)
    titles = getattr(item, "axis_titles", None)
    if titles is not None:
        titles.fit()


def _clip(bounds: tuple[float, float], cap: float) -> tuple[float, float]:
    low, high = bounds
    return max(low, -cap), min(high, cap)


class RangeKeeper(QObject):
    """Keeps a plot's view on its data with ``stable_range`` until the user pans or zooms.

    After a manual pan or zoom the view stays where the user put it; ``reset``
    returns to automatic ranges.
    """

    def __init__(self, plot: pg.PlotWidget) -> None:
        super().__init__(plot)
        self._view = plot.getPlotItem().getViewBox()
        self._x: tuple[float, float] | None = None
        self._y: tuple[float, float] | None = None
        self.automatic = True
        self._view.sigRangeChangedManually.connect(self._user_moved)

    def _user_moved(self, *_args) -> None:
        self.automatic = False

    def fit(self, x_bounds: tuple[float, float], y_bounds: tuple[float, float], *, exact_x: bool = False,
            cap: float | None = None) -> None:
        """Show the data bounds, changing the view only when it no longer fits well.

        ``exact_x`` shows ``x_bounds`` as they are (a time axis from 0 to T).
        ``cap`` clips the data bounds to ±cap, so a run that grows without
        bound shows its start instead of squashing everything to a line.
        """
        if not self.automatic:
            return
        if cap is not None:
            y_bounds = _clip(y_bounds, cap)
            if not exact_x:
                x_bounds = _clip(x_bounds, cap)
        x = tuple(x_bounds) if exact_x else stable_range(self._x, *x_bounds)
        y = stable_range(self._y, *y_bounds)
        if (x, y) != (self._x, self._y):
            self._x, self._y = x, y
            self._view.setRange(xRange=x, yRange=y, padding=0)

    def reset(self) -> None:
        self.automatic = True
        self._x = self._y = None
