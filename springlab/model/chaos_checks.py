"""The argument checks and the sampling period the chaos tools share (orbit diagram, basins, λ)."""

from __future__ import annotations

import math

import numpy as np

from .checks import check_finite
from .oscillator import Oscillator

__all__ = ["check_oscillator", "check_int", "check_wrap", "check_limits", "sampling_period"]


def check_oscillator(osc: object) -> Oscillator:
    if not isinstance(osc, Oscillator):
        raise ValueError(f"osc must be an Oscillator; got {type(osc).__name__}")
    return osc


def check_int(name: str, value: object, low: int, high: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not low <= value <= high:
        raise ValueError(f"{name} must be an integer from {low} to {high}; got {value!r}")
    return int(value)


def check_wrap(wrap: object) -> float | None:
    return None if wrap is None else check_finite("wrap", wrap, positive=True)


def check_limits(name: str, limits: object) -> tuple[float, float]:
    try:
        low, high = limits  # type: ignore[misc]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a pair (low, high) of finite numbers; got {limits!r}") from None
    low = check_finite(f"{name}[0]", low)
    high = check_finite(f"{name}[1]", high)
    if not low < high:
        raise ValueError(f"{name} must have low < high; got {limits!r}")
    if not math.isfinite(high - low):
        raise ValueError(f"{name} must span a finite range (high - low representable); got {limits!r}")
    return low, high


def sampling_period(osc: Oscillator, what: str) -> tuple[float, bool]:
    """The time between samples and whether it is the driving period (see the module docstring)."""
    if osc.is_driven:
        if not osc.omega > 0:
            raise ValueError(f"omega must be > 0 for {what} of a driven system, which samples at whole driving "
                             f"periods 2π/ω; got omega={osc.omega!r}")
        return 2.0 * math.pi / osc.omega, True
    return (2.0 * math.pi * math.sqrt(osc.m / abs(osc.k)) if osc.k else 2.0 * math.pi), False
