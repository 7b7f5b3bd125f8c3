"""Frequency response (linear against the closed form, the Duffing jump) and the Poincaré section."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from springlab.model import Oscillator, frequency_response, poincare_section, simulate, steady_state_amplitude

LINEAR = Oscillator(m=1.0, k=1.0, b=0.15, A=0.5, omega=1.0)
DUFFING = Oscillator(m=1.0, k=1.0, b=0.1, A=0.3, omega=1.0, spring="k*x + 0.5*x**3")


def test_linear_simulated_response_equals_the_closed_form():
    omegas = np.linspace(0.3, 2.5, 45)
    response = frequency_response(LINEAR, omegas, method="simulate")
    expected = np.array([steady_state_amplitude(dataclasses.replace(LINEAR, omega=w)) for w in omegas])
    assert response.method == "simulate" and response.valid.all()
    np.testing.assert_allclose(response.amplitude, expected, rtol=0.005)


def test_auto_uses_the_closed_form_for_linear_laws():
    response = frequency_response(LINEAR, [0.5, 1.0, 2.0])
    assert response.method == "analytic"
    assert response.amplitude[1] == pytest.approx(0.5 / (0.15 * 1.0))


def test_hardening_duffing_sweeps_show_hysteresis():
    omegas = np.linspace(0.5, 2.5, 120)
    up = frequency_response(DUFFING, omegas, "up")
    down = frequency_response(DUFFING, omegas, "down")
    assert up.method == down.method == "simulate"
    difference = np.abs(up.amplitude - down.amplitude)
    band = difference > 0.1
    assert band.any(), "the sweeps should differ near resonance"
    # A hardening spring bends the peak to the right: the up-sweep stays high longer.
    jump = omegas[band]
    assert jump.min() > 1.05 and jump.max() < 2.2
    assert (up.amplitude[band] > down.amplitude[band]).all()
    far = (omegas < 0.9) | (omegas > 2.3)
    np.testing.assert_allclose(up.amplitude[far], down.amplitude[far], rtol=1e-3, atol=1e-4)


def test_results_come_back_in_the_given_order():
    omegas = np.array([2.0, 0.5, 1.0])
    up = frequency_response(DUFFING, omegas, "up")
    sorted_up = frequency_response(DUFFING, np.sort(omegas), "up")
    np.testing.assert_allclose(up.amplitude, sorted_up.amplitude[[2, 0, 1]])


@pytest.mark.parametrize("bad, match", [([], "1-D sequence"), ([0.0, 1.0], "greater than 0"),
                                        ([math.nan], "finite"), (np.ones(6000), "5000")])
def test_bad_frequencies(bad, match):
    with pytest.raises(ValueError, match=match):
        frequency_response(DUFFING, bad)


def test_bad_sweep_and_method():
    with pytest.raises(ValueError, match="sweep"):
        frequency_response(DUFFING, [1.0], "sideways")
    with pytest.raises(ValueError, match="method"):
        frequency_response(DUFFING, [1.0], method="guess")
    with pytest.raises(ValueError, match="linear laws"):
        frequency_response(DUFFING, [1.0], method="analytic")
    with pytest.raises(ValueError, match="frequency_response"):
        steady_state_amplitude(DUFFING)


def test_diverging_sweep_is_marked_invalid():
    unstable = Oscillator(k=1.0, b=-0.5, A=1.0, omega=1.0, spring="k*x + 0*x")
    response = frequency_response(unstable, [0.8, 1.0], transient_periods=400)
    assert not response.valid.any()


def test_poincare_samples_once_per_period_after_the_transient():
    osc = Oscillator(m=1.0, k=1.0, b=0.3, A=0.5, omega=1.2)
    (xs, vs), = poincare_section(osc, [1.0], [0.0], periods=40, transient=60, steps_per_period=128)
    assert len(xs) == 41
    period = 2 * math.pi / 1.2
    solution = simulate(osc, 1.0, 0.0, 100 * period, period / 128, "rk4")
    np.testing.assert_array_equal(xs, solution.x[60 * 128::128])
    # A linear driven oscillator settles on a period-1 orbit: one point.
    assert np.ptp(xs) < 1e-6 and np.ptp(vs) < 1e-6


def test_ueda_section_is_spread_out():
    ueda = Oscillator(m=1.0, k=1.0, b=0.05, A=7.5, omega=1.0, spring="k*x**3", forcing="A*cos(omega*t)")
    (xs, vs), = poincare_section(ueda, [2.5], [0.0], periods=300, transient=50)
    assert np.isfinite(xs).all()
    assert np.ptp(xs) > 1.0 and np.ptp(vs) > 1.0
    assert len(np.unique(np.round(xs, 3))) > 250  # chaotic: no short cycle


def test_poincare_needs_driving_frequency():
    with pytest.raises(ValueError, match="omega > 0"):
        poincare_section(Oscillator(), [0.0], [0.0])
