"""springlab.model.measurement against independent computations: scipy.signal, closed forms, hand formulas."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
import scipy.signal

from springlab.model import Oscillator, exact_solution, steady_state_amplitude, steady_state_phase
from springlab.model.measurement import (
    MAX_MEASURE_SAMPLES,
    MIN_SPECTRUM_SAMPLES,
    PeakMeasurement,
    decrement,
    measure,
    peaks,
    spectrum,
    transient_and_steady,
)


@dataclass(frozen=True)
class Samples:
    """A Solution-like record: what the functions read is t and x."""

    t: np.ndarray
    x: np.ndarray


def sampled(f, n: int, dt: float, t0: float = 0.0) -> Samples:
    t = t0 + dt * np.arange(n)
    return Samples(t, f(t))


def free_motion(osc: Oscillator, t_end: float, n: int, x0: float = 1.0, v0: float = 0.0) -> Samples:
    t = np.linspace(0.0, t_end, n + 1)
    return Samples(t, exact_solution(osc, x0, v0, t)[0])


# -- spectrum ------------------------------------------------------------------

N, DT = 4000, 0.01  # 40 s: bins every 2π/40 = 0.157 rad/s
BIN = 2 * math.pi / (N * DT)


@pytest.mark.parametrize("window", ["flattop", "hann"])
def test_on_bin_sinusoid_peaks_at_its_amplitude(window):
    omega, X = 40 * BIN, 1.7
    spec = spectrum(sampled(lambda t: X * np.sin(omega * t + 0.4), N, DT), window=window)
    k = int(np.argmax(spec.amplitude))
    assert spec.omega[k] == pytest.approx(omega, rel=1e-12)
    assert spec.amplitude[k] == pytest.approx(X, rel=1e-6)
    w, a = spec.peak()
    assert w == pytest.approx(omega, rel=1e-7)
    assert a == pytest.approx(X, rel=1e-6)


@pytest.mark.parametrize("fraction", [0.13, 0.25, 0.37, 0.5, 0.71, 0.9])
def test_off_bin_sinusoid_flattop(fraction):
    """Flat-top: the plotted curve's top is within 0.12 % of X anywhere between bins; peak() within 1e-4."""
    omega, X = (23 + fraction) * BIN, 0.8
    spec = spectrum(sampled(lambda t: X * np.sin(omega * t + 1.1), N, DT))
    assert spec.window == "flattop"
    assert spec.amplitude.max() == pytest.approx(X, rel=1.2e-3)
    w, a = spec.peak()
    assert a == pytest.approx(X, rel=1e-4)
    assert w == pytest.approx(omega, rel=1e-5)


@pytest.mark.parametrize("fraction", [0.25, 0.5, 0.8])
def test_off_bin_sinusoid_hann(fraction):
    """Hann: the curve scallops (up to 1.42 dB midway), peak() restores the height."""
    omega, X = (31 + fraction) * BIN, 2.0
    spec = spectrum(sampled(lambda t: X * np.cos(omega * t), N, DT), window="hann")
    top = spec.amplitude.max()
    assert top <= X * (1 + 1e-9)
    if fraction == 0.5:
        assert top == pytest.approx(X * 10 ** (-1.42 / 20), rel=2e-3)
    w, a = spec.peak()
    assert a == pytest.approx(X, rel=5e-4)
    assert w == pytest.approx(omega, rel=1e-5)


def test_two_sinusoids_and_the_mean():
    w1, w2 = 7.3, 19.1
    rec = sampled(lambda t: 5.0 + 1.5 * np.sin(w1 * t) + 0.25 * np.sin(w2 * t + 2.0), N, DT)
    spec = spectrum(rec)
    # The mean is removed before the window, so the offset 5.0 changes nothing.
    np.testing.assert_allclose(spectrum(Samples(rec.t, rec.x - 5.0)).amplitude, spec.amplitude, atol=1e-12)
    w, a = spec.peak()
    assert (w, a) == (pytest.approx(w1, rel=1e-4), pytest.approx(1.5, rel=1e-4))
    w, a = spec.peak(omega_min=12.0)
    assert (w, a) == (pytest.approx(w2, rel=1e-4), pytest.approx(0.25, rel=1e-3))
    assert spec.peak(30.0, 31.0)[1] < 1e-4
    assert spec.peak(10.0, 10.01) is None  # no bin in that range


