"""What a class sees cut, elided or drawn over, read from a shown window's real widgets and plot items.

``problems(window)`` walks the widgets on screen (not those behind a dock
tab) and the items of every plot, and says in words each text that does not
fit: a label, button, check box, group title or tab narrower than its text,
a control cut off by the dock or window around it (unless a scroll bar can
bring it into view), an axis title longer than its axis or over another,
a legend outside its plot, missing a named curve or covering data, bar
labels that run into each other. ``legend_text_px`` gives each legend's
text height, so a test can see it grow with the zoom. Used by the Xvfb
probe of ``test_app_screens_xvfb``; needs a shown window and Qt widgets only.
"""

from __future__ import annotations

import itertools

import pyqtgraph as pg
from PySide6.QtCore import QPoint, QPointF, QRect, QRectF
from PySide6.QtGui import QFont, QFontMetrics, QFontMetricsF
from PySide6.QtWidgets import (
    QAbstractButton,
    QAbstractScrollArea,
    QCheckBox,
    QDockWidget,
    QGraphicsView,
    QGroupBox,
    QLabel,
    QPushButton,
    QRadioButton,
    QScrollArea,
    QTabBar,
    QTableWidget,
    QWidget,
)

__all__ = ["problems", "legend_text_px", "on_screen", "seed_rows_in_view"]

#: Pixels of slack for rounding in text metrics.
SLACK = 1


def on_screen(widget: QWidget, window: QWidget) -> bool:
    """True if ``widget`` is shown and some of it is visible in ``window`` (not behind a dock tab)."""
    shown = widget.viewport() if isinstance(widget, QAbstractScrollArea) else widget  # its children cover it
    if not widget.isVisible() or shown.visibleRegion().isEmpty():
        return False
    corner = widget.mapTo(window, QPoint(0, 0))
    return corner.x() + widget.width() > 0 and corner.y() + widget.height() > 0


def _name(widget: QWidget) -> str:
    text = ""
    for attr in ("text", "title"):
        value = getattr(widget, attr, None)
        if callable(value):
            text = value()
            break
    name = widget.objectName() or type(widget).__name__
    return f"{name} {text!r}" if text else name


def _scrollable(widget: QWidget, window: QWidget, vertical: bool) -> bool:
    """True if a scroll area around ``widget`` can scroll in that direction (so a cut part can be reached)."""
    parent = widget.parentWidget()
    while parent is not None and parent is not window:
        if isinstance(parent, QAbstractScrollArea):
            bar = parent.verticalScrollBar() if vertical else parent.horizontalScrollBar()
            if bar.maximum() > 0:
                return True
        parent = parent.parentWidget()
    return False


def _clipped(widget: QWidget, window: QWidget) -> str | None:
    """Where ``widget`` is cut by what holds it, in words (None if wholly visible or reachable by scrolling)."""
    shown = widget.visibleRegion().boundingRect()
    whole = widget.rect()
    if shown == whole:
        return None
    # A sibling drawn over part of it (a note over a plot) is no cut: only the clip by the ancestors counts.
    clip = QRect(QPoint(0, 0), widget.size())
    parent, offset = widget.parentWidget(), widget.pos()
    while parent is not None:
        clip = clip.intersected(QRect(-offset, parent.size()))
        if parent is window:
            break
        offset = offset + parent.pos()
        parent = parent.parentWidget()
    if clip == whole:
        return None
    cut_height = clip.height() < whole.height()
    cut_width = clip.width() < whole.width()
    button = isinstance(widget, QPushButton)  # a button cut by its dock is a fault even where it scrolls
    if button or (cut_height and not _scrollable(widget, window, True)) or \
            (cut_width and not _scrollable(widget, window, False)):
        return f"shows {clip.width()}×{clip.height()} of {whole.width()}×{whole.height()} px"
    return None


def _text_width(widget: QWidget, text: str) -> int:
    return QFontMetrics(widget.font()).horizontalAdvance(text.replace("&&", "\0").replace("&", "").replace("\0", "&"))


