"""What the GUI tests share: a shown main window, waiting for its coalesced redraw, a bare plot."""

from __future__ import annotations

import math

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QDockWidget

from springlab.app import MainWindow
from springlab.pg_setup import configure_pyqtgraph

__all__ = ["assert_painted_inside", "engine_over", "settle", "show_every_dock", "shown_plot", "shown_window"]

configure_pyqtgraph()  # the app's own drawing options (antialiasing), as in the running app


def settle(qtbot, win, timeout: int = 30_000) -> None:
    """Wait until the window has drawn every change asked of it (a loaded machine may take seconds)."""
    qtbot.waitUntil(lambda: not win.engine.busy, timeout=timeout)


def engine_over(state):
    """The window's engine (every product) over ``state``, for a panel tested on its own."""
    from springlab.app.compute.catalog import PRODUCTS
    from springlab.app.compute.engine import Engine

    return Engine(state, PRODUCTS)


def shown_window(qtbot) -> MainWindow:
    """A main window on screen (offscreen), its first redraw done; closed with the test."""
    win = MainWindow()
    qtbot.addWidget(win)
    win.show()
    qtbot.waitExposed(win)
    settle(qtbot, win)
    return win


def show_every_dock(window: MainWindow) -> None:
    """Every dock on screen at once: the tabbed ones moved beside each other, so every panel works."""
    demo = window.demo
    for dock in window.findChildren(QDockWidget):
        dock.show()
    bottom, right = Qt.DockWidgetArea.BottomDockWidgetArea, Qt.DockWidgetArea.RightDockWidgetArea
    for dock, area, orientation in ((demo.energy_dock, bottom, Qt.Orientation.Horizontal),
                                    (demo.comparison_dock, bottom, Qt.Orientation.Horizontal),
                                    (window.docks["poincare"], right, Qt.Orientation.Vertical)):
        window.removeDockWidget(dock)
        window.addDockWidget(area, dock, orientation)
        dock.show()


def shown_plot(qtbot, size: tuple[int, int] = (400, 300), x: tuple[float, float] = (-2.0, 2.0),
               y: tuple[float, float] = (-1.5, 1.5), axes: bool = True) -> pg.PlotWidget:
    """A bare pyqtgraph plot on white, its range fixed at ``x`` by ``y``, shown; closed with the test."""
    widget = pg.PlotWidget(background="w")
    widget.resize(*size)
    if not axes:
        widget.hideAxis("left")
        widget.hideAxis("bottom")
    widget.getPlotItem().getViewBox().disableAutoRange()
    widget.setRange(xRange=x, yRange=y, padding=0)
    qtbot.addWidget(widget)
    widget.show()
    qtbot.waitExposed(widget)
    return widget


def assert_painted_inside(plot: pg.PlotWidget, item, painted: np.ndarray) -> None:
    """Every pixel set in ``painted`` (a mask of ``plot``'s grab) lies in ``item``'s bounding rect.

    A rect smaller than the paint leaves trails on screen when the item moves. Checked to a pixel's rounding.
    """
    rows, columns = np.nonzero(painted)
    rect = plot.viewportTransform().mapRect(item.mapRectToScene(item.boundingRect()))
    ratio = painted.shape[1] / plot.viewport().width()
    # Pixel (i, j) covers [i, i + 1) x [j, j + 1): all of it lies in the rect, to a pixel's rounding.
    assert math.floor(rect.left() * ratio) <= columns.min() and columns.max() + 1 <= math.ceil(rect.right() * ratio)
    assert math.floor(rect.top() * ratio) <= rows.min() and rows.max() + 1 <= math.ceil(rect.bottom() * ratio)
