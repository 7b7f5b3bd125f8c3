"""A curve item that keeps its full samples and draws them fast at screen resolution.

Two costs dominate painting curves with Qt's raster engine: every sample
becomes a segment, and pens wider than one pixel go through the path stroker,
which is 20 to 100 times slower than the one-pixel cosmetic line. So a
``ScreenCurve`` draws only the samples at least ``min_px`` apart on screen,
and gets a bold line by drawing its one-pixel path again shifted by one pixel
right and one pixel up ("passes"), which thickens it in every direction.

A long run squeezed into a plot is a third cost: 1,400 s of oscillation is a
few hundred thousand segments even a pixel apart. Curves over an increasing
axis (x(t)) keep, per pixel column, only the samples that set what the column
shows (``column_extrema_indices``), so they cost a fixed number of segments.
Other curves (a phase-plane orbit going round the same loop a hundred times)
are capped at ``max_points``: past it they are thinned with a step that many
times coarser, which only shows where the curve retraces itself.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg

from springlab.app.drawing.bounded_curve import BoundedCurve
from springlab.app.drawing.line_passes import BOLD_OFFSETS, HEAVY_OFFSETS, line_offsets, paint_bold, strokes_one_path
from springlab.app.drawing.polyline import column_extrema_indices, thin_indices
from springlab.app.drawing.view_scale import same_scale, scale_watch

__all__ = ["ScreenCurve", "MAX_POINTS", "BOLD_OFFSETS", "HEAVY_OFFSETS", "line_offsets", "paint_bold",
           "screen_indices", "strokes_one_path"]

#: Most samples one curve draws, unless told otherwise (about 3 ms a pass with Qt's raster engine).
MAX_POINTS = 30_000

class ScreenCurve(BoundedCurve):
    """``PlotCurveItem`` fed with all samples; paints those >= ``min_px`` apart on screen.

    ``samples`` keeps the full arrays and ``drawn`` the indices on screen,
    recomputed when the view pans, zooms or resizes. ``bold`` draws three
    shifted passes of a one-pixel pen instead of one. ``finite=False`` allows
    NaN samples as breaks between pieces (with ``connect="finite"``).
    ``increasing=True`` says the x samples never decrease (a time axis).
    """

    def __init__(self, *args, min_px: float = 1.5, bold: bool = True, finite: bool = True,
                 increasing: bool = False, max_points: int = MAX_POINTS, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.min_px = min_px
        self.bold = bold
        self.finite = finite
        self.increasing = increasing
        self.max_points = max_points
        self.samples: tuple[np.ndarray, np.ndarray] = (np.empty(0), np.empty(0))
        self.drawn = np.empty(0, dtype=np.int64)
        self._view: pg.ViewBox | None = None
        self._pixel = (0.0, 0.0)
        self._thinned_for: tuple = (None, None, None)  # (pixel size, x, y) of the last thinning

    @property
    def extra_px(self) -> float:
        """The bold or heavy passes reach one pixel past the samples: the bounds cover them."""
        return 1.0 if self.bold or self.weight > 1.0 else 0.0

    def attach(self, view: pg.ViewBox) -> None:
        """Re-thin whenever ``view`` changes scale (``scale_watch``)."""
        self._view = view
        scale_watch(view).connect(self._rescaled)

    def set_samples(self, x: np.ndarray, y: np.ndarray) -> None:
        """Replace the samples (finite by the model's contract, unless ``finite`` is off) and draw them."""
        self.samples = (x, y)
        self.refresh()

    def refresh(self) -> None:
        """Thin the samples at the view's current scale and draw them."""
        x, y = self.samples
        self._pixel = self._view.viewPixelSize() if self._view is not None else (0.0, 0.0)
        self._thinned_for = (self._pixel, x, y)
        self.drawn = self._thinned(x, y)
        self.setData(x[self.drawn], y[self.drawn], skipFiniteCheck=self.finite)

    def _rescaled(self) -> None:
        """The view moved or resized: thin again, unless these samples are thinned at this scale (a pan)."""
        x, y = self.samples
        pixel, thinned_x, thinned_y = self._thinned_for
        if thinned_x is x and thinned_y is y and same_scale(self._view.viewPixelSize(), pixel):
            return
        self.refresh()

    def _thinned(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return screen_indices(x, y, self._pixel, self.min_px, self.increasing, self.max_points)

    def paint(self, painter, option, widget) -> None:
        if self.bold or self.weight > 1.0:
            paint_bold(self, painter, option, widget, self._pixel, line_offsets(self.bold, self.weight))
        else:
            pg.PlotCurveItem.paint(self, painter, option, widget)


def screen_indices(x: np.ndarray, y: np.ndarray, pixel: tuple[float, float], min_px: float,
                   increasing: bool = False, max_points: int = MAX_POINTS) -> np.ndarray:
    """Indices of the samples a curve draws at ``pixel`` (the view's pixel size in data units).

    Samples ``min_px`` apart on screen; over an increasing ``x``, first the
    samples that set each pixel column; otherwise at most ``max_points``.
    """
    if increasing:
        columns = column_extrema_indices(x, y, pixel[0])
        return columns[thin_indices(x[columns], y[columns], pixel, min_px)]
    step = min_px
    drawn = thin_indices(x, y, pixel, step)
    for _ in range(4):  # the count falls about as fast as the step grows
        if len(drawn) <= max_points:
            return drawn
        step *= 1.1 * len(drawn) / max_points
        drawn = thin_indices(x, y, pixel, step)
    keep = np.linspace(0, len(drawn) - 1, max_points).round().astype(np.int64)
    return drawn[np.unique(keep)]
