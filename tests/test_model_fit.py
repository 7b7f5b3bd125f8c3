"""springlab.model.fit against truth: recordings made from known parameters, recovered within their errors.

The recordings are made independently of the kernels the fit runs (the
closed form for linear laws, scipy's DOP853 at tight tolerances for the
Duffing spring), then given what real ones have: noise, an equilibrium off
the sensor's zero, a start on another clock, jittered and unsorted times, a
dropout and NaN rows. Seeds are fixed, so each check is a fixed draw: 4σ.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from springlab.model import Fit, FitError, FitStep, Measurement, Oscillator, exact_solution, fit
from springlab.model.work import CancelledError, CancelToken, cancellable

SIGMAS = 4.0


def motion(osc: Oscillator, xa: float, va: float, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x, v, a) at model times ``t`` (sorted, from 0) from (xa, va) at t = 0, without springlab's kernels."""
    if osc.is_linear:
        x, v = exact_solution(osc, xa, va, t)
    else:
        sol = solve_ivp(lambda s, y: osc.rhs(y, s), (0.0, t[-1]), [xa, va], method="DOP853", t_eval=t,
                        rtol=1e-12, atol=1e-14)
        x, v = sol.y
    return x, v, osc.rhs(np.array([x, v]), t)[1]


def recording(osc: Oscillator, xa: float, va: float, *, t0: float = 0.0, duration: float = 12.0, n: int = 1200,
              noise: float = 5e-4, x_eq: float = 0.35, seed: int = 0,
              acceleration: bool = False) -> tuple[Measurement, dict[str, float]]:
    """A jittered, gapped, shuffled recording starting at model time ``t0``, and the truth at its first sample."""
    rng = np.random.default_rng(seed)
    tau = np.sort(np.arange(n) * duration / n + rng.uniform(-0.3, 0.3, n) * duration / n)
    tau = tau[(tau < 0.4 * duration) | (tau > 0.45 * duration)]  # a dropout
    tau -= tau[0]
    model_t = np.concatenate([[0.0], t0 + tau]) if t0 > 0 else tau
    x, v, a = motion(osc, xa, va, model_t)
    if t0 > 0:
        x, v, a = x[1:], v[1:], a[1:]
    values = (a + x_eq) if acceleration else (x + x_eq)
    values = values + rng.normal(0.0, noise, len(values))
    clock = 1234.5 + tau  # the sensor's own clock
    order = rng.permutation(len(clock))
    clock, values = clock[order], values[order]
    clock[::97] = np.nan  # rows the sensor lost
    offset = "a_offset" if acceleration else "x_eq"
    truth = {"m": osc.m, "k": osc.k, "b": osc.b, "A": osc.A, "omega": osc.omega, **osc.constants,
             "x0": float(x[0]), "v0": float(v[0]), offset: x_eq, "t0": t0}
    data = {"a": values} if acceleration else {"x": values}
    return Measurement(clock, **data), truth


def assert_recovered(result: Fit, truth: dict[str, float], relative_error_below: dict[str, float]) -> None:
    for name in result.free:
        error = result.values[name] - truth[name]
        assert abs(error) <= SIGMAS * result.stderr[name], (name, result.values[name], truth[name],
                                                            result.stderr[name])
    for name, limit in relative_error_below.items():  # the uncertainty itself is tight: no check passes by vagueness
        assert result.stderr[name] < limit * abs(truth[name]), (name, result.stderr[name])
    assert result.converged and result.message == ""


def test_a_linear_damped_spring_from_a_rough_start():
    true = Oscillator(m=0.2, k=8.0, b=0.05)
    measurement, truth = recording(true, 0.04, 0.0, seed=1)
    result = fit(Oscillator(m=0.2, k=5.0, b=0.0), measurement, ("k", "b", "x0", "v0", "x_eq"))
    assert_recovered(result, truth, {"k": 1e-3, "b": 1e-2, "x_eq": 1e-4})
    assert result.oscillator.k == result.values["k"] and result.oscillator.m == 0.2
    assert result.residual_rms == pytest.approx(5e-4, rel=0.1)  # the noise, nothing more


