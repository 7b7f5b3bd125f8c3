"""Curve bounds from one reduction: the same bounds as pyqtgraph's, covering every pixel painted."""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
import pytest
from gui import assert_painted_inside, shown_plot
from PySide6.QtGui import QColor

from springlab.app.drawing import screen_curve
from springlab.app.drawing.bounded_curve import BoundedCurve
from springlab.app.drawing.screen_curve import ScreenCurve, strokes_one_path


@pytest.fixture
def plot(qtbot):
    return shown_plot(qtbot, axes=False)


def _pg_bounds(item, ax):
    return pg.PlotCurveItem.dataBounds(item, ax)


@pytest.mark.parametrize("with_breaks", [False, True])
def test_data_bounds_are_pyqtgraphs_and_follow_new_data(plot, with_breaks):
    curve = BoundedCurve(pen=pg.mkPen("k", width=1), connect="finite" if with_breaks else "all")
    plot.addItem(curve)
    rng = np.random.default_rng(3)
    for _ in range(3):
        x, y = rng.normal(size=200), rng.normal(size=200)
        if with_breaks:
            x[::17], y[::23] = np.nan, np.nan
        curve.setData(x, y)
        for ax in (0, 1):
            assert curve.dataBounds(ax) == pytest.approx(_pg_bounds(curve, ax), abs=0)


def test_bounds_fall_back_to_pyqtgraph_where_they_differ_in_kind(plot):
    curve = BoundedCurve(pen=pg.mkPen("k", width=1))
    plot.addItem(curve)
    x = np.linspace(-1.0, 1.0, 101)
    curve.setData(x, x**3)
    assert curve.dataBounds(1, frac=0.5) == pytest.approx(pg.PlotCurveItem.dataBounds(curve, 1, frac=0.5))
    assert curve.dataBounds(1, orthoRange=(0.0, 1.0)) == pytest.approx(
        pg.PlotCurveItem.dataBounds(curve, 1, orthoRange=(0.0, 1.0)))
    wide = pg.mkPen("k", width=0.2)
    wide.setCosmetic(False)  # a pen in data units widens the data bounds: pyqtgraph's rule
    curve.setPen(wide)
    curve.invalidateBounds()
    assert curve.boundingRect() == pg.PlotCurveItem.boundingRect(curve)


def test_no_finite_data_gives_an_empty_rect_not_an_error(plot):
    curve = BoundedCurve(pen=pg.mkPen("k", width=1), connect="finite")
    plot.addItem(curve)
    curve.setData(np.array([np.nan, np.nan]), np.array([np.nan, 1.0]))
    assert curve.boundingRect().isEmpty()  # pyqtgraph's would be a rect of NaN
    curve.setData(np.array([0.0, np.inf, 1.0]), np.array([-np.inf, 2.0, 3.0]))
    assert curve.dataBounds(0) == (0.0, 1.0) and curve.dataBounds(1) == (2.0, 3.0)  # infinities left out
    curve.setData(np.array([]), np.array([]))
    assert curve.boundingRect().isEmpty()


def test_the_rect_holds_pyqtgraphs_and_a_bold_lines_passes(plot):
    curve = ScreenCurve(pen=pg.mkPen("k", width=1), bold=True)
    view = plot.getPlotItem().getViewBox()
    plot.addItem(curve)
    curve.attach(view)
    t = np.linspace(0.0, 2 * np.pi, 400)
    curve.set_samples(1.5 * np.cos(t), np.sin(t))
    ours, theirs = curve.boundingRect(), pg.PlotCurveItem.boundingRect(curve)
    assert ours.contains(theirs)
    px, py = view.viewPixelSize()
    x0, x1 = curve.dataBounds(0)
    y0, y1 = curve.dataBounds(1)
    assert ours.left() <= x0 - px and ours.right() >= x1 + px  # the passes shift one pixel right ...
    assert ours.top() <= y0 - py and ours.bottom() >= y1 + py  # ... and one up


def test_the_rect_grows_with_a_wider_pen_as_pyqtgraphs_does(plot):
    curve = BoundedCurve(pen=pg.mkPen("k", width=1))
    plot.addItem(curve)
    x = np.linspace(-1.0, 1.0, 101)
    curve.setData(x, np.sin(3 * x))
    thin = curve.boundingRect()
    for width in (6, 12, 2):
        curve.setPen(pg.mkPen("k", width=width))
        ours, theirs = curve.boundingRect(), pg.PlotCurveItem.boundingRect(curve)
        assert ours.contains(theirs), width
        assert ours.width() == pytest.approx(theirs.width(), rel=1e-9)
    assert curve.boundingRect().width() > thin.width()
    curve.setShadowPen(pg.mkPen("w", width=20))  # a wider shadow pads further
    assert curve.boundingRect().contains(pg.PlotCurveItem.boundingRect(curve))


def _drawn_bold_curve(plot, qtbot, colour: QColor, antialias: bool) -> ScreenCurve:
    """A bold curve (a loop crossing itself) drawn in ``plot``."""
    curve = ScreenCurve(pen=pg.mkPen(colour, width=1), bold=True, antialias=antialias)
    plot.addItem(curve)
    curve.attach(plot.getPlotItem().getViewBox())
    t = np.linspace(0.0, 2 * np.pi, 400)
    curve.set_samples(1.2 * np.cos(t), 0.9 * np.sin(3 * t))
    qtbot.wait(50)
    return curve


def test_every_pixel_a_bold_curve_paints_lies_inside_its_rect(plot, qtbot):
    """A rect smaller than the paint leaves trails on screen when the curve moves.

    Checked to a pixel's rounding, so it catches a rect short by a pixel or more; the passes'
    exact one-pixel reach is checked in data units by the test above.
    """
    curve = _drawn_bold_curve(plot, qtbot, QColor(255, 0, 0), antialias=False)
    image = plot.grab().toImage()
    red = np.array([[QColor(image.pixel(i, j)).red() > 200 and QColor(image.pixel(i, j)).green() < 80
                     for i in range(image.width())] for j in range(image.height())])
    assert red.sum() > 100
    assert_painted_inside(plot, curve, red)


@pytest.mark.parametrize("antialias", [False, True])
def test_a_bold_curve_paints_the_pixels_of_three_pyqtgraph_passes(plot, qtbot, monkeypatch, antialias):
    """The shifted passes stroke the first pass's path again: the same pixels as pyqtgraph's paint three times."""
    curve = _drawn_bold_curve(plot, qtbot, QColor(0, 90, 200), antialias=antialias)
    assert strokes_one_path(curve)
    ours = plot.grab().toImage()
    monkeypatch.setattr(screen_curve, "strokes_one_path", lambda item: False)  # every pass is pyqtgraph's paint
    plot.viewport().update()
    qtbot.wait(50)
    assert plot.grab().toImage() == ours
    curve.setShadowPen(pg.mkPen("w", width=3))  # pyqtgraph then strokes two pens: each pass is its paint
    assert not strokes_one_path(curve)
