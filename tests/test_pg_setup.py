"""The pyqtgraph options SpringLab draws with: the scatter items' symbol atlas stays bounded."""

import numpy as np
import pyqtgraph as pg

from springlab.pg_setup import configure_pyqtgraph

configure_pyqtgraph()


def shown_scatter(qtbot, size: int) -> tuple[pg.PlotWidget, pg.ScatterPlotItem]:
    """A plot on screen with one empty scatter item of symbols ``size`` px."""
    plot = pg.PlotWidget()
    qtbot.addWidget(plot)
    item = pg.ScatterPlotItem(size=size)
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


def test_a_window_made_in_a_script_gets_springlab_s_pyqtgraph_options(qtbot, monkeypatch):
    import pyqtgraph as pg
    from pyqtgraph.graphicsItems.ScatterPlotItem import SymbolAtlas

    from springlab.app import MainWindow

    monkeypatch.setattr(SymbolAtlas, "_keys", lambda self, styles: [])  # as if never configured; restored after
    monkeypatch.setitem(pg.CONFIG_OPTIONS, "antialias", False)
    window = MainWindow()
    qtbot.addWidget(window)
    assert pg.getConfigOption("antialias") is True
    assert SymbolAtlas._keys.__name__ == "_value_keys"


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
