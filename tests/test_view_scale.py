"""A view's curves are thinned again once per change of scale: not on a pan, once per held redraw."""

from __future__ import annotations

import gc

import numpy as np
import pyqtgraph as pg
import pytest
from gui import shown_plot

from springlab.app.drawing import screen_curve
from springlab.app.drawing.curve_bundle import CurveBundle, Polyline
from springlab.app.drawing.screen_curve import ScreenCurve
from springlab.app.drawing.view_scale import scale_watch


@pytest.fixture
def plot(qtbot):
    return shown_plot(qtbot)


@pytest.fixture
def thinnings(monkeypatch):
    """How many times a curve or a bundle's line was thinned."""
    calls = []
    original = screen_curve.screen_indices

    def counted(*args, **kwargs):
        calls.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr(screen_curve, "screen_indices", counted)
    monkeypatch.setattr("springlab.app.drawing.curve_bundle.screen_indices", counted)
    return calls


def _samples(scale: float = 1.0):
    t = np.linspace(0.0, 2 * np.pi, 4000)
    return scale * np.cos(t), scale * np.sin(2 * t)


def _curves(plot):
    view = plot.getPlotItem().getViewBox()
    curve = ScreenCurve()
    curve.attach(view)
    plot.addItem(curve)
    curve.set_samples(*_samples())
    bundle = CurveBundle()
    bundle.attach(view)
    plot.addItem(bundle)
    bundle.set_lines({0: Polyline(*_samples(0.5), pg.mkPen("r"))})
    return curve, bundle


def test_a_pan_thins_nothing_again_and_a_zoom_thins_each_curve_once(plot, thinnings):
    curve, bundle = _curves(plot)
    drawn, path = curve.drawn, bundle.lines[0].path
    thinnings.clear()
    plot.setRange(xRange=(-1.0, 3.0), yRange=(-1.0, 2.0), padding=0)  # the same size: a pan
    assert thinnings == [] and curve.drawn is drawn and bundle.lines[0].path is path
    plot.setRange(xRange=(-0.5, 0.5), yRange=(-0.4, 0.4), padding=0)  # a zoom
    assert len(thinnings) == 2 and len(curve.drawn) > len(drawn) and bundle.lines[0].path is not path
    assert np.array_equal(curve.xData, curve.samples[0][curve.drawn])


def test_a_held_redraw_thins_its_new_samples_once_at_the_new_scale(plot, thinnings):
    curve, bundle = _curves(plot)
    thinnings.clear()
    with scale_watch(plot.getPlotItem().getViewBox()):  # as the plots hold it while they draw a frame
        plot.setRange(xRange=(-0.5, 0.5), yRange=(-0.4, 0.4), padding=0)  # the range fits the new run first
        assert thinnings == []
        curve.set_samples(*_samples(0.4))
        bundle.set_lines({0: Polyline(*_samples(0.3), pg.mkPen("r"))})
    assert len(thinnings) == 2  # once each, at the new scale
    view = plot.getPlotItem().getViewBox()
    expected = screen_curve.screen_indices(*curve.samples, view.viewPixelSize(), curve.min_px, False,
                                           curve.max_points)
    np.testing.assert_array_equal(curve.drawn, expected)
    thinnings.clear()
    with scale_watch(plot.getPlotItem().getViewBox()):  # as the plots hold it while they draw a frame
        plot.setRange(xRange=(-2.0, 2.0), yRange=(-1.5, 1.5), padding=0)  # a change with no new samples
    assert len(thinnings) == 2  # the old samples are thinned at the new scale when the hold ends


def test_a_watch_keeps_no_curve_alive(plot):
    view = plot.getPlotItem().getViewBox()
    curve = ScreenCurve()
    curve.attach(view)
    watch = scale_watch(view)
    assert scale_watch(view) is watch
    del curve
    gc.collect()
    plot.setRange(xRange=(-1.0, 1.0), yRange=(-1.0, 1.0), padding=0)  # calls only the listeners still alive
    assert watch._listeners == []
