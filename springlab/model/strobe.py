"""Stroboscopic samples: the strobe kernel in slices, and the periods and angles read from its samples.

The chaos tools sample the motion at whole driving periods through
``period_kernels.strobe``; long work goes in slices of about ``SLICE_STEPS`` steps,
each reported to a ``tick`` (see :mod:`springlab.model.worker_threads`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from . import period_kernels
from .work import SLICE_STEPS

__all__ = ["wrapped", "x_difference", "periods_of", "strobe_slices"]


def wrapped(x: np.ndarray, wrap: float | None) -> np.ndarray:
    """x reduced to [-wrap/2, wrap/2) (an angle's period), or x itself."""
    return x if wrap is None else (x + 0.5 * wrap) % wrap - 0.5 * wrap


def x_difference(a: np.ndarray, b: np.ndarray, wrap: float | None) -> np.ndarray:
    return np.abs(wrapped(a - b, wrap))


def periods_of(x: np.ndarray, v: np.ndarray, tol: float, max_period: int, wrap: float | None) -> np.ndarray:
    """The smallest p <= max_period with which each row's samples repeat within ``tol``, else 0.

    Rows are trajectories, columns successive samples; every pair p apart
    in the row must agree (x modulo ``wrap``). NaN (diverged) gives 0.
    """
    period = np.zeros(x.shape[0], dtype=np.int64)
    for p in range(min(max_period, x.shape[1] - 1), 0, -1):
        gap = np.maximum(x_difference(x[:, p:], x[:, :-p], wrap), np.abs(v[:, p:] - v[:, :-p]))
        period[np.all(gap <= tol, axis=1)] = p
    return period


def strobe_slices(law: tuple, index: int, x: np.ndarray, v: np.ndarray, status: np.ndarray, dt: float,
                   every: int, r_from: int, r_to: int, skip: int, out_x: np.ndarray, out_v: np.ndarray,
                   tick: Callable[[float], None]) -> None:
    """The strobe kernel over records ``r_from`` to ``r_to``, in slices of about ``SLICE_STEPS`` steps."""
    per_slice = max(1, SLICE_STEPS // max(1, x.size * every))
    for start in range(r_from, r_to, per_slice):
        end = min(r_to, start + per_slice)
        period_kernels.strobe(index, law, x, v, status, 0.0, dt, every, start, end, skip, out_x, out_v)
        tick(float(end - start) * x.size * every)
