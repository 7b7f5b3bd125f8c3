"""A legend for the phase plane's overlays, in a row above the plot so it never covers the data.

pyqtgraph's ``LegendItem`` sits inside the view (over the curves), samples at
a fixed 20 px and hides a curve when its sample is clicked; this one is laid
out in the plot's title row across the whole plot, right-aligned, wraps to
its width (eliding a name wider than the plot), and scales its text and
samples with the presentation zoom.
"""

from __future__ import annotations

from dataclasses import dataclass

import pyqtgraph as pg
from pyqtgraph.graphicsItems.ScatterPlotItem import drawSymbol
from PySide6.QtCore import QPointF, QRectF, QSizeF, Qt
from PySide6.QtGui import QBrush, QColor, QFont, QFontMetricsF, QPainter, QPen

from springlab.app.drawing.theme import Theme

__all__ = ["LegendEntry", "PhaseLegend", "EQUILIBRIUM_SYMBOLS", "EQUILIBRIUM_NAMES", "equilibrium_entries"]

#: Legend text size relative to the axes' text: readable at the presentation zoom, yet a small share of the plot.
TEXT_SCALE = 0.9
#: Most of the plot's height the legend takes; past it the text is made smaller (down to ``MIN_POINT_SIZE``).
MAX_HEIGHT_SHARE = 0.25
MIN_POINT_SIZE = 8.0

EQUILIBRIUM_SYMBOLS = {
    "stable node": ("o", True), "stable spiral": ("o", True), "centre": ("d", False),
    "unstable node": ("o", False), "unstable spiral": ("o", False), "saddle": ("x", True),
    "degenerate": ("s", False),
}
#: The legend's name for each kind of equilibrium: one name per marker symbol.
EQUILIBRIUM_NAMES = {
    "stable node": "stable equilibrium", "stable spiral": "stable equilibrium",
    "unstable node": "unstable equilibrium", "unstable spiral": "unstable equilibrium", "centre": "centre",
    "saddle": "saddle", "degenerate": "degenerate equilibrium",
}


@dataclass(frozen=True)
class LegendEntry:
    """One line of the legend: a line sample drawn with ``pen``, or a marker ``symbol``."""

    label: str
    pen: QPen
    symbol: str | None = None
    brush: QBrush | None = None