@pytest.mark.parametrize("window", ["flattop", "hann"])
def test_spectrum_equals_scipy_periodogram(window):
    """periodogram(scaling="spectrum") is the power X²/2 of each sinusoid: √(2·P) is our amplitude."""
    rec = sampled(lambda t: 0.3 + np.sin(3.3 * t) + 0.5 * np.sin(11.7 * t + 1.0) + 0.01 * t, 2501, 0.013)
    spec = spectrum(rec, window=window)
    # 2501 = 41·61: the FFT takes the latest 2500 = 2²·5⁴ samples, a length it transforms fast.
    f, p = scipy.signal.periodogram(rec.x[1:], fs=1 / 0.013, window=window, scaling="spectrum", detrend="constant")
    np.testing.assert_allclose(spec.omega, 2 * math.pi * f, rtol=1e-12)
    np.testing.assert_allclose(spec.amplitude[1:-1], np.sqrt(2 * p[1:-1]), rtol=1e-9, atol=1e-15)
    assert spec.amplitude[-1] == pytest.approx(math.sqrt(p[-1]), rel=1e-9)  # the Nyquist bin has no mirror
    assert spec.samples == 2500
    assert spec.resolution == pytest.approx(2 * math.pi / (2500 * 0.013))


def test_spectrum_even_length_matches_scipy_including_nyquist():
    rng = np.random.default_rng(3)
    rec = Samples(np.arange(512) * 0.1, rng.standard_normal(512))
    spec = spectrum(rec, window="hann")
    _, p = scipy.signal.periodogram(rec.x, fs=10.0, window="hann", scaling="spectrum")
    np.testing.assert_allclose(spec.amplitude[1:-1], np.sqrt(2 * p[1:-1]), rtol=1e-9)
    np.testing.assert_allclose(spec.amplitude[-1], np.sqrt(p[-1]), rtol=1e-9)  # no mirror at Nyquist
    assert spec.omega[-1] == pytest.approx(math.pi / 0.1)


def test_skip_drops_the_start():
    def x(t):
        return np.where(t < 20.0, 3.0 * np.sin(5.0 * t), 0.5 * np.sin(9.0 * t))

    rec = sampled(x, N, DT)
    w, a = spectrum(rec, skip=20.0).peak()
    assert (w, a) == (pytest.approx(9.0, rel=1e-4), pytest.approx(0.5, rel=1e-3))
    assert spectrum(rec, skip=20.0).samples == N // 2


def test_constant_motion_has_no_peak():
    spec = spectrum(Samples(np.arange(100.0), np.full(100, 2.5)))
    assert spec.peak() is None


def test_spectrum_of_a_simulated_undamped_oscillator():
    from springlab.model import simulate

    osc = Oscillator(m=1.0, k=4.0, b=0.0)  # ω₀ = 2, amplitude √(x0² + (v0/ω₀)²)
    sol = simulate(osc, x0=0.6, v0=1.6, t_end=100.0, dt=0.005, scheme="rk4")
    w, a = spectrum(sol).peak()
    assert w == pytest.approx(2.0, rel=1e-5)
    assert a == pytest.approx(math.hypot(0.6, 0.8), rel=1e-4)


# -- peaks ----------------------------------------------------------------------

def test_peaks_match_scipy_find_peaks():
    rec = sampled(lambda t: np.sin(2.1 * t) + 0.6 * np.sin(5.3 * t + 0.2) * np.exp(-0.02 * t), 7000, 0.01)
    found = peaks(rec)
    want, _ = scipy.signal.find_peaks(rec.x)
    np.testing.assert_array_equal(found.index, want)
    assert np.all(np.abs(found.t - rec.t[want]) <= 0.5 * 0.01)
    assert np.all(found.x >= rec.x[want])  # the refined top is at or above the best sample


