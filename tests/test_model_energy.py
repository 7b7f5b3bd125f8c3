"""Energy bookkeeping: the terms, and total = initial + driving work − damping loss."""

from __future__ import annotations

import math
import types

import numpy as np
import pytest

import springlab.model
from springlab.model import EnergyBudget, Oscillator, energy, energy_balance_error, energy_budget, simulate

T = 12 * math.pi


def test_energy_stays_the_function():
    """The module springlab/model/energy.py must not shadow the package's ``energy`` function."""
    assert callable(springlab.model.energy) and not isinstance(springlab.model.energy, types.ModuleType)
    assert energy(Oscillator(m=2.0, k=3.0), 1.0, 2.0) == pytest.approx(0.5 * 2 * 4 + 0.5 * 3 * 1)


def test_terms_on_a_hand_made_trajectory():
    """Three samples, worked by hand: the trapezoid works and their signs."""
    osc = Oscillator(m=2.0, k=3.0, b=0.5, A=1.0, omega=math.pi / 2)
    run = types.SimpleNamespace(t=np.array([0.0, 1.0, 2.0]), x=np.array([1.0, 0.0, -1.0]),
                                v=np.array([0.0, -2.0, 2.0]))
    budget = energy_budget(osc, run)
    assert isinstance(budget, EnergyBudget)
    np.testing.assert_allclose(budget.kinetic, [0.0, 4.0, 4.0])
    np.testing.assert_allclose(budget.potential, [1.5, 0.0, 1.5])
    np.testing.assert_allclose(budget.total, [1.5, 4.0, 5.5])
    # damping power −b·v² = [0, −2, −2]; trapezoid: [0, −1, −3]
    np.testing.assert_allclose(budget.damping_work, [0.0, -1.0, -3.0])
    np.testing.assert_allclose(budget.dissipated, [0.0, 1.0, 3.0])
    # driving power F·v = sin(πt/2)·v = [0, −2, 0]; trapezoid: [0, −1, −2]
    np.testing.assert_allclose(budget.driving_work, [0.0, -1.0, -2.0], atol=1e-15)
    np.testing.assert_allclose(budget.expected, [1.5, -0.5, -3.5], atol=1e-15)
    np.testing.assert_allclose(budget.residual, budget.total - budget.expected)
    assert budget.initial == 1.5


@pytest.mark.parametrize(
    "osc",
    [
        Oscillator(m=1.0, k=1.0, b=0.3),  # the lesson's damped case
        Oscillator(m=1.0, k=1.0, b=0.3, A=0.5, omega=3.0),  # driven
        Oscillator(m=1.0, k=1.0, b=0.1, A=0.5, omega=1.0),  # resonance
        Oscillator(m=2.0, k=5.0, b=0.0, A=1.0, omega=0.7),  # driven, undamped
    ],
    ids=["damped", "driven", "resonance", "undamped driven"],
)
def test_rk4_terms_add_up(osc):
    sol = simulate(osc, 1.0, 0.5, T, 5e-4, "rk4")
    budget = energy_budget(osc, sol)
    assert energy_balance_error(budget) < 1e-6
    np.testing.assert_allclose(budget.total, budget.kinetic + budget.potential)
    if osc.b > 0:
        assert np.all(np.diff(budget.damping_work) <= 0)  # damping only takes energy out


def test_driving_feeds_resonance_and_damping_drains_it():
    osc = Oscillator(m=1.0, k=1.0, b=0.1, A=0.5, omega=1.0)
    budget = energy_budget(osc, simulate(osc, 0.0, 0.0, T, 1e-3, "rk4"))
    assert budget.initial == 0.0
    assert budget.driving_work[-1] > 0.5 and budget.damping_work[-1] < -0.1
    assert budget.total[-1] == pytest.approx(budget.driving_work[-1] + budget.damping_work[-1], rel=1e-6)


def test_euler_cromer_bounded_and_euler_grows_without_damping():
    osc = Oscillator(m=1.0, k=1.0, b=0.0)
    dt = 0.05
    cromer = energy_budget(osc, simulate(osc, 1.0, 0.0, 40 * T, dt, "euler-cromer"))
    deviation = np.abs(cromer.total / cromer.initial - 1.0)
    assert deviation.max() < dt  # a band of width O(dt), not a drift
    half = len(deviation) // 2
    assert deviation[half:].max() < 1.05 * deviation[:half].max()  # the band does not widen
    euler = energy_budget(osc, simulate(osc, 1.0, 0.0, T, dt, "euler"))
    ratio = euler.total / euler.initial
    assert np.all(np.diff(ratio) > 0) and ratio[-1] > 2.0  # (1 + dt²)^n: grows every step
    assert energy_balance_error(euler) > 0.5  # the bookkeeping exposes the energy Euler made up


def test_rejects_mismatched_arrays():
    bad = types.SimpleNamespace(t=np.zeros(3), x=np.zeros(2), v=np.zeros(3))
    with pytest.raises(ValueError, match="solution must"):
        energy_budget(Oscillator(), bad)
