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
from .fft_length import smooth_length
from .oscillator import Oscillator, check_finite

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

#: Most samples (or times) any function here takes: the batch limit of ``simulate_many``.
MAX_MEASURE_SAMPLES = 20_000_000
#: Fewest samples after ``skip`` that ``spectrum`` accepts: below that the window is wider than the record.
MIN_SPECTRUM_SAMPLES = 16

#: Windows for ``spectrum``, as cosine-sum coefficients a_j of w[n] = Σ (−1)^j·a_j·cos(2π·j·n/N), periodic
#: (DFT-even) form. "flattop" is the one of scipy.signal.windows.flattop (and of Agilent/HP analysers).
WINDOWS: dict[str, tuple[float, ...]] = {
    "flattop": (0.21557895, 0.41663158, 0.277263158, 0.083578947, 0.006947368),
    "hann": (0.5, 0.5),
}

#: Samples handled at a time where a whole-length temporary is not needed.
_CHUNK = 1 << 20
#: Largest relative departure of uniform sample times from t_0 + i·dt that still counts as uniform.
_UNIFORM_TOLERANCE = 1e-6


# -- reading a solution -----------------------------------------------------

def _samples(solution: object, skip: object, *, minimum: int) -> tuple[float, float, np.ndarray]:
    """(t_start, dt, x) of the samples at and after ``skip`` seconds, validated.

    ``dt`` is 0.0 when fewer than two samples remain. Refuses, naming the
    argument: an object without ``t`` and ``x``, unequal or non-1-D arrays,
    non-finite values, times not uniformly increasing, more than
    ``MAX_MEASURE_SAMPLES`` samples, and a ``skip`` outside [0, duration) or
    leaving fewer than ``minimum`` samples.
    """
    if not (hasattr(solution, "t") and hasattr(solution, "x")):
        raise ValueError(f"solution must be a Solution (arrays t and x); got {type(solution).__name__}")
    skip = check_finite("skip", skip)
    for name in ("t", "x"):
        size = np.size(getattr(solution, name))
        if size > MAX_MEASURE_SAMPLES:
            raise ValueError(f"solution.{name} may hold at most {MAX_MEASURE_SAMPLES:,} samples; got {size:,}: "
                             "measure a shorter stretch or a coarser run")
    try:
        t = np.asarray(solution.t, dtype=float)
        x = np.asarray(solution.x, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("solution.t and solution.x must be arrays of real numbers") from None
    if t.ndim != 1 or t.shape != x.shape:
        raise ValueError(f"solution.t and solution.x must be 1-D arrays of equal length; got shapes {t.shape} "
                         f"and {x.shape}")
    n = len(t)
    if n == 0:
        raise ValueError("solution has no samples")
    for name, values in (("t", t), ("x", x)):
        if not np.isfinite(values).all():
            raise ValueError(f"solution.{name} must hold finite numbers; got {values[~np.isfinite(values)][0]!r}")
    dt = 0.0
    if n > 1:
        dt = (t[-1] - t[0]) / (n - 1)
        if not dt > 0.0:
            raise ValueError("solution.t must increase (t_i = t_0 + i·dt with dt > 0); for a backward run, pass "
                             "its samples in time order (t[::-1], x[::-1])")
        for start in range(0, n - 1, _CHUNK):  # in chunks: no temporary as long as t
            gaps = np.diff(t[start:start + _CHUNK + 1])
            if np.max(np.abs(gaps - dt)) > _UNIFORM_TOLERANCE * dt:
                raise ValueError("solution.t must be uniformly spaced (t_i = t_0 + i·dt), as simulate returns it")
    duration = t[-1] - t[0]
    if skip < 0.0 or (skip > 0.0 and skip >= duration):
        raise ValueError(f"skip must be in [0, duration) = [0, {duration:.6g}) s; got {skip!r}")
    start = 0 if skip == 0.0 else int(np.searchsorted(t, t[0] + skip - 1e-9 * dt, side="left"))
    if n < minimum:
        raise ValueError(f"solution has {n} samples; at least {minimum} are needed")
    if n - start < minimum:
        raise ValueError(f"skip = {skip!r} s leaves {n - start} of the solution's {n} samples; at least {minimum} "
                         "are needed")
    return float(t[start]), float(dt), x[start:]


# -- spectrum ---------------------------------------------------------------

def _kernel(coefficients: tuple[float, ...], n: int, u: float) -> float:
    """|Σ_i w[i]·e^(−2πi·u·i/n)|: the window's transform at ``u`` bins, in closed form.

    Each cosine term of the window contributes two geometric sums
    G(s) = Σ_i e^(2πi·s·i/n) = e^(iπ·s(n−1)/n)·sin(π·s)/sin(π·s/n), so no
    sample sum is needed however long the record is.
    """
    total = 0j
    for j, a in enumerate(coefficients):
        for s in ((j - u, -j - u) if j else (-u,)):
            if abs(s) < 1e-12:
                g = complex(n)
            else:
                g = complex(math.sin(math.pi * s) / math.sin(math.pi * s / n)) * complex(
                    math.cos(math.pi * s * (n - 1) / n), math.sin(math.pi * s * (n - 1) / n))
            total += (-1) ** j * (a if j == 0 else a / 2) * g
    return abs(total)


@dataclass(frozen=True, eq=False)
class Spectrum:
    """The amplitude spectrum of x(t): ``amplitude[i]`` [m] at angular frequency ``omega[i]`` [rad/s].

    Scaled so that a sinusoid X·sin(ω·t + φ) shows a peak of height X.
    ``omega`` runs from 0 in steps of ``resolution`` = 2π/(N·dt) up to the
    Nyquist frequency π/dt; ``window`` names the window used and
    ``samples`` is N, the number of samples analysed (the latest ones: see
    ``spectrum``).
    """

    omega: np.ndarray
    amplitude: np.ndarray
    window: str
    samples: int

    @property
    def resolution(self) -> float:
        """Spacing of ``omega`` [rad/s]: two frequencies much closer than a few of these are not told apart."""
        return float(self.omega[1] - self.omega[0])

    def peak(self, omega_min: float = 0.0, omega_max: float = math.inf) -> tuple[float, float] | None:
        """(ω [rad/s], amplitude [m]) of the strongest peak with ω in [omega_min, omega_max], between bins.

        The bin 0 (ω = 0, the mean) is never a peak. The strongest bin is
        refined with its two neighbours against the window's own shape (the
        ratio of the neighbours fixes the offset, the window's transform
        there the height), so an isolated sinusoid of 6 cycles or more is
        read to 1e-5 of its frequency and 3e-5 of its amplitude with 20 or
        more samples per period, 1e-4 with 3 or more (see ``spectrum``),
        wherever it falls between bins.
        ``None`` when the range holds no bin or x(t) was constant.
        """
        omega_min = check_finite("omega_min", omega_min)
        if omega_max != math.inf:
            omega_max = check_finite("omega_max", omega_max)
        if omega_max < omega_min:
            raise ValueError(f"omega_max must be >= omega_min; got omega_min={omega_min!r}, omega_max={omega_max!r}")
        step = self.resolution
        first = max(1, math.ceil(omega_min / step - 1e-9))
        last = len(self.omega) - 1
        if omega_max < last * step:
            last = math.floor(omega_max / step + 1e-9)
        if last < first:
            return None
        k = first + int(np.argmax(self.amplitude[first:last + 1]))
        height = float(self.amplitude[k])
        if height == 0.0:
            return None
        if k + 1 >= len(self.amplitude):  # at the Nyquist bin: no right neighbour to refine with
            return float(self.omega[k]), height
        coefficients, n = WINDOWS[self.window], self.samples
        left, right = float(self.amplitude[k - 1]), float(self.amplitude[k + 1])

        def mismatch(d: float) -> float:  # rises with d through 0 at the sinusoid's offset (the lobe falls off)
            return _kernel(coefficients, n, 1.0 - d) * left - _kernel(coefficients, n, 1.0 + d) * right

        lo, hi = -1.0, 1.0
        if mismatch(lo) > 0.0 or mismatch(hi) < 0.0:  # not shaped like one sinusoid: keep the bin
            return float(self.omega[k]), height
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if mismatch(mid) < 0.0:
                lo = mid
            else:
                hi = mid
        d = 0.5 * (lo + hi)
        return (k + d) * step, height * _kernel(coefficients, n, 0.0) / _kernel(coefficients, n, d)


def spectrum(solution: Solution, *, skip: float = 0.0, window: str = "flattop") -> Spectrum:
    """Amplitude spectrum of x(t) after ``skip`` seconds, scaled so a sinusoid of amplitude X peaks at X.

    The mean of x over those samples is removed first (it would otherwise
    leak into the lowest frequencies), the samples are multiplied by the
    window, and the real FFT is divided by half the window's sum (its
    coherent gain), so the height of a sinusoid does not depend on N or dt.

    Why a flat-top window by default: its top is flat, so the height read at
    the nearest bin is the amplitude to within 0.12 % (0.01 dB) wherever the
    frequency falls between bins, on the plotted curve itself; Hann
    (``window="hann"``) loses up to 15 % (1.42 dB) midway between bins but
    separates frequencies about twice as close. ``Spectrum.peak()`` refines
    either between bins. The price of flat-top is a main lobe ±5 bins wide:
    frequencies closer than about 10·``resolution`` merge, and a sinusoid
    needs 5 cycles after ``skip`` for its height to be clean of its own
    mirror image at −ω (measured for an isolated sinusoid of 6 cycles or
    more: ``peak()`` is within 3e-5 in amplitude with 20 or more samples per
    period, within 1e-4 with 3 or more, where the images past the Nyquist
    frequency leak in (6.7e-5 at 3 to 4.3 samples per period), and 1e-5 in
    frequency; with Hann, within 0.4 % from 3 cycles and 2e-4 from 8).

    The FFT takes the latest N samples, N the largest length at most their
    number with no prime factor above 7 (``smooth_length``: within 1.1 % of
    it from a million samples on), so no length is slow: at the limit of
    ``MAX_MEASURE_SAMPLES``, a prime number of samples included, about 2.5 s
    of CPU and 400 MiB beside the input.

    Raises ``ValueError`` naming the argument for a ``solution`` that is not
    uniformly sampled, finite, at most ``MAX_MEASURE_SAMPLES`` long and at least
    ``MIN_SPECTRUM_SAMPLES`` long after ``skip``, a ``skip`` outside
    [0, duration), or an unknown ``window``.
    """
    if window not in WINDOWS:
        raise ValueError(f"window must be one of {', '.join(map(repr, WINDOWS))}; got {window!r}")
    _, dt, x = _samples(solution, skip, minimum=MIN_SPECTRUM_SAMPLES)
    x = x[len(x) - smooth_length(len(x)):]  # the latest samples, as many as the FFT takes fast
    n = len(x)
    coefficients = WINDOWS[window]
    mean = x.mean()
    windowed = np.empty(n)
    for start in range(0, n, _CHUNK):  # the window in chunks: one array as long as x, not four
        phase = (2.0 * math.pi / n) * np.arange(start, min(start + _CHUNK, n))
        weights = np.full(len(phase), coefficients[0])
        for j, a in enumerate(coefficients[1:], start=1):
            weights += (-1) ** j * a * np.cos(j * phase)
        windowed[start:start + len(phase)] = weights * (x[start:start + len(phase)] - mean)
    amplitude = np.abs(np.fft.rfft(windowed))
    del windowed
    amplitude *= 2.0 / (n * coefficients[0])  # Σ w = n·a0 for the periodic form
    amplitude[0] *= 0.5  # the mean and the Nyquist frequency have no mirror image to add
    if n % 2 == 0:
        amplitude[-1] *= 0.5
    omega = (2.0 * math.pi / (n * dt)) * np.arange(len(amplitude))
    return Spectrum(omega, amplitude, window, n)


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
    t0, dt, x = _samples(solution, skip, minimum=1)
    offset = len(solution.t) - len(x)
    change = np.empty(max(len(x) - 1, 0), dtype=np.int8)  # the sign of each step, in chunks
    for start in range(0, len(change), _CHUNK):
        change[start:start + _CHUNK] = np.sign(np.diff(x[start:start + _CHUNK + 1]))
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