def test_peaks_of_plateaus_match_scipy():
    rec = sampled(lambda t: np.round(np.sin(1.3 * t), 1), 3000, 0.01)
    found = peaks(rec)
    want, props = scipy.signal.find_peaks(rec.x, plateau_size=1)
    np.testing.assert_array_equal(found.index, want)
    # A plateau's time is its middle, its height the plateau's value.
    middle = 0.5 * (rec.t[props["left_edges"]] + rec.t[props["right_edges"]])
    np.testing.assert_allclose(found.t, middle, atol=1e-12)
    np.testing.assert_array_equal(found.x, rec.x[want])


def test_peak_refinement_of_a_sinusoid():
    """x = X·sin(ωt + φ) peaks at t = (π/2 − φ + 2πj)/ω with height X; 100 samples per period."""
    X, omega, phi, dt = 1.3, 2.0, 0.37, math.pi / 100
    rec = sampled(lambda t: X * np.sin(omega * t + phi), 1000, dt)
    found = peaks(rec)
    want = (math.pi / 2 - phi + 2 * math.pi * np.arange(len(found))) / omega
    np.testing.assert_allclose(found.t, want, atol=1e-4 * dt)
    np.testing.assert_allclose(found.x, X, rtol=1e-6)
    assert len(found) == 10  # 31.4 s at period π


def test_peaks_after_skip_and_of_monotone_motion():
    rec = sampled(np.sin, 2000, 0.01)
    assert np.all(peaks(rec, skip=5.0).t >= 5.0)
    assert len(peaks(rec, skip=5.0)) == len(peaks(rec)) - 1  # the peak at π/2 is skipped
    np.testing.assert_array_equal(peaks(rec, skip=5.0).index, peaks(rec).index[1:])  # indices into the solution
    assert len(peaks(Samples(np.arange(10.0), np.arange(10.0)))) == 0
    assert len(peaks(Samples(np.array([0.0]), np.array([1.0])))) == 0


# -- measure and decrement ----------------------------------------------------------

@pytest.mark.parametrize("b", [0.02, 0.4, 1.2, 2.4])  # ζ = 0.005, 0.1, 0.3, 0.6
def test_measure_damped_free_motion(b):
    """Successive maxima of free motion are T_d apart with ratio e^δ, δ = 2πζ/√(1 − ζ²) exactly."""
    osc = Oscillator(m=1.0, k=4.0, b=b)
    zeta = osc.damping_ratio
    rec = free_motion(osc, t_end=12.0 * math.pi, n=60000, x0=1.0, v0=0.5)
    result = measure(rec)
    assert isinstance(result, PeakMeasurement)
    assert result.message == ""
    assert result.cycles == len(result.peaks) - 1 >= 2
    assert result.damping_ratio == pytest.approx(zeta, abs=1e-4)
    assert result.damping_ratio == pytest.approx(zeta, rel=1e-6)
    assert result.decrement == pytest.approx(2 * math.pi * zeta / math.sqrt(1 - zeta**2), rel=1e-6)
    assert result.period == pytest.approx(2 * math.pi / osc.damped_frequency, rel=1e-8)
    assert result.frequency == pytest.approx(osc.damped_frequency, rel=1e-8)
    assert result.amplitude == pytest.approx(np.mean(result.peaks.x))


def test_measure_a_simulated_run():
    from springlab.model import simulate

    osc = Oscillator(m=2.0, k=3.0, b=0.5)
    sol = simulate(osc, x0=1.0, v0=0.0, t_end=40.0, dt=0.002, scheme="rk4")
    result = measure(sol)
    assert result.damping_ratio == pytest.approx(osc.damping_ratio, abs=1e-4)
    assert result.period == pytest.approx(2 * math.pi / osc.damped_frequency, rel=1e-5)


