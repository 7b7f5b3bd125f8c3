"""The app's scatter item: its symbol atlas, paint buffer and spots stay the size of what it shows."""

import numpy as np
import pyqtgraph as pg

from springlab.app.drawing.marked_curve import MarkedCurve
from springlab.app.drawing.scatter import Scatter


def shown_scatter(qtbot, size: int) -> tuple[pg.PlotWidget, Scatter]:
    """A plot on screen with one empty scatter item of symbols ``size`` px."""
    plot = pg.PlotWidget()
    qtbot.addWidget(plot)
    item = Scatter(size=size)
    plot.addItem(item)
    plot.show()
    qtbot.waitExposed(plot)
    return plot, item


def test_fresh_brushes_of_the_same_colour_reuse_one_symbol(qtbot):
    """Found by the soak: each setData with a new mkBrush added symbols to the atlas (keyed by object id)."""
    plot, item = shown_scatter(qtbot, size=5)
    rng = np.random.default_rng(1)
    for i in range(200):
        item.setData(rng.random(3000), rng.random(3000), brush=pg.mkBrush("#d55e00" if i % 2 else "#0072b2"),
                     pen=pg.mkPen("k", width=1.5))
        plot.grab()
    assert len(item.fragmentAtlas) == 2
    item.setData([0.5], [0.5], brush=pg.mkBrush("#009e73"), size=9)
    plot.grab()
    assert len(item.fragmentAtlas) == 3  # a new look is a new symbol


def test_a_scatter_item_lets_go_of_the_paint_buffer_of_many_points_once_it_shows_few(qtbot):
    """Found by the 20,000-action soak: a Poincaré or orbit plot that once painted 70,000 points kept their
    80-byte fragments (5.6 MB) however few it showed after."""
    plot, item = shown_scatter(qtbot, size=3)
    rng = np.random.default_rng(2)
    item.setData(rng.random(50_000), rng.random(50_000))
    plot.grab()
    assert item._pixmapFragments._capa >= 50_000  # pyqtgraph sized it for every point in view
    item.setData(rng.random(300), rng.random(300))
    plot.grab()
    assert item._pixmapFragments._capa < 5_000
    item.setData(rng.random(3_000), rng.random(3_000))  # a buffer near the data's size is kept
    plot.grab()
    held = item._pixmapFragments._capa
    item.setData(rng.random(2_000), rng.random(2_000))
    plot.grab()
    assert item._pixmapFragments._capa == held


def _spots_of(item: pg.ScatterPlotItem) -> int:
    import gc

    from pyqtgraph.graphicsItems.ScatterPlotItem import SpotItem

    gc.collect()
    return sum(1 for o in gc.get_objects() if isinstance(o, SpotItem) and o._plot is item)


def test_a_clicked_scatter_item_frees_its_spots_with_the_data_they_describe(qtbot):
    """Found by the soak: a click made a spot object for every point, held in the data array it pointed
    into, a cycle the garbage collector cannot see through a numpy object array (numpy issue 6581), so
    every later setData leaked the old array and its spots (about 270 bytes a point)."""
    _plot, item = shown_scatter(qtbot, size=5)
    rng = np.random.default_rng(3)
    for _ in range(5):
        item.setData(rng.random(2_000), rng.random(2_000))
        item.points()  # what pyqtgraph's own pointsAt did on every click
    assert _spots_of(item) == 2_000  # the spots of the data shown, none of the four arrays before


def test_a_curve_with_symbols_draws_them_with_the_app_s_scatter(qtbot):
    plot = pg.PlotWidget()
    qtbot.addWidget(plot)
    curve = MarkedCurve([0.0, 1.0, 2.0], [0.0, 1.0, 0.5], symbol="t", symbolSize=6)
    plot.addItem(curve)
    clicked = []
    curve.sigPointsClicked.connect(lambda _item, points, _event: clicked.extend(points))
    assert isinstance(curve.scatter, Scatter) and curve.scatter.parentItem() is curve
    assert curve.scatter.isVisible() and len(curve.scatter.data) == 3
    assert curve.opts["antialias"] and curve.curve.opts["antialias"]  # chosen by the item, not by pyqtgraph's option
    curve.setData([5.0], [5.0])
    assert curve.scatter.getData()[0].tolist() == [5.0]
    curve.scatter.sigClicked.emit(curve.scatter, curve.scatter.points(), None)
    assert [spot.pos().x() for spot in clicked] == [5.0]  # its clicks still reach the curve


def test_a_click_on_a_scatter_item_makes_spots_for_the_points_under_it_only(qtbot):
    plot, item = shown_scatter(qtbot, size=5)
    item.setData(np.r_[np.linspace(0.0, 0.4, 999), 0.9], np.r_[np.zeros(999), 0.9])
    plot.grab()
    hit = item.pointsAt(pg.QtCore.QPointF(0.9, 0.9))
    assert [(spot.pos().x(), spot.pos().y()) for spot in hit] == [(0.9, 0.9)]
    assert hit[0].index() == 999
    assert _spots_of(item) == 1
    assert item.pointsAt(pg.QtCore.QPointF(0.9, 0.9))[0] is hit[0]  # the same spot, as pyqtgraph keeps them
    assert len(item.points()) == 1_000 and item.points()[999] is hit[0]


def test_every_scatter_and_curve_the_window_draws_is_the_app_s_own(qtbot, monkeypatch):
    """Each item chooses its drawing itself: with pyqtgraph's process option off, the window is still antialiased."""
    from gui import shown_window
    from PySide6.QtWidgets import QGraphicsView

    monkeypatch.setitem(pg.CONFIG_OPTIONS, "antialias", False)
    window = shown_window(qtbot)
    for dock in window.docks.values():  # every panel built
        dock.show()
    qtbot.wait(50)
    items = [item for view in window.findChildren(QGraphicsView) if view.scene() is not None
             for item in view.scene().items()]
    scatters = [item for item in items if isinstance(item, pg.ScatterPlotItem)]
    assert len(scatters) >= 5
    assert [type(item).__name__ for item in scatters if not isinstance(item, Scatter)] == []
    curves = [item for item in items if isinstance(item, pg.PlotCurveItem)]
    assert len(curves) >= 5
    assert [type(item).__name__ for item in curves + scatters if not item.opts["antialias"]] == []
    window.close()
