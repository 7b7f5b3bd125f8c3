"""A curve item that keeps its full samples and draws them fast at screen resolution.

Two costs dominate painting curves with Qt's raster engine: every sample
becomes a segment, and pens wider than one pixel go through the path stroker,
which is 20 to 100 times slower than the one-pixel cosmetic line. So a
``ScreenCurve`` draws only the samples at least ``min_px`` apart on screen,
and gets a bold line by drawing its one-pixel path again shifted by one pixel
right and one pixel up ("passes"), which thickens it in every direction.
A curve against time (``monotonic_x``) is first reduced to each pixel
column's envelope, so a dense run paints as fast as a short one.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg

from .polyline import thin_indices

__all__ = ["ScreenCurve"]

#: Pixel offsets of the passes that make a bold line out of a one-pixel pen.
BOLD_OFFSETS = ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0))


class ScreenCurve(pg.PlotCurveItem):
    """``PlotCurveItem`` fed with all samples; paints those >= ``min_px`` apart on screen.

    ``samples`` keeps the full arrays and ``drawn`` the indices on screen,
    recomputed when the view pans, zooms or resizes. ``bold`` draws three
    shifted passes of a one-pixel pen instead of one. ``monotonic_x`` says x
    never decreases (a curve against time).
    """

    def __init__(self, *args, min_px: float = 1.5, bold: bool = True, monotonic_x: bool = False, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.min_px = min_px
        self.bold = bold
        self.monotonic_x = monotonic_x
        self.samples: tuple[np.ndarray, np.ndarray] = (np.empty(0), np.empty(0))
        self.drawn = np.empty(0, dtype=np.int64)
        self._view: pg.ViewBox | None = None
        self._pixel = (0.0, 0.0)

    def attach(self, view: pg.ViewBox) -> None:
        """Re-thin whenever ``view`` changes range or size."""
        self._view = view
        view.sigRangeChanged.connect(self.refresh)
        view.sigResized.connect(self.refresh)

    def set_samples(self, x: np.ndarray, y: np.ndarray) -> None:
        """Replace the samples (finite by the model's contract) and draw them."""
        self.samples = (x, y)
        self.refresh()

    def refresh(self, *_args) -> None:
        x, y = self.samples
        self._pixel = self._view.viewPixelSize() if self._view is not None else (0.0, 0.0)
        self.drawn = thin_indices(x, y, self._pixel, self.min_px, self.monotonic_x)
        self.setData(x[self.drawn], y[self.drawn], skipFiniteCheck=True)

    def paint(self, painter, option, widget) -> None:
        if not self.bold:
            super().paint(painter, option, widget)
            return
        px, py = self._pixel
        for dx, dy in BOLD_OFFSETS:
            painter.translate(dx * px, dy * py)
            super().paint(painter, option, widget)
            painter.translate(-dx * px, -dy * py)
