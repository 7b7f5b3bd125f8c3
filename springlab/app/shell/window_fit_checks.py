"""What stops the presentation zoom: a tab, an axis title or a legend that would no longer show whole.

Read on the widgets as they are laid out, so the zoom stops where the text
on screen would be cut, whatever the screen and workspace.
"""

from __future__ import annotations

import pyqtgraph as pg
from PySide6.QtWidgets import QMainWindow, QTabBar

from springlab.app.drawing.axis_titles import title_length

__all__ = ["elided_tabs", "long_titles", "shown_legends"]


def elided_tabs(window: QMainWindow) -> list[str]:
    """The titles of the tabs on screen narrower than their text (elided, or scrolled out of their bar)."""
    found = []
    for bar in window.findChildren(QTabBar):
        if not bar.isVisible() or bar.visibleRegion().isEmpty():
            continue
        for index in range(bar.count()):
            tab, hint = bar.tabRect(index), bar.tabSizeHint(index)
            short = tab.height() + 1 < hint.height() if _upright(bar) else tab.width() + 1 < hint.width()
            if short or not bar.rect().contains(tab):
                found.append(bar.tabText(index))
    return found


def long_titles(window: QMainWindow) -> list[str]:
    """The axis titles on screen longer than their axes (even in their short form)."""
    found = []
    for plot in window.findChildren(pg.PlotWidget):
        if not plot.isVisible() or plot.viewport().visibleRegion().isEmpty():  # its viewport covers it
            continue
        for item in plot.scene().items():
            if not isinstance(item, pg.PlotItem) or not item.isVisible():
                continue
            for side in ("left", "bottom"):
                axis = item.getAxis(side)
                if axis.isVisible() and axis.label.isVisible() and axis.labelText:
                    length = axis.height() if side == "left" else axis.width()
                    if title_length(axis, axis.labelText) > length + 1:
                        found.append(axis.labelText)
    return found


def shown_legends(window: QMainWindow) -> list:
    """The legends in the title rows of the plots on screen."""
    return [plot.overlay_legend for plot in window.findChildren(pg.PlotWidget)
            if getattr(plot, "overlay_legend", None) is not None and plot.isVisible()
            and not plot.viewport().visibleRegion().isEmpty()]


def _upright(bar: QTabBar) -> bool:
    """True for a bar of tabs down a side (East or West), whose titles run along its height."""
    return bar.shape() in (QTabBar.Shape.RoundedEast, QTabBar.Shape.RoundedWest, QTabBar.Shape.TriangularEast,
                           QTabBar.Shape.TriangularWest)
