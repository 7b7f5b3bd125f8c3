"""Thin a polyline to screen resolution before it is stroked.

Qt strokes wide pens segment by segment, so a 5,000-sample curve costs
milliseconds to paint although most of its segments are far shorter than a
pixel. Keeping only samples at least ``min_px`` apart on screen (plus the
first and last) changes the drawn line by less than ``min_px`` and makes the
paint proportional to the curve's length on screen, not to its sample count.
The kept samples are the solution's own, unchanged.

A curve against time (x monotonic) can be far denser than that: a
200,000-step run of a driven spring swings across the plot hundreds of
times per pixel column, and the greedy thinning keeps almost every sample
(100,000 segments, tens of ms per paint). For such curves ``monotonic_x``
first keeps, in each pixel column, the first, the lowest, the highest and
the last sample (the M4 aggregation): the one-pixel line through them covers
exactly the pixels the full line covers, with at most four samples per column.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["thin_indices", "column_envelope"]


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


@njit(cache=True)
def _m4(x, y, inv_px):
    n = x.shape[0]
    keep = np.empty(n, dtype=np.int64)
    count = 0
    i = 0
    origin = x[0] if n else 0.0
    while i < n:
        column = np.floor((x[i] - origin) * inv_px)
        first = i
        low = high = i
        i += 1
        while i < n and np.floor((x[i] - origin) * inv_px) == column:
            if y[i] < y[low]:
                low = i
            if y[i] > y[high]:
                high = i
            i += 1
        last = i - 1
        # In sample order, each once.
        a, b = (low, high) if low <= high else (high, low)
        for index in (first, a, b, last):
            if count == 0 or keep[count - 1] < index:
                keep[count] = index
                count += 1
    return keep[:count]


def column_envelope(x: np.ndarray, y: np.ndarray, px: float) -> np.ndarray:
    """Indices of the first, lowest, highest and last sample of each ``px``-wide column of increasing ``x``."""
    return _m4(np.ascontiguousarray(x, dtype=float), np.ascontiguousarray(y, dtype=float), 1.0 / px)


def thin_indices(x: np.ndarray, y: np.ndarray, pixel_size: tuple[float, float], min_px: float = 1.5,
                 monotonic_x: bool = False) -> np.ndarray:
    """Indices of the samples to draw so that consecutive ones are >= ``min_px`` apart on screen.

    ``monotonic_x`` (x never decreases, as time does) keeps the column envelope first, see above.
    """
    px, py = pixel_size
    if not (px > 0 and py > 0 and np.isfinite(px) and np.isfinite(py)):
        return np.arange(len(x))
    x = np.ascontiguousarray(x, dtype=float)
    y = np.ascontiguousarray(y, dtype=float)
    if monotonic_x and len(x) > 2:
        envelope = _m4(x, y, 1.0 / px)
        return envelope[_greedy(x[envelope], y[envelope], 1.0 / px, 1.0 / py, float(min_px))]
    return _greedy(x, y, 1.0 / px, 1.0 / py, float(min_px))