def test_the_mass_is_found_when_the_spring_is_known():
    true = Oscillator(m=0.35, k=11.0, b=0.04)
    measurement, truth = recording(true, -0.03, 0.1, seed=2)
    result = fit(Oscillator(m=1.0, k=11.0), measurement, ("m", "b", "x0", "v0", "x_eq"))
    assert_recovered(result, truth, {"m": 1e-3})


def test_a_driven_spring_with_its_transient_and_the_driving_clock():
    true = Oscillator(m=0.3, k=12.0, b=0.15, A=0.2, omega=5.0)
    measurement, truth = recording(true, 0.05, 0.0, t0=0.7, duration=20.0, n=2000, x_eq=0.5, seed=3)
    start = Oscillator(m=0.3, k=10.5, b=0.1, A=0.15, omega=5.0)
    result = fit(start, measurement, ("k", "b", "A", "x0", "v0", "x_eq", "t0"), t0=0.5)
    assert_recovered(result, truth, {"k": 1e-3, "A": 1e-2})


@pytest.mark.parametrize("k_start,t0_start", [(8.0, 0.0), (16.0, 1.1)])
def test_the_driving_clock_is_found_in_one_period_whatever_the_start(k_start, t0_start):
    true = Oscillator(m=0.3, k=12.0, b=0.15, A=0.2, omega=5.0)
    measurement, truth = recording(true, 0.05, 0.0, t0=0.7, duration=20.0, n=2000, x_eq=0.5, seed=3)
    start = Oscillator(m=0.3, k=k_start, b=0.1, A=0.15, omega=5.0)
    result = fit(start, measurement, ("k", "b", "A", "x0", "v0", "x_eq", "t0"), t0=t0_start)
    assert 0.0 <= result.t0 < 2 * math.pi / 5.0 and result.values["A"] > 0
    assert_recovered(result, truth, {"k": 1e-3, "A": 1e-2})


def test_a_driven_spring_with_a_free_driving_frequency():
    true = Oscillator(m=0.3, k=12.0, b=0.3, A=0.2, omega=4.0)
    measurement, truth = recording(true, 0.0, 0.0, duration=15.0, n=1500, seed=4)
    start = Oscillator(m=0.3, k=12.5, b=0.25, A=0.2, omega=3.9)
    result = fit(start, measurement, ("k", "b", "omega", "x0", "v0", "x_eq"))
    assert_recovered(result, truth, {"omega": 1e-3})


def test_a_duffing_spring_with_its_constant():
    law = "k*x + eps*x**3"
    true = Oscillator(m=0.5, k=4.0, b=0.08, spring=law, constants={"eps": 30.0})
    measurement, truth = recording(true, 0.3, 0.0, duration=15.0, n=1500, noise=1e-3, x_eq=0.1, seed=5)
    start = Oscillator(m=0.5, k=3.0, b=0.0, spring=law, constants={"eps": 10.0})
    result = fit(start, measurement, ("k", "b", "eps", "x0", "v0", "x_eq"))
    assert_recovered(result, truth, {"eps": 1e-2, "k": 1e-2})
    assert result.oscillator.constants["eps"] == result.values["eps"]
    assert result.oscillator.spring == law


def test_an_accelerometer_recording_with_gravity_along_its_axis():
    true = Oscillator(m=0.2, k=8.0, b=0.05)
    measurement, truth = recording(true, 0.04, 0.0, x_eq=9.81, noise=0.02, seed=6, acceleration=True)
    result = fit(Oscillator(m=0.2, k=6.0), measurement, ("k", "b", "x0", "v0", "a_offset"))
    assert_recovered(result, truth, {"k": 1e-3, "x0": 1e-2})


@pytest.mark.parametrize("x_eq", [0.0, 0.6])
def test_the_start_is_read_off_the_recording(x_eq):
    """Frequency, decay, swing, equilibrium and initial state, as a student reads them off the plot."""
    from springlab.model.fit_guess import read_recording

    true = Oscillator(m=0.2, k=8.0, b=0.05)
    measurement, truth = recording(true, 0.04, 0.0, x_eq=x_eq, seed=14)
    reading = read_recording(measurement, None)
    assert reading.omega_d == pytest.approx(true.damped_frequency, rel=2e-3)
    assert reading.decay == pytest.approx(true.b / (2 * true.m), rel=0.1)
    assert reading.amplitude == pytest.approx(0.04, rel=0.1)  # the first period's swing
    assert reading.offset == pytest.approx(x_eq, abs=2e-3)
    assert reading.x0 == pytest.approx(truth["x0"], abs=2e-3)
    assert reading.v0 == pytest.approx(truth["v0"], abs=0.06)  # a quarter of the peak speed X·ω₀ = 0.25 m/s


