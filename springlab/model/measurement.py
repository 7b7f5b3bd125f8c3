"""Measuring a computed motion: its spectrum, its peaks, period, amplitude and damping.

Everything here reads the samples of a ``Solution`` (or any object with equal
arrays ``t`` and ``x`` sampled at t_i = t_0 + i·dt), the way a student reads a
plot: ``spectrum`` for the frequencies in x(t), ``peaks`` for its maxima,
``measure`` for the period, amplitude and logarithmic decrement read off those
maxima, and ``decrement`` for the same figures from two peaks picked by hand.
``transient_and_steady`` splits the closed-form linear motion into the part
that dies away and the part the driving keeps up, to set beside them.

All of them bound their work: at most ``MAX_MEASURE_SAMPLES`` samples (or
times) in, refused with a ``ValueError`` naming the argument past that. Only
numpy is used.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .analysis import steady_state_amplitude, steady_state_phase
from .exact import exact_solution, has_linear_laws
from .oscillator import Oscillator, check_finite
from .solution_samples import CHUNK, MAX_MEASURE_SAMPLES, read_samples
from .spectral import MIN_SPECTRUM_SAMPLES, WINDOWS, Spectrum, spectrum

if TYPE_CHECKING:
    from .simulate import Solution

__all__ = [
    "MAX_MEASURE_SAMPLES",
    "MIN_SPECTRUM_SAMPLES",
    "WINDOWS",
    "Spectrum",
    "spectrum",
    "Peaks",
    "peaks",
    "PeakMeasurement",
    "measure",
    "decrement",
    "transient_and_steady",
]



# -- peaks and what they measure -----------------------------------------------

@dataclass(frozen=True, eq=False)
class Peaks:
    """Local maxima of x(t): times ``t`` [s] and heights ``x`` [m], in time order.

    ``index`` is each maximum's sample index in the solution (``None`` for
    peaks given by hand, as to ``decrement``).
    """

    t: np.ndarray
    x: np.ndarray
    index: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.t)


def peaks(solution: Solution, *, skip: float = 0.0) -> Peaks:
    """The local maxima of x after ``skip`` seconds, their time and height refined between samples.

    A maximum is a sample above its neighbours, or a run of equal samples
    with a lower one on each side (then its middle, as in
    ``scipy.signal.find_peaks``); the first and last samples never are.
    Each strict maximum is refined by the parabola through it and its
    neighbours, and a maximum of two equal samples by the parabolas through
    each and its outer neighbour (its top midway between them): for a
    sinusoid of P >= 6 samples per period the height is off by at most
    (2π/P)⁴/42 of the amplitude and the time by at most (2π/P)²/58 of dt
    (the worst offsets of the peak between samples: midway for the height).
    Raises ``ValueError`` for the same inputs as ``spectrum``.
    """
    t0, dt, x = read_samples(solution, skip, minimum=1)
    offset = len(solution.t) - len(x)
    change = np.empty(max(len(x) - 1, 0), dtype=np.int8)  # the sign of each step, in chunks
    for start in range(0, len(change), CHUNK):
        change[start:start + CHUNK] = np.sign(np.diff(x[start:start + CHUNK + 1]))
    steps = np.flatnonzero(change)  # samples where x changes: plateaus count once
    if len(steps) < 2:
        return Peaks(np.empty(0), np.empty(0), np.empty(0, dtype=np.int64))
    rises = change[steps] > 0
    del change
    turns = np.flatnonzero(rises[:-1] & ~rises[1:])
    left = steps[turns] + 1  # first and last sample of each maximum's run
    right = steps[turns + 1]
    index = (left + right) // 2
    top = x[left]
    before, after = x[left - 1], x[right + 1]
    curvature = before - 2.0 * top + after  # < 0 at every strict maximum
    strict = left == right
    shift = np.where(strict, 0.5 * (before - after) / np.where(strict, curvature, -1.0), 0.0)
    position = np.where(strict, left + shift, 0.5 * (left + right))
    height = np.where(strict, top - 0.25 * (before - after) * shift, top)
    # Two equal samples are a peak midway between them: the parabolas through each with its outer
    # neighbour put the top (top − neighbour)/8 higher.
    pair = right == left + 1
    height = np.where(pair, top + (2.0 * top - before - after) / 16.0, height)
    return Peaks(t0 + position * dt, height, index + offset)


@dataclass(frozen=True, eq=False)
class PeakMeasurement:
    """Period, amplitude and damping read off the peaks of a motion.

    ``period`` [s] is the mean time from one peak to the next; ``amplitude``
    [m] the mean peak height above x = 0; ``decrement`` δ = (1/n)·ln(x_first /
    x_last) over the n = ``cycles`` periods between the first and last peak,
    and ``damping_ratio`` ζ = δ/√(4π² + δ²), what δ means for a free linear
    oscillator (for which δ = 2πζ/√(1 − ζ²) exactly). Each is ``None`` when
    it cannot be measured, and ``message`` then says why ("" when all are
    measured). In a steady driven motion δ ≈ 0: it measures how the peaks
    decay, which is the damping only for free motion.
    """

    peaks: Peaks
    cycles: int
    period: float | None
    amplitude: float | None
    decrement: float | None
    damping_ratio: float | None
    message: str = ""

    @property
    def frequency(self) -> float | None:
        """Angular frequency 2π/period [rad/s] of the peaks, ``None`` without a period."""
        return None if self.period is None else 2.0 * math.pi / self.period


def _from_peaks(found: Peaks, cycles: int) -> PeakMeasurement:
    """The ``PeakMeasurement`` of peaks spanning ``cycles`` periods from the first to the last."""
    count = len(found)
    if count == 0:
        return PeakMeasurement(found, 0, None, None, None, None,
                               "no peak: x has no local maximum there (it does not oscillate, or too briefly)")
    period = (float(found.t[-1] - found.t[0]) / cycles) if count > 1 else None
    low = int(np.argmin(found.x))
    if found.x[low] <= 0.0:
        why = (f"the peak at t = {found.t[low]:.6g} s is at x = {found.x[low]:.6g} <= 0: the amplitude and the "
               "decrement need peaks above the equilibrium x = 0")
        return PeakMeasurement(found, cycles, period, None, None, None,
                               why + ("" if count > 1 else "; one peak has no period"))
    amplitude = float(np.mean(found.x))
    if count == 1:
        return PeakMeasurement(found, 0, None, amplitude, None, None,
                               "only one peak: the period and the decrement need two")
    delta = math.log(float(found.x[0]) / float(found.x[-1])) / cycles
    zeta = delta / math.sqrt(4.0 * math.pi**2 + delta * delta)
    return PeakMeasurement(found, cycles, period, amplitude, delta, zeta)


def measure(solution: Solution, *, skip: float = 0.0) -> PeakMeasurement:
    """Period, amplitude, logarithmic decrement and damping ratio from the peaks after ``skip`` seconds.

    Uses every peak ``peaks(solution, skip=skip)`` finds (they are in the
    result): the period is the mean peak-to-peak time, the amplitude the
    mean peak height, δ = (1/n)·ln(x_first/x_last) over the n periods between
    the first and last peak. Pass the start of the steady state as ``skip``
    to read a driven motion's amplitude. Figures that cannot be measured
    (no peak, one peak, a peak at or below x = 0) are ``None`` with a
    ``message``. Raises ``ValueError`` for the same inputs as ``spectrum``.
    """
    found = peaks(solution, skip=skip)
    return _from_peaks(found, max(len(found) - 1, 0))


def _point(name: str, point: object) -> tuple[float, float]:
    try:
        t, x = point  # type: ignore[misc]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a peak (t, x) of two numbers; got {point!r}") from None
    return check_finite(f"{name}[0] (t)", t), check_finite(f"{name}[1] (x)", x)


def decrement(first: tuple[float, float], second: tuple[float, float], *, cycles: int = 1) -> PeakMeasurement:
    """Period, amplitude, decrement and damping ratio from two peaks (t, x) picked by hand.

    For an app's "click two peaks" readout: ``cycles`` is the number of
    periods from one to the other (1 for neighbouring peaks). The peaks may
    come in either order; the earlier is x_first, so a decaying motion gives
    δ = ln(x_first/x_second)/cycles > 0. The result is the same
    ``PeakMeasurement`` as ``measure`` gives, its ``peaks`` the two points.
    Raises ``ValueError`` naming the argument for non-finite numbers, two
    peaks at the same time, or ``cycles`` not a whole number >= 1.
    """
    (t1, x1), (t2, x2) = _point("first", first), _point("second", second)
    if isinstance(cycles, bool) or not isinstance(cycles, (int, np.integer)) or cycles < 1:
        raise ValueError(f"cycles must be a whole number >= 1 (periods between the peaks); got {cycles!r}")
    if t1 == t2:
        raise ValueError(f"first and second must be peaks at different times; both are at t = {t1!r}")
    if t2 < t1:
        (t1, x1), (t2, x2) = (t2, x2), (t1, x1)
    return _from_peaks(Peaks(np.array([t1, t2]), np.array([x1, x2])), int(cycles))


# -- transient and steady state ----------------------------------------------------

def transient_and_steady(osc: Oscillator, x0: float, v0: float, t: object) -> tuple[np.ndarray, np.ndarray]:
    """(x_transient, x_steady) at the times ``t``: the linear motion from (x0, v0) split in two.

    x_steady = X·sin(ω·t − φ) is the motion the driving A·sin(ω·t) keeps up
    (X and φ from ``steady_state_amplitude`` and ``steady_state_phase``);
    x_transient is the free motion from what is left of the initial state,
    (x0 − x_steady(0), v0 − x_steady'(0)), which dies away as e^(−ζ·ω₀·t)
    when b > 0 and k > 0. Their sum is ``exact_solution(osc, x0, v0, t)[0]``
    (to rounding). Without driving (A = 0 or ω = 0) x_steady is 0.

    Raises ``ValueError``, in words: for laws other than k·x, b·v and
    A·sin(ω·t), for driving at resonance without damping (b = 0, ω = ω₀),
    where the amplitude grows without bound and there is no steady state,
    for non-finite x0, v0 or t, and for more than ``MAX_MEASURE_SAMPLES`` times.
    """
    if not isinstance(osc, Oscillator):
        raise ValueError(f"osc must be an Oscillator; got {type(osc).__name__}")
    x0 = check_finite("x0", x0)
    v0 = check_finite("v0", v0)
    size = np.size(t)
    if size > MAX_MEASURE_SAMPLES:
        raise ValueError(f"t may hold at most {MAX_MEASURE_SAMPLES:,} times; got {size:,}")
    if not has_linear_laws(osc):
        raise ValueError("transient_and_steady needs the linear laws k·x, b·v and A·sin(ω·t): for other laws "
                         "the motion does not split into a free part and a steady state in closed form")
    free = dataclasses.replace(osc, A=0.0)
    if osc.A == 0.0 or osc.omega == 0.0:
        x_free, _ = exact_solution(free, x0, v0, t)
        return x_free, np.zeros_like(x_free)
    amplitude = steady_state_amplitude(osc)
    if math.isinf(amplitude):
        raise ValueError(f"driven at resonance without damping (b = 0, ω = ω₀ = {osc.omega:.6g} rad/s): the "
                         "amplitude grows without bound, so there is no steady state to split off")
    lag = steady_state_phase(osc)
    x_transient, _ = exact_solution(free, x0 + amplitude * math.sin(lag),
                                    v0 - amplitude * osc.omega * math.cos(lag), t)
    times = np.asarray(t, dtype=float)  # exact_solution has checked t
    return x_transient, np.asarray(amplitude * np.sin(osc.omega * times - lag))
