"""Thinning curves to screen resolution keeps the model's samples, the breaks between pieces and,
for curves against time, every pixel column's envelope."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from springlab.app.drawing.polyline import column_extrema_indices, thin_indices


def columns(x: np.ndarray, px: float) -> np.ndarray:
    return np.floor((x - x[0]) / px)


@settings(max_examples=60, deadline=None)
@given(n=st.integers(2, 3000), px=st.floats(1e-3, 10.0), seed=st.integers(0, 2**32 - 1))
def test_the_envelope_keeps_each_columns_first_last_lowest_and_highest_sample(n, px, seed):
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.exponential(0.01, n))
    x[rng.random(n) < 0.1] = x[0]  # repeated times too (x never decreases)
    x.sort()
    y = rng.normal(size=n)
    kept = column_extrema_indices(x, y, px)
    assert kept[0] == 0 and kept[-1] == n - 1 and np.all(np.diff(kept) > 0)
    full, thin = columns(x, px), columns(x[kept], px)
    for column in np.unique(full):
        inside = np.flatnonzero(full == column)
        drawn = kept[thin == column]
        assert drawn[0] == inside[0] and drawn[-1] == inside[-1]
        assert y[drawn].min() == y[inside].min() and y[drawn].max() == y[inside].max()
        assert len(drawn) <= 4


def test_a_dense_oscillation_is_drawn_with_a_few_samples_per_column():
    t = np.linspace(0.0, 1400.0, 185_682)
    x = np.sin(3.0 * t)
    pixel = (1400.0 / 800, 2.4 / 300)  # 800 × 300 px
    columns = column_extrema_indices(t, x, pixel[0])
    kept = columns[thin_indices(t[columns], x[columns], pixel, 1.5)]
    assert len(kept) <= 4 * 801
    assert len(thin_indices(t, x, pixel, 1.5)) > 100_000  # what the greedy thinning alone keeps
    assert x[kept].max() == pytest.approx(1.0, abs=1e-3) and x[kept].min() == pytest.approx(-1.0, abs=1e-3)


def test_thinning_keeps_samples_a_pixel_apart_and_both_ends():
    x = np.linspace(0.0, 1.0, 10_001)
    kept = thin_indices(x, np.zeros_like(x), (0.01, 0.01), min_px=1.5)
    assert kept[0] == 0 and kept[-1] == len(x) - 1
    assert np.all(np.diff(x[kept])[:-1] >= 0.015 - 1e-12)
    assert 60 <= len(kept) <= 70


def test_thinning_never_joins_pieces_separated_by_nan():
    piece = np.linspace(0.0, 1.0, 1000)
    x = np.concatenate([piece, [np.nan], piece + 5.0, [np.nan, np.nan], piece + 10.0])
    kept = thin_indices(x, np.zeros_like(x), (0.01, 0.01))
    drawn = x[kept]
    breaks = np.flatnonzero(np.isnan(drawn))
    assert len(breaks) == 2  # repeated breaks collapse into one
    # Each piece starts and ends where the model's piece does.
    starts = [drawn[0]] + [drawn[b + 1] for b in breaks]
    ends = [drawn[b - 1] for b in breaks] + [drawn[-1]]
    assert starts == [0.0, 5.0, 10.0]
    assert np.allclose(ends[-1], 11.0)
    assert all(e - s > 0.9 for s, e in zip(starts, ends, strict=True))


def test_column_extrema_keep_every_column_envelope_and_order():
    rng = np.random.default_rng(3)
    t = np.linspace(0.0, 100.0, 200_001)
    y = np.sin(7.0 * t) * (1 + 0.1 * rng.standard_normal(t.size))
    kept = column_extrema_indices(t, y, 0.1)  # 1,000 columns
    assert np.all(np.diff(kept) > 0) and kept[0] == 0 and kept[-1] == len(t) - 1
    assert len(kept) <= 4 * 1001
    columns = np.floor(t / 0.1)
    for c in (0, 17, 500, 999):
        in_column = columns == c
        drawn = np.isin(np.flatnonzero(in_column), kept)
        assert drawn.sum() <= 4
        assert y[in_column].max() in y[kept] and y[in_column].min() in y[kept]


def test_column_extrema_leave_short_curves_alone():
    t = np.array([0.0, 1.0, 2.0])
    assert list(column_extrema_indices(t, t, 1e-3)) == [0, 1, 2]


def _plot(qtbot, curve):
    import pyqtgraph as pg

    plot = pg.PlotWidget()
    qtbot.addWidget(plot)
    plot.resize(800, 500)
    plot.addItem(curve)
    curve.attach(plot.getPlotItem().getViewBox())
    plot.show()
    qtbot.waitExposed(plot)
    return plot


def test_a_long_time_curve_draws_a_bounded_number_of_its_own_samples_with_its_envelope(qtbot):
    from springlab.app.drawing.screen_curve import ScreenCurve

    t = np.linspace(0.0, 1400.0, 185_001)
    x = np.exp(-t / 700.0) * np.cos(t)
    curve = ScreenCurve(increasing=True)
    plot = _plot(qtbot, curve)
    plot.getPlotItem().getViewBox().setRange(xRange=(0.0, 1400.0), yRange=(-1.1, 1.1), padding=0)
    curve.set_samples(t, x)
    drawn_t, drawn_x = curve.getData()
    assert len(drawn_t) <= 4 * plot.width()
    assert np.array_equal(drawn_t, t[curve.drawn]) and np.array_equal(drawn_x, x[curve.drawn])
    assert drawn_x.max() == x.max() and abs(drawn_x.min() - x.min()) < 2e-3  # the envelope is kept


def test_an_orbit_going_round_many_times_is_capped(qtbot):
    from springlab.app.drawing.screen_curve import ScreenCurve

    theta = np.linspace(0.0, 400 * np.pi, 200_001)
    curve = ScreenCurve(max_points=5_000)
    plot = _plot(qtbot, curve)
    plot.getPlotItem().getViewBox().setRange(xRange=(-1.2, 1.2), yRange=(-1.2, 1.2), padding=0)
    curve.set_samples(np.cos(theta), np.sin(theta))
    drawn_x, drawn_y = curve.getData()
    assert 1_000 < len(drawn_x) <= 5_000
    assert np.allclose(np.hypot(drawn_x, drawn_y), 1.0)  # still the model's samples, on the circle
