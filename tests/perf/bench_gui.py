"""Benchmark: parameter change to repainted window, beside a bare pyqtgraph floor; and startup.

Run:  python tests/perf/bench_gui.py [--startup-only | --no-startup] [--runs N] [--screen WxH]
      (offscreen; prints medians; ``--screen 1024x768`` runs on a projector-sized screen)

* springlab: set b on the state, which simulates, updates both plots and the
  25×25 direction field, and the event loop repaints what changed: the
  plots, the readout, the b slider and spin box, the animation.
* floor, same drawing: a bare window with two PlotWidgets of the same size
  drawing only the three curves that change (x(t), the phase trajectory,
  the field segments) from precomputed data: the samples SpringLab draws
  after thinning, painted the same way (bold lines as three one-pixel
  passes of pyqtgraph's own curve item: its data, bounds and paths are
  pyqtgraph's, only the three passes are SpringLab's). "naive" draws every sample with 3-px pens, as plain pyqtgraph
  code would.
* floor, all the same content: everything the window repaints for a change
  of b, captured from it at the two values of b the springlab bench
  alternates, shown again in bare pyqtgraph and plain Qt widgets of the same
  sizes, fonts and places: both plots with their axes, grid, legend, button
  and every visible view item (curves, markers, cursor line, dot, note), the
  readout's labels, the b slider and spin box, and the animation (as the two
  pixmaps grabbed from it). The target ratio is against this floor.
* startup: fresh processes of the interpreter running this script, from the
  first line of the process's script to the painted main window, with the
  JIT cache and the bytecode (.pyc) cache warm (one run first warms them).
  The app's start (``MainWindow(paint_first=True)``) paints the window
  before the first simulation, so two figures are printed: the first
  painted window, and the first painted window with the curves drawn (the
  held first draw on the event loop's next turn, and its paint), each timed
  to the end of that paint with the event loop run as ``app.exec()`` would.
  A third row is the constructor that draws before it returns (tests,
  scripts, the headless export), to the end of the first event-loop turn
  that paints it. The interpreter and whether scipy is importable are
  printed too: numba imports scipy at its first compile or cache load when
  it is installed (a few tenths of a second), and ``pip install .`` does
  not bring it, so a dev environment reads slower.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QEvent, QObject
from PySide6.QtWidgets import QApplication, QHBoxLayout, QWidget

REPEATS = 200
#: The working tree this file is in: its springlab is the one measured (before any installed copy).
ROOT = Path(__file__).resolve().parents[2]


class PaintCounter(QObject):
    """Counts paint events of the plots' viewports, to prove each frame was painted."""

    def __init__(self, plots) -> None:
        super().__init__()
        self.count = 0
        for plot in plots:
            plot.viewport().installEventFilter(self)

    def eventFilter(self, obj, event) -> bool:
        if event.type() == QEvent.Type.Paint:
            self.count += 1
        return False


#: CPU seconds (``time.process_time``) of every frame measured, in order, beside the wall times returned.
FRAME_CPU: list[float] = []
#: Of every frame: the wall seconds of ``change()`` alone (the state, the model, the items' new data).
FRAME_CHANGE: list[float] = []


def _frame(app: QApplication, change, counter: PaintCounter, plots: int) -> float:
    """Seconds from ``change()`` until every plot has painted the result."""
    before = counter.count
    cpu = time.process_time()
    start = time.perf_counter()
    change()
    changed = time.perf_counter()
    app.processEvents()  # scene updates, then the paints they request
    elapsed = time.perf_counter() - start
    FRAME_CPU.append(time.process_time() - cpu)
    FRAME_CHANGE.append(changed - start)
    if counter.count - before < plots:
        raise RuntimeError("a frame was not painted; the measurement would be wrong")
    return elapsed


def _settle(app: QApplication, window, timeout_s: float = 60.0) -> None:
    """Run the event loop until the window's first draw (held for its first paint and the kernels) is done."""
    deadline = time.perf_counter() + timeout_s
    while (window.solution is None or window.engine.held or window.engine.busy) and time.perf_counter() < deadline:
        app.processEvents()
        time.sleep(0.001)
    if window.solution is None:
        raise RuntimeError("the window never drew its first frame")
    app.processEvents()


def _median_ms(samples: list[float]) -> float:
    return statistics.median(samples) * 1e3


def bench_springlab(app: QApplication, workspace: str | None = None) -> tuple[float, object]:
    """A change of b to the repainted window: ``MainWindow()`` as it is built, or arranged as ``workspace``."""
    from springlab.app import MainWindow

    window = MainWindow(workspace=workspace)
    window.show()
    _settle(app, window)
    counter = PaintCounter([window.time_plot, window.phase_plot])
    samples = []
    for i in range(REPEATS):
        b = 0.2 + 0.1 * (i % 2) + 1e-4 * i  # alternate so every change is real
        samples.append(_frame(app, lambda b=b: window.state.set_value("b", b), counter, 2))
    return _median_ms(samples), window


def _recent_ms(values: list[float], count: int = REPEATS) -> float:
    """Median of the last ``count`` entries of ``FRAME_CPU`` or ``FRAME_CHANGE``, in ms."""
    return _median_ms(values[-count:])


