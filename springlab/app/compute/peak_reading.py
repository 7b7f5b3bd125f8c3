"""What the measure tool reads off a shown x(t): its peaks, what two of them measure, a linear motion's split.

Plain model calls on a solution already computed (``peaks``,
``decrement``, ``transient_and_steady``); the tool asks for them when the
user clicks, and they take well under a millisecond per thousand samples.
"""

from __future__ import annotations

import numpy as np

from springlab.model import (
    Oscillator,
    PeakMeasurement,
    Peaks,
    Solution,
    decrement,
    has_linear_laws,
    peaks,
    transient_and_steady,
)

__all__ = ["chosen", "peaks_of", "measure_between", "splits", "split_of"]


def peaks_of(solution: Solution | None) -> Peaks:
    """Every maximum of ``solution``'s x(t), refined between samples (none without three samples)."""
    if solution is None or len(solution.t) < 3:
        return Peaks(np.empty(0), np.empty(0), np.empty(0, dtype=np.int64))
    return peaks(solution)


def chosen(found: Peaks, indices: list[int]) -> Peaks:
    """The peaks of ``found`` at ``indices`` (the ones the user marked)."""
    return Peaks(found.t[indices], found.x[indices])


def measure_between(found: Peaks, first: int, last: int) -> PeakMeasurement:
    """Period, amplitude, δ and ζ from peaks ``first`` and ``last`` of ``found``, ``last - first`` cycles apart."""
    return decrement((float(found.t[first]), float(found.x[first])), (float(found.t[last]), float(found.x[last])),
                     cycles=last - first)


def splits(osc: Oscillator | None) -> bool:
    """True when a motion of ``osc`` has a transient and a steady state to draw apart: linear and driven."""
    return osc is not None and has_linear_laws(osc) and osc.is_driven


def split_of(osc: Oscillator | None, solution: Solution | None) -> tuple[np.ndarray, np.ndarray] | None:
    """(x_transient, x_steady) at the solution's times, or None where the split does not apply."""
    if solution is None or osc is None or not has_linear_laws(osc) or len(solution.t) == 0:
        return None
    if solution.t[0] != 0.0:
        return None  # the closed form starts from (x0, v0) at t = 0
    try:
        return transient_and_steady(osc, float(solution.x[0]), float(solution.v[0]), solution.t)
    except ValueError:
        return None  # driven at resonance without damping: no steady state
