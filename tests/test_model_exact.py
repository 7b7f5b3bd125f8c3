"""exact_solution: it solves the ODE, meets its initial conditions, matches rk4 in every regime."""

from __future__ import annotations

import math

import numpy as np
import pytest

from springlab.model import Oscillator, exact_solution, has_linear_laws, simulate

X0, V0 = 1.0, -0.5

#: One case per regime the issue names, and the edges around them.
REGIMES = {
    "undamped": Oscillator(m=1.0, k=4.0, b=0.0),
    "underdamped": Oscillator(m=1.0, k=4.0, b=0.4),
    "critically damped": Oscillator(m=1.0, k=4.0, b=4.0),
    "just under critical": Oscillator(m=1.0, k=4.0, b=4.0 * (1 - 1e-9)),
    "just over critical": Oscillator(m=1.0, k=4.0, b=4.0 * (1 + 1e-9)),
    "overdamped": Oscillator(m=2.0, k=1.0, b=5.0),
    "free particle": Oscillator(m=1.0, k=0.0, b=0.0),
    "free particle, damped": Oscillator(m=1.0, k=0.0, b=0.5),
    "inverted spring": Oscillator(m=1.0, k=-1.0, b=0.0),
    "inverted spring, damped": Oscillator(m=1.0, k=-1.0, b=0.3),
    "negative damping": Oscillator(m=1.0, k=1.0, b=-0.2),
    "driven (lesson)": Oscillator(m=1.0, k=1.0, b=0.3, A=0.5, omega=3.0),
    "driven at resonance, b = 0": Oscillator(m=1.0, k=1.0, b=0.0, A=0.5, omega=1.0),
    "driven near resonance, b = 0": Oscillator(m=1.0, k=1.0, b=0.0, A=0.5, omega=1.0 + 1e-9),
    "driven at resonance, tiny b": Oscillator(m=1.0, k=1.0, b=1e-9, A=0.5, omega=1.0),
    "driven, heavy mass at resonance": Oscillator(m=4.0, k=1.0, b=0.0, A=0.3, omega=0.5),
    "driven, critically damped": Oscillator(m=1.0, k=4.0, b=4.0, A=1.0, omega=2.0),
    "driven, overdamped": Oscillator(m=1.0, k=1.0, b=3.0, A=1.0, omega=0.7),
    "driven free particle": Oscillator(m=1.0, k=0.0, b=0.0, A=1.0, omega=0.7),
    "driven free particle, damped": Oscillator(m=1.0, k=0.0, b=0.4, A=1.0, omega=0.7),
    "driven inverted spring": Oscillator(m=1.0, k=-1.0, b=0.2, A=1.0, omega=1.5),
    "driven, negative omega": Oscillator(m=1.0, k=1.0, b=0.2, A=1.0, omega=-1.5),
    "omega = 0 (no driving)": Oscillator(m=1.0, k=1.0, b=0.2, A=1.0, omega=0.0),
}


def _force(osc: Oscillator, t: np.ndarray) -> np.ndarray:
    return osc.A * np.sin(osc.omega * t)


def _derivative(f, t: np.ndarray, h: float = 1e-3) -> np.ndarray:
    """Fourth-order central difference of f at t."""
    return (-f(t + 2 * h) + 8 * f(t + h) - 8 * f(t - h) + f(t - 2 * h)) / (12 * h)


@pytest.mark.parametrize("name", list(REGIMES))
def test_initial_conditions(name):
    x, v = exact_solution(REGIMES[name], X0, V0, np.array([0.0]))
    assert x[0] == pytest.approx(X0, abs=1e-14)
    assert v[0] == pytest.approx(V0, abs=1e-14)


@pytest.mark.parametrize("name", list(REGIMES))
def test_satisfies_the_equation_forward_and_backward(name):
    osc = REGIMES[name]
    t = np.linspace(-3.0, 10.0, 521)
    x, v = exact_solution(osc, X0, V0, t)
    dxdt = _derivative(lambda s: exact_solution(osc, X0, V0, s)[0], t)
    dvdt = _derivative(lambda s: exact_solution(osc, X0, V0, s)[1], t)
    scale = max(1.0, float(np.max(np.abs(x))), float(np.max(np.abs(v))))
    assert np.max(np.abs(dxdt - v)) / scale < 1e-8
    residual = osc.m * dvdt - (_force(osc, t) - osc.b * v - osc.k * x)
    assert np.max(np.abs(residual)) / (scale * max(1.0, osc.m, abs(osc.k), abs(osc.b))) < 1e-8


@pytest.mark.parametrize("name", list(REGIMES))
def test_matches_rk4_at_small_dt(name):
    osc = REGIMES[name]
    sol = simulate(osc, X0, V0, t_end=10.0, dt=1e-3, scheme="rk4")
    x, v = exact_solution(osc, X0, V0, sol.t)
    assert np.max(np.abs(x - sol.x)) / max(1.0, float(np.max(np.abs(sol.x)))) < 1e-8
    assert np.max(np.abs(v - sol.v)) / max(1.0, float(np.max(np.abs(sol.v)))) < 1e-8


