"""The compiled field segments draw what the numpy formulas of the direction field say, for every input."""

import numpy as np
import pytest

from springlab.app.drawing.field_segments import field_segments, grid_centres
from springlab.model import Oscillator, direction_field


def reference(osc, xlim, ylim, n, t, pixel, scaled):
    """The segments from ``direction_field`` and numpy, as the phase plane drew them before the loop."""
    dx, dy = (xlim[1] - xlim[0]) / n, (ylim[1] - ylim[0]) / n
    X, Y, U, V = direction_field(osc, (xlim[0] + dx / 2, xlim[1] - dx / 2), (ylim[0] + dy / 2, ylim[1] - dy / 2), n, t)
    length = 0.7 * min(dx / pixel[0], dy / pixel[1])
    if scaled:
        with np.errstate(all="ignore"):
            raw_u, raw_v = osc.rhs([X, Y], t)
            speed = np.hypot(raw_u / pixel[0], raw_v / pixel[1])
            top = np.max(speed[np.isfinite(speed)], initial=0.0)
            length = length * np.where(np.isfinite(speed) & (top > 0), speed / (top if top > 0 else 1.0), 0.0)
    px, py = pixel
    su, sv = U * py, V * px
    norm = np.hypot(su, sv)
    norm[norm == 0] = 1.0
    half_x, half_y = 0.5 * length * (su / norm) * px, 0.5 * length * (sv / norm) * py
    return (np.stack([X - half_x, X + half_x], axis=-1).ravel(), np.stack([Y - half_y, Y + half_y], axis=-1).ravel())


def drawn(osc, xlim, ylim, n, t, pixel, scaled):
    xs, ys = grid_centres(*xlim, n), grid_centres(*ylim, n)
    with np.errstate(all="ignore"):
        u, a = osc.rhs(np.stack(np.meshgrid(xs, ys)), t)
    length = 0.7 * min((xlim[1] - xlim[0]) / n / pixel[0], (ylim[1] - ylim[0]) / n / pixel[1])
    return field_segments(xs, ys, u, a, pixel, length, scaled)


CASES = [
    (Oscillator(), (-2.0, 2.0), (-3.0, 3.0), (0.01, 0.012)),
    (Oscillator(k=10.0, b=0.3, A=1.0, omega=2.0), (-1e-6, 1e-6), (-1.0, 1.0), (1e-8, 0.005)),
    (Oscillator(k=1e-3, b=50.0), (-1e5, 1e5), (-1e6, 1e6), (400.0, 5000.0)),
    (Oscillator(k=4.0, b=0.0), (-1.0, 1.0), (-1.0, 1.0), (1e-300, 1e-300)),
]


@pytest.mark.parametrize("scaled", [False, True])
@pytest.mark.parametrize("case", range(len(CASES)))
def test_segments_match_the_direction_field(case, scaled):
    osc, xlim, ylim, pixel = CASES[case]
    xs, ys = drawn(osc, xlim, ylim, 25, 0.3, pixel, scaled)
    ref_x, ref_y = reference(osc, xlim, ylim, 25, 0.3, pixel, scaled)
    assert np.isfinite(xs).all() and np.isfinite(ys).all()
    np.testing.assert_allclose(xs, ref_x, rtol=0, atol=1e-12 * (xlim[1] - xlim[0]))
    np.testing.assert_allclose(ys, ref_y, rtol=0, atol=1e-12 * (ylim[1] - ylim[0]))


def test_a_vanishing_or_undefined_field_draws_a_point_not_a_nan():
    u = np.array([[0.0, np.nan], [np.inf, 1.0]])
    a = np.array([[0.0, 1.0], [1.0, 1e308]])
    for scaled in (False, True):
        xs, ys = field_segments(np.array([0.0, 1.0]), np.array([0.0, 1.0]), u, a, (0.01, 0.01), 10.0, scaled)
        assert np.isfinite(xs).all() and np.isfinite(ys).all()
        assert xs[0] == xs[1] and xs[2] == xs[3] and xs[4] == xs[5]  # zero, NaN and inf: points
        assert np.hypot(xs[7] - xs[6], ys[7] - ys[6]) / 0.01 == pytest.approx(10.0)  # the only usable one
