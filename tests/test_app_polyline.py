"""Thinning curves to screen resolution keeps the model's samples and the breaks between pieces."""

import numpy as np

from springlab.app.polyline import thin_indices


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