def test_resonance_grows_secularly():
    """b = 0 at ω = ω₀ from rest: x = (A/2mω²)·(sin ωt − ωt·cos ωt), growing like t."""
    m, k, A = 2.0, 8.0, 0.6
    w = math.sqrt(k / m)
    osc = Oscillator(m=m, k=k, b=0.0, A=A, omega=w)
    t = np.linspace(0.0, 200.0, 20_001)
    x, v = exact_solution(osc, 0.0, 0.0, t)
    expected = A / (2 * m * w * w) * (np.sin(w * t) - w * t * np.cos(w * t))
    np.testing.assert_allclose(x, expected, rtol=0, atol=1e-11 * np.max(np.abs(expected)))
    np.testing.assert_allclose(v, A / (2 * m * w) * w * t * np.sin(w * t), rtol=0, atol=1e-10)
    # The envelope grows linearly: the peak over each late period is about A·t/(2mω).
    period = 2 * math.pi / w
    for t_mid in (50.0, 100.0, 190.0):
        window = np.abs(t - t_mid) <= period / 2
        assert np.max(np.abs(x[window])) == pytest.approx(A * t_mid / (2 * m * w), rel=0.05)


def test_near_resonance_and_near_critical_are_continuous():
    t = np.linspace(0.0, 30.0, 3001)
    at, _ = exact_solution(Oscillator(k=1.0, A=0.5, omega=1.0), X0, V0, t)
    for omega in (1.0 - 1e-12, 1.0 + 1e-12):
        near, _ = exact_solution(Oscillator(k=1.0, A=0.5, omega=omega), X0, V0, t)
        # |∂x/∂ω| ≤ A·t²/m here, so the change is below 1e-9; the textbook A/(k − mω²) form
        # would cancel to an error of about eps·A/(m·|ω₀² − ω²|) ≈ 5e-5.
        assert np.max(np.abs(near - at)) < 1e-8
    critical, _ = exact_solution(Oscillator(k=4.0, b=4.0), X0, V0, t)
    for b in (4.0 - 1e-10, 4.0 + 1e-10):
        near, _ = exact_solution(Oscillator(k=4.0, b=b), X0, V0, t)
        assert np.max(np.abs(near - critical)) < 1e-9


def test_free_particle_formulas():
    t = np.linspace(0.0, 5.0, 11)
    x, v = exact_solution(Oscillator(m=1.0, k=0.0, b=0.0), 2.0, 3.0, t)
    np.testing.assert_allclose(x, 2.0 + 3.0 * t, rtol=1e-15)
    np.testing.assert_allclose(v, 3.0, rtol=1e-15)
    x, v = exact_solution(Oscillator(m=2.0, k=0.0, b=1.0), 0.0, 1.0, t)  # v = e^(−bt/m)
    np.testing.assert_allclose(v, np.exp(-0.5 * t), rtol=1e-14)
    np.testing.assert_allclose(x, 2.0 * (1 - np.exp(-0.5 * t)), rtol=1e-14)


def test_keeps_the_shape_of_t():
    osc = REGIMES["driven (lesson)"]
    x, v = exact_solution(osc, X0, V0, np.linspace(0, 1, 12).reshape(3, 4))
    assert x.shape == v.shape == (3, 4)
    x, v = exact_solution(osc, X0, V0, 0.0)
    assert x.shape == () and float(x) == pytest.approx(X0)
    x, _ = exact_solution(osc, X0, V0, [0, 1, 2])  # integers are times too
    assert x.dtype == float


@pytest.mark.parametrize(
    ("args", "name"),
    [
        ((math.nan, V0, [0.0]), "x0"),
        ((X0, math.inf, [0.0]), "v0"),
        ((X0, V0, [0.0, math.nan]), "t"),
        ((X0, V0, ["a", "b"]), "t"),
        ((X0, V0, [1 + 2j]), "t"),
        (("1", V0, [0.0]), "x0"),
    ],
)
def test_rejects_bad_input_naming_it(args, name):
    with pytest.raises(ValueError, match=rf"^{name} must"):
        exact_solution(Oscillator(), *args)


def test_rejects_a_non_oscillator():
    with pytest.raises(ValueError, match="osc must be an Oscillator"):
        exact_solution("spring", X0, V0, [0.0])


def test_linear_laws_are_recognised():
    assert has_linear_laws(Oscillator(k=2.0, b=0.1, A=0.3, omega=1.1))
    nonlinear = Oscillator(k=1.0, spring="k*x + 0.2*x**3")
    assert not has_linear_laws(nonlinear)
    with pytest.raises(ValueError, match="linear laws"):
        exact_solution(nonlinear, X0, V0, [0.0, 1.0])