def test_measure_steady_state_amplitude():
    osc = Oscillator(m=1.0, k=1.0, b=0.3, A=0.5, omega=3.0)
    X, lag = steady_state_amplitude(osc), steady_state_phase(osc)
    t = np.linspace(0.0, 60.0, 30001)
    x, _ = exact_solution(osc, 3.0, 3.0, t)
    result = measure(Samples(t, x), skip=40.0)  # the transient is down by e^(−0.15·40) = 2.5e-3 ...
    assert result.period == pytest.approx(2 * math.pi / 3.0, rel=2e-3)
    assert result.amplitude == pytest.approx(X, rel=2e-2)
    # ... and gone from the start in the steady state itself.
    x_ss = X * np.sin(3.0 * t - lag)
    exact = measure(Samples(t, x_ss), skip=1.0)
    assert exact.amplitude == pytest.approx(X, rel=1e-6)
    assert exact.decrement == pytest.approx(0.0, abs=1e-6)
    assert exact.period == pytest.approx(2 * math.pi / 3.0, rel=1e-7)


def test_measure_says_why_when_it_cannot():
    over = measure(free_motion(Oscillator(k=1.0, b=5.0), 20.0, 2000))
    assert (over.period, over.amplitude, over.decrement, over.damping_ratio) == (None, None, None, None)
    assert "no peak" in over.message and over.cycles == 0 and over.frequency is None

    one = measure(sampled(np.sin, 400, 0.01))  # a single maximum at π/2
    assert one.amplitude == pytest.approx(1.0, rel=1e-6)
    assert one.period is None and one.decrement is None
    assert "only one peak" in one.message

    below = measure(sampled(lambda t: np.sin(t) - 2.0, 2000, 0.01))
    assert below.period == pytest.approx(2 * math.pi, rel=1e-6)
    assert below.amplitude is None and below.decrement is None and below.damping_ratio is None
    assert "x = 0" in below.message


def test_decrement_of_two_clicked_peaks():
    osc = Oscillator(m=1.0, k=4.0, b=0.4)
    found = measure(free_motion(osc, 12.0 * math.pi, 60000)).peaks
    first, fourth = (found.t[0], found.x[0]), (found.t[3], found.x[3])
    result = decrement(first, fourth, cycles=3)
    assert result.damping_ratio == pytest.approx(osc.damping_ratio, rel=1e-6)
    assert result.period == pytest.approx(2 * math.pi / osc.damped_frequency, rel=1e-8)
    assert result.amplitude == pytest.approx(0.5 * (found.x[0] + found.x[3]))
    assert result.cycles == 3 and result.peaks.index is None
    assert decrement(fourth, first, cycles=3).decrement == result.decrement  # the click order does not matter
    # By hand: δ = ln(x1/x2)/n.
    assert decrement((1.0, 2.0), (3.0, 1.0)).decrement == pytest.approx(math.log(2.0))
    growing = decrement((1.0, 1.0), (3.0, 2.0))
    assert growing.decrement < 0 and growing.damping_ratio < 0
    negative = decrement((1.0, 1.0), (3.0, -0.5))
    assert negative.decrement is None and negative.period == 2.0 and "x = 0" in negative.message


@pytest.mark.parametrize(
    ("args", "kwargs", "name"),
    [
        (((1.0, 1.0), (1.0, 0.5)), {}, "different times"),
        (((1.0, 1.0), (2.0, 0.5)), {"cycles": 0}, "cycles"),
        (((1.0, 1.0), (2.0, 0.5)), {"cycles": 1.5}, "cycles"),
        (((1.0, 1.0), (2.0, 0.5)), {"cycles": True}, "cycles"),
        (((math.nan, 1.0), (2.0, 0.5)), {}, "first"),
        (((1.0, 1.0), (2.0, math.inf)), {}, "second"),
        (((1.0, 1.0), 2.0), {}, "second"),
        (((1.0, 1.0, 3.0), (2.0, 0.5)), {}, "first"),
    ],
)
def test_decrement_refuses(args, kwargs, name):
    with pytest.raises(ValueError, match=name):
        decrement(*args, **kwargs)


# -- validation and bounds -----------------------------------------------------------

GOOD = sampled(np.sin, 100, 0.1)  # 9.9 s


