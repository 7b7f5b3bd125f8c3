"""The direction field as short screen segments, in one compiled pass over the grid.

The phase plane redraws its field on every parameter change: a 25 × 25 grid
normalised, optionally scaled by speed, and turned into endpoint pairs. As
numpy expressions that is some thirty array operations, whose per-call cost
(not the arithmetic) made it a tenth of a redraw; one loop does the same in
microseconds. The loop takes the field's raw derivatives (x', v') as the
model's ``rhs`` gives them, so every force law draws the same way.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from springlab.jit_cache import NUMBA_CAN_CACHE

__all__ = ["field_segments", "grid_centres"]


@njit(cache=NUMBA_CAN_CACHE, error_model="numpy")
def _segments(xs, ys, u, a, px, py, length_px, scaled, out_x, out_y):
    """Endpoints of segments centred on the grid (xs[i], ys[j]) along (u, a)[j, i] seen on screen.

    The screen direction (u/px, a/py) is parallel to (u·py, a·px) divided by the larger of |u| and |a|:
    no overflow at any pixel size. A point whose field vanishes or is not finite gets a zero-length
    segment. ``scaled`` makes each segment's length proportional to its screen speed, the fastest
    ``length_px`` long, compared in logarithms so that speeds beyond the float range still order.
    """
    ny, nx = u.shape
    top = -math.inf
    if scaled:
        for j in range(ny):
            for i in range(nx):
                big = max(abs(u[j, i]), abs(a[j, i]))
                if big > 0 and math.isfinite(u[j, i]) and math.isfinite(a[j, i]):
                    norm = math.hypot(u[j, i] / big * py, a[j, i] / big * px)
                    top = max(top, math.log(big) + math.log(norm) - math.log(px) - math.log(py))
    k = 0
    for j in range(ny):
        y = ys[j]
        for i in range(nx):
            x = xs[i]
            half_x = 0.0
            half_y = 0.0
            big = max(abs(u[j, i]), abs(a[j, i]))
            if big > 0 and math.isfinite(u[j, i]) and math.isfinite(a[j, i]):
                su = u[j, i] / big * py
                sv = a[j, i] / big * px
                norm = math.hypot(su, sv)
                half = 0.5 * length_px
                if scaled:
                    speed = math.log(big) + math.log(norm) - math.log(px) - math.log(py)
                    half *= math.exp(speed - top)
                half_x = half * su / norm * px
                half_y = half * sv / norm * py
            out_x[k] = x - half_x
            out_x[k + 1] = x + half_x
            out_y[k] = y - half_y
            out_y[k + 1] = y + half_y
            k += 2


def grid_centres(low: float, high: float, n: int) -> np.ndarray:
    """``n`` points at the centres of ``n`` equal cells of [low, high]: no segment is cut at the border."""
    step = (high - low) / n
    return low + step * (np.arange(n) + 0.5)


def field_segments(xs: np.ndarray, ys: np.ndarray, u: np.ndarray, a: np.ndarray,
                   pixel_size: tuple[float, float], length_px: float, scaled: bool = False,
                   ) -> tuple[np.ndarray, np.ndarray]:
    """x and y arrays of endpoint pairs (for ``connect="pairs"``): a segment ``length_px`` long on screen
    at every grid point (xs[i], ys[j]) along the field (u, a)[j, i], or scaled by speed.

    ``pixel_size`` is the data size of one pixel along x and v (finite, positive).
    """
    px, py = (float(size) for size in pixel_size)
    u = np.ascontiguousarray(u, dtype=float)
    a = np.ascontiguousarray(a, dtype=float)
    out_x = np.empty(2 * u.size)
    out_y = np.empty(2 * u.size)
    _segments(np.ascontiguousarray(xs, dtype=float), np.ascontiguousarray(ys, dtype=float), u, a,
             px, py, float(length_px), bool(scaled), out_x, out_y)
    return out_x, out_y

