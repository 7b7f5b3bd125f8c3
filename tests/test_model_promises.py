"""The model's documented bounds, checked where they were once found false: each docstring's figure holds."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import springlab.model.chaos as chaos
from springlab.model import Oscillator, frequency_response, steady_state_amplitude, steady_state_phase
from springlab.model.chaos import basins, lyapunov_exponent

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
    same_orbit = chaos._same_orbit

    def counted(*arguments):
        calls.append(1)
        return same_orbit(*arguments)

    monkeypatch.setattr(chaos, "_same_orbit", counted)
    n = 30
    result = basins(Oscillator(k=0, b=2.586), (-4, 4), (-3, 3), n)
    assert len(result.periods) == n * n and (result.labels >= 0).all()
    assert len(calls) < 10 * n * n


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