def bench_new_law(app: QApplication, window, count: int = 60) -> tuple[float, float]:
    """A never-seen formula typed and applied with Enter, beside a change of b, alternating: median ms of each.

    Both on the Duffing law k*x + c*x**3, so the two differ only in the law being new.
    """
    from PySide6.QtWidgets import QLineEdit

    field = window.findChild(QLineEdit, "law_spring")
    counter = PaintCounter([window.time_plot, window.phase_plot])

    def type_law(i: int) -> None:
        field.setText(f"k*x + {0.1 + i / 1009!r}*x**3 - x**5/{i + 13}")
        field.returnPressed.emit()

    _frame(app, lambda: type_law(-1), counter, 2)
    laws, changes = [], []
    for i in range(count):
        laws.append(_frame(app, lambda i=i: type_law(i), counter, 2))
        b = 0.2 + 0.1 * (i % 2) + 1e-4 * i
        changes.append(_frame(app, lambda b=b: window.state.set_value("b", b), counter, 2))
    if window.state.oscillator.spring != f"k*x + {0.1 + (count - 1) / 1009!r}*x**3 - x**5/{count - 1 + 13}":
        raise RuntimeError("the typed law was not applied; the measurement would be wrong")
    return _median_ms(laws), _median_ms(changes)


def bench_constant_slider(app: QApplication, window, count: int = 60) -> tuple[float, float]:
    """The slider of a law's own constant (eps in k*x + eps*x**3) beside the slider of b: median ms of each."""
    from PySide6.QtWidgets import QSlider

    window.apply_laws(spring="k*x + eps*x**3")
    counter = PaintCounter([window.time_plot, window.phase_plot])
    eps, b = window.findChild(QSlider, "slider_eps"), window.findChild(QSlider, "slider_b")
    constants, changes = [], []
    for i in range(count):
        constants.append(_frame(app, lambda i=i: eps.setValue(520 + 3 * (i % 2) + (i % 7)), counter, 2))
        changes.append(_frame(app, lambda i=i: b.setValue(200 + 3 * (i % 2) + (i % 7)), counter, 2))
    return _median_ms(constants), _median_ms(changes)