def test_the_standard_errors_are_the_scatter_of_the_fits():
    """Over 16 independent recordings, (fit − truth)/stderr has a spread of about 1 (not 0.1, not 10)."""
    true = Oscillator(m=0.2, k=8.0, b=0.05)
    scores = []
    for seed in range(100, 116):
        measurement, truth = recording(true, 0.04, 0.0, n=400, noise=2e-3, seed=seed)
        result = fit(Oscillator(m=0.2, k=7.0), measurement, ("k", "b", "x0", "v0", "x_eq"))
        scores.append([(result.values[n] - truth[n]) / result.stderr[n] for n in ("k", "b", "x_eq")])
    spread = np.std(scores, axis=0)
    assert np.all((spread > 0.5) & (spread < 1.6)), spread
    assert np.max(np.abs(scores)) < SIGMAS


def test_the_result_holds_the_fitted_motion_at_the_measured_times():
    true = Oscillator(m=0.2, k=8.0, b=0.05)
    measurement, _ = recording(true, 0.04, 0.0, seed=7)
    result = fit(Oscillator(m=0.2, k=7.0), measurement, ("k", "b", "x0", "v0", "x_eq"))
    np.testing.assert_array_equal(result.solution.t, measurement.t)
    np.testing.assert_allclose(result.residuals, measurement.x - result.fitted, atol=1e-15)
    np.testing.assert_allclose(result.solution.x, result.fitted, atol=1e-15)  # positions: x_eq + x of the model
    assert result.residual_rms == pytest.approx(math.sqrt(np.mean(result.residuals**2)))
    x, v, _ = motion(result.oscillator, result.x0, result.v0, measurement.t - measurement.t[0])
    np.testing.assert_allclose(result.solution.x - result.x_eq, x, atol=1e-7)
    np.testing.assert_allclose(result.solution.v, v, atol=1e-6)
    c = result.correlation
    np.testing.assert_allclose(c, c.T, atol=1e-12)
    np.testing.assert_allclose(np.diag(c), 1.0, atol=1e-12)
    assert set(result.values) == set(result.stderr) == set(result.free)


def test_fixed_initial_state_and_offset_are_kept():
    true = Oscillator(m=0.2, k=8.0, b=0.05)
    measurement, truth = recording(true, 0.04, 0.0, seed=8)
    result = fit(Oscillator(m=0.2, k=7.0), measurement, ("k", "b"), x0=truth["x0"], v0=truth["v0"], x_eq=0.35)
    assert (result.x0, result.v0, result.x_eq) == (truth["x0"], truth["v0"], 0.35)
    assert_recovered(result, truth, {"k": 1e-3})


FREE_MOTION = recording(Oscillator(m=0.2, k=8.0, b=0.05), 0.04, 0.0, n=300, seed=9)[0]


@pytest.mark.parametrize("osc,free,expected", [
    (Oscillator(m=0.2), ("m", "k", "b", "x0"),
     "m, k and b cannot all be found from free motion: fix one (usually m, weighed)"),
    (Oscillator(m=0.2, A=0.1, omega=3.0), ("m", "k", "b", "A"),
     "m, k, b and A cannot all be found: scaled together they give the same motion"),
    (Oscillator(m=0.2), ("k", "omega"), "omega cannot be found from free motion"),
    (Oscillator(m=0.2), ("k", "t0"), "t0 cannot be found from free motion"),
    (Oscillator(m=0.2), ("k", "A"), "A cannot be found without a driving frequency"),
    (Oscillator(m=0.2), ("k", "eps"), "'eps' is not a quantity of this fit; the free quantities may be any of "
                                      "m, k, b, A, omega, x0, v0, x_eq, t0"),
    (Oscillator(m=0.2), ("k", "a_offset"), "a_offset belongs to an accelerometer's recording"),
    (Oscillator(m=0.2), ("k", "k"), "k is named twice"),
    (Oscillator(m=0.2), (), "nothing is free"),
    (Oscillator(m=0.2, spring="k*x + c*x", constants={"c": 1.0}), ("k", "c", "x0", "v0"),
     "k (spring constant [N/m]), c (a constant of the laws) change the motion in the same way here"),
])
def test_what_the_data_cannot_decide_is_refused_in_words(osc, free, expected):
    with pytest.raises(FitError) as caught:
        fit(osc, FREE_MOTION, free)
    assert expected in str(caught.value)


