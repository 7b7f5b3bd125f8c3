"""Give back the drawing buffers pyqtgraph items keep at the largest size they ever drew.

pyqtgraph paints a scatter from an array of pixmap fragments (80 bytes a
point) and a wide aliased curve from an array of line segments, and keeps
each array at the largest size that item ever needed: it only grows, to save
a reallocation per frame. A scatter's symbol atlas likewise keeps every look
it drew until it holds more than 1,000. ``drawing.scatter.Scatter`` already
trims its fragments when ``setData`` gives it far fewer points; points added
with ``addPoints``, peaks under that trim's thresholds, atlases and curves'
segments stay at their high-water mark. ``release_item_buffers`` drops what
an item holds beyond twice what it draws now; its next paint allocates only
what it needs. The ``springlab`` command's idle release calls it
(``process_policy.idle_memory``).

These are pyqtgraph internals (``PrimitiveArray``, ``_pixmapFragments``,
``_lineSegments`` and ``_lineSegmentsRendered``, ``_maybeRebuildAtlas``):
``tests/test_item_buffers.py`` fails if a pyqtgraph release renames them.
"""

from __future__ import annotations

from collections.abc import Iterable

import pyqtgraph as pg
from pyqtgraph.Qt.internals import PrimitiveArray
from PySide6.QtGui import QPainter
from PySide6.QtWidgets import QGraphicsView

__all__ = ["release_item_buffers", "SMALL_BYTES"]

#: Buffers up to this size are left alone: reallocating them would cost more than they hold.
SMALL_BYTES = 64 * 1024
#: Symbol styles a scatter may keep beyond twice its points before its atlas is rebuilt.
SPARE_STYLES = 16


def release_item_buffers(views: Iterable[QGraphicsView]) -> int:
    """Shrink the oversized drawing buffers of every pyqtgraph item in ``views``; returns the bytes let go."""
    released = 0
    for view in views:
        scene = view.scene()
        if scene is None:
            continue
        for item in scene.items():
            if isinstance(item, pg.ScatterPlotItem):
                released += _release_scatter(item)
            elif isinstance(item, pg.PlotCurveItem):
                released += _release_curve(item)
    return released


def _oversized(array: object, needed: int) -> int:
    """The bytes of ``array`` (a ``PrimitiveArray``) if it holds more than twice ``needed`` rows and is not small."""
    if not isinstance(array, PrimitiveArray):
        return 0
    held = max(array._capa, 0) * array._nfields * 8
    return held if held > SMALL_BYTES and array._capa > 2 * needed else 0


def _release_scatter(item: pg.ScatterPlotItem) -> int:
    points = len(item.data)
    released = _oversized(item._pixmapFragments, points)
    if released:
        item._pixmapFragments = PrimitiveArray(QPainter.PixmapFragment, 10)
    atlas = item.fragmentAtlas
    if len(atlas) > 2 * points + SPARE_STYLES:
        before = atlas._data.nbytes
        item._maybeRebuildAtlas(threshold=2, minlen=SPARE_STYLES)  # pyqtgraph's own rebuild, to the styles in use
        released += max(before - atlas._data.nbytes, 0)
    return released


def _release_curve(item: pg.PlotCurveItem) -> int:
    segments = getattr(item, "_lineSegments", None)
    needed = 0 if item.xData is None else len(item.xData)
    released = _oversized(segments, needed)
    if released:
        item._lineSegments = None  # made again, at the size it needs, by the next paint that uses it
        item._lineSegmentsRendered = False
    return released
