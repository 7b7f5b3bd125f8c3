"""Running trajectories: divergence, bounding boxes, backward time, batches."""

import warnings

import numpy as np
import pytest

from springlab.model import Oscillator, simulate, simulate_many

UNDAMPED = Oscillator(m=1.0, k=1.0, b=0.0)


def _assert_finite(sol):
    for array in (sol.t, sol.x, sol.v):
        assert np.isfinite(array).all()


def test_euler_with_a_huge_step_diverges_cleanly():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sol = simulate(UNDAMPED, 3.0, 3.0, 1e4, 1.9, "euler")
    assert sol.status == "diverged"
    assert not sol.ok
    assert "diverged at t =" in sol.message and "dt" in sol.message
    _assert_finite(sol)
    # It stopped early, after truly growing towards the bound of 1e100.
    assert sol.t[-1] < 1e3
    assert max(abs(sol.x[-1]), abs(sol.v[-1])) > 1e99 / 2.2
    assert len(sol) == len(sol.x) == len(sol.v)
    np.testing.assert_allclose(sol.t, np.arange(len(sol)) * 1.9)


def test_negative_damping_diverges_cleanly():
    osc = Oscillator(m=1.0, k=1.0, b=-0.5)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sol = simulate(osc, 1.0, 0.0, 2000.0, 0.01, "rk4")
    assert sol.status == "diverged"
    assert "diverged at t =" in sol.message
    _assert_finite(sol)
    # Amplitude grows as exp(t/4): 1e100 is reached near t = 4·ln(1e100) ≈ 921.
    assert 850 < sol.t[-1] < 950


def test_inverted_spring_diverges_on_every_scheme_without_warnings():
    osc = Oscillator(m=1.0, k=-1.0, b=0.0)
    for scheme in ("euler", "euler-cromer", "rk2", "rk4"):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            sol = simulate(osc, 1.0, 0.0, 1000.0, 0.1, scheme)
        assert sol.status == "diverged", scheme
        _assert_finite(sol)


def test_complete_run_has_n_plus_one_samples():
    sol = simulate(UNDAMPED, 1.0, 0.0, 1.0, 0.1, "rk4")
    assert sol.status == "complete" and sol.message == ""
    assert len(sol) == 11
    assert sol.t[0] == 0.0 and sol.x[0] == 1.0 and sol.v[0] == 0.0


def test_box_stops_only_the_trajectories_that_leave_it():
    box = (-1.0, 1.0, -1.0, 1.0)
    # Circles of radius 0.5 (inside the box) and 0.9·√2 (starts inside, leaves).
    small, large = simulate_many(UNDAMPED, [0.5, 0.9], [0.0, 0.9], 20.0, 0.01, "rk4", box=box)
    assert small.status == "complete" and len(small) == 2001
    assert large.status == "escaped"
    assert "left the bounding box at t =" in large.message
    # The first sample outside the box is kept; every earlier one is inside.
    inside = (np.abs(large.x) <= 1.0) & (np.abs(large.v) <= 1.0)
    assert not inside[-1] and inside[:-1].all()
    assert len(large) < 200


def test_backward_integrates_in_negative_time_and_reverses_a_forward_run():
    osc = Oscillator(m=1.0, k=4.0, b=0.4, A=0.7, omega=1.3)
    dt = 0.001
    forward = simulate(osc, 1.0, -0.5, 5.0, dt, "rk4")
    t_end = forward.t[-1]
    (back,) = simulate_many(osc, [forward.x[-1]], [forward.v[-1]], 5.0, dt, "rk4", t0=t_end, backward=True)
    assert back.status == "complete"
    assert np.all(np.diff(back.t) < 0)
    assert back.t[0] == t_end and back.t[-1] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(back.x[::-1], forward.x, rtol=0, atol=1e-8)
    np.testing.assert_allclose(back.v[::-1], forward.v, rtol=0, atol=1e-8)
    assert abs(back.x[-1] - 1.0) < 1e-8 and abs(back.v[-1] + 0.5) < 1e-8


def test_batch_equals_one_by_one_runs():
    osc = Oscillator(m=1.0, k=1.0, b=0.3, A=0.5, omega=3.0)
    x0s = np.linspace(-3, 3, 7)
    v0s = np.linspace(2, -2, 7)
    batch = simulate_many(osc, x0s, v0s, 10.0, 0.01, "rk2")
    assert len(batch) == 7
    for x0, v0, sol in zip(x0s, v0s, batch, strict=True):
        single = simulate(osc, x0, v0, 10.0, 0.01, "rk2")
        np.testing.assert_array_equal(sol.x, single.x)
        np.testing.assert_array_equal(sol.v, single.v)
        np.testing.assert_array_equal(sol.t, single.t)


def test_batch_with_t0_starts_the_driving_at_t0():
    osc = Oscillator(m=1.0, k=1.0, b=0.3, A=0.5, omega=3.0)
    full = simulate(osc, 1.0, 0.0, 4.0, 0.01, "rk4")
    # Restart from the state at t = 2 (sample 200): the rest must coincide.
    (rest,) = simulate_many(osc, [full.x[200]], [full.v[200]], 2.0, 0.01, "rk4", t0=full.t[200])
    np.testing.assert_allclose(rest.t, full.t[200:], atol=1e-12)
    np.testing.assert_allclose(rest.x, full.x[200:], atol=1e-12)
    np.testing.assert_allclose(rest.v, full.v[200:], atol=1e-12)


def test_scalar_initial_conditions_in_a_batch():
    (sol,) = simulate_many(UNDAMPED, 1.0, 0.0, 1.0, 0.1)
    assert sol.scheme == "rk4" and len(sol) == 11


def test_a_solutions_extent_is_its_finite_range():
    from springlab.model import Oscillator, Solution, simulate

    run = simulate(Oscillator(k=4.0, b=0.1), 1.0, 0.5, 10.0, 0.01, "rk4")
    assert run.extent == (run.x.min(), run.x.max(), run.v.min(), run.v.max())
    assert run.extent is run.extent  # computed once
    made = Solution(np.arange(3.0), np.array([1.0, np.nan, -2.0]), np.array([np.inf, 3.0, 4.0]), "rk4")
    assert made.extent == (-2.0, 1.0, 3.0, 4.0)
    assert Solution(np.empty(0), np.empty(0), np.empty(0), "rk4").extent == (0.0, 0.0, 0.0, 0.0)
