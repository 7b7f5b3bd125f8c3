"""A left click inside a plot's view box, handed over in data coordinates.

The orbit diagram, the basins and the Poincaré section act on a click at a
point of the plot (set a parameter, seed an orbit). Their drawn items let
clicks through to the scene (``ClickThrough``): pyqtgraph's own point
picking would first build an object for each of tens of thousands of points.
"""

from __future__ import annotations

from collections.abc import Callable

import pyqtgraph as pg
from PySide6.QtCore import Qt

__all__ = ["ClickThrough", "plot_clicks"]


class ClickThrough:
    """Mixed into a pyqtgraph item before its class: clicks on the item go on to the plot's click handler."""

    def mouseClickEvent(self, ev) -> None:
        ev.ignore()


def plot_clicks(plot: pg.PlotWidget, callback: Callable[[float, float], object]) -> None:
    """Call ``callback(x, y)`` with the data point of each left click inside ``plot``'s view box."""
    view = plot.getPlotItem().getViewBox()

    def clicked(event) -> None:
        if event.button() != Qt.MouseButton.LeftButton:
            return
        if not view.sceneBoundingRect().contains(event.scenePos()):
            return
        event.accept()
        point = view.mapSceneToView(event.scenePos())
        callback(point.x(), point.y())

    plot.scene().sigMouseClicked.connect(clicked)
