"""The phase-plane direction field: the lesson's exercise as a function."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .oscillator import Oscillator, check_finite

__all__ = ["direction_field", "MAX_FIELD_POINTS"]

#: Most grid points per axis a field may have.
MAX_FIELD_POINTS = 1000


def _check_limits(name: str, limits: Sequence[float]) -> tuple[float, float]:
    try:
        low, high = limits
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a pair (min, max); got {limits!r}") from None
    low = check_finite(f"{name}[0]", low)
    high = check_finite(f"{name}[1]", high)
    if not low < high:
        raise ValueError(f"{name} must have min < max; got {limits!r}")
    if not math.isfinite(high - low):
        raise ValueError(f"{name} must span a finite range (max - min representable); got {limits!r}")
    return low, high


def _check_counts(n: int | Sequence[int]) -> tuple[int, int]:
    counts = (n, n) if isinstance(n, (int, np.integer)) and not isinstance(n, bool) else n
    try:
        nx, ny = counts
    except (TypeError, ValueError):
        raise ValueError(f"n must be an integer or a pair (nx, ny); got {n!r}") from None
    for value in (nx, ny):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 2 <= value <= MAX_FIELD_POINTS:
            raise ValueError(f"n must be integers from 2 to {MAX_FIELD_POINTS}; got {n!r}")
    return int(nx), int(ny)


def direction_field(
    osc: Oscillator,
    xlim: Sequence[float],
    ylim: Sequence[float],
    n: int | Sequence[int],
    t: float = 0.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Unit field vectors on a grid over ``xlim`` × ``ylim`` at time ``t``.

    Returns (X, Y, U, V), arrays of shape (ny, nx) from ``numpy.meshgrid``:
    grid positions and the direction of (x', v') normalised to length 1.
    Where the field vanishes (an equilibrium) or cannot be represented, the
    vector is zero: never a division by zero, never NaN.
    """
    x_low, x_high = _check_limits("xlim", xlim)
    y_low, y_high = _check_limits("ylim", ylim)
    nx, ny = _check_counts(n)
    t = check_finite("t", t)
    X, Y = np.meshgrid(np.linspace(x_low, x_high, nx), np.linspace(y_low, y_high, ny))
    U, V = osc.rhs([X, Y], t)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        # Scale by the larger component first so hypot never overflows.
        scale = np.maximum(np.abs(U), np.abs(V))
        usable = np.isfinite(scale) & (scale > 0)
        safe = np.where(usable, scale, 1.0)
        U_scaled, V_scaled = U / safe, V / safe
        length = np.hypot(U_scaled, V_scaled)
        length[~usable] = 1.0
        U = np.where(usable, U_scaled / length, 0.0)
        V = np.where(usable, V_scaled / length, 0.0)
    return X, Y, U, V
