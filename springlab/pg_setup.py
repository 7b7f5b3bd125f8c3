"""pyqtgraph options SpringLab draws with, set once before any plot is made."""

from __future__ import annotations

import pyqtgraph as pg
from pyqtgraph.graphicsItems.ScatterPlotItem import SymbolAtlas
from PySide6.QtCore import Qt

__all__ = ["configure_pyqtgraph"]


def configure_pyqtgraph() -> None:
    """Antialiased curves (crisp on a projector); no background row-major surprises; bounded symbol atlases."""
    pg.setConfigOptions(antialias=True, imageAxisOrder="row-major")
    SymbolAtlas._keys = _value_keys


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
