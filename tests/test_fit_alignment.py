"""The measured points as the window draws them, and what Apply writes: checked against known motion.

The velocity for the phase plane is a Savitzky-Golay derivative of noisy,
unevenly spaced positions; Apply of a driven fit carries the state back
from the driving's clock t0 to the run's start, so the run then passes
through the measured points at t0 + t − t₁.
"""

from __future__ import annotations

import numpy as np
import pytest

from springlab.app.compute.measured_motion import measured_points, smoothed_velocity
from springlab.app.state.fit_apply import applied_values
from springlab.model import Measurement, Oscillator, fit, simulate_many


def test_the_smoothed_velocity_follows_the_true_one_through_noise_and_jitter():
    rng = np.random.default_rng(7)
    t = np.sort(np.linspace(0.0, 10.0, 500) + rng.uniform(-0.004, 0.004, 500))
    x = 0.05 * np.cos(6.0 * t)
    noisy = x + rng.normal(0.0, 5e-4, t.size)
    v = smoothed_velocity(t, noisy, 2 * np.pi / 6.0)
    true = -0.3 * np.sin(6.0 * t)
    inner = slice(20, -20)  # the window's half-width at each end is extrapolated
    assert np.sqrt(np.mean((v[inner] - true[inner]) ** 2)) < 0.03 * 0.3  # 3 % of the amplitude
    naive = np.gradient(noisy, t)
    assert np.sqrt(np.mean((naive[inner] - true[inner]) ** 2)) > 3 * np.sqrt(np.mean((v[inner] - true[inner]) ** 2))


def test_points_are_drawn_from_the_run_start_about_the_equilibrium_given_or_read():
    t = 100.0 + np.linspace(0.0, 8.0, 200)
    measurement = Measurement(t, x=0.4 + 0.05 * np.cos(6.0 * (t - 100.0)) * np.exp(-0.3 * (t - 100.0)))
    points = measured_points(measurement, 0.4, 1.5)
    assert points.t[0] == 1.5 and points.t[-1] == pytest.approx(9.5)
    assert points.x[0] == pytest.approx(0.05) and points.x_eq == 0.4
    read = measured_points(measurement, None, 0.0)
    assert read.x_eq == pytest.approx(0.4, abs=2e-3)
    assert measured_points(Measurement(t, a=np.cos(t)), None, 0.0) is None  # no x to draw


def test_apply_of_a_driven_fit_starts_the_run_where_the_recording_lines_up():
    true = Oscillator(m=0.3, k=4.0, b=0.2, A=0.2, omega=2.0)
    x_start, v_start, t0, x_eq = 0.03, -0.02, 1.3, 0.25
    grid = np.linspace(0.0, t0 + 12.0, 13_001)
    run = simulate_many(true, [x_start], [v_start], grid[-1], grid[1] - grid[0], "rk4")[0]
    seen = grid >= t0
    rng = np.random.default_rng(3)
    sample = np.sort(rng.choice(np.flatnonzero(seen), 600, replace=False))
    measurement = Measurement(50.0 + run.t[sample] - t0, x=x_eq + run.x[sample] + rng.normal(0, 2e-5, 600))
    start = Oscillator(m=0.3, k=3.8, b=0.25, A=0.2, omega=2.0)
    result = fit(start, measurement, ("k", "b", "x0", "v0", "x_eq", "t0"), t0=1.0)
    first = run.t[sample[0]]  # the driving's clock at the first sample
    assert result.values["t0"] == pytest.approx(first, abs=5 * result.stderr["t0"] + 1e-4)
    values, shift = applied_values(result, measurement, 20.0, 0.001, {}, 200_000)
    assert shift == result.t0
    assert values["x0"] == pytest.approx(x_start, abs=2e-4) and values["v0"] == pytest.approx(v_start, abs=5e-4)
    assert set(values) == {"k", "b", "x0", "v0"}  # the run is long enough already; held quantities untouched
    longer, _ = applied_values(result, measurement, 5.0, 0.001, {}, 200_000)
    assert longer["t_end"] == np.ceil(result.t0 + measurement.duration) == 14.0  # the whole recording
