"""The spectrum of a computed motion: a windowed FFT whose peaks read true frequencies and amplitudes."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .checks import check_finite
from .fft_length import smooth_length
from .solution_samples import CHUNK, read_samples

if TYPE_CHECKING:
    from .simulate import Solution

__all__ = ["MIN_SPECTRUM_SAMPLES", "WINDOWS", "Spectrum", "spectrum"]

#: Fewest samples after ``skip`` that ``spectrum`` accepts: below that the window is wider than the record.
MIN_SPECTRUM_SAMPLES = 16

#: Windows for ``spectrum``, as cosine-sum coefficients a_j of w[n] = Σ (−1)^j·a_j·cos(2π·j·n/N), periodic
#: (DFT-even) form. "flattop" is the one of scipy.signal.windows.flattop (and of Agilent/HP analysers).
WINDOWS: dict[str, tuple[float, ...]] = {
    "flattop": (0.21557895, 0.41663158, 0.277263158, 0.083578947, 0.006947368),
    "hann": (0.5, 0.5),
}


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
    _, dt, x = read_samples(solution, skip, minimum=MIN_SPECTRUM_SAMPLES)
    x = x[len(x) - smooth_length(len(x)):]  # the latest samples, as many as the FFT takes fast
    n = len(x)
    coefficients = WINDOWS[window]
    mean = x.mean()
    windowed = np.empty(n)
    for start in range(0, n, CHUNK):  # the window in chunks: one array as long as x, not four
        phase = (2.0 * math.pi / n) * np.arange(start, min(start + CHUNK, n))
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
