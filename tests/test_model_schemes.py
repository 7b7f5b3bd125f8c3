"""The schemes: registry contents, measured order of accuracy, energy behaviour."""

import math

import numpy as np
import pytest

from springlab.model import SCHEMES, Oscillator, Scheme, energy, get_scheme, simulate

DRIVEN = Oscillator(m=1.0, k=4.0, b=0.4, A=0.7, omega=1.3)
X0, V0 = 1.0, -0.5
T_END = 10.0


def exact_driven(osc, x0, v0, t):
    """Closed-form (x, v) of an underdamped, sinusoidally driven linear oscillator.

    x(t) = e^(−γt)·(C1·cos ω_d t + C2·sin ω_d t) + X·sin(ωt − δ) with γ = b/2m,
    ω_d = √(k/m − γ²), X = A/√((k − mω²)² + (bω)²), δ = atan2(bω, k − mω²);
    C1 and C2 make x(0) = x0 and v(0) = v0.
    """
    m, k, b, A, w = osc.m, osc.k, osc.b, osc.A, osc.omega
    X = A / math.hypot(k - m * w * w, b * w)
    delta = math.atan2(b * w, k - m * w * w)
    gamma = b / (2 * m)
    wd = math.sqrt(k / m - gamma * gamma)
    C1 = x0 + X * math.sin(delta)
    C2 = (v0 - X * w * math.cos(delta) + gamma * C1) / wd
    t = np.asarray(t, dtype=float)
    decay, c, s = np.exp(-gamma * t), np.cos(wd * t), np.sin(wd * t)
    x = decay * (C1 * c + C2 * s) + X * np.sin(w * t - delta)
    v = decay * ((wd * C2 - gamma * C1) * c - (gamma * C2 + wd * C1) * s) + X * w * np.cos(w * t - delta)
    return x, v


def test_exact_solution_helper_solves_the_equation():
    t = np.linspace(0.0, T_END, 200_001)
    x, v = exact_driven(DRIVEN, X0, V0, t)
    assert x[0] == pytest.approx(X0, abs=1e-14)
    assert v[0] == pytest.approx(V0, abs=1e-14)
    inner = slice(2, -2)
    np.testing.assert_allclose(np.gradient(x, t)[inner], v[inner], atol=1e-8)
    residual = DRIVEN.m * np.gradient(v, t) - (DRIVEN.driving_force(t) - DRIVEN.k * x - DRIVEN.b * v)
    assert np.max(np.abs(residual[inner])) < 1e-7


def test_registry_names_and_declared_orders():
    assert set(SCHEMES) == {"euler", "euler-cromer", "rk2", "rk4"}
    assert {name: s.order for name, s in SCHEMES.items()} == {"euler": 1, "euler-cromer": 1, "rk2": 2, "rk4": 4}
    assert all(isinstance(s, Scheme) and s.name == name and s.label and s.description for name, s in SCHEMES.items())
    assert sorted(s.index for s in SCHEMES.values()) == [0, 1, 2, 3]


def test_registry_is_read_only():
    with pytest.raises(TypeError):
        SCHEMES["leapfrog"] = SCHEMES["rk4"]  # type: ignore[index]


def test_get_scheme_accepts_names_loosely_and_schemes():
    assert get_scheme(" RK4 ") is SCHEMES["rk4"]
    assert get_scheme(SCHEMES["euler"]) is SCHEMES["euler"]


#: dt sequences per scheme: small enough to be in the asymptotic range, large
#: enough that errors stay far above round-off (rk4's smallest is ~5e-9).
DT_SEQUENCES = {
    "euler": [0.01, 0.005, 0.0025, 0.00125],
    "euler-cromer": [0.01, 0.005, 0.0025, 0.00125],
    "rk2": [0.02, 0.01, 0.005, 0.0025],
    "rk4": [0.08, 0.04, 0.02, 0.01],
}


@pytest.mark.parametrize("name", sorted(SCHEMES))
def test_measured_order_matches_declared_order(name):
    errors = []
    for dt in DT_SEQUENCES[name]:
        sol = simulate(DRIVEN, X0, V0, T_END, dt, name)
        assert sol.status == "complete"
        x_exact, v_exact = exact_driven(DRIVEN, X0, V0, sol.t[-1])
        errors.append(math.hypot(sol.x[-1] - x_exact, sol.v[-1] - v_exact))
    assert min(errors) > 1e-9, "errors must stay well above round-off to measure an order"
    ratios = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    declared = SCHEMES[name].order
    assert ratios[-1] == pytest.approx(declared, abs=0.25), f"{name}: observed orders {ratios}"
    slope = np.polyfit(np.log(DT_SEQUENCES[name]), np.log(errors), 1)[0]
    assert slope == pytest.approx(declared, abs=0.25)


@pytest.mark.parametrize("name", sorted(SCHEMES))
def test_every_scheme_follows_the_whole_exact_trajectory(name):
    dt = {"euler": 1e-4, "euler-cromer": 1e-4, "rk2": 1e-3, "rk4": 1e-2}[name]
    sol = simulate(DRIVEN, X0, V0, T_END, dt, name)
    x_exact, v_exact = exact_driven(DRIVEN, X0, V0, sol.t)
    assert np.max(np.abs(sol.x - x_exact)) < 2e-3
    assert np.max(np.abs(sol.v - v_exact)) < 2e-3


UNDAMPED = Oscillator(m=1.0, k=1.0, b=0.0)
PERIOD = 2 * math.pi
PERIODS = 100
DT_ENERGY = 0.02
STEPS_PER_PERIOD = PERIOD / DT_ENERGY


def _energy_run(scheme):
    sol = simulate(UNDAMPED, 1.0, 0.0, PERIODS * PERIOD, DT_ENERGY, scheme)
    assert sol.status == "complete"
    return energy(UNDAMPED, sol.x, sol.v)


def test_euler_cromer_keeps_undamped_energy_in_a_band_without_drift():
    e = _energy_run("euler-cromer")
    e0 = e[0]
    assert (e.max() - e.min()) / e0 < 0.03
    one = int(STEPS_PER_PERIOD)
    first, last = e[:one].mean(), e[-one:].mean()
    assert abs(last - first) / e0 < 1e-3


def test_explicit_euler_energy_grows():
    e = _energy_run("euler")
    # For m = k = 1 each Euler step multiplies the energy by exactly 1 + dt².
    assert np.all(np.diff(e) > 0)
    assert e[-1] / e[0] > 1e4
    expected = (1 + DT_ENERGY**2) ** (len(e) - 1)
    assert e[-1] / e[0] == pytest.approx(expected, rel=1e-6)


def test_rk4_energy_drifts_only_slightly():
    e = _energy_run("rk4")
    assert abs(e[-1] / e[0] - 1) < 1e-6
