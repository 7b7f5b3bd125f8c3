"""A recording as the plots draw it: lined up with the model's run, with a velocity for the phase plane.

The model's run starts at t = 0 from equilibrium's coordinates; a sensor
records from its own clock and its own zero. The points are drawn at
(t0 + t − t₁, x − x_eq): ``x_eq`` where equilibrium sits (the fit's, or the
recording's tail), ``t0`` the run's time at the first sample. A recording
holds no velocity and differences of noisy positions are mostly noise, so v
is a Savitzky-Golay derivative (a cubic fitted over a sliding window of
about a quarter of a period, ``scipy.signal.savgol_filter``) on a uniform
grid laid over the recording, read back at the measured times. The
``measured`` product is those points for the state's measurement and
alignment (``panels.fit.x_eq`` and ``t0``): a few milliseconds, inline.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from springlab.app.compute.products import Progress, product
from springlab.app.state.value import Session
from springlab.model import Measurement
from springlab.model.fit_guess import read_recording

__all__ = ["MeasuredPoints", "measured", "measured_points", "smoothed_velocity", "WINDOW_PER_PERIOD", "POLYORDER"]

#: The derivative's window, as a fraction of the recording's period.
WINDOW_PER_PERIOD = 1 / 4
#: Degree of the polynomial fitted over each window.
POLYORDER = 3


@dataclass(frozen=True)
class MeasuredPoints:
    """The recording in the run's coordinates: ``t`` [s], ``x`` [m] from equilibrium and ``v`` [m/s]."""

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    x_eq: float


def smoothed_velocity(t: np.ndarray, x: np.ndarray, period: float | None) -> np.ndarray:
    """dx/dt at the times ``t`` by a Savitzky-Golay derivative over about ``WINDOW_PER_PERIOD`` of ``period``."""
    from scipy.signal import savgol_filter  # loaded when a recording is first drawn

    n = len(t)
    if n < POLYORDER + 2:
        return np.gradient(x, t)
    grid = np.linspace(float(t[0]), float(t[-1]), n)
    step = float(grid[1] - grid[0])
    span = period * WINDOW_PER_PERIOD if period and math.isfinite(period) else (t[-1] - t[0]) / 80
    window = max(POLYORDER + 2, round(span / step) | 1)
    window = min(window, n if n % 2 else n - 1)
    v = savgol_filter(np.interp(grid, t, x), window, POLYORDER, deriv=1, delta=step)
    return np.interp(t, grid, v)


def measured_points(measurement: Measurement, x_eq: float | None, t0: float) -> MeasuredPoints | None:
    """The points of a position recording lined up with the run; ``None`` for an accelerometer's (no x to draw)."""
    if measurement.quantity != "x":
        return None
    reading = read_recording(measurement, None)
    offset = reading.offset if x_eq is None else x_eq
    period = 2 * math.pi / reading.omega_d if reading.omega_d else None
    x = measurement.x - offset
    v = smoothed_velocity(measurement.t, measurement.x, period)
    return MeasuredPoints(t0 + (measurement.t - measurement.t[0]), x, v, float(offset))


@product(reads=("measurement", "panels.fit.x_eq", "panels.fit.t0"))
def measured(doc: Session, view, progress: Progress) -> MeasuredPoints | None:
    """The state's measurement as the plots draw it; ``None`` without one or for an accelerometer's."""
    settings = doc.panels.fit
    return None if doc.measurement is None else measured_points(doc.measurement, settings.x_eq, settings.t0)
