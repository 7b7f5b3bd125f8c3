"""Closed-form analysis: frequencies, damping regime, steady state and energy."""

import math

import numpy as np
import pytest

from springlab.model import Oscillator, energy, simulate, steady_state_amplitude, steady_state_phase

DRIVEN = Oscillator(m=1.0, k=4.0, b=0.4, A=0.7, omega=1.3)


def test_underdamped_case():
    osc = Oscillator(m=1.0, k=4.0, b=0.4)
    assert osc.natural_frequency == 2.0
    assert osc.damping_ratio == pytest.approx(0.1, rel=1e-15)
    assert osc.regime == "underdamped"
    assert osc.period == pytest.approx(math.pi)
    assert osc.damped_frequency == pytest.approx(2.0 * math.sqrt(0.99))
    assert osc.quality_factor == pytest.approx(5.0)
    assert osc.resonance_frequency == pytest.approx(2.0 * math.sqrt(0.98))


def test_mass_enters_the_frequencies():
    osc = Oscillator(m=4.0, k=1.0, b=0.4)
    assert osc.natural_frequency == 0.5
    assert osc.damping_ratio == pytest.approx(0.1)


def test_critically_damped_and_overdamped():
    critical = Oscillator(m=1.0, k=4.0, b=4.0)
    assert critical.damping_ratio == 1.0
    assert critical.regime == "critically damped"
    assert critical.damped_frequency is None
    assert critical.resonance_frequency is None
    assert Oscillator(m=1.0, k=4.0, b=4.0 * (1 + 1e-12)).regime == "critically damped"
    assert Oscillator(m=1.0, k=4.0, b=3.9).regime == "underdamped"
    over = Oscillator(m=1.0, k=4.0, b=5.0)
    assert over.regime == "overdamped"
    assert over.damping_ratio == pytest.approx(1.25)
    assert over.damped_frequency is None
    assert over.quality_factor == pytest.approx(0.4)


def test_undamped():
    osc = Oscillator(m=1.0, k=1.0, b=0.0)
    assert osc.regime == "undamped"
    assert osc.damping_ratio == 0.0
    assert osc.quality_factor == math.inf
    assert osc.damped_frequency == 1.0
    assert osc.resonance_frequency == 1.0
    assert osc.period == pytest.approx(2 * math.pi)


def test_negative_damping():
    osc = Oscillator(m=1.0, k=4.0, b=-0.4)
    assert osc.regime == "negatively damped"
    assert osc.damping_ratio == pytest.approx(-0.1)
    assert osc.quality_factor is None
    assert osc.resonance_frequency is None


def test_no_restoring_force():
    osc = Oscillator(m=1.0, k=0.0, b=0.3)
    assert osc.regime == "no restoring force"
    assert osc.natural_frequency == 0.0
    assert osc.period is None
    assert osc.damping_ratio is None
    assert osc.damped_frequency is None
    assert osc.quality_factor is None
    assert osc.resonance_frequency is None


def test_inverted_spring():
    osc = Oscillator(m=1.0, k=-1.0, b=0.3)
    assert osc.regime == "inverted spring"
    for name in ("natural_frequency", "period", "damping_ratio", "damped_frequency", "quality_factor",
                 "resonance_frequency"):
        assert getattr(osc, name) is None, name


def test_is_driven_and_forcing():
    assert DRIVEN.is_driven
    assert not Oscillator(A=0.7, omega=0.0).is_driven
    assert not Oscillator(A=0.0, omega=1.3).is_driven
    t = np.linspace(0, 5, 7)
    np.testing.assert_allclose(DRIVEN.driving_force(t), 0.7 * np.sin(1.3 * t), rtol=1e-15)


def test_steady_state_amplitude_and_phase_formulae():
    m, k, b, A, w = 1.0, 4.0, 0.4, 0.7, 1.3
    assert steady_state_amplitude(DRIVEN) == pytest.approx(A / math.sqrt((k - m * w**2) ** 2 + (b * w) ** 2), rel=1e-14)
    assert steady_state_phase(DRIVEN) == pytest.approx(math.atan2(b * w, k - m * w**2), rel=1e-14)


def test_steady_state_special_cases():
    at_resonance = Oscillator(m=1.0, k=4.0, b=0.4, A=0.7, omega=2.0)
    assert steady_state_phase(at_resonance) == pytest.approx(math.pi / 2)
    assert steady_state_amplitude(at_resonance) == pytest.approx(0.7 / 0.8)
    assert steady_state_amplitude(Oscillator(m=1.0, k=4.0, b=0.0, A=0.7, omega=2.0)) == math.inf
    assert steady_state_amplitude(Oscillator(m=1.0, k=4.0, b=0.0, A=0.0, omega=2.0)) == 0.0
    assert steady_state_phase(Oscillator(m=1.0, k=4.0, b=0.0, A=0.7, omega=1.0)) == 0.0
    assert steady_state_phase(Oscillator(m=1.0, k=4.0, b=0.0, A=0.7, omega=3.0)) == pytest.approx(math.pi)
    # A negative amplitude is the same motion half a period later.
    flipped = Oscillator(m=1.0, k=4.0, b=0.4, A=-0.7, omega=1.3)
    assert steady_state_amplitude(flipped) == steady_state_amplitude(DRIVEN)
    assert steady_state_phase(flipped) == pytest.approx(steady_state_phase(DRIVEN) + math.pi)


@pytest.mark.parametrize("osc", [DRIVEN, Oscillator(m=1.0, k=1.0, b=0.3, A=0.5, omega=3.0),
                                 Oscillator(m=2.0, k=4.0, b=0.6, A=-0.7, omega=1.5)])
def test_steady_state_matches_a_long_rk4_run(osc):
    dt = 0.005
    sol = simulate(osc, 3.0, 3.0, 150.0, dt, "rk4")
    assert sol.status == "complete"
    # Transient decays as exp(-b t / 2m): gone after t = 100 for these cases.
    period = 2 * math.pi / osc.omega
    late = sol.t >= sol.t[-1] - 10 * period
    amplitude = np.max(np.abs(sol.x[late]))
    assert amplitude == pytest.approx(steady_state_amplitude(osc), rel=0.01)
    # Project the late motion on sin and cos: x ≈ X·sin(ωt − δ).
    t, x = sol.t[late], sol.x[late]
    a = 2 * np.mean(x * np.sin(osc.omega * t))
    c = 2 * np.mean(x * np.cos(osc.omega * t))
    phase = math.atan2(-c, a) % (2 * math.pi)
    assert phase == pytest.approx(steady_state_phase(osc) % (2 * math.pi), abs=0.01)


def test_energy_scalar_and_elementwise():
    osc = Oscillator(m=2.0, k=3.0)
    assert energy(osc, 3.0, 4.0) == 0.5 * 2 * 16 + 0.5 * 3 * 9
    assert isinstance(energy(osc, 3.0, 4.0), float)
    x = np.array([[0.0, 1.0], [2.0, -1.0]])
    v = np.array([[1.0, 0.0], [-1.0, 2.0]])
    np.testing.assert_array_equal(energy(osc, x, v), v**2 + 1.5 * x**2)


def test_energy_decays_with_damping():
    osc = Oscillator(m=1.0, k=1.0, b=0.3)
    sol = simulate(osc, 3.0, 3.0, 12 * math.pi, 0.001, "rk4")
    e = energy(osc, sol.x, sol.v)
    assert np.all(np.diff(e) <= 1e-12)
    assert e[-1] < 0.01 * e[0]