class ThreePassCurve(pg.PlotCurveItem):
    """Bare pyqtgraph's curve, painted as SpringLab paints a bold line: three one-pixel passes.

    Only the paint is SpringLab's (``screen_curve.paint_bold``), so the floor draws the same pixels;
    its data, bounds and path are pyqtgraph's own, as a bare program would have them.
    """

    def __init__(self, *args, bold: bool = True, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.bold = bold

    def paint(self, painter, option, widget) -> None:
        from springlab.app.drawing.screen_curve import paint_bold

        view = self.getViewBox()
        if not self.bold or view is None:
            super().paint(painter, option, widget)
            return
        paint_bold(self, painter, option, widget, view.viewPixelSize())


def bench_floor(app: QApplication, window, thinned: bool) -> float:
    """The same pictures from precomputed data, in bare PlotWidgets of the same size.

    ``thinned`` draws exactly the samples SpringLab draws (the honest floor);
    otherwise every sample, as a naive pyqtgraph program would.
    """
    solution = window.solution
    if thinned:
        t, x = window.time_plot.curve.getData()
        px, pv = window.phase_plot.trajectory.getData()
    else:
        t, x, px, pv = solution.t, solution.x, solution.x, solution.v
    field_x, field_y = window.phase_plot.field.getData()
    bare = QWidget()
    layout = QHBoxLayout(bare)
    plots = []
    for source in (window.time_plot, window.phase_plot):
        plot = pg.PlotWidget(background="w")
        plot.setFixedSize(source.size())
        plot.showGrid(x=True, y=True, alpha=0.25)
        (x0, x1), (y0, y1) = source.getPlotItem().getViewBox().viewRange()
        plot.getPlotItem().getViewBox().disableAutoRange()
        plot.setRange(xRange=(x0, x1), yRange=(y0, y1), padding=0)
        layout.addWidget(plot)
        plots.append(plot)
    if thinned:
        # The same drawing as SpringLab's (bold = three 1-px passes), no computing.
        curve = ThreePassCurve(pen=pg.mkPen("#0072B2", width=1))
        trajectory = ThreePassCurve(pen=pg.mkPen("#0072B2", width=1))
    else:
        curve = pg.PlotCurveItem(pen=pg.mkPen("#0072B2", width=3))
        trajectory = pg.PlotCurveItem(pen=pg.mkPen("#0072B2", width=3))
    field = pg.PlotCurveItem(connect="pairs", pen=pg.mkPen((64, 64, 64, 150), width=1))
    plots[0].addItem(curve)
    plots[1].addItem(field)
    plots[1].addItem(trajectory)
    bare.show()
    app.processEvents()
    counter = PaintCounter(plots)
    variants = [(x, px, pv), (x * 0.999, px * 0.999, pv * 0.999)]

    def change(x, px, pv) -> None:
        curve.setData(t, x, skipFiniteCheck=True)
        trajectory.setData(px, pv, skipFiniteCheck=True)
        field.setData(field_x, field_y, connect="pairs", skipFiniteCheck=True)

    samples = [_frame(app, lambda i=i: change(*variants[i % 2]), counter, 2) for i in range(REPEATS)]
    bare.close()
    return _median_ms(samples)


#: The values of b the springlab bench alternates between (``bench_springlab``), without its small drift.
B_VARIANTS = (0.2, 0.3)


def _same(a, b) -> bool:
    """Whether two captured states are equal (arrays compared by value, NaN equal to NaN)."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (isinstance(a, np.ndarray) and isinstance(b, np.ndarray) and a.shape == b.shape
                and bool(np.array_equal(a, b, equal_nan=True)))
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)):
        return isinstance(b, (list, tuple)) and len(a) == len(b) and all(map(_same, a, b))
    return a == b


def _item_state(item) -> dict:
    """What a view item shows: its visibility, stacking and data, in copies the window cannot change."""
    from PySide6.QtCore import QPointF, QRectF
    from PySide6.QtGui import QBrush, QColor, QPen
    from PySide6.QtWidgets import QGraphicsEllipseItem

    state = {"visible": item.isVisible(), "z": item.zValue()}
    if isinstance(item, pg.PlotCurveItem):  # ScreenCurve too
        x, y = item.getData()
        state["x"] = np.array([] if x is None else x, dtype=float)
        state["y"] = np.array([] if y is None else y, dtype=float)
        state["finite"] = bool(np.isfinite(state["x"]).all() and np.isfinite(state["y"]).all())
        state["pen"] = QPen(item.opts["pen"])
    elif isinstance(item, pg.ScatterPlotItem):
        state["spots"] = [{"pos": (p.pos().x(), p.pos().y()), "size": p.size(), "symbol": p.symbol(),
                           "pen": QPen(p.pen()), "brush": QBrush(p.brush())} for p in item.points()]
    elif isinstance(item, pg.TextItem):
        state["html"] = item.textItem.toHtml()
        state["colour"] = QColor(item.color)
        state["pos"] = QPointF(item.pos())
    elif isinstance(item, pg.InfiniteLine):
        state["value"] = float(item.value())
        state["pen"] = QPen(item.pen)
    elif isinstance(item, QGraphicsEllipseItem):  # the playback dot
        state["pos"] = QPointF(item.pos())
        state["rect"] = QRectF(item.rect())
        state["pen"] = QPen(item.pen())
        state["brush"] = QBrush(item.brush())
    elif item.isVisible():
        raise RuntimeError(f"the same-content floor has no plain equivalent of {type(item).__name__}; "
                           "its figure would not be the same content")
    return state


def _plain_item(item, source_view: pg.ViewBox, view: pg.ViewBox):
    """A plain pyqtgraph or Qt item drawn as ``item`` is, put in ``view`` where ``item`` is in ``source_view``."""
    from PySide6.QtWidgets import QGraphicsEllipseItem

    from springlab.app.drawing.screen_curve import ScreenCurve

    if isinstance(item, ScreenCurve):
        # Bold lines are three one-pixel passes, of the samples SpringLab drew (already thinned).
        clone = ThreePassCurve(pen=item.opts["pen"], connect=item.opts["connect"], antialias=item.opts["antialias"],
                               bold=item.bold)
    elif isinstance(item, pg.PlotCurveItem):
        clone = pg.PlotCurveItem(pen=item.opts["pen"], connect=item.opts["connect"], antialias=item.opts["antialias"])
    elif isinstance(item, pg.ScatterPlotItem):
        clone = pg.ScatterPlotItem(pxMode=item.opts["pxMode"], antialias=item.opts["antialias"])
    elif isinstance(item, pg.TextItem):
        clone = pg.TextItem(anchor=(item.anchor.x(), item.anchor.y()), fill=item.fill, border=item.border)
        clone.setFont(item.textItem.font())
    elif isinstance(item, pg.InfiniteLine):
        clone = pg.InfiniteLine(angle=item.angle, movable=False)
    else:
        clone = QGraphicsEllipseItem()
        clone.setFlags(item.flags())
    if item.parentItem() is source_view:
        clone.setParentItem(view)  # in the view's pixels (an overlay note), not in its data
    else:
        view.addItem(clone, ignoreBounds=item not in source_view.addedItems)
    return clone


def _show_item(clone, state: dict) -> None:
    """Make ``clone`` show ``state`` (one of ``_item_state``'s)."""

    clone.setVisible(state["visible"])
    clone.setZValue(state["z"])
    if isinstance(clone, pg.PlotCurveItem):
        clone.setPen(state["pen"])
        clone.setData(state["x"], state["y"], skipFiniteCheck=state["finite"])
    elif isinstance(clone, pg.ScatterPlotItem):
        clone.setData(spots=state["spots"])
    elif isinstance(clone, pg.TextItem):
        clone.setHtml(state["html"])
        clone.setColor(state["colour"])
        clone.setPos(state["pos"])
    elif isinstance(clone, pg.InfiniteLine):
        clone.setPen(state["pen"])
        clone.setValue(state["value"])
    else:
        clone.setRect(state["rect"])
        clone.setPen(state["pen"])
        clone.setBrush(state["brush"])
        clone.setPos(state["pos"])


def _view_items(view: pg.ViewBox) -> list:
    """The items a ViewBox draws: those added to it (``addedItems``, then those added without their bounds),
    and those put on the view itself, in its pixels; not the view's own background, border and zoom box."""
    own = {view.childGroup, view.background, view.borderRect, view.rbScaleBox}
    items = list(view.addedItems)
    items += [item for item in view.childGroup.childItems() if item not in items]
    items += [item for item in view.childItems() if item not in own and item not in items]
    return items


def _capture(app: QApplication, window) -> list[dict]:
    """What the window shows at each of ``B_VARIANTS``: every view item's state, the ranges, the widgets' values."""
    from PySide6.QtWidgets import QDoubleSpinBox, QLabel, QSlider

    from springlab.app.views.phase_legend import PhaseLegend

    readout = window.findChild(QWidget, "readout")
    slider, spin = window.findChild(QSlider, "slider_b"), window.findChild(QDoubleSpinBox, "param_b")
    animation = window.findChild(QWidget, "animation_view")
    before = window.state.value("b")
    variants = []
    for b in B_VARIANTS:
        window.state.set_value("b", b)
        for _ in range(3):
            app.processEvents()
        plots = []
        for source in (window.time_plot, window.phase_plot):
            view = source.getPlotItem().getViewBox()
            layout = source.getPlotItem().layout
            legends = [layout.itemAt(i) for i in range(layout.count()) if isinstance(layout.itemAt(i), PhaseLegend)]
            plots.append({"range": [list(r) for r in view.viewRange()],
                          "items": {id(item): (item, _item_state(item)) for item in _view_items(view)},
                          "legend": tuple(legends[0].entries) if legends else ()})
        variants.append({
            "plots": plots,
            "labels": {label.objectName(): (label.text(), label.isVisible())
                       for label in readout.findChildren(QLabel)},
            "slider": slider.value(),
            "spin": spin.value(),
            "animation": animation.grab() if animation.isVisible() else None,  # a workspace may hide it
        })
    window.state.set_value("b", before)
    app.processEvents()
    return variants


def _plain_plot(source, parent: QWidget, window, variants: list[dict], index: int, theme) -> tuple:
    """A bare PlotWidget like ``source`` (size, place, range, grid, axes, legend, buttons), with plain items.

    Returns the plot and the changes between variants: callables taking the variant's number.
    """
    from PySide6.QtCore import QPoint
    from PySide6.QtWidgets import QAbstractButton, QLabel, QToolButton

    from springlab.app.views.phase_legend import TEXT_SCALE, PhaseLegend

    plot = pg.PlotWidget(parent, background=source.backgroundBrush().color())
    plot.setFixedSize(source.size())
    plot.move(source.mapTo(window, QPoint(0, 0)))
    item, source_item = plot.getPlotItem(), source.getPlotItem()
    item.hideButtons()
    view, source_view = item.getViewBox(), source_item.getViewBox()
    view.setBorder(source_view.border)
    view.setBackgroundColor(source_view.state["background"])
    view.disableAutoRange()
    for name in ("left", "bottom", "top", "right"):
        axis, source_axis = item.getAxis(name), source_item.getAxis(name)
        item.showAxis(name, source_axis.isVisible())
        axis.style = {k: list(v) if isinstance(v, list) else v for k, v in source_axis.style.items()}
        axis.setTickFont(source_axis.style["tickFont"])
        axis.setPen(source_axis.pen())
        axis.setTextPen(source_axis.textPen())
        axis.setGrid(source_axis.grid)
        if source_axis.fixedWidth is not None:
            axis.setWidth(source_axis.fixedWidth)
        if source_axis.fixedHeight is not None:
            axis.setHeight(source_axis.fixedHeight)
        axis.label.setFont(source_axis.label.font())
        axis.setLabel(source_axis.labelText, units=source_axis.labelUnits, unitPrefix=source_axis.labelUnitPrefix,
                      **source_axis.labelStyle)
        axis.showLabel(source_axis.label.isVisible())
        axis.resizeEvent(None)  # places the label for its font, as a resize would
    changes = []
    layout = source_item.layout
    for i in range(layout.count()):
        entry = layout.itemAt(i)
        if isinstance(entry, PhaseLegend):
            # The same PhaseLegend class, not a pg.LegendItem: that one floats inside the view with 20 px
            # samples, while this one takes the title row (so the view has the source's size) and paints
            # its box, samples and names itself, from the entries copied here.
            legend = PhaseLegend(item)
            legend.set_theme(theme)
            legend.set_point_size(entry.point_size / TEXT_SCALE)
            entries = [variant["plots"][index]["legend"] for variant in variants]
            legend.set_entries(list(entries[0]))
            if entries[0] != entries[1]:
                changes.append(lambda k, legend=legend, entries=entries: legend.set_entries(list(entries[k])))
        elif isinstance(entry, pg.LabelItem) and entry.isVisible():
            item.setTitle(entry.text)
        elif not isinstance(entry, (pg.ViewBox, pg.AxisItem, pg.LabelItem)):
            raise RuntimeError(f"the same-content floor has no plain equivalent of {type(entry).__name__}")
    for child in source.children():
        if not isinstance(child, QWidget) or child is source.viewport() or not child.isVisible():
            continue
        if isinstance(child, QAbstractButton):
            button = QToolButton(plot)
            button.setText(child.text())
            button.setIcon(child.icon())
            button.setCheckable(child.isCheckable())
            button.setChecked(child.isChecked())
            if isinstance(child, QToolButton):
                button.setToolButtonStyle(child.toolButtonStyle())
                button.setAutoRaise(child.autoRaise())
            clone = button
        elif isinstance(child, QLabel):
            clone = QLabel(child.text(), plot)
        elif child.objectName().startswith("qt_scrollarea"):
            continue
        else:
            raise RuntimeError(f"the same-content floor has no plain equivalent of {type(child).__name__}")
        clone.setFont(child.font())
        clone.setGeometry(child.geometry())
    ranges = [variant["plots"][index]["range"] for variant in variants]

    def show_range(k: int) -> None:
        (x0, x1), (y0, y1) = ranges[k]
        plot.setRange(xRange=(x0, x1), yRange=(y0, y1), padding=0)

    show_range(0)
    if not _same(ranges[0], ranges[1]):
        changes.append(show_range)
    # Every item visible in either variant, in the source's order (the same stacking among equal z).
    keys = list(variants[-1]["plots"][index]["items"])
    keys += [key for key in variants[0]["plots"][index]["items"] if key not in keys]
    for key in keys:
        found = [variant["plots"][index]["items"].get(key) for variant in variants]
        shown, known = next(f for f in found if f is not None)
        states = [f[1] if f is not None else {**known, "visible": False} for f in found]  # absent: hidden
        if not any(state["visible"] for state in states):
            continue
        clone = _plain_item(shown, source_view, view)
        _show_item(clone, states[0])
        if not _same(states[0], states[1]):
            changes.append(lambda k, clone=clone, states=states: _show_item(clone, states[k]))
    return plot, changes


def bench_floor_same_content(app: QApplication, window) -> float:
    """All that the window repaints for a change of b, shown again in bare pyqtgraph and Qt: median ms."""
    frame, bare = same_content_floor(app, window)
    samples = [frame(i) for i in range(REPEATS)]
    bare.close()
    bare.deleteLater()
    return _median_ms(samples)


def bench_interleaved(app: QApplication, window, rounds: int = 10, block: int = 20) -> tuple[float, float]:
    """SpringLab's change of b and the same-content floor in alternating blocks of ``block`` frames: median ms
    of each. On a shared machine the load then weighs on both alike, where back-to-back runs of 200 frames
    can each meet a different load."""
    frame, bare = same_content_floor(app, window)
    counter = PaintCounter([window.time_plot, window.phase_plot])
    ours, floor, cpu_ours, cpu_floor = [], [], [], []
    for r in range(rounds):
        for i in range(block):
            b = 0.2 + 0.1 * (i % 2) + 1e-4 * (r * block + i)
            ours.append(_frame(app, lambda b=b: window.state.set_value("b", b), counter, 2))
            cpu_ours.append(FRAME_CPU[-1])
        for i in range(block):
            floor.append(frame(r * block + i))
            cpu_floor.append(FRAME_CPU[-1])
    bare.close()
    bare.deleteLater()
    INTERLEAVED_CPU[:] = [_median_ms(cpu_ours), _median_ms(cpu_floor)]
    return _median_ms(ours), _median_ms(floor)


#: CPU ms (SpringLab, floor) of the last ``bench_interleaved``.
INTERLEAVED_CPU: list[float] = []


def same_content_floor(app: QApplication, window):
    """All that the window repaints for a change of b, from data captured from it, in bare pyqtgraph and Qt.

    The window is set to each of ``B_VARIANTS`` and everything it shows is read back; a bare window of
    the same size then shows it again, each piece where the window has it: both plots (size, range,
    grid, axes, legend, the Measure button, and a plain equivalent of every visible view item with the
    same data, pens and symbols), the readout's labels (their texts and fonts), the b slider and spin
    box in a group box like the parameter panel's, and the animation. The animation is a QLabel
    showing the two pixmaps ``grab()`` took of the window's animation view: the cheapest way to show
    the same pixels. Each frame switches to the other variant, changing only what differs between the
    two (as the window changes only what b changes), and is timed as the other floors are. Returns
    ``(frame, bare)``: ``frame(i)`` shows and times frame ``i``; ``bare`` is the shown window.
    """
    from PySide6.QtCore import QPoint
    from PySide6.QtWidgets import QDoubleSpinBox, QGroupBox, QLabel, QSlider

    variants = _capture(app, window)
    bare = QWidget()
    bare.setFixedSize(window.size())
    plots, changes = [], []
    for index, source in enumerate((window.time_plot, window.phase_plot)):
        plot, plot_changes = _plain_plot(source, bare, window, variants, index, window.theme)
        plots.append(plot)
        changes += plot_changes

    readout = window.findChild(QWidget, "readout")
    panel = QWidget(bare)
    panel.setFixedSize(readout.size())
    panel.move(readout.mapTo(window, QPoint(0, 0)))
    for source in readout.findChildren(QLabel):
        label = QLabel(panel)
        label.setFont(source.font())
        label.setStyleSheet(source.styleSheet())
        label.setAlignment(source.alignment())
        label.setGeometry(source.geometry())
        texts = [variant["labels"][source.objectName()] for variant in variants]

        def show_label(k: int, label=label, texts=texts) -> None:
            label.setText(texts[k][0])
            label.setVisible(texts[k][1])

        show_label(0)
        if texts[0] != texts[1]:
            changes.append(show_label)

    slider, spin = window.findChild(QSlider, "slider_b"), window.findChild(QDoubleSpinBox, "param_b")
    source_group = slider.parentWidget()
    # The panel scrolls: a plain widget where its viewport is clips the group box as the viewport does.
    source_clip = source_group.parentWidget()
    while source_clip is not window and source_clip.objectName() != "qt_scrollarea_viewport":
        source_clip = source_clip.parentWidget()
    clip = QWidget(bare)
    clip.setFixedSize(source_clip.size())
    clip.move(source_clip.mapTo(window, QPoint(0, 0)))
    group = QGroupBox(source_group.title() if isinstance(source_group, QGroupBox) else "", clip)
    group.setFont(source_group.font())
    group.setFixedSize(source_group.size())
    group.move(source_group.mapTo(source_clip, QPoint(0, 0)))
    bare_slider = QSlider(slider.orientation(), group)
    bare_slider.setRange(slider.minimum(), slider.maximum())
    bare_spin = QDoubleSpinBox(group)
    bare_spin.setDecimals(spin.decimals())
    bare_spin.setRange(spin.minimum(), spin.maximum())
    bare_spin.setSingleStep(spin.singleStep())
    bare_spin.setPrefix(spin.prefix())
    bare_spin.setSuffix(spin.suffix())
    for clone, source in ((bare_slider, slider), (bare_spin, spin)):
        clone.setFont(source.font())
        clone.setFixedSize(source.size())
        clone.move(source.mapTo(source_group, QPoint(0, 0)))
    values = [(variant["slider"], variant["spin"]) for variant in variants]

    def show_values(k: int) -> None:
        bare_slider.setValue(values[k][0])
        bare_spin.setValue(values[k][1])

    show_values(0)
    if values[0] != values[1]:
        changes.append(show_values)

    source_animation = window.findChild(QWidget, "animation_view")
    if source_animation.isVisible():
        animation = QLabel(bare)
        animation.setFixedSize(source_animation.size())
        animation.move(source_animation.mapTo(window, QPoint(0, 0)))
        pixmaps = [variant["animation"] for variant in variants]
        animation.setPixmap(pixmaps[0])
        changes.append(lambda k: animation.setPixmap(pixmaps[k]))

    bare.show()
    app.processEvents()
    counter = PaintCounter(plots)

    def change(k: int) -> None:
        for apply in changes:
            apply(k)

    def frame(i: int) -> float:
        """Frame ``i`` (variant 0 is shown: frame 0 switches to variant 1), timed: seconds."""
        return _frame(app, lambda: change((i + 1) % 2), counter, 2)

    return frame, bare


def bench_seeds(app: QApplication, window, count: int = 20) -> float | None:
    """With ``count`` seeded trajectories: parameter change to repaint (needs seeds support)."""
    seeds = getattr(window, "seeds", None)
    if seeds is None:
        return None
    rng = np.random.default_rng(1)
    for x, v in rng.uniform(-2, 2, size=(count, 2)):
        seeds.add(float(x), float(v))
    app.processEvents()
    counter = PaintCounter([window.time_plot, window.phase_plot])
    samples = []
    for i in range(REPEATS):
        b = 0.2 + 0.1 * (i % 2) + 1e-4 * i
        samples.append(_frame(app, lambda b=b: window.state.set_value("b", b), counter, 2))
    return _median_ms(samples)


#: When a window's first paint is done: a paint starts with the window's Paint event, and a queued call
#: posted then is delivered after that paint and its flush to the screen. Shared by both startup scripts.
PAINT_CLOCK = """class PaintClock(QObject):
    painted = Signal()

    def __init__(self, window):
        super().__init__()
        self.window = window
        self.at = None
        self.armed = False
        self.painted.connect(self._stamp, Qt.ConnectionType.QueuedConnection)
        window.installEventFilter(self)

    def eventFilter(self, obj, event):
        if obj is self.window and event.type() == QEvent.Type.Paint and not self.armed:
            self.armed = True
            self.painted.emit()
        return False

    def _stamp(self):
        self.at = time.perf_counter() - start
"""

STARTUP_SCRIPT = """
import time
start = time.perf_counter()
import os
os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
from springlab.cli import _application
app = _application()  # the app's own QApplication set-up: names, icon, pyqtgraph options
from PySide6.QtCore import QEvent, QObject, Qt, Signal
from springlab.app import MainWindow


PAINT_CLOCK

window = MainWindow(paint_first=PAINT_FIRST)
clock = PaintClock(window)
drawn = []  # a paint_first window says when its held first draw is painted
window.first_drawn.connect(lambda: drawn.append(time.perf_counter() - start))
window.show()  # then the event loop, as app.exec() would run it
while clock.at is None or (PAINT_FIRST and not drawn):
    app.processEvents()
print(clock.at, drawn[0] if PAINT_FIRST else clock.at)
"""
STARTUP_SCRIPT = STARTUP_SCRIPT.replace("PAINT_CLOCK", PAINT_CLOCK)


BARE_STARTUP_SCRIPT = """
import time
start = time.perf_counter()
import os
os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QEvent, QObject, Qt, Signal
from PySide6.QtWidgets import QApplication, QHBoxLayout, QMainWindow, QWidget

app = QApplication([])
pg.setConfigOptions(antialias=True)
t = np.linspace(0.0, 12 * np.pi, 5001)
x = 3.0 * np.exp(-0.15 * t) * np.cos(t) + 0.1 * np.sin(3 * t)  # curves of the same size as the app's first
v = np.gradient(x, t)
window = QMainWindow()
central = QWidget()
row = QHBoxLayout(central)
for xs, ys, bottom, left in ((t, x, "t [s]", "x [m]"), (x, v, "x [m]", "v [m/s]")):
    plot = pg.PlotWidget()
    plot.setLabel("bottom", bottom)
    plot.setLabel("left", left)
    plot.showGrid(x=True, y=True, alpha=0.25)
    plot.plot(xs, ys, pen=pg.mkPen("#0072B2", width=2))
    row.addWidget(plot)
window.setCentralWidget(central)
screen = app.primaryScreen().availableGeometry()  # the size SpringLab's window takes on this screen
window.resize(min(screen.width(), 1600), min(screen.height(), 1000))


PAINT_CLOCK

clock = PaintClock(window)
window.show()
while clock.at is None:
    app.processEvents()
print(clock.at, clock.at)
"""
BARE_STARTUP_SCRIPT = BARE_STARTUP_SCRIPT.replace("PAINT_CLOCK", PAINT_CLOCK)


#: ``pip install .`` brings no scipy, and numba imports it at its first call when it is there: the startup runs
#: hide it (as an installed app has it), unless --with-scipy.
HIDE_SCIPY = "import sys\nsys.modules['scipy'] = None\n"


def _run(script: str, env: dict | None = None) -> tuple[str, float]:
    """The last line a fresh process prints, and the CPU seconds it used (its threads included)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run([sys.executable, "-c", script], check=True, capture_output=True, text=True, env=env,
                         cwd=ROOT)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return out.stdout.strip().splitlines()[-1], cpu


def _bare_startup_run(prefix: str) -> tuple[float, float]:
    line, cpu = _run(prefix + BARE_STARTUP_SCRIPT)
    return float(line.split()[0]), cpu


def _startup_run(paint_first: bool, prefix: str = "") -> tuple[float, float, float]:
    script = prefix + STARTUP_SCRIPT.replace("PAINT_FIRST", str(paint_first))
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, (str(ROOT), os.environ.get("PYTHONPATH"))))}
    env.pop("PYTHONDONTWRITEBYTECODE", None)  # an installed package has its .pyc; compiling each run is ~0.15 s
    line, cpu = _run(script, env)
    painted, curves = line.split()
    return float(painted), float(curves), cpu


def bench_startup(runs: int = 7, with_scipy: bool = False) -> dict[str, tuple[float, float, float]]:
    """Median, min and max seconds of each startup figure over ``runs`` fresh processes (runs alternate)."""
    prefix = "" if with_scipy else HIDE_SCIPY
    _startup_run(True, prefix)  # warm the JIT cache and the file cache
    _bare_startup_run(prefix)
    samples: dict[str, list[float]] = {"first": [], "curves": [], "sync": [], "bare": [], "curves_cpu": [],
                                       "bare_cpu": []}
    for _ in range(runs):
        painted, curves, cpu = _startup_run(True, prefix)
        samples["first"].append(painted)
        samples["curves"].append(curves)
        samples["curves_cpu"].append(cpu)
        samples["sync"].append(_startup_run(False, prefix)[0])
        bare, bare_cpu = _bare_startup_run(prefix)
        samples["bare"].append(bare)
        samples["bare_cpu"].append(bare_cpu)
    return {key: (statistics.median(v), min(v), max(v)) for key, v in samples.items()}


def describe_interpreter() -> list[str]:
    """Which Python and environment the startup runs in, and whether numba will find scipy there."""
    import importlib.metadata
    import importlib.util

    def version(name: str) -> str:
        try:
            return importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            return "-"

    in_venv = sys.prefix != sys.base_prefix
    scipy = importlib.util.find_spec("scipy") is not None
    libraries = ", ".join(f"{name} {version(name)}" for name in ("numpy", "numba", "PySide6-Essentials", "PySide6",
                                                                 "pyqtgraph"))
    return [
        f"interpreter: {sys.executable} (Python {sys.version.split()[0]}, "
        f"{'virtual environment ' + sys.prefix if in_venv else 'no virtual environment'})",
        f"libraries: {libraries}; springlab from {ROOT}",
        "bytecode: the runs write and reuse .pyc files, as an installed package has them"
        + (" (PYTHONDONTWRITEBYTECODE is set here: cleared for the runs)" if os.environ.get("PYTHONDONTWRITEBYTECODE")
           else ""),
        "scipy importable: " + ("yes: numba imports it at its first call, so this startup is slower than "
                                "a `pip install .` (which brings no scipy)" if scipy else
                                "no, as after `pip install .`"),
    ]


def print_startup(runs: int, with_scipy: bool = False) -> None:
    for line in describe_interpreter():
        print(line)
    figures = bench_startup(runs, with_scipy)
    print(f"startup with a warm JIT cache, {runs} fresh processes each, seconds "
          f"({'scipy importable' if with_scipy else 'scipy hidden, as pip install . has it'}):")
    print(f"{'case':<56}{'median':>8}{'min':>8}{'max':>8}{'target':>10}")
    rows = (("bare", "bare pyqtgraph window painting two plots (the floor)", ""),
            ("first", "first painted window (the app: curves follow)", ""),
            ("curves", "first painted window with the curves drawn", "<= 1.5x"),
            ("sync", "MainWindow() that draws first, its first turn painted", ""),
            ("bare_cpu", "  CPU of the bare pyqtgraph process", ""),
            ("curves_cpu", "  CPU of the app process to its curves", ""))
    for key, label, target in rows:
        median, low, high = figures[key]
        print(f"{label:<56}{median:>8.3f}{low:>8.3f}{high:>8.3f}{target:>10}")
    print(f"{'ratio: curves drawn / bare pyqtgraph floor, wall':<56}"
          f"{figures['curves'][0] / figures['bare'][0]:>8.2f}{'':>16}{'<= 1.5':>10}")
    print(f"{'ratio: the same, CPU':<56}{figures['curves_cpu'][0] / figures['bare_cpu'][0]:>8.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--startup-only", action="store_true", help="only the startup figures (no redraw bench)")
    parser.add_argument("--no-startup", action="store_true", help="only the redraw bench (no startup figures)")
    parser.add_argument("--runs", type=int, default=7, help="fresh processes per startup figure (default 7)")
    parser.add_argument("--with-scipy", action="store_true", help="let numba import scipy, as a dev environment does")
    parser.add_argument("--screen", metavar="WxH", type=_screen_size,
                        help="run offscreen on a screen of this size, e.g. 1024x768 (a projector)")
    parser.add_argument("--workspace", metavar="KEY",
                        help="arrange the window as this workspace (e.g. phase_plane, the app's first); "
                             "default: MainWindow() as it is built")
    args = parser.parse_args()
    sys.path.insert(0, str(ROOT))
    with tempfile.TemporaryDirectory() as folder:
        if args.screen:
            _use_screen(*args.screen, Path(folder))
        if args.startup_only:
            print_startup(args.runs, args.with_scipy)
            return
        run(args)


def _screen_size(text: str) -> tuple[int, int]:
    """``WxH`` as (width, height) in pixels."""
    try:
        width, height = (int(part) for part in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"not WxH: {text!r}") from None
    if width <= 0 or height <= 0:
        raise argparse.ArgumentTypeError(f"not a screen size: {text!r}")
    return width, height


def _use_screen(width: int, height: int, folder: Path) -> None:
    """Make the offscreen platform have one screen of ``width`` x ``height`` (96 dpi, no scaling).

    The platform reads its screens from a JSON file named in ``QT_QPA_PLATFORM``, when the
    QApplication is created: so before it, here and in the startup runs (which inherit the variable).
    """
    if QApplication.instance() is not None:
        raise RuntimeError("--screen must be set before the QApplication exists")
    config = folder / "screen.json"
    screen = {"name": "bench", "x": 0, "y": 0, "width": width, "height": height,
              "logicalDpi": 96, "logicalBaseDpi": 96, "dpr": 1}
    config.write_text(json.dumps({"screens": [screen]}))
    os.environ["QT_QPA_PLATFORM"] = f"offscreen:configfile={config}"


def run(args: argparse.Namespace) -> None:
    """The redraw bench, and the startup figures unless ``--no-startup``."""
    app = QApplication.instance() or QApplication([])
    from springlab.pg_setup import configure_pyqtgraph

    configure_pyqtgraph()  # the app's own drawing options (antialiasing)
    ours, window = bench_springlab(app, args.workspace)
    ours_cpu, ours_change = _recent_ms(FRAME_CPU), _recent_ms(FRAME_CHANGE)
    floor = bench_floor(app, window, thinned=True)
    floor_cpu = _recent_ms(FRAME_CPU)
    naive = bench_floor(app, window, thinned=False)
    naive_cpu = _recent_ms(FRAME_CPU)
    same = bench_floor_same_content(app, window)
    same_cpu = _recent_ms(FRAME_CPU)
    size, screen = window.size(), app.primaryScreen().size()
    layout = f"workspace {args.workspace}" if args.workspace else "MainWindow() as built"
    print(f"window {size.width()}x{size.height()} ({layout}) on a {screen.width()}x{screen.height()} screen, "
          f"25x25 field, {len(window.solution) - 1} steps, median of {REPEATS}")
    print(f"{'case':<52}{'median ms':>12}{'CPU ms':>8}{'target':>12}")
    print(f"{'naive: bare pyqtgraph, all samples, 3px pens':<52}{naive:>12.2f}{naive_cpu:>8.2f}{'':>12}")
    print(f"{'floor: bare pyqtgraph, same drawing, no model':<52}{floor:>12.2f}{floor_cpu:>8.2f}{'':>12}")
    print(f"{'floor: bare pyqtgraph + Qt, all the same content':<52}{same:>12.2f}{same_cpu:>8.2f}{'':>12}")
    print(f"{'springlab: parameter change -> repaint':<52}{ours:>12.2f}{ours_cpu:>8.2f}{'<= 16':>12}")
    print(f"{'  of it: the change (state, model, new data)':<52}{ours_change:>12.2f}{'':>8}{'':>12}")
    print(f"{'  of it: painting what changed':<52}{ours - ours_change:>12.2f}{'':>8}{'':>12}")
    print(f"{'ratio springlab / floor':<52}{ours / floor:>12.2f}{ours_cpu / floor_cpu:>8.2f}{'':>12}")
    print(f"{'ratio springlab / same-content floor':<52}{ours / same:>12.2f}{ours_cpu / same_cpu:>8.2f}"
          f"{'<= 1.3':>12}")
    mixed_ours, mixed_floor = bench_interleaved(app, window)
    mixed_cpu_ours, mixed_cpu_floor = INTERLEAVED_CPU
    print(f"{'interleaved, 10 x 20 frames each: springlab':<52}{mixed_ours:>12.2f}{mixed_cpu_ours:>8.2f}{'':>12}")
    print(f"{'  beside: same-content floor':<52}{mixed_floor:>12.2f}{mixed_cpu_floor:>8.2f}{'':>12}")
    print(f"{'  ratio, interleaved':<52}{mixed_ours / mixed_floor:>12.2f}{mixed_cpu_ours / mixed_cpu_floor:>8.2f}"
          f"{'<= 1.3':>12}")
    seeds = bench_seeds(app, window)
    if seeds is not None:
        print(f"{'springlab with 20 seeds: change -> repaint':<52}{seeds:>12.2f}{'<= 33':>12}")
    new_law, change_b = bench_new_law(app, window)
    print(f"{'a new formula law (Enter) -> repaint':<52}{new_law:>12.2f}{'<= 5x b':>12}")
    print(f"{'  beside: a change of b -> repaint':<52}{change_b:>12.2f}{'':>12}")
    print(f"{'  ratio new law / change of b':<52}{new_law / change_b:>12.2f}{'<= 5':>12}")
    constant, slider_b = bench_constant_slider(app, window)
    print(f"{'slider of a constant eps -> repaint':<52}{constant:>12.2f}{'~ b':>12}")
    print(f"{'  beside: slider of b -> repaint':<52}{slider_b:>12.2f}{'':>12}")
    window.close()
    if not args.no_startup:
        print()
        print_startup(args.runs, args.with_scipy)


if __name__ == "__main__":
    main()
