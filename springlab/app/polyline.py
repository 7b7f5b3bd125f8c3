"""Thin a polyline to screen resolution before it is stroked.

Qt strokes wide pens segment by segment, so a 5,000-sample curve costs
milliseconds to paint although most of its segments are far shorter than a
pixel. Keeping only samples at least ``min_px`` apart on screen (plus the
first and last) changes the drawn line by less than ``min_px`` and makes the
paint proportional to the curve's length on screen, not to its sample count.
The kept samples are the solution's own, unchanged.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["thin_indices"]


@njit(cache=True)
def _greedy(x, y, inv_px, inv_py, min_px):
    n = x.shape[0]
    keep = np.empty(n, dtype=np.int64)
    count = 0
    if n == 0:
        return keep[:0]
    keep[0] = 0
    count = 1
    last_x = x[0] * inv_px
    last_y = y[0] * inv_py
    limit = min_px * min_px
    for i in range(1, n - 1):
        sx = x[i] * inv_px
        sy = y[i] * inv_py
        dx = sx - last_x
        dy = sy - last_y
        if dx * dx + dy * dy >= limit:
            keep[count] = i
            count += 1
            last_x = sx
            last_y = sy
    if n > 1:
        keep[count] = n - 1
        count += 1
    return keep[:count]


def thin_indices(x: np.ndarray, y: np.ndarray, pixel_size: tuple[float, float], min_px: float = 1.5) -> np.ndarray:
    """Indices of the samples to draw so that consecutive ones are >= ``min_px`` apart on screen."""
    px, py = pixel_size
    if len(x) < 3 or not (px > 0 and py > 0 and np.isfinite(px) and np.isfinite(py)):
        # Up to two samples are all kept anyway; an empty curve (a plot before its first draw)
        # then never calls into numba, whose first call in a process costs a few tenths of a second.
        return np.arange(len(x))
    return _greedy(np.ascontiguousarray(x, dtype=float), np.ascontiguousarray(y, dtype=float),
                   1.0 / px, 1.0 / py, float(min_px))
