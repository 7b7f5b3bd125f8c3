"""A fit's starting point, read off the recording the way a student would read its plot.

Equilibrium is the mean of the last quarter; the damped frequency is the
strongest line of the spectrum; the decay rate is the slope of the log of the
swing's height, period by period; the initial state is a parabola through
the first tenth of a period. From these, free m or k and b start where a
linear spring with that frequency and decay would put them; a fit from
there rarely lands in a wrong minimum.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .measurement import spectrum
from .oscillator import Oscillator
from .recording import Measurement

__all__ = ["Reading", "read_recording", "effective_stiffness"]

#: Most uniform samples the recording is resampled to for its spectrum and swings (two per measured one).
_SPECTRUM_SAMPLES = 1 << 17


@dataclass(frozen=True)
class _Uniform:
    """Uniform samples (t, x), what ``spectrum`` reads."""

    t: np.ndarray
    x: np.ndarray


@dataclass(frozen=True)
class Reading:
    """What the recording says at a glance: its offset, frequency, decay and initial state.

    ``offset`` is x_eq [m] or the accelerometer's a_offset [m/s²];
    ``omega_d`` [rad/s] and ``decay`` γ [1/s] (the swing falls as e^(−γt))
    are ``None`` when the data do not show them; ``x0`` [m] and ``v0`` [m/s]
    are from equilibrium at the first measured time.
    """

    offset: float
    omega_d: float | None
    decay: float | None
    amplitude: float
    x0: float
    v0: float

    @property
    def omega0(self) -> float | None:
        """Undamped frequency √(ω_d² + γ²) of a linear spring swinging so [rad/s]."""
        if self.omega_d is None:
            return None
        return math.hypot(self.omega_d, self.decay or 0.0)


def _tail_mean(tau: np.ndarray, y: np.ndarray) -> float:
    return float(np.mean(y[tau >= 0.75 * tau[-1]]))


def _frequency(tau: np.ndarray, y: np.ndarray) -> tuple[float | None, np.ndarray, np.ndarray]:
    """The strongest frequency of y (centred) and the uniform resampling it was read from."""
    grid = np.linspace(0.0, tau[-1], min(_SPECTRUM_SAMPLES, max(64, 2 * len(tau))))
    uniform = np.interp(grid, tau, y)
    peak = spectrum(_Uniform(grid, uniform), window="hann").peak()
    return (None if peak is None else float(peak[0])), grid, uniform


def _decay(grid: np.ndarray, centred: np.ndarray, omega_d: float) -> tuple[float | None, float]:
    """(γ, amplitude): the slope of ln(swing height) per period, and the first swing's height."""
    period = 2.0 * math.pi / omega_d
    dt = grid[1] - grid[0]
    width = max(1, min(len(grid) // 4, round(period / 12.0 / dt)))
    padded = np.pad(centred, (width // 2, width - 1 - width // 2), mode="edge")  # no dip to 0 at the ends
    smooth = np.convolve(padded, np.ones(width) / width, mode="valid")
    noise = float(np.std(centred - smooth))
    cycle = np.floor(grid / period).astype(np.int64)
    starts = np.flatnonzero(np.diff(cycle, prepend=-1))
    full = starts[:-1][np.diff(starts) >= 4]  # whole periods with a few samples: the last one is partial
    if len(full) == 0:
        return None, float(0.5 * np.ptp(centred))
    ends = starts[np.searchsorted(starts, full) + 1]
    heights = _swings(smooth, full, ends)
    times = (cycle[full] + 0.5) * period
    clear = heights > 3.0 * noise + 1e-300
    if np.count_nonzero(clear) < 2:
        return None, float(heights[0])
    slope = np.polyfit(times[clear], np.log(heights[clear]), 1)[0]
    return max(0.0, float(-slope)), float(heights[0])


def _swings(smooth: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """Half the peak-to-peak of ``smooth`` over each [starts[i], ends[i]), in one pass."""
    bounds = np.stack([starts, ends], axis=1).ravel()
    if bounds[-1] == len(smooth):
        bounds = bounds[:-1]
    highs = np.maximum.reduceat(smooth, bounds)[::2]
    lows = np.minimum.reduceat(smooth, bounds)[::2]
    return 0.5 * (highs - lows)[:len(starts)]


def _start(tau: np.ndarray, y: np.ndarray, window: float) -> tuple[float, float]:
    """(y, y') at tau = 0 from a parabola through the samples of the first ``window`` seconds."""
    inside = tau <= window
    if np.count_nonzero(inside) < 5:
        inside = np.arange(len(tau)) < min(len(tau), 5)
    coefficients = np.polyfit(tau[inside], y[inside], 2)
    return float(coefficients[2]), float(coefficients[1])


def read_recording(measurement: Measurement, fallback_omega: float | None) -> Reading:
    """Offset, frequency, decay and initial state of ``measurement``; ``fallback_omega`` if no line shows."""
    tau = measurement.t - measurement.t[0]
    y = measurement.values
    offset = _tail_mean(tau, y)
    omega_d, grid, uniform = _frequency(tau, y - offset)
    if omega_d is None or omega_d * tau[-1] < 2.0 * math.pi:  # less than a period: the line says nothing
        omega_d = fallback_omega
    decay, amplitude = (None, float(0.5 * np.ptp(y))) if omega_d is None else _decay(grid, uniform, omega_d)
    window = (0.1 * 2.0 * math.pi / omega_d) if omega_d else 0.05 * tau[-1]
    y0, slope = _start(tau, y - offset, window)
    if measurement.quantity == "a":  # a = −ω₀²·x for the linear spring: a first position from the acceleration
        w2 = (omega_d or 1.0) ** 2 + (decay or 0.0) ** 2
        return Reading(offset, omega_d, decay, amplitude / w2, -y0 / w2, -slope / w2)
    return Reading(offset, omega_d, decay, amplitude, y0, slope)


def effective_stiffness(osc: Oscillator, amplitude: float) -> float:
    """The spring's stiffness over one swing of ``amplitude`` by harmonic balance: (1/πX)∫F(X·cos θ)cos θ dθ."""
    if amplitude <= 0.0 or osc.is_linear:
        return osc.k
    theta = np.linspace(0.0, 2.0 * math.pi, 64, endpoint=False)
    with np.errstate(all="ignore"):
        force = np.asarray(osc.spring_force(amplitude * np.cos(theta)), dtype=float)
    value = float(2.0 * np.mean(force * np.cos(theta)) / amplitude)
    return value if math.isfinite(value) else osc.k
