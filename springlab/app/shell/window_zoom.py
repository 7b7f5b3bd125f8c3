"""The presentation zoom of a window: fonts, pens, markers and minimum sizes scaled together.

The zoom is the state's (``display.zoom``): ``request`` writes it there and
the window shows whatever the state holds, so an opened session, undo of
nothing, or a script setting the state all look the same. The window keeps
its size; back at 1.0 it has exactly the size it had before zooming.
"""

from __future__ import annotations

import pyqtgraph as pg
from PySide6.QtCore import QEvent, QObject, QSize, Qt
from PySide6.QtGui import QFont, QPen
from PySide6.QtWidgets import QApplication, QMainWindow

from springlab.app.drawing.bounded_curve import BoundedCurve
from springlab.app.drawing.curve_bundle import CurveBundle
from springlab.app.drawing.plot_style import QWIDGETSIZE_MAX, apply_font_size
from springlab.app.shell.window_fit_checks import elided_tabs, long_titles, shown_legends
from springlab.app.shell.workspaces import (
    LEFT_MAX_SHARE,
    available_geometry,
    by_key,
    main_view_is_largest,
    phase_plane_side,
    scrolls_sideways,
    size_docks,
)
from springlab.app.state.limits import ZOOM_LIMITS

__all__ = ["WindowZoom", "ZOOM_STEP", "BASE_POINT_SIZE", "MIN_PLOT_SIDE"]

ZOOM_STEP = 1.15
BASE_POINT_SIZE = 11.0
#: Smallest width and height of a plot [px]: small enough that every workspace fits 1024 × 768.
MIN_PLOT_SIDE = 160
_FULL = Qt.WindowState.WindowMaximized | Qt.WindowState.WindowFullScreen