@pytest.mark.parametrize("function", [spectrum, peaks, measure])
@pytest.mark.parametrize(
    ("solution", "skip", "name"),
    [
        (object(), 0.0, "solution"),
        (GOOD, -1.0, "skip"),
        (GOOD, 9.9, "skip"),
        (GOOD, math.nan, "skip"),
        (GOOD, "1", "skip"),
        (Samples(np.arange(5.0), np.arange(4.0)), 0.0, "solution.t and solution.x"),
        (Samples(np.array([]), np.array([])), 0.0, "no samples"),
        (Samples(np.arange(20.0), np.where(np.arange(20) == 3, np.nan, 0.0)), 0.0, "solution.x"),
        (Samples(np.arange(20.0)[::-1], np.zeros(20)), 0.0, "solution.t must increase"),
        (Samples(np.arange(20.0) ** 2, np.zeros(20)), 0.0, "uniformly spaced"),
        (Samples(np.broadcast_to(0.0, (MAX_MEASURE_SAMPLES + 1,)), np.zeros(3)), 0.0, "solution.t"),
        (Samples(np.zeros(3), np.broadcast_to(0.0, (MAX_MEASURE_SAMPLES + 1,))), 0.0, "solution.x"),
    ],
)
def test_refuses_bad_input(function, solution, skip, name):
    with pytest.raises(ValueError, match=name):
        function(solution, skip=skip)


def test_spectrum_needs_samples_and_a_known_window():
    short = sampled(np.sin, MIN_SPECTRUM_SAMPLES - 1, 0.1)
    with pytest.raises(ValueError, match="solution has 15 samples"):
        spectrum(short)
    with pytest.raises(ValueError, match="skip"):
        spectrum(GOOD, skip=9.0)  # 10 of 100 samples left
    with pytest.raises(ValueError, match="window"):
        spectrum(GOOD, window="boxcar")
    with pytest.raises(ValueError, match="omega_max"):
        spectrum(GOOD).peak(omega_min=2.0, omega_max=1.0)
    with pytest.raises(ValueError, match="omega_min"):
        spectrum(GOOD).peak(omega_min=math.nan)


# -- transient and steady state -------------------------------------------------------

DRIVEN = {
    "underdamped": Oscillator(m=1.0, k=1.0, b=0.3, A=0.5, omega=3.0),
    "near resonance": Oscillator(m=1.0, k=4.0, b=0.1, A=1.0, omega=2.0),
    "undamped, off resonance": Oscillator(m=1.0, k=4.0, b=0.0, A=1.0, omega=1.3),
    "critically damped": Oscillator(m=1.0, k=4.0, b=4.0, A=1.0, omega=2.0),
    "overdamped": Oscillator(m=2.0, k=1.0, b=5.0, A=0.7, omega=0.9),
    "heavy mass": Oscillator(m=4.0, k=1.0, b=0.2, A=0.3, omega=0.7),
    "negative A": Oscillator(m=1.0, k=2.0, b=0.5, A=-0.8, omega=1.1),
    "negative omega": Oscillator(m=1.0, k=2.0, b=0.5, A=0.8, omega=-1.7),
    "inverted spring": Oscillator(m=1.0, k=-1.0, b=0.2, A=1.0, omega=1.5),
    "free particle, damped": Oscillator(m=1.0, k=0.0, b=0.4, A=1.0, omega=0.7),
    "no driving": Oscillator(m=1.0, k=1.0, b=0.2),
    "omega = 0": Oscillator(m=1.0, k=1.0, b=0.2, A=1.0, omega=0.0),
}
T = np.linspace(0.0, 30.0, 3001)


@pytest.mark.parametrize("osc", DRIVEN.values(), ids=DRIVEN.keys())
def test_transient_plus_steady_is_the_exact_motion(osc):
    x_tr, x_ss = transient_and_steady(osc, 1.2, -0.7, T)
    x, _ = exact_solution(osc, 1.2, -0.7, T)
    assert x_tr.shape == x_ss.shape == T.shape
    np.testing.assert_allclose(x_tr + x_ss, x, rtol=0, atol=1e-12 * max(1.0, np.max(np.abs(x))))


