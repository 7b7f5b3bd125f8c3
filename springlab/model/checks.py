"""Validation shared by every entry point of the model, so its messages read the same everywhere."""

from __future__ import annotations

import math
from numbers import Real

import numpy as np

__all__ = ["check_finite", "shown"]


def check_finite(name: str, value: object, *, positive: bool = False) -> float:
    """Return ``value`` as a float, or raise ``ValueError`` naming ``name``.

    Shared by every validating entry point so that messages read the same:
    the argument, the value given, and what is allowed.
    """
    if type(value) is float and math.isfinite(value) and (value > 0.0 or not positive):
        return value  # the common case, without the checks below (a slider's move runs it a dozen times)
    allowed = "a finite real number" + (" greater than 0" if positive else "")
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        raise ValueError(f"{name} must be {allowed}; got {shown(value)} ({type(value).__name__})")
    try:
        number = float(value)
    except OverflowError:  # an int past the float range, e.g. 10**400
        number = math.inf
    if not math.isfinite(number) or (positive and number <= 0.0):
        raise ValueError(f"{name} must be {allowed}; got {shown(value)}")
    return number


def shown(value: object) -> str:
    """A value as a message shows it: short, and never Python's advice about long integers."""
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 10**15:
        digits = len(str(abs(value))) if abs(value) < 10**4000 else "over 4000"
        return f"an integer of {digits} digits"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
