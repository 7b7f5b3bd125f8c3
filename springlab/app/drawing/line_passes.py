"""Bold and heavy lines out of one-pixel passes: the same path stroked again, shifted by a pixel.

Pens wider than one pixel go through Qt's path stroker, 20 to 100 times
slower than the one-pixel cosmetic line; a line drawn again one pixel right
and one up looks bold at three times the cost, and a plus of five passes
(the projector theme's heavy line) three pixels across at five.
"""

from __future__ import annotations

import pyqtgraph as pg
from PySide6.QtCore import Qt

__all__ = ["BOLD_OFFSETS", "HEAVY_OFFSETS", "line_offsets", "paint_bold", "strokes_one_path"]

#: Pixel offsets of the passes that make a bold line out of a one-pixel pen.
BOLD_OFFSETS = ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0))
#: The passes of a heavy line (the projector theme's): a plus of one-pixel passes, three pixels across.
HEAVY_OFFSETS = ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))


def line_offsets(bold: bool, weight: float) -> tuple[tuple[float, float], ...]:
    """The pixel offsets of a line's passes: one, ``BOLD_OFFSETS`` or ``HEAVY_OFFSETS``.

    ``weight`` (the theme's ``line_weight``) above 1 draws every line one step heavier.
    """
    steps = int(bold) + (1 if weight > 1.0 else 0)
    return (BOLD_OFFSETS[:1], BOLD_OFFSETS, HEAVY_OFFSETS)[steps]


def paint_bold(item: pg.PlotCurveItem, painter, option, widget, pixel: tuple[float, float],
               offsets: tuple[tuple[float, float], ...] = BOLD_OFFSETS) -> None:
    """Paint ``item`` as a bold line: pyqtgraph's paint, then shifted by ``offsets`` (``pixel``: one pixel).

    A shifted pass strokes the first pass's path again with the painter as it left it, where pyqtgraph's
    paint would check its options, pens and widget again at more cost than the stroke; with a fill, a
    shadow pen or line segments each pass is pyqtgraph's paint. ``path`` and ``_shouldUseDrawLineSegments``
    are pyqtgraph internals: ``tests/test_bounded_curve.py`` fails if a release renames them.
    """
    px, py = pixel
    pg.PlotCurveItem.paint(item, painter, option, widget)
    one_path = strokes_one_path(item)
    for dx, dy in offsets[1:]:
        painter.translate(dx * px, dy * py)
        if one_path:
            painter.drawPath(item.path)
        else:
            pg.PlotCurveItem.paint(item, painter, option, widget)
        painter.translate(-dx * px, -dy * py)


def strokes_one_path(item: pg.PlotCurveItem) -> bool:
    """Whether pyqtgraph's paint of ``item`` strokes ``item.path`` with its pen alone (no fill, shadow or segments)."""
    opts = item.opts
    pen = opts["pen"]
    return (item.path is not None and opts["fillLevel"] is None and opts["shadowPen"] is None
            and pen is not None and pen.style() != Qt.PenStyle.NoPen and not item._shouldUseDrawLineSegments(pen))