class WindowZoom(QObject):
    """Shows the state's zoom in ``window``; ``step`` refuses a step in that the window cannot hold."""

    def __init__(self, window: QMainWindow) -> None:
        super().__init__(window)
        self._window = window
        self.shown = 0.0  # the zoom the widgets show (none yet)
        self._size_before_zoom: QSize | None = None
        self._items_scaled = False
        window.state.edited.connect(self._state_edited)
        window.readout.installEventFilter(self)

    @property
    def factor(self) -> float:
        return self._window.state.display.zoom

    def request(self, factor: float) -> None:
        """Zoom to ``factor`` (clamped to ``ZOOM_LIMITS``), through the state."""
        zoom = min(max(factor, ZOOM_LIMITS[0]), ZOOM_LIMITS[1])
        if abs(zoom - 1.0) < 1e-6:
            zoom = 1.0
        self._window.state.set_display(zoom=zoom)
        if zoom != self.shown:  # the state held it already: show it anyway
            self.show(zoom)

    def step(self, steps: int) -> None:
        """Zoom ``steps`` presentation steps in (> 0) or out; a step in that the window cannot hold is refused.

        In a workspace, the largest zoom is the one at which every view still
        gets its minimum size and the workspace's main view stays the largest;
        without one, only ``ZOOM_LIMITS`` bound it. A refused step leaves
        every widget where it was.
        """
        window = self._window
        before = self.factor
        self.request(before * ZOOM_STEP ** steps)
        if steps > 0 and self.factor > before and window.workspace is not None and not self.fits():
            self.request(before)
            window.statusBar().showMessage("This is the largest zoom that fits the window", 4000)

    def fits(self) -> bool:
        """True if the window's layout, at the current zoom, fits the window's size."""
        window = self._window
        for _ in range(3):  # nested layouts settle level by level
            QApplication.sendPostedEvents(None, QEvent.Type.LayoutRequest)
        need = window.layout().totalMinimumSize()
        slack = 12  # minimums that follow the zoom on a later layout pass (status lines, spin boxes)
        if need.width() > window.width() - slack or need.height() > window.height() - slack:
            return False
        if scrolls_sideways(window) or elided_tabs(window) or long_titles(window):  # a control, tab or axis title cut
            return False
        if any(legend.shrunk for legend in shown_legends(window)):  # its text would not grow with the zoom
            return False
        if window.workspace is None:
            return True
        workspace = by_key(window.workspace)
        if workspace.key == "phase_plane":
            least = phase_plane_side(available_geometry(window).size())
            if min(window.phase_plot.width(), window.phase_plot.height()) < 1.05 * least:  # margin: layouts settle
                return False
        return main_view_is_largest(window, workspace)

    def _state_edited(self, fields: frozenset[str]) -> None:
        if "display" in fields and self.factor != self.shown:
            self.show(self.factor)

    def show(self, zoom: float) -> None:
        """Scale the fonts of controls and plot axes, and the pens, markers and legends, to ``zoom``."""
        window = self._window
        if self.shown == 1.0 and zoom != 1.0 and not window.windowState() & _FULL:
            self._size_before_zoom = window.size()
        self.shown = zoom
        size = BASE_POINT_SIZE * zoom
        font = QFont(window.font())
        font.setPointSizeF(size)
        window.setFont(font)
        window.parameter_panel.setFont(font)
        readout_font = QFont(font)
        readout_font.setPointSizeF(size * 1.25)
        window.banner.setFont(readout_font)
        self.fit_readout(readout_font, BASE_POINT_SIZE)
        for plot in (window.time_plot, window.phase_plot):
            apply_font_size(plot, size)
        self.grow_minimums()
        self.scale_plot_items()
        window.zoomed.emit(zoom)
        if window.workspace is not None:
            size_docks(window, by_key(window.workspace))  # the workspace's proportions at the new minimums
        if zoom == 1.0 and self._size_before_zoom is not None:
            if not window.windowState() & _FULL:
                window.resize(self._size_before_zoom)
            self._size_before_zoom = None

    def grow_minimums(self) -> None:
        """Minimum sizes that grow with the zoom, so that the largest zoom is one that still reads well.

        The parameter panel keeps the width it needs (up to ``LEFT_MAX_SHARE``
        of the window: past that it scrolls sideways), and the plots keep
        ``MIN_PLOT_SIDE`` times the zoom.
        """
        window = self._window
        scroll = window.parameter_dock.widget()
        bar = scroll.verticalScrollBar().sizeHint().width()
        scroll.setMinimumWidth(min(window.parameter_panel.minimumSizeHint().width() + bar,
                                   int(LEFT_MAX_SHARE * window.width())))
        side = round(MIN_PLOT_SIDE * self.shown)
        for view in (window.time_plot, window.phase_plot):
            view.setMinimumSize(side, side)

    # -- the readout ------------------------------------------------------
    def fit_readout(self, font: QFont, least: float) -> None:
        """The readout in ``font``, made smaller (down to ``least`` points) where that is wider than the window."""
        window = self._window
        readout = window.readout
        room = window.width() - 24
        current = readout.font().pointSizeF()
        # The readout's width grows with its font size: a font chosen from the present width, then corrected.
        wide = readout.sizeHint().width() * font.pointSizeF() / current if current > 0 else 0
        if wide > room:
            font = QFont(font)
            font.setPointSizeF(max(least, font.pointSizeF() * room / wide))
        self._set_readout_font(font)
        for _ in range(3):  # text widths do not scale exactly with the point size: correct the estimate
            wide = readout.sizeHint().width()
            if wide <= room or font.pointSizeF() <= least:
                break
            font = QFont(font)
            font.setPointSizeF(max(least, 0.99 * font.pointSizeF() * room / wide))
            self._set_readout_font(font)
        self.fit_readout_height()

    def _set_readout_font(self, font: QFont) -> None:
        readout = self._window.readout
        for label in readout.labels.values():
            # A label's size hint never drops below its fixed size: free it, so the readout's own
            # FontChange handler fits each label to its text at the new size (smaller ones too).
            label.setMinimumSize(0, 0)
            label.setMaximumSize(QWIDGETSIZE_MAX, QWIDGETSIZE_MAX)
        readout.setFont(font)

    def fit_readout_height(self) -> None:
        """The readout's scroll area as tall as the readout (and its scroll bar, when it needs one)."""
        window = self._window
        scroll = window.readout_scroll
        bar = scroll.horizontalScrollBar()
        wide = window.readout.sizeHint().width() > scroll.width()
        height = window.readout.sizeHint().height() + (bar.sizeHint().height() if wide else 0)
        if scroll.height() != height:
            scroll.setFixedHeight(height)

    def eventFilter(self, watched, event) -> bool:
        if watched is self._window.readout and event.type() == QEvent.Type.LayoutRequest:
            self.fit_readout_height()  # a longer text (the nonlinear note) may add a line
        return False

    # -- plot items -------------------------------------------------------
    def scale_plot_items(self) -> None:
        """Pens, symbols and legends of every plot in the window at the presentation zoom and the theme's weight.

        Each item keeps the size its owner last gave it as its base, so a
        theme change or a restyle that sets a new pen is scaled from there.
        The direction field stays hair-thin: wide pens there cost far more
        to stroke than they add.
        """
        window = self._window
        zoom = self.shown or 1.0
        theme = window.theme
        points = zoom * theme.point_scale
        plain = zoom == 1.0 and points == 1.0 and theme.line_weight == 1.0
        if plain and not self._items_scaled:
            return
        self._items_scaled = not plain
        skip = {id(getattr(window.phase_plot, "field", None))}
        for plot in window.findChildren(pg.PlotWidget):
            item = plot.getPlotItem()
            for child in item.items:
                if isinstance(child, (BoundedCurve, CurveBundle)):
                    child.set_weight(theme.line_weight)  # heavier in one-pixel passes: the field too
                if id(child) not in skip:
                    _scale_item(child, zoom, points)
            legend = item.legend
            owner = plot.parentWidget()
            if legend is not None and not hasattr(owner, "set_font_size"):  # such panels size their own legends
                legend.setScale(zoom ** 0.5)  # a legend grows more slowly than the text: it must not cover curves


def _scale_item(item, zoom: float, points: float) -> None:
    """One plot item's pen width at ``zoom`` and symbol size at ``points`` times the base its owner set."""
    if isinstance(item, pg.PlotDataItem):
        pen = item.opts.get("pen")
        if pen is not None:
            pen = pg.mkPen(pen)
            width = _based(item, "_zoom_pen", pen.widthF(), zoom)
            if width is not None:
                pen.setWidthF(width)
                item.setPen(pen)
        if item.opts.get("symbol") is not None:
            size = _based(item, "_zoom_symbol", float(item.opts.get("symbolSize", 10)), points)
            if size is not None:
                item.setSymbolSize(size)
    elif isinstance(item, pg.ScatterPlotItem):
        size = _based(item, "_zoom_symbol", float(item.opts.get("size", 7)), points)
        if size is not None:
            item.setSize(size)
    elif isinstance(item, pg.InfiniteLine):
        pen = QPen(item.pen)
        width = _based(item, "_zoom_pen", pen.widthF(), zoom)
        if width is not None:
            pen.setWidthF(width)
            item.setPen(pen)


def _based(item, name: str, current: float, zoom: float) -> float | None:
    """The value to set for ``zoom``, or None if ``current`` already is it.

    ``item.<name>`` holds (base, value set last); a current value other than
    the one set last was set by the item's owner and becomes the new base.
    """
    base, applied = getattr(item, name, (current, current))
    if current != applied:
        base = current
    value = base * zoom
    setattr(item, name, (base, value))
    return None if value == current else value
