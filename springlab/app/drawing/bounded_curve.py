"""A curve item whose bounds cost a reduction, not pyqtgraph's generic search.

Every curve whose data changes is asked for its bounds again on the next
paint: the scene indexes its new shape, and the view may fit its range.
``PlotCurveItem`` answers with ``nanmin``/``nanmax`` inside a warnings
guard per axis, and pads by the pixel size mapped through the device
transform, about 0.1 ms per curve on a laptop-class core; the phase plane and
x(t) change three curves on every parameter edit. ``BoundedCurve`` answers
from one ``fmin``/``fmax`` reduction per axis, kept until the data changes,
and pads by the view's own cached pixel size. It falls back to pyqtgraph's
answer wherever that differs in kind (percentile bounds, a range limited on
the other axis, fills, steps, non-cosmetic pens, or an item not drawn in a
view's data coordinates).
"""

from __future__ import annotations

import math

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QRectF

__all__ = ["BoundedCurve", "finite_extent"]


class BoundedCurve(pg.PlotCurveItem):
    """``PlotCurveItem`` with cheap bounds, antialiased unless told otherwise; ``extra_px`` pads them by that many
    more screen pixels."""

    #: (x min, x max, y min, y max) of the finite data, () when an axis has none; None until asked.
    _extent: tuple[float, ...] | None = None
    #: Screen pixels the paint reaches past the samples beyond the pen's half width (shifted passes).
    extra_px: float = 0.0
    #: (pen, shadow pen, their padding [px]): pyqtgraph's ``pixelPadding`` costs more than the rest of the bounds.
    _padding: tuple | None = None

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("antialias", True)  # the item's own choice: the same look wherever the window is made
        super().__init__(*args, **kwargs)

    def invalidateBounds(self) -> None:
        self._extent = None
        super().invalidateBounds()

    def data_extent(self) -> tuple[float, ...]:
        """(x min, x max, y min, y max) over the finite samples, ``()`` where an axis has none."""
        if self._extent is None:
            self._extent = finite_extent(self.xData, self.yData)
        return self._extent

    def _plain(self) -> bool:
        """Whether this curve's bounds are the data's extent (plus cosmetic padding)."""
        opts = self.opts
        pen, shadow = opts["pen"], opts["shadowPen"]
        return (opts["fillLevel"] is None and not opts["stepMode"] and pen is not None and pen.isCosmetic()
                and (shadow is None or shadow.isCosmetic()))

    def dataBounds(self, ax: int, frac: float = 1.0, orthoRange=None):
        if frac >= 1.0 and orthoRange is None and ax in (0, 1) and self._plain() and self.data_extent():
            extent = self._extent
            return extent[2 * ax], extent[2 * ax + 1]
        return super().dataBounds(ax, frac, orthoRange)

    def boundingRect(self) -> QRectF:
        rect = self._boundingRect
        if rect is not None:
            return rect
        view = self.getViewBox()
        if not (self._plain() and isinstance(view, pg.ViewBox) and self.parentItem() is view.childGroup
                and self.transform().isIdentity()):
            return super().boundingRect()
        if not self.data_extent():  # nothing finite to draw: an empty rect, never one of NaN
            self._boundingRect = rect = QRectF()
            return rect
        px, py = view.viewPixelSize()
        pad = self._pen_padding() + self.extra_px
        x0, x1, y0, y1 = self._extent
        left, top, width, height = x0 - pad * px, y0 - pad * py, x1 - x0 + 2 * pad * px, y1 - y0 + 2 * pad * py
        if not math.isfinite(left + top + width + height):
            return super().boundingRect()
        self._boundingRect = rect = QRectF(left, top, width, height)
        return rect

    def _pen_padding(self) -> float:
        """``pixelPadding()``, computed again only when a pen is replaced (``setPen`` makes a new one)."""
        pen, shadow = self.opts["pen"], self.opts["shadowPen"]
        cached = self._padding
        if cached is None or cached[0] is not pen or cached[1] is not shadow:
            cached = self._padding = (pen, shadow, self.pixelPadding())
        return cached[2]


def finite_extent(x: np.ndarray | None, y: np.ndarray | None) -> tuple[float, ...]:
    """The extent of the finite samples along each axis (NaN breaks and infinities left out), or ``()``."""
    if x is None or y is None or len(x) == 0 or len(y) == 0:
        return ()
    extent: list[float] = []
    for data in (x, y):
        low, high = float(np.fmin.reduce(data)), float(np.fmax.reduce(data))  # NaN only where all are NaN
        if not (math.isfinite(low) and math.isfinite(high)):
            data = data[np.isfinite(data)]
            if len(data) == 0:
                return ()
            low, high = float(data.min()), float(data.max())
        extent += (low, high)
    return tuple(extent)