def test_an_accelerometer_does_not_see_equilibrium():
    measurement, _ = recording(Oscillator(m=0.2, k=8.0), 0.04, 0.0, n=200, seed=10, acceleration=True)
    with pytest.raises(FitError, match=r"x_eq cannot be found from an accelerometer.*free a_offset"):
        fit(Oscillator(m=0.2), measurement, ("k", "x_eq"))


def test_a_start_where_the_model_blows_up_is_refused():
    with pytest.raises(FitError, match="the model cannot start from the values given"):
        fit(Oscillator(m=0.2, k=-5000.0), FREE_MOTION, ("b", "x0", "v0"), x0=0.04, v0=0.0)


def test_progress_is_reported_and_a_raising_callback_stops_the_fit():
    steps: list[FitStep] = []
    fit(Oscillator(m=0.2, k=7.0), FREE_MOTION, ("k", "b", "x0", "v0", "x_eq"), progress=steps.append)
    assert len(steps) > 5 and [s.evaluations for s in steps] == list(range(1, len(steps) + 1))
    assert steps[-1].residual_rms < steps[0].residual_rms and 0 < steps[-1].fraction < 1
    assert set(steps[-1].values) == {"k", "b", "x0", "v0", "x_eq"}

    class StopError(Exception):
        pass

    def stop_at_third(step: FitStep) -> None:
        if step.evaluations == 3:
            raise StopError

    with pytest.raises(StopError):
        fit(Oscillator(m=0.2, k=7.0), FREE_MOTION, ("k", "b", "x0", "v0", "x_eq"), progress=stop_at_third)


def test_a_cancel_token_stops_the_fit():
    token = CancelToken()
    fractions: list[float] = []

    def report(fraction: float) -> None:
        fractions.append(fraction)
        if len(fractions) == 4:
            token.cancel()

    with pytest.raises(CancelledError), cancellable(token, report):
        fit(Oscillator(m=0.2, k=7.0), FREE_MOTION, ("k", "b", "x0", "v0", "x_eq"))
    assert len(fractions) == 4 and fractions == sorted(fractions)


def test_bad_arguments_are_refused():
    with pytest.raises(FitError, match="measurement must be a Measurement"):
        fit(Oscillator(), np.zeros(10))
    with pytest.raises(FitError, match="osc must be an Oscillator"):
        fit("spring", FREE_MOTION)
    with pytest.raises(ValueError, match="x0 must be a finite real number"):
        fit(Oscillator(), FREE_MOTION, ("k",), x0=math.nan)
    with pytest.raises(ValueError, match="scheme"):
        fit(Oscillator(), FREE_MOTION, ("k",), scheme="leapfrog-ish")


def test_a_long_recording_of_thousands_of_periods_starts_from_its_own_frequency():
    """3,000 periods at 10 samples each: the start is read at full resolution, not from an aliased resampling."""
    true = Oscillator(m=0.2, k=8.0, b=0.001)
    period = 2 * math.pi / true.damped_frequency
    rng = np.random.default_rng(13)
    t = np.sort(rng.uniform(0.0, 3000 * period, 30_000))
    x, _ = exact_solution(true, 0.04, 0.0, t - t[0])
    measurement = Measurement(t, x + 0.3 + rng.normal(0.0, 5e-4, t.size))
    result = fit(Oscillator(m=0.2, k=5.0), measurement, ("k", "b", "x0", "v0", "x_eq"))
    truth = {"k": 8.0, "b": 0.001, "x0": float(x[0]), "v0": 0.0, "x_eq": 0.3}
    assert_recovered(result, truth, {"k": 1e-5})
