"""Axis ranges that follow the data without jittering on every slider tick.

A range only changes when the data leaves it or shrinks to a small part of
it; the new range is padded and snapped to round numbers, so small parameter
changes leave the axes still.
"""

from __future__ import annotations

import math

__all__ = ["stable_range", "nice_ceiling", "growth_cap"]

#: Automatic ranges show at most this many times the scale of the motion.
GROWTH_CAP_FACTOR = 20.0

#: Fraction of the range the data may shrink to before the range shrinks.
SHRINK_BELOW = 0.35
PADDING = 0.08


def nice_ceiling(value: float) -> float:
    """The smallest of 1, 2, 2.5, 5 × 10ⁿ that is >= ``value`` (> 0)."""
    if value <= 0 or not math.isfinite(value):
        return 1.0
    exponent = math.floor(math.log10(value))
    for mantissa in (1.0, 2.0, 2.5, 5.0, 10.0):
        candidate = mantissa * 10.0**exponent
        if candidate >= value * (1 - 1e-12):
            return candidate
    return 10.0 ** (exponent + 1)


def _snapped(low: float, high: float) -> tuple[float, float]:
    span = max(high - low, 1e-9, 1e-9 * max(abs(low), abs(high)))
    pad = span * PADDING
    low, high = low - pad, high + pad
    unit = nice_ceiling((high - low) / 10)
    return math.floor(low / unit) * unit, math.ceil(high / unit) * unit


def stable_range(current: tuple[float, float] | None, low: float, high: float) -> tuple[float, float]:
    """The range to show data spanning [low, high], keeping ``current`` if it still fits well."""
    if not (math.isfinite(low) and math.isfinite(high)):
        return current if current is not None else (-1.0, 1.0)
    if current is not None:
        c_low, c_high = current
        inside = c_low <= low and high <= c_high
        if inside and (high - low) >= SHRINK_BELOW * (c_high - c_low):
            return current
    return _snapped(low, high)


def growth_cap(x0: float, v0: float, steady_amplitude: float | None = None) -> float:
    """Half-size beyond which automatic ranges stop following a growing run.

    ``GROWTH_CAP_FACTOR`` times the scale of the motion: the initial state and
    the driven steady-state amplitude (when known and finite), at least 1. Stable motion stays well
    inside; an inverted spring or a diverging scheme would otherwise stretch
    the axes to 10¹⁶ and flatten everything else.
    """
    scale = max(abs(x0), abs(v0), 1.0)
    if steady_amplitude is not None and math.isfinite(steady_amplitude):
        scale = max(scale, steady_amplitude)
    return GROWTH_CAP_FACTOR * scale