@pytest.mark.parametrize("osc", DRIVEN.values(), ids=DRIVEN.keys())
def test_steady_state_is_the_complex_amplitude(osc):
    """Im(A·e^(iωt) / (k − mω² + ibω)), the textbook phasor, computed here independently."""
    _, x_ss = transient_and_steady(osc, 1.2, -0.7, T)
    if osc.A == 0.0 or osc.omega == 0.0:
        np.testing.assert_array_equal(x_ss, 0.0)
        return
    phasor = osc.A / complex(osc.k - osc.m * osc.omega**2, osc.b * osc.omega)
    np.testing.assert_allclose(x_ss, (phasor * np.exp(1j * osc.omega * T)).imag, rtol=0, atol=1e-13)


@pytest.mark.parametrize("b", [0.05, 0.3, 1.5])
def test_transient_decays_as_exp_minus_zeta_omega0_t(b):
    """x_tr = e^(−ζω₀t)·(C·cos ω_d t + D·sin ω_d t), C and D from the initial state by hand."""
    osc = Oscillator(m=1.0, k=4.0, b=b, A=0.9, omega=1.3)
    x0, v0 = 0.4, 1.1
    x_tr, _ = transient_and_steady(osc, x0, v0, T)
    gamma = osc.damping_ratio * osc.natural_frequency
    wd = osc.damped_frequency
    phasor = osc.A / complex(osc.k - osc.m * osc.omega**2, osc.b * osc.omega)
    c = x0 - phasor.imag  # x_ss(0) = Im(phasor)
    d = (v0 - osc.omega * phasor.real + gamma * c) / wd  # x_ss'(0) = ω·Re(phasor)
    want = np.exp(-gamma * T) * (c * np.cos(wd * T) + d * np.sin(wd * T))
    np.testing.assert_allclose(x_tr, want, rtol=0, atol=1e-12)
    late = T > 20.0
    assert np.max(np.abs(x_tr[late])) <= math.hypot(c, d) * math.exp(-gamma * 20.0) * (1 + 1e-9)


def test_transient_and_steady_of_a_scalar_and_a_grid():
    osc = DRIVEN["underdamped"]
    x_tr, x_ss = transient_and_steady(osc, 1.0, 0.0, 2.5)
    assert np.shape(x_tr) == np.shape(x_ss) == ()
    grid = T[:21].reshape(3, 7)
    x_tr, x_ss = transient_and_steady(osc, 1.0, 0.0, grid)
    assert x_tr.shape == grid.shape


@pytest.mark.parametrize(
    ("osc", "x0", "t", "match"),
    [
        (Oscillator(k=1.0, b=0.1, spring="k*x + 0.5*x**3"), 1.0, T, "linear laws"),
        (Oscillator(k=1.0, b=0.1, damping="b*v*abs(v)"), 1.0, T, "linear laws"),
        (Oscillator(k=1.0, b=0.1, A=1.0, omega=1.0, forcing="A*cos(omega*t)"), 1.0, T, "linear laws"),
        (Oscillator(m=1.0, k=4.0, b=0.0, A=0.5, omega=2.0), 1.0, T, "no steady state"),
        (Oscillator(m=1.0, k=4.0, b=0.0, A=0.5, omega=-2.0), 1.0, T, "resonance without damping"),
        (DRIVEN["underdamped"], math.nan, T, "x0"),
        (DRIVEN["underdamped"], 1.0, np.array([0.0, math.inf]), "t"),
        (DRIVEN["underdamped"], 1.0, np.broadcast_to(0.0, (MAX_MEASURE_SAMPLES + 1,)), "t may hold at most"),
        ("not an oscillator", 1.0, T, "osc"),
    ],
)
def test_transient_and_steady_refuses(osc, x0, t, match):
    with pytest.raises(ValueError, match=match):
        transient_and_steady(osc, x0, 0.0, t)


def test_public_names():
    """Exported from springlab.model (the module is measurement, so the name ``measure`` is the function)."""
    import importlib

    import springlab.model

    module = importlib.import_module("springlab.model.measurement")
    for name in ("Spectrum", "spectrum", "Peaks", "peaks", "PeakMeasurement", "measure", "decrement",
                 "transient_and_steady", "MAX_MEASURE_SAMPLES"):
        assert name in springlab.model.__all__
        assert getattr(springlab.model, name) is getattr(module, name)
