"""CurveBundle: many lines in one item, drawn with the pixels of one curve item per line."""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
import pytest
from gui import assert_painted_inside, shown_plot
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QColor, QHelpEvent, QMouseEvent
from PySide6.QtWidgets import QApplication, QToolTip

from springlab.app.drawing.curve_bundle import HOVER_PX, CurveBundle, Polyline
from springlab.app.drawing.screen_curve import ScreenCurve

COLOURS = ("#d55e00", "#0072b2", "#009e73")


@pytest.fixture
def plot(qtbot):
    return shown_plot(qtbot, axes=False)


def _lines() -> list[tuple[np.ndarray, np.ndarray, object]]:
    """Three crossing loops, one dashed, with far more samples than pixels."""
    t = np.linspace(0.0, 2 * np.pi, 3000)
    return [
        (1.2 * np.cos(t), 0.9 * np.sin(3 * t), pg.mkPen(COLOURS[0], width=1)),
        (0.8 * np.cos(2 * t), 1.1 * np.sin(t), pg.mkPen(COLOURS[1], width=1, style=Qt.PenStyle.DashLine)),
        (np.linspace(-1.8, 1.8, len(t)), 0.5 * np.sin(5 * t), pg.mkPen(COLOURS[2], width=1)),
    ]


def _bundle(plot, bold: bool = False) -> CurveBundle:
    bundle = CurveBundle(min_px=2.5, bold=bold)
    bundle.attach(plot.getPlotItem().getViewBox())
    plot.addItem(bundle)
    bundle.set_lines({i: Polyline(x, y, pen, f"line {i}") for i, (x, y, pen) in enumerate(_lines())})
    return bundle


def _grab(plot, qtbot):
    plot.viewport().update()
    qtbot.wait(50)
    return plot.grab().toImage()


@pytest.mark.parametrize("bold", [False, True])
@pytest.mark.parametrize("antialias", [False, True])
def test_a_bundle_paints_the_pixels_of_one_curve_item_per_line(plot, qtbot, monkeypatch, bold, antialias):
    monkeypatch.setitem(pg.CONFIG_OPTIONS, "antialias", antialias)
    curves = []
    for x, y, pen in _lines():
        curve = ScreenCurve(pen=pen, min_px=2.5, bold=bold)
        curve.attach(plot.getPlotItem().getViewBox())
        plot.addItem(curve)
        curve.set_samples(x, y)
        curves.append(curve)
    separate = _grab(plot, qtbot)
    for curve in curves:
        plot.removeItem(curve)
    blank = _grab(plot, qtbot)
    bundle = _bundle(plot, bold)
    together = _grab(plot, qtbot)
    assert together != blank
    assert together == separate
    for curve, line in zip(curves, bundle.lines.values(), strict=True):
        np.testing.assert_array_equal(line.drawn, curve.drawn)


def test_every_pixel_a_bold_bundle_paints_lies_inside_its_rect(plot, qtbot, monkeypatch):
    """A rect smaller than the paint leaves trails on screen when the lines move."""
    monkeypatch.setitem(pg.CONFIG_OPTIONS, "antialias", False)
    bundle = _bundle(plot, bold=True)
    image = _grab(plot, qtbot)
    pixels = np.array([[QColor(image.pixel(i, j)).lightness() < 240 for i in range(image.width())]
                       for j in range(image.height())])
    assert pixels.sum() > 300
    assert_painted_inside(plot, bundle, pixels)
    bold_width = bundle.boundingRect().width()
    bundle.bold = False  # not bold: the passes' pixel is outside the rect
    assert bundle.boundingRect().width() < bold_width


def test_lines_given_again_keep_their_paths_and_a_zoom_thins_them_again(plot, qtbot):
    bundle = _bundle(plot)
    paths = [line.path for line in bundle.lines.values()]
    drawn = [len(line.drawn) for line in bundle.lines.values()]
    bundle.set_lines(bundle.lines)
    assert [line.path for line in bundle.lines.values()] == paths
    plot.setRange(xRange=(-0.5, 0.5), yRange=(-0.4, 0.4), padding=0)  # zoomed in: more samples are far apart
    assert all(line.path is not old for line, old in zip(bundle.lines.values(), paths, strict=True))
    assert all(len(line.drawn) > n for line, n in zip(bundle.lines.values(), drawn, strict=True))
    bundle.max_points = 200
    bundle.set_lines(bundle.lines)  # a new cap is a new scale
    assert all(len(line.drawn) <= 200 for line in bundle.lines.values())


def test_an_empty_bundle_is_hidden_and_a_break_is_never_joined(plot):
    bundle = _bundle(plot)
    assert bundle.isVisible()
    bundle.set_lines({})
    assert not bundle.isVisible() and bundle.boundingRect().isEmpty()
    x = np.array([-1.0, -0.5, np.nan, 0.5, 1.0])
    bundle.set_lines({"broken": Polyline(x, x.copy(), pg.mkPen("k"))})
    path = bundle.lines["broken"].path
    moves = [path.elementAt(i).isMoveTo() for i in range(path.elementCount())]
    assert moves.count(True) == 2  # two pieces, nothing drawn across the NaN
    assert bundle.boundingRect().contains(QPointF(1.0, 1.0)) and bundle.boundingRect().contains(QPointF(-1.0, -1.0))
    bundle.set_lines({"nothing": Polyline(np.full(3, np.nan), np.full(3, np.nan), pg.mkPen("k"))})
    assert bundle.boundingRect().isEmpty()


def _pixel_of(plot, x: float, y: float) -> QPoint:
    scene = plot.getPlotItem().getViewBox().mapViewToScene(QPointF(x, y))
    return plot.mapFromScene(scene)


def _hover(plot, qtbot, pixel: QPoint) -> None:
    """Move the pointer to ``pixel``, after the pause pyqtgraph's scene needs between moves it acts on."""
    qtbot.wait(40)
    viewport = plot.viewport()
    event = QMouseEvent(QEvent.Type.MouseMove, QPointF(pixel), QPointF(viewport.mapToGlobal(pixel)),
                        Qt.MouseButton.NoButton, Qt.MouseButton.NoButton, Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(viewport, event)


def test_the_tooltip_is_that_of_the_line_under_the_pointer(plot, qtbot):
    bundle = _bundle(plot)
    lines = list(bundle.lines.values())
    assert len(lines) == 3
    for i, line in enumerate(lines):
        # a point on the line halfway between two drawn samples, nearer to it than to any other line
        for a, b in zip(line.drawn[:-1], line.drawn[1:], strict=True):
            middle = 0.5 * (line.x[a] + line.x[b]), 0.5 * (line.y[a] + line.y[b])
            if bundle.line_at(QPointF(*middle), 3 * HOVER_PX) == i:
                break
        pixel = _pixel_of(plot, *middle)
        _hover(plot, qtbot, pixel)
        assert bundle.toolTip() == f"line {i}"
        viewport = plot.viewport()
        QApplication.sendEvent(viewport, QHelpEvent(QEvent.Type.ToolTip, pixel, viewport.mapToGlobal(pixel)))
        assert QToolTip.text() == f"line {i}"
    _hover(plot, qtbot, _pixel_of(plot, 1.9, 1.4))  # a corner no line comes near
    assert bundle.toolTip() == ""
