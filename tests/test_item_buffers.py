"""Items give back the drawing buffers they keep at their largest size, and draw the same pixels."""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
import pytest
from gui import settle, shown_plot
from PySide6.QtGui import QColor

from springlab.app.drawing.item_buffers import SMALL_BYTES, release_item_buffers


@pytest.fixture
def plot(qtbot):
    return shown_plot(qtbot, size=(300, 240), x=(-1.0, 1.0), y=(-1.0, 1.0))


def _painted(widget, qtbot) -> np.ndarray:
    qtbot.wait(20)
    image = widget.grab().toImage()
    return np.array([[QColor(image.pixel(i, j)).red() > 200 and QColor(image.pixel(i, j)).green() < 90
                      for i in range(image.width())] for j in range(image.height())])


def test_a_scatter_that_drew_many_points_keeps_only_what_it_draws(plot, qtbot):
    """Points added (not set) keep pyqtgraph's largest buffer until the idle release."""
    rng = np.random.default_rng(1)
    scatter = pg.ScatterPlotItem(size=5, pen=None, brush=pg.mkBrush(255, 0, 0))
    plot.addItem(scatter)
    scatter.addPoints(x=rng.uniform(-1, 1, 20_000), y=rng.uniform(-1, 1, 20_000))
    _painted(plot, qtbot)
    held = scatter._pixmapFragments._capa * 80
    assert held > SMALL_BYTES  # 20,000 fragments of 10 doubles
    scatter.clear()
    scatter.addPoints(x=[0.5], y=[0.5])
    before = _painted(plot, qtbot)
    assert scatter._pixmapFragments._capa == 20_000  # pyqtgraph keeps its largest array
    assert release_item_buffers([plot]) >= held
    assert scatter._pixmapFragments._capa <= 1
    plot.viewport().update()
    assert (_painted(plot, qtbot) == before).all() and before.any()  # the same picture afterwards


def test_a_scatter_given_many_styles_keeps_only_those_in_use(plot, qtbot):
    scatter = pg.ScatterPlotItem(size=9)
    plot.addItem(scatter)
    for k in range(400):  # 50 looks, one point at a time
        scatter.setData([0.0], [0.0], brush=pg.mkBrush(255, 0, k % 50), pen=pg.mkPen(255, 0, 0))
        _ = scatter.fragmentAtlas.pixmap
    assert len(scatter.fragmentAtlas) >= 50  # pyqtgraph keeps every look it drew, up to 1,000
    release_item_buffers([plot])
    assert len(scatter.fragmentAtlas) <= 2
    assert _painted(plot, qtbot).any()


def test_a_thin_curve_lets_go_of_its_largest_segments(plot, qtbot):
    # pyqtgraph paints a wide, solid, opaque, aliased pen as line segments, from a buffer it keeps.
    curve = pg.PlotCurveItem(pen=pg.mkPen(QColor(255, 0, 0), width=2), connect="pairs", skipFiniteCheck=True,
                             antialias=False)
    plot.addItem(curve)
    x = np.linspace(-1, 1, 40_000)
    curve.setData(x, np.sin(8 * x))
    _painted(plot, qtbot)
    segments = curve._lineSegments
    if segments is None:
        pytest.fail("pyqtgraph paints this curve without _lineSegments: item_buffers must follow it")
    assert segments._capa * 32 > SMALL_BYTES
    curve.setData(np.array([-0.5, 0.5]), np.array([0.0, 0.0]))
    before = _painted(plot, qtbot)
    assert release_item_buffers([plot]) > SMALL_BYTES
    assert curve._lineSegments is None
    plot.viewport().update()
    assert (_painted(plot, qtbot) == before).all() and before.any()


def test_small_buffers_and_items_that_use_theirs_are_left_alone(plot, qtbot):
    scatter = pg.ScatterPlotItem(size=5, brush=pg.mkBrush(255, 0, 0))
    plot.addItem(scatter)
    scatter.setData(np.linspace(-1, 1, 30_000), np.zeros(30_000))  # it draws all it holds
    _painted(plot, qtbot)
    assert release_item_buffers([plot]) == 0
    assert scatter._pixmapFragments._capa == 30_000


def test_the_command_line_s_idle_release_shrinks_them(qtbot, window):
    """The springlab command's idle release (memory.release_when_idle) shrinks what the window's plots hold."""
    from springlab.process_policy.idle_memory import release_when_idle

    trimmer = release_when_idle(window)
    scatter = window.phase_plot.start_marker
    scatter._pixmapFragments.resize(50_000)  # as if it had once drawn 50,000 points
    trimmer.poke()
    qtbot.waitUntil(lambda: trimmer.releases > 0, timeout=15_000)
    assert scatter._pixmapFragments._capa <= 2
    settle(qtbot, window)
