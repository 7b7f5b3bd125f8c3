"""Axis titles that fit their axes: the full title where it fits, else its symbol and unit.

"Position x [m]" reads best, but on a short axis (a plot a third of a dock
high, or any plot at a large presentation zoom) it runs past the axis' ends
and over the next plot's title. ``AxisTitles`` keeps, per axis, the title the
plot's owner set and shows its short form ("x [m]") while the full one is
longer than the axis; back at a size where it fits, the full title returns.
"""

from __future__ import annotations

import re

import pyqtgraph as pg
from PySide6.QtCore import QObject
from PySide6.QtGui import QFontMetricsF
from shiboken6 import isValid

__all__ = ["AxisTitles", "short_title", "title_length"]

_TITLE = re.compile(r"^(?P<name>.*\S)\s+(?P<symbol>\S+)\s*(?P<unit>\[[^\]]*\])$")
SIDES = ("left", "bottom")


def short_title(text: str) -> str | None:
    """The symbol and unit of a quantity-and-unit title ("Time t [s]" → "t [s]"), None if it has no such form."""
    match = _TITLE.match(text.strip())
    if match is None:
        return None
    return f"{match['symbol']} {match['unit']}"


def title_length(axis: pg.AxisItem, text: str) -> float:
    """How long ``text`` is drawn as ``axis``'s title [px, along the axis].

    The title is drawn in its own (HTML) font size, which may differ from the label's font: the length
    is the drawn title's, scaled by how much longer ``text`` is in the label's font.
    """
    metrics = QFontMetricsF(axis.label.font())
    margin = axis.label.document().documentMargin()
    shown = axis.labelText
    drawn = axis.label.boundingRect().width()
    if not shown or drawn <= 0:
        return metrics.horizontalAdvance(text) + 2 * margin
    scale = (drawn - 2 * margin) / max(metrics.horizontalAdvance(shown), 1.0)
    return scale * metrics.horizontalAdvance(text) + 2 * margin


class AxisTitles(QObject):
    """Shows each title of ``plot_item``'s left and bottom axes in full or short, whichever fits its axis."""

    def __init__(self, plot_item: pg.PlotItem) -> None:
        super().__init__(plot_item)
        self._item = plot_item
        self._full: dict[str, str] = {}
        self._shown: dict[str, str] = {}
        plot_item.axis_titles = self
        plot_item.getViewBox().sigResized.connect(self.fit)
        for side in SIDES:  # a font change (the zoom) resizes the axis, not always the view
            plot_item.getAxis(side).geometryChanged.connect(self.fit)

    def full(self, side: str) -> str:
        """The title the plot's owner set on ``side`` (shown in full or short)."""
        return self._full.get(side, self._item.getAxis(side).labelText)

    def fit(self, *_args) -> None:
        if not isValid(self._item):
            return  # the plot is being deleted: its axes report their last geometry change
        for side in SIDES:
            axis = self._item.getAxis(side)
            if not isValid(axis) or not isValid(axis.label):
                continue
            text = axis.labelText
            if not text:
                continue
            if text != self._shown.get(side):  # set by the owner since: the new full title
                self._full[side] = text
            full = self._full.get(side, text)
            length = axis.height() if side == "left" else axis.width()
            want = full
            short = short_title(full)
            if short is not None and length > 0 and title_length(axis, full) > length:
                want = short
            self._shown[side] = want
            if want != text:
                axis.setLabel(want)
            axis.resizeEvent()  # the title centred again: pyqtgraph places it only when the axis is resized
