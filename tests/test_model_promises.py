"""The model's documented bounds, checked where they were once found false: each docstring's figure holds."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import springlab.model.attractor_labels as attractor_labels
from springlab.model import Oscillator, frequency_response, steady_state_amplitude, steady_state_phase
from springlab.model.chaos import basins, lyapunov_exponent
from springlab.model.fft_length import smooth_length
from springlab.model.measurement import peaks, spectrum

DOUBLE_WELL = Oscillator(k=1, b=0.3, spring="-k*x + x**3")


# -- frequency response ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("sweep", ["up", "down"])
def test_a_lightly_damped_simulated_sweep_settles_to_the_closed_form(sweep):
    """b = 0.05: the decay time 2m/b = 40 s is far longer than 60 periods at ω = 20 (19 s)."""
    osc = Oscillator(m=1.0, k=4.0, b=0.05, A=1.0, omega=1.0)
    omegas = np.linspace(0.5, 20.0, 40)
    response = frequency_response(osc, omegas, sweep, method="simulate", with_phase=True)
    expected_phase = np.array([steady_state_phase(dataclasses.replace(osc, omega=w)) for w in omegas])
    assert np.max(np.abs(response.phase - expected_phase)) < 1e-4
    # The amplitude is the half peak-to-peak of 64 samples a period: within 1 - cos(π/64) = 1.2e-3.
    np.testing.assert_allclose(response.amplitude, steady_state_amplitude(osc, omegas), rtol=1 - math.cos(math.pi / 64))


@pytest.mark.parametrize("b", [-0.5, -0.05, 0.0, 0.05, 2.0])
def test_the_closed_form_phase_lies_where_its_docstring_says(b):
    osc = Oscillator(m=1.0, k=4.0, b=b, A=1.0, omega=1.0)
    omegas = np.linspace(0.1, 6.0, 60)
    phase = frequency_response(osc, omegas).phase
    assert ((-0.5 * math.pi <= phase) & (phase < 1.5 * math.pi)).all()
    lag = np.arctan2(b * omegas, 4.0 - omegas**2)
    np.testing.assert_allclose(np.cos(phase - lag), 1.0, atol=1e-12)  # the same angle, wrapped


def test_the_steady_state_phase_of_a_negative_drive_is_the_lag_plus_pi():
    osc = Oscillator(m=1.0, k=4.0, b=0.4, A=-0.7, omega=1.3)
    positive = steady_state_phase(dataclasses.replace(osc, A=0.7))
    assert 0.0 <= positive <= math.pi
    assert steady_state_phase(osc) == pytest.approx(positive + math.pi)
    # x = X·sin(ω·t − δ) with X >= 0 solves m·x'' + b·x' + k·x = A·sin(ω·t) for the negative A.
    t = np.linspace(0.0, 10.0, 201)
    amplitude, delta = steady_state_amplitude(osc), steady_state_phase(osc)
    x = amplitude * np.sin(1.3 * t - delta)
    v = amplitude * 1.3 * np.cos(1.3 * t - delta)
    a = -amplitude * 1.69 * np.sin(1.3 * t - delta)
    np.testing.assert_allclose(a + 0.4 * v + 4.0 * x, -0.7 * np.sin(1.3 * t), atol=1e-12)


# -- basins ------------------------------------------------------------------------------------------------------
def test_a_start_exactly_on_a_saddle_is_not_an_attractor():
    result = basins(DOUBLE_WELL, (-2, 2), (-2, 2), 101)  # the grid's centre is the saddle (0, 0)
    assert result.periods.tolist() == [1, 1]
    np.testing.assert_allclose(np.abs(result.attractors[:, 0]), [1.0, 1.0], atol=1e-6)
    assert result.labels[50, 50] == -1 and (result.labels >= 0).sum() == 101 * 101 - 1


def test_a_line_of_equilibria_costs_work_in_proportion_to_the_starts(monkeypatch):
    """k = 0 with damping: every start ends on an equilibrium of its own, n² attractors.

    Comparing each with every one known was n⁴ (11 s at n = 40, 210 s at 80); through the cell
    hash each start is compared with the few orbits near it.
    """
    calls = []
    same_orbit = attractor_labels.same_orbit

    def counted(*arguments):
        calls.append(1)
        return same_orbit(*arguments)

    monkeypatch.setattr(attractor_labels, "same_orbit", counted)
    n = 30
    result = basins(Oscillator(k=0, b=2.586), (-4, 4), (-3, 3), n)
    assert len(result.periods) == n * n and (result.labels >= 0).all()
    assert len(calls) < 10 * n * n


def _double_well_ends(osc, result):
    """The sign of x at result.t_end of every start, by scipy's DOP853 at rtol 1e-10."""
    from scipy.integrate import solve_ivp

    def rhs(t, y):
        x, v = y[: y.size // 2], y[y.size // 2:]
        return np.concatenate([v, -osc.b * v + x - x**3 + osc.A * np.sin(osc.omega * t)])

    x, v = np.meshgrid(result.x, result.v)
    end = solve_ivp(rhs, (0, result.t_end), np.concatenate([x.ravel(), v.ravel()]), method="DOP853",
                    rtol=1e-10, atol=1e-12).y[: x.size, -1]
    return np.sign(end).reshape(x.shape)


def test_the_starts_not_marked_uncertain_agree_with_dop853():
    """A chaotic attractor in each well: at 64 steps a period some starts end in the other well than DOP853's."""
    from springlab.model import uncertain_starts

    osc = Oscillator(k=1, b=0.3, A=0.3, omega=1.2, spring="-k*x + x**3")
    result = basins(osc, (-2, 2), (-2, 2), 24, t_end=50 * 2 * math.pi / osc.omega)
    assert result.periods.tolist() == [0, 0]
    wells = np.array([np.sign(orbit[0, 0]) for orbit in result.orbits])
    agree = wells[result.labels] == _double_well_ends(osc, result)
    uncertain = uncertain_starts(osc, result)
    assert uncertain.shape == result.labels.shape and 0 < uncertain.mean() < 0.2
    assert agree[~uncertain].mean() >= 0.97 > agree.mean()


def test_no_start_of_a_settled_periodic_picture_is_uncertain():
    from springlab.model import uncertain_starts

    result = basins(DOUBLE_WELL, (-2, 2), (-2, 2), 21)
    uncertain = uncertain_starts(DOUBLE_WELL, result)
    assert uncertain.mean() < 0.01


# -- Lyapunov exponent -------------------------------------------------------------------------------------------
@pytest.mark.parametrize(("m", "k", "b"), [(1.0, 4.0, 0.05), (1.0, 100.0, 0.1), (2.0, 3.0, 0.5), (0.1, 1.0, 0.05),
                                           (1.0, 0.01, 0.01)])
def test_an_underdamped_linear_exponent_is_within_the_documented_bias(m, k, b):
    result = lyapunov_exponent(Oscillator(m=m, k=k, b=b), 1.0, 0.0)
    omega0 = math.sqrt(k / m)
    bound = math.log(max(omega0, 1.0 / omega0)) / (2000 * result.interval) + 1e-6
    assert abs(result.exponent + b / (2 * m)) <= bound


@pytest.mark.parametrize(("m", "k", "b"), [(1.0, 1.0, 3.0), (1.0, 1.0, 10.0), (2.0, 1.0, 4.0)])
def test_an_overdamped_linear_exponent_is_the_larger_root(m, k, b):
    result = lyapunov_exponent(Oscillator(m=m, k=k, b=b), 1.0, 0.0)
    larger = (-b + math.sqrt(b * b - 4 * m * k)) / (2 * m)
    assert result.exponent == pytest.approx(larger, abs=1e-6)
    assert abs(result.exponent + b / (2 * m)) > 0.1  # not −b/2m


# -- measurement ---------------------------------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class Record:
    """A Solution-like record of uniformly sampled t and x."""

    t: np.ndarray
    x: np.ndarray


@pytest.mark.parametrize("per_period", [6, 8, 16, 32, 64])
def test_peaks_are_within_the_documented_error_wherever_they_fall_between_samples(per_period):
    h = 2 * math.pi / per_period
    dt = 0.01
    t = dt * np.arange(5 * per_period + 1)
    worst_height = worst_time = 0.0
    for offset in np.linspace(-0.5, 0.5, 101):  # ±0.5: the peak exactly midway, two equal samples
        found = peaks(Record(t, 2.5 * np.cos(h * (t / dt - offset))))
        assert len(found) >= 4
        true_t = dt * (offset + per_period * np.round((found.t / dt - offset) / per_period))
        worst_height = max(worst_height, float(np.max(np.abs(found.x / 2.5 - 1.0))))
        worst_time = max(worst_time, float(np.max(np.abs(found.t - true_t))))
    assert worst_height <= h**4 / 42
    assert worst_time <= h**2 / 58 * dt


def test_spectrum_takes_a_length_the_fft_transforms_fast():
    for n in (2501, 10_007, 65_537):  # 41·61 and two primes
        t = 0.01 * np.arange(n)
        result = spectrum(Record(t, np.sin(3.0 * t)))
        assert result.samples == smooth_length(n) and n - result.samples <= 0.04 * n
        rest = result.samples
        for prime in (2, 3, 5, 7):
            while rest % prime == 0:
                rest //= prime
        assert rest == 1


@pytest.mark.parametrize(("per_period", "bound"), [(3.0, 1e-4), (4.3, 1e-4), (6.0, 1e-4), (20.0, 3e-5),
                                                   (100.0, 3e-5)])
def test_the_spectrum_peak_is_within_its_documented_bound_at_that_sampling(per_period, bound):
    rng = np.random.default_rng(3)
    for _ in range(60):
        cycles, phase = rng.uniform(6, 60), rng.uniform(0, 2 * math.pi)
        n = max(16, int(cycles * per_period))
        omega = 2 * math.pi / per_period * (1 + rng.uniform(-0.01, 0.01))
        t = np.arange(n, dtype=float)
        _, height = spectrum(Record(t, 1.3 * np.sin(omega * t + phase))).peak()
        assert abs(height / 1.3 - 1.0) <= bound
