"""pyqtgraph options SpringLab draws with, set once before any plot is made."""

from __future__ import annotations

import functools

import numpy as np
import pyqtgraph as pg
from pyqtgraph.graphicsItems.ScatterPlotItem import ScatterPlotItem, SpotItem, SymbolAtlas
from pyqtgraph.Qt.internals import PrimitiveArray
from PySide6.QtCore import Qt
from PySide6.QtGui import QPainter

__all__ = ["configure_pyqtgraph"]


def configure_pyqtgraph() -> None:
    """Antialiased curves (crisp on a projector); no background row-major surprises; bounded symbol atlases."""
    pg.setConfigOptions(antialias=True, imageAxisOrder="row-major")
    SymbolAtlas._keys = _value_keys
    if not getattr(ScatterPlotItem.setData, "_springlab_trims", False):
        ScatterPlotItem.setData = _trimming(ScatterPlotItem.setData)
    ScatterPlotItem.points = _points
    ScatterPlotItem.pointsAt = _points_at


#: A scatter item's paint buffer is released when it holds this many times more points than the item has.
FRAGMENT_SLACK = 4
#: ... and at least this many points (80 bytes each): small buffers are kept.
FRAGMENT_KEEP = 4096


def _trimming(set_data):
    """``ScatterPlotItem.setData`` that also releases a paint buffer far larger than the new data.

    pyqtgraph keeps each scatter item's buffer of pixmap fragments (80 bytes a
    point) at the most points it ever painted: an item that once showed a
    Poincaré section or an orbit diagram of 70,000 points holds 5.6 MB after
    it shows a few hundred. The next paint allocates a buffer of the new size.
    """

    @functools.wraps(set_data)
    def set_data_and_trim(self, *args, **kwargs):
        set_data(self, *args, **kwargs)
        self.__dict__.pop("_springlab_spots", None)  # the spots of the data just replaced
        held = getattr(getattr(self, "_pixmapFragments", None), "_capa", 0)  # pyqtgraph's own, since 0.13.4
        if held > max(FRAGMENT_SLACK * len(self.data), FRAGMENT_KEEP):
            self._pixmapFragments = PrimitiveArray(QPainter.PixmapFragment, 10)

    set_data_and_trim._springlab_trims = True
    return set_data_and_trim


def _spots(item: ScatterPlotItem) -> np.ndarray:
    """The item's ``SpotItem`` objects made so far (None where not yet), for its current data array."""
    cached = item.__dict__.get("_springlab_spots")
    if cached is None or cached[0] is not item.data:
        cached = item._springlab_spots = (item.data, np.full(len(item.data), None, dtype=object))
    return cached[1]


def _points(self) -> np.ndarray:
    """``ScatterPlotItem.points`` with the spots kept beside the data, not in it.

    pyqtgraph keeps each spot in the ``item`` field of the item's data array,
    and each spot holds a row of that array: a cycle through a numpy object
    array, which Python's garbage collector cannot see into (numpy issue 6581).
    So once a click made the spots (``pointsAt`` makes one for every point),
    the next ``setData`` leaked the old array with all its spots, about 270
    bytes a point, and so did an item removed from its plot. Kept in an array of
    their own, the spots go with the data they describe.
    """
    spots = _spots(self)
    for index in np.flatnonzero(np.equal(spots, None)):
        spots[index] = SpotItem(self.data[index], self, int(index))
    return spots


def _points_at(self, pos) -> np.ndarray:
    """``ScatterPlotItem.pointsAt`` that makes spots for the points at ``pos`` only, not for every point."""
    hit = self._maskAt(pos)
    spots = _spots(self)
    for index in np.flatnonzero(hit & np.equal(spots, None)):
        spots[index] = SpotItem(self.data[index], self, int(index))
    return spots[hit][::-1]


def _style_key(obj) -> object:
    """What a pen or brush looks like (its identity for gradients and textures), computed once per object."""
    try:
        return obj._springlab_key
    except AttributeError:
        pass
    if obj is None:
        return None
    if isinstance(obj, pg.QtGui.QPen):
        key = ("pen", int(obj.style().value), obj.widthF(), _style_key(obj.brush()), int(obj.capStyle().value),
               int(obj.joinStyle().value), obj.isCosmetic())
    elif obj.style() in (Qt.BrushStyle.NoBrush, Qt.BrushStyle.SolidPattern):
        key = ("brush", int(obj.style().value), obj.color().rgba())
    else:
        key = ("brush", id(obj))
    obj._springlab_key = key
    return key


def _value_keys(self, styles) -> list[tuple]:
    """Symbol-atlas keys by the look of each pen and brush, not by which Python object it is.

    pyqtgraph keys its atlas of pre-drawn symbols by object identity, so every
    ``setData`` with a freshly made ``mkBrush`` adds new symbols that stay until
    the atlas holds a thousand of them and four times the item's points (a
    Poincaré orbit of 3,000 points never got there): the atlas and its pixmap
    kept growing with every redraw. Keyed by value, an atlas holds one symbol
    per look in use.
    """
    keys: dict[tuple, tuple] = {}  # the points of one setData share a few pens and brushes: look each up once
    out = []
    for symbol, size, pen, brush in styles:
        known = (symbol if isinstance(symbol, (str, int)) else id(symbol), size, id(pen), id(brush))
        key = keys.get(known)
        if key is None:
            key = keys[known] = (symbol if isinstance(symbol, (str, int)) else ("path", id(symbol)), size,
                                 _style_key(pen), _style_key(brush))
        out.append(key)
    return out
