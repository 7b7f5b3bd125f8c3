"""Thinning curves to screen resolution: the column envelope of curves against time keeps every pixel."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from springlab.app.polyline import column_envelope, thin_indices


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
    kept = column_envelope(x, y, px)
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
    kept = thin_indices(t, x, pixel, 1.5, monotonic_x=True)
    assert len(kept) <= 4 * 801
    assert len(thin_indices(t, x, pixel, 1.5)) > 100_000  # what the greedy thinning alone keeps
    assert x[kept].max() == pytest.approx(1.0, abs=1e-3) and x[kept].min() == pytest.approx(-1.0, abs=1e-3)