class PhaseLegend(pg.GraphicsWidget):
    """Samples and names of what the phase plane draws, flowed left to right and wrapped."""

    def __init__(self, plot_item: pg.PlotItem) -> None:
        super().__init__()
        self._plot_item = plot_item
        self.entries: tuple[LegendEntry, ...] = ()
        self._point_size = QFont().pointSizeF()
        self._font = QFont()
        self.text_colour = QColor("#000000")
        self._fill = QColor(255, 255, 255, 200)
        self._border = QColor(0, 0, 0, 80)
        self._max_width = 400.0
        self._max_height = 0.0  # 0: the plot has no height yet, so no limit
        self._places: list[tuple[QPointF, LegendEntry, str]] = []
        self._size = QSizeF(0, 0)
        layout = plot_item.layout
        # The title row (empty in SpringLab) holds the legend instead, over the axis columns too.
        layout.removeItem(plot_item.titleLabel)
        plot_item.titleLabel.setVisible(False)
        layout.addItem(self, 0, 0, 1, 3)
        layout.setAlignment(self, Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        plot_item.geometryChanged.connect(self._plot_resized)
        self._relayout()

    @property
    def point_size(self) -> float:
        """The size of the text drawn (smaller than asked for when the plot has too little height)."""
        return self._font.pointSizeF()

    def names(self) -> list[str]:
        """The labels shown, in order."""
        return [entry.label for entry in self.entries]

    def set_entries(self, entries: list[LegendEntry]) -> None:
        entries = tuple(entries)
        if entries == self.entries:
            return
        self.entries = entries
        self._relayout()

    def set_theme(self, theme: Theme) -> None:
        self.text_colour = QColor(theme.foreground)
        self._fill = QColor(theme.background)
        self._fill.setAlpha(215)
        self._border = QColor(theme.foreground)
        self._border.setAlpha(90)
        self.update()

    def set_point_size(self, point_size: float) -> None:
        """Text a little smaller than the axes' ``point_size``, samples scaled with it."""
        self._point_size = max(MIN_POINT_SIZE, TEXT_SCALE * point_size)
        self._relayout()

    # -- layout ---------------------------------------------------------------
    def _plot_resized(self) -> None:
        width = max(120.0, self._plot_item.width())
        height = MAX_HEIGHT_SHARE * self._plot_item.height()
        if abs(width - self._max_width) >= 1 or abs(height - self._max_height) >= 1:
            self._max_width, self._max_height = width, height
            self._relayout()

    def _metrics(self, font: QFont | None = None) -> tuple[QFontMetricsF, float, float, float]:
        metrics = QFontMetricsF(font if font is not None else self._font)
        line = metrics.height() * 1.25
        sample = metrics.height() * 2.2
        gap = metrics.height() * 0.9
        return metrics, line, sample, gap

    def _flow(self, font: QFont) -> tuple[list[tuple[QPointF, LegendEntry, str]], QSizeF]:
        """Where each entry goes with ``font``, left to right in rows of the plot's width, and the size taken."""
        metrics, line, sample, gap = self._metrics(font)
        pad = metrics.height() * 0.3
        x, y, widest = pad, pad, 0.0
        places = []
        room = max(metrics.height(), self._max_width - sample - 3 * pad)
        for entry in self.entries:
            label = metrics.elidedText(entry.label, Qt.TextElideMode.ElideRight, room)
            width = sample + pad + metrics.horizontalAdvance(label)
            if x > pad and x + width + pad > self._max_width:
                x, y = pad, y + line
            places.append((QPointF(x, y), entry, label))
            x += width + gap
            widest = max(widest, x - gap + pad)
        if not self.entries:
            return places, QSizeF(0.0, 0.0)
        return places, QSizeF(widest, y + line + pad)

    def _relayout(self) -> None:
        size = self._point_size
        while True:
            font = QFont()
            font.setPointSizeF(size)
            places, extent = self._flow(font)
            if size <= MIN_POINT_SIZE or not self._max_height or extent.height() <= self._max_height:
                break
            size = max(MIN_POINT_SIZE, 0.85 * size)
        self._font, self._places, self._size = font, places, extent
        height = extent.height()
        # No minimum width: a wide legend would widen the plot's column past the window instead of wrapping.
        self.setMinimumSize(QSizeF(0.0, height))
        self.setPreferredSize(self._size)
        self.setMaximumSize(self._size)
        self.setVisible(bool(self.entries))
        self._plot_item.layout.setRowFixedHeight(0, height)
        self.updateGeometry()
        self._plot_item.layout.activate()  # the view moves now, not on the next event-loop turn
        self.update()

    def sizeHint(self, which, constraint=None) -> QSizeF:
        return QSizeF(self._size)

    def boundingRect(self) -> QRectF:
        return QRectF(0, 0, self._size.width(), self._size.height())

    # -- painting ---------------------------------------------------------------
    def paint(self, painter: QPainter, *_args) -> None:
        if not self.entries:
            return
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        painter.setPen(QPen(self._border, 1))
        painter.setBrush(QBrush(self._fill))
        painter.drawRoundedRect(self.boundingRect().adjusted(0.5, 0.5, -0.5, -0.5), 4, 4)
        metrics, line, sample, _gap = self._metrics()
        pad = metrics.height() * 0.3
        painter.setFont(self._font)
        for place, entry, label in self._places:
            middle = place.y() + line / 2
            if entry.symbol is None:
                pen = QPen(entry.pen)
                pen.setCosmetic(True)
                pen.setWidthF(max(pen.widthF(), 1.0) * max(1.0, metrics.height() / 16))  # as drawn, zoomed
                painter.setPen(pen)
                painter.drawLine(QPointF(place.x(), middle), QPointF(place.x() + sample, middle))
            else:
                painter.save()
                painter.translate(place.x() + sample / 2, middle)
                drawSymbol(painter, entry.symbol, metrics.height() * 0.85, entry.pen, entry.brush)
                painter.restore()
            painter.setPen(self.text_colour)
            text_rect = QRectF(place.x() + sample + pad, place.y(), self._max_width, line)
            painter.drawText(text_rect, int(Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter), label)


def equilibrium_entries(kinds: list[str], theme: Theme) -> list[LegendEntry]:
    """One entry per marker drawn for equilibria of these ``kinds``, in a fixed order whatever the view holds."""
    named = {EQUILIBRIUM_NAMES.get(kind, "degenerate equilibrium"): kind for kind in kinds}
    entries = []
    for name in dict.fromkeys(EQUILIBRIUM_NAMES.values()):
        if name in named:
            symbol, filled = EQUILIBRIUM_SYMBOLS.get(named[name], ("s", False))
            entries.append(LegendEntry(name, pg.mkPen(theme.foreground, width=2.5), symbol,
                                       pg.mkBrush(theme.foreground if filled else theme.background)))
    return entries
