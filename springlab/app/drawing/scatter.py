"""The scatter item SpringLab draws its markers and point clouds with: bounded memory, however long the session.

pyqtgraph's ``ScatterPlotItem`` holds on to memory in three ways a lesson
of thousands of redraws finds (the notes for pyqtgraph are in
docs/upstream-notes.md):

* Its atlas of pre-drawn symbols is keyed by which Python pen and brush
  object drew a symbol, so every ``setData`` with a freshly made
  ``mkBrush`` adds symbols, kept until the atlas holds a thousand of them
  and four times the item's points (a Poincaré orbit of 3,000 points never
  got there). ``LookKeyedAtlas`` keys by what a pen or brush looks like.
* Its paint buffer of pixmap fragments (80 bytes a point) stays at the most
  points the item ever painted: a plot that once showed 70,000 points
  holds 5.6 MB after it shows a few hundred. ``Scatter.setData`` lets a
  buffer far larger than the new data go.
* Each ``SpotItem`` (made for every point by a click or a hover) is kept in
  the ``item`` field of the item's data array and holds a row of that
  array: a cycle through a numpy object array, which Python's garbage
  collector cannot see into (numpy issue 6581), so the next ``setData``
  leaked the old array with all its spots, about 270 bytes a point.
  ``Scatter`` keeps the spots in an array of their own, beside the data
  they describe, and a click makes spots for the points under it only.

Symbols are drawn antialiased, as the rest of the app's items.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from pyqtgraph.graphicsItems.ScatterPlotItem import SpotItem, SymbolAtlas
from pyqtgraph.Qt.internals import PrimitiveArray
from PySide6.QtCore import Qt
from PySide6.QtGui import QBrush, QPainter, QPen

__all__ = ["Scatter", "LookKeyedAtlas", "FRAGMENT_SLACK", "FRAGMENT_KEEP"]

#: A scatter item's paint buffer is released when it holds this many times more points than the item has.
FRAGMENT_SLACK = 4
#: ... and at least this many points (80 bytes each): small buffers are kept.
FRAGMENT_KEEP = 4096


def _look(style: QPen | QBrush | None) -> object:
    """What a pen or brush looks like (its identity for gradients and textures)."""
    if style is None:
        return None
    if isinstance(style, QPen):
        return ("pen", int(style.style().value), style.widthF(), _look(style.brush()), int(style.capStyle().value),
                int(style.joinStyle().value), style.isCosmetic())
    if style.style() in (Qt.BrushStyle.NoBrush, Qt.BrushStyle.SolidPattern):
        return ("brush", int(style.style().value), style.color().rgba())
    return ("brush", id(style))


class LookKeyedAtlas(SymbolAtlas):
    """A symbol atlas keyed by the look of each pen and brush, not by which Python object it is.

    An atlas keyed so holds one symbol per look in use, however many pens
    and brushes of that look were made.
    """

    def _keys(self, styles) -> list[tuple]:
        looks: dict[int, object] = {}  # the points of one setData share a few pens and brushes: look each up once
        keys: dict[tuple, tuple] = {}
        out = []
        for symbol, size, pen, brush in styles:
            known = (symbol if isinstance(symbol, (str, int)) else id(symbol), size, id(pen), id(brush))
            key = keys.get(known)
            if key is None:
                for style in (pen, brush):
                    if id(style) not in looks:
                        looks[id(style)] = _look(style)
                shape = symbol if isinstance(symbol, (str, int)) else ("path", id(symbol))
                key = keys[known] = (shape, size, looks[id(pen)], looks[id(brush)])
            out.append(key)
        return out


class Scatter(pg.ScatterPlotItem):
    """``ScatterPlotItem`` whose atlas, paint buffer and spots stay the size of what it shows now."""

    #: (the data array they describe, its spots so far: None where not yet made).
    _spots: tuple[np.ndarray, np.ndarray] | None = None

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("antialias", True)
        super().__init__(*args, **kwargs)
        dpr = self.fragmentAtlas.devicePixelRatio()
        self.fragmentAtlas = LookKeyedAtlas()
        self.fragmentAtlas.setDevicePixelRatio(dpr)
        self.data["sourceRect"] = 0  # drawn again from the new atlas
        self.updateSpots()

    def setData(self, *args, **kwargs) -> None:
        """pyqtgraph's ``setData``; a paint buffer far larger than the new data is let go."""
        super().setData(*args, **kwargs)
        held = getattr(getattr(self, "_pixmapFragments", None), "_capa", 0)
        if held > max(FRAGMENT_SLACK * len(self.data), FRAGMENT_KEEP):
            self._pixmapFragments = PrimitiveArray(QPainter.PixmapFragment, 10)

    def _spot_array(self) -> np.ndarray:
        """The spots made so far for the current data array (None where not yet)."""
        if self._spots is None or self._spots[0] is not self.data:
            self._spots = (self.data, np.full(len(self.data), None, dtype=object))
        return self._spots[1]

    def _made(self, mask: np.ndarray | None = None) -> np.ndarray:
        spots = self._spot_array()
        missing = np.equal(spots, None) if mask is None else mask & np.equal(spots, None)
        for index in np.flatnonzero(missing):
            spots[index] = SpotItem(self.data[index], self, int(index))
        return spots

    def points(self) -> np.ndarray:
        """Every point's ``SpotItem``, kept beside the data (not in it) so they go with it."""
        return self._made()

    def pointsAt(self, pos) -> np.ndarray:
        """The ``SpotItem`` of each point at ``pos``, made for those points only."""
        hit = self._maskAt(pos)
        return self._made(hit)[hit][::-1]