def _widget_problems(window: QWidget) -> list[str]:
    found = []
    for widget in window.findChildren(QWidget):
        if not isinstance(widget, (QLabel, QAbstractButton, QGroupBox, QTabBar)) or not on_screen(widget, window):
            continue
        if isinstance(widget, QAbstractButton) and widget.parentWidget() is not None and \
                isinstance(widget.parentWidget(), (QTabBar, QDockWidget)):
            continue  # a tab bar's scroll arrows, a dock's float and close buttons
        what = _name(widget)
        cut = _clipped(widget, window)
        if cut is not None:
            found.append(f"{what} is cut: {cut}")
        if isinstance(widget, QLabel):
            if (widget.pixmap() is not None and not widget.pixmap().isNull()) or not widget.text():
                continue
            if widget.wordWrap():
                need = widget.heightForWidth(widget.width())
                if need > widget.height() + SLACK:
                    found.append(f"{what} needs {need} px of height, has {widget.height()}")
            else:
                hint = widget.sizeHint()
                if hint.width() > widget.width() + SLACK or hint.height() > widget.height() + SLACK:
                    found.append(f"{what} needs {hint.width()}×{hint.height()} px, has "
                                 f"{widget.width()}×{widget.height()}")
        elif isinstance(widget, (QCheckBox, QRadioButton)):
            hint = widget.sizeHint()
            if hint.width() > widget.width() + SLACK or hint.height() > widget.height() + SLACK:
                found.append(f"{what} needs {hint.width()}×{hint.height()} px, has {widget.width()}×{widget.height()}")
        elif isinstance(widget, QPushButton):
            icon = widget.iconSize().width() + 4 if not widget.icon().isNull() else 0
            need = _text_width(widget, widget.text()) + icon + 8
            if need > widget.width() + SLACK:
                found.append(f"{what} needs {need} px, has {widget.width()}")
        elif isinstance(widget, QGroupBox):
            need = _text_width(widget, widget.title()) + 12
            if widget.title() and need > widget.width() + SLACK:
                found.append(f"{what}: its title needs {need} px, has {widget.width()}")
        elif isinstance(widget, QTabBar):
            for index in range(widget.count()):
                tab, hint = widget.tabRect(index), widget.tabSizeHint(index)
                if not widget.isTabVisible(index):
                    continue
                upright = widget.shape() in (QTabBar.Shape.RoundedEast, QTabBar.Shape.RoundedWest)
                along, need = (tab.height(), hint.height()) if upright else (tab.width(), hint.width())
                if along + SLACK < need or not widget.rect().contains(tab):
                    found.append(f"tab {widget.tabText(index)!r} is elided or cut: {along} px of "
                                 f"{need}, bar {widget.width()}×{widget.height()} px")
    return found


def seed_rows_in_view(table: QTableWidget) -> float:
    """How many rows the table's viewport has room for."""
    return table.viewport().height() / max(1, table.verticalHeader().defaultSectionSize())


# -- plots ----------------------------------------------------------------------------------
def _plot_views(window: QWidget) -> list[QGraphicsView]:
    return [view for view in window.findChildren(QGraphicsView) if on_screen(view, window)]


def _axis_label_rect(axis: pg.AxisItem) -> QRectF | None:
    if not axis.isVisible() or not axis.label.isVisible() or not axis.labelText:
        return None
    return axis.label.sceneBoundingRect()


