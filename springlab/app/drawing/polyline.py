"""Thin a polyline to screen resolution before it is stroked.

Qt strokes wide pens segment by segment, so a 5,000-sample curve costs
milliseconds to paint although most of its segments are far shorter than a
pixel. Keeping only samples at least ``min_px`` apart on screen (plus the
first and last) changes the drawn line by less than ``min_px`` and makes the
paint proportional to the curve's length on screen, not to its sample count.
The kept samples are the solution's own, unchanged. A NaN sample (a break
between pieces drawn with ``connect="finite"``) is always kept, and so is the
first sample after it, so thinning never joins two pieces.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from springlab.jit_cache import NUMBA_CAN_CACHE

__all__ = ["thin_indices", "column_extrema_indices"]


@njit(cache=NUMBA_CAN_CACHE)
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
    restart = not (np.isfinite(last_x) and np.isfinite(last_y))
    limit = min_px * min_px
    for i in range(1, n - 1):
        sx = x[i] * inv_px
        sy = y[i] * inv_py
        if not (np.isfinite(sx) and np.isfinite(sy)):
            if not restart:  # one break is enough between two pieces
                keep[count] = i
                count += 1
            restart = True
            continue
        dx = sx - last_x
        dy = sy - last_y
        if restart or dx * dx + dy * dy >= limit:
            keep[count] = i
            count += 1
            last_x = sx
            last_y = sy
            restart = False
    if n > 1:
        keep[count] = n - 1
        count += 1
    return keep[:count]


@njit(cache=NUMBA_CAN_CACHE)
def _m4(t, y, inv_pt):
    n = t.shape[0]
    keep = np.empty(n, dtype=np.int64)
    count = 0
    i = 0
    origin = t[0] if n else 0.0  # columns counted from the first sample: exact for any time offset
    while i < n:
        column = np.floor((t[i] - origin) * inv_pt)
        first = i
        lo = i
        hi = i
        j = i + 1
        while j < n and np.floor((t[j] - origin) * inv_pt) == column:
            if y[j] < y[lo]:
                lo = j
            if y[j] > y[hi]:
                hi = j
            j += 1
        last = j - 1
        a = min(lo, hi)
        b = max(lo, hi)
        keep[count] = first
        count += 1
        if a != first:
            keep[count] = a
            count += 1
        if b != a and b != first:
            keep[count] = b
            count += 1
        if last != b and last != first:
            keep[count] = last
            count += 1
        i = j
    return keep[:count]


def column_extrema_indices(t: np.ndarray, y: np.ndarray, pixel_width: float) -> np.ndarray:
    """For increasing ``t``: per pixel column the first, lowest, highest and last sample, in order.

    This "M4" reduction draws the same pixels as the full curve (its envelope
    and its joins between columns) with at most four samples per column, so a
    long run squeezed into a plot costs a fixed number of segments however
    many periods it spans. ``t`` must be finite and non-decreasing.
    """
    if not (pixel_width > 0 and np.isfinite(pixel_width)) or len(t) < 5:
        return np.arange(len(t))
    return _m4(np.ascontiguousarray(t, dtype=float), np.ascontiguousarray(y, dtype=float), 1.0 / pixel_width)


def thin_indices(x: np.ndarray, y: np.ndarray, pixel_size: tuple[float, float], min_px: float = 1.5) -> np.ndarray:
    """Indices of the samples to draw so that consecutive ones are >= ``min_px`` apart on screen."""
    px, py = pixel_size
    if len(x) < 3 or not (px > 0 and py > 0 and np.isfinite(px) and np.isfinite(py)):
        # Up to two samples are all kept anyway; an empty curve (a plot before its first draw)
        # then never calls into numba, whose first call in a process costs a few tenths of a second.
        return np.arange(len(x))
    return _greedy(np.ascontiguousarray(x, dtype=float), np.ascontiguousarray(y, dtype=float),
                  1.0 / px, 1.0 / py, float(min_px))

