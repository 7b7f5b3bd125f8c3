"""Nullclines by marching squares: straight lines exactly, no NaN, zeros on grid nodes handled."""

import math

import numpy as np
import pytest

from springlab.model import Oscillator, nullcline_segments, nullclines

XLIM, YLIM = (-5.0, 5.0), (-4.0, 4.0)


class Circle:
    """A stand-in whose v-nullcline is the unit circle and x-nullcline the axes (x·v = 0)."""

    def rhs(self, state, t=0.0):
        x, v = np.asarray(state, dtype=float)
        return np.stack([x * v, x * x + v * v - 1.0])


def _check_shape(segments):
    assert set(segments) == {"x", "v"}
    for xs, ys in segments.values():
        assert xs.shape == ys.shape and xs.ndim == 1
        assert len(xs) % 2 == 0
        assert np.isfinite(xs).all() and np.isfinite(ys).all()
        # No degenerate (zero-length) segment, and none drawn twice.
        starts, ends = np.stack([xs[::2], ys[::2]], 1), np.stack([xs[1::2], ys[1::2]], 1)
        assert np.all(np.any(starts != ends, axis=1))
        keys = {tuple(sorted((tuple(a), tuple(b)))) for a, b in zip(starts, ends, strict=True)}
        assert len(keys) == len(starts)


def _length(xs, ys):
    return float(np.hypot(xs[1::2] - xs[::2], ys[1::2] - ys[::2]).sum())


@pytest.mark.parametrize("n", [100, 101, 200, (60, 90)])
@pytest.mark.parametrize(("k", "b"), [(1.0, 0.3), (2.0, 1.5), (-1.0, 0.5)])
def test_linear_damped_nullclines_are_the_two_lines(n, k, b):
    segments = nullcline_segments(Oscillator(m=1.0, k=k, b=b), XLIM, YLIM, n=n)
    _check_shape(segments)
    xs, ys = segments["x"]
    assert len(xs) > 0
    np.testing.assert_allclose(ys, 0.0, atol=1e-12)
    assert _length(xs, ys) == pytest.approx(10.0, rel=1e-9)  # all the way across the view
    xs, ys = segments["v"]
    assert len(xs) > 0
    np.testing.assert_allclose(ys, -(k / b) * xs, atol=1e-9)
    # The part of v = −(k/b)·x inside the view, without gaps.
    half = min(5.0, 4.0 * b / abs(k))
    assert _length(xs, ys) == pytest.approx(math.hypot(2 * half, 2 * half * k / b), rel=1e-9)


@pytest.mark.parametrize("n", [100, 101])  # 101 puts grid nodes on x = 0, where v' is exactly 0
def test_undamped_v_nullcline_is_the_line_x_equals_zero(n):
    segments = nullcline_segments(Oscillator(m=1.0, k=1.0, b=0.0), XLIM, YLIM, n=n)
    _check_shape(segments)
    xs, ys = segments["v"]
    np.testing.assert_allclose(xs, 0.0, atol=1e-12)
    assert _length(xs, ys) == pytest.approx(8.0, rel=1e-9)


def test_driven_v_nullcline_moves_with_time():
    osc = Oscillator(m=1.0, k=2.0, b=0.5, A=1.5, omega=1.1)
    for t in (0.0, 0.7, 2.3):
        xs, ys = nullcline_segments(osc, XLIM, YLIM, n=80, t=t)["v"]
        np.testing.assert_allclose(ys, (1.5 * math.sin(1.1 * t) - 2.0 * xs) / 0.5, atol=1e-9)


def test_a_component_that_is_zero_everywhere_draws_nothing():
    segments = nullcline_segments(Oscillator(k=0.0, b=0.0), XLIM, YLIM, n=50)
    _check_shape(segments)
    assert len(segments["v"][0]) == 0
    assert nullclines(Oscillator(k=0.0, b=0.0), XLIM, YLIM, n=50)["v"] == []


def test_a_curved_nullcline_is_close_to_the_curve_and_joins_into_one_closed_polyline():
    for n in (100, 101):
        segments = nullcline_segments(Circle(), (-2.0, 2.0), (-2.0, 2.0), n=n)
        _check_shape(segments)
        xs, ys = segments["v"]
        np.testing.assert_allclose(np.hypot(xs, ys), 1.0, atol=2e-3)
        (line,) = nullclines(Circle(), (-2.0, 2.0), (-2.0, 2.0), n=n)["v"]
        lx, ly = line
        assert (lx[0], ly[0]) == (lx[-1], ly[-1])
        assert len(lx) == len(xs) // 2 + 1
        assert np.all(np.hypot(np.diff(lx), np.diff(ly)) > 0)


def test_polylines_of_the_linear_system_are_single_ordered_lines():
    lines = nullclines(Oscillator(k=1.0, b=0.3), XLIM, YLIM, n=100)
    assert set(lines) == {"x", "v"}
    ((xs, ys),) = lines["x"]
    assert np.all(np.diff(xs) > 0) or np.all(np.diff(xs) < 0)
    np.testing.assert_allclose(ys, 0.0, atol=1e-12)
    ((xs, ys),) = lines["v"]
    np.testing.assert_allclose(ys, -xs / 0.3, atol=1e-9)
    assert np.all(np.diff(ys) > 0) or np.all(np.diff(ys) < 0)


def test_non_finite_field_values_never_produce_nan():
    class Holes:
        def rhs(self, state, t=0.0):
            x, v = np.asarray(state, dtype=float)
            a = np.where(x > 0.5, np.nan, np.where(x < -0.5, np.inf, -x - v))
            return np.stack([v, a])

    segments = nullcline_segments(Holes(), (-1.0, 1.0), (-1.0, 1.0), n=41)
    _check_shape(segments)
    xs, ys = segments["v"]
    assert len(xs) > 0
    np.testing.assert_allclose(ys, -xs, atol=1e-12)
    # Huge parameters overflow the field to ±inf: still nothing but finite numbers.
    _check_shape(nullcline_segments(Oscillator(m=1e-6, k=1e6, b=1e6), (-1e300, 1e300), (-1e300, 1e300), n=30))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"xlim": (1.0, 1.0)}, "xlim"),
        ({"xlim": (0.0, math.nan)}, r"xlim\[1\]"),
        ({"ylim": (3.0, 2.0)}, "ylim"),
        ({"ylim": None}, "ylim"),
        ({"n": 1}, "n must be"),
        ({"n": 2.5}, "n must be"),
        ({"n": 10_000}, "n must be"),
        ({"t": math.inf}, "t must be"),
    ],
)
def test_inputs_are_validated(kwargs, message):
    arguments = {"xlim": XLIM, "ylim": YLIM, "n": 50, "t": 0.0, **kwargs}
    for function in (nullcline_segments, nullclines):
        with pytest.raises(ValueError, match=message):
            function(Oscillator(), **arguments)
    with pytest.raises(ValueError, match="rhs"):
        nullcline_segments(object(), XLIM, YLIM)
