"""A curve item that keeps its full samples and draws them at screen resolution."""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg

from .polyline import thin_indices

__all__ = ["ScreenCurve"]


class ScreenCurve(pg.PlotCurveItem):
    """``PlotCurveItem`` fed with all samples; paints only those >= ``min_px`` apart on screen.

    ``samples`` keeps the full arrays and ``drawn`` the indices on screen,
    recomputed when the view pans, zooms or resizes.
    """

    def __init__(self, *args, min_px: float = 1.5, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.min_px = min_px
        self.samples: tuple[np.ndarray, np.ndarray] = (np.empty(0), np.empty(0))
        self.drawn = np.empty(0, dtype=np.int64)
        self._view: pg.ViewBox | None = None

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
        pixel = self._view.viewPixelSize() if self._view is not None else (0.0, 0.0)
        self.drawn = thin_indices(x, y, pixel, self.min_px)
        self.setData(x[self.drawn], y[self.drawn], skipFiniteCheck=True)