def _curve_points(item) -> list[tuple[float, float]]:
    """Data points of a drawn item in view coordinates (a sample of at most 4000)."""
    x = y = None
    if isinstance(item, pg.PlotDataItem):
        x, y = item.getData()
    elif isinstance(item, pg.PlotCurveItem):
        samples = getattr(item, "samples", None)
        x, y = samples if samples is not None and len(samples[0]) else (item.xData, item.yData)
    elif isinstance(item, pg.ScatterPlotItem):
        x, y = item.getData()
    if x is None or y is None or len(x) == 0:
        return []
    step = max(1, len(x) // 4000)
    return [(float(a), float(b)) for a, b in zip(x[::step], y[::step], strict=False)]


def _item_name(item) -> str:
    name = item.name() if hasattr(item, "name") and callable(item.name) else None
    return name or ""


def _legend_names(legend) -> set[str]:
    if isinstance(legend, pg.LegendItem):
        return {label.text for _sample, label in legend.items}
    return set(legend.names())


def _legends(plot_item: pg.PlotItem) -> list:
    found = []
    legend = plot_item.legend
    if legend is not None and legend.isVisible() and legend.items:
        found.append(legend)
    for child in plot_item.childItems():
        if hasattr(child, "names") and hasattr(child, "entries") and child.isVisible() and child.entries:
            found.append(child)  # the legend in the title row (``PhaseLegend``)
    return found


def _plot_problems(view: QGraphicsView) -> list[str]:
    found = []
    where = view.objectName() or type(view).__name__
    scene = view.scene()
    if scene is None:
        return found
    plot_items = [item for item in scene.items() if isinstance(item, pg.PlotItem) and item.isVisible()]
    labels = []
    for plot_item in plot_items:
        for side in ("left", "bottom", "right", "top"):
            axis = plot_item.getAxis(side)
            rect = _axis_label_rect(axis)
            if rect is None:
                continue
            along = rect.height() if side in ("left", "right") else rect.width()
            length = axis.sceneBoundingRect().height() if side in ("left", "right") else \
                axis.sceneBoundingRect().width()
            if along > length + SLACK:
                found.append(f"{where}: the {side} axis title {axis.labelText!r} is {along:.0f} px long, "
                             f"its axis {length:.0f} px")
            span = axis.sceneBoundingRect()  # across it, the grid lines widen it: only its length counts
            off = rect.center().y() - span.center().y() if side in ("left", "right") else \
                rect.center().x() - span.center().x()
            if abs(off) > 3:
                found.append(f"{where}: the {side} axis title {axis.labelText!r} is {off:.0f} px off its axis' "
                             "middle (drawn past its end)")
            labels.append((axis.labelText, rect))
        view_box = plot_item.getViewBox()
        box = view_box.sceneBoundingRect()
        named = {_item_name(item) for item in plot_item.items
                 if item.isVisible() and _item_name(item) and _curve_points(item)}
        for legend in _legends(plot_item):
            rect = legend.sceneBoundingRect()
            if not plot_item.sceneBoundingRect().adjusted(-SLACK, -SLACK, SLACK, SLACK).contains(rect):
                found.append(f"{where}: a legend {rect.getRect()} runs out of its plot "
                             f"{plot_item.sceneBoundingRect().getRect()}")
            missing = named - _legend_names(legend)
            if missing:
                found.append(f"{where}: the legend does not name {sorted(missing)}")
            inner = rect.adjusted(2, 2, -2, -2)
            for item in plot_item.items:
                if not item.isVisible() or item.opacity() == 0:
                    continue
                covered = sum(1 for x, y in _curve_points(item)
                              if inner.contains(view_box.mapViewToScene(QPointF(x, y))))
                if covered:
                    found.append(f"{where}: the legend covers {covered} point(s) of "
                                 f"{_item_name(item) or type(item).__name__}")
                    break
        found.extend(_bar_label_problems(where, plot_item))
        del box
    for i, (text, rect) in enumerate(labels):
        for other, other_rect in labels[i + 1:]:
            if rect.intersects(other_rect):
                found.append(f"{where}: axis titles {text!r} and {other!r} are drawn over each other")
    return found


def _bar_label_problems(where: str, plot_item: pg.PlotItem) -> list[str]:
    """Fixed tick labels of a bar chart (the energy bars): all drawn, each apart from the next."""
    if not any(isinstance(item, pg.BarGraphItem) for item in plot_item.items):
        return []
    axis = plot_item.getAxis("bottom")
    ticks = getattr(axis, "_tickLevels", None)
    if not ticks:
        return []
    font = axis.style.get("tickFont") or axis.font()
    metrics = QFontMetricsF(font)
    view_box = plot_item.getViewBox()
    spans = []
    for value, text in sorted(ticks[0]):
        middle = view_box.mapViewToScene(QPointF(value, 0)).x()
        half = metrics.horizontalAdvance(text) / 2
        spans.append((middle - half, middle + half, text))
    found = []
    box = axis.sceneBoundingRect()
    for (_low, high, text), (low, _high, other) in itertools.pairwise(spans):
        if low - high < 0.5 * metrics.height():
            found.append(f"{where}: bar labels {text!r} and {other!r} run into each other")
    for low, high, text in spans:
        if low < box.left() - SLACK or high > box.right() + SLACK:
            found.append(f"{where}: bar label {text!r} is cut at the plot's edge")
    return found


def problems(window: QWidget) -> list[str]:
    """Every text on screen in ``window`` that is cut, elided or drawn over, in words."""
    found = _widget_problems(window)
    for view in _plot_views(window):
        found.extend(_plot_problems(view))
    return found


def legend_text_px(window: QWidget) -> dict[str, float]:
    """The height of each on-screen legend's text [px], by the plot's object name."""
    sizes = {}
    for view in _plot_views(window):
        scene = view.scene()
        for plot_item in (item for item in scene.items() if isinstance(item, pg.PlotItem) and item.isVisible()):
            for legend in _legends(plot_item):
                if isinstance(legend, pg.LegendItem):
                    _sample, label = legend.items[0]
                    px = label.item.sceneBoundingRect().height()
                else:
                    font = QFont()
                    font.setPointSizeF(legend.point_size)
                    px = QFontMetricsF(font).height()
                sizes[view.objectName() or type(view).__name__] = round(px, 1)
    return sizes


def scroll_area_of(widget: QWidget) -> QScrollArea | None:
    parent = widget.parentWidget()
    while parent is not None and not isinstance(parent, QScrollArea):
        parent = parent.parentWidget()
    return parent
